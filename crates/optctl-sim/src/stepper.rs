//! Dispatch over the adaptive integrators [`Dopri5`], [`Radau5`] and [`Auto`], so that
//! the simulation loop drives them alike (one accepted step, dense output, reset at a
//! discontinuity, counters), and the record of which method ran.

use serde::{Deserialize, Serialize};

use crate::auto::Auto;
use crate::dopri5::{Dopri5, StepStats, Tolerances};
use crate::error::SimError;
use crate::ode::OdeSystem;
use crate::radau5::Radau5;

/// Which method ran and, for `"auto"`, when it switched (`summary.json` key `integrator`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct IntegratorReport {
    /// Method key: `"dopri5"`, `"radau5"`, `"auto"` or `"rk4"`.
    pub method: String,
    /// Time of the switch from dopri5 to radau5 \[s\] (`"auto"` only; null otherwise).
    pub switched_at: Option<f64>,
    /// Accepted dopri5 steps.
    pub steps_dopri5: usize,
    /// Accepted radau5 steps.
    pub steps_radau5: usize,
}

/// The next attempted step from t: the proposed `h` capped at `h_max`, or exactly the
/// rest of the interval when that is (nearly) reached (then `last` is true); a step below
/// `h_min` that is not the last is a step-size underflow.
pub(crate) fn step_to(
    h: f64,
    tol: &Tolerances,
    t: f64,
    t_end: f64,
) -> Result<(f64, bool), SimError> {
    let mut h = h.min(tol.h_max);
    let last = t + h >= t_end - 1e-12 * t_end.abs().max(1.0);
    if last {
        h = t_end - t;
    }
    if h < tol.h_min && !last {
        return Err(SimError::StepUnderflow { t, h });
    }
    Ok((h, last))
}

/// One of the adaptive integrators (boxed: their workspaces differ in size).
#[derive(Debug, Clone)]
pub enum Adaptive {
    /// Dormand-Prince 5(4).
    Dopri5(Box<Dopri5>),
    /// Radau IIA order 5.
    Radau5(Box<Radau5>),
    /// Dormand-Prince, switching to Radau IIA when stiff.
    Auto(Box<Auto>),
}

impl Adaptive {
    /// The integrator of `method` (`"dopri5"`, `"radau5"` or `"auto"`).
    pub fn new(method: &str, dim: usize, tol: Tolerances) -> Option<Self> {
        match method {
            "dopri5" => Some(Self::Dopri5(Box::new(Dopri5::new(dim, tol)))),
            "radau5" => Some(Self::Radau5(Box::new(Radau5::new(dim, tol)))),
            "auto" => Some(Self::Auto(Box::new(Auto::new(dim, tol)))),
            _ => None,
        }
    }

    /// One accepted step from (t, y), at most up to `t_end`.
    pub fn adaptive_step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
    ) -> Result<(), SimError> {
        match self {
            Self::Dopri5(d) => d.adaptive_step(sys, t, y, t_end),
            Self::Radau5(r) => r.adaptive_step(sys, t, y, t_end),
            Self::Auto(a) => a.adaptive_step(sys, t, y, t_end),
        }
    }

    /// Dense output within the last accepted step.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        match self {
            Self::Dopri5(d) => d.interpolate(t, out),
            Self::Radau5(r) => r.interpolate(t, out),
            Self::Auto(a) => a.interpolate(t, out),
        }
    }

    /// Forgets stored derivatives (a new zero-order-hold sample).
    pub fn reset(&mut self) {
        match self {
            Self::Dopri5(d) => d.reset(),
            Self::Radau5(r) => r.reset(),
            Self::Auto(a) => a.reset(),
        }
    }

    /// Counters since construction.
    pub fn stats(&self) -> StepStats {
        match self {
            Self::Dopri5(d) => d.stats,
            Self::Radau5(r) => r.stats,
            Self::Auto(a) => a.stats(),
        }
    }

    /// The record of the run for `summary.json`.
    pub fn report(&self) -> IntegratorReport {
        match self {
            Self::Dopri5(d) => IntegratorReport {
                method: "dopri5".into(),
                switched_at: None,
                steps_dopri5: d.stats.accepted,
                steps_radau5: 0,
            },
            Self::Radau5(r) => IntegratorReport {
                method: "radau5".into(),
                switched_at: None,
                steps_dopri5: 0,
                steps_radau5: r.stats.accepted,
            },
            Self::Auto(a) => IntegratorReport {
                method: "auto".into(),
                switched_at: a.switched_at,
                steps_dopri5: a.dopri5.stats.accepted,
                steps_radau5: a.radau5.stats.accepted,
            },
        }
    }
}
