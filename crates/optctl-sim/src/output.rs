//! Writing a run: `trajectory.csv` (t, q, qd, q_r, tau, u, V, V_X, J, thetahat and the
//! monitors), `summary.json`, and SVG plots of q, tau, J, V (and thetahat, V_X).

use std::fmt::Write as _;
use std::path::Path;

use crate::error::SimError;
#[cfg(feature = "plot")]
use crate::plot::{Panel, Series, plot_panels};
use crate::simulate::{LogRow, SimResult};

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> SimError + '_ {
    move |source| SimError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// The CSV text of a log. Columns: `t, q1..qn, qd1..qdn, q_r1..q_rn, tau1..taun, u1..un,
/// V, V_X, J, J_eq52, J_star, L, dVdt, dVXdt, thetahat1..thetahatp` (1-based joint numbers;
/// `thetahat_<name>` when names are given).
pub fn csv(log: &[LogRow], theta_names: &[String]) -> String {
    let mut out = String::new();
    let Some(first) = log.first() else { return out };
    let n = first.q.len();
    let mut head = vec!["t".to_string()];
    for base in ["q", "qd", "q_r", "tau", "u"] {
        head.extend((1..=n).map(|i| format!("{base}{i}")));
    }
    head.extend(["V", "V_X", "J", "J_eq52", "J_star", "L", "dVdt", "dVXdt"].map(String::from));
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

/// Panels of the standard run figure: q, tau, J, V (+ thetahat and V_X when adapting).
#[cfg(feature = "plot")]
pub fn standard_panels(
    log: &[LogRow],
    joint_names: &[String],
    theta_names: &[String],
    prismatic: &[bool],
) -> Vec<Panel> {
    let n = log.first().map_or(0, |r| r.q.len());
    let series = |f: &dyn Fn(&LogRow, usize) -> f64,
                  label: &dyn Fn(usize) -> String,
                  count: usize|
     -> Vec<Series> {
        (0..count)
            .map(|i| Series {
                name: label(i),
                points: log.iter().map(|r| (r.t, f(r, i))).collect(),
            })
            .collect()
    };
    let jn = |i: usize| joint_names.get(i).cloned().unwrap_or(format!("q{}", i + 1));
    let any_prismatic = prismatic.iter().any(|p| *p);
    let (qu, tu) = if any_prismatic {
        ("q [rad | m]", "tau [N m | N]")
    } else {
        ("q [rad]", "tau [N m]")
    };
    let mut panels = vec![
        Panel {
            title: "joint positions q".into(),
            x_label: "t [s]".into(),
            y_label: qu.into(),
            series: series(&|r, i| r.q[i], &jn, n),
        },
        Panel {
            title: "torques tau".into(),
            x_label: "t [s]".into(),
            y_label: tu.into(),
            series: series(&|r, i| r.tau[i], &jn, n),
        },
        Panel {
            title: "cost J(t), eq (16)".into(),
            x_label: "t [s]".into(),
            y_label: "J [J]".into(),
            series: series(&|r, _| r.j, &|_| "J".into(), 1),
        },
    ];
    let p = log.first().map_or(0, |r| r.thetahat.len());
    if p == 0 {
        panels.push(Panel {
            title: "Lyapunov function V, eq (28)".into(),
            x_label: "t [s]".into(),
            y_label: "V [J]".into(),
            series: series(&|r, _| r.v, &|_| "V".into(), 1),
        });
    } else {
        let mut s = series(&|r, _| r.v, &|_| "V (28)".into(), 1);
        s.extend(series(&|r, _| r.v_x, &|_| "V_X (50)".into(), 1));
        panels.push(Panel {
            title: "Lyapunov functions V, V_X".into(),
            x_label: "t [s]".into(),
            y_label: "[J]".into(),
            series: s,
        });
        let tn = |k: usize| {
            theta_names
                .get(k)
                .cloned()
                .unwrap_or(format!("theta{}", k + 1))
        };
        panels.push(Panel {
            title: "parameter estimates thetahat".into(),
            x_label: "t [s]".into(),
            y_label: "thetahat [SI]".into(),
            series: series(&|r, k| r.thetahat[k], &tn, p),
        });
    }
    panels
}

/// Writes `trajectory.csv`, `summary.json` and, with the default `plot` feature, `plots.svg`
/// and `plots.png` into `dir` (created).
pub fn write_run(
    dir: &Path,
    title: &str,
    result: &SimResult,
    joint_names: &[String],
    theta_names: &[String],
    prismatic: &[bool],
) -> Result<(), SimError> {
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let p = dir.join("trajectory.csv");
    std::fs::write(&p, csv(&result.log, theta_names)).map_err(io(&p))?;
    let p = dir.join("summary.json");
    let json = serde_json::to_string_pretty(&result.summary)
        .map_err(|e| SimError::Config(e.to_string()))?;
    std::fs::write(&p, json + "\n").map_err(io(&p))?;
    #[cfg(feature = "plot")]
    {
        let panels = standard_panels(&result.log, joint_names, theta_names, prismatic);
        plot_panels(&dir.join("plots.svg"), title, &panels, 2)?;
        plot_panels(&dir.join("plots.png"), title, &panels, 2)?;
    }
    #[cfg(not(feature = "plot"))]
    let _ = (title, joint_names, prismatic);
    Ok(())
}
