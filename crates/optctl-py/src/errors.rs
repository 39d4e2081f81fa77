//! The exceptions of the package, each carrying the message of the Rust error it comes from
//! (which names the file, the element and the reason).
//!
//! | exception | base | raised for |
//! |---|---|---|
//! | `ModelError` | `ValueError` | a URDF that is not a model, bad arrays (shape, non-finite values), unknown parameter names, a singular `M(q)` in forward dynamics |
//! | `SynthError` | `ValueError` | weights `Q`, `R`, `S`, `K_theta` that admit no design (Theorem 1, eqs 22-32), a law that needs `T11 = t11 I` |
//! | `ScenarioError` | `ValueError` | a scenario that cannot be run (`optctl simulate` exits 2) |
//! | `SimulationError` | `RuntimeError` | a run that failed (divergence, step size; `optctl simulate` exits 1) |

use optctl_ctrl::CtrlError;
use pyo3::PyErr;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};

create_exception!(
    optctl,
    ModelError,
    PyValueError,
    "A URDF that is not a rigid-body model, or bad input to a model method (array shape, non-finite values, unknown parameter names, M(q) not positive definite)."
);
create_exception!(
    optctl,
    SynthError,
    PyValueError,
    "Weights that admit no design of Theorem 1 / eqs (29)-(32) (Q, R not symmetric positive definite, wrong sizes, Q - S'R^-1 S not positive definite, ...), or a law that needs T11 = t11 I."
);
create_exception!(
    optctl,
    ScenarioError,
    PyValueError,
    "A scenario that cannot be run: bad TOML or dict, unknown keys, bad values (optctl simulate exits 2)."
);
create_exception!(
    optctl,
    SimulationError,
    PyRuntimeError,
    "A closed-loop run that failed: divergence, step-size underflow, step budget, singular M(q) (optctl simulate exits 1)."
);

/// `ModelError(message)`.
pub fn model_err(msg: impl std::fmt::Display) -> PyErr {
    ModelError::new_err(msg.to_string())
}

/// `SynthError(message)`.
pub fn synth_err(msg: impl std::fmt::Display) -> PyErr {
    SynthError::new_err(msg.to_string())
}

/// A control-layer error: weights that give no usable design (K_theta, sizes, a
/// non-scalar T11) are synthesis errors, the rest (parameter names, state vectors, a
/// singular M(q) of the law's model) model errors.
pub fn ctrl_err(e: CtrlError) -> PyErr {
    match e {
        CtrlError::NonScalarT11 | CtrlError::KthetaNotSpd { .. } | CtrlError::Dimension { .. } => {
            synth_err(e)
        }
        _ => model_err(e),
    }
}
