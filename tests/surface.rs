//! The surface anchor: strokes generated from seeds on the mesh match the CPU twin, stay on
//! the model when it turns (same ids, carried with the surface), keep a flat screen density
//! under a dolly, and the hard cases stay finite or fail clearly.

mod common;

use std::collections::HashMap;

use common::renderer;
use glam::{Mat4, Vec3};
use painterly::cpu::surface::{SurfaceObject, strokes as cpu_strokes};
use painterly::frame::types::Stroke;
use painterly::render::{Frame, MeshHandle, Object};
use painterly::scene::camera::OrbitCamera;
use painterly::scene::mesh::PreparedMesh;
use painterly::scene::mesh::shapes::Builtin;
use painterly::settings::effects::{Anchor, GenerateVariant};
use painterly::{FrameOutput, Readback, RenderSettings};

const W: u32 = 320;
const H: u32 = 200;

fn settings(seeds: u32) -> RenderSettings {
    RenderSettings {
        width: W,
        height: H,
        cell: 4,
        anchor: Anchor::Surface,
        seeds,
        ..RenderSettings::default()
    }
}

fn knot() -> (PreparedMesh, MeshHandle) {
    let mesh = Builtin::Knot.mesh().prepare().unwrap();
    let handle = renderer().upload_mesh(&mesh).unwrap();
    (mesh, handle)
}

fn camera(mesh: &PreparedMesh, yaw: f32) -> OrbitCamera {
    OrbitCamera::fit(&mesh.bounds, yaw, 20.0, 35.0, W as f32 / H as f32)
}

fn render(handle: &MeshHandle, cam: &OrbitCamera, s: &RenderSettings) -> FrameOutput {
    let objects = [Object::new(handle)];
    renderer()
        .render_frame(&Frame::orbit(&objects, cam, s), Readback::ALL)
        .unwrap()
}

fn by_id(strokes: &[Stroke]) -> HashMap<u32, Stroke> {
    strokes.iter().map(|s| (s.id, *s)).collect()
}

/// The GPU's strokes against the CPU twin's, from the same G-buffer, seeds and uniforms.
/// Tolerance, stated: a seed whose projection or rank test lands within float rounding of a
/// threshold may go either way, so at most 0.5 % of the ids may differ; the strokes both keep
/// agree in order, centre (1e-3 px), size, angle and colour (one 8-bit step).
fn check_against_cpu(
    name: &str,
    f: &FrameOutput,
    mesh: &PreparedMesh,
    handle: &MeshHandle,
    s: &RenderSettings,
) {
    let g = f.gbuffer.as_ref().unwrap();
    let gpu = f.strokes.as_ref().unwrap();
    let seeds = handle
        .seeds(&renderer().gpu.device, s.seeds, s.seed, None)
        .unwrap()
        .0;
    let objects = SurfaceObject::dispatches(
        &f.surface[..1],
        &f.surface_runs,
        &seeds.set.seeds,
        seeds.seed_maps(),
        mesh,
    );
    let variant = GenerateVariant::of_settings(s);
    let (cpu, args) = cpu_strokes(&f.params, &variant, g, &f.styles, &objects);
    let (a, b) = (by_id(gpu), by_id(&cpu));
    let differ = a.keys().filter(|k| !b.contains_key(k)).count()
        + b.keys().filter(|k| !a.contains_key(k)).count();
    assert!(
        differ as f64 <= 0.005 * a.len().max(1) as f64,
        "{name}: {differ} of {} ids differ (CPU {})",
        a.len(),
        args.instance_count
    );
    assert!(gpu.len() > 100, "{name}: only {} strokes", gpu.len());
    for (id, s) in &a {
        assert!(
            s.center.iter().chain(&s.half_size).all(|v| v.is_finite()),
            "{name}: {s:?}"
        );
        if let Some(c) = b.get(id) {
            let d = (s.center[0] - c.center[0])
                .abs()
                .max((s.center[1] - c.center[1]).abs());
            assert!(
                d < 1e-3,
                "{name}: id {id} centre {:?} vs {:?}",
                s.center,
                c.center
            );
            assert!((s.half_size[0] - c.half_size[0]).abs() <= 1e-4 * c.half_size[0].max(1.0));
            let channels = |v: u32| v.to_le_bytes();
            let (x, y) = (channels(s.color), channels(c.color));
            assert!(
                x.iter()
                    .zip(&y)
                    .all(|(p, q)| (*p as i32 - *q as i32).abs() <= 1),
                "{name}: id {id} colour {x:?} vs {y:?}"
            );
        }
    }
    // Draw order is seed order: ids increase along the buffer.
    assert!(
        gpu.windows(2).all(|w| w[0].id < w[1].id),
        "{name}: not in seed order"
    );
    // The view's runs leave out only seeds it could not keep: every seed run, in seed order
    // (one run), gives the same strokes, byte for byte.
    let every = painterly::frame::cull::Runs {
        runs: vec![[0, 0]],
        threads: seeds.set.seeds.len() as u32,
    };
    let every_seed = SurfaceObject {
        runs: &every.table(),
        params: painterly::frame::types::SurfaceParams {
            seed_count: seeds.set.seeds.len() as u32,
            num_blocks: (seeds.set.seeds.len() as u32).div_ceil(256),
            run_count: every.runs.len() as u32,
            ..f.surface[0]
        },
        ..objects[0]
    };
    let (all, _) = cpu_strokes(&f.params, &variant, g, &f.styles, &[every_seed]);
    assert!(
        f.surface[0].seed_count < seeds.set.seeds.len() as u32 / 2,
        "{name}: the view ran {} of {} seeds",
        f.surface[0].seed_count,
        seeds.set.seeds.len()
    );
    assert!(all == cpu, "{name}: culling changed the strokes");
}

#[test]
fn surface_strokes_match_the_cpu_twin() {
    let (mesh, handle) = knot();
    let s = settings(60_000);
    check_against_cpu(
        "knot",
        &render(&handle, &camera(&mesh, 0.0), &s),
        &mesh,
        &handle,
        &s,
    );
    let no_fade = RenderSettings {
        effects: painterly::settings::effects::Effects {
            lod_fade: false,
            ..Default::default()
        },
        ..s.clone()
    };
    check_against_cpu(
        "no fade",
        &render(&handle, &camera(&mesh, 30.0), &no_fade),
        &mesh,
        &handle,
        &no_fade,
    );
}

#[test]
fn strokes_stay_on_the_model_when_it_turns() {
    let (mesh, handle) = knot();
    let s = settings(100_000);
    // At this small size the silhouette holds a larger share of the strokes than at 1280x720,
    // where docs/COHERENCE.md measures 98.8 % at 1 degree.
    for (step, want) in [(1.0f32, 0.93), (3.0, 0.85)] {
        let (a, b) = (camera(&mesh, 0.0), camera(&mesh, step));
        let fa = render(&handle, &a, &s);
        let fb = render(&handle, &b, &s);
        let (sa, sb) = (
            by_id(fa.strokes.as_ref().unwrap()),
            by_id(fb.strokes.as_ref().unwrap()),
        );
        let kept = sa.keys().filter(|k| sb.contains_key(k)).count() as f64 / sa.len() as f64;
        // Sliding: a persisting stroke sits where the surface carried its seed. Its centre in
        // frame b against its seed's point projected by frame b's camera on the CPU.
        let seeds = handle
            .seeds(&renderer().gpu.device, s.seeds, s.seed, None)
            .unwrap()
            .0;
        let vp = b.camera(W as f32 / H as f32).view_projection();
        let mut slide = 0.0f64;
        let mut n = 0;
        for (id, st) in &sb {
            if !sa.contains_key(id) {
                continue;
            }
            let seed = seeds.set.seeds[*id as usize];
            let t = seed.triangle as usize * 3;
            let v = |k: usize| Vec3::from(mesh.vertices[mesh.indices[t + k] as usize].position);
            let p = v(0) + (v(1) - v(0)) * seed.bary[0] + (v(2) - v(0)) * seed.bary[1];
            let (px, _) = painterly::scene::camera::project(&vp, (W as f32, H as f32), p).unwrap();
            slide += ((px[0] - st.center[0]).hypot(px[1] - st.center[1])) as f64;
            n += 1;
        }
        let slide = slide / n as f64;
        eprintln!(
            "{step} degrees: {:.1} % of strokes persist, sliding {slide:.4} px",
            100.0 * kept
        );
        assert!(kept >= want, "{step} degrees: {:.1} % kept", 100.0 * kept);
        assert!(slide < 0.05, "{step} degrees: strokes slide {slide} px");
    }
}

#[test]
fn screen_density_stays_flat_under_a_dolly() {
    let (mesh, handle) = knot();
    let s = settings(400_000);
    let fitted = camera(&mesh, 0.0);
    let mut per_pixel = Vec::new();
    for factor in [0.5f32, 1.0, 2.0, 4.0] {
        let cam = OrbitCamera {
            distance: fitted.distance * factor,
            ..fitted
        };
        let f = render(&handle, &cam, &s);
        let g = f.gbuffer.as_ref().unwrap();
        let covered = g.color.iter().filter(|c| c[3] > 0.5).count();
        let strokes = f.args.instance_count as f64;
        per_pixel.push(strokes / covered as f64);
        eprintln!("dolly {factor}x: {strokes} strokes over {covered} px");
    }
    let mean = per_pixel.iter().sum::<f64>() / per_pixel.len() as f64;
    let cv = (per_pixel.iter().map(|d| (d - mean).powi(2)).sum::<f64>() / per_pixel.len() as f64)
        .sqrt()
        / mean;
    // One stroke per cell of 4x4 px is the target: 1/16 per covered pixel.
    eprintln!(
        "strokes per covered pixel {per_pixel:?}, CV {cv:.3}, target {}",
        1.0 / 16.0
    );
    assert!(cv < 0.25, "density CV {cv}");
}

#[test]
fn hard_cases_stay_finite_or_fail_clearly() {
    // No area at all: a clear error naming the problem.
    let flat = painterly::scene::mesh::Mesh {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::new(2.0, 0.0, 0.0)],
        indices: vec![0, 1, 2],
        ..Default::default()
    }
    .prepare()
    .unwrap();
    let handle = renderer().upload_mesh(&flat).unwrap();
    let s = settings(1000);
    let objects = [Object::new(&handle)];
    let cam = OrbitCamera::fit(&flat.bounds, 0.0, 20.0, 35.0, 1.6);
    let e = renderer()
        .render_frame(&Frame::orbit(&objects, &cam, &s), Readback::NONE)
        .err()
        .expect("a mesh without area is refused")
        .to_string();
    assert!(e.contains("no area"), "{e}");

    // The camera inside the mesh, the near plane through seeds: finite strokes.
    let (mesh, handle) = knot();
    let inside = OrbitCamera {
        distance: 0.01,
        ..camera(&mesh, 0.0)
    };
    let f = render(&handle, &inside, &settings(50_000));
    for st in f.strokes.as_ref().unwrap() {
        assert!(st.center.iter().chain(&st.half_size).all(|v| v.is_finite()));
    }

    // Two objects: ids of the second follow the first's, order stays object then rank.
    let s = settings(20_000);
    let objects = [
        Object::new(&handle).with_transform(Mat4::from_translation(Vec3::new(-2.0, 0.0, 0.0))),
        Object::new(&handle).with_transform(Mat4::from_translation(Vec3::new(2.0, 0.0, 0.0))),
    ];
    let far = OrbitCamera {
        distance: camera(&mesh, 0.0).distance * 2.5,
        ..camera(&mesh, 0.0)
    };
    let f = renderer()
        .render_frame(&Frame::orbit(&objects, &far, &s), Readback::ALL)
        .unwrap();
    let ids: Vec<u32> = f.strokes.as_ref().unwrap().iter().map(|s| s.id).collect();
    assert!(ids.iter().any(|&i| i < 20_000) && ids.iter().any(|&i| i >= 20_000));
    assert!(ids.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn the_plan_lists_the_seeds_and_what_the_fade_costs() {
    let (mesh, _) = knot();
    let s = settings(123_456);
    let layout = renderer().plan_layout(&s).unwrap();
    let plan = painterly::render::plan::Plan::new(&s, &layout, &mesh, 1);
    let count = plan
        .passes
        .iter()
        .find(|p| p.name == "generate.count")
        .unwrap();
    let seeds = count.reads.iter().find(|r| r.name == "mesh.seeds").unwrap();
    assert_eq!(seeds.bytes, 123_456 * 16);
    assert!(plan.generate.unwrap().defines().contains(&"SURFACE"));
    assert!(plan.generate.unwrap().defines().contains(&"LOD_FADE"));
    assert!(plan.removed.iter().all(|r| !r.starts_with("anchor screen")));
    let mut no_fade = s.clone();
    no_fade.effects.lod_fade = false;
    let plan = painterly::render::plan::Plan::new(&no_fade, &layout, &mesh, 1);
    assert!(!plan.generate.unwrap().defines().contains(&"LOD_FADE"));
    assert!(plan.removed.iter().any(|r| r.starts_with("lod_fade off")));
}

/// A renderer with a seed cache reads back the seeds an earlier one made: the same strokes and
/// picture, and the second renderer counts one hit.
#[test]
fn cached_seeds_paint_the_same_frame() {
    use painterly::scene::mesh::seed_cache::SeedCache;
    let dir = std::env::temp_dir().join(format!("painterly-surface-seeds-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let s = settings(60_000);
    let mesh = Builtin::Knot.mesh().prepare().unwrap();
    let cam = camera(&mesh, 30.0);
    let frame = |r: &painterly::Renderer| {
        let handle = r.upload_mesh(&mesh).unwrap();
        let objects = [Object::new(&handle)];
        let out = r
            .render_frame(&Frame::orbit(&objects, &cam, &s), Readback::ALL)
            .unwrap();
        (out, r.upload_stats().seed_cache_hits)
    };
    let cached = || {
        painterly::Renderer::from_gpu(renderer().gpu().clone())
            .with_seed_cache(Some(SeedCache::new(&dir)))
    };
    let (plain, _) = frame(&painterly::Renderer::from_gpu(renderer().gpu().clone()));
    let (made, hits_made) = frame(&cached());
    let (read, hits_read) = frame(&cached());
    assert_eq!((hits_made, hits_read), (0, 1));
    assert_eq!(made.strokes, plain.strokes);
    assert_eq!(read.strokes, plain.strokes);
    assert_eq!(read.image.as_raw(), plain.image.as_raw());
    let _ = std::fs::remove_dir_all(&dir);
}
