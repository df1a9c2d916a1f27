//! Styles per object and per material: `strokes.density` thins (and on the surface anchor
//! thickens) each object's strokes, density 0 leaves an object Gooch-shaded, `brush.opacity`
//! reaches each stroke's alpha, both GPU = CPU twin; a glTF file's materials carry their own
//! styles (`extras.painterly`, or a scene file's `[[material]]`, which give the same strokes);
//! bad styles are errors that name the file, the material and the key; a frame without styles
//! compiles none of their code.

mod common;

use std::collections::HashMap;

use common::renderer;
use glam::{Mat4, Vec3};
use painterly::cpu::generate::owner;
use painterly::cpu::surface::{SurfaceObject, strokes as surface_strokes};
use painterly::render::{Frame, MeshHandle, Object};
use painterly::scene::camera::OrbitCamera;
use painterly::scene::mesh::PreparedMesh;
use painterly::scene::mesh::shapes::Builtin;
use painterly::settings::effects::Anchor;
use painterly::{FrameOutput, Readback, RenderSettings, StrokeStyle};

/// The densities of the three planes, left to right.
const DENSITIES: [f32; 3] = [1.0, 0.5, 0.0];

fn settings(anchor: Anchor) -> RenderSettings {
    let mut s = RenderSettings {
        width: 360,
        height: 120,
        cell: 3,
        anchor,
        seeds: 200_000,
        bleed: 0.0,
        ..RenderSettings::default()
    };
    s.effects.lod_fade = false;
    s
}

struct Planes {
    mesh: PreparedMesh,
    handle: MeshHandle,
    camera: OrbitCamera,
}

fn planes() -> Planes {
    let mesh = Builtin::Plane.mesh().prepare().unwrap();
    let handle = renderer().upload_mesh(&mesh).unwrap();
    let shift = |x: f32| {
        mesh.bounds
            .transformed(&Mat4::from_translation(Vec3::X * x))
    };
    let bounds = shift(-2.3).union(&shift(2.3));
    let camera = OrbitCamera::fit(&bounds, 0.0, 0.0, 35.0, 3.0);
    Planes {
        mesh,
        handle,
        camera,
    }
}

/// Three planes side by side, each in its own style: `style(k)` for plane k.
fn render(p: &Planes, s: &RenderSettings, style: impl Fn(usize) -> StrokeStyle) -> FrameOutput {
    let objects: Vec<Object> = (0..3)
        .map(|k| {
            Object::new(&p.handle)
                .with_transform(Mat4::from_translation(Vec3::X * (k as f32 - 1.0) * 2.3))
                .with_style(style(k))
        })
        .collect();
    renderer()
        .render_frame(&Frame::orbit(&objects, &p.camera, s), Readback::ALL)
        .expect("three planes render")
}

fn dense(s: &RenderSettings, density: f32) -> StrokeStyle {
    StrokeStyle {
        density,
        ..s.style.clone()
    }
}

/// Strokes whose centre lies on each object, and each object's pixels.
fn per_object(f: &FrameOutput) -> ([usize; 3], [usize; 3]) {
    let g = f.gbuffer.as_ref().unwrap();
    let mut strokes = [0; 3];
    for st in f.strokes.as_ref().unwrap() {
        let o = owner(g, (st.center[0] as u32, st.center[1] as u32));
        assert!(
            o >= 1,
            "a stroke centre on the background at {:?}",
            st.center
        );
        strokes[o as usize - 1] += 1;
    }
    let mut pixels = [0; 3];
    for &o in &g.object {
        if o > 0 {
            pixels[o as usize - 1] += 1;
        }
    }
    (strokes, pixels)
}

/// Each object's strokes per pixel over the first's: its density, within 10 %; none on a
/// density-0 object, whose pixels keep the G-buffer's Gooch colour exactly (bleed 0 keeps
/// the others' strokes off it).
fn check_densities(label: &str, f: &FrameOutput, densities: [f32; 3]) {
    let (strokes, pixels) = per_object(f);
    eprintln!("{label}: strokes {strokes:?} over pixels {pixels:?}");
    let rate = |k: usize| strokes[k] as f64 / pixels[k] as f64;
    assert!(strokes[0] > 500, "{label}: {strokes:?}");
    for k in 1..3 {
        let want = f64::from(densities[k] / densities[0]);
        let got = rate(k) / rate(0);
        assert!(
            (got - want).abs() <= 0.1 * want.max(0.0) + f64::EPSILON,
            "{label}: object {} has {got:.3} of the first's strokes per pixel, not {want}",
            k + 1
        );
    }
    let g = f.gbuffer.as_ref().unwrap();
    for (k, d) in densities.iter().enumerate() {
        if *d > 0.0 {
            continue;
        }
        assert_eq!(strokes[k], 0, "{label}: strokes on the strokes-off object");
        let mut checked = 0;
        for (i, &o) in g.object.iter().enumerate() {
            if o as usize == k + 1 {
                let (x, y) = (i as u32 % g.width, i as u32 / g.width);
                let want = g.color[i].map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as i32);
                let got = f.image.get_pixel(x, y).0.map(i32::from);
                assert!(
                    (0..3).all(|c| (got[c] - want[c]).abs() <= 1),
                    "{label}: the strokes-off object's pixel ({x}, {y}) is {got:?}, its Gooch colour {want:?}"
                );
                checked += 1;
            }
        }
        assert!(checked > 1000, "{label}: {checked} pixels checked");
    }
}

#[test]
fn screen_density_thins_each_objects_strokes_and_0_leaves_it_gooch() {
    let p = planes();
    let s = settings(Anchor::Screen);
    let f = render(&p, &s, |k| dense(&s, DENSITIES[k]));
    let v = f.generate.unwrap();
    assert!(v.density && v.object_ids && !v.opacity, "{v:?}");
    common::check_against_cpu("screen densities", &f);
    check_densities("screen", &f, DENSITIES);
}

/// The CPU twin of a surface frame of the planes, against the GPU's strokes by id.
fn check_surface_twin(label: &str, p: &Planes, s: &RenderSettings, f: &FrameOutput) {
    let seeds = p
        .handle
        .seeds(&renderer().gpu.device, s.seeds, s.seed, None)
        .unwrap()
        .0;
    let objects: Vec<SurfaceObject> = f
        .surface
        .iter()
        .zip(&f.surface_runs)
        .map(|(&params, runs)| SurfaceObject {
            seeds: &seeds.set.seeds,
            vertices: &p.mesh.vertices,
            indices: &p.mesh.indices,
            params,
            runs,
        })
        .collect();
    let v = f.generate.unwrap();
    let (cpu, _) = surface_strokes(
        &f.params,
        &v,
        f.gbuffer.as_ref().unwrap(),
        &f.styles,
        &objects,
    );
    let by_id = |l: &[painterly::frame::types::Stroke]| -> HashMap<u32, u32> {
        l.iter().map(|s| (s.id, s.color)).collect()
    };
    let (a, b) = (by_id(f.strokes.as_ref().unwrap()), by_id(&cpu));
    let differ = a.iter().filter(|(k, c)| b.get(k) != Some(c)).count()
        + b.keys().filter(|k| !a.contains_key(k)).count();
    assert!(
        differ as f64 <= 0.005 * a.len() as f64,
        "{label}: {differ} of {} strokes differ from the CPU twin",
        a.len()
    );
}

#[test]
fn surface_density_thins_and_thickens_seeds_with_no_shader_code() {
    let p = planes();
    let s = settings(Anchor::Surface);
    let densities = [1.0, 2.0, 0.0];
    let f = render(&p, &s, |k| dense(&s, densities[k]));
    let v = f.generate.unwrap();
    // The seeds' threshold carries the density: no DENSITY code on this anchor.
    assert!(!v.density && v.object_ids, "{v:?}");
    assert!(!v.defines().contains(&"DENSITY"));
    check_surface_twin("surface densities", &p, &s, &f);
    check_densities("surface", &f, densities);
    // The same objects at densities 1, 0.5 and 0.
    let f = render(&p, &s, |k| dense(&s, DENSITIES[k]));
    check_densities("surface, thinned", &f, DENSITIES);
}

#[test]
fn opacity_reaches_each_strokes_alpha_on_both_anchors() {
    let p = planes();
    for anchor in [Anchor::Screen, Anchor::Surface] {
        let s = settings(anchor);
        let opacity = [1.0, 0.5, 0.25];
        let f = render(&p, &s, |k| StrokeStyle {
            opacity: opacity[k],
            ..s.style.clone()
        });
        let v = f.generate.unwrap();
        assert!(v.opacity && !v.density, "{v:?}");
        let g = f.gbuffer.as_ref().unwrap();
        let mut seen = [0; 3];
        for st in f.strokes.as_ref().unwrap() {
            let o = owner(g, (st.center[0] as u32, st.center[1] as u32)) as usize - 1;
            let want = (255.0 * opacity[o]).round_ties_even() as u32;
            assert_eq!(
                st.color >> 24,
                want,
                "{anchor:?}: object {}'s stroke alpha",
                o + 1
            );
            seen[o] += 1;
        }
        assert!(seen.iter().all(|&n| n > 500), "{anchor:?}: {seen:?}");
        if anchor == Anchor::Screen {
            common::check_against_cpu("screen opacity", &f);
        } else {
            check_surface_twin("surface opacity", &p, &s, &f);
        }
    }
}

#[test]
fn a_frame_without_styles_compiles_none_of_their_code() {
    let p = planes();
    for anchor in [Anchor::Screen, Anchor::Surface] {
        let s = settings(anchor);
        let f = render(&p, &s, |_| s.style.clone());
        let v = f.generate.unwrap();
        assert!(!v.density && !v.opacity, "{anchor:?}: {v:?}");
        let src = painterly::render::passes::generate::source(&v);
        assert!(
            !src.contains("density_draw(") && !src.contains(").opacity"),
            "{anchor:?}: the module holds style code"
        );
    }
    // A lone object's style is the frame's own uniform.
    let s = settings(Anchor::Screen);
    let objects = [Object::new(&p.handle).with_style(dense(&s, 0.5))];
    let f = renderer()
        .render_frame(&Frame::orbit(&objects, &p.camera, &s), Readback::ALL)
        .unwrap();
    assert_eq!(f.params.style.density, 0.5);
    assert!(f.generate.is_some_and(|v| v.density && !v.object_ids));
    common::check_against_cpu("a lone object at density 0.5", &f);
}
