//! `painterly bench accuracy`: every accuracy knob's error and time, measured in the same run,
//! on a torus whose true directions are known analytically (its UV tangent runs around the ring,
//! its largest principal curvature around the tube). Frames of all rows are interleaved round by
//! round, so drift on the machine hits every row alike; times are medians of GPU timestamps.
//!
//! The error metrics are in [`crate::measure::metrics`]. Strokes are measured with no angle jitter and no
//! colour jitter, so what is left is the knob's own error. From the table, a preview and a final
//! setting are picked by a stated rule ([`recommend`]) and measured as two more rows.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use glam::{Mat4, Vec3};

use crate::scene::camera::unproject;

use crate::RenderSettings;
use crate::measure::metrics::{self, AngleError, Coverage, RgbImage};
use crate::settings::effects::{
    Accuracy, ColorSampling, DirectionSampling, DirectionSource, Precision,
};
use crate::settings::scene_file::SceneSpec;
use crate::{Readback, Renderer, Scene};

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
            .find(|(n, _)| *n == "generate.emit")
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

/// The cases: each knob swept with the others at their defaults.
pub fn cases(quick: bool) -> Result<Vec<Case>> {
    let base = base_settings(quick)?;
    let mut out = Vec::new();
    let mut add = |knob: &'static str,
                   option: String,
                   truth: Truth,
                   noise_deg: f32,
                   f: &dyn Fn(&mut RenderSettings)| {
        let mut s = base.clone();
        f(&mut s);
        out.push(Case {
            knob,
            option,
            settings: s,
            truth,
            noise_deg,
            textured: false,
        });
    };
    let samplings: Vec<(String, DirectionSampling, u32)> = if quick {
        vec![
            ("nearest".into(), DirectionSampling::Nearest, 0),
            ("tensor r=2".into(), DirectionSampling::Tensor, 2),
        ]
    } else {
        let mut v = vec![
            ("nearest".into(), DirectionSampling::Nearest, 0),
            ("bilinear".into(), DirectionSampling::Bilinear, 0),
        ];
        for r in [1, 2, 4] {
            v.push((format!("tensor r={r}"), DirectionSampling::Tensor, r));
        }
        v
    };
    for (knob, source, truth, noise) in [
        (
            "direction (surface field)",
            DirectionSource::Surface,
            Truth::Tube,
            0.0,
        ),
        (NOISY, DirectionSource::Surface, Truth::Tube, NOISE_DEG),
        (
            "direction (UV field)",
            DirectionSource::Uv,
            Truth::Ring,
            0.0,
        ),
    ] {
        for (label, sampling, radius) in &samplings {
            if source == DirectionSource::Uv && label.contains("r=1") {
                continue;
            }
            add(knob, label.clone(), truth, noise, &|s| {
                s.effects.direction = source;
                s.accuracy.direction_sampling = *sampling;
                s.accuracy.tensor_radius = (*radius).max(1);
            });
        }
    }
    let samples: &[u32] = if quick { &[1, 4] } else { &[1, 4, 8, 16] };
    for &k in samples {
        let label = if k == 1 {
            "center".to_string()
        } else {
            format!("footprint k={k}")
        };
        add("colour", label, Truth::Tube, 0.0, &|s| {
            if k > 1 {
                s.accuracy.color_sampling = ColorSampling::Footprint;
                s.accuracy.color_samples = k;
            }
        });
    }
    let precisions: &[Precision] = if quick {
        &[Precision::U8, Precision::F32]
    } else {
        &[Precision::U8, Precision::F16, Precision::F32]
    };
    for &p in precisions {
        add(
            "precision",
            format!("{p:?}").to_lowercase(),
            Truth::Tube,
            0.0,
            &|s| {
                s.accuracy.precision = p;
            },
        );
    }
    let cells: &[u32] = if quick { &[5, 3] } else { &[8, 5, 3, 2] };
    for &c in cells {
        add("density", format!("cell {c}"), Truth::Tube, 0.0, &|s| {
            s.cell = c
        });
    }
    // Coarse-to-fine layers against one layer of the finest cell (the density rows): the
    // same colour error for fewer strokes is the claim.
    let layers: &[u32] = if quick { &[2] } else { &[2, 3, 4] };
    for &n in layers {
        add("layers", format!("{n} layers"), Truth::Tube, 0.0, &|s| {
            s.layers = n
        });
    }
    let thresholds: &[f32] = if quick { &[] } else { &[0.02, 0.08, 0.16] };
    for &t in thresholds {
        add(
            "layer threshold",
            format!("3 layers, {t}"),
            Truth::Tube,
            0.0,
            &|s| {
                s.layers = 3;
                s.layer_threshold = t;
            },
        );
    }
    // Curved strokes against the straight dabs of the same strokes (the colour rows' centre).
    let segments: &[u32] = if quick { &[] } else { &[4, 8] };
    for &n in segments {
        add(
            "stroke shape",
            format!("curve, {n} segments"),
            Truth::Tube,
            0.0,
            &|s| {
                s.shape = crate::settings::StrokeShape::Curve;
                s.max_segments = n;
            },
        );
    }
    let bleeds: &[f32] = if quick { &[0.0] } else { &[0.0, 0.5] };
    for &b in bleeds {
        add("bleed", format!("bleed {b}"), Truth::Tube, 0.0, &|s| {
            s.bleed = b
        });
    }
    // The claim of coarse-to-fine layers, where there is detail to find: the torus under a
    // checker texture, one layer at finer and finer cells against layers over a coarse cell,
    // at the same error measure; over the Gooch underpainting (the default) and on the bare
    // background, where the coarsest layer must cover the object by itself.
    // (layers, cell, layer threshold; None: the default). Threshold 0 paints every finer cell:
    // a whole finer layer over the coarse one, against that finer layer alone.
    let checker: &[(u32, u32, Option<f32>)] = if quick {
        &[(1, 5, None), (3, 5, None)]
    } else {
        &[
            (1, 5, None),
            (1, 3, None),
            (1, 2, None),
            (2, 5, None),
            (3, 5, None),
            (4, 5, None),
            (2, 5, Some(0.0)),
        ]
    };
    let blank: &[(u32, u32, Option<f32>)] = if quick {
        &[(1, 5, None), (2, 8, None)]
    } else {
        &[
            (1, 5, None),
            (1, 8, None),
            (1, 3, None),
            (1, 2, None),
            (2, 8, None),
            (3, 8, None),
            (2, 10, None),
            (2, 12, None),
            (3, 12, None),
            (2, 5, None),
            (3, 5, None),
        ]
    };
    let groups = [(CHECKER, checker, true), (CHECKER_BLANK, blank, false)];
    for (knob, rows, underpainting) in groups {
        for &(layers, cell, threshold) in rows {
            let mut s = base.clone();
            s.layers = layers;
            s.cell = cell;
            s.effects.underpainting = underpainting;
            let mut option = if layers == 1 {
                format!("1 layer, cell {cell}")
            } else {
                format!("{layers} layers from cell {cell}")
            };
            if let Some(t) = threshold {
                s.layer_threshold = t;
                option = format!("{option}, threshold {t}");
            }
            out.push(Case {
                knob,
                option,
                settings: s,
                truth: Truth::Tube,
                noise_deg: 0.0,
                textured: true,
            });
        }
    }
    Ok(out)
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

/// Renders every case `frames` times after a warm-up round, interleaved, plus once with
/// readback for the metrics.
fn measure(
    renderer: &Renderer,
    scenes: &[(Scene, Case)],
    frames: usize,
    progress: &mut dyn FnMut(String),
) -> Result<Vec<Row>> {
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
    let times = crate::measure::sweep::timed_rounds(renderer, &refs, frames, |round| {
        progress(format!(
            "accuracy: round {round} of {frames} timed ({} distinct frames)",
            unique.len()
        ))
    })?;
    let mut rows = Vec::new();
    for ((scene, case), &i) in scenes.iter().zip(&slot) {
        let s = &case.settings;
        let frame = renderer.render(scene, s, Readback::ALL)?;
        let passes = crate::measure::sweep::pass_medians(&times[i]);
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
        let u = Renderer::frame_uniforms(&scene.camera.camera(s.width as f32 / s.height as f32), s);
        let vp = Mat4::from_cols_array_2d(&u.view_proj);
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
            if st.angle != frame.params.fallback_angle {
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
        progress(format!(
            "accuracy: {} {}: {:.2} ms, orientation {:.2} deg, dE {:.2}",
            row.knob, row.option, row.frame_ms, row.orientation.mean_deg, row.delta_e
        ));
        rows.push(row);
    }
    Ok(rows)
}

fn scene_of(case: &Case) -> Result<Scene> {
    let mut spec = SceneSpec::builtin("torus")?;
    spec.settings = case.settings.clone();
    let mut scene = spec.build()?.0;
    if case.textured {
        // A 16 x 4 checker of cream and dark red around the torus (its UVs), nearest texels.
        let image = image::RgbaImage::from_fn(64, 16, |x, y| {
            if (x / 4 + y / 4) % 2 == 0 {
                image::Rgba([235, 225, 200, 255])
            } else {
                image::Rgba([120, 30, 25, 255])
            }
        });
        let mut mesh = crate::scene::mesh::shapes::Builtin::Torus.mesh();
        mesh.texture_of = vec![0; mesh.positions.len()];
        mesh.textures = vec![crate::scene::mesh::material::AlbedoTexture {
            image,
            wrap: Default::default(),
            nearest: true,
        }];
        scene.mesh = mesh.prepare_with(case.settings.effects.mesh_directions())?;
    }
    if case.noise_deg > 0.0 {
        for (i, v) in scene.mesh.vertices.iter_mut().enumerate() {
            let turn = case.noise_deg.to_radians()
                * crate::cpu::hash::signed_float(crate::cpu::hash::pcg(i as u32));
            let n = Vec3::from(v.normal).normalize_or_zero();
            let d = Vec3::from_slice(&v.direction[..3]);
            let turned = glam::Quat::from_axis_angle(n, turn) * d;
            v.direction[..3].copy_from_slice(&turned.to_array());
        }
    }
    Ok(scene)
}

/// Measures every case, then the recommended preview and final settings.
pub fn run(
    renderer: &Renderer,
    quick: bool,
    frames: usize,
    mut progress: impl FnMut(String),
) -> Result<Vec<Row>> {
    let cases = cases(quick)?;
    let scenes: Vec<(Scene, Case)> = cases
        .into_iter()
        .map(|c| Ok((scene_of(&c)?, c)))
        .collect::<Result<_>>()?;
    let mut rows = measure(renderer, &scenes, frames, &mut progress)?;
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
    rows.extend(measure(renderer, &picked, frames, &mut progress)?);
    Ok(rows)
}

/// The report's table (Markdown).
pub fn table(rows: &[Row]) -> String {
    let mut t = String::from(
        "| knob | option | strokes | frame ms | knob ms | orientation mean / p95 (deg) | trusted % | trusted mean / p95 (deg) | gaps % | spill % | dE00 |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in rows {
        let _ = writeln!(
            t,
            "| {} | {} | {} | {:.2} | {:.2} | {:.2} / {:.2} | {:.1} | {:.2} / {:.2} | {:.2} | {:.2} | {:.2} |",
            r.knob,
            r.option,
            r.strokes,
            r.frame_ms,
            r.knob_ms(),
            r.orientation.mean_deg,
            r.orientation.p95_deg,
            r.trusted_pct,
            r.orientation_trusted.mean_deg,
            r.orientation_trusted.p95_deg,
            r.coverage.gaps_pct,
            r.coverage.spill_pct,
            r.delta_e
        );
    }
    t
}

/// For each knob, every option against the knob's first (default) option: the change in its
/// judging error and in its time, in per cent.
pub fn price_list(rows: &[Row]) -> String {
    let mut t = String::from(
        "| knob | option | error | error change | knob time change | knob ms (± half IQR over frames) |\n|---|---|---:|---:|---:|---:|\n",
    );
    let mut knobs: Vec<&str> = rows.iter().map(|r| r.knob).collect();
    knobs.dedup();
    for knob in knobs.into_iter().filter(|k| *k != "recommended") {
        let group: Vec<&Row> = rows.iter().filter(|r| r.knob == knob).collect();
        let first = group[0];
        for r in &group[1..] {
            let pct = |a: f64, b: f64| 100.0 * (a - b) / b.max(1e-9);
            let unit = if knob.starts_with("direction") {
                "deg"
            } else {
                "dE00"
            };
            let _ = writeln!(
                t,
                "| {knob} | {} vs {} | {:.3} vs {:.3} {unit} | {:+.1} % | {:+.1} % | {:.2} ± {:.2} vs {:.2} ± {:.2} |",
                r.option,
                first.option,
                r.primary_error(),
                first.primary_error(),
                pct(r.primary_error(), first.primary_error()),
                pct(r.knob_ms(), first.knob_ms()),
                r.knob_ms(),
                r.knob_spread_ms,
                first.knob_ms(),
                first.knob_spread_ms,
            );
        }
    }
    t
}

/// Rows on the Pareto front of (x, error): none faster and at least as accurate.
fn front(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut p: Vec<(f64, f64)> = points.to_vec();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for q in p {
        if out.last().is_none_or(|l| q.1 < l.1) {
            out.push(q);
        }
    }
    out
}

/// One panel: error against time for the rows of `groups` (one colour and one Pareto front
/// each), labels on the recommended rows.
#[allow(clippy::too_many_arguments)] // reason: two call sites, each a full panel description
fn panel<DB: plotters::prelude::DrawingBackend>(
    area: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    xdesc: &str,
    ydesc: &str,
    groups: &[(&str, Vec<&Row>)],
    x: fn(&Row) -> f64,
    y: fn(&Row) -> f64,
    color_offset: usize,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    use plotters::prelude::*;
    let all: Vec<&Row> = groups.iter().flat_map(|(_, g)| g.iter().copied()).collect();
    let x0 = all.iter().map(|r| x(r)).fold(f64::INFINITY, f64::min);
    let x1 = all.iter().map(|r| x(r)).fold(0.0, f64::max);
    let y1 = all.iter().map(|r| y(r)).fold(0.0, f64::max);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 19))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(x0 * 0.85..x1 * 1.15, 0.0..y1 * 1.2 + 1e-3)?;
    chart.configure_mesh().x_desc(xdesc).y_desc(ydesc).draw()?;
    for (k, (name, rows)) in groups.iter().enumerate() {
        let color = Palette99::pick(k + color_offset).to_rgba();
        let pts: Vec<(f64, f64)> = rows.iter().map(|r| (x(r), y(r))).collect();
        chart.draw_series(LineSeries::new(front(&pts), color.stroke_width(1)))?;
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 5, color.filled())))?
            .label(name.to_string())
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, color.filled()));
        for r in rows {
            let label = if r.knob == "recommended" {
                r.option.split(':').next().unwrap_or("").to_string()
            } else {
                r.option.clone()
            };
            chart.draw_series(std::iter::once(
                EmptyElement::at((x(r), y(r)))
                    + Text::new(label, (7, -14), ("sans-serif", 11).into_font()),
            ))?;
        }
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .label_font(("sans-serif", 12))
        .draw()?;
    Ok(())
}

/// Left: direction sampling, orientation error against Generate's emit time, per field.
/// Right: colour error against frame time for colour sampling, precision and density, with
/// the recommended settings. A line joins each group's Pareto front.
fn plot(rows: &[Row], path: &Path) -> Result<()> {
    use plotters::prelude::*;
    crate::measure::sweep::register_font()?;
    let root = BitMapBackend::new(path, (1200, 560)).into_drawing_area();
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(600);
    let group = |knob: &str| -> Vec<&Row> { rows.iter().filter(|r| r.knob == knob).collect() };
    let direction: Vec<(&str, Vec<&Row>)> =
        ["direction (surface field)", NOISY, "direction (UV field)"]
            .into_iter()
            .map(|k| (k, group(k)))
            .filter(|(_, g)| !g.is_empty())
            .collect();
    panel(
        &left,
        "Direction sampling: error against its time",
        "Generate emit ms (GPU timestamps, llvmpipe)",
        "mean orientation error, all strokes (deg)",
        &direction,
        Row::knob_ms,
        |r| r.orientation.mean_deg,
        0,
    )?;
    let others: Vec<(&str, Vec<&Row>)> = ["colour", "precision", "density", "recommended"]
        .into_iter()
        .map(|k| (k, group(k)))
        .filter(|(_, g)| !g.is_empty())
        .collect();
    panel(
        &right,
        "Colour error against frame time",
        "ms per frame (GPU timestamps, llvmpipe)",
        "mean CIEDE2000 (blurred at the stroke scale)",
        &others,
        |r| r.frame_ms,
        |r| r.delta_e,
        3,
    )?;
    root.present()?;
    Ok(())
}

/// The layers' claim: colour error against frame time on the checker-textured torus, one
/// layer at each density against coarse-to-fine layers, over the underpainting (left) and on
/// the bare background (right).
fn plot_layers(rows: &[Row], path: &Path) -> Result<()> {
    use plotters::prelude::*;
    crate::measure::sweep::register_font()?;
    let root = BitMapBackend::new(path, (1200, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(600);
    for (area, knob, title) in [
        (&left, CHECKER, "Over the Gooch underpainting"),
        (&right, CHECKER_BLANK, "On the bare background"),
    ] {
        let (one, layered): (Vec<&Row>, Vec<&Row>) = rows
            .iter()
            .filter(|r| r.knob == knob)
            .partition(|r| r.option.starts_with("1 layer"));
        panel(
            area,
            title,
            "ms per frame (GPU timestamps, llvmpipe)",
            "mean CIEDE2000 (blurred at the stroke scale)",
            &[("one layer", one), ("coarse-to-fine layers", layered)],
            |r| r.frame_ms,
            |r| r.delta_e,
            0,
        )?;
    }
    root.present()?;
    Ok(())
}

/// One layer at colour error `e`, interpolated between the two one-layer rows (sorted coarse
/// to fine) whose errors bracket it: (strokes, frame ms), strokes interpolated in their
/// logarithm, time linearly. `None` where no two adjacent densities bracket `e`.
fn one_layer_at(one: &[&Row], e: f64) -> Option<(f64, f64)> {
    let mut by_cell: Vec<&Row> = one.to_vec();
    by_cell.sort_by_key(|r| std::cmp::Reverse(r.cell));
    by_cell.windows(2).find_map(|w| {
        let (a, b) = (w[0], w[1]);
        let (lo, hi) = (a.delta_e.min(b.delta_e), a.delta_e.max(b.delta_e));
        if !(lo..=hi).contains(&e) || hi == lo {
            return None;
        }
        let f = (a.delta_e - e) / (a.delta_e - b.delta_e);
        let strokes =
            (a.strokes.max(1) as f64).ln() * (1.0 - f) + (b.strokes.max(1) as f64).ln() * f;
        Some((strokes.exp(), a.frame_ms * (1.0 - f) + b.frame_ms * f))
    })
}

/// For each layered row of a checker group: one layer at the same colour error (interpolated
/// between the measured densities around it, `one_layer_at`) against the layers' strokes and
/// time, and the one-layer rows it beats on error, strokes and time at once.
pub fn layers_claim(rows: &[Row]) -> String {
    let mut t = String::new();
    for knob in [CHECKER, CHECKER_BLANK] {
        let group: Vec<&Row> = rows.iter().filter(|r| r.knob == knob).collect();
        let (one, layered): (Vec<&Row>, Vec<&Row>) =
            group.iter().partition(|r| r.option.starts_with("1 layer"));
        if layered.is_empty() {
            continue;
        }
        let best = one.iter().map(|r| r.delta_e).fold(f64::INFINITY, f64::min);
        let _ = writeln!(t, "- **{knob}**:");
        for r in layered {
            let same = match one_layer_at(&one, r.delta_e) {
                Some((strokes, ms)) => format!(
                    "one layer at the same error: {strokes:.0} strokes in {ms:.1} ms \
                     (layers: {:+.0} % strokes, {:+.0} % time)",
                    100.0 * (r.strokes as f64 - strokes) / strokes,
                    100.0 * (r.frame_ms - ms) / ms
                ),
                None if r.delta_e < best => {
                    format!("below every one-layer density's error (the best: {best:.2})")
                }
                None => "above the error of the one-layer densities around it".to_string(),
            };
            let beaten: Vec<&str> = one
                .iter()
                .filter(|o| {
                    o.delta_e >= r.delta_e && o.strokes >= r.strokes && o.frame_ms >= r.frame_ms
                })
                .map(|o| o.option.trim_start_matches("1 layer, "))
                .collect();
            let beats = if beaten.is_empty() {
                String::new()
            } else {
                format!(
                    "; more accurate, with fewer strokes and in less time than one layer at {}",
                    beaten.join(", ")
                )
            };
            let _ = writeln!(
                t,
                "  - {}: dE00 {:.2} with {} strokes in {:.1} ms; {same}{beats}.",
                r.option, r.delta_e, r.strokes, r.frame_ms
            );
        }
    }
    t
}

/// Writes `accuracy.csv`, `accuracy.png` and `accuracy-temporal.csv` into `dir` and the report
/// to `report`.
#[allow(clippy::too_many_arguments)] // reason: one call site; each is a distinct input
pub fn write_outputs(
    rows: &[Row],
    temporal: &[crate::measure::temporal::Row],
    dir: &Path,
    report: &Path,
    adapter: &str,
    date: &str,
    frames: usize,
    size: (u32, u32),
    (temporal_size, temporal_pairs): ((u32, u32), u32),
) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut csv = String::from(
        "date,adapter,knob,option,strokes,frame_ms,knob_ms,orientation_mean_deg,orientation_p95_deg,trusted_pct,trusted_mean_deg,trusted_p95_deg,gaps_pct,spill_pct,delta_e2000\n",
    );
    for r in rows {
        let numbers: Vec<String> = r.numbers().iter().map(|v| format!("{v:.4}")).collect();
        let _ = writeln!(
            csv,
            "{date},\"{adapter}\",{},\"{}\",{},{}",
            r.knob,
            r.option,
            r.strokes,
            numbers.join(",")
        );
    }
    let csv_path = dir.join("accuracy.csv");
    std::fs::write(&csv_path, csv)
        .with_context(|| format!("cannot write {}", csv_path.display()))?;
    let png = dir.join("accuracy.png");
    let temporal_csv = dir.join("accuracy-temporal.csv");
    std::fs::write(
        &temporal_csv,
        crate::measure::temporal::csv(temporal, date, adapter),
    )
    .with_context(|| format!("cannot write {}", temporal_csv.display()))?;
    let mut written = vec![csv_path, temporal_csv];
    match plot(rows, &png) {
        Ok(()) => written.push(png.clone()),
        Err(e) => log::warn!("no plot written: {e:#}"),
    }
    let layers_png = dir.join("accuracy-layers.png");
    match plot_layers(rows, &layers_png) {
        Ok(()) => written.push(layers_png.clone()),
        Err(e) => log::warn!("no layers plot written: {e:#}"),
    }
    let report_dir = report.parent().unwrap_or(Path::new("."));
    let link = |p: &Path| {
        p.strip_prefix(report_dir)
            .unwrap_or(p)
            .display()
            .to_string()
    };
    let (png_link, layers_link) = (link(&png), link(&layers_png));
    let recommended: Vec<&Row> = rows.iter().filter(|r| r.knob == "recommended").collect();
    let mut md = String::new();
    let _ = write!(
        md,
        "# The price of accuracy\n\n\
         Written by `painterly bench accuracy` on {date}, adapter {adapter}; {frames} timed frames \
         per row after a warm-up round, all rows interleaved round by round; times are medians of \
         GPU timestamps. On this software rasteriser a time is only meaningful as a ratio to \
         another row of the same run.\n\n\
         ![error against frame time]({png_link})\n\n\
         ## Recommended settings\n\n"
    );
    for r in &recommended {
        let (name, what) = r.option.split_once(": ").unwrap_or((&r.option, ""));
        let _ = writeln!(
            md,
            "- **{name}**: {what} (scene file `[accuracy]` and `[strokes] cell`): {:.2} ms per frame, \
             orientation {:.2} deg mean, dE00 {:.2}, gaps {:.2} %.",
            r.frame_ms, r.orientation.mean_deg, r.delta_e, r.coverage.gaps_pct
        );
    }
    let _ = write!(
        md,
        "\nThe rule, per knob: **preview** takes the cheapest option whose error is at most \
         {PREVIEW_FACTOR} times the knob's best; **final** takes the least error, or a cheaper \
         option within {FINAL_FACTOR} times it. The error that judges a knob is the mean \
         orientation error for direction sampling (on the noisy surface field: every vertex \
         direction turned about its normal by up to {NOISE_DEG} degrees, from a hash of its index; \
         a clean field is best read by the nearest texel) and the colour error for the other \
         knobs; the time is Generate's emit pass for the sampling knobs and the whole frame for \
         precision and density. A setting listed later in a knob's sweep (costlier by design) \
         must also be measured faster by more than {} % and by more than twice the uncertainty of \
         the difference (from the two medians' uncertainties) to be picked as the cheaper. Identical frames (each knob's default) are rendered once and \
         shared by the rows that name them.\n\n\
         ## What each option costs and buys\n\n\
         Against the knob's default (its first option), measured in this run: negative error \
         change is better, positive time change is slower. The last column gives the knob's \
         time with half its interquartile range over the timed frames: the spread of a single \
         frame on this machine. The median of {frames} frames is uncertain by roughly a third of \
         that (for a normal spread, 0.93 IQR / sqrt(frames)).\n\n{}\n\
         ## Coarse-to-fine layers against one fine layer\n\n\
         The torus under a 16 x 4 checker of cream and dark red (nearest texels): detail along every \
         square's edge, flat colour inside (shaded). One layer at finer and finer cells against \
         layers over a coarse cell, at the colour error below; twice: over the Gooch \
         underpainting (the default) and on the bare background (`[effects] underpainting = \
         false`), where the coarsest layer has to cover the object by itself, as the canvas of \
         Hertzmann (1998) is blank.\n\n\
         ![layers against density]({layers_link})\n\n{}\n\
         Over the underpainting a gap between one layer's strokes shows the Gooch image itself, \
         which is the reference the error is measured against; a finer layer's gaps show the \
         coarser layer's strokes instead, whose colour came from up to half a coarse stroke away \
         (threshold 0 paints every cell of the finer layer over the coarse one, and still errs \
         more than that finer layer alone). On the bare background every gap costs, and one \
         layer of small strokes (whose soft quad edges are a larger share of them) leaves more \
         of it than a coarse layer under fine ones. Time on this rasteriser follows the painted \
         area more than the number of strokes (a coarse stroke covers four times a half-size \
         one), and a layered frame also pays for its colour mips (the `mips` pass, a read of \
         the whole G-buffer colour: about 10 ms of a 50 ms frame at 960x540 on llvmpipe, \
         whatever the levels; writing only the levels the layers read, straight from level 0, \
         and a branch-free 2x2 were both tried and measured no faster) and one Generate \
         dispatch per layer.\n\n\
         ## Measurements\n\n{}\n\
         ## How each number is measured\n\n\
         - **Scene**: the built-in torus (`scenes/torus.toml`) at {}x{}, no angle jitter, no colour \
           jitter; every knob is swept with the others at their defaults (nearest, center, u8, cell 5).\n\
         - **Orientation error**: for every drawn stroke, the line-angle difference (modulo 180 \
           degrees) between its angle and the analytic direction at the surface point under its \
           centre (unprojected from the depth buffer), projected to the screen as the G-buffer \
           projects directions. Truth: around the tube for the surface field (largest principal \
           curvature, 1/0.4 against at most 1/1.4 around the ring), around the ring for the UV \
           field. Strokes that fell back to the fallback angle count with their full error; \
           `trusted %` is the share that did not.\n\
         - **Coverage**: a pixel is covered by a stroke where its centre lies inside the stroke's \
           quad and the brush mask there (nearest texel) is at least one half. `gaps %`: object \
           pixels no stroke covers; `spill %`: footprint pixels on the background over all \
           footprint pixels.\n\
         - **Colour error**: mean CIEDE2000 (Sharma, Wu and Dalal 2005; D65, through the `palette` \
           crate) over object pixels between the painted frame and the Gooch image (the G-buffer \
           colour over the background), both blurred in linear RGB with a Gaussian of sigma = half \
           the default stroke length (7.5 px at 960 wide), so that it measures colour at the \
           stroke scale, not brush texture.\n\
         - Each metric has a test with a known answer in `src/measure/metrics.rs` (a field rotated by 10 \
           degrees gives 10 degrees; a stroke half on the object gives 50 % spill; a lightness \
           step gives the CIEDE2000 of the formula; a checkerboard blurs to its mean).\n\n\
         ## The knobs that decide how a sequence moves\n\n\
         The anchor, the brush filter and the surface anchor's fade band, depth tolerance and \
         seed count, on the default scene (the knot) at {}x{}: frame time (medians of GPU \
         timestamps, {frames} interleaved frames after a warm-up) against the coherence of a \
         {}-degree turntable (`painterly animate --coherence`'s metrics, docs/COHERENCE.md: the \
         mean over {} consecutive pairs of the motion-compensated difference in 8-bit levels, \
         the stroke persistence and the sliding) and the first frame's coverage (gaps and \
         spill as above). Each knob is swept with the others at their defaults; the surface \
         anchor's own knobs with the surface anchor. Code: `src/measure/temporal.rs`; CSV: \
         `accuracy-temporal.csv`.\n\n{}",
        TIME_NOISE * 100.0,
        price_list(rows),
        layers_claim(rows),
        table(rows),
        size.0,
        size.1,
        temporal_size.0,
        temporal_size.1,
        crate::measure::temporal::STEP_DEG,
        temporal_pairs,
        crate::measure::temporal::table(temporal),
    );
    std::fs::write(report, md).with_context(|| format!("cannot write {}", report.display()))?;
    written.push(report.to_path_buf());
    Ok(written)
}

#[cfg(test)]
mod tests {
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
            passes: vec![("generate.emit", ms)],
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
