//! `painterly bench tiles`: issue 26's experiment, the tile compositor (`--paint tiles`)
//! against the indirect draw, on the default frame and the dense ones (cell 2 and 1 at 1080p,
//! screen grid), with curves named where the compositor cannot paint them. Frames of every
//! case interleaved round by round; paint is the median of its GPU timestamps; the pictures'
//! difference is measured on the CPU from both read-backs.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

use crate::measure::report::{
    Col::{L, R},
    Table,
};
use crate::render::{Readback, Renderer};
use crate::scene::Scene;
use crate::settings::scene_file::SceneSpec;
use crate::settings::{PaintMethod, RenderSettings};

/// One configuration, painted both ways.
#[derive(Clone, Debug)]
pub struct Row {
    /// The configuration.
    pub label: String,
    /// Strokes drawn.
    pub strokes: u32,
    /// Median paint milliseconds: the draw, the tiles.
    pub paint_ms: [f64; 2],
    /// The tile compositor's picture against the draw's: mean and largest absolute difference
    /// over the RGB channels, in 8-bit levels.
    pub mean_levels: f64,
    /// See `mean_levels`.
    pub max_levels: u8,
}

fn configs(quick: bool) -> Result<Vec<(String, Scene, RenderSettings)>> {
    let mut out = Vec::new();
    let sizes: &[(&str, u32, u32, u32, bool)] = if quick {
        &[
            ("default 320x180", 320, 180, 5, false),
            ("320x180 cell 1", 320, 180, 1, true),
        ]
    } else {
        &[
            ("default 1280x720", 1280, 720, 5, false),
            ("1920x1080 cell 2 (screen grid)", 1920, 1080, 2, true),
            ("1920x1080 cell 1 (screen grid)", 1920, 1080, 1, true),
        ]
    };
    for &(label, w, h, cell, screen) in sizes {
        let mut spec = SceneSpec::builtin("knot")?;
        (spec.settings.width, spec.settings.height) = (w, h);
        spec.settings.cell = cell;
        if screen {
            spec.settings.anchor = crate::settings::effects::Anchor::Screen;
        }
        let scene = spec.build()?.0;
        out.push((label.to_string(), scene, spec.settings));
    }
    Ok(out)
}

/// Mean and largest absolute RGB difference of two pictures of one size, in levels.
fn difference(a: &image::RgbaImage, b: &image::RgbaImage) -> (f64, u8) {
    let (mut sum, mut max, mut n) = (0u64, 0u8, 0u64);
    for (pa, pb) in a.pixels().zip(b.pixels()) {
        for c in 0..3 {
            let d = pa.0[c].abs_diff(pb.0[c]);
            sum += u64::from(d);
            max = max.max(d);
            n += 1;
        }
    }
    (sum as f64 / n.max(1) as f64, max)
}

/// Measures every configuration both ways, interleaved; `progress` gets a line per round.
pub fn run(
    renderer: &Renderer,
    quick: bool,
    frames: usize,
    mut progress: impl FnMut(String),
) -> Result<Vec<Row>> {
    let configs = configs(quick)?;
    let mut cases = Vec::new();
    for (_, scene, s) in &configs {
        for paint in [PaintMethod::Draw, PaintMethod::Tiles] {
            cases.push((scene, RenderSettings { paint, ..s.clone() }));
        }
    }
    let refs: Vec<(&Scene, &RenderSettings)> = cases.iter().map(|(c, s)| (*c, s)).collect();
    let times = crate::measure::sweep::timed_rounds(renderer, &refs, frames, |round| {
        progress(format!("tiles: round {round} of {frames}"))
    })?;
    let paint = |t: &[crate::measure::sweep::PassTimes]| {
        crate::measure::sweep::pass_medians(t)
            .iter()
            .find(|(n, _)| *n == "paint")
            .map_or(f64::NAN, |(_, ms)| *ms)
    };
    configs
        .iter()
        .enumerate()
        .map(|(i, (label, scene, _))| {
            let draw = renderer.render(scene, &cases[2 * i].1, Readback::default())?;
            let tiles = renderer.render(scene, &cases[2 * i + 1].1, Readback::default())?;
            let (mean_levels, max_levels) = difference(&draw.image, &tiles.image);
            Ok(Row {
                label: label.clone(),
                strokes: draw.args.instance_count,
                paint_ms: [paint(&times[2 * i]), paint(&times[2 * i + 1])],
                mean_levels,
                max_levels,
            })
        })
        .collect()
}

/// The rows as a Markdown table.
pub fn table(rows: &[Row]) -> String {
    let mut t = Table::new(&[
        L("frame"),
        R("strokes"),
        R("draw paint ms"),
        R("tiles paint ms"),
        R("tiles / draw"),
        R("mean diff (levels)"),
        R("max diff"),
    ]);
    for r in rows {
        t.row(vec![
            r.label.clone(),
            r.strokes.to_string(),
            format!("{:.2}", r.paint_ms[0]),
            format!("{:.2}", r.paint_ms[1]),
            format!("{:.2}x", r.paint_ms[1] / r.paint_ms[0]),
            format!("{:.3}", r.mean_levels),
            r.max_levels.to_string(),
        ]);
    }
    t.markdown()
        + "\nCurves: not measured; the compositor paints brush quads only (a ribbon's segments \
           are triangles the draw rasterises).\n"
}

/// Writes tiles.csv and tiles.md into `dir`; returns the paths.
pub fn write_outputs(rows: &[Row], dir: &Path, adapter: &str, date: &str) -> Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut csv = String::from(
        "date,adapter,frame,strokes,draw_paint_ms,tiles_paint_ms,mean_diff_levels,max_diff_levels\n",
    );
    for r in rows {
        let _ = writeln!(
            csv,
            "{date},\"{adapter}\",{},{},{:.4},{:.4},{:.4},{}",
            r.label, r.strokes, r.paint_ms[0], r.paint_ms[1], r.mean_levels, r.max_levels
        );
    }
    let csv_path = dir.join("tiles.csv");
    crate::measure::write_text(&csv_path, &csv)?;
    let md_path = dir.join("tiles.md");
    crate::measure::write_text(
        &md_path,
        &format!("Adapter: {adapter}; date {date}.\n\n{}", table(rows)),
    )?;
    Ok(vec![csv_path, md_path])
}
