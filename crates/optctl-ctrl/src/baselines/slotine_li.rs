//! The adaptive law of Slotine & Li, "On the adaptive control of robot manipulators",
//! Int. J. Robotics Research 6(3), 1987 (ref \[27\] of Johansson 1990).
//!
//! With `q~ = q - q_r`, `qd~ = qd - qd_r`, a surface gain Lambda and
//!
//! ```text
//! s = qd~ + Lambda q~,   qd_s = qd_r - Lambda q~,   qdd_s = qdd_r - Lambda qd~,
//! ```
//!
//! the law is
//!
//! ```text
//! tau       = Y(q, qd, qd_s, qdd_s) thetahat - K_D s,        M qdd_s + C qd_s + G = Y theta,
//! thetahat' = -Gamma^-1 Y_u' s,
//! ```
//!
//! where Y is the Slotine-Li regressor, `Y_u` its columns for the unknown parameters, and
//! the known parameters enter through `psi0 = Y_k theta_k` (as in the paper's eq 47). With
//! `Mdot - 2C` skew-symmetric (or `C = 1/2 Mdot`), `V = 1/2 s'M s + 1/2 theta~'Gamma theta~`
//! has `dV/dt = -s'K_D s`.
//!
//! Relation to the paper: with `Lambda = T11^-1 T12` the surface is the paper's
//! `z1 = T11 s`; for T11 = t11 I, `K_D = R^-1` and `Gamma = K_theta / t11^2` the law equals
//! the adaptive law (48)-(49) term by term except that Slotine-Li has `-C s` where (48) has
//! `-1/2 Mdot s`; for a model with `C = 1/2 Mdot` (the paper's printed example) the two
//! laws coincide.

use nalgebra::{DMatrix, DVector};
use optctl_core::Design;
use optctl_dyn::LinearInParameters;

use crate::baselines::{check_matrix, check_positive, inverses, spd_inverse};
use crate::controller::{ControlInput, ControlOutput, Controller};
use crate::error::{CtrlError, check_len};
use crate::params::select_model_parameters;

/// The Slotine-Li adaptive law on a controller model `D`.
#[derive(Clone, Debug)]
pub struct SlotineLi<D: LinearInParameters> {
    model: D,
    lambda: DMatrix<f64>,
    kd: DMatrix<f64>,
    gamma: DMatrix<f64>,
    gamma_inv: DMatrix<f64>,
    unknown: Vec<usize>,
    /// Known parameter values of the controller model, zero at unknown indices.
    theta_known: DVector<f64>,
    /// x~ = (qd~, q~).
    x_tilde: DVector<f64>,
    s: DVector<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tmp: DVector<f64>,
    y: DMatrix<f64>,
    psi: DMatrix<f64>,
    psi0: DVector<f64>,
    g: DVector<f64>,
}

impl<D: LinearInParameters> SlotineLi<D> {
    /// The law with surface gain `Lambda` (n x n, `-Lambda` Hurwitz for convergence on the
    /// surface), damping `K_D` (n x n, positive definite symmetric part), unknown
    /// parameters `unknown` (names or body names, or armatures `<joint>.armature`, see
    /// [`select_model_parameters`]; may be empty) and adaptation gain `Gamma` (p x p,
    /// symmetric positive definite). When an armature is unknown or the model has one,
    /// the regressor carries the armature columns ([`optctl_dyn::armature`]), so the
    /// model's known armature enters `psi0`.
    pub fn new(
        model: D,
        lambda: DMatrix<f64>,
        kd: DMatrix<f64>,
        unknown: &[impl AsRef<str>],
        gamma: DMatrix<f64>,
    ) -> Result<Self, CtrlError> {
        let n = model.dof();
        check_matrix("Lambda", &lambda, n, n)?;
        check_matrix("K_D", &kd, n, n)?;
        check_positive("K_D", &kd, false)?;
        let idx = select_model_parameters(unknown, &model)?;
        let p = idx.len();
        check_matrix("Gamma", &gamma, p, p)?;
        let gamma_inv = if p == 0 {
            DMatrix::zeros(0, 0)
        } else {
            check_positive("Gamma", &gamma, true)?;
            spd_inverse("Gamma", &gamma, "a symmetric positive definite matrix")?
        };
        let np = model.num_params();
        let armature = model.armature_params();
        let with_armature = armature.iter().any(|&a| a != 0.0) || idx.iter().any(|&i| i >= np);
        let width = if with_armature {
            np + armature.len()
        } else {
            np
        };
        let mut theta_known = DVector::from_iterator(
            width,
            model.params().iter().chain(armature).take(width).copied(),
        );
        for &i in &idx {
            theta_known[i] = 0.0;
        }
        Ok(Self {
            lambda,
            kd,
            gamma,
            gamma_inv,
            unknown: idx,
            theta_known,
            x_tilde: DVector::zeros(2 * n),
            s: DVector::zeros(n),
            v: vec![0.0; n],
            a: vec![0.0; n],
            tmp: DVector::zeros(n),
            y: DMatrix::zeros(n, width),
            psi: DMatrix::zeros(n, p),
            psi0: DVector::zeros(n),
            g: DVector::zeros(p),
            model,
        })
    }

    /// The law tuned like the paper's design: the same sliding surface,
    /// `Lambda = T11^-1 T12` (so `z1 = T11 s`), and the damping that gives the same
    /// linearization about rest at `q0` as the law (36):
    /// `K_D = M0 T11^-1 M0^-1 G_v` with `M0 = M(q0)` of `model` and `G_v` the velocity
    /// block of the optimal gain (`R^-1 T11` when S = 0), i.e. `K_D = R^-1` for
    /// T11 = t11 I and S = 0, independent of `q0`. Use [`gamma_matching`] for Gamma.
    pub fn matched(
        design: &Design,
        mut model: D,
        q0: &[f64],
        unknown: &[String],
        gamma: DMatrix<f64>,
    ) -> Result<Self, CtrlError> {
        let n = model.dof();
        crate::optimal::check_dof(design, n)?;
        crate::error::check_vec("q0", q0, n)?;
        let mut m0 = DMatrix::zeros(n, n);
        model.mass_matrix(q0, &mut m0);
        let (t11_inv, m0_inv) = inverses(design, &m0)?;
        let lambda = &t11_inv * &design.t12;
        let gv = design.gain.columns(0, n).into_owned();
        let kd = if design.scalar_t11.is_some() {
            // M0 (t11^-1 I) M0^-1 = t11^-1 I exactly; avoid the rounding of M0 M0^-1.
            &t11_inv * gv
        } else {
            &m0 * &t11_inv * &m0_inv * gv
        };
        Self::new(model, lambda, kd, unknown, gamma)
    }

    /// Indices of the unknown parameters in the model's parameter vector.
    pub fn unknown_indices(&self) -> &[usize] {
        &self.unknown
    }

    /// Lambda.
    pub fn lambda(&self) -> &DMatrix<f64> {
        &self.lambda
    }

    /// K_D.
    pub fn kd(&self) -> &DMatrix<f64> {
        &self.kd
    }

    /// Gamma.
    pub fn gamma(&self) -> &DMatrix<f64> {
        &self.gamma
    }

    /// The controller model.
    pub fn model(&self) -> &D {
        &self.model
    }

    /// The sliding variable s of the last call.
    pub fn sliding_variable(&self) -> &DVector<f64> {
        &self.s
    }

    /// tau and thetahat' at the state `x`. Fails when a slice has the wrong length
    /// (state, reference sample and `tau`: n; `thetahat` and `dthetahat`: p).
    pub fn step(&mut self, x: &ControlInput<'_>, out: ControlOutput<'_>) -> Result<(), CtrlError> {
        let (n, p) = (self.s.len(), self.unknown.len());
        x.check(n)?;
        check_len("thetahat", x.thetahat, p)?;
        out.check(n, p)?;
        let (q, qd, r, thetahat) = (x.q, x.qd, x.r, x.thetahat);
        let ControlOutput { tau, dthetahat } = out;
        x.error_state(self.x_tilde.as_mut_slice());
        let (qd_tilde, q_tilde) = (self.x_tilde.rows(0, n), self.x_tilde.rows(n, n));
        // s = qd~ + Lambda q~ ; qd_s = qd - s ; qdd_s = qdd_r - Lambda qd~.
        self.tmp.gemv(1.0, &self.lambda, &q_tilde, 0.0);
        for i in 0..n {
            self.s[i] = qd_tilde[i] + self.tmp[i];
            self.v[i] = r.qd[i] - self.tmp[i];
        }
        self.tmp.gemv(1.0, &self.lambda, &qd_tilde, 0.0);
        for i in 0..n {
            self.a[i] = r.qdd[i] - self.tmp[i];
        }
        self.model
            .regressor_slotine_li(q, qd, &self.v, &self.a, &mut self.y);
        self.psi0.gemv(1.0, &self.y, &self.theta_known, 0.0);
        for (k, &j) in self.unknown.iter().enumerate() {
            self.psi.set_column(k, &self.y.column(j));
        }
        self.tmp.gemv(1.0, &self.kd, &self.s, 0.0);
        for (i, t) in tau.iter_mut().enumerate().take(n) {
            let mut acc = self.psi0[i] - self.tmp[i];
            for (k, th) in thetahat.iter().enumerate() {
                acc += self.psi[(i, k)] * th;
            }
            *t = acc;
        }
        // thetahat' = -Gamma^-1 psi' s.
        self.g.gemv_tr(1.0, &self.psi, &self.s, 0.0);
        for (k, d) in dthetahat.iter_mut().enumerate() {
            let mut acc = 0.0;
            for l in 0..self.g.len() {
                acc -= self.gamma_inv[(k, l)] * self.g[l];
            }
            *d = acc;
        }
        Ok(())
    }
}

/// The Slotine-Li adaptation gain that makes the update equal to the paper's (49) for a
/// design with T11 = t11 I: with `psi = t11 Y_u` (eq 47 vs the Slotine-Li regressor when
/// `C = 1/2 Mdot`) and `z1 = t11 s`, `-K_theta^-1 psi' z1 = -(K_theta / t11^2)^-1 Y_u' s`,
/// so `Gamma = K_theta / t11^2`.
///
/// # Errors
/// [`CtrlError::NonScalarT11`] when T11 is not t11 I (the paper's adaptive law does not
/// exist then).
pub fn gamma_matching(design: &Design, ktheta: &DMatrix<f64>) -> Result<DMatrix<f64>, CtrlError> {
    let t11 = design.scalar_t11.ok_or(CtrlError::NonScalarT11)?;
    Ok(ktheta / (t11 * t11))
}

impl<D: LinearInParameters + Clone + Send + Sync + 'static> Controller for SlotineLi<D> {
    fn dof(&self) -> usize {
        self.model.dof()
    }
    fn num_adapted(&self) -> usize {
        self.unknown.len()
    }
    fn control(&mut self, x: &ControlInput<'_>, out: ControlOutput<'_>) -> Result<(), CtrlError> {
        self.step(x, out)
    }
}
