//! `painterly bench accuracy`: every accuracy knob's error and time, measured in the same run,
//! on a torus whose true directions are known analytically (its UV tangent runs around the ring,
//! its largest principal curvature around the tube). Frames of all rows are interleaved round by
//! round, so drift on the machine hits every row alike; times are medians of GPU timestamps.
//!
//! The error metrics are in [`crate::measure::metrics`]. Strokes are measured with no angle jitter and no
//! colour jitter, so what is left is the knob's own error. From the table, a preview and a final
//! setting are picked by a stated rule ([`recommend`]) and measured as two more rows.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use glam::{Mat4, Vec3};

use crate::scene::camera::unproject;

use crate::measure::metrics::{self, AngleError, Coverage, RgbImage};
use crate::render::Readback;
use crate::scene::Scene;
use crate::settings::RenderSettings;
use crate::settings::effects::{
    Accuracy, ColorSampling, DirectionSampling, DirectionSource, Precision,
};
use crate::settings::scene_file::SceneSpec;

mod cases;
mod report;
mod run;

pub use cases::cases;
use cases::scene_of;
pub use report::{layers_claim, price_list, table, write_outputs};
pub use run::run;

/// The analytic direction field a row is measured against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Truth {
    /// Around the torus's ring (its UV tangent, the u direction).
    Ring,
    /// Around the tube (the largest principal curvature: 1 / minor radius).
    Tube,
}

/// Major and minor radius of the built-in torus (`Builtin::Torus`), around the z axis.
pub const TORUS: (f32, f32) = (1.0, 0.4);

/// The true stroke direction at a point `p` on the torus (world space, unit).
pub fn torus_direction(p: Vec3, truth: Truth) -> Vec3 {
    let ring = Vec3::new(-p.y, p.x, 0.0).normalize_or_zero();
    match truth {
        Truth::Ring => ring,
        Truth::Tube => {
            let radial = Vec3::new(p.x, p.y, 0.0).normalize_or_zero();
            let normal = (p - radial * TORUS.0).normalize_or_zero();
            normal.cross(ring).normalize_or_zero()
        }
    }
}

/// The screen angle (radians, y up) of world direction `t` at world point `p`: the derivative
/// of the projection, as the G-buffer shader projects directions.
pub fn screen_angle(view_proj: &Mat4, viewport: (f32, f32), p: Vec3, t: Vec3) -> f32 {
    let c = *view_proj * p.extend(1.0);
    let dc = *view_proj * t.extend(0.0);
    let dx = (dc.x * c.w - c.x * dc.w) * viewport.0;
    let dy = (dc.y * c.w - c.y * dc.w) * viewport.1;
    dy.atan2(dx)
}

/// One knob setting to measure.
#[derive(Clone, Debug)]
pub struct Case {
    /// The knob measured.
    pub knob: &'static str,
    /// Its setting, as the report prints it.
    pub option: String,
    /// The frame's settings.
    pub settings: RenderSettings,
    /// The field the orientation is compared with.
    pub truth: Truth,
    /// Each vertex direction turned about its normal by up to this many degrees (a hash of
    /// the vertex index): a noisy field, as curvature from a scanned mesh is.
    pub noise_deg: f32,
    /// The torus painted with a checker texture ([`CHECKER`]): detail for the layers to find.
    pub textured: bool,
}

impl Case {
    /// A row compared with the tube's directions, on a clean field.
    fn tube(knob: &'static str, option: String, settings: RenderSettings, textured: bool) -> Self {
        Case {
            knob,
            option,
            settings,
            truth: Truth::Tube,
            noise_deg: 0.0,
            textured,
        }
    }
}

/// Knob of the layers-against-density rows on the checker-textured torus.
pub const CHECKER: &str = "layers vs density (checker texture)";
/// The same rows painted on the bare background (no underpainting), as Hertzmann's layers paint
/// on a blank canvas.
pub const CHECKER_BLANK: &str = "layers vs density (checker, no underpainting)";

/// One measured row.
#[derive(Clone, Debug)]
pub struct Row {
    /// The knob measured.
    pub knob: &'static str,
    /// Its setting.
    pub option: String,
    /// Strokes drawn.
    pub strokes: u32,
    /// Median GPU ms of the whole frame and of each pass.
    pub frame_ms: f64,
    /// Median milliseconds per pass.
    pub passes: Vec<(&'static str, f64)>,
    /// Half the interquartile range over the timed frames of the knob's time (its noise).
    pub knob_spread_ms: f64,
    /// The uncertainty of the median knob time: 0.93 IQR / sqrt(frames) (the standard error of
    /// a median for a normal spread).
    pub knob_error_ms: f64,
    /// Orientation error against the analytic field.
    pub orientation: AngleError,
    /// The orientation error of the strokes that took their angle from the field.
    pub orientation_trusted: AngleError,
    /// % of strokes whose angle came from the field (the rest took the fallback angle).
    pub trusted_pct: f64,
    /// Coverage gaps and spill.
    pub coverage: Coverage,
    /// Mean CIEDE2000 over the object, both images blurred at the stroke scale.
    pub delta_e: f64,
    /// The accuracy knobs of the frame.
    pub accuracy: Accuracy,
    /// Grid cell edge in pixels.
    pub cell: u32,
}

impl Row {
    /// Median milliseconds of pass `name` (0 if not timed).
    pub fn pass(&self, name: &str) -> f64 {
        self.passes
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(f64::NAN, |(_, ms)| *ms)
    }

    /// The time the knob changes: Generate's emit for sampling knobs, the frame otherwise.
    pub fn knob_ms(&self) -> f64 {
        knob_time(self.knob, &self.passes)
    }

    /// The measured numbers in the CSV's column order (frame_ms .. delta_e2000).
    pub fn numbers(&self) -> [f64; 10] {
        [
            self.frame_ms,
            self.knob_ms(),
            self.orientation.mean_deg,
            self.orientation.p95_deg,
            self.trusted_pct,
            self.orientation_trusted.mean_deg,
            self.orientation_trusted.p95_deg,
            self.coverage.gaps_pct,
            self.coverage.spill_pct,
            self.delta_e,
        ]
    }

    /// The error the knob is judged by.
    pub fn primary_error(&self) -> f64 {
        if self.knob.starts_with("direction") {
            self.orientation.mean_deg
        } else {
            self.delta_e
        }
    }
}

/// The knob of the noisy-field rows.
pub const NOISY: &str = "direction (noisy surface field)";
/// How far the noisy field's vertex directions are turned, at most (degrees).
pub const NOISE_DEG: f32 = 30.0;

/// The time a knob changes, from one frame's (or the medians') pass times: Generate's emit for
/// the sampling knobs, the whole frame otherwise.
fn knob_time(knob: &str, passes: &[(&'static str, f64)]) -> f64 {
    if knob.starts_with("direction") || knob == "colour" {
        passes
            .iter()
            .find(|(n, _)| *n == crate::render::passes::generate::EMIT)
            .map_or(f64::NAN, |(_, ms)| *ms)
    } else {
        passes.iter().map(|(_, ms)| ms).sum()
    }
}

/// The base of every case: the torus scene with no angle or colour jitter, on the screen grid
/// (one candidate per cell, so every knob is priced on the same strokes; the temporal table
/// sets each anchor itself).
pub fn base_settings(quick: bool) -> Result<RenderSettings> {
    let mut s = SceneSpec::builtin("torus")?.settings;
    s.anchor = crate::settings::effects::Anchor::Screen;
    (s.width, s.height) = if quick { (320, 180) } else { (960, 540) };
    s.style.angle_variance_deg = 0.0;
    s.effects.color_variance = false;
    s.effects.direction = DirectionSource::Surface;
    Ok(s)
}

/// Preview accepts an error up to this multiple of the knob's best.
pub const PREVIEW_FACTOR: f64 = 2.0;
/// Final accepts a cheaper option within this multiple of the least error.
pub const FINAL_FACTOR: f64 = 1.05;
/// Time differences below this share are taken for noise when picking (the two identical
/// "all on" rows of `bench effects` differ by up to about 4 % per pass on llvmpipe), and
/// below twice the measured uncertainty of the difference, whichever is larger.
pub const TIME_NOISE: f64 = 0.05;

/// Whether `r` is measured faster than `than` beyond the noise.
fn faster(r: &Row, than: &Row) -> bool {
    let error = 2.0 * r.knob_error_ms.hypot(than.knob_error_ms);
    r.knob_ms() < than.knob_ms() - error.max(than.knob_ms() * TIME_NOISE)
}

/// The setting a rule picks for one knob's rows.
fn pick<'a>(rows: &[&'a Row], preview: bool) -> &'a Row {
    let best = rows
        .iter()
        .map(|r| r.primary_error())
        .fold(f64::INFINITY, f64::min);
    // Rows come in sweep order, cheapest by design first (nearest before tensor, u8 before
    // f32, large cells before small); a later row wins only if it is faster by more than the
    // timing noise, so that noise alone never picks a setting.
    let cheapest_within = |limit: f64| {
        let mut pick: Option<&'a Row> = None;
        for r in rows.iter().copied().filter(|r| r.primary_error() <= limit) {
            if pick.is_none_or(|p| faster(r, p)) {
                pick = Some(r);
            }
        }
        pick.expect("the best row is within any limit above it")
    };
    if preview {
        cheapest_within(best * PREVIEW_FACTOR + 0.01)
    } else {
        cheapest_within(best * FINAL_FACTOR + 1e-4)
    }
}

/// Preview: for each knob, the cheapest option whose error is at most [`PREVIEW_FACTOR`] times
/// the knob's best. Final: the option with the least error, or a cheaper one within
/// [`FINAL_FACTOR`] of it. Direction sampling is judged on the noisy surface field (a clean
/// field is best read by the nearest texel; a noisy one is what smoothing is for).
pub fn recommend(rows: &[Row], base: &RenderSettings, preview: bool) -> (Accuracy, u32) {
    let of = |knob: &str| -> Vec<&Row> { rows.iter().filter(|r| r.knob == knob).collect() };
    let mut a = base.accuracy;
    let mut cell = base.cell;
    let direction = of(NOISY);
    if !direction.is_empty() {
        let r = pick(&direction, preview);
        a.direction_sampling = r.accuracy.direction_sampling;
        a.tensor_radius = r.accuracy.tensor_radius;
    }
    let colour = of("colour");
    if !colour.is_empty() {
        let r = pick(&colour, preview);
        a.color_sampling = r.accuracy.color_sampling;
        a.color_samples = r.accuracy.color_samples;
    }
    let precision = of("precision");
    if !precision.is_empty() {
        a.precision = pick(&precision, preview).accuracy.precision;
    }
    let density = of("density");
    if !density.is_empty() {
        cell = pick(&density, preview).cell;
    }
    (a, cell)
}

fn describe(a: &Accuracy, cell: u32) -> String {
    let direction = match a.direction_sampling {
        DirectionSampling::Tensor => format!("tensor r={}", a.tensor_radius),
        d => format!("{d:?}").to_lowercase(),
    };
    let colour = match a.color_sampling {
        ColorSampling::Footprint => format!("footprint k={}", a.color_samples),
        ColorSampling::Center => "center".into(),
    };
    format!(
        "direction {direction}, colour {colour}, precision {}, cell {cell}",
        format!("{:?}", a.precision).to_lowercase()
    )
}

#[cfg(test)]
mod tests {
    use super::report::{front, one_layer_at};
    use super::*;

    #[test]
    fn torus_truth_is_tangent_and_orthogonal() {
        let (r, a) = TORUS;
        for (theta, phi) in [(0.3f32, 0.5f32), (2.0, -1.0), (4.0, 3.0)] {
            let radial = Vec3::new(theta.cos(), theta.sin(), 0.0);
            let n = radial * phi.cos() + Vec3::Z * phi.sin();
            let p = radial * r + n * a;
            let (ring, tube) = (
                torus_direction(p, Truth::Ring),
                torus_direction(p, Truth::Tube),
            );
            assert!(ring.dot(n).abs() < 1e-5 && tube.dot(n).abs() < 1e-5);
            assert!(ring.dot(tube).abs() < 1e-5);
            // The tube direction is d/dphi of the parametrisation.
            let dphi = (-radial * phi.sin() + Vec3::Z * phi.cos()).normalize();
            assert!(tube.dot(dphi).abs() > 1.0 - 1e-5);
        }
    }

    #[test]
    fn one_layer_is_interpolated_at_the_layers_error() {
        let mut coarse = row(CHECKER, 8, 40.0, 3.0);
        coarse.strokes = 1000;
        let mut fine = row(CHECKER, 4, 60.0, 1.0);
        fine.strokes = 4000;
        let one = [&fine, &coarse];
        // Half way in error: half way in time, the geometric mean in strokes.
        let (strokes, ms) = one_layer_at(&one, 2.0).unwrap();
        assert!((strokes - 2000.0).abs() < 1e-6 && (ms - 50.0).abs() < 1e-9);
        assert!(one_layer_at(&one, 0.5).is_none() && one_layer_at(&one, 3.5).is_none());
        // A layered row better on every count than the coarse one is said to beat it.
        let mut layered = row(CHECKER, 8, 39.0, 2.5);
        layered.option = "2 layers from cell 8".into();
        layered.strokes = 900;
        coarse.option = "1 layer, cell 8".into();
        fine.option = "1 layer, cell 4".into();
        let text = layers_claim(&[coarse, fine, layered]);
        assert!(
            text.contains("2 layers from cell 8: dE00 2.50 with 900 strokes"),
            "{text}"
        );
        assert!(text.contains("than one layer at cell 8."), "{text}");
    }

    fn row(knob: &'static str, cell: u32, ms: f64, de: f64) -> Row {
        Row {
            knob,
            option: format!("cell {cell}"),
            strokes: 1,
            frame_ms: ms,
            passes: vec![(crate::render::passes::generate::EMIT, ms)],
            knob_spread_ms: 0.0,
            knob_error_ms: 0.0,
            orientation: AngleError::default(),
            orientation_trusted: AngleError::default(),
            trusted_pct: 100.0,
            coverage: Coverage::default(),
            delta_e: de,
            accuracy: Accuracy::default(),
            cell,
        }
    }

    #[test]
    fn preview_and_final_follow_the_stated_rule() {
        let base = RenderSettings::default();
        let rows = [
            row("density", 8, 10.0, 2.5),
            row("density", 5, 14.0, 1.6),
            row("density", 3, 20.0, 1.0),
            row("density", 2, 30.0, 0.98),
        ];
        // Preview: cheapest within 2x of the best (0.98): cell 5 (1.6); cell 8 (2.5) is not.
        assert_eq!(recommend(&rows, &base, true).1, 5);
        // Final: the least error (cell 2) or cheaper within 5 % of it: cell 3 (1.0 <= 1.029).
        assert_eq!(recommend(&rows, &base, false).1, 3);
        // Equal errors, times within the noise: the first (cheapest by design) stays.
        let tie = [row("density", 5, 10.0, 1.0), row("density", 3, 9.8, 1.0)];
        assert_eq!(recommend(&tie, &base, false).1, 5);
        let faster = [row("density", 5, 10.0, 1.0), row("density", 3, 9.0, 1.0)];
        assert_eq!(recommend(&faster, &base, false).1, 3);
        // 10 % faster, but each median uncertain by 0.6 ms: 2 x 0.85 ms > 1 ms, so noise.
        let noisy: Vec<Row> = faster
            .iter()
            .cloned()
            .map(|r| Row {
                knob_error_ms: 0.6,
                ..r
            })
            .collect();
        assert_eq!(recommend(&noisy, &base, false).1, 5);
    }

    #[test]
    fn the_pareto_front_keeps_only_undominated_points() {
        let f = front(&[(1.0, 5.0), (2.0, 6.0), (3.0, 2.0), (4.0, 2.0), (5.0, 1.0)]);
        assert_eq!(f, vec![(1.0, 5.0), (3.0, 2.0), (5.0, 1.0)]);
    }
}
