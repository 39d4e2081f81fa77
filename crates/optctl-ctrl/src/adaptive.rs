//! The self-optimizing adaptive law of Johansson (1990), Theorem 3, eqs (47)-(49):
//!
//! - (47): `psi theta + psi0 = M (t11 qdd_r - T12 qd~) - 1/2 Mdot z1 + t11 (C qd + G)`,
//!   with psi the columns of the paper regressor Y for the unknown parameters and psi0 the
//!   known columns times their known values;
//! - (48): `tau = (psi thetahat + psi0 + u*) / t11`;
//! - (49): `thetahat' = -K_theta^-1 psi' B'T0 x~ = -K_theta^-1 psi' z1`.
//!
//! Needs T11 = t11 I (DESIGN.md point 6).

use nalgebra::DMatrix;
use optctl_core::Design;
use optctl_dyn::algorithms::RneaMdotShared;
use optctl_dyn::{LinearInParameters, RneaMdotInput};

use crate::controller::{ControlInput, ControlOutput, Controller};
use crate::error::{CtrlError, check_len};
use crate::optimal::{LawScratch, check_dof};
use crate::params::{extended_param_name, select_model_parameters};
use crate::reference::RefSample;
use crate::sparse::Sparse;

/// The adaptive law (48)-(49) on a controller model `D`.
///
/// Each step sets the controller model's unknown parameters to `thetahat`
/// ([`LinearInParameters::set_param_values`]), so [`AdaptiveLaw::model`] reports the
/// estimates of the last step.
#[derive(Clone, Debug)]
pub struct AdaptiveLaw<D: LinearInParameters> {
    model: D,
    t11: f64,
    /// T1, T12, the optimal gain and K_theta^-1 by their nonzeros (see [`Sparse`]).
    t1: Sparse,
    t12: Sparse,
    gain: Sparse,
    unknown: Vec<usize>,
    ktheta_inv: Sparse,
    ktheta: DMatrix<f64>,
    s: LawScratch,
    /// `t11^2 (Y' z)` for the unknown columns: `psi' z1` of (49).
    g: Vec<f64>,
    /// Torque and adjoint product of the model's operator
    /// ([`LinearInParameters::inverse_dynamics_mdot_adjoint`]).
    tau_model: Vec<f64>,
    grad: Vec<f64>,
}

impl<D: LinearInParameters> AdaptiveLaw<D> {
    /// The law for `design` (T11 must be t11 I), unknown parameters `unknown` (names of
    /// parameters or bodies, or rotor armatures `<joint>.armature`, see
    /// [`select_model_parameters`]) and adaptation gain `K_theta` (p x p, symmetric
    /// positive definite). An armature estimate overrides the controller model's armature
    /// `a_c` (its column of Y is `e_c a_c`, see [`optctl_dyn::armature`]).
    pub fn new(
        design: &Design,
        model: D,
        unknown: &[impl AsRef<str>],
        ktheta: DMatrix<f64>,
    ) -> Result<Self, CtrlError> {
        let n = model.dof();
        check_dof(design, n)?;
        let t11 = design.scalar_t11.ok_or(CtrlError::NonScalarT11)?;
        let idx = select_model_parameters(unknown, &model)?;
        let p = idx.len();
        if ktheta.shape() != (p, p) {
            return Err(CtrlError::Dimension {
                name: "K_theta".into(),
                expected: format!("{p} x {p} (one row per unknown parameter)"),
                got: format!("{} x {}", ktheta.nrows(), ktheta.ncols()),
            });
        }
        if let Some(index) = ktheta.iter().position(|x| !x.is_finite()) {
            return Err(CtrlError::NonFinite {
                name: "K_theta".into(),
                index,
            });
        }
        let asym = (&ktheta - ktheta.transpose()).amax();
        if asym > 1e-12 * ktheta.amax().max(1.0) {
            return Err(CtrlError::KthetaNotSpd {
                reason: format!("asymmetry {asym:e}"),
            });
        }
        let eig_min = ktheta.clone().symmetric_eigen().eigenvalues.min();
        if !(eig_min > 0.0) {
            return Err(CtrlError::KthetaNotSpd {
                reason: format!("smallest eigenvalue {eig_min:e}"),
            });
        }
        let ktheta_inv = ktheta
            .clone()
            .try_inverse()
            .ok_or_else(|| CtrlError::KthetaNotSpd {
                reason: "singular".into(),
            })?;
        Ok(Self {
            t11,
            t1: Sparse::new(&design.t1()),
            t12: Sparse::new(&design.t12),
            gain: Sparse::new(&design.gain),
            unknown: idx,
            ktheta_inv: Sparse::new(&ktheta_inv),
            ktheta,
            s: LawScratch::new(n),
            g: vec![0.0; p],
            tau_model: vec![0.0; n],
            grad: vec![0.0; p],
            model,
        })
    }

    /// Indices of the unknown parameters in the model's parameter vector (extended by the
    /// armature: `num_params() + c` is the armature of coordinate `c`).
    pub fn unknown_indices(&self) -> &[usize] {
        &self.unknown
    }

    /// Names of the unknown parameters, in thetahat order.
    pub fn unknown_names(&self) -> Vec<String> {
        let (names, armature) = (self.model.param_names(), self.model.armature_param_names());
        self.unknown
            .iter()
            .map(|&i| extended_param_name(i, names, armature).to_owned())
            .collect()
    }

    /// K_theta.
    pub fn ktheta(&self) -> &DMatrix<f64> {
        &self.ktheta
    }

    /// The controller model.
    pub fn model(&self) -> &D {
        &self.model
    }

    /// The operator's inputs `a / t11` and `z / t11` with `a = t11 qdd_r - T12 qd~` and
    /// `z = z1` (after [`LawScratch::errors`]).
    fn inputs(&mut self, r: &RefSample) {
        let s = &mut self.s;
        let inv = 1.0 / self.t11;
        let qd_tilde = &s.x_tilde.as_slice()[..s.a.len()];
        for i in 0..s.a.len() {
            let a = self.t12.row_sub(i, self.t11 * r.qdd[i], qd_tilde);
            s.a[i] = a * inv;
            s.z[i] = s.z1[i] * inv;
        }
    }

    /// tau of (48) and thetahat' of (49), without forming psi: with `a`, `z` scaled by
    /// `1/t11`, `psi thetahat + psi0 = t11 D(q, qd, a / t11, z / t11)` for the model's
    /// operator `D = M a + C qd + G - 1/2 Mdot z` with the unknown parameters set to
    /// thetahat, and `psi' z1 = t11^2 Y[:, unknown]' (z1 / t11)` its adjoint product
    /// ([`LinearInParameters::inverse_dynamics_mdot_adjoint`]).
    ///
    /// Fails when a slice has the wrong length (state, reference sample and `tau`: n;
    /// `thetahat` and `dthetahat`: p), checked once per call.
    pub fn step(&mut self, x: &ControlInput<'_>, out: ControlOutput<'_>) -> Result<(), CtrlError> {
        let (n, p) = (self.s.a.len(), self.unknown.len());
        x.check(n)?;
        check_len("thetahat", x.thetahat, p)?;
        out.check(n, p)?;
        let thetahat = x.thetahat;
        let ControlOutput { tau, dthetahat } = out;
        self.s.errors(x, &self.t1, &self.gain);
        self.inputs(x.r);
        let (t11, inv) = (self.t11, 1.0 / self.t11);
        self.model.set_param_values(&self.unknown, thetahat)?;
        let op = RneaMdotInput {
            q: x.q,
            qd: x.qd,
            a: &self.s.a,
            z: &self.s.z,
        };
        let (cols, tau_model, grad) = (&self.unknown, &mut self.tau_model, &mut self.grad);
        match x.kinematics {
            Some(kinematics) => {
                let x = RneaMdotShared { x: op, kinematics };
                self.model
                    .inverse_dynamics_mdot_adjoint_shared(&x, cols, tau_model, grad)?
            }
            None => self
                .model
                .inverse_dynamics_mdot_adjoint(&op, cols, tau_model, grad)?,
        }
        for (i, t) in tau.iter_mut().enumerate() {
            *t = self.tau_model[i] + self.s.u_star[i] * inv;
        }
        let t2 = t11 * t11;
        for (g, d) in self.g.iter_mut().zip(&self.grad) {
            *g = t2 * d;
        }
        // thetahat' = -K_theta^-1 g.
        for (k, d) in dthetahat.iter_mut().enumerate() {
            *d = self.ktheta_inv.row_sub(k, 0.0, &self.g);
        }
        Ok(())
    }
}

impl<D: LinearInParameters + Clone + Send + Sync + 'static> Controller for AdaptiveLaw<D> {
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
