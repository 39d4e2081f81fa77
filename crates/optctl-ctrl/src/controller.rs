//! The interface the simulator drives: a torque law with optional adapted parameters.

use crate::reference::RefSample;

/// A control law `tau = law(q, qd, reference, thetahat)` with adaptation
/// `thetahat' = f(q, qd, reference, thetahat)` (empty for non-adaptive laws).
///
/// A law is `Send + Sync` and `Clone` (through [`CloneController`], implemented for
/// every `Controller + Clone`), so a boxed law can be copied and moved to other threads,
/// e.g. one copy of a prepared run per thread of a parameter sweep.
pub trait Controller: Send + Sync + CloneController {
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

/// Copies a boxed law: implemented for every [`Controller`] that is `Clone + 'static`
/// (not to be implemented by hand). It makes `Box<dyn Controller>` `Clone`.
pub trait CloneController {
    /// A boxed copy of the law (model, design and workspace).
    fn clone_box(&self) -> Box<dyn Controller>;
}

impl<T: Controller + Clone + 'static> CloneController for T {
    fn clone_box(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

impl Clone for Box<dyn Controller> {
    fn clone(&self) -> Self {
        (**self).clone_box()
    }
}
