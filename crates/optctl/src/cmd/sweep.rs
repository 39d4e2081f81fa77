//! `optctl sweep SWEEP.toml --out DIR [--jobs N] [--shard I/N]`: runs a robustness sweep
//! (every perturbed scenario under every law, in parallel) and writes runs.csv,
//! traces.csv, summary.json, sweep.json and the figures into DIR; `optctl sweep merge
//! SHARD_DIR... --out DIR` combines the folders of `--shard I/N` runs into the files of
//! the unsharded run.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::{Args, Subcommand};
use optctl_sim::sweep::{Engine, Keep, Sweep, table};

use crate::cmd::simulate::classify;
use crate::cmd::sweep_out::{Meta, keep_runs, write_outputs};
use crate::error::CliError;
use crate::output::write_stdout;

/// Arguments of `optctl sweep`.
#[derive(Args, Debug)]
#[command(
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true,
    after_help = "Example:\n  optctl sweep fixtures/sweeps/panda-grid.toml --out out/sweep --shard 0/3"
)]
pub struct SweepArgs {
    /// `merge SHARD_DIR... --out DIR`.
    #[command(subcommand)]
    pub merge: Option<SweepCommand>,
    /// Sweep file (TOML, keys in docs/sweeps.md).
    #[arg(required = true)]
    pub sweep: Option<PathBuf>,
    /// Output folder (created).
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
    /// Worker threads (default: the available cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run only the I-th of N disjoint slices of the runs (0-based), e.g. `--shard 0/3`.
    #[arg(long)]
    pub shard: Option<String>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// `optctl sweep merge`.
#[derive(Subcommand, Debug)]
pub enum SweepCommand {
    /// Combine the output folders of `--shard I/N` runs into the files of the unsharded run.
    Merge(crate::cmd::sweep_out::MergeArgs),
}

/// `I/N` with I < N.
fn parse_shard(s: &str) -> Result<(usize, usize), CliError> {
    let bad = || CliError::input(format!("--shard {s}: expected I/N with 0 <= I < N"));
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

/// Runs `optctl sweep`.
pub fn run(args: &SweepArgs) -> Result<(), CliError> {
    if let Some(SweepCommand::Merge(m)) = &args.merge {
        return crate::cmd::sweep_out::merge(m);
    }
    let (Some(file), Some(out)) = (&args.sweep, &args.out) else {
        return Err(CliError::input("optctl sweep SWEEP.toml --out DIR"));
    };
    crate::cmd::simulate::check_out_dir(out)?;
    let shard = match &args.shard {
        Some(s) => parse_shard(s)?,
        None => (0, 1),
    };
    let jobs = match args.jobs {
        Some(0) => return Err(CliError::input("--jobs 0: at least one job")),
        Some(j) => j,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let sweep = Sweep::from_file(file).map_err(classify)?;
    let engine = Engine::new(sweep);
    let pairs = engine.pairs(shard);
    let show = !args.quiet && std::io::stderr().is_terminal();
    let bar = if show {
        indicatif::ProgressBar::new(pairs.len() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "sweep [{bar:40}] {pos}/{len} runs, {per_sec}, ETA {eta} ({elapsed})",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let start = std::time::Instant::now();
    let rows = engine
        .run(&pairs, jobs, &|| bar.inc(1))
        .map_err(|e| CliError::run(e.to_string()))?;
    bar.finish_and_clear();
    let secs = start.elapsed().as_secs_f64();
    let keys: Vec<String> = engine.sweep().vary.iter().map(|v| v.key.clone()).collect();
    let runs_csv = table::header(&keys) + &table::lines(&rows);
    let t_end = engine.base_duration();
    let traces_csv = table::trace_header(t_end) + &table::trace_lines(&rows);
    let meta = Meta {
        runs: engine.runs(),
        laws: engine.sweep().laws.clone(),
        shard: [shard.0, shard.1],
        keep: match engine.sweep().keep {
            Keep::None => "none".into(),
            Keep::All => "all".into(),
            Keep::Worst(k) => format!("worst:{k}"),
        },
        keep_metric: engine.sweep().keep_metric.clone(),
    };
    std::fs::create_dir_all(out).map_err(|e| CliError::run(format!("{}: {e}", out.display())))?;
    let kept = keep_runs(&engine, &rows, out)?;
    write_outputs(out, &runs_csv, &traces_csv, &meta)?;
    let failed = rows.iter().filter(|r| !r.reason.is_empty()).count();
    let diverged = rows.iter().filter(|r| r.diverged).count();
    write_stdout(&format!(
        "sweep          {} runs x {} laws (shard {}/{}: {} rows) on {jobs} jobs in {secs:.2} s \
         ({:.1} rows/s)\nfailed         {failed} ({diverged} diverged)\nkept logs      {kept}\n\
         wrote          {}/{{runs.csv, traces.csv, summary.json, sweep.json, *.svg}}\n",
        engine.runs(),
        engine.sweep().laws.len(),
        shard.0,
        shard.1,
        rows.len(),
        rows.len() as f64 / secs.max(1e-9),
        out.display()
    ))
}
