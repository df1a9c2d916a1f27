//! From an OBJ to a PNG through painterly's public API, on painterly's own choice of GPU:
//! `cargo run --release --example headless -- model.obj out.png`.

use painterly::gpu::Gpu;
use painterly::scene::mesh::load_obj;
use painterly::{Readback, RenderSettings, Renderer, Scene};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let model = args.next().unwrap_or("../shared/models/spot.obj".into());
    let out = args.next().unwrap_or("headless.png".into());

    let renderer = Renderer::from_gpu(Gpu::new()?);
    let settings = RenderSettings {
        width: 640,
        height: 480,
        ..Default::default()
    };
    let mesh = load_obj(model.as_ref())?.prepare()?;
    let scene = Scene::fitted(mesh, 150.0, 10.0, 640.0 / 480.0);
    let frame = renderer.render(&scene, &settings, Readback::default())?;
    frame.image.save(&out)?;
    println!("{} strokes painted into {out}", frame.args.instance_count);
    Ok(())
}
