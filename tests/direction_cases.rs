//! Hard cases of the stroke direction, on the GPU and its CPU twin.

mod common;

use common::*;
use painterly::Scene;
use painterly::cpu::hash::pcg;
use painterly::scene::mesh::shapes::{self, Builtin};

/// NaN, infinite and huge vertex directions reach the direction texture as non-finite texels;
/// every stroke stays finite and the GPU agrees with the CPU twin on them.
#[test]
fn non_finite_directions_fall_back_and_agree_with_the_cpu() {
    let s = settings(200, 150, 8);
    let mut non_finite_texels = 0;
    for (case, special) in [
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        f32::MAX,
        -f32::MAX,
        1e30,
    ]
    .into_iter()
    .enumerate()
    {
        let mut mesh = shapes::uv_sphere(48, 24).prepare().unwrap();
        for (i, v) in mesh.vertices.iter_mut().enumerate() {
            if pcg(i as u32 ^ (case as u32 * 7919)) % 3 == 0 {
                v.direction[i % 4] = special;
            }
        }
        let (yaw, pitch) = Builtin::Sphere.view();
        let frame = render(&Scene::fitted(mesh, yaw, pitch, 4.0 / 3.0), &s);
        non_finite_texels += frame
            .gbuffer
            .as_ref()
            .unwrap()
            .direction
            .iter()
            .filter(|d| !d[0].is_finite() || !d[1].is_finite())
            .count();
        check_against_cpu(&format!("direction component = {special}"), &frame);
    }
    eprintln!("{non_finite_texels} non-finite direction texels over 6 frames");
    assert!(
        non_finite_texels > 0,
        "the cases never reached the direction texture"
    );
}

/// A direction along the view axis projects to nothing: the G-buffer stores confidence 0 and
/// every stroke takes the fallback angle (± the angle variance).
#[test]
fn a_direction_parallel_to_the_view_is_not_trusted() {
    let s = settings(160, 120, 2);
    let mut mesh = shapes::plane(8).prepare().unwrap();
    mesh.vertices
        .iter_mut()
        .for_each(|v| v.direction = [0.0, 0.0, 1.0, 1.0]);
    let frame = render(&Scene::fitted(mesh, 0.0, 0.0, 4.0 / 3.0), &s);
    let g = frame.gbuffer.as_ref().unwrap();
    assert!(g.direction.iter().all(|d| d[0] == 0.0 && d[1] == 0.0));
    let p = &frame.params;
    let strokes = frame.strokes.as_ref().unwrap();
    assert!(strokes.len() > 1000);
    for st in strokes {
        assert!(
            line_angle_diff(st.angle, p.style.fallback_angle) <= p.style.angle_var + 1e-5,
            "{st:?}"
        );
    }
    check_against_cpu("view-parallel", &frame);
}

/// A direction and its opposite are the same line: negating every vertex direction leaves
/// the picture byte-identical.
#[test]
fn a_direction_flipped_by_180_degrees_paints_the_same_strokes() {
    let s = settings(200, 150, 4);
    let scene = builtin_scene(Builtin::Torus, &s);
    let mut flipped = builtin_scene(Builtin::Torus, &s);
    for v in &mut flipped.mesh.vertices {
        for c in &mut v.direction[..3] {
            *c = -*c;
        }
    }
    let (a, b) = (render(&scene, &s), render(&flipped, &s));
    assert_eq!(a.image.as_raw(), b.image.as_raw());
}
