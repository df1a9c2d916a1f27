//! The G-buffer skips back faces only where none can be the nearest surface: a closed mesh
//! wound outwards, static, not mirrored, wholly past the near plane. There the G-buffer is
//! the one drawn with every face: checked against the same mesh made open by one extra
//! triangle (a reversed copy of its first, behind it at equal depth, so it changes nothing
//! drawn but the mesh is no longer closed and draws every face).

mod common;

use common::renderer;
use glam::{Mat4, Vec3};
use painterly::render::{Frame, Object};
use painterly::scene::camera::OrbitCamera;
use painterly::scene::mesh::PreparedMesh;
use painterly::scene::mesh::shapes::Builtin;
use painterly::{Readback, RenderSettings};

fn mesh(b: Builtin) -> PreparedMesh {
    b.mesh().prepare().unwrap()
}

/// `m` with its first triangle again, reversed: no longer closed.
fn opened(m: &PreparedMesh) -> PreparedMesh {
    let mut open = m.clone();
    let t = [m.indices[0], m.indices[2], m.indices[1]];
    open.indices.extend(t);
    open
}

fn camera(m: &PreparedMesh, (yaw, pitch): (f32, f32)) -> OrbitCamera {
    OrbitCamera::fit(&m.bounds, yaw, pitch, 35.0, 4.0 / 3.0)
}

#[test]
fn back_faces_are_skipped_only_where_none_can_show() {
    let r = renderer();
    let knot = mesh(Builtin::Knot);
    let handle = r.upload_mesh(&knot).unwrap();
    assert!(handle.is_closed());
    let view = camera(&knot, Builtin::Knot.view()).camera(4.0 / 3.0);
    let object = Object::new(&handle);
    assert!(
        object.back_faces_hidden(&view),
        "the default view of the knot"
    );
    // Mirrored by its transform: the winding turns over.
    let mirrored = Object {
        transform: Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)),
        ..Object::new(&handle)
    };
    assert!(!mirrored.back_faces_hidden(&view), "a mirrored object");
    // The eye inside the mesh's bounds, or the near plane through them.
    let mut inside = camera(&knot, (0.0, 0.0));
    inside.distance = 0.5;
    assert!(
        !object.back_faces_hidden(&inside.camera(1.0)),
        "the eye inside"
    );
    let mut close = camera(&knot, (0.0, 0.0));
    close.distance = (knot.bounds.max - knot.bounds.min).length() * 0.5 + 0.01;
    let cam = close.camera(1.0);
    let cut = (0..8).any(|k| {
        let b = &knot.bounds;
        let c = Vec3::new(
            if k & 1 == 0 { b.min.x } else { b.max.x },
            if k & 2 == 0 { b.min.y } else { b.max.y },
            if k & 4 == 0 { b.min.z } else { b.max.z },
        );
        (cam.projection * cam.view * c.extend(1.0)).z <= 0.0
    });
    assert_eq!(
        !object.back_faces_hidden(&cam),
        cut,
        "the near plane and the bounds"
    );
    // Open meshes draw every face.
    let plane = r.upload_mesh(&mesh(Builtin::Plane)).unwrap();
    assert!(!plane.is_closed());
    assert!(!r.upload_mesh(&opened(&knot)).unwrap().is_closed());
}

/// Pixels whose G-buffer colour or depth differ between two frames of one size.
fn differing(a: &painterly::FrameOutput, b: &painterly::FrameOutput) -> usize {
    let (ga, gb) = (a.gbuffer.as_ref().unwrap(), b.gbuffer.as_ref().unwrap());
    (0..ga.depth.len())
        .filter(|&i| ga.depth[i] != gb.depth[i] || ga.color[i] != gb.color[i])
        .count()
}

/// One frame of the object `h` through `cam`.
fn render_one(
    cam: painterly::scene::camera::Camera,
    h: &painterly::render::MeshHandle,
    s: &RenderSettings,
) -> painterly::FrameOutput {
    let objects = [Object::new(h)];
    renderer()
        .render_frame(
            &Frame {
                camera: cam,
                objects: &objects,
                settings: s,
            },
            Readback::ALL,
        )
        .unwrap()
}

#[test]
fn skipping_back_faces_keeps_the_g_buffer() {
    let r = renderer();
    let s = RenderSettings {
        anchor: painterly::settings::effects::Anchor::Screen,
        ..common::settings(320, 240, 1)
    };
    for b in [Builtin::Sphere, Builtin::Torus, Builtin::Knot] {
        let closed = mesh(b);
        let (a, c) = (
            r.upload_mesh(&closed).unwrap(),
            r.upload_mesh(&opened(&closed)).unwrap(),
        );
        for yaw in [0.0, 60.0, 150.0] {
            let cam = camera(&closed, (yaw, b.view().1)).camera(4.0 / 3.0);
            let frame = |h| render_one(cam, h, &s);
            assert!(Object::new(&a).back_faces_hidden(&cam));
            let (culled, all) = (frame(&a), frame(&c));
            let n = differing(&culled, &all);
            eprintln!("{b:?} yaw {yaw}: {n} pixels differ");
            // A pixel on a silhouette edge that the rasteriser's tie rule gives to the back
            // face (a few in a frame at most); anything more is a face missing.
            assert!(n <= 3, "{b:?} at yaw {yaw}: {n} G-buffer pixels differ");
            assert_eq!(culled.image.dimensions(), all.image.dimensions());
        }
    }
}

/// The shadow pass skips the back faces the light would meet behind the front ones: the
/// shadowed G-buffer is the one drawn with every face casting.
#[test]
fn skipping_back_faces_keeps_the_shadows() {
    let r = renderer();
    let mut s = RenderSettings {
        anchor: painterly::settings::effects::Anchor::Screen,
        ..common::settings(320, 240, 1)
    };
    s.effects.shadows = true;
    for b in [Builtin::Torus, Builtin::Knot] {
        let closed = mesh(b);
        let (a, c) = (
            r.upload_mesh(&closed).unwrap(),
            r.upload_mesh(&opened(&closed)).unwrap(),
        );
        for yaw in [0.0, 150.0] {
            let cam = camera(&closed, (yaw, b.view().1)).camera(4.0 / 3.0);
            let frame = |h| render_one(cam, h, &s);
            let (culled, all) = (frame(&a), frame(&c));
            // The shadows are there: the colours differ from the same frame unshadowed.
            let mut unshadowed = s.clone();
            unshadowed.effects.shadows = false;
            let plain = render_one(cam, &a, &unshadowed);
            let shadowed = differing(&culled, &plain);
            let n = differing(&culled, &all);
            eprintln!("{b:?} yaw {yaw}: {n} pixels differ ({shadowed} in shadow)");
            assert!(
                shadowed > 100,
                "{b:?} at yaw {yaw}: only {shadowed} shadowed pixels"
            );
            assert!(
                n <= 3,
                "{b:?} at yaw {yaw}: {n} shadowed G-buffer pixels differ"
            );
        }
    }
}
