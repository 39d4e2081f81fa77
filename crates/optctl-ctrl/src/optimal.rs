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
use optctl_dyn::{Dynamics, RneaMdotInput};

use crate::controller::{ControlInput, ControlOutput, Controller};
use crate::error::{CtrlError, check_len};
use crate::sparse::{Sparse, sized};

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
    /// Inputs of the operator [`Dynamics::inverse_dynamics_mdot`].
    pub a: Vec<f64>,
    pub z: Vec<f64>,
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
            a: vec![0.0; n],
            z: vec![0.0; n],
        }
    }

    /// x~ = (qd - qd_r, q - q_r), z1 = T1 x~, u* = -gain x~ (the dense products' values,
    /// see [`Sparse`]), the slices cut to n once, with n a constant for the sizes of
    /// [`sized!`].
    pub fn errors(&mut self, x: &ControlInput<'_>, t1: &Sparse, gain: &Sparse) {
        let n = self.z1.len();
        sized!(n => {
            let xt = &mut self.x_tilde.as_mut_slice()[..2 * n];
            x.r.error_state(x.q, x.qd, xt);
            t1.mul(1.0, xt, &mut self.z1.as_mut_slice()[..n]);
            gain.mul(-1.0, xt, &mut self.u_star.as_mut_slice()[..n]);
        })
    }
}

/// `T11^-1` of the design (law (36) and the baselines' linearizations).
pub(crate) fn t11_inverse(design: &Design) -> Result<DMatrix<f64>, CtrlError> {
    design
        .t11
        .clone()
        .try_inverse()
        .ok_or_else(|| CtrlError::Dimension {
            name: "T11".into(),
            expected: "an invertible matrix".into(),
            got: "a singular one".into(),
        })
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
#[derive(Clone, Debug)]
pub struct OptimalLaw<D: Dynamics> {
    model: D,
    /// T1 and the optimal gain (u* = -gain x~) by their nonzeros (general law (36)).
    t1: Sparse,
    gain: Sparse,
    t12: DMatrix<f64>,
    /// T12'.
    t12_tr: DMatrix<f64>,
    /// (R^-1)' when the design has no cross weight S (then gain = R^-1 T1).
    r_inv_tr: Option<DMatrix<f64>>,
    gain_tr: DMatrix<f64>,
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
        let t11_inv = t11_inverse(design)?;
        Ok(Self {
            model,
            t1: Sparse::new(&design.t1()),
            gain: Sparse::new(&design.gain),
            t12: design.t12.clone(),
            t12_tr: design.t12.transpose(),
            r_inv_tr: design.s.is_none().then(|| design.r_inv.transpose()),
            gain_tr: design.gain.transpose(),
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

    /// tau* of (36) or (37) at the state `x` (its thetahat is not used). Fails when a
    /// slice (state, reference sample, `tau`) does not have length n, or (general law
    /// only) when `M(q)` of the model is not positive definite.
    ///
    /// (37) is evaluated as `tau = D(q, qd, a, z) + u* / t11` with the model's operator
    /// `D = M a + C qd + G - 1/2 Mdot z` ([`Dynamics::inverse_dynamics_mdot`]),
    /// `a = qdd_r - T12 qd~ / t11` and `z = z1 / t11`.
    pub fn torque(&mut self, x: &ControlInput<'_>, tau: &mut [f64]) -> Result<(), CtrlError> {
        let n = self.s.z1.len();
        x.check(n)?;
        check_len("tau", tau, n)?;
        let s = &mut self.s;
        let Some(t11) = self.t11 else {
            return self.general(x, tau);
        };
        // With T11 = t11 I, z1 = t11 qd~ + T12 q~, and without S, u* = -R^-1 z1 (eq 23).
        let (r, inv) = (x.r, 1.0 / t11);
        x.error_state(s.x_tilde.as_mut_slice());
        let (qdt, qt) = s.x_tilde.as_slice().split_at(n);
        for i in 0..n {
            let row = self.t12_tr.column(i);
            let (mut w, mut p) = (0.0, 0.0);
            for ((t, a), b) in row.as_slice().iter().zip(qdt).zip(qt) {
                w += t * a;
                p += t * b;
            }
            let z1 = t11 * qdt[i] + p;
            s.z1[i] = z1;
            s.a[i] = r.qdd[i] - w * inv;
            s.z[i] = z1 * inv;
        }
        for i in 0..n {
            let mut u = 0.0;
            match &self.r_inv_tr {
                Some(ri) => {
                    for (g, z) in ri.column(i).as_slice().iter().zip(s.z1.as_slice()) {
                        u -= g * z;
                    }
                }
                None => {
                    for (g, x) in self
                        .gain_tr
                        .column(i)
                        .as_slice()
                        .iter()
                        .zip(s.x_tilde.as_slice())
                    {
                        u -= g * x;
                    }
                }
            }
            s.u_star[i] = u;
        }
        let op = RneaMdotInput {
            q: x.q,
            qd: x.qd,
            a: &s.a,
            z: &s.z,
        };
        self.model.inverse_dynamics_mdot(&op, tau);
        for i in 0..n {
            tau[i] += s.u_star[i] * inv;
        }
        Ok(())
    }

    /// The general law (36): `tau = M (qdd_r + T11^-1 (y - T12 qd~)) + C qd + G` with
    /// `M y = u* - 1/2 Mdot z1` solved by Cholesky.
    fn general(&mut self, x: &ControlInput<'_>, tau: &mut [f64]) -> Result<(), CtrlError> {
        let (q, qd, r) = (x.q, x.qd, x.r);
        let n = q.len();
        let s = &mut self.s;
        s.errors(x, &self.t1, &self.gain);
        self.model.mass_matrix(q, &mut s.m);
        self.model.mass_matrix_derivative(q, qd, &mut s.mdot);
        self.model.bias(q, qd, &mut s.bias);
        let qd_tilde = s.x_tilde.rows(0, n);
        // M y = u* - 1/2 Mdot z1.
        s.w.copy_from(&s.u_star);
        s.w.gemv(-0.5, &s.mdot, &s.z1, 1.0);
        self.chol.copy_from(&s.m);
        let storage = std::mem::replace(&mut self.chol, DMatrix::zeros(0, 0));
        let Some(ch) = Cholesky::new(storage) else {
            self.chol = DMatrix::zeros(n, n);
            return Err(CtrlError::MassMatrixNotPositiveDefinite);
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
        Ok(())
    }
}

impl<D: Dynamics + Clone + Send + Sync + 'static> Controller for OptimalLaw<D> {
    fn dof(&self) -> usize {
        self.model.dof()
    }
    fn control(&mut self, x: &ControlInput<'_>, out: ControlOutput<'_>) -> Result<(), CtrlError> {
        self.torque(x, out.tau)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::RefSample;

    /// The written-out products are bit for bit those of `gemv`.
    #[test]
    fn errors_match_gemv_bitwise() {
        use optctl_core::rng::{Rng64, SplitMix64};
        let mut rng = SplitMix64::new(0x1234_5678_9abc_def1);
        let mut rnd = move || rng.uniform(-10.0, 10.0);
        for n in [1, 2, 3, 7, 12] {
            let t1 = DMatrix::from_fn(n, 2 * n, |_, _| rnd());
            let gain = DMatrix::from_fn(n, 2 * n, |_, _| rnd());
            let mut s = LawScratch::new(n);
            for _ in 0..20 {
                let q: Vec<f64> = (0..n).map(|_| rnd()).collect();
                let qd: Vec<f64> = (0..n).map(|_| rnd()).collect();
                let r = RefSample {
                    q: (0..n).map(|_| rnd()).collect(),
                    qd: (0..n).map(|_| rnd()).collect(),
                    qdd: vec![0.0; n],
                };
                let x = ControlInput::new(&q, &qd, &r);
                s.errors(&x, &Sparse::new(&t1), &Sparse::new(&gain));
                let mut z1 = DVector::zeros(n);
                let mut u = DVector::zeros(n);
                z1.gemv(1.0, &t1, &s.x_tilde, 0.0);
                u.gemv(-1.0, &gain, &s.x_tilde, 0.0);
                for i in 0..n {
                    assert_eq!(s.z1[i].to_bits(), z1[i].to_bits());
                    assert_eq!(s.u_star[i].to_bits(), u[i].to_bits());
                }
            }
        }
    }
}
