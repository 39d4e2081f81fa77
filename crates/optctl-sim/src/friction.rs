//! Joint friction from the URDF `<dynamics damping friction>`: viscous plus smoothed
//! Coulomb friction, added to a model's dynamics
//!
//! `M(q) qdd + C(q, qd) qd + G(q) + tau_f(qd) = tau`,
//!
//! per URDF joint `j` with rate `w_j` (`w_j = m_j qd_c` for a joint following coordinate
//! `c` with multiplier `m_j`; `w_j = qd_j` otherwise):
//!
//! `tau_f,j = d_j w_j + f_j tanh(w_j / v_c)`,
//!
//! `d_j` the damping (N m s/rad or N s/m), `f_j` the friction (N m or N), `v_c` the
//! Coulomb velocity (rad/s or m/s). `tanh` is a smooth sign: within 1 % of `f_j sign(w_j)`
//! once `|w_j| > 2.65 v_c`, and it makes the friction dissipative, `w_j tau_f,j >= 0`. A
//! coordinate receives the sum of its joints' torques mapped by `P'`,
//! `tau_f,c = sum_j m_j tau_f,j` (so the friction power `qd' tau_f` is that of the joints).
//! A small `v_c` makes the friction torque change steeply near rest (a stiff loop).
//!
//! As a plant, [`WithFriction`] integrates the friction; as the controller's model it
//! compensates it: the laws' model terms (the operator of (37)/(48), the inverse
//! dynamics and the bias of the baselines) include `tau_f(qd)` at the measured `qd`. The
//! regressors stay those of the rigid-body terms: friction is not among the adapted
//! parameters.

use nalgebra::DMatrix;
use optctl_dyn::algorithms::{AllTerms, AllTermsInput, RneaMdotInput, RneaMdotShared};
use optctl_dyn::{DynError, Dynamics, LinearInParameters, Model};

/// The default Coulomb velocity `v_c` \[rad/s or m/s\] of the smoothed sign.
pub const DEFAULT_COULOMB_VELOCITY: f64 = 0.01;

/// One URDF joint's friction mapped to its coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
struct JointTerm {
    coordinate: usize,
    multiplier: f64,
    damping: f64,
    coulomb: f64,
}

/// The friction torque `tau_f(qd)` of a model's URDF joints (see [`crate::friction`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Friction {
    terms: Vec<JointTerm>,
    coulomb_velocity: f64,
}

impl Friction {
    /// The friction of `model`'s joints (mimic joints included, mapped to their
    /// coordinates) with the Coulomb velocity `coulomb_velocity > 0`. Joints without
    /// damping and friction contribute nothing.
    pub fn from_model(model: &Model, coulomb_velocity: f64) -> Self {
        let terms = (0..model.nbodies())
            .filter_map(|i| {
                let f = model.joint_friction(i);
                let (coordinate, multiplier, _) = model.joint_coordinate(i);
                (f.damping != 0.0 || f.friction != 0.0).then_some(JointTerm {
                    coordinate,
                    multiplier,
                    damping: f.damping,
                    coulomb: f.friction,
                })
            })
            .collect();
        Friction {
            terms,
            coulomb_velocity,
        }
    }

    /// Whether no joint has damping or friction.
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// The Coulomb velocity `v_c`.
    pub fn coulomb_velocity(&self) -> f64 {
        self.coulomb_velocity
    }

    /// `out += tau_f(qd)` (coordinates), without allocating.
    #[inline]
    pub fn add_torque(&self, qd: &[f64], out: &mut [f64]) {
        self.accumulate(qd, 1.0, out);
    }

    /// `out += sign tau_f(qd)`.
    #[inline]
    fn accumulate(&self, qd: &[f64], sign: f64, out: &mut [f64]) {
        for t in &self.terms {
            let w = t.multiplier * qd[t.coordinate];
            let tj = t.damping * w + t.coulomb * (w / self.coulomb_velocity).tanh();
            out[t.coordinate] += sign * t.multiplier * tj;
        }
    }

    /// The friction power `qd' tau_f(qd) >= 0` (the rate at which friction removes energy).
    pub fn power(&self, qd: &[f64]) -> f64 {
        self.terms
            .iter()
            .map(|t| {
                let w = t.multiplier * qd[t.coordinate];
                w * (t.damping * w + t.coulomb * (w / self.coulomb_velocity).tanh())
            })
            .sum()
    }
}

/// A model with joint friction (see [`crate::friction`]): every [`Dynamics`] term that
/// holds `C qd + G` holds `tau_f(qd)` too; `M`, `C`, `G`, `Mdot` and the regressors are
/// the inner model's. No method allocates.
#[derive(Debug, Clone)]
pub struct WithFriction<D> {
    inner: D,
    friction: Friction,
    /// `tau - tau_f` of the forward dynamics.
    work: Vec<f64>,
}

impl<D: Dynamics> WithFriction<D> {
    /// `inner` with the friction `friction` (of the same model).
    pub fn new(inner: D, friction: Friction) -> Self {
        let work = vec![0.0; inner.dof()];
        WithFriction {
            inner,
            friction,
            work,
        }
    }

    /// The friction model.
    pub fn friction(&self) -> &Friction {
        &self.friction
    }

    /// The model without friction.
    pub fn inner(&self) -> &D {
        &self.inner
    }

    /// `work = tau - tau_f(qd)`.
    fn net_torque(&mut self, qd: &[f64], tau: &[f64]) {
        self.work.copy_from_slice(tau);
        self.friction.accumulate(qd, -1.0, &mut self.work);
    }
}

impl<D: Dynamics> Dynamics for WithFriction<D> {
    fn dof(&self) -> usize {
        self.inner.dof()
    }
    fn joint_names(&self) -> &[String] {
        self.inner.joint_names()
    }
    fn mass_matrix(&mut self, q: &[f64], m: &mut DMatrix<f64>) {
        self.inner.mass_matrix(q, m)
    }
    fn coriolis_matrix(&mut self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>) {
        self.inner.coriolis_matrix(q, qd, c)
    }
    fn gravity(&mut self, q: &[f64], g: &mut [f64]) {
        self.inner.gravity(q, g)
    }
    fn mass_matrix_derivative(&mut self, q: &[f64], qd: &[f64], mdot: &mut DMatrix<f64>) {
        self.inner.mass_matrix_derivative(q, qd, mdot)
    }
    /// `C qd + G + tau_f(qd)`.
    fn bias(&mut self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        self.inner.bias(q, qd, out);
        self.friction.add_torque(qd, out);
    }
    /// `M qdd + C qd + G + tau_f(qd)`.
    fn inverse_dynamics(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        self.inner.inverse_dynamics(q, qd, qdd, tau);
        self.friction.add_torque(qd, tau);
    }
    /// `qdd = M^-1 (tau - tau_f(qd) - C qd - G)`.
    fn forward_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), DynError> {
        self.net_torque(qd, tau);
        self.inner.forward_dynamics(q, qd, &self.work, qdd)
    }
    /// `M a + C qd + G + tau_f(qd) - 1/2 Mdot z`: the laws' operator compensates the
    /// friction at the measured `qd`.
    fn inverse_dynamics_mdot(&mut self, x: &RneaMdotInput<'_>, tau: &mut [f64]) {
        self.inner.inverse_dynamics_mdot(x, tau);
        self.friction.add_torque(x.qd, tau);
    }
    /// The inner model's one pass under the torque `tau - tau_f(qd)`.
    fn all_terms(&mut self, x: &AllTermsInput<'_>, out: &mut AllTerms) -> Result<(), DynError> {
        self.net_torque(x.qd, x.tau);
        let input = AllTermsInput {
            tau: &self.work,
            ..*x
        };
        self.inner.all_terms(&input, out)
    }
    /// The inner model's terms (friction adds to the torque only).
    fn all_terms_begin(
        &mut self,
        q: &[f64],
        qd: &[f64],
        z: &[f64],
        out: &mut AllTerms,
    ) -> Result<(), DynError> {
        self.inner.all_terms_begin(q, qd, z, out)
    }
}

impl<D: LinearInParameters> LinearInParameters for WithFriction<D> {
    fn num_params(&self) -> usize {
        self.inner.num_params()
    }
    fn param_names(&self) -> &[String] {
        self.inner.param_names()
    }
    fn body_names(&self) -> &[String] {
        self.inner.body_names()
    }
    fn params(&self) -> &[f64] {
        self.inner.params()
    }
    fn armature_param_names(&self) -> &[String] {
        self.inner.armature_param_names()
    }
    fn armature_params(&self) -> &[f64] {
        self.inner.armature_params()
    }
    fn regressor_standard(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut DMatrix<f64>) {
        self.inner.regressor_standard(q, qd, qdd, y)
    }
    fn regressor_slotine_li(
        &mut self,
        q: &[f64],
        qd: &[f64],
        v: &[f64],
        a: &[f64],
        y: &mut DMatrix<f64>,
    ) {
        self.inner.regressor_slotine_li(q, qd, v, a, y)
    }
    fn regressor_paper(&mut self, x: &RneaMdotInput<'_>, t11: f64, y: &mut DMatrix<f64>) {
        self.inner.regressor_paper(x, t11, y)
    }
    fn set_param_values(&mut self, indices: &[usize], values: &[f64]) -> Result<(), DynError> {
        self.inner.set_param_values(indices, values)
    }
    /// The inner operator plus `tau_f(qd)`; the adjoint product is the inner one (friction
    /// does not depend on the inertial parameters).
    fn inverse_dynamics_mdot_adjoint(
        &mut self,
        x: &RneaMdotInput<'_>,
        cols: &[usize],
        tau: &mut [f64],
        grad: &mut [f64],
    ) -> Result<(), DynError> {
        self.inner
            .inverse_dynamics_mdot_adjoint(x, cols, tau, grad)?;
        self.friction.add_torque(x.qd, tau);
        Ok(())
    }
    /// The inner operator on the shared kinematics plus `tau_f(qd)`.
    fn inverse_dynamics_mdot_adjoint_shared(
        &mut self,
        x: &RneaMdotShared<'_>,
        cols: &[usize],
        tau: &mut [f64],
        grad: &mut [f64],
    ) -> Result<(), DynError> {
        self.inner
            .inverse_dynamics_mdot_adjoint_shared(x, cols, tau, grad)?;
        self.friction.add_torque(x.x.qd, tau);
        Ok(())
    }
}
