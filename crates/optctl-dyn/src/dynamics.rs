//! The model-level interface every controller and the simulator stand on: the rigid-body
//! terms of eq (1), `M(q) qdd + C(q, qd) qd + G(q) = tau`, and their linear
//! parameterization `Y theta` (eq 47 and the standard / Slotine-Li forms).
//!
//! Conventions for every method: slices have length `dof()` (the caller checks lengths at
//! the boundary; a wrong length is a programming error and may panic; the methods that
//! take index lists return [`DynError`] instead), matrices are
//! `dof() x dof()` (or `dof() x num_params()` for regressors) and are overwritten, and no
//! method allocates: implementors keep their own preallocated workspace, hence `&mut self`.

use crate::algorithms::{AllTerms, AllTermsInput, RneaMdotInput, RneaMdotShared};
use crate::error::DynError;
use nalgebra::DMatrix;

/// Rigid-body terms of eq (1) of Johansson (1990): `M(q) qdd + C(q, qd) qd + G(q) = tau`.
///
/// `C` is the Christoffel-consistent Coriolis matrix: `Mdot - 2C` is skew-symmetric and
/// `Mdot = C + C'` (except for models that document a different, paper-given `C`).
pub trait Dynamics {
    /// Number of joints n.
    fn dof(&self) -> usize;
    /// Joint names in the model's joint order.
    fn joint_names(&self) -> &[String];
    /// Joint-space inertia matrix `M(q)` of eq (1).
    fn mass_matrix(&mut self, q: &[f64], m: &mut DMatrix<f64>);
    /// Coriolis/centripetal matrix `C(q, qd)` of eq (1).
    fn coriolis_matrix(&mut self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>);
    /// Gravity torques `G(q)` of eq (1).
    fn gravity(&mut self, q: &[f64], g: &mut [f64]);
    /// Time derivative of the inertia matrix along `qd`: `Mdot = sum_k dM/dq_k qd_k`.
    fn mass_matrix_derivative(&mut self, q: &[f64], qd: &[f64], mdot: &mut DMatrix<f64>);
    /// Bias torques `C(q, qd) qd + G(q)`.
    fn bias(&mut self, q: &[f64], qd: &[f64], out: &mut [f64]);
    /// Inverse dynamics `tau = M qdd + C qd + G`.
    fn inverse_dynamics(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]);
    /// Forward dynamics `qdd = M^-1 (tau - C qd - G)`. Fails (leaving `qdd`
    /// unspecified) with [`DynError::NotPositiveDefinite`] when `M(q)` is numerically not
    /// positive definite.
    fn forward_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), DynError>;
    /// The operator of the laws (37) and (48) of Johansson (1990):
    /// `tau = M(q) a + C(q, qd) qd + G(q) - 1/2 Mdot(q, qd) z` at `x = (q, qd, a, z)` (with
    /// `a = t11 qdd_r - T12 qd~` and `z = z1` scaled by `1/t11`, the torque (37) is this
    /// plus `u* / t11`). URDF models evaluate it by a direct O(n) algorithm without forming
    /// `M` or `Mdot` ([`crate::algorithms::rnea_mdot()`]); analytic models from their
    /// matrices.
    fn inverse_dynamics_mdot(&mut self, x: &RneaMdotInput<'_>, tau: &mut [f64]);
    /// Every plant term of one closed-loop right-hand side at `x = (q, qd, tau, z)`: the
    /// state `(q, qd)` under the torque `tau`, into `out` (built with
    /// `AllTerms::new(dof())`): the forward dynamics `out.qdd = M^-1 (tau - C qd - G)`,
    /// `out.m = M(q)`, `out.g = G(q)` and `out.mdot_z = Mdot(q, qd) z`. Fails like
    /// [`Dynamics::forward_dynamics`] (leaving `out.qdd` unspecified). The default is
    /// [`compose_all_terms`]; URDF models share one kinematics pass
    /// ([`crate::algorithms::all_terms()`]).
    fn all_terms(&mut self, x: &AllTermsInput<'_>, out: &mut AllTerms) -> Result<(), DynError> {
        compose_all_terms(self, x, out)
    }
    /// The part of [`Dynamics::all_terms`] that does not need the torque, at the state
    /// `(q, qd)` and the rates `z` of the coming call: a URDF model evaluates `M`, `G`,
    /// `Mdot z`, the bias and the world kinematics ([`AllTerms::kinematics`], which a
    /// controller model of the same tree can reuse,
    /// [`LinearInParameters::inverse_dynamics_mdot_adjoint_shared`]); the following
    /// `all_terms` at the same `(q, qd, z)`, with the model unchanged in between, then only
    /// solves for `qdd` ([`crate::algorithms::all_terms_begin`]). The default does nothing
    /// (`all_terms` then does the whole pass).
    fn all_terms_begin(
        &mut self,
        q: &[f64],
        qd: &[f64],
        z: &[f64],
        out: &mut AllTerms,
    ) -> Result<(), DynError> {
        let _ = (q, qd, z, out);
        Ok(())
    }
}

/// [`Dynamics::all_terms`] composed from the single methods: [`Dynamics::forward_dynamics`],
/// [`Dynamics::mass_matrix`], [`Dynamics::gravity`] and [`Dynamics::mass_matrix_derivative`]
/// times `z` (for models without a shared pass, and the reference the pass is tested
/// against).
pub fn compose_all_terms<D: Dynamics + ?Sized>(
    model: &mut D,
    x: &AllTermsInput<'_>,
    out: &mut AllTerms,
) -> Result<(), DynError> {
    let (q, qd, z) = (x.q, x.qd, x.z);
    out.forget_kinematics();
    model.forward_dynamics(q, qd, x.tau, &mut out.qdd)?;
    model.mass_matrix(q, &mut out.m);
    model.gravity(q, &mut out.g);
    let (mdot, mdot_z) = out.scratch_and_mdot_z();
    model.mass_matrix_derivative(q, qd, mdot);
    let n = z.len();
    nalgebra::DVectorViewMut::from_slice(mdot_z, n).gemv(
        1.0,
        mdot,
        &nalgebra::DVectorView::from_slice(z, n),
        0.0,
    );
    Ok(())
}

/// Dynamics that are linear in a vector of physical parameters `theta`.
///
/// For URDF models `theta` stacks, per moving body in joint order,
/// `[m, m*cx, m*cy, m*cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]` about the body's joint frame
/// origin and in that frame; names are `<body link>.<m|mcx|mcy|mcz|Ixx|Ixy|Iyy|Ixz|Iyz|Izz>`.
/// Analytic models document their own parameter set.
pub trait LinearInParameters: Dynamics {
    /// Number of parameters p.
    fn num_params(&self) -> usize;
    /// Parameter names, length p.
    fn param_names(&self) -> &[String];
    /// Body (link) names owning the parameters, in the model's body order.
    fn body_names(&self) -> &[String];
    /// The model's own parameter values theta, length p.
    fn params(&self) -> &[f64];
    /// Names `<joint>.armature` of the rotor armature parameters ([`crate::armature`]), one
    /// per coordinate in the order of [`Dynamics::joint_names`]; empty (the default) for a
    /// model that has no armature term. They extend theta: index `num_params() + c` is the
    /// armature `a_c` of coordinate `c` in [`LinearInParameters::set_param_values`],
    /// [`LinearInParameters::inverse_dynamics_mdot_adjoint`] and the regressors given
    /// `num_params() + n` columns (the column of `a_c` is `e_c` times the `c`-th entry of
    /// the vector that multiplies `M`).
    fn armature_param_names(&self) -> &[String] {
        &[]
    }
    /// The model's armature values, aligned with
    /// [`LinearInParameters::armature_param_names`] (zeros for a model without armature).
    fn armature_params(&self) -> &[f64] {
        &[]
    }
    /// Standard regressor: `M qdd + C qd + G = Y theta`. `y` is `n x p`, or `n x (p + n)`
    /// for a model with [`LinearInParameters::armature_param_names`]: the armature columns
    /// appended (likewise for the two other regressors).
    fn regressor_standard(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut DMatrix<f64>);
    /// Slotine-Li regressor: `M a + C(q, qd) v + G = Y theta`.
    fn regressor_slotine_li(
        &mut self,
        q: &[f64],
        qd: &[f64],
        v: &[f64],
        a: &[f64],
        y: &mut DMatrix<f64>,
    );
    /// The paper's regressor, eq (47): `M a - 1/2 Mdot z + t11 (C qd + G) = Y theta` at
    /// `x = (q, qd, a, z)`, with `a = t11 qdd_r - T12 qd~` and `z = B' T0 x~`.
    fn regressor_paper(&mut self, x: &RneaMdotInput<'_>, t11: f64, y: &mut DMatrix<f64>);
    /// A parameter override: the entries `indices` of theta become `values` for every
    /// later evaluation (and [`LinearInParameters::params`]), without physical checks
    /// (e.g. the estimates `thetahat` of the adaptive law (48)); indices from
    /// `num_params()` on set the armature ([`LinearInParameters::armature_param_names`]).
    /// Fails if the lengths differ or an index is not below `num_params()` plus the
    /// number of armature parameters.
    fn set_param_values(&mut self, indices: &[usize], values: &[f64]) -> Result<(), DynError>;
    /// The operator [`Dynamics::inverse_dynamics_mdot`] at `x = (q, qd, a, z)` into `tau`,
    /// and its adjoint product `grad[j] = (Y' z)[cols[j]]` for its regressor
    /// `Y(q, qd, a, z)` (`tau = Y theta`, so `t11 Y(q, qd, a / t11, z / t11)` is the paper
    /// regressor of eq (47)): the gradient `psi' z1` of the adaptive law (49) without
    /// forming `psi` (an armature column `num_params() + c` gives `a_c z_c`). Fails if
    /// `grad` and `cols` differ in length or an index is not below `num_params()` plus the
    /// number of armature parameters.
    fn inverse_dynamics_mdot_adjoint(
        &mut self,
        x: &RneaMdotInput<'_>,
        cols: &[usize],
        tau: &mut [f64],
        grad: &mut [f64],
    ) -> Result<(), DynError>;
    /// [`LinearInParameters::inverse_dynamics_mdot_adjoint`] given the world kinematics of
    /// a plant pass ([`AllTerms::kinematics`]): a URDF model of the same kinematic tree at
    /// the same `(q, qd)` ([`crate::algorithms::WorldKinematics::matches`]) evaluates the operator in world
    /// coordinates from them, without its own placements and twists
    /// ([`crate::algorithms::RneaMdotWorld`]); any other model, or kinematics of another
    /// tree or state, takes the model's own pass (the default). The results are equal to
    /// rounding.
    fn inverse_dynamics_mdot_adjoint_shared(
        &mut self,
        x: &RneaMdotShared<'_>,
        cols: &[usize],
        tau: &mut [f64],
        grad: &mut [f64],
    ) -> Result<(), DynError> {
        self.inverse_dynamics_mdot_adjoint(&x.x, cols, tau, grad)
    }
}

/// Forwards every method of [`Dynamics`] and [`LinearInParameters`] through a pointer
/// type (`Box<D>`, `&mut D`), so boxed models (chosen at run time) and borrowed models are
/// models too.
macro_rules! forward_dynamics_impls {
    ($ty:ty) => {
        impl<D: Dynamics + ?Sized> Dynamics for $ty {
            fn dof(&self) -> usize {
                (**self).dof()
            }
            fn joint_names(&self) -> &[String] {
                (**self).joint_names()
            }
            fn mass_matrix(&mut self, q: &[f64], m: &mut DMatrix<f64>) {
                (**self).mass_matrix(q, m)
            }
            fn coriolis_matrix(&mut self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>) {
                (**self).coriolis_matrix(q, qd, c)
            }
            fn gravity(&mut self, q: &[f64], g: &mut [f64]) {
                (**self).gravity(q, g)
            }
            fn mass_matrix_derivative(&mut self, q: &[f64], qd: &[f64], mdot: &mut DMatrix<f64>) {
                (**self).mass_matrix_derivative(q, qd, mdot)
            }
            fn bias(&mut self, q: &[f64], qd: &[f64], out: &mut [f64]) {
                (**self).bias(q, qd, out)
            }
            fn inverse_dynamics(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
                (**self).inverse_dynamics(q, qd, qdd, tau)
            }
            fn forward_dynamics(
                &mut self,
                q: &[f64],
                qd: &[f64],
                tau: &[f64],
                qdd: &mut [f64],
            ) -> Result<(), DynError> {
                (**self).forward_dynamics(q, qd, tau, qdd)
            }
            fn inverse_dynamics_mdot(&mut self, x: &RneaMdotInput<'_>, tau: &mut [f64]) {
                (**self).inverse_dynamics_mdot(x, tau)
            }
            fn all_terms(
                &mut self,
                x: &AllTermsInput<'_>,
                out: &mut AllTerms,
            ) -> Result<(), DynError> {
                (**self).all_terms(x, out)
            }
            fn all_terms_begin(
                &mut self,
                q: &[f64],
                qd: &[f64],
                z: &[f64],
                out: &mut AllTerms,
            ) -> Result<(), DynError> {
                (**self).all_terms_begin(q, qd, z, out)
            }
        }

        impl<D: LinearInParameters + ?Sized> LinearInParameters for $ty {
            fn num_params(&self) -> usize {
                (**self).num_params()
            }
            fn param_names(&self) -> &[String] {
                (**self).param_names()
            }
            fn body_names(&self) -> &[String] {
                (**self).body_names()
            }
            fn params(&self) -> &[f64] {
                (**self).params()
            }
            fn armature_param_names(&self) -> &[String] {
                (**self).armature_param_names()
            }
            fn armature_params(&self) -> &[f64] {
                (**self).armature_params()
            }
            fn regressor_standard(
                &mut self,
                q: &[f64],
                qd: &[f64],
                qdd: &[f64],
                y: &mut DMatrix<f64>,
            ) {
                (**self).regressor_standard(q, qd, qdd, y)
            }
            fn regressor_slotine_li(
                &mut self,
                q: &[f64],
                qd: &[f64],
                v: &[f64],
                a: &[f64],
                y: &mut DMatrix<f64>,
            ) {
                (**self).regressor_slotine_li(q, qd, v, a, y)
            }
            fn regressor_paper(&mut self, x: &RneaMdotInput<'_>, t11: f64, y: &mut DMatrix<f64>) {
                (**self).regressor_paper(x, t11, y)
            }
            fn set_param_values(
                &mut self,
                indices: &[usize],
                values: &[f64],
            ) -> Result<(), DynError> {
                (**self).set_param_values(indices, values)
            }
            fn inverse_dynamics_mdot_adjoint(
                &mut self,
                x: &RneaMdotInput<'_>,
                cols: &[usize],
                tau: &mut [f64],
                grad: &mut [f64],
            ) -> Result<(), DynError> {
                (**self).inverse_dynamics_mdot_adjoint(x, cols, tau, grad)
            }
            fn inverse_dynamics_mdot_adjoint_shared(
                &mut self,
                x: &RneaMdotShared<'_>,
                cols: &[usize],
                tau: &mut [f64],
                grad: &mut [f64],
            ) -> Result<(), DynError> {
                (**self).inverse_dynamics_mdot_adjoint_shared(x, cols, tau, grad)
            }
        }
    };
}

forward_dynamics_impls!(Box<D>);
forward_dynamics_impls!(&mut D);
