//! Explicit reference trajectories (assumption A2): hold, step, sine per joint and
//! quintic point-to-point. Each gives `q_r, qd_r, qdd_r` in closed form.

use crate::error::{CtrlError, check_vec};
use crate::reference::{RefSample, Reference};

/// Closed-form reference trajectories.
#[derive(Debug, Clone, PartialEq)]
pub enum Trajectory {
    /// `q_r = q` for all t (the paper's example holds `q_r = 0`).
    Hold {
        /// The held position q_r \[rad or m per joint\].
        q: Vec<f64>,
    },
    /// `q_r = before` for t < t_step, `after` from then on; `qd_r = qdd_r = 0`
    /// (the impulse at the switch is not represented).
    Step {
        /// Switching time \[s\].
        t_step: f64,
        /// q_r before the switch.
        before: Vec<f64>,
        /// q_r from the switch on.
        after: Vec<f64>,
    },
    /// Per joint `q_r = offset + amplitude sin(2 pi freq t + phase)` (sine and cosine
    /// together by [`optctl_dyn::trig::sin_cos_f64`], within 1 ulp of `f64::sin_cos`).
    Sine {
        /// Mean position per joint.
        offset: Vec<f64>,
        /// Amplitude per joint.
        amplitude: Vec<f64>,
        /// Frequency per joint \[Hz\].
        freq_hz: Vec<f64>,
        /// Phase per joint \[rad\].
        phase: Vec<f64>,
    },
    /// Minimum-jerk quintic from `q0` at `t0` to `q1` at `t1`, at rest at both ends,
    /// `s(u) = 10u^3 - 15u^4 + 6u^5`; held before t0 and after t1.
    Quintic {
        /// Start position (held before `t0`).
        q0: Vec<f64>,
        /// End position (held after `t1`).
        q1: Vec<f64>,
        /// Start time \[s\].
        t0: f64,
        /// End time \[s\], after `t0`.
        t1: f64,
    },
}

impl Trajectory {
    /// Checks sizes (all vectors of length n), finiteness and time ordering.
    pub fn validate(&self) -> Result<(), CtrlError> {
        let n = self.dof();
        match self {
            Trajectory::Hold { q } => check_vec("hold.q", q, n),
            Trajectory::Step {
                t_step,
                before,
                after,
            } => {
                check_vec("step.before", before, n)?;
                check_vec("step.after", after, n)?;
                finite_time("step.t_step", *t_step)
            }
            Trajectory::Sine {
                offset,
                amplitude,
                freq_hz,
                phase,
            } => {
                check_vec("sine.offset", offset, n)?;
                check_vec("sine.amplitude", amplitude, n)?;
                check_vec("sine.freq_hz", freq_hz, n)?;
                check_vec("sine.phase", phase, n)
            }
            Trajectory::Quintic { q0, q1, t0, t1 } => {
                check_vec("quintic.q0", q0, n)?;
                check_vec("quintic.q1", q1, n)?;
                finite_time("quintic.t0", *t0)?;
                finite_time("quintic.t1", *t1)?;
                if t1 <= t0 {
                    return Err(CtrlError::Trajectory(format!(
                        "quintic.t1 = {t1} must be later than quintic.t0 = {t0}"
                    )));
                }
                Ok(())
            }
        }
    }
}

fn finite_time(name: &str, t: f64) -> Result<(), CtrlError> {
    if t.is_finite() {
        Ok(())
    } else {
        Err(CtrlError::NonFinite {
            name: name.into(),
            index: 0,
        })
    }
}

impl Reference for Trajectory {
    fn dof(&self) -> usize {
        match self {
            Trajectory::Hold { q } => q.len(),
            Trajectory::Step { after, .. } => after.len(),
            Trajectory::Sine { offset, .. } => offset.len(),
            Trajectory::Quintic { q0, .. } => q0.len(),
        }
    }

    fn sample(&mut self, t: f64, _state: &[f64], out: &mut RefSample) {
        match &*self {
            Trajectory::Hold { q } => {
                out.q.copy_from_slice(q);
                out.qd.fill(0.0);
                out.qdd.fill(0.0);
            }
            Trajectory::Step {
                t_step,
                before,
                after,
            } => {
                out.q
                    .copy_from_slice(if t < *t_step { before } else { after });
                out.qd.fill(0.0);
                out.qdd.fill(0.0);
            }
            Trajectory::Sine {
                offset,
                amplitude,
                freq_hz,
                phase,
            } => {
                // All slices cut to n once: the loop indexes without bounds checks.
                let n = offset.len();
                let (amplitude, freq_hz, phase) = (&amplitude[..n], &freq_hz[..n], &phase[..n]);
                let (q, qd, qdd) = (&mut out.q[..n], &mut out.qd[..n], &mut out.qdd[..n]);
                for i in 0..n {
                    let w = 2.0 * std::f64::consts::PI * freq_hz[i];
                    let (s, c) = optctl_dyn::trig::sin_cos_f64(w * t + phase[i]);
                    q[i] = offset[i] + amplitude[i] * s;
                    qd[i] = amplitude[i] * w * c;
                    qdd[i] = -amplitude[i] * w * w * s;
                }
            }
            Trajectory::Quintic { q0, q1, t0, t1 } => {
                let d = t1 - t0;
                let u = ((t - t0) / d).clamp(0.0, 1.0);
                let (u2, u3) = (u * u, u * u * u);
                let s = u3 * (10.0 - 15.0 * u + 6.0 * u2);
                let sd = 30.0 * u2 * (1.0 - u) * (1.0 - u) / d;
                let sdd = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (d * d);
                for i in 0..q0.len() {
                    let dq = q1[i] - q0[i];
                    out.q[i] = q0[i] + dq * s;
                    out.qd[i] = dq * sd;
                    out.qdd[i] = dq * sdd;
                }
            }
        }
    }
}
