//! Writing a run: `trajectory.csv` (t, q, qd, q_r, tau, u, V, V_X, J, thetahat and the
//! monitors, columns named by joint), `summary.json` (with the keys of
//! [`RunInfo::summary_json`]), and the figure of [`crate::run_plots`] as SVG and PNG.

use std::fmt::Write as _;
use std::path::Path;

use crate::error::SimError;
#[cfg(feature = "plot")]
use crate::plot::plot_rows;
pub use crate::run_info::RunInfo;
#[cfg(feature = "plot")]
use crate::run_plots::{PlotOptions, standard_panels};
use crate::simulate::{LogRow, SimResult};

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> SimError + '_ {
    move |source| SimError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Column name of quantity `base` (`q`, `qd`, `q_r`, `tau`, `u`) of joint `i`:
/// `base[<joint name>]`, `base[joint<i+1>]` when the run names no joints.
pub fn joint_column(base: &str, joint_names: &[String], i: usize) -> String {
    match joint_names.get(i) {
        Some(name) => format!("{base}[{name}]"),
        None => format!("{base}[joint{}]", i + 1),
    }
}

/// Quantities with one column per joint, in column order.
pub const JOINT_COLUMNS: [&str; 5] = ["q", "qd", "q_r", "tau", "u"];
/// The scalar columns after the joint columns, in order.
pub const SCALAR_COLUMNS: [&str; 8] = ["V", "V_X", "J", "J_eq52", "J_star", "L", "dVdt", "dVXdt"];

/// The CSV text of a log. Columns: `t, q[<joint>]..., qd[<joint>]..., q_r[<joint>]...,
/// tau[<joint>]..., u[<joint>]..., V, V_X, J, J_eq52, J_star, L, dVdt, dVXdt,
/// thetahat_<name>...` (`thetahat<k>`, 1-based, for an unnamed parameter).
pub fn csv(log: &[LogRow], joint_names: &[String], theta_names: &[String]) -> String {
    let mut out = String::new();
    let Some(first) = log.first() else { return out };
    let n = first.q.len();
    let mut head = vec!["t".to_string()];
    for base in JOINT_COLUMNS {
        head.extend((0..n).map(|i| joint_column(base, joint_names, i)));
    }
    head.extend(SCALAR_COLUMNS.map(String::from));
    for k in 0..first.thetahat.len() {
        head.push(
            theta_names
                .get(k)
                .map_or(format!("thetahat{}", k + 1), |s| format!("thetahat_{s}")),
        );
    }
    out.push_str(&head.join(","));
    out.push('\n');
    for r in log {
        let _ = write!(out, "{}", r.t);
        for v in
            r.q.iter()
                .chain(&r.qd)
                .chain(&r.q_r)
                .chain(&r.tau)
                .chain(&r.u)
        {
            let _ = write!(out, ",{v:.12e}");
        }
        for v in [r.v, r.v_x, r.j, r.j_eq52, r.j_star, r.l, r.dv_dt, r.dvx_dt] {
            let _ = write!(out, ",{v:.12e}");
        }
        for v in &r.thetahat {
            let _ = write!(out, ",{v:.12e}");
        }
        out.push('\n');
    }
    out
}

/// Writes `trajectory.csv`, `summary.json` and, with the default `plot` feature, `plots.svg`
/// and `plots.png` into `dir` (created).
pub fn write_run(
    dir: &Path,
    title: &str,
    result: &SimResult,
    info: &RunInfo,
) -> Result<(), SimError> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let p = dir.join("trajectory.csv");
    std::fs::write(&p, csv(&result.log, &info.joint_names, &info.theta_names)).map_err(io(&p))?;
    let p = dir.join("summary.json");
    let json = serde_json::to_string_pretty(&info.summary_json(&result.summary))
        .map_err(|e| SimError::Config(e.to_string()))?;
    std::fs::write(&p, json + "\n").map_err(io(&p))?;
    #[cfg(feature = "plot")]
    write_plots(dir, title, &result.log, info, PlotOptions::default())?;
    #[cfg(not(feature = "plot"))]
    let _ = title;
    Ok(())
}

/// Writes `plots.svg` and `plots.png` of a log into `dir`.
#[cfg(feature = "plot")]
pub fn write_plots(
    dir: &Path,
    title: &str,
    log: &[LogRow],
    info: &RunInfo,
    opts: PlotOptions,
) -> Result<(), SimError> {
    let rows = standard_panels(log, info, opts);
    plot_rows(&dir.join("plots.svg"), title, &rows)?;
    plot_rows(&dir.join("plots.png"), title, &rows)
}
