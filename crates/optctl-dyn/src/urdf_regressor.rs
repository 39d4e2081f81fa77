//! [`LinearInParameters`] for URDF models: the regressors of [`crate::regressor`] on the
//! model's own workspace, without allocating.

use crate::algorithms::RneaMdotInput;
use crate::dynamics::LinearInParameters;
use crate::error::DynError;
use crate::regressor::{RegressorInput, regressor};
use crate::urdf_dynamics::UrdfDynamics;
use nalgebra::DMatrix;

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
    fn regressor_standard(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut DMatrix<f64>) {
        let c = self.coriolis();
        let (model, data) = self.parts_mut();
        regressor(model, data, q, qd, RegressorInput::Standard { qdd }, c, y);
    }
    fn regressor_slotine_li(
        &mut self,
        q: &[f64],
        qd: &[f64],
        v: &[f64],
        a: &[f64],
        y: &mut DMatrix<f64>,
    ) {
        let c = self.coriolis();
        let (model, data) = self.parts_mut();
        regressor(model, data, q, qd, RegressorInput::SlotineLi { v, a }, c, y);
    }
    fn regressor_paper(&mut self, x: &RneaMdotInput<'_>, t11: f64, y: &mut DMatrix<f64>) {
        let c = self.coriolis();
        let (model, data) = self.parts_mut();
        let input = RegressorInput::Paper {
            a: x.a,
            z: x.z,
            t11,
        };
        regressor(model, data, x.q, x.qd, input, c, y);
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
        self.adjoint(x, cols, tau, grad)
    }
}
