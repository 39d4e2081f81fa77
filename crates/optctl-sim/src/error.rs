//! Errors of the simulation layer: a diverging or failing run names the time and the
//! quantity; bad scenarios name the file, the key and the reason.

use thiserror::Error;

/// Why a simulation stopped or could not start.
#[derive(Debug, Error)]
pub enum SimError {
    /// A state or an output became NaN or infinite.
    #[error("simulation diverged at t = {t:.6} s: {quantity} is {value}")]
    NonFinite {
        t: f64,
        quantity: String,
        value: f64,
    },
    /// A state grew beyond the blow-up bound.
    #[error("simulation diverged at t = {t:.6} s: |{quantity}| = {value:e} exceeds {limit:e}")]
    BlowUp {
        t: f64,
        quantity: String,
        value: f64,
        limit: f64,
    },
    /// The adaptive integrator could not meet the tolerance with a representable step.
    #[error("step size underflow at t = {t:.6} s (h = {h:e}): the tolerance cannot be met")]
    StepUnderflow { t: f64, h: f64 },
    /// The integrator exceeded its step budget.
    #[error(
        "too many steps ({steps}) before t = {t:.6} s; raise max_steps or loosen the tolerance"
    )]
    TooManySteps { t: f64, steps: usize },
    /// The plant's M(q) is not positive definite.
    #[error("at t = {t:.6} s the plant's inertia matrix M(q) is not positive definite")]
    SingularInertia { t: f64 },
    /// The controller could not evaluate its law.
    #[error(
        "at t = {t:.6} s the control law could not be evaluated (controller model M(q) not positive definite)"
    )]
    ControllerFailed { t: f64 },
    /// Invalid settings (step sizes, durations, rates, sizes).
    #[error("{0}")]
    Config(String),
    /// A scenario file is invalid.
    #[error("{file}: {reason}")]
    Scenario { file: String, reason: String },
    /// Writing output failed.
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    /// An error from the control layer.
    #[error(transparent)]
    Ctrl(#[from] optctl_ctrl::CtrlError),
    /// An error from the synthesis.
    #[error(transparent)]
    Synth(#[from] optctl_core::SynthError),
}

/// A scenario section that cannot be built: the key (`plant.payload`, `weights.Q`, ...)
/// and the reason. [`SpecError::in_file`] adds the file name.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{}", key_reason(.key, .reason))]
pub struct SpecError {
    /// Dotted key of the offending entry.
    pub key: String,
    /// What is wrong with it.
    pub reason: String,
}

fn key_reason(key: &str, reason: &str) -> String {
    if key.is_empty() {
        reason.to_string()
    } else {
        format!("{key}: {reason}")
    }
}

impl SpecError {
    /// An error at `key`.
    pub fn new(key: impl Into<String>, reason: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            reason: reason.into(),
        }
    }

    /// The same error under the parent key `prefix` (`plant` + `payload`).
    pub fn under(self, prefix: &str) -> Self {
        let key = if self.key.is_empty() {
            prefix.to_string()
        } else {
            format!("{prefix}.{}", self.key)
        };
        Self { key, ..self }
    }

    /// The scenario error of file `file`.
    pub fn in_file(self, file: &str) -> SimError {
        SimError::Scenario {
            file: file.into(),
            reason: self.to_string(),
        }
    }
}
