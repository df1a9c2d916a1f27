//! `painterly view`: the window.

use std::path::PathBuf;

use anyhow::{Result, bail};
use clap::Args;

use super::args::{SceneArgs, parse_size};
use crate::app::output::output_dir;

#[derive(Args, Debug)]
pub(super) struct ViewArgs {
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

pub(super) fn run(args: &ViewArgs) -> Result<()> {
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
