//! `painterly animate`: a turntable (or the model's animation) as one PNG per frame, and
//! optionally its temporal coherence.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use clap::Args;

use super::args::{SceneArgs, parse_range, parse_time_range};
use crate::aov::AovLayer;
use crate::app::animate::{FLOOR_SHIFTS, Sequence, frame_name, prepare_dir};
use crate::app::output::{StrokeFormat, write_atomic, write_png};
use crate::export::StrokeExport;
use crate::gpu::Gpu;
use crate::measure::coherence::{self, Coherence, FrameData};
use crate::measure::report::{
    Col::{L, R},
    Table,
};
use crate::render::Readback;
use crate::render::Renderer;
use crate::settings::scene_file::SceneSpec;

#[derive(Args, Debug)]
pub(super) struct AnimateArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Frames to render, START..END (END excluded), e.g. 0..120 [the scene's 0..frames]. A
    /// frame's bytes do not depend on which other frames a process renders.
    #[arg(long, value_parser = parse_range)]
    frames: Option<std::ops::Range<u32>>,
    /// Folder for the frames (frame-00000.png, ...); made if missing.
    #[arg(long, short)]
    out: PathBuf,
    /// Turntable step: camera yaw per frame in degrees [3; 0 with --time].
    #[arg(long, allow_hyphen_values = true)]
    step: Option<f32>,
    /// The model's animation from A to B seconds, both included where they fall on a frame
    /// (e.g. 0..1.25); frame n shows time A + n / fps. Needs an animated glTF or USD model.
    #[arg(long, value_parser = parse_time_range, requires = "fps")]
    time: Option<(f32, f32)>,
    /// Frames per second: of the model's animation with --time, and of the --video.
    #[arg(long)]
    fps: Option<f32>,
    /// Also encode the frames as an H.264 MP4 at --fps (24 without it), through ffmpeg (on
    /// PATH, or PAINTERLY_FFMPEG); written beside its name and renamed when complete.
    #[arg(long, value_name = "FILE.mp4")]
    video: Option<PathBuf>,
    /// Also measure the temporal coherence of consecutive frames (motion-compensated pixel
    /// difference, stroke persistence); prints a table and writes coherence.csv in --out, and
    /// the metric's floor (the first frame against itself moved by under a pixel) into
    /// coherence-floor.csv.
    #[arg(long)]
    coherence: bool,
    /// Also export each frame's strokes beside its PNG: frame-00000.json (data,
    /// docs/STROKES.md) or frame-00000.svg (vectors).
    #[arg(long, value_name = "FORMAT")]
    strokes: Option<StrokeFormat>,
    /// Also write each frame's layers for a compositor beside its PNG: frame-00000.exr (as
    /// `render --aov`: R G B A, base, Z, N, direction, object.id, stroke.id, coverage); also
    /// set by a scene file's `[output] aov`.
    #[arg(long)]
    aov: bool,
    /// The layers --aov writes, comma-separated: color, base, depth, normal, direction,
    /// object, stroke, style, coverage [all of these], and by name cryptomatte and motion (the
    /// previous frame's motion vectors).
    #[arg(long, value_name = "LIST", requires = "aov", value_parser = super::render::parse_aov_layer, value_delimiter = ',')]
    aov_layers: Option<Vec<AovLayer>>,
    /// Also write each frame's painting as layers beside its PNG: frame-00000.ora (as `render
    /// --ora`: background, underpainting, strokes, for Krita, GIMP and MyPaint).
    #[arg(long)]
    ora: bool,
}

/// Consecutive pairs' coherence: (from, to, what was measured).
type Pairs = Vec<(u32, u32, Coherence)>;

/// The scene with the command's step and clock applied; the clock is (start, fps).
fn sequence_spec(args: &AnimateArgs) -> Result<(SceneSpec, Option<(f32, f32)>)> {
    let mut spec = args.scene.spec()?;
    if args.time.is_some() && args.step.is_none() {
        spec.animation.degrees_per_frame = 0.0;
    }
    if let Some(step) = args.step {
        spec.animation.degrees_per_frame = step;
        spec.check()?;
    }
    if let Some(fps) = args.fps
        && !(fps.is_finite() && fps > 0.0 && fps <= 1000.0)
    {
        bail!("--fps must be a number of frames per second in (0, 1000] (got {fps})");
    }
    if args.fps.is_some() && args.time.is_none() && args.video.is_none() {
        bail!("--fps is the frame rate of --time's animation or of --video: give one of them");
    }
    let clock = match (args.time, args.fps) {
        (Some((a, b)), Some(fps)) => {
            // Both ends included where they fall on a frame.
            let count = ((b - a) as f64 * fps as f64 + 1e-6).floor() as u32 + 1;
            spec.animation.frames = count;
            Some((a, fps))
        }
        _ => None,
    };
    Ok((spec, clock))
}

pub(super) fn run(args: &AnimateArgs) -> Result<()> {
    let (spec, clock) = sequence_spec(args)?;
    let range = args.frames.clone().unwrap_or(0..spec.animation.frames);
    if args.video.is_some() {
        crate::app::video::check_ffmpeg()?;
    }
    let dir = prepare_dir(&args.out)?;
    if let Some(path) = &args.video {
        crate::app::output::output_dir(path)?;
    }
    // Each frame's EXR beside its PNG: the flags over the scene file's [output] table (its
    // path names the single frame of `render`; a sequence numbers its frames).
    let aov = (args.aov || spec.output.aov.is_some()).then(|| {
        (args.aov_layers.clone())
            .or(spec.output.aov_layers.clone())
            .unwrap_or(AovLayer::ALL.to_vec())
    });
    let mut seq = Sequence::new(&spec)?;
    if let Some((start, fps)) = clock {
        if seq.scene.mesh.skin.is_none() {
            bail!(
                "{} has no animation: --time needs an animated glTF model (the turntable alone is --step)",
                seq.name
            );
        }
        seq.clock = Some((start, fps));
    }
    let renderer = Renderer::from_gpu(Gpu::new()?)
        .with_seed_cache(crate::scene::mesh::seed_cache::SeedCache::user());
    println!("adapter: {}", renderer.gpu.describe());
    println!(
        "{}: frames {}..{} at {} degrees per frame{} into {}",
        seq.name,
        range.start,
        range.end,
        seq.degrees_per_frame,
        match seq.clock {
            Some((a, fps)) => format!(
                ", animation from {a} s at {fps} frames per second ({:.3} s to {:.3} s)",
                seq.time(range.start),
                seq.time(range.end.saturating_sub(1))
            ),
            None => String::new(),
        },
        dir.display()
    );
    let (rows, first) = render_frames(args, aov.as_deref(), &mut seq, &renderer, &range, &dir)?;
    let floor = if let Some(still) = &first {
        println!(
            "the metric's floor: frame {} moved by {} sub-pixel shifts, nothing turned",
            range.start,
            FLOOR_SHIFTS.len()
        );
        seq.floor(&renderer, range.start, still)?
    } else {
        Vec::new()
    };
    match range.end - range.start {
        1 => println!(
            "wrote 1 frame: {}",
            dir.join(frame_name(range.start)).display()
        ),
        n => println!(
            "wrote {n} frames: {} .. {}",
            dir.join(frame_name(range.start)).display(),
            frame_name(range.end - 1)
        ),
    }
    if args.coherence {
        report(&rows, &floor, range.start, seq.degrees_per_frame, &dir)?;
    }
    Ok(())
}

/// Renders and writes every frame of `range`, with a progress bar; with `--coherence`, also
/// measures each consecutive pair (writing the first pair's difference map) and returns the
/// pairs and the first frame's data (for the floor).
fn render_frames(
    args: &AnimateArgs,
    aov: Option<&[AovLayer]>,
    seq: &mut Sequence,
    renderer: &Renderer,
    range: &std::ops::Range<u32>,
    dir: &Path,
) -> Result<(Pairs, Option<FrameData>)> {
    let bar = indicatif::ProgressBar::new(u64::from(range.end - range.start));
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} frames, {elapsed} elapsed, {eta} left",
        )
        .expect("a valid template"),
    );
    if args.strokes.is_some() && seq.settings.pipeline == crate::settings::Pipeline::Vertex {
        bail!("--strokes exports the compute pipeline's strokes; drop --pipeline vertex");
    }
    let outputs = aov.map_or(Readback::NONE, AovLayer::readback);
    let motion = aov.is_some_and(|l| l.contains(&AovLayer::Motion));
    if args.ora {
        crate::ora::check(&seq.settings).context("--ora")?;
    }
    let readback = Readback {
        normals: outputs.normals,
        stroke_ids: outputs.stroke_ids,
        cryptomatte: outputs.cryptomatte,
        stroke_layer: args.ora,
        ..if args.coherence {
            Readback::ALL
        } else {
            Readback {
                // The object ids name each stroke's object (screen anchor, several objects).
                gbuffer: aov.is_some()
                    || args.ora
                    || (args.strokes.is_some() && !seq.scene.others.is_empty()),
                strokes: args.strokes.is_some() || outputs.strokes,
                ..Readback::default()
            }
        }
    };
    let mut video = match &args.video {
        Some(path) => {
            let size = (seq.settings.width, seq.settings.height);
            let fps = args.fps.unwrap_or(crate::app::video::DEFAULT_FPS);
            Some(crate::app::video::VideoWriter::start(path, size, fps)?)
        }
        None => None,
    };
    let mut previous: Option<(u32, FrameData)> = None;
    // The first frame's data again, for the floor (against its shifted copies).
    let mut first: Option<FrameData> = None;
    let mut rows = Vec::new();
    for n in range.clone() {
        let frame = seq.render(renderer, n, readback)?;
        let png = dir.join(frame_name(n));
        write_png(&frame.image, &png)?;
        if let Some(v) = video.as_mut() {
            v.push(&frame.image)?;
        }
        let exr = aov
            .map(|layers| crate::aov::pending(&frame, layers))
            .transpose()?;
        if args.ora {
            let names = seq.scene.object_names();
            crate::ora::write_frame(&frame, &seq.settings, &names, &png.with_extension("ora"))?;
        }
        if let Some(format) = args.strokes {
            let export = StrokeExport::of_frame(&frame, seq.settings.background)?;
            format.write(&export, &png.with_extension(format.extension()))?;
        }
        // The frame's data for the coherence and the motion layer (against the previous).
        let data = if args.coherence || motion {
            Some(seq.frame_data(n, frame)?)
        } else {
            None
        };
        if let Some(exr) = exr {
            let more = match &data {
                Some(d) if motion => {
                    let (m, valid) = d.motion(previous.as_ref().map(|(_, p)| p));
                    crate::aov::motion_channels(&m, valid)
                }
                _ => Vec::new(),
            };
            write_atomic(&png.with_extension("exr"), |tmp| {
                exr.write(more, tmp).map(|_| ())
            })?;
        }
        if let Some(data) = data {
            if let Some((m, prev)) = previous.as_ref().filter(|_| args.coherence) {
                if rows.is_empty() {
                    let map = coherence::difference_map(prev, &data);
                    write_png(&map, &dir.join(format!("coherence-{m:05}-{n:05}.png")))?;
                }
                rows.push((*m, n, coherence::between(prev, &data)));
            }
            if args.coherence && first.is_none() {
                first = Some(data.clone());
            }
            previous = Some((n, data));
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    if let Some(v) = video {
        let path = v.finish()?;
        println!(
            "wrote {} ({} frames)",
            path.display(),
            range.end - range.start
        );
    }
    Ok((rows, first))
}

/// Prints the coherence table (each pair, their mean, the floor) and writes coherence.csv and
/// coherence-floor.csv into `dir`.
fn report(
    rows: &Pairs,
    floor: &[([f32; 2], Coherence)],
    start: u32,
    degrees: f32,
    dir: &Path,
) -> Result<()> {
    let mut csv = String::from(
        "from,to,degrees,difference_8bit,pixels,persistence_pct,strokes,births_pct,deaths_pct,sliding_px,warping_error,pop_pct\n",
    );
    let mut t = Table::new(&[
        L("frames"),
        R("motion-compensated difference (8-bit levels)"),
        R("stroke persistence"),
        R("births"),
        R("deaths"),
        R("sliding"),
        R("warping error (x1e-3)"),
        R("pops"),
    ]);
    for (a, b, c) in rows {
        let persistence = if c.strokes == 0 {
            "n/a (no strokes read back)".to_string()
        } else {
            format!("{:.1} % of {}", c.persistence_pct, c.strokes)
        };
        t.row(vec![
            format!("{a} -> {b}"),
            format!("{:.2} over {} px", c.difference, c.pixels),
            persistence,
            format!("{:.1} %", c.births_pct),
            format!("{:.1} %", c.deaths_pct),
            sliding(c.sliding_px),
            format!("{:.3}", 1e3 * c.warping_error),
            format!("{:.1} %", c.pop_pct),
        ]);
        csv.push_str(&format!(
            "{a},{b},{degrees},{:.4},{},{:.3},{},{:.3},{:.3},{:.4},{:.6},{:.3}\n",
            c.difference,
            c.pixels,
            c.persistence_pct,
            c.strokes,
            c.births_pct,
            c.deaths_pct,
            c.sliding_px,
            c.warping_error,
            c.pop_pct
        ));
    }
    if rows.is_empty() {
        println!("\n{}", t.markdown());
    } else {
        summary(t, rows, floor, start, dir);
    }
    let path = dir.join("coherence.csv");
    crate::measure::write_text(&path, &csv)?;
    println!("wrote {}", path.display());
    let mut csv = String::from(
        "frame,shift_x_px,shift_y_px,difference_8bit,pixels,persistence_pct,strokes,sliding_px\n",
    );
    for ([x, y], c) in floor {
        csv.push_str(&format!(
            "{start},{x},{y},{:.4},{},{:.3},{},{:.4}\n",
            c.difference, c.pixels, c.persistence_pct, c.strokes, c.sliding_px
        ));
    }
    let path = dir.join("coherence-floor.csv");
    crate::measure::write_text(&path, &csv)?;
    println!("wrote {} (the floor, shift by shift)", path.display());
    Ok(())
}

/// The table's closing rows: the mean over the pairs, the floor, the difference above it.
fn summary(mut t: Table, rows: &Pairs, floor: &[([f32; 2], Coherence)], start: u32, dir: &Path) {
    let mean_d = finite_mean(rows.iter().map(|r| r.2.difference));
    let mean = |f: fn(&Coherence) -> f64| finite_mean(rows.iter().map(|r| f(&r.2)));
    t.row(vec![
        format!("mean of {} pairs", rows.len()),
        format!("{mean_d:.2}"),
        percent(mean(|c| c.persistence_pct)),
        percent(mean(|c| c.births_pct)),
        percent(mean(|c| c.deaths_pct)),
        sliding(mean(|c| c.sliding_px)),
        format!("{:.3}", 1e3 * mean(|c| c.warping_error)),
        percent(mean(|c| c.pop_pct)),
    ]);
    let floor_d = finite_mean(floor.iter().map(|r| r.1.difference));
    t.row(vec![
        format!(
            "floor: frame {start} shifted {} times by under a pixel, nothing turned",
            floor.len()
        ),
        format!("{floor_d:.2}"),
        percent(finite_mean(floor.iter().map(|r| r.1.persistence_pct))),
        String::new(),
        String::new(),
        sliding(finite_mean(floor.iter().map(|r| r.1.sliding_px))),
        format!(
            "{:.3}",
            1e3 * finite_mean(floor.iter().map(|r| r.1.warping_error))
        ),
        String::new(),
    ]);
    println!("\n{}", t.markdown().trim_end());
    println!(
        "difference above the floor: {:.2} levels (what the turn changed beyond resampling the picture)",
        mean_d - floor_d
    );
    println!(
        "wrote {} (the first pair's difference, x16; blue: newly visible surface)",
        dir.join(format!("coherence-{:05}-{:05}.png", rows[0].0, rows[0].1))
            .display()
    );
}

/// The mean of the finite values (a pair without strokes in view has NaN shares); NaN if none.
fn finite_mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = values
        .filter(|v| v.is_finite())
        .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if n == 0 { f64::NAN } else { sum / n as f64 }
}

/// A share as the coherence table prints it: "n/a" where it is not defined.
fn percent(pct: f64) -> String {
    if pct.is_finite() {
        format!("{pct:.1} %")
    } else {
        "n/a".to_string()
    }
}

/// A sliding distance as the coherence table prints it: "n/a" where no stroke was in both
/// frames.
fn sliding(px: f64) -> String {
    if px.is_finite() {
        format!("{px:.3} px")
    } else {
        "n/a".to_string()
    }
}
