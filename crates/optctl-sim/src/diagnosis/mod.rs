//! Stability diagnosis and limit checks of a run, returned as [`Warning`]s (data; a front
//! end shows them):
//! - before the run ([`linear`]): the loop linearized in (q~, q~') with thetahat frozen,
//!   continuous (eigenvalues, time constants) and sampled-data with zero-order hold
//!   (spectral radius, largest stable control period), at q(0) and along q_r;
//! - during the run ([`after`], fed each log sample, so a run without a log gets them
//!   too): V rising under the optimal law where Theorem 2 forbids
//!   it, a growing tracking error, URDF position, velocity and effort limits, torque
//!   clipping per joint.

pub mod after;
pub mod context;
pub mod linear;

use optctl_dyn::ModelWarning;
use serde::{Deserialize, Serialize};

use crate::error::SimError;
use crate::scenario::{Models, Prepared, Scenario};
use crate::simulate::{SimResult, log_rows, simulate_observed};

pub use after::{AfterRun, after_run};
pub use context::RunContext;
pub use linear::{LinearPoint, Stability, analyze, analyze_with};

/// One finding about a run: what (`kind`), where (`joint` by name, `t`), and a message
/// with the cause and a remedy. Written to `summary.json` as
/// `"warnings": [{"kind", "joint", "t", "message"}]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Warning {
    /// Stable key: `unstable_linearization`, `sampled_data_unstable`, `lyapunov_increase`,
    /// `tracking_error_growing`, `position_limit`, `velocity_limit`, `effort_limit`,
    /// `torque_clipping`.
    pub kind: String,
    /// The joint concerned (None for the whole loop).
    pub joint: Option<String>,
    /// The time of the first occurrence \[s\] (None before the run).
    pub t: Option<f64>,
    /// Cause and remedy.
    pub message: String,
}

impl Warning {
    pub(crate) fn new(kind: &str, joint: Option<&str>, t: Option<f64>, message: String) -> Self {
        Self {
            kind: kind.into(),
            joint: joint.map(str::to_string),
            t,
            message,
        }
    }
}

impl std::fmt::Display for Warning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.kind)?;
        if let Some(j) = &self.joint {
            write!(f, " [{j}]")?;
        }
        if let Some(t) = self.t {
            write!(f, " at t = {t:.6} s")?;
        }
        write!(f, ": {}", self.message)
    }
}

/// The kind of a load warning of a model (as [`Warning::kind`], prefixed `model_`):
/// `model_triangle_inequality`, `model_not_positive_semidefinite`,
/// `model_singular_mass_matrix`, `model_repeated_element`, `model_mimic_on_fixed_joint`
/// (`model_warning` for a kind this version does not know).
pub fn model_warning_kind(w: &ModelWarning) -> &'static str {
    match w {
        ModelWarning::TriangleInequality { .. } => "model_triangle_inequality",
        ModelWarning::NotPositiveSemidefinite { .. } => "model_not_positive_semidefinite",
        ModelWarning::SingularMassMatrix { .. } => "model_singular_mass_matrix",
        ModelWarning::RepeatedElement { .. } => "model_repeated_element",
        ModelWarning::MimicOnFixedJoint { .. } => "model_mimic_on_fixed_joint",
        _ => "model_warning",
    }
}

/// The diagnosis of a run up to its start: the linear analysis ([`analyze_with`]; with
/// `scan = false` the largest stable periods only where a warning quotes them) and the
/// streaming checks ([`AfterRun`]) to feed each log sample of the run. A failed analysis
/// (a singular M at a sampled pose) is the run's error, as a failed step would be.
pub fn begin(
    scenario: &Scenario,
    models: &Models,
    prep: &Prepared,
    scan: bool,
) -> Result<(Stability, AfterRun), SimError> {
    let ctx = RunContext::new(scenario, models, prep);
    let stability = analyze_with(&prep.closed_loop, &prep.x0, prep.options.t_end, &ctx, scan)?;
    Ok((stability, AfterRun::new(ctx, log_rows(&prep.options))))
}

/// Runs `prep` (prepared from `scenario` and `models`) with the diagnosis ([`begin`]): the
/// linear analysis before, the run with each log sample fed to the streaming checks; all
/// warnings, the analysis' first, land in `summary.warnings`. A run stopped before its end
/// (interrupted) logged fewer rows than planned: its kept log is checked again whole
/// ([`after_run`]), so that the quarters of the growth check are those of its rows.
pub fn simulate_diagnosed(
    scenario: &Scenario,
    models: &Models,
    prep: &mut Prepared,
    progress: Option<crate::simulate::Progress<'_>>,
    mut before: impl FnMut(&Stability),
) -> Result<(SimResult, Stability), SimError> {
    let (stability, mut after) = begin(scenario, models, prep, true)?;
    before(&stability);
    let mut result = simulate_observed(
        &mut prep.closed_loop,
        &prep.x0,
        &prep.options,
        progress,
        &mut |r| after.push(r),
    )?;
    result.summary.warnings = stability.warnings.clone();
    if after.seen() == after.expected() {
        result.summary.warnings.extend(after.finish());
    } else {
        let ctx = after.context();
        result.summary.warnings.extend(after_run(ctx, &result.log));
    }
    Ok((result, stability))
}
