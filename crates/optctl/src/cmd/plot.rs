//! `optctl plot RUN_DIR [--log-error]`: redraws plots.svg and plots.png of a run folder
//! from its trajectory.csv and summary.json alone.

use std::path::PathBuf;

use clap::Args;
use optctl_sim::output::write_plots;
use optctl_sim::run_dir::read_run;
use optctl_sim::run_plots::PlotOptions;

use crate::cmd::simulate::classify;
use crate::error::CliError;
use crate::output::write_stdout;

/// Arguments of `optctl plot`.
#[derive(Args, Debug)]
#[command(after_help = "Example: optctl plot out/ --log-error")]
pub struct PlotArgs {
    /// A folder written by `optctl simulate --out`.
    pub run_dir: PathBuf,
    /// Draw the tracking error |q - q_r| on a log axis.
    #[arg(long)]
    pub log_error: bool,
}

/// Runs `optctl plot`.
pub fn run(args: &PlotArgs) -> Result<(), CliError> {
    let (log, info) = read_run(&args.run_dir).map_err(classify)?;
    let title = args
        .run_dir
        .file_name()
        .map_or("run".to_string(), |n| n.to_string_lossy().into_owned());
    let opts = PlotOptions {
        log_error: args.log_error,
    };
    write_plots(&args.run_dir, &title, &log, &info, opts)
        .map_err(|e| CliError::run(e.to_string()))?;
    write_stdout(&format!(
        "wrote          {}/{{plots.svg, plots.png}}\n",
        args.run_dir.display()
    ))
}
