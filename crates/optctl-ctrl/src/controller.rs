//! The interface the simulator drives: a torque law with optional adapted parameters,
//! evaluated at a [`ControlInput`] into a [`ControlOutput`].

use crate::error::{CtrlError, check_len};
use crate::reference::RefSample;
use optctl_dyn::algorithms::WorldKinematics;

/// The state a law is evaluated at: the plant's joint positions and velocities, the
/// reference sample and the estimates thetahat of the adapted parameters (empty for a
/// fixed law).
#[derive(Debug, Clone, Copy)]
pub struct ControlInput<'a> {
    /// Joint positions q (length n).
    pub q: &'a [f64],
    /// Joint velocities qd (length n).
    pub qd: &'a [f64],
    /// Reference sample q_r, qd_r, qdd_r (each of length n).
    pub r: &'a RefSample,
    /// Estimates thetahat of the adapted parameters (length p).
    pub thetahat: &'a [f64],
    /// The plant's world kinematics at `(q, qd)`, when the caller has them
    /// ([`optctl_dyn::algorithms::AllTerms::kinematics`]): a law whose model has the same
    /// kinematic tree evaluates its operator on them instead of its own kinematics pass
    /// (equal results to rounding); kinematics of another tree or state are not used.
    pub kinematics: Option<&'a WorldKinematics<'a>>,
}

impl<'a> ControlInput<'a> {
    /// The state `(q, qd)` with the reference sample `r`, no adapted parameters.
    pub fn new(q: &'a [f64], qd: &'a [f64], r: &'a RefSample) -> Self {
        Self {
            q,
            qd,
            r,
            thetahat: &[],
            kinematics: None,
        }
    }

    /// The same state with the estimates `thetahat`.
    pub fn with_thetahat(self, thetahat: &'a [f64]) -> Self {
        Self { thetahat, ..self }
    }

    /// The same state with the plant's world kinematics at it (see
    /// [`ControlInput::kinematics`]).
    pub fn with_kinematics(self, kinematics: Option<&'a WorldKinematics<'a>>) -> Self {
        Self { kinematics, ..self }
    }

    /// The error state of eq (5), `x~ = (qd~, q~) = (qd - qd_r, q - q_r)`, into `x_tilde`
    /// (length 2n).
    #[inline]
    pub fn error_state(&self, x_tilde: &mut [f64]) {
        let n = self.q.len();
        let (qd_tilde, q_tilde) = x_tilde.split_at_mut(n);
        for i in 0..n {
            qd_tilde[i] = self.qd[i] - self.r.qd[i];
            q_tilde[i] = self.q[i] - self.r.q[i];
        }
    }

    /// Checks the lengths of the state and the reference sample against `n` joints (no
    /// allocation on success; thetahat is checked by the laws that use it).
    #[inline]
    pub fn check(&self, n: usize) -> Result<(), CtrlError> {
        check_len("q", self.q, n)?;
        check_len("qd", self.qd, n)?;
        check_len("reference q_r", &self.r.q, n)?;
        check_len("reference qd_r", &self.r.qd, n)?;
        check_len("reference qdd_r", &self.r.qdd, n)
    }
}

/// What one law evaluation writes: the torque and the rate of the estimates.
#[derive(Debug)]
pub struct ControlOutput<'a> {
    /// Torque tau (length n).
    pub tau: &'a mut [f64],
    /// Rate thetahat' of the estimates (length p; empty for a fixed law).
    pub dthetahat: &'a mut [f64],
}

impl<'a> ControlOutput<'a> {
    /// The torque `tau` and the rate `dthetahat`.
    pub fn new(tau: &'a mut [f64], dthetahat: &'a mut [f64]) -> Self {
        Self { tau, dthetahat }
    }

    /// Checks the lengths against `n` joints and `p` parameters.
    #[inline]
    pub fn check(&self, n: usize, p: usize) -> Result<(), CtrlError> {
        check_len("tau", self.tau, n)?;
        check_len("dthetahat", self.dthetahat, p)
    }
}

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
    /// Computes `out.tau` (length n) and `out.dthetahat` (length p) at the state `x`. No
    /// allocation. Fails when a slice has the wrong length or the law cannot be evaluated
    /// (e.g. the model's M(q) is not positive definite in the general law (36)).
    fn control(&mut self, x: &ControlInput<'_>, out: ControlOutput<'_>) -> Result<(), CtrlError>;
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
