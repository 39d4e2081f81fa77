//! [`LinearInParameters`] for URDF models: the regressors of [`crate::regressor`] on the
//! model's own workspace, without allocating.

use crate::dynamics::LinearInParameters;
use crate::regressor::{regressor_paper, regressor_slotine_li, regressor_standard};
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
        let (model, data) = self.parts_mut();
        regressor_standard(model, data, q, qd, qdd, y);
    }
    fn regressor_slotine_li(
        &mut self,
        q: &[f64],
        qd: &[f64],
        v: &[f64],
        a: &[f64],
        y: &mut DMatrix<f64>,
    ) {
        let (model, data) = self.parts_mut();
        regressor_slotine_li(model, data, q, qd, v, a, y);
    }
    fn regressor_paper(
        &mut self,
        q: &[f64],
        qd: &[f64],
        a: &[f64],
        z: &[f64],
        t11: f64,
        y: &mut DMatrix<f64>,
    ) {
        let (model, data) = self.parts_mut();
        regressor_paper(model, data, q, qd, a, z, t11, y);
    }
}
