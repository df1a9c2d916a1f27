//! Properties of a frame that hold whatever the exact numbers are.

mod common;

use common::*;
use painterly::scene::mesh::shapes::Builtin;

#[test]
fn no_stroke_centre_lies_on_the_background() {
    for b in [Builtin::Sphere, Builtin::Knot] {
        let s = settings(320, 240, 3);
        let frame = render(&builtin_scene(b, &s), &s);
        let g = frame.gbuffer.as_ref().unwrap();
        let strokes = frame.strokes.as_ref().unwrap();
        assert!(!strokes.is_empty());
        for st in strokes {
            let (x, y) = (st.center[0] as u32, st.center[1] as u32);
            assert_eq!(
                g.color[g.index(x, y)][3],
                1.0,
                "{b:?}: stroke {} centred on background",
                st.id
            );
        }
        // And the background really is there: the frame is not all object.
        assert!(g.color.iter().filter(|c| c[3] == 0.0).count() > g.color.len() / 10);
    }
}

/// Where confidence is at least 0.9 the stroke angle is within `angle_var * (1 - conf)` (the
/// variance left to an aligned stroke) plus 0.1 degree of the direction texture.
#[test]
fn trusted_strokes_follow_the_direction_texture() {
    let s = settings(320, 240, 5);
    let frame = render(&builtin_scene(Builtin::Torus, &s), &s);
    let g = frame.gbuffer.as_ref().unwrap();
    let mut checked = 0;
    for st in frame.strokes.as_ref().unwrap() {
        let d = g.direction[g.index(st.center[0] as u32, st.center[1] as u32)];
        let conf = d[0].hypot(d[1]);
        if conf >= 0.9 {
            let field = 0.5 * d[1].atan2(d[0]);
            let tolerance =
                frame.params.style.angle_var * (1.0 - conf.min(1.0)) + 0.1f32.to_radians();
            assert!(
                line_angle_diff(st.angle, field) <= tolerance,
                "stroke {} angle {} field {field}",
                st.id,
                st.angle
            );
            checked += 1;
        }
    }
    assert!(checked > 1000, "only {checked} trusted strokes");
}

/// The direction texture itself against the analytic answer: a torus seen along its axis has
/// its ring tangent (its UV tangent) perpendicular to the radius from the image centre.
#[test]
fn direction_texture_matches_the_analytic_field() {
    let s = settings(256, 256, 1);
    let mut scene = builtin_scene(Builtin::Torus, &s);
    scene.camera.yaw_deg = 0.0;
    scene.camera.pitch_deg = 0.0;
    let frame = render(&scene, &s);
    let g = frame.gbuffer.as_ref().unwrap();
    let mut errors = Vec::new();
    for y in 0..s.height {
        for x in 0..s.width {
            let d = g.direction[g.index(x, y)];
            if g.color[g.index(x, y)][3] == 1.0 && d[0].hypot(d[1]) > 0.5 {
                let (rx, ry) = (x as f32 + 0.5 - 128.0, 128.0 - (y as f32 + 0.5));
                let truth = (rx).atan2(-ry); // direction (-ry, rx), y up
                errors.push(line_angle_diff(0.5 * d[1].atan2(d[0]), truth).to_degrees());
            }
        }
    }
    errors.sort_by(f32::total_cmp);
    assert!(errors.len() > 10_000, "{} pixels", errors.len());
    let (median, p95) = (errors[errors.len() / 2], errors[errors.len() * 95 / 100]);
    eprintln!(
        "direction texture vs analytic: {} pixels, median {median:.3} deg, p95 {p95:.3} deg",
        errors.len()
    );
    assert!(
        median < 0.05 && p95 < 0.2,
        "median {median} p95 {p95} degrees"
    );
}

/// With no size variance a stroke's length is `length_px * clamp(depth_ref / z, min, max)`:
/// non-increasing in depth, and not constant over a sphere.
#[test]
fn stroke_size_is_monotone_in_depth() {
    let mut s = settings(320, 240, 9);
    s.style.size_variance = 0.0;
    s.style.depth_scale_min = 0.1;
    s.style.depth_scale_max = 10.0;
    let frame = render(&builtin_scene(Builtin::Sphere, &s), &s);
    let mut strokes = frame.strokes.unwrap();
    strokes.sort_by(|a, b| a.depth.total_cmp(&b.depth));
    for w in strokes.windows(2) {
        assert!(
            w[1].half_size[0] <= w[0].half_size[0] * (1.0 + 1e-5),
            "{:?} then {:?}",
            w[0],
            w[1]
        );
    }
    let p = &frame.params;
    for st in &strokes {
        let expected =
            0.5 * p.style.length_px * (p.depth_ref / st.depth).clamp(p.scale_min, p.scale_max);
        assert!(
            (st.half_size[0] - expected).abs() <= 1e-3 * expected,
            "{st:?} expected {expected}"
        );
    }
    let (near, far) = (strokes.first().unwrap(), strokes.last().unwrap());
    assert!(
        near.half_size[0] > far.half_size[0] * 1.1,
        "near {near:?} far {far:?}"
    );
}

#[test]
fn the_same_frame_renders_byte_identical_and_another_seed_does_not() {
    let s = settings(320, 240, 11);
    let scene = builtin_scene(Builtin::Knot, &s);
    let a = render(&scene, &s);
    let b = render(&scene, &s);
    assert_eq!(a.image.as_raw(), b.image.as_raw());
    let other = render(&scene, &settings(320, 240, 12));
    assert_ne!(a.image.as_raw(), other.image.as_raw());
}

/// The renderer reuses the last frame's textures and buffers: a frame rendered after frames of
/// another size, effect variant and brush is byte-identical to the same frame rendered first.
#[test]
fn reused_frame_resources_give_the_same_picture() {
    let s = settings(240, 180, 4);
    let scene = builtin_scene(Builtin::Torus, &s);
    let first = render(&scene, &s);
    let mut other = settings(200, 150, 4);
    other.effects.tangent_align = false;
    other.brush = painterly::scene::brush::BrushKind::Splatter;
    render(&builtin_scene(Builtin::Sphere, &other), &other);
    let mut same_size = s.clone();
    same_size.effects.highlight = false;
    render(&scene, &same_size);
    let again = render(&scene, &s);
    let twice = render(&scene, &s);
    assert_eq!(first.image.as_raw(), again.image.as_raw());
    assert_eq!(again.image.as_raw(), twice.image.as_raw());
    assert_eq!(first.strokes, twice.strokes);
}
