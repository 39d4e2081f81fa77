//! Reading a run folder back: `trajectory.csv` (columns by name, see [`crate::output::csv`])
//! and `summary.json` (the keys of [`RunInfo::summary_json`]), for redrawing its plots.

use std::collections::HashMap;
use std::path::Path;

use crate::error::SimError;
use crate::output::{JOINT_COLUMNS, SCALAR_COLUMNS, joint_column};
use crate::run_info::RunInfo;
use crate::simulate::LogRow;

fn bad(path: &Path, reason: impl Into<String>) -> SimError {
    SimError::Scenario {
        file: path.display().to_string(),
        reason: reason.into(),
    }
}

fn read(path: &Path) -> Result<String, SimError> {
    std::fs::read_to_string(path).map_err(|source| SimError::Io {
        path: path.display().to_string(),
        source,
    })
}

/// The log and run info of the run folder `dir`. The joints and parameters are those
/// `summary.json` names; a column they need that `trajectory.csv` lacks, or a field that
/// is not a number, is an error naming the file, the line and the column.
pub fn read_run(dir: &Path) -> Result<(Vec<LogRow>, RunInfo), SimError> {
    let sp = dir.join("summary.json");
    let summary: serde_json::Value =
        serde_json::from_str(&read(&sp)?).map_err(|e| bad(&sp, format!("not JSON: {e}")))?;
    let info = RunInfo::from_summary(&summary);
    if info.joint_names.is_empty() {
        return Err(bad(
            &sp,
            "no `joints` list (written by optctl simulate since the named CSV columns)",
        ));
    }
    let cp = dir.join("trajectory.csv");
    let text = read(&cp)?;
    let mut lines = text.lines();
    let head: Vec<&str> = lines
        .next()
        .unwrap_or("")
        .split(',')
        .map(str::trim)
        .collect();
    let col: HashMap<&str, usize> = head.iter().enumerate().map(|(k, h)| (*h, k)).collect();
    let find = |name: &str| {
        col.get(name)
            .copied()
            .ok_or_else(|| bad(&cp, format!("no column `{name}` in the header")))
    };
    let n = info.joint_names.len();
    let t = find("t")?;
    let mut joint = vec![];
    for base in JOINT_COLUMNS {
        let idx = (0..n)
            .map(|i| find(&joint_column(base, &info.joint_names, i)))
            .collect::<Result<Vec<_>, _>>()?;
        joint.push(idx);
    }
    let scalars = SCALAR_COLUMNS.map(find);
    let mut sc = [0usize; 8];
    for (k, s) in scalars.into_iter().enumerate() {
        sc[k] = s?;
    }
    let theta = info
        .theta_names
        .iter()
        .map(|s| find(&format!("thetahat_{s}")))
        .collect::<Result<Vec<_>, _>>()?;
    let mut log = vec![];
    for (ln, line) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let fields: Vec<&str> = line.split(',').collect();
        let get = |k: usize| -> Result<f64, SimError> {
            let f = fields.get(k).map_or("", |f| f.trim());
            f.parse::<f64>().map_err(|_| {
                bad(
                    &cp,
                    format!(
                        "line {}, column `{}`: `{f}` is not a number",
                        ln + 2,
                        head[k]
                    ),
                )
            })
        };
        let vec_of = |idx: &[usize]| idx.iter().map(|&k| get(k)).collect::<Result<Vec<_>, _>>();
        log.push(LogRow {
            t: get(t)?,
            q: vec_of(&joint[0])?,
            qd: vec_of(&joint[1])?,
            q_r: vec_of(&joint[2])?,
            tau: vec_of(&joint[3])?,
            u: vec_of(&joint[4])?,
            v: get(sc[0])?,
            v_x: get(sc[1])?,
            j: get(sc[2])?,
            j_eq52: get(sc[3])?,
            j_star: get(sc[4])?,
            l: get(sc[5])?,
            // L(x~, u*) is not in the CSV.
            l_star: f64::NAN,
            dv_dt: get(sc[6])?,
            dvx_dt: get(sc[7])?,
            thetahat: vec_of(&theta)?,
        });
    }
    Ok((log, info))
}
