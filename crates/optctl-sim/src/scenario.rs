//! Scenario files (TOML): plant, controller model, weights, law, unknown parameters,
//! reference, initial state, duration, integrator and logging. Every key is documented in
//! `docs/scenario.md`; unknown keys are rejected with a suggestion.

use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use optctl_core::{Design, synthesize};
use optctl_ctrl::params::edit_distance;
use optctl_ctrl::{
    AdaptiveLaw, Controller, Monitor, OptimalLaw, Reference, ReferenceModel, Trajectory, Waypoints,
};
use optctl_dyn::{
    CoriolisVariant, LinearInParameters, Model, TwoLinkArm, TwoLinkParams, UrdfDynamics,
};
use serde::Deserialize;

use crate::closed_loop::ClosedLoop;
use crate::dopri5::Tolerances;
use crate::error::SimError;
use crate::simulate::{Integrator, SimOptions, num, validate};

/// The paper's Fig. 3 example (known parameters, law 59), embedded.
pub const PAPER_FIG3: &str = include_str!("../scenarios/paper-fig3.toml");
/// The paper's Fig. 4 example (adaptive, theta = m2), embedded.
pub const PAPER_FIG4: &str = include_str!("../scenarios/paper-fig4.toml");

/// A scenario file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name used in titles.
    #[serde(default = "default_name")]
    pub name: String,
    /// Simulated time [s].
    pub duration: f64,
    /// Log samples per second.
    #[serde(default = "default_log_rate")]
    pub log_rate: f64,
    pub plant: ModelSpec,
    #[serde(default)]
    pub controller: ControllerSpec,
    pub weights: Weights,
    #[serde(default)]
    pub reference: ReferenceSpec,
    pub initial: Initial,
    #[serde(default)]
    pub integrator: IntegratorSpec,
}

fn default_name() -> String {
    "scenario".into()
}
fn default_log_rate() -> f64 {
    100.0
}

/// A model: the paper's analytic arm or a URDF, optionally with changed parameters.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// "paper-two-link" or "urdf".
    pub model: String,
    /// paper-two-link: "paper" (C = 1/2 Mdot, as printed) or "exact".
    #[serde(default)]
    pub coriolis: Option<String>,
    /// paper-two-link constants (defaults: the paper's m1 = 1, m2 = 10, l1 = l2 = 1).
    #[serde(default)]
    pub m1: Option<f64>,
    #[serde(default)]
    pub m2: Option<f64>,
    #[serde(default)]
    pub l1: Option<f64>,
    #[serde(default)]
    pub l2: Option<f64>,
    /// urdf: path, relative to the scenario file.
    #[serde(default)]
    pub urdf: Option<String>,
    /// Gravity in the root frame [m/s^2] (urdf; default [0, 0, -9.81]).
    #[serde(default)]
    pub gravity: Option<[f64; 3]>,
    /// Multiply parameters (names or body names) by factors.
    #[serde(default)]
    pub scale: std::collections::BTreeMap<String, f64>,
    /// Point-mass payloads rigidly attached to bodies.
    #[serde(default)]
    pub payload: Vec<Payload>,
}

/// A point mass `mass` at `com` (body joint frame) added to `body`.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Payload {
    pub body: String,
    pub mass: f64,
    #[serde(default)]
    pub com: [f64; 3],
}

/// The control law and its model.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ControllerSpec {
    /// "optimal" (eq 36/37, default) or "adaptive" (eqs 48-49).
    #[serde(default)]
    pub law: Option<String>,
    /// The controller's model; the plant's when absent.
    #[serde(default)]
    pub model: Option<ModelSpec>,
    /// Unknown parameters (names like `panda_link7.m`, or body names for all 10).
    #[serde(default)]
    pub unknown: Vec<String>,
    /// K_theta: a number (times I), a diagonal, or a full matrix.
    #[serde(default)]
    pub k_theta: Option<MatrixSpec>,
    /// Initial estimates; the controller model's values when absent.
    #[serde(default)]
    pub thetahat0: Option<Vec<f64>>,
}

/// A matrix written as a number (times I), a diagonal, or rows.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum MatrixSpec {
    Scalar(f64),
    Diagonal(Vec<f64>),
    Rows(Vec<Vec<f64>>),
}

impl MatrixSpec {
    /// The n x n matrix, or an error naming `what`.
    pub fn to_matrix(&self, n: usize, what: &str) -> Result<DMatrix<f64>, String> {
        match self {
            MatrixSpec::Scalar(s) => Ok(DMatrix::identity(n, n) * *s),
            MatrixSpec::Diagonal(d) if d.len() == n => Ok(DMatrix::from_diagonal(
                &nalgebra::DVector::from_column_slice(d),
            )),
            MatrixSpec::Diagonal(d) => Err(format!(
                "{what}: a diagonal of {} values, expected {n}",
                d.len()
            )),
            MatrixSpec::Rows(rows) => {
                if rows.len() != n || rows.iter().any(|r| r.len() != n) {
                    return Err(format!("{what}: expected {n} rows of {n} values"));
                }
                Ok(DMatrix::from_fn(n, n, |i, j| rows[i][j]))
            }
        }
    }
}

/// Weights Q (2n x 2n), R (n x n), optional S (n x 2n) of eqs (16), (29).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Weights {
    #[serde(rename = "Q")]
    pub q: MatrixSpec,
    #[serde(rename = "R")]
    pub r: MatrixSpec,
    #[serde(rename = "S", default)]
    pub s: Option<Vec<Vec<f64>>>,
}

/// The reference trajectory.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct ReferenceSpec {
    /// "hold" (default: q_r = q, zero when absent), "step", "sine", "quintic",
    /// "waypoints" or "model" (eq 4 driven by a step).
    #[serde(rename = "type", default)]
    pub kind: Option<String>,
    #[serde(default)]
    pub q: Option<Vec<f64>>,
    #[serde(default)]
    pub t_step: Option<f64>,
    #[serde(default)]
    pub before: Option<Vec<f64>>,
    #[serde(default)]
    pub after: Option<Vec<f64>>,
    #[serde(default)]
    pub offset: Option<Vec<f64>>,
    #[serde(default)]
    pub amplitude: Option<Vec<f64>>,
    #[serde(default)]
    pub freq_hz: Option<Vec<f64>>,
    #[serde(default)]
    pub phase: Option<Vec<f64>>,
    #[serde(default)]
    pub q0: Option<Vec<f64>>,
    #[serde(default)]
    pub q1: Option<Vec<f64>>,
    #[serde(default)]
    pub t0: Option<f64>,
    #[serde(default)]
    pub t1: Option<f64>,
    /// waypoints: CSV path relative to the scenario file.
    #[serde(default)]
    pub file: Option<String>,
    /// model: gains of eq (4).
    #[serde(rename = "K_d", default)]
    pub kd: Option<MatrixSpec>,
    #[serde(rename = "K_p", default)]
    pub kp: Option<MatrixSpec>,
    #[serde(rename = "K_r", default)]
    pub kr: Option<MatrixSpec>,
    /// model: the step input r (after t_step; zero before).
    #[serde(default)]
    pub r: Option<Vec<f64>>,
}

/// Initial state.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Initial {
    pub q: Vec<f64>,
    #[serde(default)]
    pub qd: Option<Vec<f64>>,
}

/// Integration settings.
#[derive(Debug, Clone, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct IntegratorSpec {
    /// "dopri5" (default) or "rk4".
    #[serde(default)]
    pub method: Option<String>,
    #[serde(default)]
    pub rtol: Option<f64>,
    #[serde(default)]
    pub atol: Option<f64>,
    #[serde(default)]
    pub h_max: Option<f64>,
    /// rk4 step [s].
    #[serde(default)]
    pub h: Option<f64>,
    /// Sampled-data mode: controller rate [Hz] with zero-order hold.
    #[serde(default)]
    pub control_rate: Option<f64>,
    /// Clip torques to the URDF effort limits.
    #[serde(default)]
    pub torque_limits: bool,
    /// Step budget.
    #[serde(default)]
    pub max_steps: Option<usize>,
}

/// A scenario ready to run.
pub struct Prepared {
    pub name: String,
    pub closed_loop: ClosedLoop,
    pub x0: Vec<f64>,
    pub options: SimOptions,
    pub design: Design,
    pub joint_names: Vec<String>,
    pub theta_names: Vec<String>,
    pub prismatic: Vec<bool>,
    pub adaptive: bool,
}

fn suggest_key(msg: &str) -> String {
    // serde: "unknown field `foo`, expected one of `a`, `b`"
    let Some(start) = msg.find("unknown field `") else {
        return String::new();
    };
    let rest = &msg[start + 15..];
    let Some(end) = rest.find('`') else {
        return String::new();
    };
    let key = &rest[..end];
    let candidates: Vec<&str> = rest[end..].split('`').skip(2).step_by(2).collect();
    let best = candidates.iter().min_by_key(|c| edit_distance(key, c));
    match best {
        Some(b) if edit_distance(key, b) <= 3 => format!(" (did you mean `{b}`?)"),
        _ => String::new(),
    }
}

impl Scenario {
    /// Parses TOML text; `file` names the source in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, SimError> {
        toml::from_str(text).map_err(|e| {
            let msg = e.to_string();
            SimError::Scenario {
                file: file.into(),
                reason: format!("{}{}", msg.trim_end(), suggest_key(&msg)),
            }
        })
    }

    /// Reads and parses a scenario file.
    pub fn from_file(path: &Path) -> Result<Self, SimError> {
        let text = std::fs::read_to_string(path).map_err(|source| SimError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Self::parse(&text, &path.display().to_string())
    }
}

type BoxModel = Box<dyn LinearInParameters + Send>;

struct BuiltModel {
    model: BoxModel,
    limits: Vec<f64>,
    prismatic: Vec<bool>,
}

fn build_model(
    spec: &ModelSpec,
    base: &Path,
    file: &str,
    what: &str,
) -> Result<BuiltModel, SimError> {
    let bad = |reason: String| SimError::Scenario {
        file: file.into(),
        reason: format!("{what}: {reason}"),
    };
    match spec.model.as_str() {
        "paper-two-link" => {
            if spec.urdf.is_some() || spec.gravity.is_some() {
                return Err(bad(
                    "`urdf` and `gravity` apply to model = \"urdf\" only".into()
                ));
            }
            let variant = match spec.coriolis.as_deref().unwrap_or("paper") {
                "paper" => CoriolisVariant::PaperHalfMdot,
                "exact" => CoriolisVariant::Exact,
                other => {
                    return Err(bad(format!(
                        "coriolis = \"{other}\": expected \"paper\" or \"exact\""
                    )));
                }
            };
            let d = TwoLinkParams::paper();
            let mut p = TwoLinkParams {
                m1: spec.m1.unwrap_or(d.m1),
                m2: spec.m2.unwrap_or(d.m2),
                l1: spec.l1.unwrap_or(d.l1),
                l2: spec.l2.unwrap_or(d.l2),
                g: d.g,
            };
            for (k, f) in &spec.scale {
                match k.as_str() {
                    "link1.m" | "link1" => p.m1 *= f,
                    "link2.m" | "link2" => p.m2 *= f,
                    other => {
                        return Err(bad(format!(
                            "scale: unknown parameter '{other}' (link1.m, link2.m)"
                        )));
                    }
                }
            }
            for pl in &spec.payload {
                // A point mass at the tip of a link adds to that link's point mass.
                match pl.body.as_str() {
                    "link1" => p.m1 += pl.mass,
                    "link2" => p.m2 += pl.mass,
                    other => {
                        return Err(bad(format!(
                            "payload: unknown body '{other}' (link1, link2)"
                        )));
                    }
                }
            }
            for (name, v) in [("m1", p.m1), ("m2", p.m2), ("l1", p.l1), ("l2", p.l2)] {
                if !(v > 0.0 && v.is_finite()) {
                    return Err(bad(format!("{name} = {v} must be positive and finite")));
                }
            }
            Ok(BuiltModel {
                model: Box::new(TwoLinkArm::new(p, variant)),
                limits: vec![f64::INFINITY; 2],
                prismatic: vec![false; 2],
            })
        }
        "urdf" => {
            if spec.coriolis.is_some()
                || spec.m1.is_some()
                || spec.m2.is_some()
                || spec.l1.is_some()
                || spec.l2.is_some()
            {
                return Err(bad(
                    "`coriolis`, `m1`, `m2`, `l1`, `l2` apply to model = \"paper-two-link\" only"
                        .into(),
                ));
            }
            let rel = spec
                .urdf
                .as_ref()
                .ok_or_else(|| bad("model = \"urdf\" needs `urdf = \"path\"`".into()))?;
            let path: PathBuf = base.join(rel);
            let mut model = Model::from_urdf_file(&path).map_err(|e| bad(e.to_string()))?;
            if let Some(g) = spec.gravity {
                if g.iter().any(|x| !x.is_finite()) {
                    return Err(bad("gravity must be finite".into()));
                }
                model = model.with_gravity(g);
            }
            let mut theta = model.params();
            let names = model.param_names().to_vec();
            let bodies = model.body_names().to_vec();
            for (k, f) in &spec.scale {
                let idx = optctl_ctrl::select_parameters(std::slice::from_ref(k), &names, &bodies)
                    .map_err(|e| bad(format!("scale: {e}")))?;
                for i in idx {
                    theta[i] *= f;
                }
            }
            for pl in &spec.payload {
                let b = bodies.iter().position(|b| b == &pl.body).ok_or_else(|| {
                    bad(format!(
                        "payload: unknown body '{}' (bodies: {})",
                        pl.body,
                        bodies.join(", ")
                    ))
                })?;
                let (m, c) = (pl.mass, pl.com);
                let t = &mut theta[10 * b..10 * b + 10];
                // Point mass m at c: [m, m c, m (|c|^2 I - c c')] about the joint origin.
                t[0] += m;
                t[1] += m * c[0];
                t[2] += m * c[1];
                t[3] += m * c[2];
                t[4] += m * (c[1] * c[1] + c[2] * c[2]);
                t[5] -= m * c[0] * c[1];
                t[6] += m * (c[0] * c[0] + c[2] * c[2]);
                t[7] -= m * c[0] * c[2];
                t[8] -= m * c[1] * c[2];
                t[9] += m * (c[0] * c[0] + c[1] * c[1]);
            }
            if !spec.scale.is_empty() || !spec.payload.is_empty() {
                model = model.with_params(&theta).map_err(|e| bad(e.to_string()))?;
            }
            let n = model.dof();
            let limits: Vec<f64> = (0..n)
                .map(|i| {
                    let e = model.limits(i).effort;
                    if e > 0.0 { e } else { f64::INFINITY }
                })
                .collect();
            let prismatic: Vec<bool> = (0..n).map(|i| model.is_prismatic(i)).collect();
            Ok(BuiltModel {
                model: Box::new(UrdfDynamics::new(model)),
                limits,
                prismatic,
            })
        }
        other => Err(bad(format!(
            "model = \"{other}\": expected \"paper-two-link\" or \"urdf\""
        ))),
    }
}

fn need<T: Clone>(v: &Option<T>, key: &str, kind: &str, file: &str) -> Result<T, SimError> {
    v.clone().ok_or_else(|| SimError::Scenario {
        file: file.into(),
        reason: format!("reference type = \"{kind}\" needs `{key}`"),
    })
}

fn build_reference(
    spec: &ReferenceSpec,
    n: usize,
    base: &Path,
    file: &str,
) -> Result<Box<dyn Reference>, SimError> {
    let kind = spec.kind.as_deref().unwrap_or("hold");
    let wrap = |e: optctl_ctrl::CtrlError| SimError::Scenario {
        file: file.into(),
        reason: format!("reference: {e}"),
    };
    let traj = match kind {
        "hold" => Trajectory::Hold {
            q: spec.q.clone().unwrap_or(vec![0.0; n]),
        },
        "step" => Trajectory::Step {
            t_step: spec.t_step.unwrap_or(0.0),
            before: spec.before.clone().unwrap_or(vec![0.0; n]),
            after: need(&spec.after, "after", kind, file)?,
        },
        "sine" => Trajectory::Sine {
            offset: spec.offset.clone().unwrap_or(vec![0.0; n]),
            amplitude: need(&spec.amplitude, "amplitude", kind, file)?,
            freq_hz: need(&spec.freq_hz, "freq_hz", kind, file)?,
            phase: spec.phase.clone().unwrap_or(vec![0.0; n]),
        },
        "quintic" => Trajectory::Quintic {
            q0: need(&spec.q0, "q0", kind, file)?,
            q1: need(&spec.q1, "q1", kind, file)?,
            t0: spec.t0.unwrap_or(0.0),
            t1: need(&spec.t1, "t1", kind, file)?,
        },
        "waypoints" => {
            let rel = need(&spec.file, "file", kind, file)?;
            let path = base.join(&rel);
            let text = std::fs::read_to_string(&path).map_err(|e| SimError::Scenario {
                file: file.into(),
                reason: format!("reference.file: cannot read {}: {e}", path.display()),
            })?;
            let w = Waypoints::from_csv(&text, &path.display().to_string()).map_err(wrap)?;
            if w_dof(&w) != n {
                return Err(SimError::Scenario {
                    file: file.into(),
                    reason: format!(
                        "reference: waypoints have {} joints, the plant {n}",
                        w_dof(&w)
                    ),
                });
            }
            return Ok(Box::new(w));
        }
        "model" => {
            let m = |s: &Option<MatrixSpec>, key: &str| -> Result<DMatrix<f64>, SimError> {
                need(s, key, kind, file)?
                    .to_matrix(n, key)
                    .map_err(|reason| SimError::Scenario {
                        file: file.into(),
                        reason: format!("reference: {reason}"),
                    })
            };
            let (kd, kp) = (m(&spec.kd, "K_d")?, m(&spec.kp, "K_p")?);
            let kr = match &spec.kr {
                Some(_) => m(&spec.kr, "K_r")?,
                None => kp.clone(),
            };
            let r = Trajectory::Step {
                t_step: spec.t_step.unwrap_or(0.0),
                before: spec.before.clone().unwrap_or(vec![0.0; n]),
                after: need(&spec.r, "r", kind, file)?,
            };
            r.validate().map_err(wrap)?;
            let q0 = spec.q.clone().unwrap_or(vec![0.0; n]);
            let rm =
                ReferenceModel::new(kd, kp, kr, Box::new(r), q0, vec![0.0; n]).map_err(wrap)?;
            return Ok(Box::new(rm));
        }
        other => {
            return Err(SimError::Scenario {
                file: file.into(),
                reason: format!(
                    "reference type = \"{other}\": expected hold, step, sine, quintic, waypoints or model"
                ),
            });
        }
    };
    traj.validate().map_err(wrap)?;
    if traj.dof() != n {
        return Err(SimError::Scenario {
            file: file.into(),
            reason: format!("reference has {} joints, the plant {n}", traj.dof()),
        });
    }
    Ok(Box::new(traj))
}

fn w_dof(w: &Waypoints) -> usize {
    w.dof()
}

impl Scenario {
    /// Builds plant, controller, reference, monitors and options. `base` is the folder
    /// relative paths are resolved against, `file` names the scenario in errors.
    pub fn prepare(&self, base: &Path, file: &str) -> Result<Prepared, SimError> {
        let bad = |reason: String| SimError::Scenario {
            file: file.into(),
            reason,
        };
        let plant = build_model(&self.plant, base, file, "plant")?;
        let n = plant.model.dof();
        let ctrl_spec = self.controller.model.as_ref().unwrap_or(&self.plant);
        let cmodel = build_model(ctrl_spec, base, file, "controller.model")?;
        if cmodel.model.dof() != n {
            return Err(bad(format!(
                "controller model has {} joints, the plant {n}",
                cmodel.model.dof()
            )));
        }
        let q = self.weights.q.to_matrix(2 * n, "weights.Q").map_err(bad)?;
        let r = self.weights.r.to_matrix(n, "weights.R").map_err(bad)?;
        let s = match &self.weights.s {
            None => None,
            Some(rows) => {
                if rows.len() != n || rows.iter().any(|row| row.len() != 2 * n) {
                    return Err(bad(format!(
                        "weights.S: expected {n} rows of {} values",
                        2 * n
                    )));
                }
                Some(DMatrix::from_fn(n, 2 * n, |i, j| rows[i][j]))
            }
        };
        let design = synthesize(&q, &r, s.as_ref()).map_err(|e| bad(format!("weights: {e}")))?;
        let law = self.controller.law.as_deref().unwrap_or("optimal");
        let plant_names = plant.model.param_names().to_vec();
        let plant_theta = plant.model.params().to_vec();
        let (controller, ktheta, theta_true, th0, theta_names): (Box<dyn Controller>, _, _, _, _) =
            match law {
                "optimal" => {
                    if !self.controller.unknown.is_empty()
                        || self.controller.k_theta.is_some()
                        || self.controller.thetahat0.is_some()
                    {
                        return Err(bad(
                            "controller: `unknown`, `k_theta`, `thetahat0` need law = \"adaptive\""
                                .into(),
                        ));
                    }
                    let c = OptimalLaw::new(&design, cmodel.model)
                        .map_err(|e| bad(format!("controller: {e}")))?;
                    (
                        Box::new(c) as Box<dyn Controller>,
                        None,
                        vec![],
                        vec![],
                        vec![],
                    )
                }
                "adaptive" => {
                    if self.controller.unknown.is_empty() {
                        return Err(bad(
                            "controller: law = \"adaptive\" needs a non-empty `unknown` list"
                                .into(),
                        ));
                    }
                    let cnames = cmodel.model.param_names().to_vec();
                    let ctheta = cmodel.model.params().to_vec();
                    let idx = optctl_ctrl::select_parameters(
                        &self.controller.unknown,
                        &cnames,
                        cmodel.model.body_names(),
                    )
                    .map_err(|e| bad(format!("controller.unknown: {e}")))?;
                    let p = idx.len();
                    let kt = self
                        .controller
                        .k_theta
                        .as_ref()
                        .ok_or_else(
                            || bad("controller: law = \"adaptive\" needs `k_theta`".into()),
                        )?
                        .to_matrix(p, "controller.k_theta")
                        .map_err(bad)?;
                    let names: Vec<String> = idx.iter().map(|&i| cnames[i].clone()).collect();
                    let truth = names
                    .iter()
                    .map(|nm| {
                        plant_names.iter().position(|p| p == nm).map(|i| plant_theta[i]).ok_or_else(|| {
                            bad(format!("controller.unknown: parameter '{nm}' does not exist in the plant model"))
                        })
                    })
                    .collect::<Result<Vec<f64>, _>>()?;
                    let th0 = match &self.controller.thetahat0 {
                        Some(v) if v.len() == p => v.clone(),
                        Some(v) => {
                            return Err(bad(format!(
                                "controller.thetahat0: {} values for {p} unknown parameters",
                                v.len()
                            )));
                        }
                        None => idx.iter().map(|&i| ctheta[i]).collect(),
                    };
                    if let Some(i) = th0.iter().position(|x| !x.is_finite()) {
                        return Err(bad(format!("controller.thetahat0[{i}] is not finite")));
                    }
                    let c = AdaptiveLaw::new(
                        &design,
                        cmodel.model,
                        &self.controller.unknown,
                        kt.clone(),
                    )
                    .map_err(|e| bad(format!("controller: {e}")))?;
                    (
                        Box::new(c) as Box<dyn Controller>,
                        Some(kt),
                        truth,
                        th0,
                        names,
                    )
                }
                other => {
                    return Err(bad(format!(
                        "controller.law = \"{other}\": expected \"optimal\" or \"adaptive\""
                    )));
                }
            };
        let reference = build_reference(&self.reference, n, base, file)?;
        let joint_names = plant.model.joint_names().to_vec();
        let limits = if self.integrator.torque_limits {
            if plant.limits.iter().any(|l| !l.is_finite()) {
                return Err(bad("integrator.torque_limits = true needs an effort limit on every joint of the plant".into()));
            }
            Some(plant.limits.clone())
        } else {
            None
        };
        let monitor = Monitor::new(&design, ktheta);
        let plant_box: crate::closed_loop::Plant = plant.model;
        let cl = ClosedLoop::new(
            plant_box, controller, reference, monitor, theta_true, limits,
        )?;
        let qd0 = self.initial.qd.clone().unwrap_or(vec![0.0; n]);
        for (name, v) in [("initial.q", &self.initial.q), ("initial.qd", &qd0)] {
            if v.len() != n {
                return Err(bad(format!(
                    "{name}: {} values, the plant has {n} joints",
                    v.len()
                )));
            }
            if let Some(i) = v.iter().position(|x| !x.is_finite()) {
                return Err(bad(format!("{name}[{i}] is not finite")));
            }
        }
        let x0 = cl.initial_state(&self.initial.q, &qd0, &th0)?;
        let it = &self.integrator;
        let integrator = match it.method.as_deref().unwrap_or("dopri5") {
            "dopri5" => {
                let d = Tolerances::default();
                Integrator::Dopri5(Tolerances {
                    rtol: it.rtol.unwrap_or(d.rtol),
                    atol: it.atol.unwrap_or(d.atol),
                    h_max: it.h_max.unwrap_or(d.h_max),
                    h_min: d.h_min,
                    max_steps: it.max_steps.unwrap_or(d.max_steps),
                })
            }
            "rk4" => Integrator::Rk4 {
                h: it
                    .h
                    .ok_or_else(|| bad("integrator.method = \"rk4\" needs `h`".into()))?,
            },
            other => {
                return Err(bad(format!(
                    "integrator.method = \"{other}\": expected \"dopri5\" or \"rk4\""
                )));
            }
        };
        let control_period = match it.control_rate {
            None => None,
            Some(rate) if rate > 0.0 && rate.is_finite() => Some(1.0 / rate),
            Some(rate) => {
                return Err(bad(format!(
                    "integrator.control_rate = {rate} must be positive"
                )));
            }
        };
        let options = SimOptions {
            t_end: self.duration,
            integrator,
            log_rate: self.log_rate,
            control_period,
            blowup: 1e8,
        };
        validate(&options).map_err(|e| bad(e.to_string()))?;
        // Settings that would exhaust the step budget before the run could finish.
        let budget = it.max_steps.unwrap_or(Tolerances::default().max_steps) as f64;
        let least_steps = [
            match options.integrator {
                Integrator::Rk4 { h } => ("integrator.h", Some(h)),
                Integrator::Dopri5(t) => ("integrator.h_max", Some(t.h_max)),
            },
            ("integrator.control_rate", control_period),
        ];
        for (key, step) in least_steps {
            if let Some(step) = step
                && !(self.duration / step <= budget)
            {
                return Err(bad(format!(
                    "{key}: at least {} steps for duration {} s, more than the step budget \
                     max_steps = {}",
                    num(self.duration / step),
                    num(self.duration),
                    num(budget)
                )));
            }
        }
        Ok(Prepared {
            name: self.name.clone(),
            closed_loop: cl,
            x0,
            options,
            design,
            joint_names,
            theta_names,
            prismatic: plant.prismatic,
            adaptive: law == "adaptive",
        })
    }
}
