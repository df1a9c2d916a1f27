//! The `painterly` command line.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::{Args, Parser, Subcommand};
use glam::Vec3;

use crate::Pipeline;
use crate::app::output::{output_dir, write_png};
use crate::frame::plan::Plan;
use crate::gpu::Gpu;
use crate::scene::brush::BrushKind;
use crate::scene::mesh::shapes::Builtin;
use crate::settings::effects::{
    Anchor, BrushFilter, ColorSampling, DirectionSampling, DirectionSource, Effect, Precision,
};
use crate::settings::params::{PARAMS, Param};
use crate::settings::scene_file::{ModelSource, SceneSpec};
use crate::{Readback, Renderer};

/// A painterly renderer: Gooch warm-cool shading repainted by brush strokes that a compute
/// shader generates, aligns to the surface, scales by depth and varies.
///
/// With no command, renders like `painterly render` (the built-in default scene to
/// painterly.png unless options say otherwise): `painterly --model m.obj --out m.png`.
#[derive(Parser)]
#[command(
    version,
    about,
    long_about,
    args_conflicts_with_subcommands = true,
    allow_negative_numbers = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// The render options, for `painterly [OPTIONS]` without a command.
    #[command(flatten)]
    render: RenderArgs,
}

#[derive(Subcommand)]
enum Command {
    /// Render one picture to a PNG file.
    #[command(allow_negative_numbers = true)]
    Render(Box<RenderArgs>),
    /// Open a window: turn the model with the mouse while the strokes follow, change the
    /// parameters live, see fps and per-pass GPU time; P writes a screenshot.
    #[command(allow_negative_numbers = true)]
    View(Box<ViewArgs>),
    /// Render a turntable sequence, one PNG per frame, and optionally measure its temporal
    /// coherence. Any split of a frame range across processes writes the same bytes per frame.
    #[command(allow_negative_numbers = true)]
    Animate(Box<AnimateArgs>),
    /// Benchmark the compute and vertex pipelines: per-pass GPU time over a sweep of stroke counts,
    /// object coverage and resolutions, with the floors and an atomic-append variant; writes
    /// passes.csv, summary.md and frame_time.png. With --effects: what each effect costs; with
    /// --accuracy: every accuracy knob's error and time (docs/ACCURACY.md).
    Bench(BenchArgs),
}

#[derive(Args, Debug)]
struct BenchArgs {
    /// A small sweep (320x180, three densities) that finishes in seconds.
    #[arg(long)]
    quick: bool,
    /// Measured frames per configuration, after one warm-up frame (default 5; 41 with
    /// --accuracy or --effects; 3 with --quick).
    #[arg(long)]
    frames: Option<usize>,
    /// Folder for the CSV, tables and plots.
    #[arg(long, default_value = "docs/bench")]
    out_dir: PathBuf,
    /// Instead of the sweep: the error and time of every accuracy knob (direction sampling,
    /// colour sampling, G-buffer precision, density) on the torus, and of the temporal knobs
    /// (anchor, brush filter, fade band, depth tolerance, seeds) against coherence on the knot;
    /// writes accuracy.csv, accuracy-temporal.csv, accuracy.png and the report (--report).
    #[arg(long, conflicts_with = "effects")]
    accuracy: bool,
    /// Instead of the sweep: the cost of each effect, on against off, on the default scene;
    /// writes effects.csv and effects.md.
    #[arg(long, conflicts_with = "accuracy")]
    effects: bool,
    /// Instead of the sweep: the screen grid against surface seeds (a sweep of seed counts up
    /// to 4 million, and a dolly for screen-density flatness); writes anchors.csv and anchors.md.
    #[arg(long, conflicts_with_all = ["accuracy", "effects"])]
    anchors: bool,
    /// Instead of the sweep: what real scenes cost (skinning per 1,000 vertices, 1/10/100
    /// objects of the same triangle count, texture sampling against a flat colour); writes
    /// scenes.csv and scenes.md.
    #[arg(long, conflicts_with_all = ["accuracy", "effects", "anchors"])]
    scenes: bool,
    /// Where `--accuracy` writes its report.
    #[arg(long, default_value = "docs/ACCURACY.md")]
    report: PathBuf,
}

#[derive(Args, Debug)]
struct RenderArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Print what the frame builds (passes, attachments and formats, buffers and sizes, shader
    /// variants, bytes written per frame) and exit without rendering.
    #[arg(long)]
    explain: bool,
    /// Output PNG file.
    #[arg(long, short, default_value = "painterly.png")]
    out: PathBuf,
}

#[derive(Args, Debug)]
struct ViewArgs {
    #[command(flatten)]
    scene: SceneArgs,
    /// Render this many frames, then exit (for tests and scripts).
    #[arg(long)]
    frames: Option<u32>,
    /// Where a screenshot goes (key P, or the end of --frames); default painterly-view-N.png.
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Present without waiting for vertical sync (key V switches it).
    #[arg(long)]
    no_vsync: bool,
    /// With --frames: also write the whole window (picture, panel, overlay) to this PNG.
    #[arg(long, requires = "frames")]
    window_screenshot: Option<PathBuf>,
    /// Testing: window sizes to request after frames 1, 2, ... ("WxH,WxH").
    #[arg(long, hide = true, value_delimiter = ',', value_parser = parse_size)]
    test_resizes: Vec<(u32, u32)>,
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    s.split_once('x')
        .and_then(|(w, h)| Some((w.trim().parse().ok()?, h.trim().parse().ok()?)))
        .ok_or_else(|| format!("'{s}' is not a size like 640x360"))
}

#[derive(Args, Debug)]
struct AnimateArgs {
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
    /// (e.g. 0..1.25); frame n shows time A + n / fps. Needs an animated glTF model.
    #[arg(long, value_parser = parse_time_range, requires = "fps")]
    time: Option<(f32, f32)>,
    /// Frames per second of the model's animation, with --time.
    #[arg(long, requires = "time")]
    fps: Option<f32>,
    /// Also measure the temporal coherence of consecutive frames (motion-compensated pixel
    /// difference, stroke persistence); prints a table and writes coherence.csv in --out, and
    /// the metric's floor (the first frame against itself moved by under a pixel) into
    /// coherence-floor.csv.
    #[arg(long)]
    coherence: bool,
}

fn parse_time_range(s: &str) -> Result<(f32, f32), String> {
    let bad = || format!("'{s}' is not a time range in seconds like 0..1.25");
    let (a, b) = s.split_once("..").ok_or_else(bad)?;
    let (a, b): (f32, f32) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if !(a.is_finite() && b.is_finite() && a >= 0.0 && b >= a) {
        return Err(format!(
            "'{s}': times must be finite, from 0, and the end not before the start"
        ));
    }
    Ok((a, b))
}

fn parse_range(s: &str) -> Result<std::ops::Range<u32>, String> {
    let bad = || format!("'{s}' is not a frame range like 0..120 (start included, end excluded)");
    let (a, b) = s.split_once("..").ok_or_else(bad)?;
    let (a, b): (u32, u32) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if b <= a {
        return Err(format!(
            "the frame range {s} is empty: END must be greater than START"
        ));
    }
    Ok(a..b)
}

/// The scene and every frame parameter, shared by render, view and animate.
#[derive(Args, Debug)]
struct SceneArgs {
    /// Scene file (TOML), or a built-in scene: knot (the default), torus, sphere, plane. The
    /// options below override it; scenes/knot.toml documents every key and its default.
    #[arg(long)]
    scene: Option<String>,
    /// The scalar parameters (settings/params.rs: one row each).
    #[command(flatten)]
    params: ParamArgs,
    /// OBJ model to render instead of the scene's (the camera is fitted to its bounds).
    #[arg(long, conflicts_with = "builtin")]
    model: Option<PathBuf>,
    /// Built-in procedural model instead of the scene's.
    #[arg(long, value_enum)]
    builtin: Option<Builtin>,
    /// Brush: bristle, flat, splatter, or a PNG file (its alpha, or its luminance if opaque) [bristle].
    #[arg(long)]
    brush: Option<BrushKind>,
    /// Direction towards the light in view space, "x,y,z" (x right, y up, z towards the viewer) [-0.4,0.7,0.6].
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true)]
    light: Option<Vec3>,
    /// Object colour "r,g,b" in 0..1 [0.75,0.3,0.2].
    #[arg(long, value_parser = parse_vec3)]
    object_color: Option<Vec3>,
    /// Background colour "r,g,b" in 0..1 [0.93,0.91,0.86].
    #[arg(long, value_parser = parse_vec3)]
    background: Option<Vec3>,
    /// Camera yaw around the model in degrees [the model's own view].
    #[arg(long)]
    yaw: Option<f32>,
    /// Camera pitch in degrees [the model's own view].
    #[arg(long)]
    pitch: Option<f32>,
    /// Camera vertical field of view in degrees [35].
    #[arg(long)]
    fov: Option<f32>,
    /// Camera distance from its target [fitted to the model].
    #[arg(long)]
    distance: Option<f32>,
    /// Look through the model file's camera N (glTF, from 0); --yaw and --pitch then turn from it.
    #[arg(long, value_name = "N")]
    camera: Option<usize>,
    /// Cap on the stroke buffer below the device's limit (extra strokes are dropped with a warning).
    #[arg(long)]
    max_strokes: Option<u32>,
    /// compute: strokes generated on the GPU; vertex: the seed project's vertex-shader grid, for comparison [compute].
    #[arg(long, value_enum)]
    pipeline: Option<Pipeline>,
    /// Where stroke candidates come from: screen (a jittered grid, dealt anew each frame) or surface (seeds on the mesh, carried with it) [surface].
    #[arg(long, value_enum)]
    anchor: Option<Anchor>,
    /// Stroke shape: dab (a brush quad) or curve (a ribbon traced along the direction field) [dab].
    #[arg(long = "stroke", value_enum)]
    shape: Option<crate::settings::StrokeShape>,
    /// Switch an effect on (repeatable): tangent_align, depth_scale, color_variance, highlight, underpainting, ...
    #[arg(long = "on", value_enum, value_name = "EFFECT")]
    effects_on: Vec<Effect>,
    /// Switch an effect off (repeatable); an effect that is off is not built at all.
    #[arg(long = "off", value_enum, value_name = "EFFECT")]
    effects_off: Vec<Effect>,
    /// The field strokes align to [auto: UV tangents where the mesh has UVs, else the surface].
    #[arg(long, value_enum)]
    direction: Option<DirectionSource>,
    /// How the direction is read at a stroke's centre [nearest].
    #[arg(long, value_enum)]
    direction_sampling: Option<DirectionSampling>,
    /// Disc radius in texels of tensor direction sampling [2].
    #[arg(long)]
    tensor_radius: Option<u32>,
    /// A stroke's colour: the texel under its centre, or the mean over its footprint [center].
    #[arg(long, value_enum)]
    color_sampling: Option<ColorSampling>,
    /// Samples of footprint colour sampling, the centre included [8].
    #[arg(long)]
    color_samples: Option<u32>,
    /// G-buffer precision: u8 (Rgba8Unorm colour, Rg16Float direction), f16, f32 [u8].
    #[arg(long, value_enum)]
    precision: Option<Precision>,
    /// Brush mask sampling: bilinear (no mipmaps), trilinear or anisotropic [trilinear].
    #[arg(long, value_enum)]
    brush_filter: Option<BrushFilter>,
}

/// The command-line options of [`PARAMS`], built from its rows: flag, help (doc, default,
/// range) and value; the values given, in table order.
#[derive(Debug, Default)]
struct ParamArgs(Vec<(&'static Param, f64)>);

impl clap::FromArgMatches for ParamArgs {
    fn from_arg_matches(m: &clap::ArgMatches) -> Result<Self, clap::Error> {
        let mut a = Self::default();
        a.update_from_arg_matches(m)?;
        Ok(a)
    }

    fn update_from_arg_matches(&mut self, m: &clap::ArgMatches) -> Result<(), clap::Error> {
        for p in PARAMS {
            if let Some(flag) = p.flag
                && let Some(&v) = m.get_one::<f64>(flag)
            {
                self.0.retain(|(q, _)| q.key != p.key);
                self.0.push((p, v));
            }
        }
        Ok(())
    }
}

impl clap::Args for ParamArgs {
    fn augment_args(mut cmd: clap::Command) -> clap::Command {
        for p in PARAMS {
            if let Some(flag) = p.flag {
                cmd = cmd.arg(
                    clap::Arg::new(flag)
                        .long(flag)
                        .value_name(if p.integer { "N" } else { "X" })
                        .value_parser(clap::value_parser!(f64))
                        .allow_negative_numbers(true)
                        .help(p.help()),
                );
            }
        }
        cmd
    }

    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        Self::augment_args(cmd)
    }
}

fn parse_vec3(s: &str) -> Result<Vec3, String> {
    let parts: Vec<&str> = s.split(',').collect();
    let values: Vec<f32> = parts
        .iter()
        .filter_map(|p| p.trim().parse::<f32>().ok())
        .collect();
    match values[..] {
        [x, y, z] if parts.len() == 3 && values.iter().all(|v| v.is_finite()) => {
            Ok(Vec3::new(x, y, z))
        }
        _ => Err(format!(
            "'{s}' is not three finite numbers separated by commas, like 0.5,0.2,1"
        )),
    }
}

fn put<T: Clone>(slot: &mut T, value: &Option<T>) {
    if let Some(v) = value {
        *slot = v.clone();
    }
}

impl SceneArgs {
    /// The scene file (or the default scene) with the command line's options applied.
    fn spec(&self) -> Result<SceneSpec> {
        let mut spec = match &self.scene {
            Some(name) => SceneSpec::load(name)?,
            None => SceneSpec::builtin("knot")?,
        };
        if let Some(path) = &self.model {
            spec.model = ModelSource::File(path.clone());
        }
        if let Some(b) = self.builtin {
            spec.model = ModelSource::Builtin(b);
        }
        if self.model.is_some() || self.builtin.is_some() {
            // The scene's view was chosen for its own model: fit the new one from its own view.
            spec.camera = crate::settings::scene_file::CameraSpec {
                fov: spec.camera.fov,
                ..Default::default()
            };
        }
        let c = &mut spec.camera;
        if self.yaw.is_some() {
            c.yaw = self.yaw;
        }
        if self.pitch.is_some() {
            c.pitch = self.pitch;
        }
        put(&mut c.fov, &self.fov);
        if self.distance.is_some() {
            c.distance = self.distance;
        }
        if self.camera.is_some() {
            c.file = self.camera;
        }
        let s = &mut spec.settings;
        for &(p, v) in &self.params.0 {
            p.set(s, v)?;
        }
        put(&mut s.brush, &self.brush);
        put(&mut s.light_dir, &self.light);
        put(&mut s.gooch.object_color, &self.object_color);
        put(&mut s.background, &self.background);
        if self.max_strokes.is_some() {
            s.max_strokes = self.max_strokes;
        }
        put(&mut s.pipeline, &self.pipeline);
        put(&mut s.anchor, &self.anchor);
        put(&mut s.shape, &self.shape);
        if let Some(e) = self
            .effects_on
            .iter()
            .find(|e| self.effects_off.contains(e))
        {
            bail!("--on {e:?} and --off {e:?} contradict each other");
        }
        for &e in &self.effects_on {
            s.effects.set(e, true);
        }
        for &e in &self.effects_off {
            s.effects.set(e, false);
        }
        put(&mut s.effects.direction, &self.direction);
        let a = &mut s.accuracy;
        put(&mut a.direction_sampling, &self.direction_sampling);
        put(&mut a.tensor_radius, &self.tensor_radius);
        put(&mut a.color_sampling, &self.color_sampling);
        put(&mut a.color_samples, &self.color_samples);
        put(&mut a.precision, &self.precision);
        put(&mut a.brush_filter, &self.brush_filter);
        spec.check()?;
        Ok(spec)
    }
}

fn render(args: &RenderArgs) -> Result<()> {
    let spec = args.scene.spec()?;
    let settings = &spec.settings;
    if !args.explain {
        output_dir(&args.out)?;
    }
    let (scene, name) = spec.build()?;
    let m = &scene.mesh;
    println!(
        "model: {name}: {} vertices, {} triangles; directions from UVs {}, from surface {} (mean confidence {:.2}){}",
        m.vertices.len(),
        m.indices.len() / 3,
        m.directions.from_uv,
        m.directions.from_surface,
        m.directions.mean_confidence,
        if m.computed_normals {
            "; normals computed"
        } else {
            ""
        }
    );
    if settings.effects.tangent_align
        && settings.effects.direction == DirectionSource::Uv
        && m.directions.from_uv == 0
    {
        log::warn!(
            "direction = uv, but {name} has no UV tangents: every stroke takes the fallback angle"
        );
    }
    let renderer = Renderer::from_gpu(Gpu::new()?);
    println!("adapter: {}", renderer.gpu.describe());
    if args.explain {
        let layout = renderer.plan_layout(settings)?;
        print!(
            "{}",
            Plan::new(settings, &layout, &scene.mesh, 1 + scene.others.len())
        );
        return Ok(());
    }
    let frame = renderer.render(&scene, settings, Readback::default())?;
    let l = &frame.layout;
    let candidates = if frame.surface.is_empty() {
        format!(
            "{} candidates ({}x{} cells of {} px)",
            l.candidates, l.grid_w, l.grid_h, l.cell
        )
    } else {
        // Each object's (and each layer's) dispatch: the seeds its clusters' bounds keep.
        let run: u32 = frame.surface.iter().map(|p| p.seed_count).sum();
        format!(
            "{run} candidates (the surface seeds run of {} a mesh, the rest culled by cluster)",
            settings.seeds
        )
    };
    println!(
        "strokes: {candidates}, {} drawn{}",
        frame.args.instance_count,
        if frame.args.kept > frame.args.instance_count {
            format!(" ({} survived; capacity {})", frame.args.kept, l.capacity)
        } else {
            String::new()
        }
    );
    println!("time: {}", frame.timings);
    write_png(&frame.image, &args.out)?;
    println!(
        "wrote {} ({}x{})",
        args.out.display(),
        settings.width,
        settings.height
    );
    Ok(())
}

fn view(args: &ViewArgs) -> Result<()> {
    if args.frames == Some(0) {
        bail!("--frames must be at least 1");
    }
    for path in [&args.screenshot, &args.window_screenshot]
        .into_iter()
        .flatten()
    {
        output_dir(path)?;
    }
    let spec = args.scene.spec()?;
    crate::app::viewer::run(
        spec,
        crate::app::viewer::ViewOptions {
            frames: args.frames,
            screenshot: args.screenshot.clone(),
            vsync: !args.no_vsync,
            window_screenshot: args.window_screenshot.clone(),
            resizes: args.test_resizes.clone(),
        },
    )
}

fn animate(args: &AnimateArgs) -> Result<()> {
    use crate::app::animate::{Sequence, frame_name, prepare_dir};
    let mut spec = args.scene.spec()?;
    if args.time.is_some() && args.step.is_none() {
        spec.animation.degrees_per_frame = 0.0;
    }
    if let Some(step) = args.step {
        spec.animation.degrees_per_frame = step;
        spec.check()?;
    }
    let clock = match (args.time, args.fps) {
        (Some((a, b)), Some(fps)) => {
            if !(fps.is_finite() && fps > 0.0 && fps <= 1000.0) {
                bail!("--fps must be a number of frames per second in (0, 1000] (got {fps})");
            }
            // Both ends included where they fall on a frame.
            let count = ((b - a) as f64 * fps as f64 + 1e-6).floor() as u32 + 1;
            spec.animation.frames = count;
            Some((a, fps))
        }
        _ => None,
    };
    let range = args.frames.clone().unwrap_or(0..spec.animation.frames);
    let dir = prepare_dir(&args.out)?;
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
    let renderer = Renderer::from_gpu(Gpu::new()?);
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
    let bar = indicatif::ProgressBar::new(u64::from(range.end - range.start));
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} frames, {elapsed} elapsed, {eta} left",
        )
        .expect("a valid template"),
    );
    let readback = if args.coherence {
        Readback::ALL
    } else {
        Readback::default()
    };
    let mut previous: Option<(u32, crate::measure::coherence::FrameData)> = None;
    // The first frame's data again, for the floor (against its shifted copies).
    let mut first: Option<crate::measure::coherence::FrameData> = None;
    let mut rows = Vec::new();
    for n in range.clone() {
        let frame = seq.render(&renderer, n, readback)?;
        write_png(&frame.image, &dir.join(frame_name(n)))?;
        if args.coherence {
            let data = seq.frame_data(n, frame)?;
            if let Some((m, prev)) = &previous {
                if rows.is_empty() {
                    let map = crate::measure::coherence::difference_map(prev, &data);
                    write_png(&map, &dir.join(format!("coherence-{m:05}-{n:05}.png")))?;
                }
                rows.push((*m, n, crate::measure::coherence::between(prev, &data)));
            }
            if first.is_none() {
                first = Some(data.clone());
            }
            previous = Some((n, data));
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    let floor = if let Some(still) = &first {
        println!(
            "the metric's floor: frame {} moved by {} sub-pixel shifts, nothing turned",
            range.start,
            crate::app::animate::FLOOR_SHIFTS.len()
        );
        seq.floor(&renderer, range.start, still)?
    } else {
        Vec::new()
    };
    println!(
        "wrote {} frames: {} .. {}",
        range.end - range.start,
        dir.join(frame_name(range.start)).display(),
        frame_name(range.end - 1)
    );
    if args.coherence {
        let mut csv = String::from(
            "from,to,degrees,difference_8bit,pixels,persistence_pct,strokes,births_pct,deaths_pct,sliding_px\n",
        );
        println!(
            "\n| frames | motion-compensated difference (8-bit levels) | stroke persistence | births | deaths | sliding |"
        );
        println!("|---|---:|---:|---:|---:|---:|");
        for (a, b, c) in &rows {
            let persistence = if c.strokes == 0 {
                "n/a (no strokes read back)".to_string()
            } else {
                format!("{:.1} % of {}", c.persistence_pct, c.strokes)
            };
            println!(
                "| {a} -> {b} | {:.2} over {} px | {persistence} | {:.1} % | {:.1} % | {} |",
                c.difference,
                c.pixels,
                c.births_pct,
                c.deaths_pct,
                sliding(c.sliding_px)
            );
            csv.push_str(&format!(
                "{a},{b},{},{:.4},{},{:.3},{},{:.3},{:.3},{:.4}\n",
                seq.degrees_per_frame,
                c.difference,
                c.pixels,
                c.persistence_pct,
                c.strokes,
                c.births_pct,
                c.deaths_pct,
                c.sliding_px
            ));
        }
        if !rows.is_empty() {
            let mean_d = finite_mean(rows.iter().map(|r| r.2.difference));
            let mean = |f: fn(&crate::measure::coherence::Coherence) -> f64| {
                finite_mean(rows.iter().map(|r| f(&r.2)))
            };
            println!(
                "| mean of {} pairs | {mean_d:.2} | {} | {} | {} | {} |",
                rows.len(),
                percent(mean(|c| c.persistence_pct)),
                percent(mean(|c| c.births_pct)),
                percent(mean(|c| c.deaths_pct)),
                sliding(mean(|c| c.sliding_px))
            );
            let floor_d = finite_mean(floor.iter().map(|r| r.1.difference));
            println!(
                "| floor: frame {} shifted {} times by under a pixel, nothing turned | {floor_d:.2} | {} | | | {} |",
                range.start,
                floor.len(),
                percent(finite_mean(floor.iter().map(|r| r.1.persistence_pct))),
                sliding(finite_mean(floor.iter().map(|r| r.1.sliding_px)))
            );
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
        let path = dir.join("coherence.csv");
        std::fs::write(&path, csv).with_context(|| format!("cannot write {}", path.display()))?;
        println!("wrote {}", path.display());
        let mut csv = String::from(
            "frame,shift_x_px,shift_y_px,difference_8bit,pixels,persistence_pct,strokes,sliding_px\n",
        );
        for ([x, y], c) in &floor {
            csv.push_str(&format!(
                "{},{x},{y},{:.4},{},{:.3},{},{:.4}\n",
                range.start, c.difference, c.pixels, c.persistence_pct, c.strokes, c.sliding_px
            ));
        }
        let path = dir.join("coherence-floor.csv");
        std::fs::write(&path, csv).with_context(|| format!("cannot write {}", path.display()))?;
        println!("wrote {} (the floor, shift by shift)", path.display());
    }
    Ok(())
}

/// Today's date (UTC) as YYYY-MM-DD, from the system clock.
fn today() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    // Days since 1970-01-01 to a civil date (Howard Hinnant's algorithm).
    let z = (secs / 86_400) as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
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

fn bench(args: &BenchArgs) -> Result<()> {
    if args.frames == Some(0) {
        bail!("--frames must be at least 1");
    }
    // Effects and accuracy differences are a few per cent: they need more frames than the sweep.
    let frames = args.frames.unwrap_or(
        match (args.quick, args.accuracy || args.effects || args.scenes) {
            (true, _) => 3,
            (false, false) => 5,
            (false, true) => 41,
        },
    );
    let renderer = Renderer::from_gpu(Gpu::new()?);
    let gpu = &renderer.gpu;
    println!("adapter: {}", gpu.describe());
    if !gpu.timestamps {
        println!(
            "note: this adapter has no timestamp queries; times are wall time of whole frames, no per-pass split"
        );
    }
    let date = today();
    if args.accuracy {
        let rows =
            crate::measure::accuracy::run(&renderer, args.quick, frames, |l| eprintln!("{l}"))?;
        println!("\n{}", crate::measure::accuracy::table(&rows));
        let temporal =
            crate::measure::temporal::run(&renderer, args.quick, frames, |l| eprintln!("{l}"))?;
        println!("{}", crate::measure::temporal::table(&temporal));
        let base = crate::measure::accuracy::base_settings(args.quick)?;
        let written = crate::measure::accuracy::write_outputs(
            &rows,
            &temporal,
            &args.out_dir,
            &args.report,
            &gpu.info.name,
            &date,
            frames,
            (base.width, base.height),
            (
                crate::measure::temporal::size(args.quick),
                crate::measure::temporal::pairs(args.quick),
            ),
        )?;
        for path in written {
            println!("wrote {}", path.display());
        }
        return Ok(());
    }
    if args.anchors {
        let rows =
            crate::measure::anchors::run(&renderer, args.quick, frames, |l| eprintln!("{l}"))?;
        let dolly = crate::measure::anchors::dolly(&renderer, args.quick)?;
        let coverage = crate::measure::anchors::coverage(&renderer, args.quick)?;
        let prep = crate::measure::anchors::seed_prep(args.quick)?;
        println!("\n{}", crate::measure::anchors::table(&rows, &dolly));
        println!("{}", crate::measure::anchors::coverage_table(&coverage));
        println!("{}", crate::measure::anchors::seed_table(&prep));
        for path in crate::measure::anchors::write_outputs(
            &rows,
            &dolly,
            &coverage,
            &prep,
            &args.out_dir,
            &gpu.info.name,
            &date,
        )? {
            println!("wrote {}", path.display());
        }
        return Ok(());
    }
    if args.scenes {
        use crate::measure::scenes;
        let skin = scenes::skinning(&renderer, args.quick, frames)?;
        let objects = scenes::objects(&renderer, args.quick, frames)?;
        let texture = scenes::texture(&renderer, args.quick, frames)?;
        println!("\n{}", scenes::table(&skin, &objects, &texture));
        for path in scenes::write_outputs(
            &skin,
            &objects,
            &texture,
            &args.out_dir,
            &gpu.info.name,
            &date,
        )? {
            println!("wrote {}", path.display());
        }
        return Ok(());
    }
    if args.effects {
        let rows =
            crate::measure::effect_cost::run(&renderer, args.quick, frames, |l| eprintln!("{l}"))?;
        println!("\n{}", crate::measure::effect_cost::table(&rows));
        for path in
            crate::measure::effect_cost::write_outputs(&rows, &args.out_dir, &gpu.info.name, &date)?
        {
            println!("wrote {}", path.display());
        }
        return Ok(());
    }
    let configs = crate::measure::sweep::configs(args.quick, gpu.limits.max_texture_dimension_2d);
    println!(
        "{} configurations x 2 pipelines, {frames} frames each after a warm-up frame",
        configs.len()
    );
    let rows = crate::measure::sweep::run(&renderer, &configs, frames, |line| eprintln!("{line}"))?;
    println!("\n{}", crate::measure::sweep::table(&rows));
    let written = crate::measure::sweep::write_outputs(
        &rows,
        &args.out_dir,
        &gpu.info.name,
        &format!("{} {}", gpu.info.driver, gpu.info.driver_info),
        &date,
    )?;
    for path in written {
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// Runs the `painterly` command line with the process arguments.
pub fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    let command = cli
        .command
        .unwrap_or_else(|| Command::Render(Box::new(cli.render)));
    let result = match &command {
        Command::Render(args) => render(args),
        Command::View(args) => view(args),
        Command::Animate(args) => animate(args),
        Command::Bench(args) => bench(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
