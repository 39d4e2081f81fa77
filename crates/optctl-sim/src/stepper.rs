//! The adaptive step that [`Dopri5`] and [`Radau5`] share ([`AdaptiveMethod`]), the
//! dispatch over the adaptive integrators [`Dopri5`], [`Radau5`] and [`Auto`], so that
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

/// A one-step method with error control, driven by [`AdaptiveMethod::adaptive_step`]: each
/// step starts from f(t, y), which the method keeps from the end of its last accepted step
/// (DOPRI5's FSAL stage, Radau IIA's y0) and evaluates once after construction or a reset;
/// the first step size is chosen then, when none is set (Hairer, Norsett, Wanner,
/// "Solving ODEs I" sec. II.4; the codes DOPRI5 and RADAU5).
pub trait AdaptiveMethod {
    /// The slot of f(t, y) at the step's start when it must be evaluated (after
    /// construction or a reset); `None` while it holds f at the end of the last step.
    fn stale_start(&mut self) -> Option<&mut [f64]>;

    /// The counters of the method.
    fn stats_mut(&mut self) -> &mut StepStats;

    /// Called once the start slot holds f(t, y): marks it valid, and sets the method's
    /// scaling and the first step size when none is set.
    fn started<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<(), SimError>;

    /// Attempts from (t, y) with a valid start, at most up to `t_end`, until one is
    /// accepted (the method's own error and step-size control); updates `t` and `y`.
    fn attempt_until_accepted<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
    ) -> Result<(), SimError>;

    /// One accepted step from (t, y), at most up to `t_end`: f(t, y) first when the start
    /// is stale (one evaluation, counted), then the attempts. Updates `t` and `y`;
    /// afterwards the method's `interpolate` covers the step just taken.
    fn adaptive_step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
    ) -> Result<(), SimError> {
        if let Some(f0) = self.stale_start() {
            sys.deriv(*t, y, f0)?;
            self.stats_mut().evaluations += 1;
            self.started(sys, *t, y)?;
        }
        self.attempt_until_accepted(sys, t, y, t_end)
    }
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
