//! Reference trajectories `q_r, qd_r, qdd_r` (assumption A2) behind one interface.
//!
//! A reference may carry its own state (the reference model (4) integrates
//! `(q_r, qd_r)`); explicit trajectories have none. The simulator integrates that state
//! alongside the plant.

/// One sample of the reference: `q_r`, `qd_r`, `qdd_r` (each of length n).
#[derive(Debug, Clone, PartialEq)]
pub struct RefSample {
    /// Reference position q_r.
    pub q: Vec<f64>,
    /// Reference velocity qd_r.
    pub qd: Vec<f64>,
    /// Reference acceleration qdd_r.
    pub qdd: Vec<f64>,
}

impl RefSample {
    /// A zero sample for n joints (preallocate once, reuse every step).
    pub fn zeros(n: usize) -> Self {
        Self {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        }
    }

    /// The error state of eq (5), `x~ = (qd~, q~) = (qd - qd_r, q - q_r)`, into `x_tilde`
    /// of length 2n (`q`, `qd` and the sample at least n long). The slices are cut to n
    /// once, so the loop runs without bounds checks (and unrolls where the length of
    /// `x_tilde` is a constant).
    #[inline(always)]
    pub(crate) fn error_state(&self, q: &[f64], qd: &[f64], x_tilde: &mut [f64]) {
        let n = x_tilde.len() / 2;
        let (q, qd, q_r, qd_r) = (&q[..n], &qd[..n], &self.q[..n], &self.qd[..n]);
        let (qd_tilde, q_tilde) = x_tilde[..2 * n].split_at_mut(n);
        for i in 0..n {
            qd_tilde[i] = qd[i] - qd_r[i];
            q_tilde[i] = q[i] - q_r[i];
        }
    }
}

/// A reference trajectory for n joints, possibly with internal state.
///
/// Evaluations take `&mut self` so that an implementation can keep a preallocated
/// workspace (as the models of optctl-dyn do). A reference is `Send + Sync` and `Clone`
/// (through [`CloneReference`], implemented for every `Reference + Clone`).
pub trait Reference: Send + Sync + CloneReference {
    /// Number of joints n.
    fn dof(&self) -> usize;
    /// Size of the internal state (0 for explicit trajectories).
    fn state_dim(&self) -> usize {
        0
    }
    /// Initial internal state (length `state_dim()`).
    fn initial_state(&self, _state: &mut [f64]) {}
    /// Derivative of the internal state at time t. Allocation-free.
    fn state_derivative(&mut self, _t: f64, _state: &[f64], _dstate: &mut [f64]) {}
    /// The reference at time t given the internal state. Allocation-free.
    fn sample(&mut self, t: f64, state: &[f64], out: &mut RefSample);
}

/// Copies a boxed reference: implemented for every [`Reference`] that is
/// `Clone + 'static` (not to be implemented by hand). It makes `Box<dyn Reference>`
/// `Clone`.
pub trait CloneReference {
    /// A boxed copy of the reference.
    fn clone_box(&self) -> Box<dyn Reference>;
}

impl<T: Reference + Clone + 'static> CloneReference for T {
    fn clone_box(&self) -> Box<dyn Reference> {
        Box::new(self.clone())
    }
}

impl Clone for Box<dyn Reference> {
    fn clone(&self) -> Self {
        (**self).clone_box()
    }
}
