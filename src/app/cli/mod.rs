//! The `painterly` command line: the shared options (`args.rs`) and one file per command.

mod animate;
mod args;
mod bench;
mod params;
mod render;
mod view;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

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
    render: render::RenderArgs,
}

#[derive(Subcommand)]
enum Command {
    /// Render one picture to a PNG file.
    #[command(allow_negative_numbers = true)]
    Render(Box<render::RenderArgs>),
    /// Open a window: turn the model with the mouse while the strokes follow, change the
    /// parameters live, see fps and per-pass GPU time; P writes a screenshot.
    #[command(allow_negative_numbers = true)]
    View(Box<view::ViewArgs>),
    /// Render a turntable sequence, one PNG per frame, and optionally measure its temporal
    /// coherence. Any split of a frame range across processes writes the same bytes per frame.
    #[command(allow_negative_numbers = true)]
    Animate(Box<animate::AnimateArgs>),
    /// Benchmarks: `bench` (or `bench sweep`) times the compute and vertex pipelines over a
    /// sweep of stroke counts, coverage and resolutions; `bench effects` prices each effect,
    /// `bench accuracy` every accuracy knob (docs/ACCURACY.md), `bench anchors` the screen
    /// grid against surface seeds, `bench scenes` real scenes' costs.
    Bench(bench::BenchArgs),
    /// Print the parameter table (name, flag, scene key, default, range, doc); `--json` for
    /// programs.
    Params(params::ParamsArgs),
}

/// The environment variable that makes this program a USD probe of the file it names.
const USD_PROBE: &str = "PAINTERLY_USD_PROBE";

/// Caps the address space of a USD probe reading `path` at 8 GiB plus 64 times the file's
/// size: a file of a few kilobytes can make the `openusd` crate touch 16 GB (found by
/// the fuzzer), which the cap turns into a failed allocation, so a crash of the probe.
fn limit_memory(path: &std::path::Path) {
    #[cfg(unix)]
    {
        let size = std::fs::metadata(path).map_or(0, |m| m.len());
        let cap = (8u64 << 30).saturating_add(size.saturating_mul(64));
        let limit = libc::rlimit {
            rlim_cur: cap as libc::rlim_t,
            rlim_max: cap as libc::rlim_t,
        };
        // SAFETY: setrlimit reads the struct it is given; the probe's own limit only.
        unsafe { libc::setrlimit(libc::RLIMIT_AS, &limit) };
    }
    #[cfg(not(unix))]
    let _ = path;
}

/// Reads the USD file at `path` in a child process of this program first: the `openusd`
/// crate aborts the process on some broken files (`scene::mesh::usd::crate_check` refuses
/// those the fuzzer found before openusd reads them; this is the second line), and that must
/// end as an error naming the file, not as this program's crash. A child that read the file or refused it is fine (this process reads it
/// again and says what it found); one that died is the error.
fn probe_usd(path: &std::path::Path) -> Result<(), String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot start a probe of it: {e}"))?;
    let mut probe = std::process::Command::new(exe);
    probe.env(USD_PROBE, path);
    crate::scene::mesh::usd::run_probe(probe)
}

/// Runs the `painterly` command line with the process arguments.
pub fn main() -> ExitCode {
    if let Some(path) = std::env::var_os(USD_PROBE) {
        // A child of this program reading a USD file first (see `probe_usd`): the exit
        // status says whether it could; the parent reads it again and says what it found.
        limit_memory(std::path::Path::new(&path));
        return match crate::scene::mesh::usd::read_usd(std::path::Path::new(&path)) {
            Ok(_) => ExitCode::SUCCESS,
            Err(_) => ExitCode::FAILURE,
        };
    }
    crate::scene::mesh::usd::set_probe(probe_usd);
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let cli = Cli::parse();
    let command = cli
        .command
        .unwrap_or_else(|| Command::Render(Box::new(cli.render)));
    let result = match &command {
        Command::Render(args) => render::run(args),
        Command::View(args) => view::run(args),
        Command::Animate(args) => animate::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Params(args) => params::run(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
