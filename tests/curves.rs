//! Long curved strokes (`[brush] shape = "curve"`): GPU = CPU twin on the control points and
//! on the points each ribbon is drawn through, the ribbons drawn through fewer points keep the
//! picture, and the hard cases: a trace into an untrusted or zero field stops (finite), a trace
//! that turns back, maximum length 0, one segment.

mod common;

use painterly::cpu::generate::{Sample, drawn_points, owner, trace};
use painterly::scene::mesh::shapes::Builtin;
use painterly::settings::StrokeShape;
use painterly::settings::effects::DirectionSource;
use painterly::{FrameOutput, RenderSettings};

fn settings() -> RenderSettings {
    RenderSettings {
        width: 320,
        height: 200,
        cell: 8,
        shape: StrokeShape::Curve,
        ..RenderSettings::default()
    }
}

/// `b` seen from yaw 20, pitch 15.
fn render(b: Builtin, s: &RenderSettings) -> FrameOutput {
    common::render(&common::builtin_scene_from(b, s, 20.0, 15.0), s)
}

/// Each stroke's control points against the CPU twin's trace from the same G-buffer; returns
/// the strokes' traced lengths in pixels.
fn check_against_cpu(label: &str, f: &FrameOutput) -> Vec<f32> {
    let n = f.params.curve_points as usize;
    let strokes = f.strokes.as_ref().unwrap();
    let curves = f.curves.as_ref().expect("curves read back");
    assert_eq!(curves.len(), strokes.len() * n, "{label}");
    let steps = f.curve_steps.as_ref().expect("curve steps read back");
    assert_eq!(steps.len(), strokes.len(), "{label}");
    let drawn = f.curve_drawn.as_ref().expect("drawn points read back");
    assert_eq!(drawn.len(), strokes.len(), "{label}");
    let tolerance = f.params.curve_tolerance;
    let (mut drawn_differ, mut segments, mut all_steps) = (0usize, 0u64, 0u64);
    let g = f.gbuffer.as_ref().unwrap();
    let v = f.generate.unwrap();
    let (mut worst, mut differ) = (0.0f32, 0usize);
    let mut lengths = Vec::new();
    for (k, st) in strokes.iter().enumerate() {
        let gpu = &curves[k * n..(k + 1) * n];
        assert!(
            gpu.iter().flatten().all(|c| c.is_finite()),
            "{label}: {gpu:?}"
        );
        let px = (st.center[0] as u32, st.center[1] as u32);
        let s = Sample {
            px,
            pos: st.center,
            object: owner(g, px),
            paint: [1.0; 4],
        };
        let cpu = trace(&f.params, &v, g, &f.styles, st, &s);
        // The steps the ribbon's arc length is read from: the trace's points that are not the
        // last one repeated, and the CPU twin's where its points agree.
        let moved = |c: &[[f32; 2]]| c.windows(2).filter(|w| w[0] != w[1]).count() as u32;
        assert_eq!(steps[k], moved(gpu), "{label}: stroke {k}: {gpu:?}");
        // The ribbon's points: the first and the last of the trace among them, none past it,
        // and the twin's choice from the GPU's own points (a distance within rounding of the
        // tolerance may choose the other way).
        assert_eq!(drawn[k] & 1, 1, "{label}: stroke {k}");
        assert_eq!(
            drawn[k] >> steps[k],
            1,
            "{label}: stroke {k}: {:b}",
            drawn[k]
        );
        if drawn[k] != drawn_points(gpu, steps[k], tolerance) {
            drawn_differ += 1;
        }
        segments += u64::from(drawn[k].count_ones() - 1);
        all_steps += u64::from(steps[k]);
        let d = gpu
            .iter()
            .zip(&cpu)
            .map(|(a, b)| (a[0] - b[0]).abs().max((a[1] - b[1]).abs()))
            .fold(0.0f32, f32::max);
        // A step that lands within rounding of a threshold may stop one side a point early.
        if d > 1e-2 {
            differ += 1;
        } else {
            assert_eq!(steps[k], moved(&cpu), "{label}: stroke {k}");
            worst = worst.max(d);
        }
        lengths.push(
            gpu.windows(2)
                .map(|w| ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt())
                .sum(),
        );
    }
    eprintln!(
        "{label}: {} curves of {n} points, {differ} differ, the rest within {worst} px; \
         drawn through {segments} segments of {all_steps} steps ({drawn_differ} differ)",
        strokes.len()
    );
    assert!(strokes.len() > 50, "{label}");
    assert!(
        drawn_differ as f64 <= 0.01 * strokes.len() as f64,
        "{label}: {drawn_differ} differ"
    );
    if tolerance <= 0.0 {
        assert_eq!(
            segments, all_steps,
            "{label}: a tolerance of 0 draws every step"
        );
    }
    assert!(
        differ as f64 <= 0.01 * strokes.len() as f64,
        "{label}: {differ} differ"
    );
    lengths
}

#[test]
fn curve_strokes_match_the_cpu_twin_and_follow_the_field() {
    let s = settings();
    let f = render(Builtin::Torus, &s);
    assert!(f.generate.is_some_and(|v| v.curve));
    assert_eq!(f.args.vertex_count, 2 * 9);
    let lengths = check_against_cpu("torus, mesh field", &f);
    // Most traces run their full length on the smooth torus: longer than the straight dab.
    let dab = 2.0 * f.strokes.as_ref().unwrap()[0].half_size[0];
    let long = lengths.iter().filter(|&&l| l > dab).count();
    eprintln!("{long} of {} traces longer than a dab", lengths.len());
    assert!(long * 2 > lengths.len());
    // The image's own field, and no field (straight traces along the stroke's angle).
    for (label, direction) in [
        ("image field", DirectionSource::Image),
        ("no field", DirectionSource::Fixed),
    ] {
        let mut s = settings();
        s.effects.direction = direction;
        check_against_cpu(label, &render(Builtin::Knot, &s));
    }
}

#[test]
fn curve_hard_cases_stay_finite() {
    // A trace that runs into an untrusted field stops: the plane's flat shading gives the
    // image field nothing (zero gradient), so every trace stops at its centre.
    let mut s = settings();
    s.effects.direction = DirectionSource::Image;
    s.effects.highlight = false;
    let f = render(Builtin::Plane, &s);
    let lengths = check_against_cpu("flat plane, image field", &f);
    let stopped = lengths.iter().filter(|&&l| l == 0.0).count();
    eprintln!("{stopped} of {} traces stopped at once", lengths.len());
    // Maximum length 0: every point at the centre; one segment: two points.
    for (label, f) in [
        ("length 0", {
            let mut s = settings();
            s.curve_length = 0.0;
            render(Builtin::Sphere, &s)
        }),
        ("one segment", {
            let mut s = settings();
            s.max_segments = 1;
            render(Builtin::Sphere, &s)
        }),
        ("sixteen segments, a tight torus", {
            let mut s = settings();
            s.max_segments = 16;
            s.curve_length = 4.0;
            render(Builtin::Torus, &s)
        }),
    ] {
        let lengths = check_against_cpu(label, &f);
        if label == "length 0" {
            assert!(lengths.iter().all(|&l| l == 0.0));
        }
        if label == "one segment" {
            assert_eq!(f.params.curve_points, 2);
        }
        common::assert_finite(label, f.strokes.as_ref().unwrap());
    }
}

/// A ribbon drawn through fewer points of its trace (those the tolerance cannot drop) paints
/// the picture of one drawn through every point, within a small difference, with far fewer
/// segments; with no tolerance it draws every point.
#[test]
fn ribbons_through_fewer_points_keep_the_picture() {
    let exact = {
        let mut s = settings();
        s.curve_tolerance = 0.0;
        s.width = 640;
        s.height = 400;
        render(Builtin::Knot, &s)
    };
    let mut s = settings();
    s.width = 640;
    s.height = 400;
    assert_eq!(s.curve_tolerance, 0.25, "the default");
    let fewer = render(Builtin::Knot, &s);
    let count = |f: &FrameOutput| -> (u64, u64) {
        let drawn = f.curve_drawn.as_ref().unwrap();
        let steps = f.curve_steps.as_ref().unwrap();
        (
            drawn.iter().map(|d| u64::from(d.count_ones() - 1)).sum(),
            steps.iter().map(|&k| u64::from(k)).sum(),
        )
    };
    let (all, steps) = count(&exact);
    assert_eq!(all, steps);
    let (segments, steps_too) = count(&fewer);
    assert_eq!(steps, steps_too, "the same traces");
    eprintln!("{segments} segments drawn of {steps} steps");
    assert!(segments * 3 < steps * 2, "{segments} of {steps}");
    // The pictures, channel by channel in 8-bit levels.
    let (a, b) = (exact.image.as_raw(), fewer.image.as_raw());
    assert_eq!(a.len(), b.len());
    let diffs: Vec<u32> = a
        .iter()
        .zip(b)
        .map(|(&x, &y)| u32::from(x.abs_diff(y)))
        .collect();
    let mean = diffs.iter().sum::<u32>() as f64 / diffs.len() as f64;
    let far = diffs.iter().filter(|&&d| d > 16).count() as f64 / diffs.len() as f64;
    eprintln!(
        "mean difference {mean:.3} levels, {:.3} % of channels over 16 levels, worst {}",
        far * 100.0,
        diffs.iter().max().unwrap()
    );
    assert!(mean > 0.0, "a different construction");
    assert!(mean < 0.25, "{mean}");
    assert!(far < 0.002, "{far}");
}

/// Straight traces (no field: each along its stroke's angle) are ribbons of one segment drawn
/// through their first and last points, and paint what the ribbons of every step painted: the
/// brush's coordinates are affine over a straight ribbon either way.
#[test]
fn straight_ribbons_of_one_segment_paint_the_same() {
    let mut s = settings();
    s.effects.direction = DirectionSource::Fixed;
    s.width = 640;
    s.height = 400;
    let fewer = render(Builtin::Knot, &s);
    s.curve_tolerance = 0.0;
    let exact = render(Builtin::Knot, &s);
    let drawn = fewer.curve_drawn.as_ref().unwrap();
    let steps = fewer.curve_steps.as_ref().unwrap();
    for (d, &k) in drawn.iter().zip(steps) {
        assert_eq!(
            *d,
            1 | 1 << k,
            "one segment, first to last: {d:b} of {k} steps"
        );
    }
    let (a, b) = (exact.image.as_raw(), fewer.image.as_raw());
    let differ = a.iter().zip(b).filter(|(x, y)| x.abs_diff(**y) > 1).count();
    let worst = a.iter().zip(b).map(|(x, y)| x.abs_diff(*y)).max().unwrap();
    eprintln!("{differ} channels differ by more than a level, worst {worst}");
    assert!(differ as f64 <= 1e-4 * a.len() as f64, "{differ}");
}

/// Distance from `q` to the segment from `a` to `b`.
fn to_segment(q: [f32; 2], a: [f32; 2], b: [f32; 2]) -> f32 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let v = [q[0] - a[0], q[1] - a[1]];
    let dd = d[0] * d[0] + d[1] * d[1];
    let t = if dd > 0.0 {
        ((v[0] * d[0] + v[1] * d[1]) / dd).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((v[0] - d[0] * t).powi(2) + (v[1] - d[1] * t).powi(2)).sqrt()
}

/// One curve stroke alone on the background, its ribbon drawn through every point and through
/// fewer: the painted pixels lie along the trace (within its half width, the antialiased pixel
/// and the tolerance) and reach both of its ends, as the CPU reads them from the read-back
/// points.
#[test]
fn a_ribbon_paints_along_its_whole_trace() {
    for tolerance in [0.0, 0.25] {
        // The first seed whose one stroke traced at least four steps (deterministic).
        let (f, k) = (1..40)
            .find_map(|seed| {
                let mut s = settings();
                s.seed = seed;
                s.cell = 10;
                s.style.length = 4.0;
                s.max_strokes = Some(1);
                s.effects.underpainting = false;
                s.curve_tolerance = tolerance;
                let f = render(Builtin::Torus, &s);
                let k = f.curve_steps.as_ref().unwrap()[0];
                (k >= 4).then_some((f, k))
            })
            .expect("a stroke that traced four steps");
        let n = f.params.curve_points as usize;
        let points = &f.curves.as_ref().unwrap()[..n];
        let trace = &points[..=k as usize];
        let h = f.strokes.as_ref().unwrap()[0].half_size[1];
        let bg = f.image.get_pixel(0, 0).0;
        let mut painted = Vec::new();
        for (x, y, p) in f.image.enumerate_pixels() {
            if (0..3).any(|c| p.0[c].abs_diff(bg[c]) > 2) {
                painted.push([x as f32 + 0.5, y as f32 + 0.5]);
            }
        }
        let near = |q: [f32; 2]| {
            trace
                .windows(2)
                .map(|w| to_segment(q, w[0], w[1]))
                .fold(f32::INFINITY, f32::min)
        };
        let off = painted.iter().map(|&q| near(q)).fold(0.0f32, f32::max);
        let to_end = |e: [f32; 2]| {
            painted
                .iter()
                .map(|q| ((q[0] - e[0]).powi(2) + (q[1] - e[1]).powi(2)).sqrt())
                .fold(f32::INFINITY, f32::min)
        };
        let (first, last) = (to_end(trace[0]), to_end(trace[k as usize]));
        let step =
            ((trace[1][0] - trace[0][0]).powi(2) + (trace[1][1] - trace[0][1]).powi(2)).sqrt();
        eprintln!(
            "tolerance {tolerance}: {k} steps of {step:.2} px, half width {h:.2}, drawn {:b}; \
             {} pixels painted, the farthest {off:.2} px off the trace, ends {first:.2} and \
             {last:.2} px from a painted pixel",
            f.curve_drawn.as_ref().unwrap()[0],
            painted.len()
        );
        assert!(step > 3.0, "{step}");
        assert!(painted.len() > 50);
        assert!(off <= h + 1.5 + tolerance, "{off}");
        assert!(first < 2.5 && last < 2.5, "{first}, {last}");
    }
}
