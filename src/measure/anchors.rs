//! `painterly bench anchors`: the screen grid against surface seeds on the default scene.
//! Timing rows (interleaved round by round, medians of GPU timestamps): the screen grid, then
//! the surface anchor with a sweep of seed counts, so that Generate's cost per seed and per
//! drawn stroke can be read off; a dolly from 0.5x to 4x the fitted distance gives each
//! anchor's strokes per covered pixel and their coefficient of variation (screen-density
//! flatness); seven views around the model give each anchor's coverage gaps, the surface
//! anchor's also at the screen grid's stroke count (its faintest strokes, those the fade is
//! bringing in, left out), so that the two are compared at the same number of strokes.

use crate::render::passes::{compact, generate};
use std::fmt::Write as _;

use anyhow::{Context, Result};

use crate::measure::harness::{Harness, Outputs, pass_medians};
use crate::measure::report::{
    Col::{L, R},
    Table,
};
use crate::render::Readback;
use crate::render::Renderer;
use crate::render::{Frame, Object};
use crate::scene::Scene;
use crate::settings::RenderSettings;
use crate::settings::effects::Anchor;
use crate::settings::scene_file::SceneSpec;

/// One view's coverage gaps (% of object pixels no stroke covers, [`crate::measure::metrics`]).
#[derive(Clone, Debug)]
pub struct CoverageRow {
    /// The camera's turn from the fitted view, degrees.
    pub yaw_deg: f32,
    /// Screen grid: strokes drawn.
    pub screen_strokes: u32,
    /// Screen grid: gaps %.
    pub screen_gaps: f64,
    /// Surface anchor: strokes drawn.
    pub surface_strokes: u32,
    /// Surface anchor: gaps %.
    pub surface_gaps: f64,
    /// Surface anchor with only the screen grid's number of strokes (the faintest left out).
    pub surface_gaps_same: f64,
}

/// One timed configuration.
#[derive(Clone, Debug)]
pub struct Row {
    /// Screen, or surface with its seed count.
    pub label: String,
    /// Seeds per mesh (0 for the screen grid).
    pub seeds: u32,
    /// Candidates Generate ran over (grid cells, or the seeds the view could keep).
    pub dispatched: u32,
    /// Strokes drawn.
    pub strokes: u32,
    /// Median milliseconds per pass.
    pub passes: Vec<(&'static str, f64)>,
}

impl Row {
    /// Sum of the per-pass medians.
    pub fn frame_ms(&self) -> f64 {
        self.passes.iter().map(|(_, ms)| ms).sum()
    }

    /// Generate count + Compact + Generate emit.
    pub fn generate_ms(&self) -> f64 {
        self.passes
            .iter()
            .filter(|(n, _)| [generate::COUNT, compact::NAME, generate::EMIT].contains(n))
            .map(|(_, ms)| ms)
            .sum()
    }
}

/// One dolly position: strokes per covered pixel for each anchor.
#[derive(Clone, Debug)]
pub struct DollyRow {
    /// Distance as a multiple of the fitted one.
    pub factor: f32,
    /// Screen grid: strokes per covered pixel.
    pub screen: f64,
    /// Surface anchor: strokes per covered pixel.
    pub surface: f64,
}

fn base(quick: bool) -> Result<(Scene, RenderSettings)> {
    let mut spec = SceneSpec::builtin("knot")?;
    if quick {
        spec.settings.width = 320;
        spec.settings.height = 180;
    }
    let scene = spec.build()?.0;
    Ok((scene, spec.settings))
}

/// The seed counts of the sweep.
pub fn seed_counts(quick: bool) -> Vec<u32> {
    if quick {
        vec![50_000, 200_000]
    } else {
        vec![250_000, 500_000, 1_000_000, 2_000_000, 4_000_000]
    }
}

/// Times the screen grid and each seed count, interleaved; `progress` gets a line per round.
pub fn run(h: &mut Harness<'_>) -> Result<Vec<Row>> {
    let (scene, s) = base(h.quick)?;
    let mut cases = vec![("screen".to_string(), 0, s.clone())];
    for n in seed_counts(h.quick) {
        cases.push((
            format!("surface, {n} seeds"),
            n,
            RenderSettings {
                anchor: Anchor::Surface,
                seeds: n,
                ..s.clone()
            },
        ));
    }
    let refs: Vec<(&Scene, &RenderSettings)> = cases.iter().map(|(_, _, c)| (&scene, c)).collect();
    let times = h.timed_rounds("anchors", &refs, &[], &[])?;
    let renderer = h.renderer;
    let mesh = renderer.upload_mesh(&scene.mesh)?;
    let objects = [Object::new(&mesh)];
    cases
        .iter()
        .zip(&times)
        .map(|((label, seeds, c), t)| {
            let f =
                renderer.render_frame(&Frame::orbit(&objects, &scene.camera, c), Readback::NONE)?;
            Ok(Row {
                label: label.clone(),
                seeds: *seeds,
                dispatched: f
                    .surface
                    .first()
                    .map_or(f.layout.candidates, |p| p.seed_count),
                strokes: f.args.instance_count,
                passes: pass_medians(t),
            })
        })
        .collect()
}

/// Strokes per covered pixel at each dolly factor, both anchors (default seed count).
pub fn dolly(renderer: &Renderer, quick: bool) -> Result<Vec<DollyRow>> {
    let (scene, s) = base(quick)?;
    let mesh = renderer.upload_mesh(&scene.mesh)?;
    let objects = [Object::new(&mesh)];
    let per_pixel = |factor: f32, anchor: Anchor| -> Result<f64> {
        let cam = crate::scene::camera::OrbitCamera {
            distance: scene.camera.distance * factor,
            ..scene.camera
        };
        let c = RenderSettings {
            anchor,
            ..s.clone()
        };
        let f = renderer.render_frame(
            &Frame::orbit(&objects, &cam, &c),
            Readback {
                gbuffer: true,
                ..Readback::NONE
            },
        )?;
        let g = f.gbuffer.context("G-buffer readback")?;
        let covered = g.color.iter().filter(|t| t[3] > 0.5).count().max(1);
        Ok(f.args.instance_count as f64 / covered as f64)
    };
    [0.5f32, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0]
        .into_iter()
        .map(|factor| {
            Ok(DollyRow {
                factor,
                screen: per_pixel(factor, Anchor::Screen)?,
                surface: per_pixel(factor, Anchor::Surface)?,
            })
        })
        .collect()
}

/// One seed preparation: the time and memory of making a mesh's seeds on the CPU.
#[derive(Clone, Debug)]
pub struct SeedPrep {
    /// The mesh.
    pub mesh: String,
    /// Its triangles.
    pub triangles: usize,
    /// Seeds made.
    pub seeds: u32,
    /// Wall time, seconds.
    pub seconds: f64,
    /// Bytes of the seed buffer (on the GPU, and its CPU copy).
    pub bytes: u64,
}

/// Seed preparation on the default knot at the sweep's largest count, and on a 2-million-
/// triangle sphere at the default count.
pub fn seed_prep(quick: bool) -> Result<Vec<SeedPrep>> {
    use crate::scene::mesh::shapes::{Builtin, uv_sphere};
    let largest = *seed_counts(quick).last().expect("a sweep");
    let sphere_side = if quick { 128 } else { 1024 };
    let mut out = Vec::new();
    for (name, mesh, n) in [
        ("knot".to_string(), Builtin::Knot.mesh(), largest),
        (
            format!("sphere {sphere_side}x{sphere_side}"),
            uv_sphere(sphere_side, sphere_side),
            RenderSettings::default().seeds,
        ),
    ] {
        let start = std::time::Instant::now();
        let set = crate::scene::mesh::seeds::seeds(&mesh.positions, &mesh.indices, n, 1)?;
        out.push(SeedPrep {
            mesh: name,
            triangles: mesh.indices.len() / 3,
            seeds: n,
            seconds: start.elapsed().as_secs_f64(),
            bytes: std::mem::size_of_val(set.seeds.as_slice()) as u64,
        });
    }
    Ok(out)
}

/// The seed preparations as Markdown.
pub fn seed_table(prep: &[SeedPrep]) -> String {
    let mut t = Table::new(&[
        L("mesh"),
        R("triangles"),
        R("seeds"),
        R("CPU seconds"),
        R("seed bytes"),
    ]);
    for p in prep {
        t.row(vec![
            p.mesh.to_string(),
            p.triangles.to_string(),
            p.seeds.to_string(),
            format!("{:.2}", p.seconds),
            format!("{:.1} MiB", p.bytes as f64 / (1u64 << 20) as f64),
        ]);
    }
    t.markdown()
}

/// The coverage of both anchors from seven views around the default scene (640x360; 320x180
/// quick).
pub fn coverage(renderer: &Renderer, quick: bool) -> Result<Vec<CoverageRow>> {
    let (scene, mut s) = base(quick)?;
    if !quick {
        (s.width, s.height) = (640, 360);
    }
    let mesh = renderer.upload_mesh(&scene.mesh)?;
    let objects = [Object::new(&mesh)];
    let mask = s.brush.mask()?;
    let frame =
        |yaw: f32, anchor: Anchor| -> Result<(Vec<bool>, Vec<crate::frame::types::Stroke>)> {
            let camera = crate::scene::camera::OrbitCamera {
                yaw_deg: scene.camera.yaw_deg + yaw,
                ..scene.camera
            };
            let c = RenderSettings {
                anchor,
                ..s.clone()
            };
            let f = renderer.render_frame(&Frame::orbit(&objects, &camera, &c), Readback::ALL)?;
            let g = f.gbuffer.context("G-buffer readback")?;
            let object = g.color.iter().map(|t| t[3] > 0.5).collect();
            Ok((object, f.strokes.context("stroke readback")?))
        };
    let gaps = |object: &[bool], strokes: &[crate::frame::types::Stroke]| {
        crate::measure::metrics::coverage(strokes, &mask, object, s.width, s.height).gaps_pct
    };
    [0.0f32, 50.0, 100.0, 150.0, 200.0, 250.0, 300.0]
        .into_iter()
        .map(|yaw| {
            let (object, screen) = frame(yaw, Anchor::Screen)?;
            let (_, surface) = frame(yaw, Anchor::Surface)?;
            // The faintest strokes (alpha in the colour's top byte) are the first a sparser
            // view would not draw.
            let mut by_alpha: Vec<usize> = (0..surface.len()).collect();
            by_alpha.sort_by_key(|&i| std::cmp::Reverse(surface[i].color >> 24));
            let same: Vec<_> = by_alpha
                .iter()
                .take(screen.len())
                .map(|&i| surface[i])
                .collect();
            Ok(CoverageRow {
                yaw_deg: yaw,
                screen_strokes: screen.len() as u32,
                screen_gaps: gaps(&object, &screen),
                surface_strokes: surface.len() as u32,
                surface_gaps: gaps(&object, &surface),
                surface_gaps_same: gaps(&object, &same),
            })
        })
        .collect()
}

/// The coverage rows as Markdown, with their means.
pub fn coverage_table(rows: &[CoverageRow]) -> String {
    let mut t = Table::new(&[
        R("view (yaw from fitted)"),
        R("screen strokes"),
        R("screen gaps"),
        R("surface strokes"),
        R("surface gaps"),
        R("surface gaps at the screen's count"),
    ]);
    let pct = |v: f64| format!("{v:.2} %");
    for r in rows {
        t.row(vec![
            format!("{}°", r.yaw_deg),
            r.screen_strokes.to_string(),
            pct(r.screen_gaps),
            r.surface_strokes.to_string(),
            pct(r.surface_gaps),
            pct(r.surface_gaps_same),
        ]);
    }
    let n = rows.len().max(1) as f64;
    let mean = |f: fn(&CoverageRow) -> f64| rows.iter().map(f).sum::<f64>() / n;
    t.row(vec![
        "mean".into(),
        format!("{:.0}", mean(|r| r.screen_strokes as f64)),
        pct(mean(|r| r.screen_gaps)),
        format!("{:.0}", mean(|r| r.surface_strokes as f64)),
        pct(mean(|r| r.surface_gaps)),
        pct(mean(|r| r.surface_gaps_same)),
    ]);
    t.markdown()
}

/// Coefficient of variation of `v`.
pub fn cv(v: &[f64]) -> f64 {
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt() / mean
}

/// Both tables as Markdown.
pub fn table(rows: &[Row], dolly: &[DollyRow]) -> String {
    let mut t = Table::new(&[
        L("candidates"),
        R("dispatched"),
        R("strokes"),
        R("generate ms"),
        R("frame ms"),
        R("vs screen"),
        R("generate ns per dispatched"),
        R("per stroke"),
    ]);
    let screen = &rows[0];
    for r in rows {
        t.row(vec![
            r.label.to_string(),
            r.dispatched.to_string(),
            r.strokes.to_string(),
            format!("{:.2}", r.generate_ms()),
            format!("{:.2}", r.frame_ms()),
            format!("{:.2}x", r.frame_ms() / screen.frame_ms()),
            format!("{:.1}", 1e6 * r.generate_ms() / r.dispatched.max(1) as f64),
            format!("{:.0}", 1e6 * r.generate_ms() / r.strokes.max(1) as f64),
        ]);
    }
    let mut d = Table::new(&[
        R("dolly (x fitted distance)"),
        R("screen: strokes per covered px"),
        R("surface"),
    ]);
    for r in dolly {
        d.row(vec![
            r.factor.to_string(),
            format!("{:.4}", r.screen),
            format!("{:.4}", r.surface),
        ]);
    }
    let s: Vec<f64> = dolly.iter().map(|d| d.screen).collect();
    let f: Vec<f64> = dolly.iter().map(|d| d.surface).collect();
    d.row(vec![
        "CV".into(),
        format!("{:.1} %", 100.0 * cv(&s)),
        format!("{:.1} %", 100.0 * cv(&f)),
    ]);
    format!("{}\n{}", t.markdown(), d.markdown())
}

/// Writes anchors.csv and anchors.md into `dir`; returns the paths.
pub fn write_outputs(
    out: &mut Outputs<'_>,
    rows: &[Row],
    dolly: &[DollyRow],
    coverage: &[CoverageRow],
    prep: &[SeedPrep],
) -> Result<()> {
    let (date, adapter) = (out.date, out.adapter);
    let mut csv = String::from("date,adapter,candidates,seeds,dispatched,strokes,pass,median_ms\n");
    for r in rows {
        for (n, ms) in r
            .passes
            .iter()
            .chain(std::iter::once(&("total", r.frame_ms())))
        {
            let _ = writeln!(
                csv,
                "{date},\"{adapter}\",\"{}\",{},{},{},{n},{ms:.4}",
                r.label, r.seeds, r.dispatched, r.strokes
            );
        }
    }
    for d in dolly {
        let _ = writeln!(
            csv,
            "{date},\"{adapter}\",dolly {},0,0,0,screen_strokes_per_px,{:.6}\n{date},\"{adapter}\",dolly {},0,0,0,surface_strokes_per_px,{:.6}",
            d.factor, d.screen, d.factor, d.surface
        );
    }
    for c in coverage {
        for (anchor, strokes, gaps) in [
            ("screen", c.screen_strokes, c.screen_gaps),
            ("surface", c.surface_strokes, c.surface_gaps),
            (
                "surface at the screen's count",
                c.screen_strokes,
                c.surface_gaps_same,
            ),
        ] {
            let _ = writeln!(
                csv,
                "{date},\"{adapter}\",\"coverage yaw {} {anchor}\",0,0,{strokes},gaps_pct,{gaps:.4}",
                c.yaw_deg
            );
        }
    }
    out.text("anchors.csv", &csv)?;
    out.markdown(
        "anchors.md",
        &format!(
            "{}\nCoverage gaps (% of object pixels no stroke covers) from seven views:\n\n{}\n\
             Seed preparation (CPU, once per mesh and seed count):\n\n{}",
            table(rows, dolly),
            coverage_table(coverage),
            seed_table(prep)
        ),
    )
}
