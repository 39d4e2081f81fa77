//! The perturbation sections: `[noise]` (sensor noise, encoder quantization and the
//! velocity estimate), `integrator.delay_steps`, `[disturbance]` (an additive torque) and
//! `initial.q_offset`, resolved into the [`Perturbation`] of the sampled-data loop.

use serde::Deserialize;

use super::Scenario;
use crate::error::SpecError;
use crate::perturb::{DisturbanceModel, Perturbation, SensorModel};

/// One number for every joint, or one per joint.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum PerJoint {
    /// The same value for all joints.
    All(f64),
    /// One value per joint.
    Each(Vec<f64>),
}

impl PerJoint {
    /// The n values; `key` names the entry in errors. Each must be finite and >= 0 when
    /// `nonnegative`.
    pub fn resolve(&self, n: usize, key: &str, nonnegative: bool) -> Result<Vec<f64>, SpecError> {
        let v = match self {
            PerJoint::All(x) => vec![*x; n],
            PerJoint::Each(v) if v.len() == n => v.clone(),
            PerJoint::Each(v) => {
                return Err(SpecError::new(
                    key,
                    format!("{} values, the plant has {n} joints", v.len()),
                ));
            }
        };
        if let Some(i) = v
            .iter()
            .position(|x| !x.is_finite() || (nonnegative && *x < 0.0))
        {
            let what = if nonnegative {
                "not a finite number >= 0"
            } else {
                "not finite"
            };
            return Err(SpecError::new(format!("{key}[{i}]"), what));
        }
        Ok(v)
    }
}

/// `[noise]`: Gaussian sensor noise and encoder resolution, sampled at the control rate.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseSpec {
    /// Standard deviation of the position noise \[rad or m\].
    #[serde(default)]
    pub q_std: Option<PerJoint>,
    /// Standard deviation of the velocity noise \[rad/s or m/s\] (not with `q_quantum`).
    #[serde(default)]
    pub qd_std: Option<PerJoint>,
    /// Encoder resolution \[rad or m\]; qd is then the filtered difference of q.
    #[serde(default)]
    pub q_quantum: Option<PerJoint>,
    /// Cut-off of the velocity estimate's first-order low-pass \[Hz\].
    #[serde(default)]
    pub velocity_filter_hz: Option<f64>,
    /// Seed of the noise stream.
    #[serde(default)]
    pub seed: u64,
}

/// `[disturbance]`, tagged by `type`: an additive torque held at the control rate.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
pub enum DisturbanceSpec {
    /// A constant torque.
    Constant {
        /// Torque \[N m or N\].
        tau: PerJoint,
    },
    /// `amplitude sin(2 pi freq_hz t + phase)`.
    Sine {
        /// Amplitude \[N m or N\].
        amplitude: PerJoint,
        /// Frequency \[Hz\].
        freq_hz: PerJoint,
        /// Phase \[rad\] (zeros when absent).
        #[serde(default)]
        phase: Option<PerJoint>,
    },
    /// Gaussian noise of standard deviation `std` through a first-order low-pass.
    Noise {
        /// Stationary standard deviation \[N m or N\].
        std: PerJoint,
        /// Cut-off \[Hz\].
        bandwidth_hz: f64,
        /// Seed of the disturbance stream.
        #[serde(default)]
        seed: u64,
    },
}

impl DisturbanceSpec {
    fn model(&self, n: usize) -> Result<(DisturbanceModel, u64), SpecError> {
        let k = |s: &str| format!("disturbance.{s}");
        Ok(match self {
            DisturbanceSpec::Constant { tau } => (
                DisturbanceModel::Constant(tau.resolve(n, &k("tau"), false)?),
                0,
            ),
            DisturbanceSpec::Sine {
                amplitude,
                freq_hz,
                phase,
            } => (
                DisturbanceModel::Sine {
                    amplitude: amplitude.resolve(n, &k("amplitude"), false)?,
                    freq_hz: freq_hz.resolve(n, &k("freq_hz"), false)?,
                    phase: match phase {
                        Some(p) => p.resolve(n, &k("phase"), false)?,
                        None => vec![0.0; n],
                    },
                },
                0,
            ),
            DisturbanceSpec::Noise {
                std,
                bandwidth_hz,
                seed,
            } => {
                if !(*bandwidth_hz > 0.0 && bandwidth_hz.is_finite()) {
                    return Err(SpecError::new(
                        k("bandwidth_hz"),
                        "must be a positive number of Hz",
                    ));
                }
                (
                    DisturbanceModel::Noise {
                        std: std.resolve(n, &k("std"), true)?,
                        bandwidth_hz: *bandwidth_hz,
                    },
                    *seed,
                )
            }
        })
    }
}

impl Scenario {
    /// The perturbations of an `n`-joint run, None when the scenario has none. Noise, delay
    /// and disturbance act at the control samples, so they need `integrator.control_rate`.
    pub fn perturbation(&self, n: usize) -> Result<Option<Perturbation>, SpecError> {
        let delay = self.integrator.delay_steps;
        if self.noise.is_none() && self.disturbance.is_none() && delay == 0 {
            return Ok(None);
        }
        let Some(period) = self.integrator.control_period()? else {
            let key = if self.noise.is_some() {
                "noise"
            } else if delay > 0 {
                "integrator.delay_steps"
            } else {
                "disturbance"
            };
            return Err(SpecError::new(
                key,
                "acts at the control samples: set integrator.control_rate",
            ));
        };
        let mut sensor = SensorModel {
            delay_steps: delay,
            ..SensorModel::default()
        };
        let mut seed = 0;
        if let Some(noise) = &self.noise {
            let get = |v: &Option<PerJoint>, key: &str| -> Result<Vec<f64>, SpecError> {
                v.as_ref()
                    .map_or(Ok(Vec::new()), |v| v.resolve(n, key, true))
            };
            sensor.q_std = get(&noise.q_std, "noise.q_std")?;
            sensor.qd_std = get(&noise.qd_std, "noise.qd_std")?;
            sensor.q_quantum = get(&noise.q_quantum, "noise.q_quantum")?;
            if !sensor.q_quantum.is_empty() && sensor.qd_std.iter().any(|s| *s > 0.0) {
                return Err(SpecError::new(
                    "noise.qd_std",
                    "with q_quantum the velocity is estimated from q: drop qd_std",
                ));
            }
            if let Some(f) = noise.velocity_filter_hz {
                if !(f > 0.0 && f.is_finite()) {
                    return Err(SpecError::new(
                        "noise.velocity_filter_hz",
                        "must be a positive number of Hz",
                    ));
                }
                if sensor.q_quantum.is_empty() {
                    return Err(SpecError::new(
                        "noise.velocity_filter_hz",
                        "filters the velocity estimated from a quantized q: set q_quantum",
                    ));
                }
            }
            sensor.velocity_filter_hz = noise.velocity_filter_hz;
            seed = noise.seed;
        }
        let (disturbance, dseed) = match &self.disturbance {
            Some(d) => {
                let (m, s) = d.model(n)?;
                (Some(m), s)
            }
            None => (None, 0),
        };
        Ok(Some(Perturbation::new(
            n,
            period,
            sensor,
            disturbance,
            (seed, dseed),
        )))
    }

    /// q(0) of the plant: `initial.q` plus `initial.q_offset`.
    pub fn plant_q0(&self, n: usize) -> Result<Vec<f64>, SpecError> {
        let mut q = self.initial.q.resolve(n, "initial.q", false)?;
        if let Some(off) = &self.initial.q_offset {
            let off = off.resolve(n, "initial.q_offset", false)?;
            for (a, b) in q.iter_mut().zip(off) {
                *a += b;
            }
        }
        Ok(q)
    }
}
