//! The `[controller]` section, tagged by `law` (default `"optimal"`): the optimal law
//! (36)/(37) or the adaptive law (48)-(49) with its unknown parameters theta of (47),
//! K_theta of (49) and thetahat(0), each on the controller's model; or one of the
//! classical laws of `docs/verify.md` tuned from the same weights (see [`super::baselines`]).

use nalgebra::DMatrix;
use optctl_core::Design;
use optctl_ctrl::{AdaptiveLaw, Controller, OptimalLaw};
use optctl_dyn::LinearInParameters;
use serde::{Deserialize, Deserializer};

use super::model::{BuiltModel, ModelSpec};
use super::weights::MatrixSpec;
use crate::error::SpecError;

/// The control law and its model.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "law", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ControllerSpec {
    /// Eq (36) (fast path (37) when T11 = t11 I) with known parameters.
    Optimal {
        /// The controller's model; the plant's when absent.
        #[serde(default)]
        model: Option<ModelSpec>,
    },
    /// Eqs (48)-(49).
    Adaptive(AdaptiveSpec),
    /// (a) PD+ with the stiffness and damping of (36) linearized about rest at q_r(0).
    PdPlus {
        /// The controller's model; the plant's when absent.
        #[serde(default)]
        model: Option<ModelSpec>,
    },
    /// (b) Computed torque + LQR with the design's Q, R, S on the double integrator.
    ComputedTorqueLqr {
        /// The controller's model; the plant's when absent.
        #[serde(default)]
        model: Option<ModelSpec>,
    },
    /// (b') Computed torque + LQR with R_v = M0 R M0, S_v = M0 S, M0 = M(q_r(0)).
    ComputedTorqueLqrScaled {
        /// The controller's model; the plant's when absent.
        #[serde(default)]
        model: Option<ModelSpec>,
    },
    /// (c) Slotine-Li with the paper's surface, matched damping and Gamma = K_theta / t11^2.
    SlotineLi(AdaptiveSpec),
}

impl Default for ControllerSpec {
    fn default() -> Self {
        ControllerSpec::Optimal { model: None }
    }
}

/// `law = "adaptive"`: the unknown parameters and the adaptation gain.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdaptiveSpec {
    /// The controller's model; the plant's when absent.
    #[serde(default)]
    pub model: Option<ModelSpec>,
    /// Unknown parameters (names like `panda_link7.m`, body names for all 10, or rotor
    /// armatures `<joint>.armature`).
    pub unknown: Vec<String>,
    /// K_theta: a number (times I), a diagonal, or a full matrix.
    pub k_theta: MatrixSpec,
    /// Initial estimates; the controller model's values when absent.
    #[serde(default)]
    pub thetahat0: Option<Vec<f64>>,
}

/// `[controller]` with `law` defaulting to `"optimal"`.
pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<ControllerSpec, D::Error> {
    super::tagged::with_default_tag(d, "law", "optimal")
}

/// The adapted parameters of a scenario, resolved against the controller's and the
/// plant's models.
#[derive(Debug, Clone, PartialEq)]
pub struct AdaptiveSetup {
    /// The `unknown` list as written (parameter or body names).
    pub unknown: Vec<String>,
    /// Indices of the adapted parameters in the controller model's theta, extended by the
    /// armature (`num_params() + c` for coordinate `c`).
    pub indices: Vec<usize>,
    /// Their names.
    pub names: Vec<String>,
    /// K_theta of (49), p x p.
    pub k_theta: DMatrix<f64>,
    /// thetahat(0).
    pub thetahat0: Vec<f64>,
    /// The plant's values of the adapted parameters (for V_X of eq 50).
    pub theta_true: Vec<f64>,
}

impl ControllerSpec {
    /// The controller's model section, if it differs from the plant.
    pub fn model(&self) -> Option<&ModelSpec> {
        match self {
            ControllerSpec::Optimal { model }
            | ControllerSpec::PdPlus { model }
            | ControllerSpec::ComputedTorqueLqr { model }
            | ControllerSpec::ComputedTorqueLqrScaled { model } => model.as_ref(),
            ControllerSpec::Adaptive(a) | ControllerSpec::SlotineLi(a) => a.model.as_ref(),
        }
    }

    /// Whether the law adapts.
    pub fn is_adaptive(&self) -> bool {
        self.adaptive_spec().is_some()
    }

    /// The unknown parameters and gain of an adaptive law (`"adaptive"`, `"slotine-li"`).
    pub fn adaptive_spec(&self) -> Option<&AdaptiveSpec> {
        match self {
            ControllerSpec::Adaptive(a) | ControllerSpec::SlotineLi(a) => Some(a),
            _ => None,
        }
    }

    /// The `law` string as written in a scenario.
    pub fn law_name(&self) -> &'static str {
        match self {
            ControllerSpec::Optimal { .. } => "optimal",
            ControllerSpec::Adaptive(_) => "adaptive",
            ControllerSpec::PdPlus { .. } => "pd-plus",
            ControllerSpec::ComputedTorqueLqr { .. } => "computed-torque-lqr",
            ControllerSpec::ComputedTorqueLqrScaled { .. } => "computed-torque-lqr-scaled",
            ControllerSpec::SlotineLi(_) => "slotine-li",
        }
    }

    /// The law on the controller model `cmodel` (the adaptive setup resolved against the
    /// plant `plant`); `q_lin` is q_r(0), where the classical laws are linearized
    /// (docs/verify.md). Errors name the key relative to the scenario.
    pub fn build(
        &self,
        design: &Design,
        cmodel: &BuiltModel,
        plant: &dyn LinearInParameters,
        q_lin: &[f64],
    ) -> Result<(Box<dyn Controller>, Option<AdaptiveSetup>), SpecError> {
        let law = |e: optctl_ctrl::CtrlError| SpecError::new("controller", e.to_string());
        match self {
            ControllerSpec::Optimal { .. } => {
                let c = OptimalLaw::new(design, cmodel.dynamics()).map_err(law)?;
                Ok((Box::new(c), None))
            }
            ControllerSpec::Adaptive(a) => {
                let model = cmodel.dynamics();
                let setup = a.setup(model.as_ref(), plant)?;
                let c = AdaptiveLaw::new(design, model, &setup.unknown, setup.k_theta.clone())
                    .map_err(law)?;
                Ok((Box::new(c), Some(setup)))
            }
            ControllerSpec::PdPlus { .. }
            | ControllerSpec::ComputedTorqueLqr { .. }
            | ControllerSpec::ComputedTorqueLqrScaled { .. }
            | ControllerSpec::SlotineLi(_) => {
                super::baselines::build(self, design, cmodel, plant, q_lin)
            }
        }
    }
}

impl AdaptiveSpec {
    /// Resolves `unknown` against the controller's model, checks K_theta and thetahat(0)
    /// and reads the true values from the plant.
    pub fn setup(
        &self,
        controller: &dyn LinearInParameters,
        plant: &dyn LinearInParameters,
    ) -> Result<AdaptiveSetup, SpecError> {
        if self.unknown.is_empty() {
            return Err(SpecError::new(
                "controller.unknown",
                "law = \"adaptive\" needs a non-empty list",
            ));
        }
        let cnames = extended_names(controller);
        let ctheta = extended_values(controller);
        let indices = optctl_ctrl::select_model_parameters(&self.unknown, controller)
            .map_err(|e| SpecError::new("controller.unknown", e.to_string()))?;
        let p = indices.len();
        let k_theta = self
            .k_theta
            .to_matrix(p, "controller.k_theta")
            .map_err(|reason| SpecError::new("", reason))?;
        let names: Vec<String> = indices.iter().map(|&i| cnames[i].clone()).collect();
        let (plant_names, plant_theta) = (extended_names(plant), extended_values(plant));
        let theta_true = names
            .iter()
            .map(|nm| {
                plant_names
                    .iter()
                    .position(|p| p == nm)
                    .map(|i| plant_theta[i])
                    .ok_or_else(|| {
                        SpecError::new(
                            "controller.unknown",
                            format!("parameter '{nm}' does not exist in the plant model"),
                        )
                    })
            })
            .collect::<Result<Vec<f64>, _>>()?;
        let thetahat0 = match &self.thetahat0 {
            Some(v) if v.len() == p => v.clone(),
            Some(v) => {
                return Err(SpecError::new(
                    "controller.thetahat0",
                    format!("{} values for {p} unknown parameters", v.len()),
                ));
            }
            None => indices.iter().map(|&i| ctheta[i]).collect(),
        };
        if let Some(i) = thetahat0.iter().position(|x| !x.is_finite()) {
            return Err(SpecError::new(
                format!("controller.thetahat0[{i}]"),
                "not finite",
            ));
        }
        Ok(AdaptiveSetup {
            unknown: self.unknown.clone(),
            indices,
            names,
            k_theta,
            thetahat0,
            theta_true,
        })
    }
}

/// The model's parameter names extended by its armature names (the index space of the
/// adaptive laws' `unknown`).
fn extended_names(model: &dyn LinearInParameters) -> Vec<String> {
    let (rigid, armature) = (model.param_names(), model.armature_param_names());
    rigid.iter().chain(armature).cloned().collect()
}

/// The values aligned with [`extended_names`].
fn extended_values(model: &dyn LinearInParameters) -> Vec<f64> {
    let (rigid, armature) = (model.params(), model.armature_params());
    rigid.iter().chain(armature).copied().collect()
}
