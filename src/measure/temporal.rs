//! `painterly bench accuracy`, its second table: the knobs that decide how a sequence moves
//! (the anchor, the brush filter, the surface anchor's fade band, depth tolerance and seed
//! count), each priced in frame time against the coherence metrics of a 1-degree turntable
//! ([`crate::measure::coherence`]) and the coverage of its first frame
//! ([`crate::measure::metrics::coverage`]).
//!
//! The scene is the default one (the knot) at a reduced size; every knob is swept with the
//! others at their defaults, and the surface anchor's own knobs with the surface anchor.
//! Times are medians of GPU timestamps over frames interleaved round by round, as in the first
//! table.

use std::fmt::Write as _;

use anyhow::Result;

use crate::measure::coherence::{self, FrameData};
use crate::measure::harness::{Harness, pass_medians};
use crate::measure::metrics::{self, Coverage};
use crate::measure::report::{
    Col::{L, R},
    Table,
};
use crate::render::Readback;
use crate::render::{Frame, Object};
use crate::scene::Scene;
use crate::scene::camera::OrbitCamera;
use crate::settings::RenderSettings;
use crate::settings::effects::{Anchor, BrushFilter};
use crate::settings::scene_file::SceneSpec;

/// One knob setting to measure.
#[derive(Clone, Debug)]
pub struct Case {
    /// The knob.
    pub knob: &'static str,
    /// Its setting, as the report prints it.
    pub option: String,
    /// The frame's settings.
    pub settings: RenderSettings,
}

/// One measured row.
#[derive(Clone, Debug)]
pub struct Row {
    /// The knob.
    pub knob: &'static str,
    /// Its setting.
    pub option: String,
    /// Strokes drawn in the first frame.
    pub strokes: u32,
    /// Sum of the per-pass medians, ms.
    pub frame_ms: f64,
    /// Mean over the pairs of the motion-compensated difference, 8-bit levels.
    pub difference: f64,
    /// Mean over the pairs of the stroke persistence, %.
    pub persistence_pct: f64,
    /// Mean over the pairs of the sliding, px.
    pub sliding_px: f64,
    /// Gaps and spill of the first frame.
    pub coverage: Coverage,
}

/// Degrees the camera turns per frame.
pub const STEP_DEG: f32 = 1.0;

/// Consecutive pairs each row's coherence is the mean of.
pub fn pairs(quick: bool) -> u32 {
    if quick { 1 } else { 3 }
}

/// The frame size of the rows.
pub fn size(quick: bool) -> (u32, u32) {
    if quick { (320, 180) } else { (640, 360) }
}

/// The default scene at the bench's size.
fn base(quick: bool) -> Result<(Scene, RenderSettings)> {
    let mut spec = SceneSpec::builtin("knot")?;
    (spec.settings.width, spec.settings.height) = size(quick);
    Ok((spec.build()?.0, spec.settings))
}

/// The cases: each knob swept with the others at their defaults.
pub fn cases(quick: bool) -> Result<Vec<Case>> {
    let (_, base) = base(quick)?;
    let mut out = Vec::new();
    let mut add = |knob: &'static str, option: String, f: &dyn Fn(&mut RenderSettings)| {
        let mut s = base.clone();
        f(&mut s);
        out.push(Case {
            knob,
            option,
            settings: s,
        });
    };
    for anchor in [Anchor::Screen, Anchor::Surface] {
        add("anchor", format!("{anchor:?}").to_lowercase(), &|s| {
            s.anchor = anchor
        });
    }
    // The default first: the table prices the others against it.
    let filters: &[BrushFilter] = if quick {
        &[BrushFilter::Trilinear, BrushFilter::Bilinear]
    } else {
        &[
            BrushFilter::Trilinear,
            BrushFilter::Bilinear,
            BrushFilter::Anisotropic,
        ]
    };
    for &f in filters {
        add("brush filter", format!("{f:?}").to_lowercase(), &|s| {
            s.accuracy.brush_filter = f
        });
    }
    let surface = |s: &mut RenderSettings| s.anchor = Anchor::Surface;
    let bands: &[f32] = if quick {
        &[0.3, 0.8]
    } else {
        &[0.3, 0.1, 0.5, 0.8]
    };
    for &b in bands {
        add("fade band", format!("{b}"), &|s| {
            surface(s);
            s.fade_band = b;
        });
    }
    let tolerances: &[f32] = if quick { &[0.01] } else { &[0.01, 0.003, 0.03] };
    for &t in tolerances {
        add("depth tolerance", format!("{t}"), &|s| {
            surface(s);
            s.depth_tolerance = t;
        });
    }
    let seeds: &[u32] = if quick {
        &[100_000]
    } else {
        &[500_000, 100_000, 2_000_000]
    };
    for &n in seeds {
        add("seeds", format!("{n}"), &|s| {
            surface(s);
            s.seeds = n;
        });
    }
    Ok(out)
}

/// Frame `n` of the turntable: the fitted camera turned by `n` steps.
fn turned(base: &OrbitCamera, n: u32) -> OrbitCamera {
    OrbitCamera {
        yaw_deg: base.yaw_deg + STEP_DEG * n as f32,
        ..*base
    }
}

/// Times every case (`frames` interleaved rounds after a warm-up), then renders each one's
/// turntable for the coherence and its first frame for the coverage.
pub fn run(h: &mut Harness<'_>) -> Result<Vec<Row>> {
    let quick = h.quick;
    let (scene, _) = base(quick)?;
    let cases = cases(quick)?;
    // A knob's default is every other knob's default too: identical frames are timed once.
    let mut unique: Vec<&RenderSettings> = Vec::new();
    let slot: Vec<usize> = cases
        .iter()
        .map(|c| match unique.iter().position(|u| **u == c.settings) {
            Some(k) => k,
            None => {
                unique.push(&c.settings);
                unique.len() - 1
            }
        })
        .collect();
    let refs: Vec<(&Scene, &RenderSettings)> = unique.iter().map(|s| (&scene, *s)).collect();
    let what = format!("temporal knobs ({} distinct frames)", unique.len());
    let times = h.timed_rounds(&what, &refs, &[], &[])?;
    let renderer = h.renderer;
    let mesh = renderer.upload_mesh(&scene.mesh)?;
    let objects = [Object::new(&mesh)];
    let mut rows = Vec::new();
    for (case, &i) in cases.iter().zip(&slot) {
        let s = &case.settings;
        let mut data: Vec<FrameData> = Vec::new();
        let mut coherences = Vec::new();
        let mut strokes = 0;
        let mut coverage = Coverage::default();
        for n in 0..=pairs(quick) {
            let camera = turned(&scene.camera, n);
            let frame =
                renderer.render_frame(&Frame::orbit(&objects, &camera, s), Readback::ALL)?;
            if n == 0 {
                strokes = frame.args.instance_count;
                let object: Vec<bool> = frame
                    .gbuffer
                    .as_ref()
                    .map(|g| g.color.iter().map(|c| c[3] > 0.5).collect())
                    .unwrap_or_default();
                coverage = metrics::coverage(
                    frame.strokes.as_deref().unwrap_or_default(),
                    &s.brush.mask()?,
                    &object,
                    s.width,
                    s.height,
                );
            }
            data.push(FrameData::of_frame(frame, &camera, s)?);
            if let [.., a, b] = data.as_slice() {
                coherences.push(coherence::between(a, b));
            }
        }
        let mean = |f: fn(&coherence::Coherence) -> f64| {
            coherences.iter().map(f).sum::<f64>() / coherences.len().max(1) as f64
        };
        let row = Row {
            knob: case.knob,
            option: case.option.clone(),
            strokes,
            frame_ms: pass_medians(&times[i]).iter().map(|(_, ms)| ms).sum(),
            difference: mean(|c| c.difference),
            persistence_pct: mean(|c| c.persistence_pct),
            sliding_px: mean(|c| c.sliding_px),
            coverage,
        };
        h.progress(&format!(
            "temporal knobs: {} {}: {:.2} ms, difference {:.2}, persistence {:.1} %",
            row.knob, row.option, row.frame_ms, row.difference, row.persistence_pct
        ));
        rows.push(row);
    }
    Ok(rows)
}

/// The table (Markdown), each row's time also against its knob's first row.
pub fn table(rows: &[Row]) -> String {
    let mut t = Table::new(&[
        L("knob"),
        L("option"),
        R("strokes"),
        R("frame ms"),
        R("time change"),
        R("difference"),
        R("persistence"),
        R("sliding"),
        R("gaps %"),
        R("spill %"),
    ]);
    for r in rows {
        let first = rows.iter().find(|f| f.knob == r.knob).unwrap_or(r);
        let change = if std::ptr::eq(first, r) {
            "(first)".to_string()
        } else {
            format!("{:+.1} %", 100.0 * (r.frame_ms / first.frame_ms - 1.0))
        };
        t.row(vec![
            r.knob.to_string(),
            r.option.to_string(),
            r.strokes.to_string(),
            format!("{:.2}", r.frame_ms),
            change,
            format!("{:.2}", r.difference),
            format!("{:.1} %", r.persistence_pct),
            format!("{:.3} px", r.sliding_px),
            format!("{:.2}", r.coverage.gaps_pct),
            format!("{:.2}", r.coverage.spill_pct),
        ]);
    }
    t.markdown()
}

/// The CSV (a header and a row per measured row).
pub fn csv(rows: &[Row], date: &str, adapter: &str) -> String {
    let mut c = String::from(
        "date,adapter,knob,option,strokes,frame_ms,difference,persistence_pct,sliding_px,gaps_pct,spill_pct\n",
    );
    for r in rows {
        let _ = writeln!(
            c,
            "{date},\"{adapter}\",{},\"{}\",{},{:.4},{:.4},{:.4},{:.4},{:.4},{:.4}",
            r.knob,
            r.option,
            r.strokes,
            r.frame_ms,
            r.difference,
            r.persistence_pct,
            r.sliding_px,
            r.coverage.gaps_pct,
            r.coverage.spill_pct
        );
    }
    c
}
