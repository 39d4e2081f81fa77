//! After a run: checks of the log against Theorem 2 and the URDF limits, by a streaming
//! observer ([`AfterRun`]) fed each log sample in order, in memory that does not grow with
//! the run (per joint a few numbers), so that a run without a log (a sweep row) gets the
//! same warnings as one with its full log ([`after_run`] feeds a kept log to it).
//!
//! - `lyapunov_increase`: under the optimal law in continuous mode with plant = model and
//!   no clipping, Theorem 2 gives dV/dt = -L(x~, u*) <= 0, so V may not rise; a rise
//!   V(t_k) - min_{j <= k} V(t_j) above 1e-6 V(0) means an inaccurate integration.
//! - `tracking_error_growing`: per joint, the peak |q~| over the last quarter of the log
//!   rows exceeds twice that over the first quarter and 1e-2 (rad or m). A quarter is
//!   `rows / 4` rows (integer division) of the `rows` the observer is told to expect (a
//!   run's count is known in advance: [`crate::simulate::log_rows`]).
//! - `position_limit`, `velocity_limit`, `effort_limit`: per joint, the log samples outside
//!   the URDF range (count, first time, worst value).
//! - `torque_clipping`: per joint, the log samples whose torque sits at its limit.

use super::Warning;
use super::context::RunContext;
use crate::simulate::LogRow;

/// Relative rise of V (to V(0)) that the `lyapunov_increase` check tolerates.
pub const V_RISE_TOLERANCE: f64 = 1e-6;

/// Peak error growth factor (last quarter over first quarter) of `tracking_error_growing`.
pub const GROWTH_FACTOR: f64 = 2.0;

/// Smallest late peak error \[rad or m\] `tracking_error_growing` reports.
pub const GROWTH_FLOOR: f64 = 1e-2;

/// Per-joint count, first time and worst value of a violated bound.
#[derive(Debug, Clone, Copy)]
struct Violation {
    count: usize,
    first: f64,
    worst: f64,
}

/// Counts `x` (at time `t`) into `v` when it is outside; the worst value is the first one
/// farthest out (`score`).
fn see(v: &mut Option<Violation>, t: f64, x: f64, outside: bool, score: impl Fn(f64) -> f64) {
    if !outside {
        return;
    }
    match v {
        None => {
            *v = Some(Violation {
                count: 1,
                first: t,
                worst: x,
            })
        }
        Some(v) => {
            v.count += 1;
            if score(x) > score(v.worst) {
                v.worst = x;
            }
        }
    }
}

/// The running state of one joint.
#[derive(Debug, Clone, Copy, Default)]
struct JointState {
    /// Peak |q~| over the first quarter of the rows, and over the last.
    early: f64,
    late: f64,
    /// Time of the first row of the last quarter.
    late_t: f64,
    position: Option<Violation>,
    velocity: Option<Violation>,
    /// Clipped samples (with torque limits) or samples above the effort limit (without).
    effort: Option<Violation>,
}

/// The streaming checks of a run: [`AfterRun::push`] each log sample in order, then
/// [`AfterRun::finish`].
#[derive(Debug, Clone)]
pub struct AfterRun {
    ctx: RunContext,
    /// Rows expected; a quarter of them is `rows / 4`.
    rows: usize,
    /// Rows seen so far.
    seen: usize,
    v0: f64,
    vmin: f64,
    rise: f64,
    rise_at: f64,
    joints: Vec<JointState>,
}

impl AfterRun {
    /// The checks of a run in context `ctx` that logs `rows` samples.
    pub fn new(ctx: RunContext, rows: usize) -> Self {
        let joints = vec![JointState::default(); ctx.joints.len()];
        Self {
            ctx,
            rows,
            seen: 0,
            v0: f64::NAN,
            vmin: f64::INFINITY,
            rise: 0.0,
            rise_at: 0.0,
            joints,
        }
    }

    /// The run's context.
    pub fn context(&self) -> &RunContext {
        &self.ctx
    }

    /// Rows seen so far.
    pub fn seen(&self) -> usize {
        self.seen
    }

    /// Rows expected.
    pub fn expected(&self) -> usize {
        self.rows
    }

    /// One log sample (the next in time).
    pub fn push(&mut self, r: &LogRow) {
        let k = self.seen;
        self.seen += 1;
        if k == 0 {
            self.v0 = r.v;
        }
        self.vmin = self.vmin.min(r.v);
        if r.v - self.vmin > self.rise {
            self.rise = r.v - self.vmin;
            self.rise_at = r.t;
        }
        let q4 = self.rows / 4;
        let (early, late) = (k < q4, k + q4 >= self.rows);
        let ctx = &self.ctx;
        for (i, j) in self.joints.iter_mut().enumerate() {
            let e = (r.q[i] - r.q_r[i]).abs();
            if early {
                j.early = j.early.max(e);
            }
            if late {
                if k + q4 == self.rows {
                    j.late_t = r.t;
                }
                j.late = j.late.max(e);
            }
            let (lo, hi) = ctx.position[i];
            if lo.is_finite() || hi.is_finite() {
                let mid = 0.5 * (lo + hi);
                let q = r.q[i];
                see(&mut j.position, r.t, q, !(lo..=hi).contains(&q), |x| {
                    (x - mid).abs()
                });
            }
            let vmax = ctx.velocity[i];
            if vmax.is_finite() {
                let qd = r.qd[i];
                see(&mut j.velocity, r.t, qd, !(qd.abs() <= vmax), f64::abs);
            }
            let emax = ctx.effort[i];
            if emax.is_finite() {
                let tau = r.tau[i];
                let out = if ctx.clipping {
                    tau.abs() >= emax * (1.0 - 1e-12)
                } else {
                    !(tau.abs() <= emax)
                };
                see(&mut j.effort, r.t, tau, out, f64::abs);
            }
        }
    }

    /// The warnings of the samples seen: the Lyapunov check, then per joint (in the order
    /// of q) the error growth, position, velocity and effort (or clipping) checks.
    pub fn finish(&self) -> Vec<Warning> {
        let mut out = Vec::new();
        let ctx = &self.ctx;
        let total = self.seen;
        if let Some(w) = self.lyapunov() {
            out.push(w);
        }
        for (i, (name, j)) in ctx.joints.iter().zip(&self.joints).enumerate() {
            let jn = Some(name.as_str());
            if let Some(w) = self.growing(name, j) {
                out.push(w);
            }
            let (lo, hi) = ctx.position[i];
            if let Some(v) = j.position {
                out.push(Warning::new(
                    "position_limit",
                    jn,
                    Some(v.first),
                    format!(
                        "joint {name} left its URDF position range [{lo}, {hi}] at {} of {total} \
                         log samples, first at t = {} s, worst q = {}: the plant does not \
                         enforce the range; keep initial.q and the reference inside it",
                        v.count, v.first, v.worst
                    ),
                ));
            }
            let vmax = ctx.velocity[i];
            if let Some(v) = j.velocity {
                out.push(Warning::new(
                    "velocity_limit",
                    jn,
                    Some(v.first),
                    format!(
                        "joint {name} exceeded its URDF velocity limit {vmax} at {} of {total} \
                         log samples, first at t = {} s, worst qd = {}: slow the reference or \
                         lower the rates of the weights (lambda_q, lambda_z)",
                        v.count, v.first, v.worst
                    ),
                ));
            }
            let emax = ctx.effort[i];
            match j.effort {
                Some(v) if ctx.clipping => out.push(Warning::new(
                    "torque_clipping",
                    jn,
                    Some(v.first),
                    format!(
                        "the torque of joint {name} was clipped to its effort limit {emax} at \
                         {} of {total} log samples, first at t = {} s: while clipped the law \
                         is not the optimal one and Theorem 2's guarantees do not hold; raise \
                         R, slow the reference, or start nearer to it",
                        v.count, v.first
                    ),
                )),
                Some(v) => out.push(Warning::new(
                    "effort_limit",
                    jn,
                    Some(v.first),
                    format!(
                        "joint {name} needed |tau| above its URDF effort limit {emax} at {} of \
                         {total} log samples, first at t = {} s, worst tau = {}: a real drive \
                         saturates; raise R, slow the reference, or set \
                         integrator.torque_limits",
                        v.count, v.first, v.worst
                    ),
                )),
                None => {}
            }
        }
        out
    }

    fn lyapunov(&self) -> Option<Warning> {
        let ctx = &self.ctx;
        if !ctx.exact_optimal || ctx.control_period.is_some() || ctx.clipping || self.seen == 0 {
            return None;
        }
        let (rise, at, v0) = (self.rise, self.rise_at, self.v0);
        (rise > V_RISE_TOLERANCE * v0).then(|| {
            Warning::new(
                "lyapunov_increase",
                None,
                Some(at),
                format!(
                    "V rose by {rise:.4e} (more than {V_RISE_TOLERANCE:e} V(0) = {:.4e}) by t = \
                     {at} s under the optimal law on the plant's own model, which Theorem 2 \
                     excludes (dV/dt = -L(x~, u*) <= 0): the integration is not accurate \
                     enough; tighten integrator.rtol/atol or lower integrator.h",
                    V_RISE_TOLERANCE * v0
                ),
            )
        })
    }

    fn growing(&self, name: &str, j: &JointState) -> Option<Warning> {
        // The last quarter must have been seen whole (a run stopped early has no last
        // quarter of its planned rows).
        if self.rows / 4 < 2 || self.seen < self.rows {
            return None;
        }
        let (early, late) = (j.early, j.late);
        (late > GROWTH_FACTOR * early && late > GROWTH_FLOOR).then(|| {
            Warning::new(
                "tracking_error_growing",
                Some(name),
                Some(j.late_t),
                format!(
                    "the tracking error of joint {name} grew from a peak {early:.4e} in the \
                     first quarter of the run to {late:.4e} in the last: the loop is unstable \
                     or saturated; see the stability and clipping warnings, raise R or control \
                     faster"
                ),
            )
        })
    }
}

/// The warnings of a finished run from its kept log: [`AfterRun`] fed every row.
pub fn after_run(ctx: &RunContext, rows: &[LogRow]) -> Vec<Warning> {
    let mut obs = AfterRun::new(ctx.clone(), rows.len());
    for r in rows {
        obs.push(r);
    }
    obs.finish()
}
