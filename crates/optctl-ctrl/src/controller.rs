//! The interface the simulator drives: a torque law with optional adapted parameters.

use crate::reference::RefSample;

/// A control law `tau = law(q, qd, reference, thetahat)` with adaptation
/// `thetahat' = f(q, qd, reference, thetahat)` (empty for non-adaptive laws).
pub trait Controller: Send {
    /// Number of joints n.
    fn dof(&self) -> usize;
    /// Number of adapted parameters p (0 for non-adaptive laws).
    fn num_adapted(&self) -> usize {
        0
    }
    /// Computes `tau` (length n) and `dthetahat` (length p) at the given state. No
    /// allocation. Returns false when the law cannot be evaluated (e.g. the model's M(q)
    /// is not positive definite in the general law (36)).
    fn control(
        &mut self,
        q: &[f64],
        qd: &[f64],
        r: &RefSample,
        thetahat: &[f64],
        tau: &mut [f64],
        dthetahat: &mut [f64],
    ) -> bool;
}
