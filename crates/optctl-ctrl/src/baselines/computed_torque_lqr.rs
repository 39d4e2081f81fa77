//! Computed torque with an LQR outer loop.
//!
//! Computed torque (exact linearization; refs \[8\], \[19\], \[23\] of Johansson 1990)
//! `tau = M(q) v + C(q, qd) qd + G(q)` turns eq (1) into `qdd = v`, so with the command
//! `v = qdd_r + w` the error `x~ = (qd~, q~)` obeys the double integrator
//!
//! ```text
//! x~' = A x~ + B w,   A = [[0, 0], [I, 0]],   B = [I; 0].
//! ```
//!
//! The LQR for the cost `integral of 1/2 (x~'Q x~ + w'R w + 2 w'S x~)` is
//! `w = -K_lqr x~` with `K_lqr = R^-1 (S + B'P)` and P the stabilizing solution of
//!
//! ```text
//! (A - B R^-1 S)'P + P (A - B R^-1 S) - P B R^-1 B' P + Q - S'R^-1 S = 0.
//! ```
//!
//! G = B R^-1 B' is singular (only the velocity block is nonzero); the Riccati solver of
//! optctl-core handles it through the sign function of the Hamiltonian.

use nalgebra::{DMatrix, DVector};
use optctl_core::{Design, solve_care};
use optctl_dyn::Dynamics;

use crate::baselines::{check_matrix, check_positive, spd_inverse};
use crate::controller::{ControlInput, ControlOutput, Controller};
use crate::error::{CtrlError, check_len};

/// Computed torque + LQR on a controller model `D`.
#[derive(Clone, Debug)]
pub struct ComputedTorqueLqr<D: Dynamics> {
    model: D,
    /// K_lqr, n x 2n, acting on x~ = (qd~, q~).
    gain: DMatrix<f64>,
    p: DMatrix<f64>,
    relative_residual: f64,
    x_tilde: DVector<f64>,
    w: DVector<f64>,
    v: Vec<f64>,
}

impl<D: Dynamics> ComputedTorqueLqr<D> {
    /// The law for weights `Q` (2n x 2n, on x~ = (qd~, q~)), `R` (n x n, on the commanded
    /// acceleration error w = qdd - qdd_r) and optional cross weight `S` (n x 2n).
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries, R not symmetric positive definite, or no
    /// stabilizing solution of the Riccati equation (Q - S'R^-1 S must be positive
    /// semidefinite with the pair detectable; Q > 0 always suffices when S = 0).
    pub fn new(
        model: D,
        q: &DMatrix<f64>,
        r: &DMatrix<f64>,
        s: Option<&DMatrix<f64>>,
    ) -> Result<Self, CtrlError> {
        let n = model.dof();
        check_matrix("Q", q, 2 * n, 2 * n)?;
        check_matrix("R", r, n, n)?;
        check_positive("R", r, true)?;
        let zero = DMatrix::zeros(n, 2 * n);
        let s = match s {
            Some(s) => {
                check_matrix("S", s, n, 2 * n)?;
                s.clone()
            }
            None => zero,
        };
        let r_inv = spd_inverse("R", r, "a symmetric positive definite matrix")?;
        let mut b = DMatrix::zeros(2 * n, n);
        b.view_mut((0, 0), (n, n)).fill_with_identity();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.view_mut((n, 0), (n, n)).fill_with_identity();
        let rs = &r_inv * &s;
        let a_s = &a - &b * &rs;
        let q_s = q - s.transpose() * &rs;
        let g = &b * &r_inv * b.transpose();
        let sol = solve_care(&a_s, &g, &q_s).map_err(|e| CtrlError::Dimension {
            name: "LQR weights Q, R, S".into(),
            expected: "a stabilizing solution of the double-integrator Riccati equation".into(),
            got: e.to_string(),
        })?;
        let gain = &r_inv * (&s + b.transpose() * &sol.x);
        Ok(Self {
            model,
            gain,
            p: sol.x,
            relative_residual: sol.relative_residual,
            x_tilde: DVector::zeros(2 * n),
            w: DVector::zeros(n),
            v: vec![0.0; n],
        })
    }

    /// The law with the weights of a paper design (its Q, R and S of eqs 16, 29), now
    /// placed on the double integrator: the same numbers, but R weights the acceleration
    /// command instead of the control variable u of eq (11).
    pub fn from_design(design: &Design, model: D) -> Result<Self, CtrlError> {
        crate::optimal::check_dof(design, model.dof())?;
        Self::new(model, &design.q, &design.r, design.s.as_ref())
    }

    /// K_lqr = R^-1 (S + B'P), n x 2n: the command is `v = qdd_r - K_lqr x~`.
    pub fn gain(&self) -> &DMatrix<f64> {
        &self.gain
    }

    /// The stabilizing Riccati solution P (2n x 2n).
    pub fn riccati_solution(&self) -> &DMatrix<f64> {
        &self.p
    }

    /// Relative residual of the Riccati equation reported by the solver.
    pub fn relative_residual(&self) -> f64 {
        self.relative_residual
    }

    /// The controller model.
    pub fn model(&self) -> &D {
        &self.model
    }

    /// `tau = M(q) (qdd_r - K_lqr x~) + C(q, qd) qd + G(q)` at the state `x` (its
    /// thetahat is not used). Fails when a slice does not have length n.
    pub fn torque(&mut self, x: &ControlInput<'_>, tau: &mut [f64]) -> Result<(), CtrlError> {
        let n = self.v.len();
        x.check(n)?;
        check_len("tau", tau, n)?;
        x.error_state(self.x_tilde.as_mut_slice());
        self.w.gemv(-1.0, &self.gain, &self.x_tilde, 0.0);
        for i in 0..n {
            self.v[i] = x.r.qdd[i] + self.w[i];
        }
        self.model.inverse_dynamics(x.q, x.qd, &self.v, tau);
        Ok(())
    }
}

impl<D: Dynamics + Clone + Send + Sync + 'static> Controller for ComputedTorqueLqr<D> {
    fn dof(&self) -> usize {
        self.model.dof()
    }
    fn control(&mut self, x: &ControlInput<'_>, out: ControlOutput<'_>) -> Result<(), CtrlError> {
        self.torque(x, out.tau)
    }
}
