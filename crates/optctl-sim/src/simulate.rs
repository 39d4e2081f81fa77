//! Running the closed loop: fixed-step RK4 or adaptive Dormand-Prince 5(4) with dense
//! output sampled at a fixed log rate, optionally in sampled-data mode (controller at a
//! fixed rate with zero-order hold). Divergence stops the run with an error naming the
//! time and the quantity.

use std::ops::ControlFlow;

use serde::{Deserialize, Deserializer, Serialize};

use crate::closed_loop::ClosedLoop;
use crate::dopri5::{StepStats, Tolerances};
use crate::error::SimError;
use crate::ode::OdeSystem;
use crate::rk4::Rk4;
use crate::stepper::{Adaptive, IntegratorReport};

/// The integration method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Classical RK4 with fixed step `h` \[s\].
    Rk4 {
        /// Step size \[s\].
        h: f64,
    },
    /// Dormand-Prince 5(4) with error control.
    Dopri5(Tolerances),
    /// Radau IIA of order 5 (implicit, for stiff loops) with error control.
    Radau5(Tolerances),
    /// Dormand-Prince 5(4), switching to Radau IIA when the loop turns out stiff.
    Auto(Tolerances),
}

impl Integrator {
    /// The method key of the scenario's `[integrator] method`.
    pub fn key(&self) -> &'static str {
        match self {
            Self::Rk4 { .. } => "rk4",
            Self::Dopri5(_) => "dopri5",
            Self::Radau5(_) => "radau5",
            Self::Auto(_) => "auto",
        }
    }

    /// The tolerances of an adaptive method (None for RK4).
    pub fn tolerances(&self) -> Option<Tolerances> {
        match *self {
            Self::Rk4 { .. } => None,
            Self::Dopri5(t) | Self::Radau5(t) | Self::Auto(t) => Some(t),
        }
    }
}

/// Settings of one run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Duration \[s\] (the run covers \[0, t_end\]).
    pub t_end: f64,
    /// Integration method.
    pub integrator: Integrator,
    /// Log samples per second.
    pub log_rate: f64,
    /// Sampled-data mode: controller period \[s\] with zero-order hold.
    pub control_period: Option<f64>,
    /// A state entry beyond this magnitude stops the run as diverged.
    pub blowup: f64,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            t_end: 10.0,
            integrator: Integrator::Dopri5(Tolerances::default()),
            log_rate: 100.0,
            control_period: None,
            blowup: 1e8,
        }
    }
}

/// One logged sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LogRow {
    /// Time \[s\].
    pub t: f64,
    /// Joint positions q \[rad or m\].
    pub q: Vec<f64>,
    /// Joint velocities qdot \[rad/s or m/s\].
    pub qd: Vec<f64>,
    /// Reference position q_r of (4)-(5).
    pub q_r: Vec<f64>,
    /// Applied torque tau \[N m or N\] (after torque limits, held in sampled-data mode).
    pub tau: Vec<f64>,
    /// The control variable u of eq (11).
    pub u: Vec<f64>,
    /// V of eq (28).
    #[serde(rename = "V")]
    pub v: f64,
    /// V_X of eq (50) (= V without adaptation).
    #[serde(rename = "V_X")]
    pub v_x: f64,
    /// J so far: integral of L(x~, u) of eq (16) (or (29)) for the actual u (11).
    #[serde(rename = "J")]
    pub j: f64,
    /// Integral of the eq (52) integrand x~'Q x~ + (tau - G)'R(tau - G) (no 1/2 factors).
    #[serde(rename = "J_eq52")]
    pub j_eq52: f64,
    /// Integral of L(x~, u*) (left side of the bound (46)).
    #[serde(rename = "J_star")]
    pub j_star: f64,
    /// L(x~, u) of eq (16) (or (29)) for the actual u (11).
    #[serde(rename = "L")]
    pub l: f64,
    /// L(x~, u*) at the optimal control u* of (36)/(37).
    #[serde(rename = "L_star")]
    pub l_star: f64,
    /// dV/dt along the motion.
    #[serde(rename = "dVdt")]
    pub dv_dt: f64,
    /// dV_X/dt = dV/dt + theta~' K_theta thetahat' (eq 50).
    #[serde(rename = "dVXdt")]
    pub dvx_dt: f64,
    /// Parameter estimates thetahat of (49) (empty for a fixed law).
    pub thetahat: Vec<f64>,
}

/// Summary of a run (keys of `summary.json`); reads back what it writes (a non-finite
/// number, written by JSON as null, reads back as NaN).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// V(0) of eq (28).
    #[serde(rename = "V0")]
    #[serde(deserialize_with = "f64_or_nan")]
    pub v0: f64,
    /// J of eq (15)-(16) (integral of L(x~, u)) at the end.
    #[serde(rename = "J_final")]
    #[serde(deserialize_with = "f64_or_nan")]
    pub j_final: f64,
    /// J of the eq (52) convention at the end.
    #[serde(rename = "J_eq52_final")]
    #[serde(deserialize_with = "f64_or_nan")]
    pub j_eq52_final: f64,
    /// Integral of L(x~, u*) at the end (bound (46): at most V_X(0)).
    #[serde(rename = "J_star_final")]
    #[serde(deserialize_with = "f64_or_nan")]
    pub j_star_final: f64,
    /// Requested duration \[s\] ([`SimOptions::t_end`]).
    #[serde(deserialize_with = "f64_or_nan")]
    pub t_end: f64,
    /// Largest dV/dt over the log samples (at most 0 by eq (33) with known parameters).
    #[serde(rename = "max_dVdt")]
    #[serde(deserialize_with = "f64_or_nan")]
    pub max_dv_dt: f64,
    /// Largest dV_X/dt over the log samples (at most 0 under the adaptive law (48)-(49)).
    #[serde(rename = "max_dVXdt")]
    #[serde(deserialize_with = "f64_or_nan")]
    pub max_dvx_dt: f64,
    /// thetahat of (49) at the end (None for a fixed law).
    pub thetahat_final: Option<Vec<f64>>,
    /// Largest |tau_i| over the log samples \[N m or N\].
    #[serde(deserialize_with = "f64_or_nan")]
    pub max_abs_tau: f64,
    /// sqrt of the time average of |q - q_r|^2 over the log samples.
    #[serde(deserialize_with = "f64_or_nan")]
    pub rms_tracking_error: f64,
    /// max |dV/dt + L(x~, u*)| over the log samples (0 by eq 33 with known parameters).
    #[serde(rename = "max_abs_dVdt_plus_L")]
    #[serde(deserialize_with = "f64_or_nan")]
    pub max_abs_dv_dt_plus_l: f64,
    /// Accepted integrator steps.
    pub steps_accepted: usize,
    /// Rejected integrator steps (dopri5 only).
    pub steps_rejected: usize,
    /// Right-hand-side evaluations of the closed-loop ODE.
    pub rhs_evaluations: usize,
    /// Accepted steps (control samples in sampled-data mode) with a clipped torque.
    pub torque_limit_hits: usize,
    /// The method that ran, the time of an `"auto"` switch and the steps per method.
    #[serde(default)]
    pub integrator: IntegratorReport,
    /// Findings of the stability diagnosis and the limit checks
    /// ([`crate::diagnosis`]); empty unless the run was diagnosed.
    #[serde(default)]
    pub warnings: Vec<crate::diagnosis::Warning>,
    /// The run was stopped by its progress callback (Ctrl-C in `optctl simulate`) at
    /// `t_end`, before the scenario's duration; the log ends there.
    #[serde(default)]
    pub interrupted: bool,
}

/// An f64 that JSON may hold as null (serde_json writes NaN and infinities as null).
fn f64_or_nan<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// A finished run.
#[derive(Debug, Clone)]
pub struct SimResult {
    /// Samples at the log rate, from t = 0 to the end.
    pub log: Vec<LogRow>,
    /// Scalars of the run (`summary.json`).
    pub summary: Summary,
    /// Integrator step counts.
    pub stats: StepStats,
}

struct Logger<'a> {
    period: f64,
    next: usize,
    sink: &'a mut dyn FnMut(LogRow),
    buf: Vec<f64>,
    dbuf: Vec<f64>,
}

/// The end of a run of [`integrate`].
#[derive(Debug, Clone)]
pub struct RunEnd {
    /// The state at t_end.
    pub x: Vec<f64>,
    /// Integrator step counts.
    pub stats: StepStats,
    /// The method that ran, the time of an `"auto"` switch and the steps per method.
    pub integrator: IntegratorReport,
    /// The time at which the progress callback asked to stop (`ControlFlow::Break`), the
    /// end of the run then; `None` when the run reached t_end.
    pub stopped_at: Option<f64>,
}

impl Logger<'_> {
    fn time(&self, k: usize) -> f64 {
        k as f64 * self.period
    }

    fn record(&mut self, cl: &mut ClosedLoop, t: f64) -> Result<(), SimError> {
        let n = cl.dof();
        cl.deriv(t, &self.buf, &mut self.dbuf)?;
        let x = &self.buf;
        let (o, c, p) = (cl.theta_offset(), cl.cost_offset(), cl.num_adapted());
        let out = cl.outputs();
        (self.sink)(LogRow {
            t,
            q: x[..n].to_vec(),
            qd: x[n..2 * n].to_vec(),
            q_r: out.r.q.clone(),
            tau: out.tau.to_vec(),
            u: out.u.to_vec(),
            v: out.values.v,
            v_x: out.values.v_x,
            j: x[c],
            j_eq52: x[c + 1],
            j_star: x[c + 2],
            l: out.values.lagrangian,
            l_star: out.values.lagrangian_star,
            dv_dt: out.values.dv_dt,
            dvx_dt: out.values.dvx_dt,
            thetahat: x[o..o + p].to_vec(),
        });
        Ok(())
    }
}

fn check_blowup(cl: &ClosedLoop, t: f64, x: &[f64], limit: f64) -> Result<(), SimError> {
    let c = cl.cost_offset();
    for (i, v) in x.iter().enumerate().take(c) {
        if !v.is_finite() {
            return Err(SimError::NonFinite {
                t,
                quantity: cl.state_name(i, false),
                value: *v,
            });
        }
        if v.abs() > limit {
            return Err(SimError::BlowUp {
                t,
                quantity: cl.state_name(i, false),
                value: v.abs(),
                limit,
            });
        }
    }
    Ok(())
}

/// Most log samples one run may keep in memory ([`SimOptions::t_end`] times
/// [`SimOptions::log_rate`]).
pub const MAX_LOG_SAMPLES: f64 = 1e6;

/// Most fixed RK4 steps one run may take (`t_end / h`).
pub const MAX_RK4_STEPS: f64 = 1e9;

/// `x` for messages: plain for ordinary magnitudes, in exponent notation otherwise.
pub(crate) fn num(x: f64) -> String {
    if x != 0.0 && !(1e-3..1e6).contains(&x.abs()) {
        format!("{x:.3e}")
    } else {
        format!("{x}")
    }
}

/// Checks the settings of a run: positive finite durations, rates and steps, and a
/// bounded number of log samples and RK4 steps (so that a run neither exhausts memory nor
/// runs for ever).
pub fn validate(opts: &SimOptions) -> Result<(), SimError> {
    let bad = |m: &str| Err(SimError::Config(m.into()));
    if !(opts.t_end > 0.0 && opts.t_end.is_finite()) {
        return bad("duration must be a positive finite number of seconds");
    }
    if !(opts.log_rate > 0.0 && opts.log_rate.is_finite()) {
        return bad("log rate must be a positive finite number of samples per second");
    }
    let logs = opts.t_end * opts.log_rate;
    if !(logs <= MAX_LOG_SAMPLES) {
        return Err(SimError::Config(format!(
            "duration {} s times log rate {} /s = {} log samples, more than the limit \
             {MAX_LOG_SAMPLES:e}; lower the log rate or the duration",
            num(opts.t_end),
            num(opts.log_rate),
            num(logs)
        )));
    }
    if let Integrator::Rk4 { h } = opts.integrator
        && h > 0.0
        && !(opts.t_end / h <= MAX_RK4_STEPS)
    {
        return Err(SimError::Config(format!(
            "RK4 step h = {} s needs {} steps for {} s, more than the limit \
             {MAX_RK4_STEPS:e}; raise h",
            num(h),
            num(opts.t_end / h),
            num(opts.t_end)
        )));
    }
    if let Some(p) = opts.control_period
        && !(p > 0.0 && p.is_finite())
    {
        return bad("control period must be a positive finite number of seconds");
    }
    match opts.integrator {
        Integrator::Rk4 { h } if !(h > 0.0 && h.is_finite()) => bad("RK4 step must be positive"),
        Integrator::Dopri5(t) | Integrator::Radau5(t) | Integrator::Auto(t)
            if !(t.rtol > 0.0 && t.atol > 0.0 && t.h_max > 0.0) =>
        {
            bad("rtol, atol and h_max must be positive")
        }
        _ => Ok(()),
    }
}

/// A progress callback: called with the current time after each accepted step (for a
/// progress bar); `ControlFlow::Break(())` stops the run cleanly at that step (what was
/// logged so far is kept, as for an interrupt).
pub type Progress<'a> = &'a mut dyn FnMut(f64) -> ControlFlow<()>;

/// Runs the loop from `x0` over [0, t_end] (see [`Progress`]; a stopped run's summary has
/// `interrupted = true` and `t_end` the time reached).
pub fn simulate(
    cl: &mut ClosedLoop,
    x0: &[f64],
    opts: &SimOptions,
    progress: Option<Progress<'_>>,
) -> Result<SimResult, SimError> {
    simulate_observed(cl, x0, opts, progress, &mut |_| {})
}

/// As [`simulate`], showing each log sample to `observe` as it is logged (the streaming
/// checks of [`crate::diagnosis::AfterRun`]).
pub fn simulate_observed(
    cl: &mut ClosedLoop,
    x0: &[f64],
    opts: &SimOptions,
    progress: Option<Progress<'_>>,
    observe: &mut dyn FnMut(&LogRow),
) -> Result<SimResult, SimError> {
    let mut rows = Vec::new();
    let end = integrate(cl, x0, opts, progress, &mut |r| {
        observe(&r);
        rows.push(r)
    })?;
    let t_end = end.stopped_at.unwrap_or(opts.t_end);
    let mut summary = summarize(cl, &rows, &end.x, t_end, end.stats);
    summary.integrator = end.integrator;
    summary.interrupted = end.stopped_at.is_some();
    Ok(SimResult {
        log: rows,
        summary,
        stats: end.stats,
    })
}

/// The number of log samples a run of `opts` that reaches its end logs: those at
/// k / log_rate for k = 0, 1, ... up to t_end (a sample within 1e-9 samples of t_end
/// included).
pub fn log_rows(opts: &SimOptions) -> usize {
    (opts.t_end * opts.log_rate + 1e-9).floor() as usize + 1
}

/// As [`simulate`], handing each log sample to `sink` instead of keeping the log (a run
/// then holds no more than its state and workspaces); returns the final state.
pub fn integrate(
    cl: &mut ClosedLoop,
    x0: &[f64],
    opts: &SimOptions,
    mut progress: Option<Progress<'_>>,
    sink: &mut dyn FnMut(LogRow),
) -> Result<RunEnd, SimError> {
    validate(opts)?;
    let dim = cl.dim();
    if x0.len() != dim {
        return Err(SimError::Config(format!(
            "initial state has {} entries, expected {dim}",
            x0.len()
        )));
    }
    cl.reset_run();
    let mut x = x0.to_vec();
    let mut logger = Logger {
        period: 1.0 / opts.log_rate,
        next: 0,
        sink,
        buf: vec![0.0; dim],
        dbuf: vec![0.0; dim],
    };
    let n_logs = log_rows(opts) - 1;
    let mut t = 0.0;
    let mut stats = StepStats::default();
    // Segment boundaries: the controller samples (sampled-data mode) or the whole run.
    let seg = opts.control_period.unwrap_or(opts.t_end);
    let mut adaptive = opts
        .integrator
        .tolerances()
        .and_then(|tol| Adaptive::new(opts.integrator.key(), dim, tol));
    let mut rk4 = Rk4::new(dim);
    let mut k_seg = 0usize;
    let mut stopped_at = None;
    'run: while t < opts.t_end - 1e-12 * opts.t_end {
        let t_seg_end = ((k_seg + 1) as f64 * seg).min(opts.t_end);
        k_seg += 1;
        if opts.control_period.is_some() {
            cl.sample_controller(t, &x)?;
            if let Some(d) = adaptive.as_mut() {
                d.reset();
            }
        }
        // Log samples that fall exactly at the segment start.
        while logger.next <= n_logs && logger.time(logger.next) <= t + 1e-12 {
            logger.buf.copy_from_slice(&x);
            let tl = logger.time(logger.next);
            logger.record(cl, tl)?;
            logger.next += 1;
        }
        match (&opts.integrator, adaptive.as_mut()) {
            (_, Some(d)) => {
                let max_steps = opts.integrator.tolerances().map_or(0, |t| t.max_steps);
                while t < t_seg_end {
                    let t_prev = t;
                    d.adaptive_step(cl, &mut t, &mut x, t_seg_end)?;
                    check_blowup(cl, t, &x, opts.blowup)?;
                    while logger.next <= n_logs && logger.time(logger.next) <= t + 1e-12 {
                        let tl = logger.time(logger.next).max(t_prev);
                        let mut buf = std::mem::take(&mut logger.buf);
                        d.interpolate(tl, &mut buf);
                        logger.buf = buf;
                        logger.record(cl, tl)?;
                        logger.next += 1;
                    }
                    cl.step_accepted();
                    let st = d.stats();
                    if st.accepted + st.rejected > max_steps {
                        return Err(SimError::TooManySteps {
                            t,
                            steps: st.accepted + st.rejected,
                        });
                    }
                    if let Some(p) = progress.as_mut()
                        && p(t).is_break()
                    {
                        stopped_at = Some(t);
                        break 'run;
                    }
                }
            }
            (Integrator::Rk4 { h }, _) => {
                let t0 = t;
                let steps = ((t_seg_end - t0) / h).ceil().max(1.0) as usize;
                let hh = (t_seg_end - t0) / steps as f64;
                for i in 1..=steps {
                    // RK4 has no dense output: log at the first step end at or after each
                    // log time (exact when the log period is a multiple of h). Step ends
                    // are t0 + i hh, not a running sum, so they do not drift.
                    rk4.step(cl, t, hh, &mut x)?;
                    t = if i == steps {
                        t_seg_end
                    } else {
                        t0 + i as f64 * hh
                    };
                    stats.accepted += 1;
                    stats.evaluations += 4;
                    check_blowup(cl, t, &x, opts.blowup)?;
                    while logger.next <= n_logs && logger.time(logger.next) <= t + 1e-9 * hh {
                        // A step end within rounding of the log time is logged at it.
                        let tl = logger.time(logger.next);
                        let tl = if (t - tl).abs() <= 1e-9 * hh { tl } else { t };
                        logger.buf.copy_from_slice(&x);
                        logger.record(cl, tl)?;
                        logger.next += 1;
                    }
                    cl.step_accepted();
                    if let Some(p) = progress.as_mut()
                        && p(t).is_break()
                    {
                        stopped_at = Some(t);
                        break 'run;
                    }
                }
            }
            (_, None) => unreachable!("integrator state matches the method"),
        }
    }
    cl.release_hold();
    let report = match &adaptive {
        Some(d) => {
            stats = d.stats();
            d.report()
        }
        None => IntegratorReport {
            method: opts.integrator.key().into(),
            ..IntegratorReport::default()
        },
    };
    Ok(RunEnd {
        x,
        stats,
        integrator: report,
        stopped_at,
    })
}

fn summarize(cl: &ClosedLoop, rows: &[LogRow], x: &[f64], t_end: f64, stats: StepStats) -> Summary {
    let c = cl.cost_offset();
    let o = cl.theta_offset();
    let p = cl.num_adapted();
    let fmax = |f: &dyn Fn(&LogRow) -> f64| rows.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
    let sq: f64 = rows
        .iter()
        .map(|r| {
            r.q.iter()
                .zip(&r.q_r)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
        })
        .sum();
    Summary {
        v0: rows.first().map_or(f64::NAN, |r| r.v),
        j_final: x[c],
        j_eq52_final: x[c + 1],
        j_star_final: x[c + 2],
        t_end,
        max_dv_dt: fmax(&|r| r.dv_dt),
        max_dvx_dt: fmax(&|r| r.dvx_dt),
        thetahat_final: (p > 0).then(|| x[o..o + p].to_vec()),
        max_abs_tau: fmax(&|r| r.tau.iter().fold(0.0f64, |m, v| m.max(v.abs()))),
        rms_tracking_error: (sq / rows.len().max(1) as f64).sqrt(),
        max_abs_dv_dt_plus_l: fmax(&|r| (r.dv_dt + r.l_star).abs()),
        steps_accepted: stats.accepted,
        steps_rejected: stats.rejected,
        rhs_evaluations: stats.evaluations,
        torque_limit_hits: cl.torque_limit_report().0,
        integrator: IntegratorReport::default(),
        warnings: Vec::new(),
        interrupted: false,
    }
}
