//! From a scenario to a run ready to simulate, in named steps: build (or take) the models,
//! check their sizes, synthesize the design, build the law, the reference and the torque
//! limits, assemble the closed loop, check the initial state and the quantities derived
//! from it (M(q0), G(q0) finite), and build the run settings.

use std::path::Path;

use optctl_core::Design;
use optctl_ctrl::{Monitor, RefSample, Reference};
use optctl_dyn::{Dynamics, ModelWarning};

use super::model::{BuiltModel, ModelSpec};
use super::{Initial, Scenario};
use crate::closed_loop::{ClosedLoop, Plant};
use crate::error::{SimError, SpecError};
use crate::ode::OdeSystem;
use crate::simulate::SimOptions;

/// The plant and the controller's model of a scenario, built once and shared by every law
/// and run made from them (cloning shares the URDF models).
#[derive(Debug, Clone)]
pub struct Models {
    /// The simulated robot.
    pub plant: BuiltModel,
    /// The controller's model (the plant's when the scenario gives none).
    pub controller: BuiltModel,
}

impl Models {
    /// The warnings of loading the plant, then those of the controller's model that the
    /// plant's do not already hold (the same file read twice warns once).
    pub fn warnings(&self) -> Vec<ModelWarning> {
        let mut out = self.plant.warnings().to_vec();
        for w in self.controller.warnings() {
            if !out.contains(w) {
                out.push(w.clone());
            }
        }
        out
    }
}

/// A scenario ready to run. Cloning copies the closed loop (plant, law, reference and
/// workspaces; the models are copies, not shared), so each copy can be simulated on its
/// own thread and gives the same trajectory, to the bit, as the original.
#[derive(Clone)]
pub struct Prepared {
    /// The scenario's `name`.
    pub name: String,
    /// Plant, control law (36)/(37) or (48)-(49), reference and monitors as one ODE.
    pub closed_loop: ClosedLoop,
    /// Initial ODE state: q, qdot, reference state, thetahat(0), then the costs J = 0.
    pub x0: Vec<f64>,
    /// Integrator, duration and logging settings of `[integrator]`.
    pub options: SimOptions,
    /// The synthesis of Theorem 1 (T, P, K of (29)-(32)) from `[weights]`.
    pub design: Design,
    /// Joint names of the plant, in the order of q.
    pub joint_names: Vec<String>,
    /// Names of the adapted parameters thetahat of (49) (empty for a fixed law).
    pub theta_names: Vec<String>,
    /// Per joint: prismatic (lengths in m) rather than revolute (rad).
    pub prismatic: Vec<bool>,
    /// Whether the controller is the adaptive law (48)-(49).
    pub adaptive: bool,
    /// What loading the plant's and the controller's URDF accepted with a remark
    /// ([`Models::warnings`]), for the caller to show.
    pub warnings: Vec<ModelWarning>,
    /// Per joint: the plant's effort limit \[N m or N\] (infinite where it has none).
    pub effort_limits: Vec<f64>,
    /// The plant's values of the adapted parameters (payload included), as `theta_names`.
    pub theta_true: Vec<f64>,
}

impl Prepared {
    /// Joints and adapted parameters of this run, for `summary.json` and the plots.
    pub fn run_info(&self) -> crate::run_info::RunInfo {
        crate::run_info::RunInfo {
            joint_names: self.joint_names.clone(),
            prismatic: self.prismatic.clone(),
            effort_limits: self
                .effort_limits
                .iter()
                .map(|e| e.is_finite().then_some(*e))
                .collect(),
            theta_names: self.theta_names.clone(),
            theta_true: self.theta_true.iter().map(|t| Some(*t)).collect(),
        }
    }
}

impl std::fmt::Debug for Prepared {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Prepared")
            .field("name", &self.name)
            .field("state_dim", &self.closed_loop.dim())
            .field("x0", &self.x0)
            .field("options", &self.options)
            .field("design", &self.design)
            .field("joint_names", &self.joint_names)
            .field("theta_names", &self.theta_names)
            .field("prismatic", &self.prismatic)
            .field("adaptive", &self.adaptive)
            .field("warnings", &self.warnings)
            .finish_non_exhaustive()
    }
}

impl Scenario {
    /// Step 1: the plant and the controller's model (one URDF read each; the controller
    /// shares the plant's model when `[controller.model]` is absent).
    pub fn build_models(&self, base: &Path) -> Result<Models, SpecError> {
        let plant = self.plant.build(base).map_err(|e| e.under("plant"))?;
        // A plant is integrated through M(q)^-1: a model that loads with a singular M(q)
        // (Pinocchio's tolerance) cannot be one; as the controller's model it can.
        if let Some(w) = plant
            .warnings()
            .iter()
            .find(|w| matches!(w, ModelWarning::SingularMassMatrix { .. }))
        {
            return Err(SpecError::new(
                "plant.urdf",
                format!("cannot be simulated: {w}"),
            ));
        }
        let controller = match self.controller.model() {
            None => plant.clone(),
            Some(spec) => {
                if let (ModelSpec::Urdf(p), ModelSpec::Urdf(c)) = (&self.plant, spec) {
                    if p.mimic != c.mimic {
                        return Err(SpecError::new(
                            "controller.model.mimic",
                            format!(
                                "is \"{}\" but the plant's is \"{}\": the two models would have \
                                 different coordinates",
                                c.mimic.as_str(),
                                p.mimic.as_str()
                            ),
                        ));
                    }
                }
                spec.build(base).map_err(|e| e.under("controller.model"))?
            }
        };
        Ok(Models { plant, controller })
    }

    /// Builds plant, controller, reference, monitors and options. `base` is the folder
    /// relative paths are resolved against, `file` names the scenario in errors.
    pub fn prepare(&self, base: &Path, file: &str) -> Result<Prepared, SimError> {
        let models = self.build_models(base).map_err(|e| e.in_file(file))?;
        self.prepare_with(&models, base, file)
    }

    /// As [`Scenario::prepare`], with models built before (shared between runs or
    /// injected with [`BuiltModel::from_model`]).
    pub fn prepare_with(
        &self,
        models: &Models,
        base: &Path,
        file: &str,
    ) -> Result<Prepared, SimError> {
        let bad = |e: SpecError| e.in_file(file);
        let n = check_sizes(models).map_err(bad)?;
        let (q_init, qd0) = self
            .initial
            .check(n)
            .map_err(|e| bad(mimic_hint(e, &models.plant)))?;
        let m0 = || {
            let mut m = nalgebra::DMatrix::zeros(n, n);
            models.controller.dynamics().mass_matrix(&q_init, &mut m);
            m
        };
        let design = self
            .weights
            .design(n, m0, self.integrator.control_rate)
            .map_err(bad)?;
        let plant = models.plant.dynamics();
        let mut reference = self
            .reference
            .build(n, base)
            .map_err(|e| bad(e.under("reference")))?;
        let q_lin = reference_at_start(reference.as_mut());
        let (controller, adaptive) = self
            .controller
            .build(&design, &models.controller, plant.as_ref(), &q_lin)
            .map_err(bad)?;
        let limits = self.torque_limits(&models.plant).map_err(bad)?;
        let joint_names = plant.joint_names().to_vec();
        let (ktheta, theta_true, th0, theta_names) = match adaptive {
            Some(a) => (Some(a.k_theta), a.theta_true, a.thetahat0, a.names),
            None => (None, vec![], vec![], vec![]),
        };
        let monitor = Monitor::new(&design, ktheta);
        let plant: Plant = plant;
        let mut cl = ClosedLoop::new(
            plant,
            controller,
            reference,
            monitor,
            theta_true.clone(),
            limits,
        )?;
        self.check_derived(models, &q_init, &qd0).map_err(bad)?;
        cl.set_perturbation(self.perturbation(n).map_err(bad)?);
        let q0 = self.plant_q0(n).map_err(bad)?;
        let x0 = cl.initial_state(&q0, &qd0, &th0)?;
        let options = self
            .integrator
            .options(self.duration, self.log_rate)
            .map_err(bad)?;
        Ok(Prepared {
            name: self.name.clone(),
            closed_loop: cl,
            x0,
            options,
            design,
            joint_names,
            theta_names,
            prismatic: models.plant.prismatic().to_vec(),
            adaptive: self.controller.is_adaptive(),
            warnings: models.warnings(),
            effort_limits: models.plant.limits().to_vec(),
            theta_true,
        })
    }

    /// The per-joint torque bounds when `integrator.torque_limits` is set.
    fn torque_limits(&self, plant: &BuiltModel) -> Result<Option<Vec<f64>>, SpecError> {
        if !self.integrator.torque_limits {
            return Ok(None);
        }
        if plant.limits().iter().any(|l| !l.is_finite()) {
            return Err(SpecError::new(
                "integrator.torque_limits",
                "true needs an effort limit on every joint of the plant",
            ));
        }
        Ok(Some(plant.limits().to_vec()))
    }

    /// The quantities the run starts from must be representable: M(q(0)) finite and the
    /// torques G(q(0)) and C(q(0), qd(0)) qd(0) + G(q(0)) of the plant and of the
    /// controller's model at most sqrt(f64::MAX) in magnitude, so that the quadratic cost
    /// (16) of a torque is finite (an absurd gravity or payload is refused here, before
    /// any step).
    fn check_derived(&self, models: &Models, q0: &[f64], qd0: &[f64]) -> Result<(), SpecError> {
        let sections = [
            ("plant", &self.plant, &models.plant),
            (
                "controller.model",
                self.controller.model().unwrap_or(&self.plant),
                &models.controller,
            ),
        ];
        for (key, spec, built) in sections {
            let mut d = built.dynamics();
            let n = d.dof();
            let mut m = nalgebra::DMatrix::zeros(n, n);
            d.mass_matrix(q0, &mut m);
            if let Some(v) = m.iter().find(|v| !v.is_finite()) {
                return Err(SpecError::new(
                    key,
                    format!("M(q(0)) has the entry {v}: the inertial parameters overflow"),
                ));
            }
            let mut g = vec![0.0; n];
            d.gravity(q0, &mut g);
            let mut b = vec![0.0; n];
            d.bias(q0, qd0, &mut b);
            let gkey = match spec {
                ModelSpec::Urdf(u) if u.gravity.is_some() => format!("{key}.gravity"),
                _ => key.to_string(),
            };
            if let Some(i) = g.iter().position(|v| !representable(*v)) {
                return Err(SpecError::new(
                    gkey,
                    format!(
                        "the gravity torque G(q(0))[{i}] = {:e} overflows (the quadratic cost \
                         (16) needs |torque| <= sqrt(f64::MAX) = {TORQUE_BOUND:.3e})",
                        g[i]
                    ),
                ));
            }
            if let Some(i) = b.iter().position(|v| !representable(*v)) {
                return Err(SpecError::new(
                    "initial.qd",
                    format!(
                        "the bias torque C qd + G at t = 0 is {:e} in joint {i} of the {key} \
                         model: it overflows (bound {TORQUE_BOUND:.3e})",
                        b[i]
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Largest torque whose square (the cost rate of eq 16, tau'tau) is finite: sqrt(f64::MAX).
pub const TORQUE_BOUND: f64 = 1.3407807929942596e154;

/// Finite and within [`TORQUE_BOUND`].
fn representable(v: f64) -> bool {
    v.abs() <= TORQUE_BOUND
}

/// A wrong-length initial state of a plant with coupled mimic joints most likely gives
/// values for them too: say so, naming them.
fn mimic_hint(e: SpecError, plant: &BuiltModel) -> SpecError {
    let Some(model) = plant.urdf_model().filter(|m| m.is_coupled()) else {
        return e;
    };
    let mimics: Vec<String> = model
        .mimic_joints()
        .iter()
        .map(|m| format!("'{}' follows '{}'", m.joint, m.follows))
        .collect();
    e.with_hint(format!(
        "the plant's coordinates are its independent joints ({}); mimic joints have no value \
         of their own ({}), or set mimic = \"independent\"",
        model.joint_names().join(", "),
        mimics.join(", ")
    ))
}

/// q_r(0): the reference sampled at t = 0 from its initial state (the point where the
/// classical laws are linearized).
pub fn reference_at_start(reference: &mut dyn Reference) -> Vec<f64> {
    let mut rs = vec![0.0; reference.state_dim()];
    reference.initial_state(&mut rs);
    let mut r = RefSample::zeros(reference.dof());
    reference.sample(0.0, &rs, &mut r);
    r.q
}

/// Plant and controller model have the same number of joints; returns it.
fn check_sizes(models: &Models) -> Result<usize, SpecError> {
    let n = models.plant.dof();
    if models.controller.dof() != n {
        return Err(SpecError::new(
            "controller.model",
            format!("{} joints, the plant {n}", models.controller.dof()),
        ));
    }
    Ok(n)
}

impl Initial {
    /// q(0) and qd(0) (zeros when absent) for `n` joints, checked: n finite values each.
    pub fn check(&self, n: usize) -> Result<(Vec<f64>, Vec<f64>), SpecError> {
        let q0 = self.q.resolve(n, "initial.q", false)?;
        let qd0 = match &self.qd {
            Some(qd) => qd.resolve(n, "initial.qd", false)?,
            None => vec![0.0; n],
        };
        Ok((q0, qd0))
    }
}
