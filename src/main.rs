//! The `painterly` command line.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::{Args, Parser, Subcommand};
use glam::Vec3;

use painterly::brush::BrushKind;
use painterly::gpu::Gpu;
use painterly::mesh::{load_obj, shapes::Builtin};
use painterly::scene::{Gooch, Pipeline, RenderSettings, StrokeStyle, Underpainting};
use painterly::{Readback, Renderer, Scene};

/// A painterly renderer: Gooch warm-cool shading repainted by brush strokes that a compute
/// shader generates, aligns to the surface, scales by depth and varies.
///
/// With no command, renders the built-in default scene to painterly.png.
#[derive(Parser)]
#[command(version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Render one picture to a PNG file.
    #[command(allow_negative_numbers = true)]
    Render(RenderArgs),
    /// Benchmark the compute and vertex pipelines: per-pass GPU time over a sweep of stroke counts,
    /// object coverage and resolutions, with the floors and an atomic-append variant; writes
    /// passes.csv, summary.md and frame_time.png.
    Bench(BenchArgs),
}

#[derive(Args, Debug)]
struct BenchArgs {
    /// A small sweep (320x180, three densities) that finishes in seconds.
    #[arg(long)]
    quick: bool,
    /// Measured frames per configuration, after one warm-up frame (default 5; 3 with --quick).
    #[arg(long)]
    frames: Option<usize>,
    /// Folder for passes.csv, summary.md and frame_time.png.
    #[arg(long, default_value = "docs/bench")]
    out_dir: PathBuf,
}

#[derive(Args, Debug)]
struct RenderArgs {
    /// OBJ model to render (polygons are triangulated; the camera is fitted to its bounds).
    #[arg(long, conflicts_with = "builtin")]
    model: Option<PathBuf>,
    /// Built-in procedural scene, used when no --model is given.
    #[arg(long, value_enum, default_value = "knot")]
    builtin: Builtin,
    /// Output PNG file.
    #[arg(long, short, default_value = "painterly.png")]
    out: PathBuf,
    /// Image width in pixels.
    #[arg(long, default_value_t = 1280)]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 720)]
    height: u32,
    /// Seed of every random stroke attribute: the same seed gives the same picture.
    #[arg(long, default_value_t = 1)]
    seed: u32,
    /// Stroke density: edge of a grid cell in pixels, one candidate stroke per cell (smaller is denser).
    #[arg(long, default_value_t = 5)]
    cell: u32,
    /// Stroke length in grid cells at the model's centre depth.
    #[arg(long, default_value_t = 3.0)]
    brush_size: f32,
    /// Stroke width as a fraction of its length.
    #[arg(long, default_value_t = 0.45)]
    brush_width: f32,
    /// Relative size variance: each stroke is scaled by 1 ± this (0..0.9).
    #[arg(long, default_value_t = 1.0 / 3.0)]
    size_variance: f32,
    /// Angle variance in degrees (full where the surface direction is not trusted).
    #[arg(long, default_value_t = 15.0)]
    angle_variance: f32,
    /// Per-channel colour variance, 0..1.
    #[arg(long, default_value_t = 0.05)]
    color_variance: f32,
    /// Stroke angle in degrees (counter-clockwise) where the surface gives no direction.
    #[arg(long, default_value_t = -30.0)]
    fallback_angle: f32,
    /// Brush: bristle, flat, splatter, or a PNG file (its alpha, or its luminance if opaque).
    #[arg(long, default_value = "bristle")]
    brush: BrushKind,
    /// Direction towards the light in view space, "x,y,z" (x right, y up, z towards the viewer).
    #[arg(long, value_parser = parse_vec3, default_value = "-0.4,0.7,0.6", allow_hyphen_values = true)]
    light: Vec3,
    /// Gooch: blue in the cool colour.
    #[arg(long, default_value_t = 0.4)]
    k_blue: f32,
    /// Gooch: yellow in the warm colour.
    #[arg(long, default_value_t = 0.4)]
    k_yellow: f32,
    /// Gooch: share of the object colour in the cool colour.
    #[arg(long, default_value_t = 0.2)]
    alpha: f32,
    /// Gooch: share of the object colour in the warm colour.
    #[arg(long, default_value_t = 0.6)]
    beta: f32,
    /// Object colour "r,g,b" in 0..1.
    #[arg(long, value_parser = parse_vec3, default_value = "0.75,0.3,0.2")]
    object_color: Vec3,
    /// Highlight strength, 0 for none.
    #[arg(long, default_value_t = 0.6)]
    highlight: f32,
    /// Background colour "r,g,b" in 0..1.
    #[arg(long, value_parser = parse_vec3, default_value = "0.93,0.91,0.86")]
    background: Vec3,
    /// What the strokes paint over.
    #[arg(long, value_enum, default_value = "gooch")]
    underpainting: Underpainting,
    /// Camera yaw around the model in degrees (default: the scene's own view).
    #[arg(long)]
    yaw: Option<f32>,
    /// Camera pitch in degrees (default: the scene's own view).
    #[arg(long)]
    pitch: Option<f32>,
    /// Cap on the stroke buffer below the device's limit (extra strokes are dropped with a warning).
    #[arg(long)]
    max_strokes: Option<u32>,
    /// compute: strokes generated on the GPU; vertex: the seed project's vertex-shader grid, for comparison.
    #[arg(long, value_enum, default_value = "compute")]
    pipeline: Pipeline,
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

impl RenderArgs {
    fn settings(&self) -> Result<RenderSettings> {
        let check = |name: &str, v: f32, lo: f32, hi: f32| {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                bail!("--{name} must be within {lo}..={hi} (got {v})")
            }
        };
        check("brush-size", self.brush_size, 0.01, 1000.0)?;
        check("brush-width", self.brush_width, 0.01, 100.0)?;
        check("size-variance", self.size_variance, 0.0, 0.9)?;
        check("angle-variance", self.angle_variance, 0.0, 180.0)?;
        check("color-variance", self.color_variance, 0.0, 1.0)?;
        check("fallback-angle", self.fallback_angle, -360.0, 360.0)?;
        for (name, v) in [
            ("k-blue", self.k_blue),
            ("k-yellow", self.k_yellow),
            ("alpha", self.alpha),
            ("beta", self.beta),
        ] {
            check(name, v, 0.0, 1.0)?;
        }
        check("highlight", self.highlight, 0.0, 1.0)?;
        if self.light.length_squared() == 0.0 {
            bail!("--light must not be the zero vector");
        }
        Ok(RenderSettings {
            width: self.width,
            height: self.height,
            seed: self.seed,
            cell: self.cell,
            style: StrokeStyle {
                length: self.brush_size,
                width_ratio: self.brush_width,
                size_variance: self.size_variance,
                angle_variance_deg: self.angle_variance,
                color_variance: self.color_variance,
                fallback_angle_deg: self.fallback_angle,
                ..StrokeStyle::default()
            },
            gooch: Gooch {
                k_blue: self.k_blue,
                k_yellow: self.k_yellow,
                alpha: self.alpha,
                beta: self.beta,
                object_color: self.object_color,
                highlight: self.highlight,
                ..Gooch::default()
            },
            light_dir: self.light,
            background: self.background,
            underpainting: self.underpainting,
            brush: self.brush.clone(),
            max_strokes: self.max_strokes,
            pipeline: self.pipeline,
        })
    }

    fn scene(&self, aspect: f32) -> Result<(Scene, String)> {
        let (mesh, name, view) = match &self.model {
            Some(path) => (load_obj(path)?, path.display().to_string(), (-50.0, 15.0)),
            None => (
                self.builtin.mesh(),
                format!("built-in {:?}", self.builtin).to_lowercase(),
                self.builtin.view(),
            ),
        };
        let mesh = mesh
            .prepare()
            .with_context(|| format!("{name} cannot be rendered"))?;
        let scene = Scene::fitted(
            mesh,
            self.yaw.unwrap_or(view.0),
            self.pitch.unwrap_or(view.1),
            aspect,
        );
        Ok((scene, name))
    }
}

/// The folder a PNG goes into, checked before any work is done: it must exist, and the path
/// must not be a folder itself.
fn output_dir(out: &Path) -> Result<&Path> {
    let dir = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !dir.is_dir() {
        bail!(
            "cannot write {}: the folder {} does not exist",
            out.display(),
            dir.display()
        );
    }
    if out.is_dir() {
        bail!(
            "cannot write {}: it is a folder; give a file name such as {}",
            out.display(),
            out.join("painterly.png").display()
        );
    }
    Ok(dir)
}

/// Writes the PNG next to its destination, then renames it, so a failure leaves no partial file.
fn write_png(image: &image::RgbaImage, out: &Path) -> Result<()> {
    let dir = output_dir(out)?;
    let name = out
        .file_name()
        .with_context(|| format!("{} is not a file path", out.display()))?;
    let tmp = dir.join(format!(".{}.partial", name.to_string_lossy()));
    let result = image
        .save_with_format(&tmp, image::ImageFormat::Png)
        .with_context(|| format!("cannot write {}", tmp.display()))
        .and_then(|()| {
            std::fs::rename(&tmp, out).with_context(|| format!("cannot write {}", out.display()))
        });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

fn render(args: &RenderArgs) -> Result<()> {
    let settings = args.settings()?;
    output_dir(&args.out)?;
    let (scene, name) = args.scene(settings.width as f32 / settings.height as f32)?;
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
    let renderer = Renderer::new(Gpu::new()?);
    println!("adapter: {}", renderer.gpu.describe());
    let frame = renderer.render(&scene, &settings, Readback::default())?;
    let l = &frame.layout;
    println!(
        "strokes: {} candidates ({}x{} cells of {} px), {} drawn{}",
        l.candidates,
        l.grid_w,
        l.grid_h,
        l.cell,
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

fn bench(args: &BenchArgs) -> Result<()> {
    if args.frames == Some(0) {
        bail!("--frames must be at least 1");
    }
    let frames = args.frames.unwrap_or(if args.quick { 3 } else { 5 });
    let renderer = Renderer::new(Gpu::new()?);
    let gpu = &renderer.gpu;
    println!("adapter: {}", gpu.describe());
    if !gpu.timestamps {
        println!(
            "note: this adapter has no timestamp queries; times are wall time of whole frames, no per-pass split"
        );
    }
    let configs = painterly::bench::configs(args.quick, gpu.limits.max_texture_dimension_2d);
    println!(
        "{} configurations x 2 pipelines, {frames} frames each after a warm-up frame",
        configs.len()
    );
    let rows = painterly::bench::run(&renderer, &configs, frames, |line| eprintln!("{line}"))?;
    println!("\n{}", painterly::bench::table(&rows));
    let date = today();
    let written = painterly::bench::write_outputs(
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

fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    let command = cli.command.unwrap_or_else(|| {
        let Cli { command } = Cli::parse_from(["painterly", "render"]);
        command.expect("render parses with its defaults")
    });
    let result = match &command {
        Command::Render(args) => render(args),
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
