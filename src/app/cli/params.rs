//! `painterly params`: the parameter table (settings/params.rs), as text or as JSON for the
//! front ends that are not Rust.

use anyhow::Result;
use clap::Args;

use crate::settings::params;

#[derive(Args, Debug)]
pub(super) struct ParamsArgs {
    /// Write the table as JSON (name, key, flag, default, min, max, integer, doc per row).
    #[arg(long)]
    json: bool,
}

pub(super) fn run(args: &ParamsArgs) -> Result<()> {
    if args.json {
        print!("{}", params::json());
    } else {
        print!("{}", params::text_table());
    }
    Ok(())
}
