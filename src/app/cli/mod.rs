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

/// Runs the `painterly` command line with the process arguments.
pub fn main() -> ExitCode {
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
