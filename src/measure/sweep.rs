//! `painterly bench`: per-pass GPU time of both pipelines over a sweep of stroke counts, object
//! coverage and resolutions, with the two floors and the atomic-append variant measured in the
//! same frames. Prints a table, writes CSV (and a plot) under the output folder.
//!
//! The scene is a unit sphere whose distance sets the coverage; the underpainting is flat (Paint
//! then draws strokes only, like its floor) and the depth scale is 1 (the vertex pipeline has none),
//! so both pipelines draw the same grid of equally sized strokes.

use crate::render::passes::{bench, compact, generate, paint};
use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use glam::Vec3;

use crate::measure::harness::{Harness, Outputs, median};
use crate::measure::report::{
    Col::{L, R},
    Table,
};
use crate::render::Readback;
use crate::render::core::FrameShape;
use crate::render::{Frame, Object};
use crate::scene::camera::OrbitCamera;
use crate::scene::mesh::shapes::uv_sphere;
use crate::settings::Pipeline;
use crate::settings::RenderSettings;
use crate::settings::StrokeStyle;
use crate::settings::effects::{Anchor, Effects};

/// The vertex pipeline builds 4 corners (128 B) per cell on the CPU; past this many cells its
/// buffers pass 128 MiB and it is left out of the sweep.
pub const VERTEX_MAX_CELLS: u32 = 1 << 20;

/// One configuration of the sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Frame width in pixels.
    pub width: u32,
    /// Frame height in pixels.
    pub height: u32,
    /// Target share of the frame the object covers.
    pub coverage: f32,
    /// Grid cell edge in pixels.
    pub cell: u32,
}

/// The sweep: `quick` finishes in seconds on llvmpipe; the full one reaches 4K (where the
/// device allows) and more than 4 million candidate strokes.
pub fn configs(quick: bool, max_texture: u32) -> Vec<Config> {
    let plan: Vec<((u32, u32), Vec<u32>)> = if quick {
        vec![((320, 180), vec![16, 4, 1])]
    } else {
        vec![
            ((1280, 720), vec![32, 16, 8, 4, 2, 1]),
            ((1920, 1080), vec![8, 2, 1]),
            ((3840, 2160), vec![4, 2, 1]),
        ]
    };
    let mut out = Vec::new();
    for ((width, height), cells) in plan {
        if width.max(height) > max_texture {
            continue;
        }
        for coverage in [0.1, 0.5, 0.9] {
            for &cell in &cells {
                out.push(Config {
                    width,
                    height,
                    coverage,
                    cell,
                });
            }
        }
    }
    out
}

/// Median, minimum and maximum of one pass over the measured frames, in ms.
#[derive(Clone, Debug, PartialEq)]
pub struct PassStats {
    /// The pass.
    pub name: &'static str,
    /// Median milliseconds.
    pub median: f64,
    /// Fastest frame's milliseconds.
    pub min: f64,
    /// Slowest frame's milliseconds.
    pub max: f64,
}

/// One pipeline on one configuration.
#[derive(Clone, Debug)]
pub struct Row {
    /// Compute or vertex.
    pub pipeline: Pipeline,
    /// The configuration.
    pub config: Config,
    /// Share of pixels the object covers.
    pub coverage_measured: f32,
    /// Grid cells.
    pub candidates: u32,
    /// Strokes drawn (compute) or quads whose cell centre lies on the object (vertex).
    pub visible: u32,
    /// Per-pass statistics.
    pub passes: Vec<PassStats>,
    /// Median over frames of the pipeline's own passes (the floors and the atomic variant excluded).
    pub frame_ms: f64,
    /// Whether the times are GPU timestamps (else wall time of the whole frame).
    pub timestamps: bool,
}

impl Row {
    /// Median milliseconds of pass `name`, if timed.
    pub fn pass(&self, name: &str) -> Option<f64> {
        self.passes
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.median)
    }
}

/// The distance at which a unit sphere covers `coverage` of a `width` x `height` frame (its
/// disk clipped by the frame), for a vertical field of view `fov_y_deg`.
pub fn distance_for_coverage(width: u32, height: u32, coverage: f32, fov_y_deg: f32) -> f32 {
    let (w, h) = (width as f64, height as f64);
    let covered = |r: f64| {
        // Area of the centred disk of radius r inside the frame, by columns.
        let n = 512;
        let dx = w / n as f64;
        (0..n)
            .map(|i| {
                let x = -0.5 * w + (i as f64 + 0.5) * dx;
                let half = (r * r - x * x).max(0.0).sqrt().min(0.5 * h);
                2.0 * half * dx
            })
            .sum::<f64>()
            / (w * h)
    };
    let (mut lo, mut hi) = (0.0, 0.5 * (w * w + h * h).sqrt());
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if covered(mid) < coverage as f64 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let tan_alpha = hi / (0.5 * h) * (0.5 * fov_y_deg as f64).to_radians().tan();
    (1.0 / tan_alpha.atan().sin()) as f32
}

fn camera_for(c: &Config) -> OrbitCamera {
    let fov = 35.0;
    let distance = distance_for_coverage(c.width, c.height, c.coverage, fov);
    OrbitCamera {
        target: Vec3::ZERO,
        distance,
        yaw_deg: 20.0,
        pitch_deg: 15.0,
        fov_y_deg: fov,
        radius: 1.0,
    }
}

/// Runs the sweep: [`Harness::frames`] frames of each configuration after a warm-up frame; the
/// progress line gets one line per measured pipeline and configuration.
pub fn run(h: &mut Harness<'_>, configs: &[Config]) -> Result<Vec<Row>> {
    let (renderer, frames) = (h.renderer, h.frames);
    let mesh = renderer.upload_mesh(&uv_sphere(192, 96).prepare()?)?;
    let objects = [Object::new(&mesh)];
    let mut rows = Vec::new();
    for (i, c) in configs.iter().enumerate() {
        let camera = camera_for(c);
        let s = RenderSettings {
            width: c.width,
            height: c.height,
            cell: c.cell,
            effects: Effects {
                underpainting: false,
                ..Effects::default()
            },
            // Same stroke sizes in both pipelines (the vertex one has no depth scale), so equal
            // visible counts mean equal work.
            style: StrokeStyle {
                depth_scale_min: 1.0,
                depth_scale_max: 1.0,
                ..StrokeStyle::default()
            },
            // The grid of cells both pipelines share: the sweep compares the compute pipeline
            // with the seed project's vertex-shader grid (the surface anchor's own sweep is
            // `bench anchors`).
            anchor: Anchor::Screen,
            ..RenderSettings::default()
        };
        // The warm-up frame also measures coverage and the cells whose centre is covered.
        let warm = renderer.render_frame(
            &Frame::orbit(&objects, &camera, &s),
            Readback {
                gbuffer: true,
                ..Readback::NONE
            },
        )?;
        let g = warm.gbuffer.as_ref().context("G-buffer readback")?;
        let coverage_measured =
            g.color.iter().filter(|t| t[3] > 0.5).count() as f32 / g.color.len() as f32;
        let l = warm.layout;
        let centre_covered = (0..l.candidates)
            .filter(|id| {
                let x = ((id % l.grid_w) * l.cell + l.cell / 2).min(c.width - 1);
                let y = ((id / l.grid_w) * l.cell + l.cell / 2).min(c.height - 1);
                g.color[g.index(x, y)][3] > 0.5
            })
            .count() as u32;
        for pipeline in [Pipeline::Compute, Pipeline::Vertex] {
            if pipeline == Pipeline::Vertex && l.candidates > VERTEX_MAX_CELLS {
                continue;
            }
            let s = RenderSettings {
                pipeline,
                ..s.clone()
            };
            let frame = Frame::orbit(&objects, &camera, &s);
            if pipeline == Pipeline::Vertex {
                renderer.render_frame(&frame, Readback::NONE)?;
            }
            let mut per_pass: Vec<(&'static str, Vec<f64>)> = Vec::new();
            let mut totals = Vec::new();
            let mut timestamps = true;
            let mut visible = centre_covered;
            // The pipeline's own passes (the benchmark's floors are timed beside them).
            let own = crate::render::passes::names(match pipeline {
                Pipeline::Compute => &FrameShape::COMPUTE,
                Pipeline::Vertex => &FrameShape::VERTEX,
            });
            // The floors and the atomic variant bind the stroke buffer once: a frame whose
            // strokes take two bindings (4K at cell 1 on llvmpipe) is timed without them.
            let extras = pipeline == Pipeline::Compute && !l.split_strokes();
            for _ in 0..frames {
                let f = if extras {
                    renderer.render_bench(&frame)?
                } else {
                    renderer.render_frame(&frame, Readback::NONE)?
                };
                if pipeline == Pipeline::Compute {
                    visible = f.args.instance_count;
                }
                match &f.timings {
                    crate::gpu::Timings::Gpu(passes) => {
                        totals.push(
                            passes
                                .iter()
                                .filter(|(n, _)| own.contains(n))
                                .map(|(_, ms)| ms)
                                .sum(),
                        );
                        for (name, ms) in passes {
                            match per_pass.iter_mut().find(|(n, _)| n == name) {
                                Some((_, v)) => v.push(*ms),
                                None => per_pass.push((name, vec![*ms])),
                            }
                        }
                    }
                    crate::gpu::Timings::Wall(ms) => {
                        timestamps = false;
                        totals.push(*ms);
                    }
                }
            }
            let passes = per_pass
                .into_iter()
                .map(|(name, mut v)| PassStats {
                    name,
                    min: v.iter().copied().fold(f64::INFINITY, f64::min),
                    max: v.iter().copied().fold(0.0, f64::max),
                    median: median(&mut v),
                })
                .collect();
            let row = Row {
                pipeline,
                config: *c,
                coverage_measured,
                candidates: l.candidates,
                visible,
                passes,
                frame_ms: median(&mut totals),
                timestamps,
            };
            h.progress(&format!(
                "[{}/{}] {:?} {}x{} coverage {:.0} % cell {} px: {} candidates, {} visible, {:.2} ms",
                i + 1,
                configs.len(),
                pipeline,
                c.width,
                c.height,
                coverage_measured * 100.0,
                c.cell,
                l.candidates,
                visible,
                row.frame_ms
            ));
            rows.push(row);
        }
    }
    Ok(rows)
}

/// Generate (count + compact + emit) of a compute row.
pub fn generate_ms(r: &Row) -> Option<f64> {
    Some(r.pass(generate::COUNT)? + r.pass(compact::NAME)? + r.pass(generate::EMIT)?)
}

/// The summary table, one line per configuration.
pub fn table(rows: &[Row]) -> String {
    let mut out = Table::new(&[
        L("resolution"),
        R("coverage"),
        R("cell"),
        R("candidates"),
        R("visible"),
        R("compute ms"),
        R("vertex ms"),
        R("compute/vertex"),
        R("Generate/floor(a)"),
        R("Paint/floor(b)"),
        R("prefix-sum/atomic"),
        R("stroke ms per 1k"),
    ]);
    for r in rows.iter().filter(|r| r.pipeline == Pipeline::Compute) {
        let c = r.config;
        let vertex = rows
            .iter()
            .find(|v| v.pipeline == Pipeline::Vertex && v.config == c);
        let fmt =
            |v: Option<f64>, digits: usize| v.map_or("-".to_string(), |v| format!("{v:.digits$}"));
        let generate = generate_ms(r);
        let paint = r.pass(paint::NAME);
        let stroke_cost = generate
            .zip(paint)
            .filter(|_| r.visible > 0)
            .map(|(g, p)| (g + p) / r.visible as f64 * 1000.0);
        out.row(vec![
            format!("{}x{}", c.width, c.height),
            format!("{:.0} %", r.coverage_measured * 100.0),
            c.cell.to_string(),
            r.candidates.to_string(),
            r.visible.to_string(),
            format!("{:.2}", r.frame_ms),
            fmt(vertex.map(|v| v.frame_ms), 2),
            fmt(vertex.map(|v| r.frame_ms / v.frame_ms), 2),
            fmt(
                generate.zip(r.pass(bench::FLOOR_LOAD)).map(|(g, f)| g / f),
                2,
            ),
            fmt(paint.zip(r.pass(bench::FLOOR_PAINT)).map(|(p, f)| p / f), 2),
            fmt(
                generate.zip(r.pass(bench::ATOMIC_EMIT)).map(|(g, a)| g / a),
                2,
            ),
            fmt(stroke_cost, 4),
        ]);
    }
    out.markdown()
}

/// Writes `passes.csv` (one line per pipeline, configuration and pass) and `summary.md`.
pub fn write_outputs(out: &mut Outputs<'_>, rows: &[Row], driver: &str) -> Result<()> {
    let (date, adapter) = (out.date, out.adapter);
    let mut csv = String::from(
        "date,adapter,driver,pipeline,width,height,coverage_target,coverage_measured,cell,candidates,visible,pass,median_ms,min_ms,max_ms,timing\n",
    );
    let quote = |s: &str| format!("\"{}\"", s.replace('"', "'"));
    for r in rows {
        let c = r.config;
        let timing = if r.timestamps { "timestamp" } else { "wall" };
        let mut emit = |pass: &str, median: f64, min: f64, max: f64| {
            let _ = writeln!(
                csv,
                "{date},{},{},{:?},{},{},{},{:.4},{},{},{},{pass},{median:.4},{min:.4},{max:.4},{timing}",
                quote(adapter),
                quote(driver),
                r.pipeline,
                c.width,
                c.height,
                c.coverage,
                r.coverage_measured,
                c.cell,
                r.candidates,
                r.visible
            );
        };
        emit("frame", r.frame_ms, r.frame_ms, r.frame_ms);
        for p in &r.passes {
            emit(p.name, p.median, p.min, p.max);
        }
    }
    out.text("passes.csv", &csv)?;
    out.markdown("summary.md", &table(rows))?;
    out.plot("frame_time.png", |path| plot(rows, path));
    Ok(())
}

const FONT: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// Registers the DejaVu font as plotters' "sans-serif", once per process.
pub(crate) fn register_font() -> Result<()> {
    static DONE: std::sync::OnceLock<std::result::Result<(), String>> = std::sync::OnceLock::new();
    DONE.get_or_init(|| {
        let bytes = std::fs::read(FONT)
            .map_err(|e| format!("the plot needs the font {FONT} (fonts-dejavu-core): {e}"))?;
        plotters::style::register_font(
            "sans-serif",
            plotters::style::FontStyle::Normal,
            Box::leak(bytes.into_boxed_slice()),
        )
        .map_err(|_| "the font could not be registered".to_string())
    })
    .clone()
    .map_err(|e| anyhow::anyhow!(e))
}

/// Frame time against visible strokes, log-log, a line per pipeline and resolution at 50 %
/// coverage. Needs the DejaVu font (Debian package fonts-dejavu-core) for its labels.
fn plot(rows: &[Row], path: &Path) -> Result<()> {
    use plotters::prelude::*;
    register_font()?;
    let half: Vec<&Row> = rows
        .iter()
        .filter(|r| r.config.coverage == 0.5 && r.visible > 0)
        .collect();
    if half.is_empty() {
        anyhow::bail!("no 50 % coverage rows to plot");
    }
    let (xmax, ymin, ymax) = half
        .iter()
        .fold((1.0f64, f64::INFINITY, 0.0f64), |(x, lo, hi), r| {
            (
                x.max(r.visible as f64),
                lo.min(r.frame_ms),
                hi.max(r.frame_ms),
            )
        });
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            "Frame time against visible strokes (50 % coverage)",
            ("sans-serif", 22),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(
            (1.0f64..xmax * 2.0).log_scale(),
            (ymin * 0.5..ymax * 2.0).log_scale(),
        )?;
    chart
        .configure_mesh()
        .x_desc("visible strokes")
        .y_desc("ms per frame (GPU timestamps)")
        .draw()?;
    let mut series: Vec<(Pipeline, u32)> =
        half.iter().map(|r| (r.pipeline, r.config.height)).collect();
    series.sort_by_key(|(p, h)| (*h, *p == Pipeline::Vertex));
    series.dedup();
    for (k, (pipeline, height)) in series.iter().enumerate() {
        let mut points: Vec<(f64, f64)> = half
            .iter()
            .filter(|r| r.pipeline == *pipeline && r.config.height == *height)
            .map(|r| (r.visible as f64, r.frame_ms))
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        let color = Palette99::pick(k).to_rgba();
        chart
            .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))?
            .label(format!("{pipeline:?} {height}p"))
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        chart.draw_series(points.iter().map(|&p| Circle::new(p, 3, color.filled())))?;
    }
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .draw()?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coverage_distance_is_monotone_and_hits_its_target() {
        let (near, far) = (
            distance_for_coverage(1280, 720, 0.9, 35.0),
            distance_for_coverage(1280, 720, 0.1, 35.0),
        );
        assert!(near > 1.0 && far > near);
        // 10 %: the disk lies inside the frame, so pi r^2 = 0.1 w h.
        let r = (0.1f64 * 1280.0 * 720.0 / std::f64::consts::PI).sqrt();
        let tan_alpha = r / 360.0 * (17.5f64).to_radians().tan();
        assert!((far as f64 - 1.0 / tan_alpha.atan().sin()).abs() < 1e-3 * far as f64);
    }

    #[test]
    fn the_full_sweep_reaches_4_million_candidates() {
        let full = configs(false, 16384);
        let most = full
            .iter()
            .map(|c| (c.width / c.cell) * (c.height / c.cell))
            .max()
            .unwrap();
        assert!(most >= 4_000_000, "{most}");
        assert!(full.iter().any(|c| c.width == 3840));
        assert!(configs(false, 2048).iter().all(|c| c.width <= 2048));
    }
}
