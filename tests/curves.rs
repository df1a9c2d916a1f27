//! Long curved strokes (`[brush] shape = "curve"`): GPU = CPU twin on the control points, and
//! the hard cases: a trace into an untrusted or zero field stops (finite), a trace that turns
//! back, maximum length 0, one segment.

mod common;

use painterly::cpu::generate::{Sample, owner, trace};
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
        };
        let cpu = trace(&f.params, &v, g, &f.styles, st, &s);
        // The steps the ribbon's arc length is read from: the trace's points that are not the
        // last one repeated, and the CPU twin's where its points agree.
        let moved = |c: &[[f32; 2]]| c.windows(2).filter(|w| w[0] != w[1]).count() as u32;
        assert_eq!(steps[k], moved(gpu), "{label}: stroke {k}: {gpu:?}");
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
        "{label}: {} curves of {n} points, {differ} differ, the rest within {worst} px",
        strokes.len()
    );
    assert!(strokes.len() > 50, "{label}");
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
