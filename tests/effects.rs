//! Effects and accuracy knobs: the plan builds only what a scene needs, every variant's strokes
//! match the CPU twin, and turning an effect off changes nothing where it had no influence.

mod common;

use common::*;
use painterly::frame::layout::{DeviceLimits, FrameLayout};
use painterly::render::core::FrameShape;
use painterly::render::passes::names;
use painterly::render::plan::Plan;
use painterly::scene::mesh::shapes::Builtin;
use painterly::settings::effects::{
    Accuracy, ColorSampling, DirectionSampling, DirectionSource, Effect, Effects, Precision,
};
use painterly::settings::scene_file::SceneSpec;
use painterly::{RenderSettings, Scene};

fn with_effects(base: &RenderSettings, off: &[Effect]) -> RenderSettings {
    let mut s = base.clone();
    for &e in off {
        s.effects.set(e, false);
    }
    s
}

fn plan(s: &RenderSettings, scene: &Scene) -> Plan {
    let limits = DeviceLimits {
        max_texture_dimension_2d: 8192,
        max_storage_buffer_binding_size: 128 << 20,
        max_buffer_size: 256 << 20,
        max_compute_workgroups_per_dimension: 65535,
        min_storage_buffer_offset_alignment: 256,
    };
    let layout = FrameLayout::new(s.width, s.height, s.cell, None, &limits).unwrap();
    Plan::new(s, &layout, &scene.mesh, 1 + scene.others.len())
}

fn reads(plan: &Plan, pass: &str) -> Vec<&'static str> {
    let p = plan.passes.iter().find(|p| p.name == pass).unwrap();
    p.reads.iter().map(|r| r.name).collect()
}

/// Four effect combinations: what the plan holds, and that the frame the renderer runs has the
/// same passes and attachments.
#[test]
fn the_plan_builds_only_what_the_effects_need() {
    let base = settings(160, 120, 1);
    let scene = builtin_scene(Builtin::Knot, &base);
    let cases: [(&str, &[Effect]); 4] = [
        ("all on", &[]),
        ("no tangent_align", &[Effect::TangentAlign]),
        (
            "no depth_scale, no color_variance",
            &[Effect::DepthScale, Effect::ColorVariance],
        ),
        (
            "no highlight, no underpainting, no tangent_align",
            &[
                Effect::Highlight,
                Effect::Underpainting,
                Effect::TangentAlign,
            ],
        ),
    ];
    for (label, off) in cases {
        let s = with_effects(&base, off);
        let p = plan(&s, &scene);
        let e = &s.effects;
        println!("{label}:\n{p}");
        assert_eq!(p.pass_names(), names(&FrameShape::COMPUTE), "{label}");
        let attachments = p.attachments();
        assert_eq!(
            attachments.contains(&"gbuffer.direction"),
            e.tangent_align,
            "{label}: {attachments:?}"
        );
        let emit = reads(&p, "generate.emit");
        assert_eq!(
            emit.contains(&"gbuffer.direction"),
            e.tangent_align,
            "{label}"
        );
        assert_eq!(emit.contains(&"gbuffer.depth"), e.depth_scale, "{label}");
        // The G-buffer writes the underpainting into the canvas; paint loads it, and reads
        // no G-buffer colour to draw it.
        assert_eq!(attachments.contains(&"canvas"), e.underpainting, "{label}");
        assert!(!reads(&p, "paint").contains(&"gbuffer.color"), "{label}");
        let g = p.generate.unwrap();
        assert_eq!(g.defines().contains(&"DIRECTION_TEXTURE"), e.tangent_align);
        assert_eq!(g.defines().contains(&"DEPTH_SCALE"), e.depth_scale);
        assert_eq!(g.defines().contains(&"COLOR_JITTER"), e.color_variance);
        assert_eq!(p.gbuffer.defines().contains(&"HIGHLIGHT"), e.highlight);
        // One line per effect off (two for tangent_align: its attachment and its code), one
        // for the screen anchor (no seeds, no surface code), three for the knot's lack of
        // vertex colours, texture and so material buffer, one for its lack of animation, and
        // one for its being a lone object (no object ids), one for bleed 1 (no clip), and one
        // each for impasto, canvas and shadows (off by default), one for a single layer, one
        // for dabs.
        assert_eq!(
            p.removed.len(),
            off.len() + usize::from(!e.tangent_align) + 1 + 11,
            "{label}"
        );
        assert!(
            p.removed.iter().any(|r| r.starts_with("anchor screen")),
            "{label}"
        );
        // Bytes written: the direction attachment and the G-buffer's canvas are 4 B per pixel.
        let full = plan(&base, &scene).bytes_written();
        let direction_bytes = if e.tangent_align { 0 } else { 160 * 120 * 4 };
        let canvas_bytes = if e.underpainting { 0 } else { 160 * 120 * 4 };
        assert_eq!(
            p.bytes_written(),
            full - direction_bytes - canvas_bytes,
            "{label}"
        );

        // The frame that runs is the plan's.
        let frame = render(&scene, &s);
        // The Generate module the frame compiled holds the code of the effects that are on,
        // and none of the others'.
        let source = painterly::render::passes::generate::source(&frame.generate.unwrap());
        assert_eq!(
            source.contains("sample_direction("),
            e.tangent_align,
            "{label}"
        );
        assert_eq!(source.contains("raw_scale"), e.depth_scale, "{label}");
        assert_eq!(source.contains("st.color_var"), e.color_variance, "{label}");
        let g = frame.gbuffer.as_ref().unwrap();
        assert_eq!(g.direction.is_empty(), !e.tangent_align, "{label}");
        if let painterly::gpu::Timings::Gpu(passes) = &frame.timings {
            let names: Vec<&str> = passes.iter().map(|(n, _)| *n).collect();
            assert_eq!(names, p.pass_names(), "{label}");
        }
        check_against_cpu(label, &frame);
    }
}

/// Every Generate variant, at each G-buffer precision, against the CPU twin on the GPU's own
/// G-buffer.
#[test]
fn every_variant_matches_the_cpu_twin() {
    let mut base = settings(160, 120, 5);
    base.cell = 2;
    let scene = builtin_scene(Builtin::Torus, &base);
    let directions = [
        (DirectionSource::Fixed, DirectionSampling::Nearest),
        (DirectionSource::Auto, DirectionSampling::Nearest),
        (DirectionSource::Auto, DirectionSampling::Bilinear),
        (DirectionSource::Auto, DirectionSampling::Tensor),
        (DirectionSource::Image, DirectionSampling::Nearest),
        (DirectionSource::Image, DirectionSampling::Tensor),
    ];
    let mut variants = std::collections::HashSet::new();
    for (direction, sampling) in directions {
        for bits in 0..8u32 {
            let mut s = base.clone();
            s.effects.direction = direction;
            s.effects.depth_scale = bits & 1 != 0;
            s.effects.color_variance = bits & 2 != 0;
            s.accuracy.direction_sampling = sampling;
            s.accuracy.tensor_radius = 2;
            s.accuracy.color_sampling = if bits & 4 != 0 {
                ColorSampling::Footprint
            } else {
                ColorSampling::Center
            };
            s.accuracy.precision =
                [Precision::U8, Precision::F16, Precision::F32][bits as usize % 3];
            let frame = render(&scene, &s);
            let v = frame.generate.unwrap();
            variants.insert(v);
            let exact = sampling == DirectionSampling::Nearest
                && direction != DirectionSource::Image
                && bits & 4 == 0;
            check_against_cpu_within(
                &format!("{:?} {:?}", v.defines(), s.accuracy.precision),
                &frame,
                if exact { 0.0 } else { 0.005 },
            );
        }
    }
    assert_eq!(variants.len(), 48);
}

fn mean_abs_diff(a: &image::RgbaImage, b: &image::RgbaImage) -> (f64, usize) {
    let mut sum = 0u64;
    let mut changed = 0;
    for (p, q) in a.pixels().zip(b.pixels()) {
        let d: u32 = (0..3).map(|k| p.0[k].abs_diff(q.0[k]) as u32).sum();
        sum += d as u64;
        changed += usize::from(d > 0);
    }
    (sum as f64 / (3.0 * a.len() as f64 / 4.0), changed)
}

/// Off where the effect had no influence: the same picture. On a scene where it has influence
/// (the torus), the same switch changes the picture, so each check can fail.
#[test]
fn an_effect_without_influence_changes_nothing_when_off() {
    // Plane facing the camera: constant depth, zero curvature (no trusted surface direction),
    // no highlight strength, no colour variance amount.
    let mut flat = settings(200, 150, 3);
    flat.effects.direction = DirectionSource::Surface;
    flat.gooch.highlight = 0.0;
    flat.style.color_variance = 0.0;
    let plane = builtin_scene(Builtin::Plane, &flat);
    let mut lively = settings(200, 150, 3);
    lively.effects.direction = DirectionSource::Surface;
    let knot = builtin_scene(Builtin::Torus, &lively);
    let on_plane = render(&plane, &flat);
    let on_knot = render(&knot, &lively);
    for effect in [
        Effect::DepthScale,
        Effect::TangentAlign,
        Effect::Highlight,
        Effect::ColorVariance,
    ] {
        let off = render(&plane, &with_effects(&flat, &[effect]));
        let (mad, changed) = mean_abs_diff(&on_plane.image, &off.image);
        println!("{effect:?} off on the plane: mean |diff| {mad:.5}/255, {changed} pixels changed");
        let (a, b) = (
            on_plane.strokes.as_ref().unwrap(),
            off.strokes.as_ref().unwrap(),
        );
        assert_eq!(a.len(), b.len(), "{effect:?}");
        for (x, y) in a.iter().zip(b) {
            assert_eq!(
                (x.id, x.center, x.color),
                (y.id, y.center, y.color),
                "{effect:?}"
            );
            assert_eq!(x.angle, y.angle, "{effect:?}");
            // Depth is linearised from the depth buffer: within float rounding of one value.
            for k in 0..2 {
                assert!((x.half_size[k] - y.half_size[k]).abs() <= 1e-5 * x.half_size[k]);
            }
        }
        if effect == Effect::DepthScale {
            // Sizes differ by the rounding of the linearised depth (~1e-6): at most a few edge
            // pixels move by one 8-bit step.
            assert!(mad < 0.01 && changed < 200, "{effect:?}: {mad} {changed}");
        } else {
            assert_eq!(
                on_plane.image, off.image,
                "{effect:?} off changed the plane"
            );
        }
        let knot_off = render(&knot, &with_effects(&lively, &[effect]));
        let (mad, _) = mean_abs_diff(&on_knot.image, &knot_off.image);
        println!("{effect:?} off on the torus: mean |diff| {mad:.3}/255");
        assert!(
            mad > 0.05,
            "{effect:?} off did not change the torus ({mad})"
        );
    }
}

/// The underpainting off leaves only strokes on the background colour: where no stroke lands
/// the canvas is the background (within 2 levels: a mipmapped brush leaves a trace of coverage
/// to the edges of its quad); the plan has no underpainting draw.
#[test]
fn underpainting_off_paints_strokes_on_the_background() {
    let mut s = settings(160, 120, 2);
    s.cell = 8;
    // Strokes as long as a cell: sparse enough to leave gaps wherever they are placed.
    s.style.length = 1.0;
    s.effects.underpainting = false;
    let scene = builtin_scene(Builtin::Sphere, &s);
    let frame = render(&scene, &s);
    let bg = s.background.to_array().map(|c| (c * 255.0).round() as u8);
    let g = frame.gbuffer.as_ref().unwrap();
    let mut object_bg = 0;
    for (i, p) in frame.image.pixels().enumerate() {
        let near = p.0[..3].iter().zip(&bg).all(|(a, b)| a.abs_diff(*b) <= 2);
        if g.color[i][3] == 1.0 && near {
            object_bg += 1;
        }
    }
    assert!(
        object_bg > 0,
        "no gaps between sparse strokes show the background"
    );
    assert!(!plan(&s, &scene).passes[4].kind.contains("underpainting"));
}

#[test]
fn the_scene_defaults_are_every_effect_on_but_paint_and_canvas() {
    // The default scene file, an empty scene file and the code's defaults agree: every effect
    // on but impasto and canvas (a frame's look stays the first version's unless a scene asks),
    // the automatic direction field, the same accuracy knobs.
    let file = SceneSpec::builtin("knot").unwrap().settings;
    let empty = SceneSpec::parse("", "empty.toml", std::path::Path::new("."))
        .unwrap()
        .settings;
    let flags = |e: &Effects| Effect::ALL.map(|x| e.get(x));
    let defaults =
        Effect::ALL.map(|x| !matches!(x, Effect::Impasto | Effect::Canvas | Effect::Shadows));
    for (name, s) in [
        ("knot.toml", &file),
        ("an empty file", &empty),
        ("RenderSettings::default()", &RenderSettings::default()),
    ] {
        assert_eq!(flags(&s.effects), defaults, "{name}: {:?}", s.effects);
        assert_eq!(s.effects.direction, DirectionSource::Auto, "{name}");
        assert_eq!(s.accuracy, Accuracy::default(), "{name}");
    }
    // Each effect switched clears or sets its own flag and no other.
    for (i, effect) in Effect::ALL.into_iter().enumerate() {
        let mut e = file.effects;
        e.set(effect, !defaults[i]);
        let mut want = defaults;
        want[i] = !defaults[i];
        assert_eq!(flags(&e), want, "{effect:?} switched");
    }
    // The struct's fields and the list agree: each field is one effect's.
    assert_eq!(
        [
            file.effects.tangent_align,
            file.effects.depth_scale,
            file.effects.color_variance,
            file.effects.highlight,
            file.effects.underpainting,
            file.effects.lod_fade,
            file.effects.stroke_occlusion,
            file.effects.vertex_color,
            file.effects.texture,
            file.effects.impasto,
            file.effects.canvas,
            file.effects.shadows,
        ],
        defaults
    );
}
