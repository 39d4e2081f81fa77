//! [`LinearInParameters`] for URDF models: the regressors of [`crate::regressor`] on the
//! model's own workspace, without allocating; with `n` more columns, the rotor armature
//! columns of [`crate::regressor::regressor_with_armature`].

use crate::algorithms::{RneaMdotInput, RneaMdotShared};
use crate::dynamics::LinearInParameters;
use crate::error::DynError;
use crate::regressor::{RegressorInput, regressor, regressor_with_armature};
use crate::urdf_dynamics::UrdfDynamics;
use nalgebra::DMatrix;

impl UrdfDynamics {
    /// The regressor of `input` into `y`: `n x p` ([`regressor`]) or `n x (p + n)`
    /// ([`regressor_with_armature`]), chosen by the width of `y`.
    fn regressor_of(
        &mut self,
        q: &[f64],
        qd: &[f64],
        input: RegressorInput<'_, f64>,
        y: &mut DMatrix<f64>,
    ) {
        let c = self.coriolis();
        let (model, data) = self.parts_mut();
        if y.ncols() == model.num_params() + model.dof() && model.dof() > 0 {
            regressor_with_armature(model, data, q, qd, input, c, y);
        } else {
            regressor(model, data, q, qd, input, c, y);
        }
    }
}

impl LinearInParameters for UrdfDynamics {
    fn num_params(&self) -> usize {
        self.model().num_params()
    }
    fn param_names(&self) -> &[String] {
        self.model().param_names()
    }
    fn body_names(&self) -> &[String] {
        self.model().body_names()
    }
    /// The model's parameters (layout of [`crate::Model::params`]).
    fn params(&self) -> &[f64] {
        UrdfDynamics::params(self)
    }
    fn armature_param_names(&self) -> &[String] {
        UrdfDynamics::armature_param_names(self)
    }
    fn armature_params(&self) -> &[f64] {
        UrdfDynamics::armature_params(self)
    }
    fn regressor_standard(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut DMatrix<f64>) {
        self.regressor_of(q, qd, RegressorInput::Standard { qdd }, y);
    }
    fn regressor_slotine_li(
        &mut self,
        q: &[f64],
        qd: &[f64],
        v: &[f64],
        a: &[f64],
        y: &mut DMatrix<f64>,
    ) {
        self.regressor_of(q, qd, RegressorInput::SlotineLi { v, a }, y);
    }
    fn regressor_paper(&mut self, x: &RneaMdotInput<'_>, t11: f64, y: &mut DMatrix<f64>) {
        let input = RegressorInput::Paper {
            a: x.a,
            z: x.z,
            t11,
        };
        self.regressor_of(x.q, x.qd, input, y);
    }
    fn set_param_values(&mut self, indices: &[usize], values: &[f64]) -> Result<(), DynError> {
        self.override_params(indices, values)
    }
    fn inverse_dynamics_mdot_adjoint(
        &mut self,
        x: &RneaMdotInput<'_>,
        cols: &[usize],
        tau: &mut [f64],
        grad: &mut [f64],
    ) -> Result<(), DynError> {
        self.adjoint(x, None, cols, tau, grad)
    }
    fn inverse_dynamics_mdot_adjoint_shared(
        &mut self,
        x: &RneaMdotShared<'_>,
        cols: &[usize],
        tau: &mut [f64],
        grad: &mut [f64],
    ) -> Result<(), DynError> {
        self.adjoint(&x.x, Some(x.kinematics), cols, tau, grad)
    }
}
