//! `painterly bench [sweep | effects | accuracy | anchors | scenes]`: the benchmarks, each a
//! program that prints its tables and writes CSV, Markdown and plots (`bench` alone is the
//! sweep).

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use clap::{Args, Subcommand};

use crate::gpu::Gpu;
use crate::measure::harness::{Harness, Outputs};
use crate::measure::{accuracy, anchors, effect_cost, scenes, sweep, temporal};
use crate::render::Renderer;

#[derive(Args, Debug)]
pub(super) struct BenchArgs {
    #[command(subcommand)]
    what: Option<Bench>,
    #[command(flatten)]
    options: BenchOptions,
}

/// What every benchmark takes (before or after the benchmark's name).
#[derive(Args, Debug)]
struct BenchOptions {
    /// A small run (320x180, three densities for the sweep) that finishes in seconds.
    #[arg(long, global = true)]
    quick: bool,
    /// Measured frames per configuration, after one warm-up frame (default 5 for the sweep and
    /// anchors; 41 for the others; 3 with --quick).
    #[arg(long, global = true)]
    frames: Option<usize>,
    /// Folder for the CSV, tables and plots.
    #[arg(long, global = true, default_value = "docs/bench")]
    out_dir: PathBuf,
}

#[derive(Subcommand, Debug)]
enum Bench {
    /// The compute and vertex pipelines: per-pass GPU time over a sweep of stroke counts,
    /// object coverage and resolutions, with the floors and an atomic-append variant; writes
    /// passes.csv, summary.md and frame_time.png (the default).
    Sweep,
    /// The cost of each effect, on against off, on the default scene; writes effects.csv and
    /// effects.md.
    Effects,
    /// The error and time of every accuracy knob (direction sampling, colour sampling,
    /// G-buffer precision, density) on the torus, and of the temporal knobs (anchor, brush
    /// filter, fade band, depth tolerance, seeds) against coherence on the knot; writes
    /// accuracy.csv, accuracy-temporal.csv, accuracy.png and the report.
    Accuracy {
        /// Where the report goes.
        #[arg(long, default_value = "docs/ACCURACY.md")]
        report: PathBuf,
    },
    /// The screen grid against surface seeds (a sweep of seed counts up to 4 million, and a
    /// dolly for screen-density flatness); writes anchors.csv and anchors.md.
    Anchors,
    /// What real scenes cost (skinning per 1,000 vertices, 1/10/100 objects of the same
    /// triangle count, texture sampling against a flat colour); writes scenes.csv and
    /// scenes.md.
    Scenes,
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

/// One benchmark's run: the renderer, its measured frames, where it writes, and the date its
/// outputs name.
struct Run<'a> {
    renderer: Renderer,
    quick: bool,
    frames: usize,
    out_dir: &'a Path,
    date: String,
}

impl Run<'_> {
    /// The harness of a measurement of this run, its progress on standard error.
    fn harness(&self) -> Harness<'_> {
        Harness::new(&self.renderer, self.quick, self.frames, |l| {
            eprintln!("{l}")
        })
    }

    /// Where `painterly bench {mode}` writes, naming the adapter.
    fn outputs(&self, mode: &str) -> Result<Outputs<'_>> {
        let info = &self.renderer.gpu.info;
        let described = format!("{} ({} {})", info.name, info.driver, info.driver_info);
        Outputs::new(self.out_dir, mode, (&info.name, &described), &self.date)
    }
}

/// Names the files a benchmark wrote.
fn wrote(out: Outputs<'_>) {
    for path in out.written() {
        println!("wrote {}", path.display());
    }
}

pub(super) fn run(args: &BenchArgs) -> Result<()> {
    let o = &args.options;
    if o.frames == Some(0) {
        bail!("--frames must be at least 1");
    }
    let what = args.what.as_ref().unwrap_or(&Bench::Sweep);
    // Effects and accuracy differences are a few per cent: they need more frames than the sweep.
    let frames = o.frames.unwrap_or(match (o.quick, what) {
        (true, _) => 3,
        (false, Bench::Sweep | Bench::Anchors) => 5,
        (false, _) => 41,
    });
    let renderer = Renderer::from_gpu(Gpu::new()?);
    println!("adapter: {}", renderer.gpu.describe());
    if !renderer.gpu.timestamps {
        println!(
            "note: this adapter has no timestamp queries; times are wall time of whole frames, no per-pass split"
        );
    }
    let r = Run {
        renderer,
        quick: o.quick,
        frames,
        out_dir: &o.out_dir,
        date: today(),
    };
    match what {
        Bench::Sweep => run_sweep(&r),
        Bench::Effects => run_effects(&r),
        Bench::Accuracy { report } => run_accuracy(&r, report),
        Bench::Anchors => run_anchors(&r),
        Bench::Scenes => run_scenes(&r),
    }
}

fn run_sweep(r: &Run) -> Result<()> {
    let gpu = &r.renderer.gpu;
    let configs = sweep::configs(r.quick, gpu.limits.max_texture_dimension_2d);
    println!(
        "{} configurations x 2 pipelines, {} frames each after a warm-up frame",
        configs.len(),
        r.frames
    );
    let rows = sweep::run(&mut r.harness(), &configs)?;
    println!("\n{}", sweep::table(&rows));
    let mut out = r.outputs("sweep")?;
    let driver = format!("{} {}", gpu.info.driver, gpu.info.driver_info);
    sweep::write_outputs(&mut out, &rows, &driver)?;
    wrote(out);
    Ok(())
}

fn run_effects(r: &Run) -> Result<()> {
    let rows = effect_cost::run(&mut r.harness())?;
    println!("\n{}", effect_cost::table(&rows));
    let mut out = r.outputs("effects")?;
    effect_cost::write_outputs(&mut out, &rows)?;
    wrote(out);
    Ok(())
}

fn run_accuracy(r: &Run, report: &Path) -> Result<()> {
    let mut h = r.harness();
    let rows = accuracy::run(&mut h)?;
    println!("\n{}", accuracy::table(&rows));
    let temporal = temporal::run(&mut h)?;
    println!("{}", temporal::table(&temporal));
    let base = accuracy::base_settings(r.quick)?;
    let mut out = r.outputs("accuracy")?;
    accuracy::write_outputs(
        &mut out,
        &rows,
        &temporal,
        report,
        r.frames,
        (base.width, base.height),
        (temporal::size(r.quick), temporal::pairs(r.quick)),
    )?;
    wrote(out);
    Ok(())
}

fn run_anchors(r: &Run) -> Result<()> {
    let rows = anchors::run(&mut r.harness())?;
    let dolly = anchors::dolly(&r.renderer, r.quick)?;
    let coverage = anchors::coverage(&r.renderer, r.quick)?;
    let prep = anchors::seed_prep(r.quick)?;
    println!("\n{}", anchors::table(&rows, &dolly));
    println!("{}", anchors::coverage_table(&coverage));
    println!("{}", anchors::seed_table(&prep));
    let mut out = r.outputs("anchors")?;
    anchors::write_outputs(&mut out, &rows, &dolly, &coverage, &prep)?;
    wrote(out);
    Ok(())
}

fn run_scenes(r: &Run) -> Result<()> {
    let skin = scenes::skinning(&r.renderer, r.quick, r.frames)?;
    let objects = scenes::objects(&r.renderer, r.quick, r.frames)?;
    let texture = scenes::texture(&r.renderer, r.quick, r.frames)?;
    println!("\n{}", scenes::table(&skin, &objects, &texture));
    let mut out = r.outputs("scenes")?;
    scenes::write_outputs(&mut out, &skin, &objects, &texture)?;
    wrote(out);
    Ok(())
}
