//! The optimal torque law of Johansson (1990): eq (36) for any invertible T11 and its
//! simplification (37) for T11 = t11 I.
//!
//! With x~ = (qd~, q~), z1 = T11 qd~ + T12 q~ and u* = -R^-1 (S + B'T0) x~ (eqs 23/31):
//! - (36): `tau = M qdd_r - M T11^-1 T12 qd~ + M T11^-1 M^-1 (u* - 1/2 Mdot z1) + C qd + G`,
//!   evaluated as `tau = M (qdd_r + T11^-1 (y - T12 qd~)) + C qd + G` with `M y = u* -
//!   1/2 Mdot z1` solved by Cholesky (no explicit inverse of M; T11^-1 is a constant
//!   computed once).
//! - (37): `tau = (1/t11) (M (t11 qdd_r - T12 qd~) - 1/2 Mdot z1 + u*) + C qd + G`, no solve.
//!
//! The controller's model may differ from the plant's (mismatch studies).

use nalgebra::{Cholesky, DMatrix, DVector};
use optctl_core::Design;
use optctl_dyn::Dynamics;

use crate::controller::Controller;
use crate::error::CtrlError;
use crate::reference::RefSample;

/// Preallocated vectors and matrices of one law evaluation.
#[derive(Debug, Clone)]
pub(crate) struct LawScratch {
    pub m: DMatrix<f64>,
    pub mdot: DMatrix<f64>,
    pub x_tilde: DVector<f64>,
    pub z1: DVector<f64>,
    pub u_star: DVector<f64>,
    pub w: DVector<f64>,
    pub v: DVector<f64>,
    pub bias: Vec<f64>,
}

impl LawScratch {
    pub fn new(n: usize) -> Self {
        Self {
            m: DMatrix::zeros(n, n),
            mdot: DMatrix::zeros(n, n),
            x_tilde: DVector::zeros(2 * n),
            z1: DVector::zeros(n),
            u_star: DVector::zeros(n),
            w: DVector::zeros(n),
            v: DVector::zeros(n),
            bias: vec![0.0; n],
        }
    }

    /// x~ = (qd - qd_r, q - q_r), z1 = T1 x~, u* = -gain x~.
    pub fn errors(
        &mut self,
        q: &[f64],
        qd: &[f64],
        r: &RefSample,
        t1: &DMatrix<f64>,
        gain: &DMatrix<f64>,
    ) {
        let n = q.len();
        for i in 0..n {
            self.x_tilde[i] = qd[i] - r.qd[i];
            self.x_tilde[n + i] = q[i] - r.q[i];
        }
        self.z1.gemv(1.0, t1, &self.x_tilde, 0.0);
        self.u_star.gemv(-1.0, gain, &self.x_tilde, 0.0);
    }
}

/// Checks that the design and the model agree on n.
pub(crate) fn check_dof(design: &Design, dof: usize) -> Result<(), CtrlError> {
    if design.n != dof {
        return Err(CtrlError::Dimension {
            name: "design".into(),
            expected: format!("n = {dof} (the model's joints)"),
            got: format!("n = {}", design.n),
        });
    }
    Ok(())
}

/// The optimal law (36)/(37) on a controller model `D`.
pub struct OptimalLaw<D: Dynamics> {
    model: D,
    t1: DMatrix<f64>,
    t12: DMatrix<f64>,
    gain: DMatrix<f64>,
    /// Some(t11) selects the fast path (37).
    t11: Option<f64>,
    /// T11^-1 for the general law (36).
    t11_inv: DMatrix<f64>,
    s: LawScratch,
    /// Storage handed to the Cholesky factorization (kept to avoid allocation).
    chol: DMatrix<f64>,
}

impl<D: Dynamics> OptimalLaw<D> {
    /// The law for `design` on the controller model `model`.
    pub fn new(design: &Design, model: D) -> Result<Self, CtrlError> {
        let n = model.dof();
        check_dof(design, n)?;
        let t11_inv = design
            .t11
            .clone()
            .try_inverse()
            .ok_or_else(|| CtrlError::Dimension {
                name: "T11".into(),
                expected: "an invertible matrix".into(),
                got: "a singular one".into(),
            })?;
        Ok(Self {
            model,
            t1: design.t1(),
            t12: design.t12.clone(),
            gain: design.gain.clone(),
            t11: design.scalar_t11,
            t11_inv,
            s: LawScratch::new(n),
            chol: DMatrix::zeros(n, n),
        })
    }

    /// Forces the general law (36) even when T11 is scalar (for cross-checks).
    pub fn force_general(mut self) -> Self {
        self.t11 = None;
        self
    }

    /// The controller model.
    pub fn model(&self) -> &D {
        &self.model
    }

    /// tau* of (36) or (37). Returns false when M(q) of the model is not positive
    /// definite (general law only).
    pub fn torque(&mut self, q: &[f64], qd: &[f64], r: &RefSample, tau: &mut [f64]) -> bool {
        let n = q.len();
        let s = &mut self.s;
        s.errors(q, qd, r, &self.t1, &self.gain);
        self.model.mass_matrix(q, &mut s.m);
        self.model.mass_matrix_derivative(q, qd, &mut s.mdot);
        self.model.bias(q, qd, &mut s.bias);
        let qd_tilde = s.x_tilde.rows(0, n);
        match self.t11 {
            Some(t11) => {
                // w = t11 qdd_r - T12 qd~ ; tau = (M w - 1/2 Mdot z1 + u*)/t11 + bias.
                for i in 0..n {
                    s.w[i] = t11 * r.qdd[i];
                }
                s.w.gemv(-1.0, &self.t12, &qd_tilde, 1.0);
                s.v.copy_from(&s.u_star);
                s.v.gemv(-0.5, &s.mdot, &s.z1, 1.0);
                s.v.gemv(1.0, &s.m, &s.w, 1.0);
                for i in 0..n {
                    tau[i] = s.v[i] / t11 + s.bias[i];
                }
            }
            None => {
                // M y = u* - 1/2 Mdot z1.
                s.w.copy_from(&s.u_star);
                s.w.gemv(-0.5, &s.mdot, &s.z1, 1.0);
                self.chol.copy_from(&s.m);
                let storage = std::mem::replace(&mut self.chol, DMatrix::zeros(0, 0));
                let Some(ch) = Cholesky::new(storage) else {
                    self.chol = DMatrix::zeros(n, n);
                    return false;
                };
                ch.solve_mut(&mut s.w);
                self.chol = ch.unpack_dirty();
                // v = y - T12 qd~ ; w = qdd_r + T11^-1 v ; tau = M w + bias.
                s.v.copy_from(&s.w);
                s.v.gemv(-1.0, &self.t12, &qd_tilde, 1.0);
                for i in 0..n {
                    s.w[i] = r.qdd[i];
                }
                s.w.gemv(1.0, &self.t11_inv, &s.v, 1.0);
                s.v.gemv(1.0, &s.m, &s.w, 0.0);
                for i in 0..n {
                    tau[i] = s.v[i] + s.bias[i];
                }
            }
        }
        true
    }
}

impl<D: Dynamics + Send> Controller for OptimalLaw<D> {
    fn dof(&self) -> usize {
        self.model.dof()
    }
    fn control(
        &mut self,
        q: &[f64],
        qd: &[f64],
        r: &RefSample,
        _thetahat: &[f64],
        tau: &mut [f64],
        _dthetahat: &mut [f64],
    ) -> bool {
        self.torque(q, qd, r, tau)
    }
}
