//! The report of `bench accuracy`: the table, the price list, the layers' claim, the plots,
//! the CSV and docs/ACCURACY.md.

use super::*;
use crate::measure::harness::Outputs;
use crate::measure::report::{
    Col::{L, R},
    Table,
};

/// The report's table (Markdown).
pub fn table(rows: &[Row]) -> String {
    let mut t = Table::new(&[
        L("knob"),
        L("option"),
        R("strokes"),
        R("frame ms"),
        R("knob ms"),
        R("orientation mean / p95 (deg)"),
        R("trusted %"),
        R("trusted mean / p95 (deg)"),
        R("gaps %"),
        R("spill %"),
        R("dE00"),
    ]);
    let f2 = |v: f64| format!("{v:.2}");
    for r in rows {
        let (o, ot) = (&r.orientation, &r.orientation_trusted);
        t.row(vec![
            r.knob.to_string(),
            r.option.to_string(),
            r.strokes.to_string(),
            f2(r.frame_ms),
            f2(r.knob_ms()),
            format!("{:.2} / {:.2}", o.mean_deg, o.p95_deg),
            format!("{:.1}", r.trusted_pct),
            format!("{:.2} / {:.2}", ot.mean_deg, ot.p95_deg),
            f2(r.coverage.gaps_pct),
            f2(r.coverage.spill_pct),
            f2(r.delta_e),
        ]);
    }
    t.markdown()
}

/// For each knob, every option against the knob's first (default) option: the change in its
/// judging error and in its time, in per cent.
pub fn price_list(rows: &[Row]) -> String {
    let mut t = Table::new(&[
        L("knob"),
        L("option"),
        R("error"),
        R("error change"),
        R("knob time change"),
        R("knob ms (± half IQR over frames)"),
    ]);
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
            t.row(vec![
                knob.to_string(),
                format!("{} vs {}", r.option, first.option),
                format!(
                    "{:.3} vs {:.3} {unit}",
                    r.primary_error(),
                    first.primary_error()
                ),
                format!("{:+.1} %", pct(r.primary_error(), first.primary_error())),
                format!("{:+.1} %", pct(r.knob_ms(), first.knob_ms())),
                format!(
                    "{:.2} ± {:.2} vs {:.2} ± {:.2}",
                    r.knob_ms(),
                    r.knob_spread_ms,
                    first.knob_ms(),
                    first.knob_spread_ms
                ),
            ]);
        }
    }
    t.markdown()
}

/// Rows on the Pareto front of (x, error): none faster and at least as accurate.
pub(super) fn front(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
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
pub(super) fn one_layer_at(one: &[&Row], e: f64) -> Option<(f64, f64)> {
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

/// The rows as `accuracy.csv`.
fn csv(rows: &[Row], date: &str, adapter: &str) -> String {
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
    csv
}

/// Writes `accuracy.csv`, `accuracy.png` and `accuracy-temporal.csv` into `dir` and the report
/// to `report`.
#[allow(clippy::too_many_arguments)] // reason: one call site; each is a distinct input
pub fn write_outputs(
    out: &mut Outputs<'_>,
    rows: &[Row],
    temporal: &[crate::measure::temporal::Row],
    report: &Path,
    frames: usize,
    size: (u32, u32),
    (temporal_size, temporal_pairs): ((u32, u32), u32),
) -> Result<()> {
    let (date, adapter) = (out.date, out.adapter);
    out.text("accuracy.csv", &csv(rows, date, adapter))?;
    out.text(
        "accuracy-temporal.csv",
        &crate::measure::temporal::csv(temporal, date, adapter),
    )?;
    let (png, layers_png) = (out.path("accuracy.png"), out.path("accuracy-layers.png"));
    out.plot("accuracy.png", |path| plot(rows, path));
    out.plot("accuracy-layers.png", |path| plot_layers(rows, path));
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
    out.file(report, &md)
}
