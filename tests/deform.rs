//! Deforming meshes keep their strokes: a mesh updated in place (`MeshHandle::update`, the
//! same vertices and triangles at new positions) keeps its surface seeds, so its strokes keep
//! their ids and ride the surface; the GPU's strokes of the updated mesh are the CPU twin's on
//! its new positions. Uploading each pose as a new mesh, as before, makes new seeds and new
//! strokes. A mesh of other topology, or an animated one, is refused with a message.

mod common;

use std::collections::HashMap;

use common::renderer;
use glam::{Mat4, Vec3};
use painterly::cpu::surface::{SurfaceObject, strokes as surface_strokes};
use painterly::render::{Frame, MeshHandle, Object};
use painterly::scene::camera::OrbitCamera;
use painterly::scene::mesh::shapes::Builtin;
use painterly::scene::mesh::{Mesh, PreparedMesh};
use painterly::settings::effects::Anchor;
use painterly::{FrameOutput, Readback, RenderSettings};

fn settings() -> RenderSettings {
    let mut s = RenderSettings {
        width: 320,
        height: 240,
        anchor: Anchor::Surface,
        ..RenderSettings::default()
    };
    s.effects.lod_fade = false;
    s
}

/// The 33x33 plane bent towards the camera about its left edge by `degrees` in all: an arc,
/// each column turned by its share of the angle, its normals turned with it.
fn bent(degrees: f32) -> Mesh {
    let mut m = Builtin::Plane.mesh();
    let theta = degrees.to_radians();
    for (p, n) in m.positions.iter_mut().zip(m.normals.iter_mut()) {
        let a = theta * (p.x + 1.0) / 2.0;
        let (x, z) = if theta.abs() < 1e-6 {
            (p.x, 0.0)
        } else {
            let r = 2.0 / theta;
            (-1.0 + r * a.sin(), r * (1.0 - a.cos()))
        };
        *p = Vec3::new(x, p.y, z);
        *n = Vec3::new(-a.sin(), 0.0, a.cos());
    }
    m
}

fn render(handle: &MeshHandle, transform: Mat4, camera: &OrbitCamera) -> FrameOutput {
    let objects = [Object::new(handle).with_transform(transform)];
    renderer()
        .render_frame(&Frame::orbit(&objects, camera, &settings()), Readback::ALL)
        .unwrap()
}

/// Strokes of `a` whose id `b` has too, with its centre within 3 px, over `a`'s.
fn persist(a: &FrameOutput, b: &FrameOutput) -> f64 {
    let later: HashMap<u32, [f32; 2]> = b
        .strokes
        .as_ref()
        .unwrap()
        .iter()
        .map(|s| (s.id, s.center))
        .collect();
    let first = a.strokes.as_ref().unwrap();
    let kept = first
        .iter()
        .filter(|s| {
            later.get(&s.id).is_some_and(|c| {
                let (dx, dy) = (c[0] - s.center[0], c[1] - s.center[1]);
                dx * dx + dy * dy <= 9.0
            })
        })
        .count();
    kept as f64 / first.len() as f64
}

/// The GPU's strokes against the CPU twin's on `mesh` (the pose the handle holds now).
fn check_twin(label: &str, mesh: &PreparedMesh, handle: &MeshHandle, f: &FrameOutput) {
    let s = settings();
    let seeds = handle
        .seeds(&renderer().gpu.device, s.seeds, s.seed, None)
        .unwrap()
        .0;
    let objects = SurfaceObject::dispatches(
        &f.surface,
        &f.surface_runs,
        &seeds.set.seeds,
        seeds.seed_maps(),
        mesh,
    );
    let (cpu, args) = surface_strokes(
        &f.params,
        &f.generate.unwrap(),
        f.gbuffer.as_ref().unwrap(),
        &f.styles,
        &objects,
    );
    assert_eq!(f.args, args, "{label}");
    common::assert_strokes_match_within(f.strokes.as_ref().unwrap(), &cpu, 0.005);
}

#[test]
fn a_mesh_updated_in_place_keeps_its_strokes() {
    let start = bent(30.0).prepare().unwrap();
    let camera = OrbitCamera::fit(&start.bounds, 0.0, 0.0, 35.0, 4.0 / 3.0);
    let handle = renderer().upload_mesh(&start).unwrap();
    let first = render(&handle, Mat4::IDENTITY, &camera);
    // Bent half a degree more, in place: the same seeds on the moved surface.
    let next = bent(30.5).prepare().unwrap();
    handle.update(&next).unwrap();
    assert!(handle.is_deforming());
    assert_eq!(handle.bounds(), next.bounds);
    let second = render(&handle, Mat4::IDENTITY, &camera);
    check_twin("updated in place", &next, &handle, &second);
    let deformed = persist(&first, &second);
    // The same half degree as a rigid turn of the first pose about the bend's edge.
    let rigid_handle = renderer().upload_mesh(&start).unwrap();
    let edge = Vec3::new(-1.0, 0.0, 0.0);
    let turn = Mat4::from_translation(edge)
        * Mat4::from_rotation_y(-0.5f32.to_radians())
        * Mat4::from_translation(-edge);
    let rigid = persist(
        &render(&rigid_handle, Mat4::IDENTITY, &camera),
        &render(&rigid_handle, turn, &camera),
    );
    // Each pose uploaded as a new mesh: new seeds.
    let uploaded = persist(
        &first,
        &render(
            &renderer().upload_mesh(&next).unwrap(),
            Mat4::IDENTITY,
            &camera,
        ),
    );
    eprintln!(
        "0.5 degrees more bend: {:.1} % of {} strokes persist updated in place, {:.1} % under \
         the same rigid turn, {:.1} % uploaded anew",
        100.0 * deformed,
        first.strokes.as_ref().unwrap().len(),
        100.0 * rigid,
        100.0 * uploaded
    );
    assert!(deformed >= 0.95, "{deformed}");
    assert!(deformed >= rigid - 0.01, "{deformed} against {rigid}");
    assert!(uploaded < 0.5, "{uploaded}");
}

#[test]
fn an_update_of_other_topology_is_refused() {
    let handle = renderer()
        .upload_mesh(&bent(0.0).prepare().unwrap())
        .unwrap();
    let other = painterly::scene::mesh::shapes::plane(8).prepare().unwrap();
    let e = handle.update(&other).unwrap_err().to_string();
    assert!(
        e.contains("keeps the mesh's topology (1089 vertices") && e.contains("upload"),
        "{e}"
    );
    assert!(!handle.is_deforming());
}

/// What a stretch does to density, stated: the seeds are made once, on the first pose, so a
/// surface stretched to `k` times its area keeps its seeds over `k` times the pixels. The
/// frame's seed threshold still asks for the view's strokes per pixel (it is the object's
/// rank threshold, from the seeds' density on the first pose), so strokes per covered pixel
/// fall as 1/k until the threshold keeps every seed. Measured on the plane stretched along x.
#[test]
fn a_stretched_mesh_thins_its_strokes_by_its_stretch() {
    let plane = |sx: f32| {
        let mut m = Builtin::Plane.mesh();
        for p in &mut m.positions {
            p.x *= sx;
        }
        m.prepare().unwrap()
    };
    let wide = plane(2.0);
    let camera = OrbitCamera::fit(&wide.bounds, 0.0, 0.0, 35.0, 4.0 / 3.0);
    let rate = |f: &FrameOutput| {
        let g = f.gbuffer.as_ref().unwrap();
        let covered = g.color.iter().filter(|c| c[3] > 0.5).count();
        f.strokes.as_ref().unwrap().len() as f64 / covered as f64
    };
    let handle = renderer().upload_mesh(&plane(1.0)).unwrap();
    let rest = rate(&render(&handle, Mat4::IDENTITY, &camera));
    let mut rows = Vec::new();
    for k in [1.5f32, 2.0] {
        let fresh = rate(&render(
            &renderer().upload_mesh(&plane(k)).unwrap(),
            Mat4::IDENTITY,
            &camera,
        ));
        handle.update(&plane(k)).unwrap();
        let stretched = rate(&render(&handle, Mat4::IDENTITY, &camera));
        rows.push((k, stretched / rest, fresh / rest));
    }
    for (k, stretched, fresh) in &rows {
        eprintln!(
            "stretched {k}x: strokes per covered pixel {stretched:.3} of the first pose's \
             (updated in place), {fresh:.3} (uploaded anew)"
        );
    }
    for (k, stretched, fresh) in rows {
        assert!(
            (stretched * k as f64 - 1.0).abs() < 0.15,
            "{k}x: {stretched} is not 1/{k}"
        );
        assert!((fresh - 1.0).abs() < 0.15, "{k}x uploaded anew: {fresh}");
    }
}

/// Motion vectors of placed objects (`FrameData::of_objects`): one sphere moved in place
/// (`MeshHandle::update`: every vertex shifted), another moved by its transform (shifted and
/// turned about its centre, so its surface points move though its outline does not), the
/// camera turned a degree. Each valid pixel's vector is the analytic motion of the sphere
/// point its ray meets, within 0.1 px at the median and 0.5 px at the 99th percentile; the
/// background is never valid.
#[test]
fn motion_vectors_follow_transforms_updates_and_the_camera() {
    use painterly::motion::FrameData;
    let s = RenderSettings {
        width: 320,
        height: 240,
        ..RenderSettings::default()
    };
    let sphere = Builtin::Sphere.mesh();
    let radius =
        (sphere.positions.iter().map(|p| p.length()).sum::<f32>()) / sphere.positions.len() as f32;
    let moved = Mesh {
        positions: (sphere.positions.iter())
            .map(|p| *p + Vec3::new(0.04, 0.02, 0.0))
            .collect(),
        ..sphere.clone()
    };
    let updated = renderer()
        .upload_mesh(&sphere.clone().prepare().unwrap())
        .unwrap();
    let placed = renderer()
        .upload_mesh(&sphere.clone().prepare().unwrap())
        .unwrap();
    let left = Mat4::from_translation(Vec3::new(-1.3, 0.0, 0.0));
    let right = |shift: f32, turn: f32| {
        Mat4::from_translation(Vec3::new(1.3 + shift, 0.0, 0.0)) * Mat4::from_rotation_y(turn)
    };
    let camera = |yaw: f32| OrbitCamera {
        target: Vec3::ZERO,
        distance: 6.0,
        yaw_deg: yaw,
        pitch_deg: 10.0,
        fov_y_deg: 35.0,
        radius: 2.5,
    };
    let frame = |transform: Mat4, yaw: f32| {
        let objects = [
            Object::new(&updated).with_transform(left),
            Object::new(&placed).with_transform(transform),
        ];
        let f = Frame::orbit(&objects, &camera(yaw), &s);
        let out = renderer().render_frame(&f, Readback::ALL).unwrap();
        FrameData::of_objects(&out, &f.camera, &objects).unwrap()
    };
    let (t0, t1) = (right(0.0, 0.0), right(-0.05, 0.1));
    let a = frame(t0, 0.0);
    updated.update(&moved.prepare().unwrap()).unwrap();
    let b = frame(t1, 1.0);
    let (motion, valid) = b.motion(Some(&a));
    let aspect = s.width as f32 / s.height as f32;
    let (vp_a, vp_b) = (
        camera(0.0).camera(aspect).view_projection(),
        camera(1.0).camera(aspect).view_projection(),
    );
    let (inv_b, viewport) = (vp_b.inverse(), (s.width as f32, s.height as f32));
    // Each sphere now: its centre, and where a point of it was in the first frame.
    let shift = Vec3::new(0.04, 0.02, 0.0);
    let back_left = |p: Vec3| p - shift;
    let back_right = |p: Vec3| t0.transform_point3(t1.inverse().transform_point3(p));
    let spheres: [(Vec3, &dyn Fn(Vec3) -> Vec3); 2] = [
        (left.transform_point3(shift), &back_left),
        (t1.transform_point3(Vec3::ZERO), &back_right),
    ];
    // The nearer sphere each pixel's ray meets, and that point in the first frame.
    let errors = common::motion_errors(&motion, &valid, (s.width, s.height), &vp_a, |px, py| {
        let hits = spheres.iter().filter_map(|(c, back)| {
            let (t, p) = common::sphere_hit(&inv_b, viewport, (px, py), *c, radius)?;
            Some((t, back(p)))
        });
        Some(hits.min_by(|p, q| p.0.total_cmp(&q.0))?.1)
    });
    let covered = valid.iter().filter(|&&v| v == 1.0).count();
    let pct = |q: f64| common::percentile(&errors, q);
    eprintln!(
        "placed objects' motion: {covered} valid pixels; error against the analytic motion \
         {:.4} px (median), {:.4} px (99th percentile)",
        pct(0.5),
        pct(0.99)
    );
    assert!(
        covered > 5_000 && errors.len() > covered * 9 / 10,
        "{covered}"
    );
    assert!(pct(0.5) < 0.1 && pct(0.99) < 0.5);
    let background = (b.object.iter().zip(&valid)).filter(|(o, v)| !**o && **v != 0.0);
    assert_eq!(background.count(), 0);
    // The right sphere's mesh swapped for another of other counts: it has no motion, the
    // left one keeps its own.
    let other = renderer()
        .upload_mesh(&Builtin::Torus.mesh().prepare().unwrap())
        .unwrap();
    let objects = [
        Object::new(&updated).with_transform(left),
        Object::new(&other).with_transform(t1),
    ];
    let f = Frame::orbit(&objects, &camera(1.0), &s);
    let out = renderer().render_frame(&f, Readback::ALL).unwrap();
    let swapped = FrameData::of_objects(&out, &f.camera, &objects).unwrap();
    let (_, still) = swapped.motion(Some(&a));
    let half = |v: &[f32], right: bool| {
        let w = s.width as usize;
        (v.iter().enumerate())
            .filter(|(i, x)| (i % w >= w / 2) == right && **x == 1.0)
            .count()
    };
    assert_eq!(half(&still, true), 0);
    assert!(half(&still, false) as f64 > 0.9 * half(&valid, false) as f64);
}
