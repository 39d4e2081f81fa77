//! Errors of the simulation layer: a diverging or failing run names the time and the
//! quantity; bad scenarios name the file, the key and the reason.

use thiserror::Error;

/// Why a simulation stopped or could not start.
#[derive(Debug, Error)]
pub enum SimError {
    /// A state or an output became NaN or infinite.
    #[error("simulation diverged at t = {t:.6} s: {quantity} is {value}")]
    NonFinite {
        /// Simulation time of the check \[s\].
        t: f64,
        /// Name of the offending state component or its derivative (`q[1]`, `qdd[0]`,
        /// `thetahat rate[2]`, `J`, ...).
        quantity: String,
        /// Its value (NaN or ±inf).
        value: f64,
    },
    /// A state grew beyond the blow-up bound.
    #[error(
        "simulation diverged at t = {t:.6} s: |{quantity}| = {value:e} exceeds {limit:e}; \
         the closed loop is unstable (most often a sampled-data control period above the \
         largest stable one for these weights, or torque limits that the law saturates: \
         see the stability warnings; raise R or control faster)"
    )]
    BlowUp {
        /// Simulation time of the check \[s\].
        t: f64,
        /// Name of the offending state component (`q[1]`, `qd[0]`, `thetahat[2]`, ...).
        quantity: String,
        /// Its magnitude.
        value: f64,
        /// The blow-up bound it exceeded.
        limit: f64,
    },
    /// The adaptive integrator could not meet the tolerance with a representable step.
    #[error("step size underflow at t = {t:.6} s (h = {h:e}): the tolerance cannot be met")]
    StepUnderflow {
        /// Time at which the step was rejected \[s\].
        t: f64,
        /// The step size that underflowed \[s\].
        h: f64,
    },
    /// The integrator exceeded its step budget.
    #[error(
        "too many steps ({steps}) before t = {t:.6} s; raise max_steps or loosen the tolerance"
    )]
    TooManySteps {
        /// Time reached when the budget ran out \[s\].
        t: f64,
        /// Steps taken (the `max_steps` budget).
        steps: usize,
    },
    /// The plant's M(q) is not positive definite.
    #[error("at t = {t:.6} s the plant's inertia matrix M(q) is not positive definite")]
    SingularInertia {
        /// Time at which the plant's M(q) could not be factored \[s\].
        t: f64,
    },
    /// The controller could not evaluate its law.
    #[error("at t = {t:.6} s the control law could not be evaluated: {reason}")]
    ControllerFailed {
        /// Time of the failed control step \[s\].
        t: f64,
        /// Why (e.g. the controller model's M(q) not positive definite in law (36)).
        #[source]
        reason: Box<optctl_ctrl::CtrlError>,
    },
    /// Invalid settings (step sizes, durations, rates, sizes).
    #[error("{0}")]
    Config(String),
    /// A scenario file is invalid.
    #[error("{file}: {reason}")]
    Scenario {
        /// The scenario file (as given).
        file: String,
        /// Key and reason (see [`SpecError`]).
        reason: String,
    },
    /// Writing output failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory being written.
        path: String,
        /// The underlying I/O error.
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

    /// The same error with `hint` appended to its reason (`reason: hint`).
    pub fn with_hint(mut self, hint: impl AsRef<str>) -> Self {
        self.reason = format!("{}: {}", self.reason, hint.as_ref());
        self
    }

    /// The scenario error of file `file`.
    pub fn in_file(self, file: &str) -> SimError {
        SimError::Scenario {
            file: file.into(),
            reason: self.to_string(),
        }
    }
}
