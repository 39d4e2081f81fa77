//! [`Dynamics`] for a URDF model: the model and its `f64` workspace together.

use crate::algorithms;
use crate::data::Data;
use crate::dynamics::Dynamics;
use crate::error::ModelError;
use crate::model::Model;
use nalgebra::DMatrix;
use std::path::Path;

/// A URDF multibody model with its workspace, implementing [`Dynamics`] without allocating.
#[derive(Clone, Debug)]
pub struct UrdfDynamics {
    model: Model<f64>,
    data: Data<f64>,
    /// The model's inertial parameters (layout of [`Model::params`]), kept so
    /// `LinearInParameters::params` can lend them.
    theta: Vec<f64>,
}

impl UrdfDynamics {
    /// Wraps a model (builds its workspace).
    pub fn new(model: Model<f64>) -> Self {
        let data = Data::new(&model);
        let theta = model.params();
        UrdfDynamics { model, data, theta }
    }
    /// Loads a URDF file.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Self, ModelError> {
        Ok(Self::new(Model::from_urdf_file(path)?))
    }
    /// Loads a URDF document held in memory.
    pub fn from_urdf_str(xml: &str) -> Result<Self, ModelError> {
        Ok(Self::new(Model::from_urdf_str(xml)?))
    }
    /// The model's inertial parameters theta (layout of [`Model::params`]).
    pub fn params(&self) -> &[f64] {
        &self.theta
    }
    /// The model.
    pub fn model(&self) -> &Model<f64> {
        &self.model
    }
    /// The workspace (results of the last calls).
    pub fn data(&self) -> &Data<f64> {
        &self.data
    }
    /// Model and workspace, to call the functions of [`crate::algorithms`] directly.
    pub fn parts_mut(&mut self) -> (&Model<f64>, &mut Data<f64>) {
        (&self.model, &mut self.data)
    }
    /// Potential energy `U(q)` (`G = dU/dq`).
    pub fn potential_energy(&mut self, q: &[f64]) -> f64 {
        algorithms::potential_energy(&self.model, &mut self.data, q)
    }
    /// Kinetic energy `1/2 qd' M(q) qd`.
    pub fn kinetic_energy(&mut self, q: &[f64], qd: &[f64]) -> f64 {
        algorithms::kinetic_energy(&self.model, &mut self.data, q, qd)
    }
}

impl Dynamics for UrdfDynamics {
    fn dof(&self) -> usize {
        self.model.dof()
    }
    fn joint_names(&self) -> &[String] {
        self.model.joint_names()
    }
    fn mass_matrix(&mut self, q: &[f64], m: &mut DMatrix<f64>) {
        m.copy_from(algorithms::crba(&self.model, &mut self.data, q));
    }
    fn coriolis_matrix(&mut self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>) {
        c.copy_from(algorithms::coriolis_matrix(
            &self.model,
            &mut self.data,
            q,
            qd,
        ));
    }
    fn gravity(&mut self, q: &[f64], g: &mut [f64]) {
        g.copy_from_slice(algorithms::gravity(&self.model, &mut self.data, q));
    }
    fn mass_matrix_derivative(&mut self, q: &[f64], qd: &[f64], mdot: &mut DMatrix<f64>) {
        mdot.copy_from(algorithms::mass_matrix_derivative(
            &self.model,
            &mut self.data,
            q,
            qd,
        ));
    }
    fn bias(&mut self, q: &[f64], qd: &[f64], out: &mut [f64]) {
        out.copy_from_slice(algorithms::bias(&self.model, &mut self.data, q, qd));
    }
    fn inverse_dynamics(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        tau.copy_from_slice(algorithms::rnea(&self.model, &mut self.data, q, qd, qdd));
    }
    fn forward_dynamics(&mut self, q: &[f64], qd: &[f64], tau: &[f64], qdd: &mut [f64]) -> bool {
        match algorithms::forward_dynamics(&self.model, &mut self.data, q, qd, tau) {
            Ok(x) => {
                qdd.copy_from_slice(x);
                true
            }
            Err(_) => false,
        }
    }
    fn all_terms(
        &mut self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        z: &[f64],
        out: &mut algorithms::AllTerms,
    ) -> bool {
        algorithms::all_terms(&self.model, out, q, qd, tau, z).is_ok()
    }
    fn inverse_dynamics_mdot(
        &mut self,
        q: &[f64],
        qd: &[f64],
        a: &[f64],
        z: &[f64],
        tau: &mut [f64],
    ) -> bool {
        tau.copy_from_slice(algorithms::rnea_mdot(
            &self.model,
            &mut self.data,
            q,
            qd,
            a,
            z,
        ));
        true
    }
    fn inverse_dynamics_mdot_columns(
        &mut self,
        q: &[f64],
        qd: &[f64],
        a: &[f64],
        z: &[f64],
        cols: &[usize],
        tau: &mut [f64],
        y: &mut DMatrix<f64>,
    ) -> bool {
        let n = self.model.dof();
        assert!(
            y.nrows() == n && y.ncols() == cols.len(),
            "regressor columns are {} x {}, expected {n} x {}",
            y.nrows(),
            y.ncols(),
            cols.len()
        );
        assert!(
            cols.iter().all(|&c| c < 10 * n),
            "parameter index out of range (the model has {} parameters)",
            10 * n
        );
        tau.copy_from_slice(algorithms::rnea_mdot(
            &self.model,
            &mut self.data,
            q,
            qd,
            a,
            z,
        ));
        y.fill(0.0);
        let ys = y.as_mut_slice();
        // Parameters are ten per body: column c belongs to body c / 10. Each body once, at
        // its first column; its ten columns in order (a whole body) are copied as a block.
        for j in 0..cols.len() {
            let k = cols[j] / 10;
            if cols[..j].iter().any(|&c| c / 10 == k) {
                continue;
            }
            let block = cols.len() >= j + 10 && (0..10).all(|c| cols[j + c] == 10 * k + c);
            algorithms::rnea_mdot_body_regressor(&self.model, &self.data, k, |i, row| {
                let mut rest = j;
                if block {
                    for (c, v) in row.iter().enumerate() {
                        ys[(j + c) * n + i] = *v;
                    }
                    rest = j + 10;
                }
                for (jj, &c) in cols.iter().enumerate().skip(rest) {
                    if c / 10 == k {
                        ys[jj * n + i] = row[c % 10];
                    }
                }
            });
        }
        true
    }
    fn inverse_dynamics_mdot_adapted(
        &mut self,
        q: &[f64],
        qd: &[f64],
        a: &[f64],
        z: &[f64],
        cols: &[usize],
        theta: &[f64],
        tau: &mut [f64],
        grad: &mut [f64],
    ) -> bool {
        tau.copy_from_slice(algorithms::rnea_mdot_adapted(
            &self.model,
            &mut self.data,
            q,
            qd,
            a,
            z,
            cols,
            theta,
            grad,
        ));
        true
    }
}
