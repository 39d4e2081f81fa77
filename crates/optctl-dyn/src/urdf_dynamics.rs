//! [`Dynamics`] for a URDF model: the model and its `f64` workspace together.

use crate::algorithms::{self, AllTermsInput, RneaMdotAdjoint, RneaMdotInput, WorldKinematics};
use crate::armature::{self, Segment};
use crate::coriolis_variant::CoriolisVariant;
use crate::data::Data;
use crate::dynamics::Dynamics;
use crate::error::{DynError, ModelError};
use crate::model::Model;
use crate::regressor::{RegressorInput, regressor};
use nalgebra::DMatrix;
use std::path::Path;

/// A URDF multibody model with its workspace, implementing [`Dynamics`] without allocating.
///
/// With [`CoriolisVariant::PaperHalfMdot`] (see [`UrdfDynamics::with_coriolis`]) the model
/// uses `C = 1/2 Mdot` in every term of eq (1), as the paper's example model does; the
/// default is the Christoffel-consistent `C`.
#[derive(Clone, Debug)]
pub struct UrdfDynamics {
    model: Model<f64>,
    data: Data<f64>,
    /// The model's inertial parameters (layout of [`Model::params`]) followed by its
    /// armature per coordinate, kept so `LinearInParameters::params` and
    /// `armature_params` can lend them.
    theta: Vec<f64>,
    /// `<joint>.armature` per coordinate ([`crate::armature`]).
    armature_names: Vec<String>,
    coriolis: CoriolisVariant,
    /// Regressor storage (`n x 10 n`) of the adjoint of the `C = 1/2 Mdot` variant (empty
    /// for the Christoffel-consistent one).
    y: DMatrix<f64>,
}

impl UrdfDynamics {
    /// Wraps a model (builds its workspace), with the Christoffel-consistent `C`.
    pub fn new(model: Model<f64>) -> Self {
        let data = Data::new(&model);
        let mut theta = model.params();
        theta.extend(armature::values(&model));
        UrdfDynamics {
            armature_names: armature::param_names(&model),
            model,
            data,
            theta,
            coriolis: CoriolisVariant::Exact,
            y: DMatrix::zeros(0, 0),
        }
    }
    /// The same model with the Coriolis matrix `coriolis`.
    pub fn with_coriolis(mut self, coriolis: CoriolisVariant) -> Self {
        self.coriolis = coriolis;
        let n = self.model.dof();
        self.y = match coriolis {
            CoriolisVariant::Exact => DMatrix::zeros(0, 0),
            CoriolisVariant::PaperHalfMdot => DMatrix::zeros(n, self.model.num_params()),
        };
        self
    }
    /// Loads a URDF file.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Self, ModelError> {
        Ok(Self::new(Model::from_urdf_file(path)?))
    }
    /// Loads a URDF document held in memory.
    pub fn from_urdf_str(xml: &str) -> Result<Self, ModelError> {
        Ok(Self::new(Model::from_urdf_str(xml)?))
    }
    /// The Coriolis variant.
    pub fn coriolis(&self) -> CoriolisVariant {
        self.coriolis
    }
    /// The model's inertial parameters theta (layout of [`Model::params`]).
    pub fn params(&self) -> &[f64] {
        &self.theta[..self.model.num_params()]
    }
    /// The model's armature per coordinate (zeros without armature), the values of the
    /// parameters `<joint>.armature` ([`crate::LinearInParameters::armature_param_names`]).
    pub fn armature_params(&self) -> &[f64] {
        &self.theta[self.model.num_params()..]
    }
    /// The names `<joint>.armature` of the armature parameters, one per coordinate.
    pub fn armature_param_names(&self) -> &[String] {
        &self.armature_names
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
    /// Kinetic energy `1/2 qd' (M(q) + A) qd` (`A` the rotor armature, [`crate::armature`]).
    pub fn kinetic_energy(&mut self, q: &[f64], qd: &[f64]) -> f64 {
        algorithms::kinetic_energy(&self.model, &mut self.data, q, qd)
            + armature::kinetic_energy(self.model.armature(), qd)
    }
    /// Applies a parameter override to the model (see
    /// [`crate::LinearInParameters::set_param_values`]): indices below `p =
    /// num_params()` are inertial parameters, `p + c` the armature of coordinate `c`.
    pub(crate) fn override_params(
        &mut self,
        indices: &[usize],
        values: &[f64],
    ) -> Result<(), DynError> {
        let p = self.model.num_params();
        if indices.iter().all(|&c| c < p) {
            self.model.set_param_values(indices, values)?;
        } else {
            let count = self.theta.len();
            if values.len() != indices.len() {
                let (indices, values) = (indices.len(), values.len());
                return Err(ModelError::OverrideLength { indices, values }.into());
            }
            if let Some(&index) = indices.iter().find(|&&c| c >= count) {
                return Err(ModelError::ParamIndex { index, count }.into());
            }
            for seg in armature::segments(indices, p) {
                match seg {
                    Segment::Rigid(r) => self
                        .model
                        .set_param_values(&indices[r.clone()], &values[r])?,
                    Segment::Armature { at, coordinate } => {
                        armature::set_value(&mut self.model, coordinate, values[at])
                    }
                }
            }
        }
        for (&c, &v) in indices.iter().zip(values) {
            self.theta[c] = v;
        }
        Ok(())
    }
    /// `out = (M(q) + A) acc + 1/2 Mdot(q, qd) (qd - z) + G(q)`: eq (1)'s terms of the
    /// paper's `C = 1/2 Mdot` model (`acc = 0` or `z = 0` for the bias and inverse
    /// dynamics; `A` the armature), in `data.m` (without `A`), `data.mdot`, `data.g`.
    fn half_mdot_terms(&mut self, q: &[f64], qd: &[f64], acc: &[f64], z: &[f64], out: &mut [f64]) {
        let (model, data) = (&self.model, &mut self.data);
        algorithms::mass_matrix_derivative(model, data, q, qd);
        algorithms::gravity(model, data, q);
        let n = model.dof();
        for i in 0..n {
            let mut s = data.g[i];
            for j in 0..n {
                s += data.m[(i, j)] * acc[j] + 0.5 * data.mdot[(i, j)] * (qd[j] - z[j]);
            }
            out[i] = s;
        }
        armature::add_times(model.armature(), acc, out);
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
        armature::add_to_matrix(self.model.armature(), m);
    }
    fn coriolis_matrix(&mut self, q: &[f64], qd: &[f64], c: &mut DMatrix<f64>) {
        let (model, data) = (&self.model, &mut self.data);
        match self.coriolis {
            CoriolisVariant::Exact => c.copy_from(algorithms::coriolis_matrix(model, data, q, qd)),
            CoriolisVariant::PaperHalfMdot => {
                c.copy_from(algorithms::mass_matrix_derivative(model, data, q, qd));
                *c *= 0.5;
            }
        }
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
        match self.coriolis {
            CoriolisVariant::Exact => {
                out.copy_from_slice(algorithms::bias(&self.model, &mut self.data, q, qd))
            }
            CoriolisVariant::PaperHalfMdot => {
                let mut zero = std::mem::take(&mut self.data.qdd);
                zero.fill(0.0);
                self.half_mdot_terms(q, qd, &zero, &zero, out);
                self.data.qdd = zero;
            }
        }
    }
    fn inverse_dynamics(&mut self, q: &[f64], qd: &[f64], qdd: &[f64], tau: &mut [f64]) {
        match self.coriolis {
            CoriolisVariant::Exact => {
                tau.copy_from_slice(algorithms::rnea(&self.model, &mut self.data, q, qd, qdd));
                armature::add_times(self.model.armature(), qdd, tau);
            }
            CoriolisVariant::PaperHalfMdot => {
                let mut zero = std::mem::take(&mut self.data.qdd);
                zero.fill(0.0);
                self.half_mdot_terms(q, qd, qdd, &zero, tau);
                self.data.qdd = zero;
            }
        }
    }
    fn forward_dynamics(
        &mut self,
        q: &[f64],
        qd: &[f64],
        tau: &[f64],
        qdd: &mut [f64],
    ) -> Result<(), DynError> {
        let x = match self.coriolis {
            CoriolisVariant::Exact if self.model.has_armature() => {
                armature::forward_dynamics(&self.model, &mut self.data, q, qd, tau)?
            }
            CoriolisVariant::Exact => {
                algorithms::forward_dynamics(&self.model, &mut self.data, q, qd, tau)?
            }
            CoriolisVariant::PaperHalfMdot => {
                let n = self.model.dof();
                crate::error::check_length("tau", tau, n)?;
                // qdd = M^-1 (tau - 1/2 Mdot qd - G), buffers lent by the workspace.
                let mut b = std::mem::take(&mut self.data.qdd);
                let mut rhs = std::mem::take(&mut self.data.tau);
                b.fill(0.0);
                self.half_mdot_terms(q, qd, &b, &b, &mut rhs);
                for i in 0..n {
                    b[i] = tau[i] - rhs[i];
                }
                self.data.tau = rhs;
                self.data.qdd = b;
                armature::add_to_matrix(self.model.armature(), &mut self.data.m);
                algorithms::solve_mass_matrix(&self.model, &mut self.data)?
            }
        };
        qdd.copy_from_slice(x);
        Ok(())
    }
    fn all_terms(
        &mut self,
        x: &AllTermsInput<'_>,
        out: &mut algorithms::AllTerms,
    ) -> Result<(), DynError> {
        match self.coriolis {
            CoriolisVariant::Exact => {
                algorithms::all_terms(&self.model, out, x.q, x.qd, x.tau, x.z)?;
                Ok(())
            }
            CoriolisVariant::PaperHalfMdot => crate::dynamics::compose_all_terms(self, x, out),
        }
    }
    fn all_terms_begin(
        &mut self,
        q: &[f64],
        qd: &[f64],
        z: &[f64],
        out: &mut algorithms::AllTerms,
    ) -> Result<(), DynError> {
        if self.coriolis == CoriolisVariant::Exact {
            algorithms::all_terms_begin(&self.model, out, q, qd, z);
        }
        Ok(())
    }
    fn inverse_dynamics_mdot(&mut self, x: &RneaMdotInput<'_>, tau: &mut [f64]) {
        let (q, qd, a, z) = (x.q, x.qd, x.a, x.z);
        match self.coriolis {
            CoriolisVariant::Exact => {
                let model = &self.model;
                tau.copy_from_slice(algorithms::rnea_mdot(model, &mut self.data, q, qd, a, z));
                armature::add_times(model.armature(), a, tau);
            }
            CoriolisVariant::PaperHalfMdot => self.half_mdot_terms(q, qd, a, z, tau),
        }
    }
}

impl UrdfDynamics {
    /// [`crate::LinearInParameters::inverse_dynamics_mdot_adjoint`] (Christoffel-consistent
    /// `C`: the direct pass; `C = 1/2 Mdot`: from the regressor columns).
    ///
    /// With `kinematics` of this model's tree at `(x.q, x.qd)` the direct pass runs in
    /// world coordinates on them ([`algorithms::RneaMdotWorld`]).
    pub(crate) fn adjoint(
        &mut self,
        x: &RneaMdotInput<'_>,
        kinematics: Option<&WorldKinematics<'_>>,
        cols: &[usize],
        tau: &mut [f64],
        grad: &mut [f64],
    ) -> Result<(), DynError> {
        let (q, qd, a, z) = (x.q, x.qd, x.a, x.z);
        let np = self.model.num_params();
        let count = self.theta.len();
        crate::error::check_length("grad", grad, cols.len())?;
        if let Some(&index) = cols.iter().find(|&&c| c >= count) {
            return Err(ModelError::ParamIndex { index, count }.into());
        }
        if self.coriolis == CoriolisVariant::PaperHalfMdot {
            // tau = Y theta and Y' z from the regressor of the C = 1/2 Mdot model.
            let input = RegressorInput::Paper { a, z, t11: 1.0 };
            let y = &mut self.y;
            regressor(&self.model, &mut self.data, q, qd, input, self.coriolis, y);
            for (i, t) in tau.iter_mut().enumerate() {
                *t = (0..np).map(|c| y[(i, c)] * self.theta[c]).sum();
            }
            for (g, &c) in grad.iter_mut().zip(cols) {
                *g = match c.checked_sub(np) {
                    None => (0..z.len()).map(|i| y[(i, c)] * z[i]).sum(),
                    Some(k) => a[k] * z[k],
                };
            }
            armature::add_times(self.model.armature(), a, tau);
            return Ok(());
        }
        let model = &self.model;
        match kinematics.filter(|k| k.matches(model, q, qd)) {
            Some(k) => {
                let pass = algorithms::RneaMdotWorld::matched(model, &mut self.data, k, x);
                with_armature(model, x, cols, pass.torque(), tau, grad, |c, g| {
                    pass.adjoint(c, g)
                })
            }
            None => {
                let pass = RneaMdotAdjoint::new(model, &mut self.data, x);
                with_armature(model, x, cols, pass.torque(), tau, grad, |c, g| {
                    pass.adjoint(c, g)
                })
            }
        }
    }
}

/// `tau = torque + A a` and the adjoint product of the rigid columns by `adjoint`, of an
/// armature column `c` (`e_c a_c`) `a_c z_c`.
fn with_armature(
    model: &Model,
    x: &RneaMdotInput<'_>,
    cols: &[usize],
    torque: &[f64],
    tau: &mut [f64],
    grad: &mut [f64],
    adjoint: impl Fn(&[usize], &mut [f64]) -> Result<(), DynError>,
) -> Result<(), DynError> {
    let (a, z) = (x.a, x.z);
    tau.copy_from_slice(torque);
    for seg in armature::segments(cols, model.num_params()) {
        match seg {
            Segment::Rigid(r) => adjoint(&cols[r.clone()], &mut grad[r])?,
            Segment::Armature { at, coordinate } => grad[at] = a[coordinate] * z[coordinate],
        }
    }
    armature::add_times(model.armature(), a, tau);
    Ok(())
}
