//! Paint and canvas: the `impasto` and `canvas` effects change only how strokes are painted
//! (the strokes are the same), vanish at zero strength (and the canvas at 1x1), and hold on a
//! 16384-pixel-wide frame.

mod common;

use common::renderer;
use glam::Vec3;
use painterly::render::{Frame, Object};
use painterly::scene::camera::OrbitCamera;
use painterly::scene::mesh::shapes::Builtin;
use painterly::settings::effects::Effect;
use painterly::{FrameOutput, Readback, RenderSettings};

fn settings() -> RenderSettings {
    let mut s = RenderSettings {
        width: 320,
        height: 200,
        cell: 4,
        background: Vec3::ZERO,
        ..RenderSettings::default()
    };
    s.effects.underpainting = false;
    s
}

/// The knot seen from yaw 20, pitch 15.
fn render(s: &RenderSettings) -> FrameOutput {
    common::render(&common::builtin_scene_from(Builtin::Knot, s, 20.0, 15.0), s)
}

fn with(effect: Effect, f: impl Fn(&mut RenderSettings)) -> RenderSettings {
    let mut s = settings();
    s.effects.set(effect, true);
    f(&mut s);
    s
}

/// Pixels whose colour differs, and the summed brightness (0..255 per channel) of each image.
fn compare(a: &FrameOutput, b: &FrameOutput) -> (usize, u64, u64) {
    let sum = |f: &FrameOutput| -> u64 {
        f.image
            .pixels()
            .map(|p| p.0[..3].iter().map(|&c| c as u64).sum::<u64>())
            .sum()
    };
    let differ = a
        .image
        .pixels()
        .zip(b.image.pixels())
        .filter(|(p, q)| p != q)
        .count();
    (differ, sum(a), sum(b))
}

#[test]
fn impasto_lights_the_strokes_relief_and_vanishes_at_zero_relief() {
    let plain = render(&settings());
    let lit = render(&with(Effect::Impasto, |_| {}));
    let flat = render(&with(Effect::Impasto, |s| s.style.relief = 0.0));
    assert_eq!(
        plain.strokes, lit.strokes,
        "impasto changes paint, not strokes"
    );
    let (differ, a, b) = compare(&plain, &lit);
    eprintln!("impasto: {differ} pixels differ, brightness {a} -> {b}");
    assert!(differ > 2_000, "impasto shows: {differ} pixels");
    // Relief 0: the tilted normal is the flat one, and the light's ratio 1.
    assert_eq!(compare(&plain, &flat).0, 0, "relief 0 is the plain frame");
}

#[test]
fn the_canvas_thins_and_darkens_paint_and_a_flat_one_is_invisible() {
    let plain = render(&settings());
    let canvas = render(&with(Effect::Canvas, |_| {}));
    assert_eq!(plain.strokes, canvas.strokes);
    let (differ, a, b) = compare(&plain, &canvas);
    eprintln!("canvas: {differ} pixels differ, brightness {a} -> {b}");
    assert!(
        differ > 2_000 && b < a,
        "the weave thins the paint: {a} -> {b}"
    );
    // A 1x1 canvas is flat (all thread tops), and strength 0 leaves the paint alone.
    for (label, s) in [
        ("1x1", with(Effect::Canvas, |s| s.canvas_size = 1)),
        (
            "strength 0",
            with(Effect::Canvas, |s| s.canvas_strength = 0.0),
        ),
    ] {
        let f = render(&s);
        assert_eq!(compare(&plain, &f).0, 0, "{label}");
    }
}

#[test]
fn the_canvas_is_fixed_to_the_screen() {
    // How much the canvas keeps of the plain frame's paint at a pixel depends on the weave
    // there: with the canvas fixed to the screen, two views of the turned model keep the same
    // share at the same pixel wherever both paint it.
    let turned = |yaw: f32, canvas: bool| {
        let mut s = settings();
        s.effects.canvas = canvas;
        s.canvas_size = 16;
        s.canvas_strength = 1.0;
        common::render(
            &common::builtin_scene_from(Builtin::Sphere, &s, yaw, 15.0),
            &s,
        )
        .image
    };
    let share = |yaw: f32| {
        let (plain, canvas) = (turned(yaw, false), turned(yaw, true));
        plain
            .pixels()
            .zip(canvas.pixels())
            .map(|(p, q)| (p.0[0] > 60).then(|| q.0[0] as f32 / p.0[0] as f32))
            .collect::<Vec<_>>()
    };
    let (a, b) = (share(0.0), share(40.0));
    let both: Vec<(f32, f32)> = a
        .iter()
        .zip(&b)
        .filter_map(|(x, y)| Some(((*x)?, (*y)?)))
        .collect();
    let agree = both.iter().filter(|(x, y)| (x - y).abs() < 0.2).count();
    let share = agree as f64 / both.len() as f64;
    eprintln!(
        "canvas fixed to the screen: {agree} of {} pixels agree ({share:.2})",
        both.len()
    );
    assert!(both.len() > 5_000 && share > 0.7, "{share}");
}

#[test]
fn a_16384_pixel_wide_frame_with_the_canvas_renders() {
    let mut s = with(Effect::Canvas, |_| {});
    s.effects.set(Effect::Impasto, true);
    s.width = 16384;
    s.height = 24;
    s.cell = 8;
    let mesh = Builtin::Plane.mesh().prepare().unwrap();
    let handle = renderer().upload_mesh(&mesh).unwrap();
    let camera = OrbitCamera::fit(&mesh.bounds, 0.0, 0.0, 35.0, 16384.0 / 24.0);
    let objects = [Object::new(&handle)];
    match renderer().render_frame(&Frame::orbit(&objects, &camera, &s), Readback::ALL) {
        Ok(f) => {
            common::assert_finite("16384 wide", f.strokes.as_ref().unwrap());
            assert!(f.args.instance_count > 0);
            assert_eq!(f.image.width(), 16384);
        }
        // A device whose textures stop short of 16384 says so, naming the size.
        Err(e) => assert!(format!("{e:#}").contains("16384"), "{e:#}"),
    }
}

/// A renderer on wgpu's own adapter whose device allows only `attachments` colour attachments.
fn renderer_with_attachments(attachments: u32) -> painterly::Renderer {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends: wgpu::Backends::PRIMARY,
        ..wgpu::InstanceDescriptor::new_without_display_handle_from_env()
    });
    let adapter = pollster::block_on(instance.request_adapter(&Default::default()))
        .expect("a GPU adapter (install mesa-vulkan-drivers)");
    let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
        label: Some("painterly.test.narrow_device"),
        required_features: wgpu::Features::empty(),
        required_limits: wgpu::Limits {
            max_color_attachments: attachments,
            ..adapter.limits()
        },
        ..Default::default()
    }))
    .expect("a device with fewer colour attachments");
    painterly::Renderer::new(&device, &queue)
}

/// The underpainting is the same picture whichever pass paints it: the G-buffer pass, which
/// writes it into the canvas beside its own colour, or, on a device whose colour attachments
/// leave no room for the canvas there, the paint pass's full-screen triangle.
#[test]
fn the_underpainting_is_the_same_whichever_pass_paints_it() {
    use painterly::render::core::{formats::CANVAS_FORMAT, targets as gbuffer};
    use painterly::settings::effects::GBufferVariant;
    // The G-buffer's colour and direction take both of its attachments.
    let narrow = renderer_with_attachments(2);
    let wide = renderer();
    let base = RenderSettings {
        width: 320,
        height: 200,
        ..RenderSettings::default()
    };
    let variant = GBufferVariant::of(&base.effects, &base.accuracy);
    assert!(gbuffer::underpaint_fits(
        &variant,
        CANVAS_FORMAT,
        &wide.gpu.device.limits()
    ));
    assert!(!gbuffer::underpaint_fits(
        &variant,
        CANVAS_FORMAT,
        &narrow.gpu.device.limits()
    ));
    type Change = fn(&mut RenderSettings);
    let cases: [(&str, Change); 4] = [
        ("default", |_| {}),
        ("impasto", |s| s.effects.impasto = true),
        ("bleed 0", |s| s.style.bleed = 0.0),
        ("vertex pipeline", |s| {
            s.pipeline = painterly::settings::Pipeline::Vertex
        }),
    ];
    for (name, change) in cases {
        let mut s = base.clone();
        change(&mut s);
        let scene = common::builtin_scene_from(Builtin::Knot, &s, 20.0, 15.0);
        let drawn = narrow.render(&scene, &s, Readback::default()).unwrap();
        let written = wide.render(&scene, &s, Readback::default()).unwrap();
        let (differ, _, _) = compare(&drawn, &written);
        assert_eq!(
            differ, 0,
            "{name}: pixels differ between the two underpaintings"
        );
        // And the underpainting is there: without it the background shows between strokes.
        s.effects.underpainting = false;
        let bare = wide.render(&scene, &s, Readback::default()).unwrap();
        let (bare_differ, _, _) = compare(&bare, &written);
        assert!(
            bare_differ > 1000,
            "{name}: only {bare_differ} pixels show the underpainting"
        );
    }
}
