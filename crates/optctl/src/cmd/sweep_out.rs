//! The files of a sweep folder and `optctl sweep merge`: runs.csv and traces.csv (rows in
//! run order, then law order), summary.json and the figures recomputed from them, and
//! sweep.json (runs, laws, shard, keep). Merging concatenates the shards' rows in shard
//! order, which is run order, so runs.csv is byte for byte the unsharded one; kept logs
//! (`keep = "worst:K"`) are re-selected from the merged rows (each shard kept its own K
//! worst, so the K worst overall are among them).

use std::path::{Path, PathBuf};

use clap::Args;
use optctl_sim::output::write_run;
use optctl_sim::sweep::table::{SweepSummary, Table};
use optctl_sim::sweep::{Engine, Keep, RunRow};
use serde::{Deserialize, Serialize};

use crate::error::CliError;
use crate::output::write_stdout;

/// Arguments of `optctl sweep merge`.
#[derive(Args, Debug)]
#[command(
    after_help = "Example:\n  optctl sweep merge out/shard0 out/shard1 out/shard2 --out out/sweep"
)]
pub struct MergeArgs {
    /// The output folders of `optctl sweep --shard I/N` (any order).
    #[arg(required = true)]
    pub shards: Vec<PathBuf>,
    /// Output folder (created).
    #[arg(long)]
    pub out: PathBuf,
}

/// sweep.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    /// Runs of the whole sweep.
    pub runs: usize,
    /// Laws, in row order.
    pub laws: Vec<String>,
    /// `[I, N]` of `--shard I/N` (`[0, 1]` unsharded or merged).
    pub shard: [usize; 2],
    /// `keep` as written.
    pub keep: String,
    /// The metric `worst:K` ranks by.
    pub keep_metric: String,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> CliError + '_ {
    move |e| CliError::run(format!("{}: {e}", path.display()))
}

fn write(path: &Path, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text).map_err(io(path))
}

/// Writes runs.csv, traces.csv, summary.json, sweep.json and the figures into `dir`.
pub fn write_outputs(dir: &Path, runs: &str, traces: &str, meta: &Meta) -> Result<(), CliError> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    write(&dir.join("runs.csv"), runs)?;
    write(&dir.join("traces.csv"), traces)?;
    let table = Table::parse(runs);
    write(
        &dir.join("summary.json"),
        &SweepSummary::of(&table).to_json(),
    )?;
    let meta_text = serde_json::to_string_pretty(meta).map_err(|e| CliError::run(e.to_string()))?;
    write(&dir.join("sweep.json"), &(meta_text + "\n"))?;
    optctl_sim::sweep::plots::write_all(&table, &Table::parse(traces), dir)
        .map_err(|e| CliError::run(e.to_string()))?;
    Ok(())
}

/// The folder name of a kept run.
fn kept_name(run: usize, law: &str) -> String {
    format!("run{run:06}-{law}")
}

/// (run, law) of the rows to keep: all, or the K with the largest finite `metric`
/// (ties by row order).
fn select(keep: &str, metric: &str, table: &Table) -> Vec<(usize, String)> {
    let runs = table.numbers("run");
    let laws = table.col("law").unwrap_or(1);
    let id = |i: usize| (runs[i] as usize, table.rows[i][laws].clone());
    if keep == "all" {
        return (0..table.rows.len()).map(id).collect();
    }
    let Some(k) = keep
        .strip_prefix("worst:")
        .and_then(|k| k.parse::<usize>().ok())
    else {
        return Vec::new();
    };
    let v = table.numbers(metric);
    let mut idx: Vec<usize> = (0..v.len()).filter(|&i| v[i].is_finite()).collect();
    idx.sort_by(|&a, &b| v[b].total_cmp(&v[a]).then(a.cmp(&b)));
    idx.into_iter().take(k).map(id).collect()
}

/// Re-runs the kept rows with their full log and writes each into `kept/`; returns how
/// many.
pub fn keep_runs(engine: &Engine, rows: &[RunRow], out: &Path) -> Result<usize, CliError> {
    let sweep = engine.sweep();
    let keep = match sweep.keep {
        Keep::None => return Ok(0),
        Keep::All => "all".to_string(),
        Keep::Worst(k) => format!("worst:{k}"),
    };
    let keys: Vec<String> = sweep.vary.iter().map(|v| v.key.clone()).collect();
    let table = Table::parse(
        &(optctl_sim::sweep::table::header(&keys) + &optctl_sim::sweep::table::lines(rows)),
    );
    let chosen = select(&keep, &sweep.keep_metric, &table);
    for (run, law) in &chosen {
        let l = sweep.laws.iter().position(|x| x == law).unwrap_or(0);
        let (prep, result) = engine
            .rerun_with_log(*run, l)
            .map_err(|e| CliError::run(format!("kept run {run} ({law}): {e}")))?;
        let dir = out.join("kept").join(kept_name(*run, law));
        write_run(
            &dir,
            &format!("{} run {run}, {law}", prep.name),
            &result,
            &prep.run_info(),
        )
        .map_err(|e| CliError::run(e.to_string()))?;
    }
    Ok(chosen.len())
}

fn read(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|e| CliError::input(format!("{}: {e}", path.display())))
}

/// Copies a folder tree.
fn copy_tree(from: &Path, to: &Path) -> Result<(), CliError> {
    std::fs::create_dir_all(to).map_err(io(to))?;
    for e in std::fs::read_dir(from).map_err(io(from))? {
        let e = e.map_err(io(from))?;
        let (src, dst) = (e.path(), to.join(e.file_name()));
        if src.is_dir() {
            copy_tree(&src, &dst)?;
        } else {
            std::fs::copy(&src, &dst).map_err(io(&src))?;
        }
    }
    Ok(())
}

/// Runs `optctl sweep merge`.
pub fn merge(args: &MergeArgs) -> Result<(), CliError> {
    let mut shards = Vec::new();
    for d in &args.shards {
        let meta: Meta = serde_json::from_str(&read(&d.join("sweep.json"))?)
            .map_err(|e| CliError::input(format!("{}: {e}", d.join("sweep.json").display())))?;
        shards.push((meta, d.clone()));
    }
    shards.sort_by_key(|(m, _)| m.shard[0]);
    let first = shards[0].0.clone();
    let n = first.shard[1];
    let order: Vec<usize> = shards.iter().map(|(m, _)| m.shard[0]).collect();
    if shards.iter().any(|(m, _)| {
        m.shard[1] != n || m.runs != first.runs || m.laws != first.laws || m.keep != first.keep
    }) || order != (0..n).collect::<Vec<_>>()
    {
        return Err(CliError::input(format!(
            "the folders are not the {n} shards of one sweep (shards found: {order:?})"
        )));
    }
    let (mut runs, mut traces) = (String::new(), String::new());
    for (k, (_, d)) in shards.iter().enumerate() {
        for (name, acc) in [("runs.csv", &mut runs), ("traces.csv", &mut traces)] {
            let text = read(&d.join(name))?;
            let mut lines = text.split_inclusive('\n');
            let head = lines.next().unwrap_or_default();
            if k == 0 {
                acc.push_str(head);
            }
            lines.for_each(|l| acc.push_str(l));
        }
    }
    let meta = Meta {
        shard: [0, 1],
        ..first.clone()
    };
    write_outputs(&args.out, &runs, &traces, &meta)?;
    let chosen = select(&first.keep, &first.keep_metric, &Table::parse(&runs));
    for (run, law) in &chosen {
        let name = kept_name(*run, law);
        if let Some((_, d)) = shards
            .iter()
            .find(|(_, d)| d.join("kept").join(&name).is_dir())
        {
            copy_tree(
                &d.join("kept").join(&name),
                &args.out.join("kept").join(&name),
            )?;
        }
    }
    write_stdout(&format!(
        "merged         {n} shards: {} rows into {}\n",
        Table::parse(&runs).rows.len(),
        args.out.display()
    ))
}
