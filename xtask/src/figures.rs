//! Figures 3 and 4 of the paper, redrawn in the style of the run plots
//! (`optctl_sim::plot`): the paper's model as printed (C = 1/2 Mdot) and the exact-physics
//! variant in each panel, the reference q_r dashed, Fig. 4's estimate with the plant's
//! true m2 dashed, 0-10 s.

use std::path::Path;

use optctl_sim::LogRow;
use optctl_sim::SimError;
use optctl_sim::plot::{Ink, Panel, Series, number_text, plot_panels};

use crate::runs::Run;

fn series(name: &str, log: &[LogRow], f: impl Fn(&LogRow) -> f64) -> Series {
    Series::new(
        name,
        log.iter()
            .filter(|r| r.t <= 10.0 + 1e-9)
            .map(|r| (r.t, f(r)))
            .collect(),
    )
}

fn pair(paper: &Run, exact: &Run, f: impl Fn(&LogRow) -> f64 + Copy) -> Vec<Series> {
    // The two variants nearly coincide: the exact one is dashed so that both show.
    vec![
        series("paper C = 1/2 Mdot", &paper.result.log, f).ink(Ink::Palette(0)),
        series("exact C (dashed)", &exact.result.log, f)
            .ink(Ink::Palette(1))
            .dashed(),
    ]
}

/// The panels of q (with q_r dashed) and tau of both joints.
fn joints(p: &Run, e: &Run) -> Vec<Panel> {
    let name = |i: usize| {
        p.info
            .joint_names
            .get(i)
            .cloned()
            .unwrap_or(format!("q{}", i + 1))
    };
    let mut out = vec![];
    for i in 0..2 {
        let name = name(i);
        let mut s = pair(p, e, move |r| r.q[i]);
        s.push(
            series("q_r", &p.result.log, move |r| r.q_r[i])
                .ink(Ink::Black)
                .dashed(),
        );
        let mut q = Panel::new(format!("joint {name}: q, q_r"), "q [rad]", s);
        q.noise_ref = 1.0;
        out.push(q);
    }
    for i in 0..2 {
        let name = name(i);
        out.push(Panel::new(
            format!("joint {name}: tau (no effort limit)"),
            "tau [N m]",
            pair(p, e, move |r| r.tau[i]),
        ));
    }
    out
}

/// The panels of Fig. 3 (fig3, fig3_exact).
pub fn fig3(f3: &Run, f3e: &Run) -> Vec<Panel> {
    let mut fig = joints(f3, f3e);
    let energy = f3.result.summary.v0;
    let mut j = Panel::new(
        "performance index J(u), eq (15)-(16)",
        "J [J]",
        pair(f3, f3e, |r| r.j),
    );
    j.noise_ref = energy;
    let mut v = Panel::new(
        "Lyapunov function V, eq (28)",
        "V [J]",
        pair(f3, f3e, |r| r.v),
    );
    v.noise_ref = energy;
    fig.extend([j, v]);
    fig
}

/// The panels of Fig. 4 (fig4, fig4_exact): thetahat with the plant's true value of the
/// adapted parameter dashed.
pub fn fig4(f4: &Run, f4e: &Run) -> Vec<Panel> {
    let mut fig = joints(f4, f4e);
    let mut th = pair(f4, f4e, |r| r.thetahat[0]);
    let mut title = "estimate thetahat of m2".to_string();
    if let Some(t) = f4.info.theta_true.first().copied().flatten() {
        let name = format!("true m2 = {} kg", number_text(t));
        th.push(
            series(&name, &f4.result.log, |_| t)
                .ink(Ink::Black)
                .dashed(),
        );
        title = format!("{title} (true {} kg)", number_text(t));
    }
    let mut p = Panel::new(title, "thetahat [kg]", th);
    p.noise_ref = 1.0;
    fig.push(p);
    let mut v = Panel::new(
        "Lyapunov functions V (28) and V_X (50)",
        "V [J]",
        vec![
            series("V, paper C", &f4.result.log, |r| r.v).ink(Ink::Palette(0)),
            series("V_X, paper C", &f4.result.log, |r| r.v_x).ink(Ink::Palette(1)),
            series("V, exact C", &f4e.result.log, |r| r.v)
                .ink(Ink::Palette(0))
                .dashed(),
            series("V_X, exact C", &f4e.result.log, |r| r.v_x)
                .ink(Ink::Palette(1))
                .dashed(),
        ],
    );
    v.noise_ref = f4.result.summary.v0;
    fig.push(v);
    fig
}

/// Writes fig3.{svg,png} and fig4.{svg,png} into `dir`.
pub fn write(dir: &Path, runs: &[Run]) -> Result<(), SimError> {
    std::fs::create_dir_all(dir).map_err(|source| SimError::Io {
        path: dir.display().to_string(),
        source,
    })?;
    let (f3, f3e, f4, f4e) = (&runs[0], &runs[1], &runs[2], &runs[3]);
    let (p3, p4) = (fig3(f3, f3e), fig4(f4, f4e));
    for ext in ["svg", "png"] {
        plot_panels(
            &dir.join(format!("fig3.{ext}")),
            "Fig. 3: optimal control law (59), known parameters",
            &p3,
            2,
        )?;
        plot_panels(
            &dir.join(format!("fig4.{ext}")),
            "Fig. 4: self-optimizing adaptive law (60), m2 unknown",
            &p4,
            2,
        )?;
    }
    Ok(())
}
