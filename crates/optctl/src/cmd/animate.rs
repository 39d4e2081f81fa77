//! `optctl animate RUN_DIR [--mesh-path DIR]... [--out FILE]`: rebuilds animation.html from
//! a folder written by `optctl simulate` (run.json, scenario.resolved.toml,
//! trajectory.csv); see [`crate::animation`].

use std::path::PathBuf;

use clap::Args;

use crate::animation::animate_run;
use crate::error::CliError;
use crate::output::{write_stderr, write_stdout};

/// Arguments of `optctl animate`.
#[derive(Args, Debug)]
#[command(
    after_help = "Example: optctl animate runs/panda --mesh-path /path/to/example-robot-data/cmeel.prefix/share"
)]
pub struct AnimateArgs {
    /// Run folder written by `optctl simulate`.
    pub run_dir: PathBuf,
    /// Directory searched for `package://NAME/rest` meshes, as DIR/NAME/rest or DIR/rest
    /// (repeatable; searched before those the run was simulated with).
    #[arg(long = "mesh-path", value_name = "DIR")]
    pub mesh_path: Vec<PathBuf>,
    /// Output file (default RUN_DIR/animation.html).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Prints the animation's warnings (one line each, stderr).
pub fn print_warnings(warnings: &[String]) {
    for w in warnings {
        write_stderr(&format!("warning: {w}\n"));
    }
}

/// Runs `optctl animate`.
pub fn run(args: &AnimateArgs) -> Result<(), CliError> {
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| args.run_dir.join("animation.html"));
    let warnings = animate_run(&args.run_dir, &args.mesh_path, &out)?;
    print_warnings(&warnings);
    write_stdout(&format!("wrote          {}\n", out.display()))
}
