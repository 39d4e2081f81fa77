//! Stability diagnosis and limit checks of a run, returned as [`Warning`]s (data; a front
//! end shows them):
//! - before the run ([`linear`]): the loop linearized in (q~, q~') with thetahat frozen,
//!   continuous (eigenvalues, time constants) and sampled-data with zero-order hold
//!   (spectral radius, largest stable control period), at q(0) and along q_r;
//! - after the run ([`after`]): V rising under the optimal law where Theorem 2 forbids
//!   it, a growing tracking error, URDF position, velocity and effort limits, torque
//!   clipping per joint.

pub mod after;
pub mod context;
pub mod linear;

use serde::{Deserialize, Serialize};

use crate::error::SimError;
use crate::scenario::{Models, Prepared, Scenario};
use crate::simulate::{SimResult, simulate};

pub use after::after_run;
pub use context::RunContext;
pub use linear::{LinearPoint, Stability, analyze};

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

/// Runs `prep` (prepared from `scenario` and `models`) with the diagnosis: the linear
/// analysis before ([`analyze`]), the run, the checks of its log after ([`after_run`]);
/// all warnings, the analysis' first, land in `summary.warnings`. A failed analysis
/// (a singular M at a sampled pose) is the run's error, as a failed step would be.
pub fn simulate_diagnosed(
    scenario: &Scenario,
    models: &Models,
    prep: &mut Prepared,
    progress: Option<crate::simulate::Progress<'_>>,
    mut before: impl FnMut(&Stability),
) -> Result<(SimResult, Stability), SimError> {
    let ctx = RunContext::new(scenario, models, prep);
    let stability = analyze(&prep.closed_loop, &prep.x0, prep.options.t_end, &ctx)?;
    before(&stability);
    let mut result = simulate(&mut prep.closed_loop, &prep.x0, &prep.options, progress)?;
    result.summary.warnings = stability.warnings.clone();
    result.summary.warnings.extend(after_run(&ctx, &result.log));
    Ok((result, stability))
}
