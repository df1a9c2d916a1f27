//! Numerically hard frames: extreme depths, fields of view, scales, winding and raster sizes.
//! Each must render, keep every stroke attribute finite and agree with the CPU twin.

mod common;

use common::*;
use glam::Vec3;
use painterly::scene::mesh::shapes::{self, Builtin};
use painterly::{RenderSettings, Scene};

fn sphere(s: &RenderSettings) -> Scene {
    builtin_scene(Builtin::Sphere, s)
}

#[test]
fn depth_extremes_and_fields_of_view() {
    let s = settings(160, 120, 1);
    let mut inside = sphere(&s);
    inside.camera.distance = 0.3 * inside.camera.radius; // the camera inside the mesh
    let f = render(&inside, &s);
    assert!(
        f.args.instance_count as usize > f.layout.candidates as usize / 2,
        "inside: the sphere fills the view"
    );
    check_against_cpu("camera inside", &f);

    let mut touching = sphere(&s);
    touching.camera.distance = touching.camera.radius * 1.02; // the near plane grazes the sphere
    check_against_cpu("near plane", &render(&touching, &s));

    // Clip planes set for a sphere a third the size: the near plane cuts the front of the model
    // and the far plane its back, so the object touches both.
    let mut clipped = sphere(&s);
    clipped.camera.radius *= 0.3;
    let d = clipped.camera.depth_range();
    let f = render(&clipped, &s);
    let depths: Vec<f32> = f
        .gbuffer
        .as_ref()
        .unwrap()
        .depth
        .iter()
        .copied()
        .filter(|&z| z < 1.0)
        .collect();
    assert!(
        depths.iter().any(|&z| z < 0.01) && depths.iter().any(|&z| z > 0.99),
        "near {} far {}",
        d.near,
        d.far
    );
    check_against_cpu("near and far planes cut the model", &f);

    for fov in [0.5, 170.0] {
        let mut scene = sphere(&s);
        scene.camera.fov_y_deg = fov;
        check_against_cpu(&format!("fov {fov}"), &render(&scene, &s));
    }
}

#[test]
fn model_scale_does_not_change_the_picture_much() {
    let s = settings(160, 120, 2);
    let unit = render(&sphere(&s), &s);
    for scale in [1e6f32, 1e-6] {
        let mut mesh = shapes::uv_sphere(96, 48);
        mesh.positions.iter_mut().for_each(|p| *p *= scale);
        let (yaw, pitch) = Builtin::Sphere.view();
        let scene = Scene::fitted(mesh.prepare().unwrap(), yaw, pitch, 160.0 / 120.0);
        let f = render(&scene, &s);
        check_against_cpu(&format!("scale {scale}"), &f);
        let (a, b) = (
            unit.args.instance_count as f32,
            f.args.instance_count as f32,
        );
        assert!(
            (a - b).abs() <= 0.02 * a,
            "scale {scale}: {b} strokes against {a} at unit scale"
        );
    }
}

#[test]
fn reversed_winding_renders_the_same_picture() {
    let s = settings(160, 120, 3);
    let mut mesh = shapes::uv_sphere(48, 24);
    mesh.normals.clear(); // normals come from the winding
    let mut reversed = mesh.clone();
    reversed
        .indices
        .chunks_exact_mut(3)
        .for_each(|t| t.swap(1, 2));
    let a = render(
        &Scene::fitted(mesh.prepare().unwrap(), 0.0, 0.0, 4.0 / 3.0),
        &s,
    );
    let b = render(
        &Scene::fitted(reversed.prepare().unwrap(), 0.0, 0.0, 4.0 / 3.0),
        &s,
    );
    check_against_cpu("reversed winding", &b);
    assert_eq!(a.image.as_raw(), b.image.as_raw());
}

#[test]
fn winding_against_the_files_normals_is_rewound() {
    // The file's own normals point out but every triangle winds clockwise around them: each
    // is rewound on load, so the picture is the correctly wound mesh's (not shaded from inside).
    let s = settings(160, 120, 3);
    let mesh = shapes::uv_sphere(48, 24);
    let mut reversed = mesh.clone();
    reversed
        .indices
        .chunks_exact_mut(3)
        .for_each(|t| t.swap(1, 2));
    let prepared = reversed.prepare().unwrap();
    let triangles = mesh.indices.len() / 3;
    // All but the poles' degenerate triangles, which have no winding.
    assert!(
        prepared.rewound + 2 * 48 >= triangles && prepared.rewound <= triangles,
        "{} of {triangles} rewound",
        prepared.rewound
    );
    let a = render(
        &Scene::fitted(mesh.prepare().unwrap(), 0.0, 0.0, 4.0 / 3.0),
        &s,
    );
    let b = render(&Scene::fitted(prepared, 0.0, 0.0, 4.0 / 3.0), &s);
    assert_eq!(a.image.as_raw(), b.image.as_raw());
}

#[test]
fn raster_extremes() {
    let scene_for = |s: &RenderSettings| sphere(s);
    let one = settings(1, 1, 1);
    let f = render(&scene_for(&one), &one);
    assert_eq!(
        (f.image.width(), f.image.height(), f.layout.candidates),
        (1, 1, 1)
    );
    check_against_cpu("1x1", &f);

    let wide = settings(1600, 100, 1);
    check_against_cpu("16:1", &render(&scene_for(&wide), &wide));

    let mut single = settings(160, 120, 1);
    single.cell = 1000; // one cell covers the whole image
    // Its one sample lands anywhere in the image, so over seeds it hits the object about as
    // often as the object covers the image.
    let mut hits = 0;
    for seed in 1..=40 {
        single.seed = seed;
        let f = render(&scene_for(&single), &single);
        assert_eq!(f.layout.candidates, 1);
        check_against_cpu("one cell", &f);
        hits += f.args.instance_count;
    }
    assert!(
        (5..=35).contains(&hits),
        "{hits} of 40 single-cell samples hit the sphere"
    );

    let mut finest = settings(160, 120, 1);
    finest.cell = 1; // one candidate per pixel, the finest grid there is
    let f = render(&scene_for(&finest), &finest);
    assert_eq!(f.layout.candidates, 160 * 120);
    check_against_cpu("cell 1", &f);

    let max = renderer().gpu.limits.max_texture_dimension_2d;
    let edge = settings(max, 1, 1);
    check_against_cpu("maximum width", &render(&scene_for(&edge), &edge));
    let over = settings(max + 1, 1, 1);
    let err = renderer()
        .render(&scene_for(&over), &over, Default::default())
        .err()
        .expect("too wide");
    assert!(err.to_string().contains("maximum texture size"), "{err}");
}

#[test]
fn a_light_from_behind_and_a_background_equal_to_the_object_colour_still_reject_nothing_wrong() {
    // Coverage, not colour, rejects the background: a background identical to the Gooch colour
    // changes no count.
    let s = settings(160, 120, 4);
    let plain = render(&sphere(&s), &s);
    let mut same = s.clone();
    same.background = Vec3::new(
        plain.image.get_pixel(80, 60)[0] as f32 / 255.0,
        plain.image.get_pixel(80, 60)[1] as f32 / 255.0,
        plain.image.get_pixel(80, 60)[2] as f32 / 255.0,
    );
    same.light_dir = Vec3::new(0.0, 0.0, -1.0);
    let f = render(&sphere(&same), &same);
    assert_eq!(f.args.instance_count, plain.args.instance_count);
    check_against_cpu("background = object", &f);
}
