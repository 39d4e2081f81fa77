//! The `[integrator]` section: method (automatic, Dormand-Prince 5(4), Radau IIA or
//! fixed-step RK4), tolerances,
//! the sampled-data controller rate, torque limits and the step budget; and the run
//! settings built from it, refused when they would exhaust the step budget.

use serde::Deserialize;

use crate::dopri5::Tolerances;
use crate::error::SpecError;
use crate::simulate::{Integrator, SimOptions, num, validate};

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Dormand-Prince 5(4), switching to Radau IIA once the loop is detected stiff.
    #[default]
    Auto,
    /// Adaptive Dormand-Prince 5(4) with dense output.
    Dopri5,
    /// Implicit Radau IIA of order 5 with dense output (stiff loops).
    Radau5,
    /// Classical RK4 with a fixed step `h`.
    Rk4,
}

impl Method {
    /// The scenario spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::Dopri5 => "dopri5",
            Method::Radau5 => "radau5",
            Method::Rk4 => "rk4",
        }
    }
}

/// Integration settings.
#[derive(Debug, Clone, Deserialize, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct IntegratorSpec {
    /// "auto" (default), "dopri5", "radau5" or "rk4".
    #[serde(default)]
    pub method: Method,
    /// Tolerances and largest step of the adaptive methods (defaults of [`Tolerances`]).
    /// Relative tolerance (default 1e-9).
    #[serde(default)]
    pub rtol: Option<f64>,
    /// Absolute tolerance (default 1e-12).
    #[serde(default)]
    pub atol: Option<f64>,
    /// Largest step of the adaptive methods \[s\] (default 0.1).
    #[serde(default)]
    pub h_max: Option<f64>,
    /// rk4 step \[s\].
    #[serde(default)]
    pub h: Option<f64>,
    /// Sampled-data mode: controller rate \[Hz\] with zero-order hold.
    #[serde(default)]
    pub control_rate: Option<f64>,
    /// Clip torques to the URDF effort limits.
    #[serde(default)]
    pub torque_limits: bool,
    /// Step budget.
    #[serde(default)]
    pub max_steps: Option<usize>,
    /// Measurement delay in whole control periods (needs `control_rate`).
    #[serde(default)]
    pub delay_steps: usize,
}

impl IntegratorSpec {
    /// The method with its settings. A key of the other kind of method is an error naming
    /// it, the method and the keys that method takes: `h` belongs to `"rk4"`, `rtol`,
    /// `atol`, `h_max` to the adaptive methods.
    pub fn integrator(&self) -> Result<Integrator, SpecError> {
        let adaptive = [
            ("rtol", self.rtol),
            ("atol", self.atol),
            ("h_max", self.h_max),
        ];
        let foreign = match self.method {
            Method::Rk4 => adaptive.iter().find(|(_, v)| v.is_some()).map(|(k, _)| {
                (
                    *k,
                    "h",
                    "of the adaptive methods \"auto\", \"dopri5\", \"radau5\"",
                )
            }),
            _ => self
                .h
                .map(|_| ("h", "rtol, atol, h_max", "of method = \"rk4\"")),
        };
        if let Some((key, takes, owner)) = foreign {
            return Err(SpecError::new(
                format!("integrator.{key}"),
                format!(
                    "not a key of method = \"{}\", which takes {takes} (and the common keys); \
                     {key} is a key {owner}",
                    self.method.as_str()
                ),
            ));
        }
        let d = Tolerances::default();
        let tol = Tolerances {
            rtol: self.rtol.unwrap_or(d.rtol),
            atol: self.atol.unwrap_or(d.atol),
            h_max: self.h_max.unwrap_or(d.h_max),
            h_min: d.h_min,
            max_steps: self.max_steps.unwrap_or(d.max_steps),
        };
        match self.method {
            Method::Auto => Ok(Integrator::Auto(tol)),
            Method::Dopri5 => Ok(Integrator::Dopri5(tol)),
            Method::Radau5 => Ok(Integrator::Radau5(tol)),
            Method::Rk4 => {
                let h = self
                    .h
                    .ok_or_else(|| SpecError::new("integrator.method", "\"rk4\" needs `h`"))?;
                Ok(Integrator::Rk4 { h })
            }
        }
    }

    /// The controller period of sampled-data mode.
    pub fn control_period(&self) -> Result<Option<f64>, SpecError> {
        match self.control_rate {
            None => Ok(None),
            Some(rate) if rate > 0.0 && rate.is_finite() => Ok(Some(1.0 / rate)),
            Some(rate) => Err(SpecError::new(
                "integrator.control_rate",
                format!("{rate} must be positive"),
            )),
        }
    }

    /// The run settings for `duration` \[s\] logged at `log_rate` \[1/s\], checked by
    /// [`validate`] and against the step budget: neither the largest step (`h` or
    /// `h_max`) nor the controller period may need more than `max_steps` steps.
    pub fn options(&self, duration: f64, log_rate: f64) -> Result<SimOptions, SpecError> {
        let integrator = self.integrator()?;
        let control_period = self.control_period()?;
        let options = SimOptions {
            t_end: duration,
            integrator,
            log_rate,
            control_period,
            blowup: 1e8,
        };
        validate(&options).map_err(|e| SpecError::new("", e.to_string()))?;
        let budget = self.max_steps.unwrap_or(Tolerances::default().max_steps) as f64;
        let least_steps = [
            match options.integrator {
                Integrator::Rk4 { h } => ("integrator.h", Some(h)),
                Integrator::Dopri5(t) | Integrator::Radau5(t) | Integrator::Auto(t) => {
                    ("integrator.h_max", Some(t.h_max))
                }
            },
            ("integrator.control_rate", control_period),
        ];
        for (key, step) in least_steps {
            if let Some(step) = step
                && !(duration / step <= budget)
            {
                return Err(SpecError::new(
                    key,
                    format!(
                        "at least {} steps for duration {} s, more than the step budget \
                         max_steps = {}",
                        num(duration / step),
                        num(duration),
                        num(budget)
                    ),
                ));
            }
        }
        Ok(options)
    }
}
