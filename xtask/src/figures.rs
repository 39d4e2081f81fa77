//! Figures 3 and 4 of the paper, redrawn: the paper's panels with the paper's model as
//! printed (C = 1/2 Mdot) and the exact-physics variant in each panel, 0-10 s.

use std::path::Path;

use optctl_sim::LogRow;
use optctl_sim::SimError;
use optctl_sim::plot::{Panel, Series, plot_panels};

use crate::runs::Run;

fn series(name: &str, log: &[LogRow], f: impl Fn(&LogRow) -> f64) -> Series {
    Series {
        name: name.into(),
        points: log
            .iter()
            .filter(|r| r.t <= 10.0 + 1e-9)
            .map(|r| (r.t, f(r)))
            .collect(),
    }
}

fn panel(title: &str, y: &str, s: Vec<Series>) -> Panel {
    Panel {
        title: title.into(),
        x_label: "t [s]".into(),
        y_label: y.into(),
        series: s,
    }
}

fn pair(paper: &Run, exact: &Run, f: impl Fn(&LogRow) -> f64 + Copy) -> Vec<Series> {
    vec![
        series("paper model (C = 1/2 Mdot)", &paper.result.log, f),
        series("exact C", &exact.result.log, f),
    ]
}

/// Writes fig3.{svg,png} and fig4.{svg,png} into `dir`.
pub fn write(dir: &Path, runs: &[Run]) -> Result<(), SimError> {
    std::fs::create_dir_all(dir).map_err(|source| SimError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let (f3, f3e, f4, f4e) = (&runs[0], &runs[1], &runs[2], &runs[3]);
    let common = |p: &Run, e: &Run| {
        vec![
            panel("q1", "q1 [rad]", pair(p, e, |r| r.q[0])),
            panel("q2", "q2 [rad]", pair(p, e, |r| r.q[1])),
            panel("tau1", "tau1 [N m]", pair(p, e, |r| r.tau[0])),
            panel("tau2", "tau2 [N m]", pair(p, e, |r| r.tau[1])),
        ]
    };
    let mut fig3 = common(f3, f3e);
    fig3.push(panel(
        "performance index J(u), eq (15)-(16)",
        "J [J]",
        pair(f3, f3e, |r| r.j),
    ));
    fig3.push(panel(
        "Lyapunov function V, eq (28)",
        "V [J]",
        pair(f3, f3e, |r| r.v),
    ));
    let mut fig4 = common(f4, f4e);
    fig4.push(panel(
        "estimate thetahat of m2 (true 10 kg)",
        "thetahat [kg]",
        pair(f4, f4e, |r| r.thetahat[0]),
    ));
    fig4.push(panel(
        "Lyapunov functions V (28) and V_X (50)",
        "[J]",
        vec![
            series("V, paper model", &f4.result.log, |r| r.v),
            series("V_X, paper model", &f4.result.log, |r| r.v_x),
            series("V, exact C", &f4e.result.log, |r| r.v),
            series("V_X, exact C", &f4e.result.log, |r| r.v_x),
        ],
    ));
    for ext in ["svg", "png"] {
        plot_panels(
            &dir.join(format!("fig3.{ext}")),
            "Fig. 3: optimal control law (59), known parameters",
            &fig3,
            2,
        )?;
        plot_panels(
            &dir.join(format!("fig4.{ext}")),
            "Fig. 4: self-optimizing adaptive law (60), m2 unknown",
            &fig4,
            2,
        )?;
    }
    Ok(())
}
