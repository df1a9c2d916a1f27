//! The embedding API as a program outside the crate uses it: its own texture as the target,
//! its own encoder, meshes uploaded once, several objects with their own transforms and
//! colours; the upload counters; and the two examples.

mod common;

use common::renderer;
use glam::{Mat4, Vec3};
use painterly::gpu::read_rgba8;
use painterly::render::{Frame, MeshHandle, Object, Target};
use painterly::scene::camera::{Camera, OrbitCamera, project};
use painterly::scene::mesh::shapes::uv_sphere;
use painterly::settings::effects::Effects;
use painterly::{Readback, RenderSettings};

const W: u32 = 320;
const H: u32 = 200;

fn sphere() -> MeshHandle {
    renderer()
        .upload_mesh(&uv_sphere(48, 24).prepare().unwrap())
        .unwrap()
}

fn camera() -> Camera {
    OrbitCamera {
        target: Vec3::ZERO,
        distance: 6.0,
        yaw_deg: 0.0,
        pitch_deg: 0.0,
        fov_y_deg: 35.0,
        radius: 3.0,
    }
    .camera(W as f32 / H as f32)
}

/// The screen grid: its one uniform that follows the view is the frame's (the surface anchor
/// also writes each object's projection and run table).
fn settings() -> RenderSettings {
    RenderSettings {
        width: W,
        height: H,
        cell: 3,
        anchor: painterly::settings::effects::Anchor::Screen,
        effects: Effects {
            color_variance: false,
            ..Effects::default()
        },
        ..RenderSettings::default()
    }
}

/// A texture the caller owns: painterly paints into it, the caller reads it back.
fn caller_texture(format: wgpu::TextureFormat) -> wgpu::Texture {
    renderer()
        .gpu
        .device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("caller.target"),
            size: wgpu::Extent3d {
                width: W,
                height: H,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        })
}

/// Encodes `frame` into a new caller texture with the caller's encoder, submits, reads back.
fn paint_into_caller_texture(format: wgpu::TextureFormat, frame: &Frame) -> image::RgbaImage {
    let gpu = &renderer().gpu;
    let texture = caller_texture(format);
    let view = texture.create_view(&Default::default());
    let mut encoder = gpu
        .device
        .create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("caller.encoder"),
        });
    renderer()
        .encode(&mut encoder, &Target::new(&texture, &view), frame)
        .unwrap();
    gpu.queue.submit([encoder.finish()]);
    read_rgba8(gpu, &texture).unwrap()
}

fn mean_rgb(img: &image::RgbaImage, cx: f32, cy: f32, r: f32) -> Vec3 {
    let (mut sum, mut n) = (Vec3::ZERO, 0.0);
    for y in (cy - r) as u32..=(cy + r) as u32 {
        for x in (cx - r) as u32..=(cx + r) as u32 {
            let p = img.get_pixel(x, y).0;
            sum += Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) / 255.0;
            n += 1.0;
        }
    }
    sum / n
}

#[test]
fn two_objects_with_their_own_transforms_and_colours_paint_a_callers_texture() {
    let mesh = sphere();
    let (left_at, right_at) = (Vec3::new(-1.4, 0.0, 0.0), Vec3::new(1.4, 0.0, 0.0));
    let (red, blue) = (Vec3::new(0.9, 0.1, 0.1), Vec3::new(0.1, 0.15, 0.9));
    let objects = [
        Object::new(&mesh)
            .with_transform(Mat4::from_translation(left_at) * Mat4::from_scale(Vec3::splat(0.8)))
            .with_color(red),
        Object::new(&mesh)
            .with_transform(Mat4::from_translation(right_at) * Mat4::from_scale(Vec3::splat(0.5)))
            .with_color(blue),
    ];
    let s = settings();
    let frame = Frame {
        camera: camera(),
        objects: &objects,
        settings: &s,
    };
    let img = paint_into_caller_texture(wgpu::TextureFormat::Rgba8Unorm, &frame);

    // Where each sphere lands and how large, from the camera matrices on the CPU.
    let vp = camera().view_projection();
    let at = |p: Vec3| project(&vp, (W as f32, H as f32), p).unwrap().0;
    let bg = s.background * 255.0;
    let is_background = |x: f32, y: f32| {
        let p = img.get_pixel(x as u32, y as u32).0;
        (Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) - bg)
            .abs()
            .max_element()
            <= 1.0
    };
    for (name, centre, radius, kd) in [("left", left_at, 0.8, red), ("right", right_at, 0.5, blue)]
    {
        let [cx, cy] = at(centre);
        let edge = at(centre + Vec3::new(radius, 0.0, 0.0))[0];
        let r_px = (edge - cx).abs();
        // Painted at its centre, in its own colour: red dominates the red ball, blue the blue.
        let m = mean_rgb(&img, cx, cy, 0.3 * r_px);
        let own = if kd.x > kd.z { m.x - m.z } else { m.z - m.x };
        assert!(own > 0.15, "{name} object at ({cx:.0}, {cy:.0}): mean {m}");
        assert!(!is_background(cx, cy), "{name} object centre is background");
        // Nothing of it (no stroke either) far outside its projected silhouette.
        for dy in [-1.0, 1.0] {
            let y = cy + dy * 1.6 * r_px;
            if (0.0..H as f32).contains(&y) {
                assert!(is_background(cx, y), "{name}: paint at ({cx:.0}, {y:.0})");
            }
        }
        // Its size on screen follows its transform's scale: covered out to 80 % of the
        // projected radius along the horizontal through the centre, on both sides.
        for dx in [-0.8, 0.8] {
            assert!(
                !is_background(cx + dx * r_px, cy),
                "{name}: background inside its silhouette at dx {dx}"
            );
        }
    }
    // Between the two: background.
    let mid = at(Vec3::ZERO);
    assert!(is_background(mid[0], mid[1]), "paint between the objects");

    // A BGRA target holds the same picture.
    let bgra = paint_into_caller_texture(wgpu::TextureFormat::Bgra8Unorm, &frame);
    assert_eq!(bgra, img, "Bgra8Unorm target differs from Rgba8Unorm");
}

#[test]
fn a_second_frame_of_an_unchanged_scene_uploads_nothing() {
    // A renderer of its own (on the shared device), so that other tests' frames do not count.
    let r = &painterly::Renderer::from_gpu(renderer().gpu.clone());
    let before = r.upload_stats();
    let mesh = r
        .upload_mesh(&uv_sphere(48, 24).prepare().unwrap())
        .unwrap();
    let after_upload = r.upload_stats();
    assert_eq!(after_upload.meshes - before.meshes, 1);
    assert_eq!(after_upload.mesh_bytes - before.mesh_bytes, mesh.bytes());
    let objects = [Object::new(&mesh)];
    let s = settings();
    let mut frame = Frame {
        camera: camera(),
        objects: &objects,
        settings: &s,
    };
    let first = r.render_frame(&frame, Readback::default()).unwrap();
    let one = r.upload_stats();
    let second = r.render_frame(&frame, Readback::default()).unwrap();
    let two = r.upload_stats();
    assert_eq!(
        two.mesh_bytes, after_upload.mesh_bytes,
        "a frame uploaded mesh data"
    );
    assert_eq!(
        two.uniform_bytes, one.uniform_bytes,
        "an unchanged frame rewrote its uniforms"
    );
    assert_eq!(first.image, second.image);
    // A new camera writes the frame uniform and Generate's (the depth range moves), nothing else.
    frame.camera.view = Mat4::from_rotation_y(0.1) * frame.camera.view;
    r.render_frame(&frame, Readback::NONE).unwrap();
    let three = r.upload_stats();
    assert_eq!(three.mesh_bytes, after_upload.mesh_bytes);
    assert_eq!(
        three.uniform_bytes - two.uniform_bytes,
        size_of::<painterly::frame::types::FrameUniforms>() as u64,
        "only the frame uniform changes with the view"
    );
}

#[test]
fn bad_targets_and_cameras_are_errors() {
    let mesh = sphere();
    let objects = [Object::new(&mesh)];
    let s = settings();
    let gpu = &renderer().gpu;
    let texture = caller_texture(wgpu::TextureFormat::Rgba16Float);
    let view = texture.create_view(&Default::default());
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    let frame = Frame {
        camera: camera(),
        objects: &objects,
        settings: &s,
    };
    let e = renderer()
        .encode(&mut encoder, &Target::new(&texture, &view), &frame)
        .unwrap_err()
        .to_string();
    assert!(e.contains("Rgba16Float"), "{e}");
    let ortho = Frame {
        camera: Camera {
            projection: Mat4::orthographic_rh(-2.0, 2.0, -1.0, 1.0, 0.1, 20.0),
            ..camera()
        },
        ..frame.clone()
    };
    let e = renderer()
        .render_frame(&ortho, Readback::NONE)
        .err()
        .expect("an orthographic camera is refused")
        .to_string();
    assert!(e.contains("perspective"), "{e}");
    // An empty object list paints the background only.
    let none = Frame {
        objects: &[],
        ..frame
    };
    let f = renderer().render_frame(&none, Readback::default()).unwrap();
    assert_eq!(f.args.instance_count, 0);
    let bg = (s.background * 255.0).round();
    assert!(f.image.pixels().all(|p| {
        (Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32) - bg)
            .abs()
            .max_element()
            <= 1.0
    }));
}

/// `examples/headless.rs`, as built by `cargo test` beside this test, from an OBJ this test
/// writes to a PNG.
#[test]
fn the_headless_example_writes_a_png() {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().and_then(|d| d.parent()).unwrap();
    let example = dir.join("examples").join("headless");
    assert!(
        example.exists(),
        "{} is missing: `cargo test` builds the examples",
        example.display()
    );
    let tmp = tempfile::tempdir().unwrap();
    let obj = tmp.path().join("octahedron.obj");
    std::fs::write(
        &obj,
        "v 1 0 0\nv -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n\
         f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n",
    )
    .unwrap();
    let png = tmp.path().join("out.png");
    let out = std::process::Command::new(&example)
        .arg(&obj)
        .arg(&png)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&png).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (640, 480));
    let corner = *img.get_pixel(0, 0);
    let painted = img.pixels().filter(|p| **p != corner).count();
    assert!(painted > 640 * 480 / 20, "only {painted} pixels painted");
}
