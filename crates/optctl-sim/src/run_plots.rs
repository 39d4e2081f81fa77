//! The figure of a run (`plots.svg`, `plots.png`): per-joint panels of q with q_r dashed
//! and of tau with the effort limits, the tracking error |q - q_r| of every joint (linear
//! or log), V of eq (28) with V_X of eq (50), the cost J of eq (16), and thetahat of (49)
//! in one panel per unit (kg, kg m, kg m^2) with the plant's true values dashed.

use crate::plot::{Ink, Panel, Series, YScale};
use crate::run_info::{RunInfo, param_unit};
use crate::simulate::LogRow;

/// Options of the run figure.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlotOptions {
    /// Tracking error on a log axis (clipped at 1e-9 of its peak).
    pub log_error: bool,
}

/// Per-joint panels per row.
pub const PER_ROW: usize = 4;

fn points(log: &[LogRow], f: impl Fn(&LogRow) -> f64) -> Vec<(f64, f64)> {
    log.iter().map(|r| (r.t, f(r))).collect()
}

fn peak(log: &[LogRow], f: impl Fn(&LogRow) -> f64) -> f64 {
    log.iter()
        .map(f)
        .filter(|v| v.is_finite())
        .map(f64::abs)
        .fold(0.0, f64::max)
}

/// Joint `i`'s name (`joint<i+1>` when the run names none).
fn joint(info: &RunInfo, i: usize) -> String {
    info.joint_names
        .get(i)
        .cloned()
        .unwrap_or(format!("joint{}", i + 1))
}

/// A constant line over the logged time.
fn level(log: &[LogRow], y: f64) -> Vec<(f64, f64)> {
    match (log.first(), log.last()) {
        (Some(a), Some(b)) => vec![(a.t, y), (b.t, y)],
        _ => vec![],
    }
}

/// The rows of the run figure (see the module doc). Rounding noise: q and the error
/// against 1 rad (or m), tau against the largest |tau| of the run, V, V_X and J against
/// the work of that torque over 1 rad, thetahat against the largest true value.
pub fn standard_panels(log: &[LogRow], info: &RunInfo, opts: PlotOptions) -> Vec<Vec<Panel>> {
    let n = log.first().map_or(0, |r| r.q.len());
    let tau_peak = (0..n).map(|i| peak(log, |r| r.tau[i])).fold(0.0, f64::max);
    let mut q_panels = vec![];
    let mut tau_panels = vec![];
    for i in 0..n {
        let name = joint(info, i);
        let mut p = Panel::new(
            format!("{name}: q, q_r"),
            format!("q [{}]", info.q_unit(i)),
            vec![
                Series::new("q", points(log, |r| r.q[i])).ink(Ink::Palette(i)),
                Series::new("q_r", points(log, |r| r.q_r[i]))
                    .ink(Ink::Black)
                    .dashed(),
            ],
        );
        p.noise_ref = 1.0;
        q_panels.push(p);
        let mut s = vec![Series::new("tau", points(log, |r| r.tau[i])).ink(Ink::Palette(i))];
        let limit = info
            .effort_limits
            .get(i)
            .copied()
            .flatten()
            .filter(|e| e.is_finite());
        let title = match limit {
            Some(e) => {
                s.push(
                    Series::new("± effort limit", level(log, e))
                        .ink(Ink::Black)
                        .dashed(),
                );
                s.push(
                    Series::new("", level(log, -e))
                        .ink(Ink::Black)
                        .dashed()
                        .unlisted(),
                );
                format!("{name}: tau, effort limit")
            }
            None => format!("{name}: tau (no effort limit)"),
        };
        let mut p = Panel::new(title, format!("tau [{}]", info.tau_unit(i)), s);
        p.noise_ref = tau_peak;
        tau_panels.push(p);
    }
    let mut rows: Vec<Vec<Panel>> = q_panels.chunks(PER_ROW).map(<[Panel]>::to_vec).collect();
    rows.extend(tau_panels.chunks(PER_ROW).map(<[Panel]>::to_vec));
    rows.push(summary_row(log, info, opts, n, tau_peak));
    rows.extend(thetahat_rows(log, info));
    rows
}

/// Tracking error, V (and V_X), J.
fn summary_row(
    log: &[LogRow],
    info: &RunInfo,
    opts: PlotOptions,
    n: usize,
    tau_peak: f64,
) -> Vec<Panel> {
    let err = (0..n)
        .map(|i| Series::new(joint(info, i), points(log, |r| (r.q[i] - r.q_r[i]).abs())))
        .collect();
    let unit = if info.prismatic.iter().any(|p| *p) {
        "rad | m"
    } else {
        "rad"
    };
    let mut e = Panel::new(
        "tracking error |q - q_r|",
        format!("|q - q_r| [{unit}]"),
        err,
    );
    e.noise_ref = 1.0;
    if opts.log_error {
        let top = (0..n)
            .map(|i| peak(log, |r| r.q[i] - r.q_r[i]))
            .fold(0.0, f64::max);
        e.scale = YScale::Log {
            floor: if top > 0.0 { 1e-9 * top } else { 1e-12 },
        };
    }
    let adaptive = log.first().is_some_and(|r| !r.thetahat.is_empty());
    let mut vs = vec![Series::new("V (28)", points(log, |r| r.v))];
    if adaptive {
        vs.push(Series::new("V_X (50)", points(log, |r| r.v_x)));
    }
    let title = if adaptive {
        "Lyapunov functions V, V_X"
    } else {
        "Lyapunov function V, eq (28)"
    };
    let energy = tau_peak.max(peak(log, |r| r.v)).max(peak(log, |r| r.v_x));
    let mut v = Panel::new(title, "V [J]", vs);
    v.noise_ref = energy;
    let mut j = Panel::new(
        "cost J(t), eq (16)",
        "J [J]",
        vec![Series::new("J", points(log, |r| r.j))],
    );
    j.noise_ref = energy;
    vec![e, v, j]
}

/// One panel per unit of the adapted parameters, estimates solid, true values dashed in
/// the same color.
fn thetahat_rows(log: &[LogRow], info: &RunInfo) -> Vec<Vec<Panel>> {
    let p = log.first().map_or(0, |r| r.thetahat.len());
    let mut groups: Vec<(Option<&str>, Vec<usize>)> = vec![];
    for k in 0..p {
        let unit = info.theta_names.get(k).and_then(|n| param_unit(n));
        match groups.iter_mut().find(|g| g.0 == unit) {
            Some(g) => g.1.push(k),
            None => groups.push((unit, vec![k])),
        }
    }
    let order = |u: Option<&str>| match u {
        Some("kg") => 0,
        Some("kg m") => 1,
        Some(_) => 2,
        None => 3,
    };
    groups.sort_by_key(|g| order(g.0));
    let panels: Vec<Panel> = groups
        .iter()
        .map(|(unit, ks)| {
            let mut s = vec![];
            let mut truth = 0.0f64;
            let mut any_true = false;
            for (c, &k) in ks.iter().enumerate() {
                let name = info
                    .theta_names
                    .get(k)
                    .cloned()
                    .unwrap_or(format!("theta{}", k + 1));
                s.push(Series::new(name, points(log, |r| r.thetahat[k])).ink(Ink::Palette(c)));
                if let Some(t) = info
                    .theta_true
                    .get(k)
                    .copied()
                    .flatten()
                    .filter(|t| t.is_finite())
                {
                    s.push(
                        Series::new("", level(log, t))
                            .ink(Ink::Palette(c))
                            .dashed()
                            .unlisted(),
                    );
                    truth = truth.max(t.abs());
                    any_true = true;
                }
            }
            if any_true {
                s.push(
                    Series::new("true (dashed)", vec![])
                        .ink(Ink::Black)
                        .dashed(),
                );
            }
            let (title, label) = match unit {
                Some(u) => (format!("thetahat [{u}]"), format!("thetahat [{u}]")),
                None => (
                    "thetahat (other parameters)".into(),
                    "thetahat [model units]".into(),
                ),
            };
            let mut panel = Panel::new(format!("{title}, eq (49)"), label, s);
            panel.noise_ref = truth;
            panel
        })
        .collect();
    panels.chunks(3).map(<[Panel]>::to_vec).collect()
}
