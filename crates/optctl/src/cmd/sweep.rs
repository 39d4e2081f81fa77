//! `optctl sweep SWEEP.toml --out DIR [--jobs N] [--shard I/N]`: runs a robustness sweep
//! (every perturbed scenario under every law, in parallel) and writes runs.csv,
//! traces.csv, summary.json, sweep.json and the figures into DIR; `optctl sweep merge
//! SHARD_DIR... --out DIR` combines the folders of `--shard I/N` runs into the files of
//! the unsharded run; `optctl sweep SWEEP.toml --bench [--jobs N] [--shard I/N] [--repeat
//! R]` writes nothing and prints the throughput of the sweep at 1 and N jobs against its
//! bare simulations ([`optctl_sim::sweep::bench`]).

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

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
    after_help = "Example:\n  optctl sweep fixtures/sweeps/panda-grid.toml --out out/sweep --shard 0/3\n  \
                  optctl sweep fixtures/sweeps/panda-payload-10k.toml --bench --shard 0/500"
)]
pub struct SweepArgs {
    /// `merge SHARD_DIR... --out DIR`.
    #[command(subcommand)]
    pub merge: Option<SweepCommand>,
    /// Sweep file (TOML, keys in docs/sweeps.md).
    #[arg(required = true)]
    pub sweep: Option<PathBuf>,
    /// Output folder (created).
    #[arg(long, required_unless_present = "bench", conflicts_with = "bench")]
    pub out: Option<PathBuf>,
    /// Write nothing; time the rows (of the shard) bare, then swept at 1 job and at --jobs
    /// (default 2): rows/s, speed-up and the per-row overhead beyond the simulation.
    #[arg(long)]
    pub bench: bool,
    /// With --bench: repetitions of every phase (interleaved; the minimum is reported).
    #[arg(long, requires = "bench", default_value_t = 1)]
    pub repeat: usize,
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
    let shard = match &args.shard {
        Some(s) => parse_shard(s)?,
        None => (0, 1),
    };
    let jobs = match args.jobs {
        Some(0) => return Err(CliError::input("--jobs 0: at least one job")),
        Some(j) => j,
        None if args.bench => 2,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let Some(file) = &args.sweep else {
        return Err(CliError::input("optctl sweep SWEEP.toml --out DIR"));
    };
    if args.bench {
        return bench(file, shard, jobs, args.repeat);
    }
    let Some(out) = &args.out else {
        return Err(CliError::input("optctl sweep SWEEP.toml --out DIR"));
    };
    crate::cmd::simulate::check_out_dir(out)?;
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

/// `optctl sweep --bench`: the timings of [`optctl_sim::sweep::bench::bench`] and the
/// machine's load average.
fn bench(file: &Path, shard: (usize, usize), jobs: usize, repeat: usize) -> Result<(), CliError> {
    if repeat == 0 {
        return Err(CliError::input("--repeat 0: at least one repetition"));
    }
    let load_start = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let t0 = std::time::Instant::now();
    let engine = Engine::new(Sweep::from_file(file).map_err(classify)?);
    let load = t0.elapsed().as_secs_f64();
    let pairs = engine.pairs(shard);
    if pairs.is_empty() {
        return Err(CliError::input(format!(
            "--shard {}/{}: no runs in this shard",
            shard.0, shard.1
        )));
    }
    let t = optctl_sim::sweep::bench::bench(&engine, &pairs, jobs, repeat)
        .map_err(|e| CliError::run(e.to_string()))?;
    let rows = t.rows as f64;
    let load_end = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let ms = |s: f64| 1e3 * s / rows;
    write_stdout(&format!(
        "bench          {} rows ({} runs x {} laws, shard {}/{}), minimum of {repeat}\n\
         load model     {load:.3} s (once per sweep)\n\
         simulation     {:.3} ms/row (integrate alone, 1 thread; {} rows not prepared)\n\
         prepare        {:.3} ms/row ({:.2} % of the simulation)\n\
         diagnosis      {:.3} ms/row before the run ({:.2} % of the simulation; CPU {:.2} %)\n\
         jobs 1         {:.3} ms/row, {:.2} rows/s, overhead {:.2} % beyond the simulation\n\
         jobs {}         {:.3} ms/row, {:.2} rows/s, {:.2}x the throughput of 1 job\n\
         cpu time       bare {:.3} s + prepare {:.3} s; sweep {:.2} s at 1 job, {:.2} s at {} \
         jobs (process, all threads); overhead {:.2} % in CPU time\n\
         loadavg        {} -> {}\n",
        t.rows,
        t.rows / engine.sweep().laws.len().max(1),
        engine.sweep().laws.len(),
        shard.0,
        shard.1,
        ms(t.bare),
        t.unprepared,
        ms(t.prepare),
        100.0 * t.prepare / t.bare,
        ms(t.diagnose.0),
        100.0 * t.diagnose.0 / t.bare,
        100.0 * t.diagnose.1 / t.cpu_bare.1,
        ms(t.sweep_1),
        rows / t.sweep_1,
        100.0 * t.overhead(),
        t.sweep_n.0,
        ms(t.sweep_n.1),
        rows / t.sweep_n.1,
        t.speedup(),
        t.cpu_bare.1,
        t.cpu_bare.0,
        t.cpu.0,
        t.cpu.1,
        t.sweep_n.0,
        100.0 * t.cpu_overhead(),
        load_start.trim(),
        load_end.trim(),
    ))
}
