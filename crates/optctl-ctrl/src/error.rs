//! Errors of the control layer (thiserror), each naming the quantity and the reason.

use thiserror::Error;

/// Why a controller or reference could not be built.
#[derive(Debug, Error)]
pub enum CtrlError {
    /// A matrix or vector has the wrong size.
    #[error("{name}: expected {expected}, got {got}")]
    Dimension {
        /// The matrix or vector (e.g. `K_theta`, `T11`).
        name: String,
        /// The size it must have.
        expected: String,
        /// The size it has.
        got: String,
    },
    /// The adaptive law (48) and the simplified law (37) need T11 = t11 I.
    #[error(
        "the adaptive law (48)-(49) needs T11 = t11 I, but this design has a non-scalar T11; \
         with S = 0 that holds iff R = t11^2 Q11^-1: choose R proportional to the inverse of \
         the velocity block Q11 of Q (e.g. Q11 = q I and R = r I give t11 = sqrt(q r))"
    )]
    NonScalarT11,
    /// A parameter named in the unknown set does not exist in the model.
    #[error("unknown parameter '{name}' in the unknown set{hint}")]
    UnknownParameter {
        /// The name as given.
        name: String,
        /// Closest parameter or body names, as a " (did you mean ...)" suffix, or empty.
        hint: String,
    },
    /// A parameter is listed twice in the unknown set.
    #[error("parameter '{name}' is listed twice in the unknown set")]
    DuplicateParameter {
        /// The repeated parameter name.
        name: String,
    },
    /// The adaptation gain is not symmetric positive definite.
    #[error("K_theta is not symmetric positive definite ({reason})")]
    KthetaNotSpd {
        /// Asymmetry, smallest eigenvalue or singularity found.
        reason: String,
    },
    /// The reference model (4) is not stable.
    #[error(
        "reference model (4) is not stable: eigenvalue {re} {sign} {im}i of [[-K_d, -K_p], [I, 0]] \
         has a non-negative real part"
    )]
    UnstableReference {
        /// Real part of the offending eigenvalue.
        re: f64,
        /// Magnitude of its imaginary part.
        im: f64,
        /// Sign of the imaginary part (`+` or `-`).
        sign: char,
    },
    /// A trajectory definition is invalid.
    #[error("trajectory: {0}")]
    Trajectory(String),
    /// A number is NaN or infinite.
    #[error("{name} contains a non-finite value at index {index}")]
    NonFinite {
        /// The matrix or vector.
        name: String,
        /// Index of the first non-finite entry (column-major for matrices).
        index: usize,
    },
    /// A slice handed to a law evaluation has the wrong length.
    #[error("{name} has length {got}, the law needs {expected}")]
    Length {
        /// The argument (`q`, `qd`, `reference q_r`, `tau`, `thetahat`, ...).
        name: &'static str,
        /// The length the law needs (n joints or p unknown parameters).
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// `M(q)` of the controller model is not positive definite (general law (36)).
    #[error("M(q) of the controller model is not positive definite (law (36) needs M^-1)")]
    MassMatrixNotPositiveDefinite,
    /// The controller model failed (e.g. `M(q)` not positive definite in law (36), or a
    /// parameter override it refuses).
    #[error("controller model: {0}")]
    Model(#[from] optctl_dyn::DynError),
}

/// `Ok` if `v` has length `n`, else [`CtrlError::Length`] (no allocation on success).
#[inline]
pub(crate) fn check_len(name: &'static str, v: &[f64], n: usize) -> Result<(), CtrlError> {
    if v.len() == n {
        Ok(())
    } else {
        Err(CtrlError::Length {
            name,
            expected: n,
            got: v.len(),
        })
    }
}

/// Checks that `v` has length `n` and only finite entries.
pub(crate) fn check_vec(name: &str, v: &[f64], n: usize) -> Result<(), CtrlError> {
    if v.len() != n {
        return Err(CtrlError::Dimension {
            name: name.into(),
            expected: format!("length {n}"),
            got: format!("length {}", v.len()),
        });
    }
    if let Some(index) = v.iter().position(|x| !x.is_finite()) {
        return Err(CtrlError::NonFinite {
            name: name.into(),
            index,
        });
    }
    Ok(())
}
