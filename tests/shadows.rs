//! Cast shadows (the `shadows` effect): a sphere over a floor shades the floor where a ray
//! towards the light meets the sphere, as an independent ray test finds it; the hard cases
//! (light parallel to the floor, a single convex object, a light at the scene's centre) stay
//! finite and change nothing they should not; with the effect off nothing of it is built.

mod common;

use glam::{Mat4, Vec3, Vec4};
use painterly::scene::Scene;
use painterly::settings::scene_file::SceneSpec;
use painterly::{FrameOutput, Readback, RenderSettings};

const W: u32 = 240;
const H: u32 = 180;

/// A unit sphere at the origin over a floor at y = -1.6 (one object each: the sphere is
/// object 1, the floor 2), or the sphere alone.
fn still_life(floor: bool) -> (Scene, RenderSettings) {
    let mut text = String::from(
        "[model]\nbuiltin = \"sphere\"\n[camera]\nyaw = 25.0\npitch = 35.0\n[image]\nwidth = 240\nheight = 180\n",
    );
    if floor {
        text += "[[object]]\nbuiltin = \"plane\"\ntranslation = [0.0, -1.6, 0.0]\nrotation = [-90.0, 0.0, 0.0]\nscale = [5.0, 5.0, 1.0]\n";
    }
    let spec = SceneSpec::parse(&text, "shadows.toml", std::path::Path::new(".")).unwrap();
    let (scene, _) = spec.build().unwrap();
    (scene, spec.settings)
}

/// `s` lit from the world direction `towards` (seen from the scene's camera), shadows on or off.
fn lit(scene: &Scene, s: &RenderSettings, towards: Vec3, shadows: bool) -> RenderSettings {
    let mut s = s.clone();
    s.light_dir = scene.camera.view().transform_vector3(towards.normalize());
    s.effects.shadows = shadows;
    s
}

fn render(scene: &Scene, s: &RenderSettings) -> FrameOutput {
    common::renderer().render(scene, s, Readback::ALL).unwrap()
}

/// The largest channel difference of each pixel's G-buffer colour, in 8-bit levels.
fn level_diff(a: &FrameOutput, b: &FrameOutput) -> Vec<f32> {
    let (a, b) = (a.gbuffer.as_ref().unwrap(), b.gbuffer.as_ref().unwrap());
    a.color
        .iter()
        .zip(&b.color)
        .map(|(x, y)| {
            (0..3)
                .map(|c| (x[c] - y[c]).abs() * 255.0)
                .fold(0.0, f32::max)
        })
        .collect()
}

#[test]
fn the_floor_is_shaded_where_a_ray_to_the_light_meets_the_sphere() {
    let (scene, s) = still_life(true);
    let towards = Vec3::new(-1.0, 0.9, -0.6).normalize();
    let on = render(&scene, &lit(&scene, &s, towards, true));
    let off = render(&scene, &lit(&scene, &s, towards, false));
    let g = on.gbuffer.as_ref().unwrap();
    let diff = level_diff(&on, &off);
    let inverse = (scene.camera.projection(W as f32 / H as f32) * scene.camera.view()).inverse();
    let (mut floor, mut agree, mut shadowed) = (0, 0, 0);
    for (i, &object) in g.object.iter().enumerate() {
        if object != 2 {
            continue;
        }
        let (x, y) = ((i as u32 % W) as f32 + 0.5, (i as u32 / W) as f32 + 0.5);
        let ndc = Vec4::new(
            x / W as f32 * 2.0 - 1.0,
            1.0 - y / H as f32 * 2.0,
            g.depth[i],
            1.0,
        );
        let p = inverse * ndc;
        let p = p.truncate() / p.w;
        // The ray p + t towards meets the unit sphere at the origin for some t > 0.
        let b = p.dot(towards);
        let c = p.length_squared() - 1.0;
        let hit = b * b - c > 0.0 && -b + (b * b - c).sqrt() > 0.0;
        let dark = diff[i] > 20.0;
        floor += 1;
        shadowed += hit as usize;
        agree += (hit == dark) as usize;
    }
    let share = agree as f64 / floor as f64;
    println!(
        "floor pixels: {floor}, in the sphere's shadow by the ray test: {shadowed}; the G-buffer agrees on {agree} ({:.2} %)",
        100.0 * share
    );
    assert!(floor > 8_000 && shadowed > 400, "{floor} {shadowed}");
    assert!(share > 0.98, "{share}");
    // The painting shows it too: the strokes carry the shadow.
    assert_ne!(on.image.as_raw(), off.image.as_raw());
}

#[test]
fn a_light_parallel_to_the_floor_and_a_lone_sphere_change_nothing_they_should_not() {
    // Grazing the floor: the floor's two tones agree, so its shadow cannot show (nor acne).
    let (scene, s) = still_life(true);
    let grazing = Vec3::new(1.0, 0.0, 0.3);
    let on = render(&scene, &lit(&scene, &s, grazing, true));
    let off = render(&scene, &lit(&scene, &s, grazing, false));
    let g = on.gbuffer.as_ref().unwrap();
    assert!(g.color.iter().flatten().all(|c| c.is_finite()));
    let diff = level_diff(&on, &off);
    let worst_floor = g
        .object
        .iter()
        .zip(&diff)
        .filter(|(o, _)| **o == 2)
        .map(|(_, d)| *d)
        .fold(0.0, f32::max);
    println!("light along the floor: the floor's worst change {worst_floor:.2} levels");
    assert!(worst_floor <= 1.0, "{worst_floor}");
    // A lone convex object casts on nothing: at most its terminator's filter edge changes.
    let (alone, s) = still_life(false);
    let towards = Vec3::new(-0.3, 0.8, 0.5);
    let on = render(&alone, &lit(&alone, &s, towards, true));
    let off = render(&alone, &lit(&alone, &s, towards, false));
    let diff = level_diff(&on, &off);
    let changed = diff.iter().filter(|d| **d > 2.0).count();
    println!(
        "a lone sphere: {changed} of {} pixels change by more than 2 levels",
        diff.len()
    );
    assert!(changed * 200 < diff.len(), "{changed}");
}

#[test]
fn a_light_at_the_scenes_centre_and_off_costs_nothing() {
    use painterly::scene::mesh::gltf::{FileLight, FileLightKind};
    // A point light inside the bounds, at their centre: no direction towards it, +z instead.
    let inside = FileLight {
        name: "inside".into(),
        kind: FileLightKind::Point,
        position: Vec3::new(0.5, 0.5, 0.5),
        direction: -Vec3::Z,
    };
    assert_eq!(inside.towards(Vec3::splat(0.5)), Vec3::Z);
    // An empty scene's box and a zero light give a usable uniform, not NaN.
    let u = painterly::frame::layout::shadow_uniforms(
        Vec3::splat(f32::INFINITY),
        Vec3::splat(f32::NEG_INFINITY),
        Vec3::ZERO,
    );
    assert!(Mat4::from_cols_array_2d(&u.light_view_proj).is_finite());
    // Off, the frame has no shadow pass, and its picture is the one without any shadow code.
    let (scene, s) = still_life(true);
    let f = render(&scene, &s);
    assert!(!f.timings.to_string().contains("shadow"), "{}", f.timings);
    let on = render(&scene, &lit(&scene, &s, Vec3::Y, true));
    assert!(on.timings.to_string().contains("shadow") || !f.timings.to_string().contains("GPU"));
}
