//! The GPU's stroke instances against the CPU twin (src/cpu), fed the GPU's own G-buffer:
//! same count, same order, attributes within the tolerances of `common::assert_strokes_match`.

mod common;

use common::*;
use painterly::scene::mesh::shapes::Builtin;

#[test]
fn three_scenes_two_seeds_match_the_cpu_reference() {
    for b in [Builtin::Sphere, Builtin::Torus, Builtin::Knot] {
        for seed in [1, 0xdead_beef] {
            let s = settings(320, 240, seed);
            let frame = render(&builtin_scene(b, &s), &s);
            assert!(
                frame.args.instance_count > 1000,
                "{b:?} seed {seed}: only {} strokes",
                frame.args.instance_count
            );
            check_against_cpu(&format!("{b:?} seed {seed}"), &frame);
        }
    }
}

/// Every candidate kept: each of emit's blocks is full, where its lanes skip the search for
/// their candidate (`shaders/generate/stroke.wgsl`), and a sphere seen from close by, at one
/// stroke per pixel, beside a half-covered frame of the same sphere (full and partial blocks).
#[test]
fn full_blocks_and_partial_ones_match_the_cpu_reference() {
    let mut s = settings(320, 240, 3);
    s.cell = 1;
    for (distance, full) in [(1.6, true), (2.5, false)] {
        let mut scene = builtin_scene(Builtin::Sphere, &s);
        scene.camera.distance = distance;
        let frame = render(&scene, &s);
        let (drawn, candidates) = (frame.args.instance_count, frame.layout.candidates);
        assert_eq!(
            drawn == candidates,
            full,
            "{drawn} of {candidates} at {distance}"
        );
        assert!(
            drawn > candidates / 4,
            "{drawn} of {candidates} at {distance}"
        );
        check_against_cpu(&format!("sphere at {distance}"), &frame);
    }
}

#[test]
fn capacity_clamps_the_count_and_keeps_the_first_strokes() {
    let mut s = settings(200, 150, 7);
    s.max_strokes = Some(100);
    let frame = render(&builtin_scene(Builtin::Sphere, &s), &s);
    assert_eq!(frame.layout.capacity, 100);
    assert_eq!(frame.args.instance_count, 100);
    assert!(frame.args.kept > 100, "kept {}", frame.args.kept);
    check_against_cpu("capacity 100", &frame);
}

#[test]
fn a_frame_with_no_object_draws_nothing_and_works() {
    let s = settings(64, 64, 1);
    let mut scene = builtin_scene(Builtin::Sphere, &s);
    scene.camera.yaw_deg += 180.0;
    scene.camera.target += glam::Vec3::new(0.0, 0.0, 100.0) * scene.camera.radius; // look away
    let frame = render(&scene, &s);
    assert_eq!(frame.args.instance_count, 0);
    let bg = s.background.to_array().map(|c| (c * 255.0).round() as u8);
    assert!(
        frame
            .image
            .pixels()
            .all(|p| p.0[..3] == bg && p.0[3] == 255)
    );
}
