//! After a run: checks of the log against Theorem 2 and the URDF limits.
//!
//! - `lyapunov_increase`: under the optimal law in continuous mode with plant = model and
//!   no clipping, Theorem 2 gives dV/dt = -L(x~, u*) <= 0, so V may not rise; a rise
//!   V(t_k) - min_{j <= k} V(t_j) above 1e-6 V(0) means an inaccurate integration.
//! - `tracking_error_growing`: per joint, the peak |q~| over the last quarter of the log
//!   exceeds twice that over the first quarter and 1e-2 (rad or m).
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
struct Violation {
    count: usize,
    first: f64,
    worst: f64,
}

/// Scans `value(row)` against `inside`; the worst value is the one farthest out (`score`).
fn scan(
    rows: &[LogRow],
    value: impl Fn(&LogRow) -> f64,
    inside: impl Fn(f64) -> bool,
    score: impl Fn(f64) -> f64,
) -> Option<Violation> {
    let mut v: Option<Violation> = None;
    for r in rows {
        let x = value(r);
        if inside(x) {
            continue;
        }
        match &mut v {
            None => {
                v = Some(Violation {
                    count: 1,
                    first: r.t,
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
    v
}

/// The warnings of a finished run from its log.
pub fn after_run(ctx: &RunContext, rows: &[LogRow]) -> Vec<Warning> {
    let mut out = Vec::new();
    let total = rows.len();
    if let Some(w) = lyapunov(ctx, rows) {
        out.push(w);
    }
    for (i, name) in ctx.joints.iter().enumerate() {
        let jn = Some(name.as_str());
        if let Some(w) = growing(name, i, rows) {
            out.push(w);
        }
        let (lo, hi) = ctx.position[i];
        if lo.is_finite() || hi.is_finite() {
            let mid = 0.5 * (lo + hi);
            if let Some(v) = scan(
                rows,
                |r| r.q[i],
                |x| (lo..=hi).contains(&x),
                |x| (x - mid).abs(),
            ) {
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
        }
        let vmax = ctx.velocity[i];
        if vmax.is_finite()
            && let Some(v) = scan(rows, |r| r.qd[i], |x| x.abs() <= vmax, f64::abs)
        {
            out.push(Warning::new(
                "velocity_limit",
                jn,
                Some(v.first),
                format!(
                    "joint {name} exceeded its URDF velocity limit {vmax} at {} of {total} log \
                     samples, first at t = {} s, worst qd = {}: slow the reference or lower \
                     the rates of the weights (lambda_q, lambda_z)",
                    v.count, v.first, v.worst
                ),
            ));
        }
        let emax = ctx.effort[i];
        if !emax.is_finite() {
            continue;
        }
        if ctx.clipping {
            let at = |x: f64| x.abs() >= emax * (1.0 - 1e-12);
            if let Some(v) = scan(rows, |r| r.tau[i], |x| !at(x), f64::abs) {
                out.push(Warning::new(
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
                ));
            }
        } else if let Some(v) = scan(rows, |r| r.tau[i], |x| x.abs() <= emax, f64::abs) {
            out.push(Warning::new(
                "effort_limit",
                jn,
                Some(v.first),
                format!(
                    "joint {name} needed |tau| above its URDF effort limit {emax} at {} of \
                     {total} log samples, first at t = {} s, worst tau = {}: a real drive \
                     saturates; raise R, slow the reference, or set integrator.torque_limits",
                    v.count, v.first, v.worst
                ),
            ));
        }
    }
    out
}

fn lyapunov(ctx: &RunContext, rows: &[LogRow]) -> Option<Warning> {
    if !ctx.exact_optimal || ctx.control_period.is_some() || ctx.clipping {
        return None;
    }
    let v0 = rows.first()?.v;
    let mut vmin = f64::INFINITY;
    let (mut rise, mut at) = (0.0, 0.0);
    for r in rows {
        vmin = vmin.min(r.v);
        if r.v - vmin > rise {
            rise = r.v - vmin;
            at = r.t;
        }
    }
    (rise > V_RISE_TOLERANCE * v0).then(|| {
        Warning::new(
            "lyapunov_increase",
            None,
            Some(at),
            format!(
                "V rose by {rise:.4e} (more than {V_RISE_TOLERANCE:e} V(0) = {:.4e}) by t = {at} \
                 s under the optimal law on the plant's own model, which Theorem 2 excludes \
                 (dV/dt = -L(x~, u*) <= 0): the integration is not accurate enough; tighten \
                 integrator.rtol/atol or lower integrator.h",
                V_RISE_TOLERANCE * v0
            ),
        )
    })
}

fn growing(name: &str, i: usize, rows: &[LogRow]) -> Option<Warning> {
    let q4 = rows.len() / 4;
    if q4 < 2 {
        return None;
    }
    let peak = |s: &[LogRow]| {
        s.iter()
            .map(|r| (r.q[i] - r.q_r[i]).abs())
            .fold(0.0, f64::max)
    };
    let (early, late) = (peak(&rows[..q4]), peak(&rows[rows.len() - q4..]));
    let t = rows[rows.len() - q4].t;
    (late > GROWTH_FACTOR * early && late > GROWTH_FLOOR).then(|| {
        Warning::new(
            "tracking_error_growing",
            Some(name),
            Some(t),
            format!(
                "the tracking error of joint {name} grew from a peak {early:.4e} in the first \
                 quarter of the run to {late:.4e} in the last: the loop is unstable or \
                 saturated; see the stability and clipping warnings, raise R or control faster"
            ),
        )
    })
}
