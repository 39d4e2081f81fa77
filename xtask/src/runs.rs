//! The four runs of the paper's example: Fig. 3 (law 59) and Fig. 4 (adaptive law 60),
//! each with the paper's model as printed (C = 1/2 Mdot) and with the exact Coriolis
//! matrix. They are simulated to 20 s so that J(20) stands for J(inf) (V(20) < 1e-15 V0).

use optctl_core::Design;
use optctl_sim::output::RunInfo;
use optctl_sim::scenario::{Coriolis, ModelSpec};
use optctl_sim::{PAPER_FIG3, PAPER_FIG4, Scenario, SimError, SimResult, simulate};

/// Simulated duration [s]; figures and samples use the first 10 s.
pub const DURATION: f64 = 20.0;

/// One finished run.
pub struct Run {
    /// "fig3", "fig3_exact", "fig4", "fig4_exact".
    pub key: &'static str,
    /// The design (same for all four).
    pub design: Design,
    /// Log and summary.
    pub result: SimResult,
    /// Whether the law adapts.
    pub adaptive: bool,
    /// Joints and adapted parameters (with the plant's true values).
    pub info: RunInfo,
}

/// The scenario behind `key`.
pub fn scenario(key: &str) -> Result<Scenario, SimError> {
    let (text, exact) = match key {
        "fig3" => (PAPER_FIG3, false),
        "fig3_exact" => (PAPER_FIG3, true),
        "fig4" => (PAPER_FIG4, false),
        _ => (PAPER_FIG4, true),
    };
    let mut s = Scenario::parse(text, key)?;
    s.duration = DURATION;
    if exact {
        if let ModelSpec::PaperTwoLink(p) = &mut s.plant {
            p.coriolis = Coriolis::Exact;
        }
        s.name = format!("{}-exact", s.name);
    }
    Ok(s)
}

/// Runs one of the four.
pub fn run(key: &'static str) -> Result<Run, SimError> {
    let s = scenario(key)?;
    let mut p = s.prepare(std::path::Path::new("."), key)?;
    let result = simulate(&mut p.closed_loop, &p.x0, &p.options, None)?;
    let info = p.run_info();
    Ok(Run {
        key,
        design: p.design,
        result,
        adaptive: p.adaptive,
        info,
    })
}

/// All four, in the order fig3, fig3_exact, fig4, fig4_exact.
pub fn run_all() -> Result<Vec<Run>, SimError> {
    ["fig3", "fig3_exact", "fig4", "fig4_exact"]
        .into_iter()
        .map(run)
        .collect()
}
