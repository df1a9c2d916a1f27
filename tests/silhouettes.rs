//! Bleed: strokes kept to their own object's silhouette in the paint pass. At bleed 0 no stroke
//! paints a pixel off its object, at 1 they paint freely (today's frame), between a soft
//! falloff; the strokes themselves do not change. Spill and gaps measured from the picture.

mod common;

use common::renderer;
use glam::{Mat4, Vec3};
use painterly::render::{Frame, Object};
use painterly::scene::camera::OrbitCamera;
use painterly::scene::mesh::shapes::Builtin;
use painterly::{FrameOutput, Readback, RenderSettings};

fn settings(bleed: f32) -> RenderSettings {
    let mut s = RenderSettings {
        width: 320,
        height: 200,
        cell: 4,
        background: Vec3::ZERO,
        anchor: painterly::settings::effects::Anchor::Screen,
        ..RenderSettings::default()
    };
    s.style.bleed = bleed;
    s.effects.underpainting = false;
    s.effects.color_variance = false;
    s.style.length = 4.0;
    s
}

/// Spill: painted pixels off every object, over all painted pixels; gaps: object pixels left
/// at the background, over all object pixels (both in %).
fn spill_and_gaps(f: &FrameOutput) -> (f64, f64) {
    let g = f.gbuffer.as_ref().unwrap();
    let (mut painted, mut off, mut covered, mut bare) = (0usize, 0usize, 0usize, 0usize);
    for (i, px) in f.image.pixels().enumerate() {
        let is_painted = px.0[..3].iter().any(|&c| c > 1);
        let on = g.color[i][3] > 0.5;
        painted += is_painted as usize;
        off += (is_painted && !on) as usize;
        covered += on as usize;
        bare += (on && !is_painted) as usize;
    }
    (
        100.0 * off as f64 / painted.max(1) as f64,
        100.0 * bare as f64 / covered.max(1) as f64,
    )
}

#[test]
fn bleed_zero_paints_nothing_off_the_object_and_one_paints_freely() {
    let mesh = Builtin::Knot.mesh().prepare().unwrap();
    let handle = renderer().upload_mesh(&mesh).unwrap();
    let camera = OrbitCamera::fit(&mesh.bounds, 20.0, 15.0, 35.0, 320.0 / 200.0);
    let objects = [Object::new(&handle)];
    let mut rows = Vec::new();
    for bleed in [0.0, 0.5, 1.0] {
        let s = settings(bleed);
        let f = renderer()
            .render_frame(&Frame::orbit(&objects, &camera, &s), Readback::ALL)
            .unwrap();
        let (spill, gaps) = spill_and_gaps(&f);
        eprintln!(
            "bleed {bleed}: {} strokes, spill {spill:.2} %, gaps {gaps:.2} %",
            f.args.instance_count
        );
        rows.push((f, spill, gaps));
    }
    let (zero, half, one) = (&rows[0], &rows[1], &rows[2]);
    assert_eq!(zero.1, 0.0, "bleed 0 spills {} %", zero.1);
    assert!(
        one.1 > 1.0,
        "bleed 1 paints past the silhouette: {} %",
        one.1
    );
    assert!(
        zero.1 < half.1 && half.1 < one.1,
        "spill grows with bleed: {} / {} / {}",
        zero.1,
        half.1,
        one.1
    );
    // Clipping only takes paint away: the gaps can only grow as bleed falls.
    assert!(zero.2 >= half.2 && half.2 >= one.2);
    // The strokes are the same; only their fragments are clipped.
    assert_eq!(zero.0.strokes, one.0.strokes);
    assert_eq!(half.0.strokes, one.0.strokes);
    common::check_against_cpu("bleed 0", &zero.0);
}

#[test]
fn bleed_zero_keeps_each_stroke_on_its_own_object() {
    // A red sphere with a green one in front of it, on black: at bleed 0 no red stroke paints
    // a pixel of the green sphere (red stays at the green's own 0.1).
    let mesh = Builtin::Sphere.mesh().prepare().unwrap();
    let handle = renderer().upload_mesh(&mesh).unwrap();
    let camera = OrbitCamera::fit(
        &painterly::scene::mesh::Bounds::of(&[
            Vec3::new(-1.0, -1.2, -1.0),
            Vec3::new(2.6, 1.2, 1.4),
        ]),
        0.0,
        0.0,
        35.0,
        320.0 / 200.0,
    );
    let green = Vec3::new(0.1, 0.8, 0.2);
    let objects = [
        Object::new(&handle).with_color(Vec3::new(0.9, 0.1, 0.1)),
        Object::new(&handle)
            .with_transform(Mat4::from_translation(Vec3::new(1.6, 0.0, 0.4)))
            .with_color(green),
    ];
    let reddest_green_pixel = |bleed: f32| {
        let mut s = settings(bleed);
        common::paint_the_albedo(&mut s);
        let f = renderer()
            .render_frame(&Frame::orbit(&objects, &camera, &s), Readback::ALL)
            .unwrap();
        let g = f.gbuffer.as_ref().unwrap();
        assert!(f.generate.is_some_and(|v| v.object_ids));
        f.image
            .pixels()
            .zip(&g.object)
            .filter(|(_, id)| **id == 2)
            .map(|(p, _)| p.0[0])
            .max()
            .unwrap()
    };
    let (zero, one) = (reddest_green_pixel(0.0), reddest_green_pixel(1.0));
    eprintln!("the green sphere's reddest pixel: bleed 0 {zero}, bleed 1 {one}");
    assert!(
        zero as f32 <= 0.1 * 255.0 + 2.0,
        "red strokes on green: {zero}"
    );
    assert!(
        one as f32 > 0.3 * 255.0,
        "bleed 1 lets red strokes over: {one}"
    );
}

#[test]
fn bleed_zero_on_a_one_pixel_wide_feature_stays_on_it() {
    // The built-in plane squeezed to a sliver about a pixel wide on screen.
    let mesh = Builtin::Plane.mesh().prepare().unwrap();
    let handle = renderer().upload_mesh(&mesh).unwrap();
    let camera = OrbitCamera::fit(&mesh.bounds, 0.0, 0.0, 35.0, 320.0 / 200.0);
    let objects =
        [Object::new(&handle).with_transform(Mat4::from_scale(Vec3::new(0.008, 1.0, 1.0)))];
    let s = RenderSettings {
        cell: 1,
        ..settings(0.0)
    };
    let f = renderer()
        .render_frame(&Frame::orbit(&objects, &camera, &s), Readback::ALL)
        .unwrap();
    let (spill, gaps) = spill_and_gaps(&f);
    let covered = f
        .gbuffer
        .as_ref()
        .unwrap()
        .color
        .iter()
        .filter(|c| c[3] > 0.5)
        .count();
    eprintln!(
        "sliver: {covered} pixels, {} strokes, spill {spill} %, gaps {gaps:.1} %",
        f.args.instance_count
    );
    assert!(covered > 50 && f.args.instance_count > 20);
    assert_eq!(spill, 0.0);
    common::assert_finite("sliver", f.strokes.as_ref().unwrap());
}
