//! The `[reference]` section, tagged by `type` (default `"hold"`): explicit trajectories
//! q_r(t), spline waypoints from a CSV file, or the reference model (4) driven by a step.
//! Every per-joint vector is a [`PerJoint`]: one number for every joint, or a list.

use std::path::Path;

use optctl_ctrl::{CtrlError, Reference, ReferenceModel, Trajectory, Waypoints};
use serde::{Deserialize, Deserializer};

use super::perturb::PerJoint;
use super::weights::MatrixSpec;
use crate::error::SpecError;

/// The reference trajectory.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
pub enum ReferenceSpec {
    /// q_r = q (zeros when absent).
    Hold {
        /// Held position q_r \[rad or m per joint\].
        #[serde(default)]
        q: Option<PerJoint>,
    },
    /// q_r jumps from `before` (zeros) to `after` at `t_step` (0).
    Step {
        /// Time of the jump \[s\].
        #[serde(default)]
        t_step: f64,
        /// q_r before `t_step`.
        #[serde(default)]
        before: Option<PerJoint>,
        /// q_r from `t_step` on.
        after: PerJoint,
    },
    /// offset + amplitude sin(2 pi f t + phase) per joint.
    Sine {
        /// Per-joint offset (zeros when absent).
        #[serde(default)]
        offset: Option<PerJoint>,
        /// Per-joint amplitude.
        amplitude: PerJoint,
        /// Per-joint frequency f \[Hz\].
        freq_hz: PerJoint,
        /// Per-joint phase \[rad\] (zeros when absent).
        #[serde(default)]
        phase: Option<PerJoint>,
    },
    /// Minimum-jerk move from q0 at t0 (0) to q1 at t1.
    Quintic {
        /// Start position.
        q0: PerJoint,
        /// End position.
        q1: PerJoint,
        /// Start time \[s\].
        #[serde(default)]
        t0: f64,
        /// End time \[s\]; q_r = q1 after it.
        t1: f64,
    },
    /// Clamped cubic spline through the rows `t, q1..qn` of a CSV file (relative to the
    /// scenario file).
    Waypoints {
        /// CSV path, relative to the scenario file.
        file: String,
    },
    /// The reference model (4) driven by a step of r from `before` to `r` at `t_step`,
    /// q_r(0) = `q`.
    Model {
        /// K_d of (4) (n x n), the velocity gain.
        #[serde(rename = "K_d")]
        kd: MatrixSpec,
        /// K_p of (4) (n x n), the position gain.
        #[serde(rename = "K_p")]
        kp: MatrixSpec,
        /// K_r of (4), the input gain; K_p when absent.
        #[serde(rename = "K_r", default)]
        kr: Option<MatrixSpec>,
        /// Reference signal r of (4) after the step.
        r: PerJoint,
        /// Time of the step of r \[s\].
        #[serde(default)]
        t_step: f64,
        /// r before `t_step` (zeros when absent).
        #[serde(default)]
        before: Option<PerJoint>,
        /// Initial q_r(0) of the model (zeros when absent); qdot_r(0) = 0.
        #[serde(default)]
        q: Option<PerJoint>,
    },
}

impl Default for ReferenceSpec {
    fn default() -> Self {
        ReferenceSpec::Hold { q: None }
    }
}

/// `[reference]` with `type` defaulting to `"hold"`.
pub(crate) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<ReferenceSpec, D::Error> {
    super::tagged::with_default_tag(d, "type", "hold")
}

/// The n values of `key`, finite.
fn each(v: &PerJoint, n: usize, key: &str) -> Result<Vec<f64>, SpecError> {
    v.resolve(n, key, false)
}

/// The n values of `key`, zeros when absent.
fn or_zeros(v: &Option<PerJoint>, n: usize, key: &str) -> Result<Vec<f64>, SpecError> {
    v.as_ref().map_or(Ok(vec![0.0; n]), |v| each(v, n, key))
}

fn wrap(e: CtrlError) -> SpecError {
    SpecError::new("", e.to_string())
}

impl ReferenceSpec {
    /// The explicit trajectory (hold, step, sine, quintic) for `n` joints, validated;
    /// `None` for the waypoint and reference-model kinds.
    pub fn trajectory(&self, n: usize) -> Result<Option<Trajectory>, SpecError> {
        let traj = match self {
            ReferenceSpec::Hold { q } => Trajectory::Hold {
                q: or_zeros(q, n, "q")?,
            },
            ReferenceSpec::Step {
                t_step,
                before,
                after,
            } => Trajectory::Step {
                t_step: *t_step,
                before: or_zeros(before, n, "before")?,
                after: each(after, n, "after")?,
            },
            ReferenceSpec::Sine {
                offset,
                amplitude,
                freq_hz,
                phase,
            } => Trajectory::Sine {
                offset: or_zeros(offset, n, "offset")?,
                amplitude: each(amplitude, n, "amplitude")?,
                freq_hz: each(freq_hz, n, "freq_hz")?,
                phase: or_zeros(phase, n, "phase")?,
            },
            ReferenceSpec::Quintic { q0, q1, t0, t1 } => Trajectory::Quintic {
                q0: each(q0, n, "q0")?,
                q1: each(q1, n, "q1")?,
                t0: *t0,
                t1: *t1,
            },
            ReferenceSpec::Waypoints { .. } | ReferenceSpec::Model { .. } => return Ok(None),
        };
        traj.validate().map_err(wrap)?;
        if traj.dof() != n {
            return Err(SpecError::new(
                "",
                format!("{} joints, the plant {n}", traj.dof()),
            ));
        }
        Ok(Some(traj))
    }

    /// The reference for `n` joints; the waypoint file resolves against `base`. Errors
    /// name the key relative to `[reference]`.
    pub fn build(&self, n: usize, base: &Path) -> Result<Box<dyn Reference>, SpecError> {
        match self {
            ReferenceSpec::Waypoints { file } => {
                let path = base.join(file);
                let text = std::fs::read_to_string(&path).map_err(|e| {
                    SpecError::new("file", format!("cannot read {}: {e}", path.display()))
                })?;
                let w = Waypoints::from_csv(&text, &path.display().to_string()).map_err(wrap)?;
                if w.dof() != n {
                    return Err(SpecError::new(
                        "",
                        format!("waypoints have {} joints, the plant {n}", w.dof()),
                    ));
                }
                Ok(Box::new(w))
            }
            ReferenceSpec::Model {
                kd,
                kp,
                kr,
                r,
                t_step,
                before,
                q,
            } => {
                let m = |s: &MatrixSpec, key: &str| {
                    s.to_matrix(n, key)
                        .map_err(|reason| SpecError::new("", reason))
                };
                let (kd, kp) = (m(kd, "K_d")?, m(kp, "K_p")?);
                let kr = match kr {
                    Some(kr) => m(kr, "K_r")?,
                    None => kp.clone(),
                };
                let r = Trajectory::Step {
                    t_step: *t_step,
                    before: or_zeros(before, n, "before")?,
                    after: each(r, n, "r")?,
                };
                r.validate().map_err(wrap)?;
                let q0 = or_zeros(q, n, "q")?;
                let rm =
                    ReferenceModel::new(kd, kp, kr, Box::new(r), q0, vec![0.0; n]).map_err(wrap)?;
                Ok(Box::new(rm))
            }
            _ => self
                .trajectory(n)?
                .map(|t| Box::new(t) as Box<dyn Reference>)
                .ok_or_else(|| SpecError::new("type", "not an explicit trajectory")),
        }
    }
}
