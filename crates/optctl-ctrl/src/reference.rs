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
}

/// A reference trajectory for n joints, possibly with internal state.
pub trait Reference: Send {
    /// Number of joints n.
    fn dof(&self) -> usize;
    /// Size of the internal state (0 for explicit trajectories).
    fn state_dim(&self) -> usize {
        0
    }
    /// Initial internal state (length `state_dim()`).
    fn initial_state(&self, _state: &mut [f64]) {}
    /// Derivative of the internal state at time t.
    fn state_derivative(&self, _t: f64, _state: &[f64], _dstate: &mut [f64]) {}
    /// The reference at time t given the internal state. Allocation-free.
    fn sample(&self, t: f64, state: &[f64], out: &mut RefSample);
}
