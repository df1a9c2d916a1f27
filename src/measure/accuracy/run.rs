//! Measuring the rows: every case's frames interleaved round by round, each compared with the
//! torus's known directions and the reference picture.

use super::*;
use crate::measure::harness::{Harness, pass_medians};

/// Renders every case [`Harness::frames`] times after a warm-up round, interleaved, plus once
/// with readback for the metrics.
fn measure(h: &mut Harness<'_>, scenes: &[(Scene, Case)]) -> Result<Vec<Row>> {
    // The colour error's blur: half the default stroke length at 960 px wide, the same for
    // every row so that rows compare.
    let full = base_settings(false)?;
    let stroke_scale = 0.5 * full.style.length * full.cell as f32;
    // Identical frames (a knob's default is every other knob's default too) are rendered once.
    let mut unique: Vec<usize> = Vec::new();
    let same = |a: &Case, b: &Case| a.settings == b.settings && a.noise_deg == b.noise_deg;
    let slot: Vec<usize> = scenes
        .iter()
        .enumerate()
        .map(
            |(i, (_, c))| match unique.iter().position(|&u| same(&scenes[u].1, c)) {
                Some(k) => k,
                None => {
                    unique.push(i);
                    unique.len() - 1
                }
            },
        )
        .collect();
    let refs: Vec<(&Scene, &RenderSettings)> = unique
        .iter()
        .map(|&u| (&scenes[u].0, &scenes[u].1.settings))
        .collect();
    let what = format!("accuracy ({} distinct frames)", unique.len());
    let times = h.timed_rounds(&what, &refs, &[], &[])?;
    let renderer = h.renderer;
    let mut rows = Vec::new();
    for ((scene, case), &i) in scenes.iter().zip(&slot) {
        let s = &case.settings;
        let frame = renderer.render(scene, s, Readback::ALL)?;
        let passes = pass_medians(&times[i]);
        // The sum of the per-pass medians, so that the columns add up.
        let frame_ms = passes.iter().map(|(_, ms)| ms).sum();
        let iqr = {
            let mut v: Vec<f64> = times[i].iter().map(|t| knob_time(case.knob, t)).collect();
            v.sort_by(f64::total_cmp);
            let q = |f: f64| v[((v.len() - 1) as f64 * f).round() as usize];
            q(0.75) - q(0.25)
        };

        let g = frame.gbuffer.as_ref().context("G-buffer readback")?;
        let strokes = frame.strokes.as_ref().context("stroke readback")?;
        let vp = scene
            .camera
            .camera(s.width as f32 / s.height as f32)
            .view_projection();
        let inv = vp.inverse();
        let viewport = (s.width as f32, s.height as f32);
        let (mut measured, mut truth) = (Vec::new(), Vec::new());
        let (mut trusted_measured, mut trusted_truth) = (Vec::new(), Vec::new());
        let mut trusted = 0usize;
        for st in strokes {
            let (x, y) = (st.center[0] as u32, st.center[1] as u32);
            let d = g.depth[g.index(x, y)];
            let p = unproject(&inv, viewport, st.center[0], st.center[1], d);
            let t = torus_direction(p, case.truth);
            let true_angle = screen_angle(&vp, viewport, p, t);
            measured.push(st.angle);
            truth.push(true_angle);
            if st.angle != frame.params.style.fallback_angle {
                trusted += 1;
                trusted_measured.push(st.angle);
                trusted_truth.push(true_angle);
            }
        }
        let object: Vec<bool> = g.color.iter().map(|c| c[3] > 0.5).collect();
        let mask = s.brush.mask()?;
        let coverage = metrics::coverage(strokes, &mask, &object, s.width, s.height);
        let gooch = RgbImage {
            width: s.width,
            height: s.height,
            pixels: g
                .color
                .iter()
                .map(|c| {
                    if c[3] > 0.5 {
                        [c[0], c[1], c[2]]
                    } else {
                        s.background.to_array()
                    }
                })
                .collect(),
        };
        let sigma = stroke_scale * s.width as f32 / 960.0;
        let delta_e =
            metrics::delta_e2000(&RgbImage::from_rgba8(&frame.image), &gooch, &object, sigma);
        let row = Row {
            knob: case.knob,
            option: case.option.clone(),
            strokes: frame.args.instance_count,
            frame_ms,
            passes,
            knob_spread_ms: 0.5 * iqr,
            knob_error_ms: 0.93 * iqr / (times[i].len() as f64).sqrt(),
            orientation: metrics::orientation_error(&measured, &truth),
            orientation_trusted: metrics::orientation_error(&trusted_measured, &trusted_truth),
            trusted_pct: 100.0 * trusted as f64 / strokes.len().max(1) as f64,
            coverage,
            delta_e,
            accuracy: s.accuracy,
            cell: s.cell,
        };
        h.progress(&format!(
            "accuracy: {} {}: {:.2} ms, orientation {:.2} deg, dE {:.2}",
            row.knob, row.option, row.frame_ms, row.orientation.mean_deg, row.delta_e
        ));
        rows.push(row);
    }
    Ok(rows)
}

/// Measures every case, then the recommended preview and final settings.
pub fn run(h: &mut Harness<'_>) -> Result<Vec<Row>> {
    let quick = h.quick;
    let cases = cases(quick)?;
    let scenes: Vec<(Scene, Case)> = cases
        .into_iter()
        .map(|c| Ok((scene_of(&c)?, c)))
        .collect::<Result<_>>()?;
    let mut rows = measure(h, &scenes)?;
    let base = base_settings(quick)?;
    let mut picked = Vec::new();
    for (name, preview) in [("preview", true), ("final", false)] {
        let (a, cell) = recommend(&rows, &base, preview);
        let mut s = base.clone();
        s.accuracy = a;
        s.cell = cell;
        let case = Case {
            knob: "recommended",
            option: format!("{name}: {}", describe(&a, cell)),
            settings: s,
            truth: Truth::Tube,
            noise_deg: 0.0,
            textured: false,
        };
        picked.push((scene_of(&case)?, case));
    }
    rows.extend(measure(h, &picked)?);
    Ok(rows)
}
