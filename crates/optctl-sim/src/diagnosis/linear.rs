//! Before a run: the closed loop linearized in the error state (q~, q~') with thetahat
//! frozen, plant and controller's model each as the scenario gives them.
//!
//! Algorithm, at a pose (t, q, qd) with zero tracking error: q(0), qd(0) at t = 0 with the
//! reference pinned there (q_r = q(0), qd_r = qd(0), qdd_r = qdd_r(0): a start off the
//! reference is not an equilibrium of the error dynamics, and a Jacobian there mixes in
//! terms proportional to the error; a reference with an internal state is not pinned),
//! and q = q_r(t), qd = qd_r(t) at sampled times along the reference:
//! 1. `A_cl` = d(qd, qdd)/d(q, qd) of the closed loop by central differences (the
//!    reference sample q_r(t) fixed, so this is the Jacobian in (q~, q~')).
//! 2. `A_p`, the same with the torque held at its value at the pose (the plant alone);
//!    `BK = A_cl - A_p` is the controller's feedback through the plant's input matrix.
//! 3. Continuous: eigenvalues of `A_cl`; time constants -1/Re(lambda).
//! 4. Sampled-data with zero-order hold at period h: the torque computed at t_k is held,
//!    so `x_{k+1} = (Phi(h) + Gamma(h) BK) x_k` with `Phi = e^{A_p h}`,
//!    `Gamma = int_0^h e^{A_p s} ds`; both are blocks of
//!    `exp([[A_p, BK], [0, 0]] h) = [[Phi, Gamma BK], [0, I]]`. The spectral radius of
//!    `Phi + Gamma BK` decides stability; the largest stable period is its first crossing
//!    of 1 as h grows (geometric scan from 1e-7 s, then bisection).

use nalgebra::DMatrix;

use optctl_ctrl::{RefSample, Reference};

use super::Warning;
use super::context::RunContext;
use crate::closed_loop::ClosedLoop;
use crate::error::SimError;
use crate::ode::OdeSystem;

/// Number of poses sampled along q_r (besides q(0)).
pub const POSES: usize = 20;

/// Longest control period the scan considers \[s\].
pub const MAX_PERIOD: f64 = 10.0;

/// The linearization at one pose.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearPoint {
    /// Time of the pose \[s\].
    pub t: f64,
    /// Whether this is q(0) (else q = q_r(t)).
    pub initial: bool,
    /// Eigenvalues of the continuous loop (re, im), by decreasing real part.
    pub eigenvalues: Vec<(f64, f64)>,
    /// Spectral radius of the ZOH loop at the run's control period (None: continuous).
    pub radius: Option<f64>,
    /// Largest stable control period \[s\] (None: stable up to [`MAX_PERIOD`]; 0: not
    /// stable even continuously).
    pub max_period: Option<f64>,
}

impl LinearPoint {
    /// Largest real part of the continuous eigenvalues.
    pub fn max_real(&self) -> f64 {
        self.eigenvalues.first().map_or(f64::NAN, |e| e.0)
    }
    /// Time constants -1/Re(lambda) \[s\] of the continuous loop, fastest first.
    pub fn time_constants(&self) -> Vec<f64> {
        let mut tc: Vec<f64> = self.eigenvalues.iter().map(|e| -1.0 / e.0).collect();
        tc.sort_by(f64::total_cmp);
        tc
    }
}

/// The linear analysis of a run: q(0), then the worst sampled pose.
#[derive(Debug, Clone, PartialEq)]
pub struct Stability {
    /// At q(0), t = 0.
    pub initial: LinearPoint,
    /// The sampled pose on q_r with the largest spectral radius (sampled-data) or the
    /// largest real part (continuous).
    pub worst: LinearPoint,
    /// Warnings: `unstable_linearization` or `sampled_data_unstable`.
    pub warnings: Vec<Warning>,
}

struct Jacobians {
    a_cl: DMatrix<f64>,
    a_p: DMatrix<f64>,
}

/// Central-difference Jacobian of (qd, qdd) in (q, qd) at `x`; with `held`, the torque is
/// held at its value at `x`.
fn jacobian(cl: &mut ClosedLoop, t: f64, x: &[f64], held: bool) -> Result<DMatrix<f64>, SimError> {
    let n = cl.dof();
    let dim = cl.dim();
    if held {
        cl.sample_controller(t, x)?;
    }
    let mut xp = x.to_vec();
    let (mut fp, mut fm) = (vec![0.0; dim], vec![0.0; dim]);
    let mut jac = DMatrix::zeros(2 * n, 2 * n);
    for j in 0..2 * n {
        let e = 1e-6 * x[j].abs().max(1.0);
        xp[j] = x[j] + e;
        cl.deriv(t, &xp, &mut fp)?;
        xp[j] = x[j] - e;
        cl.deriv(t, &xp, &mut fm)?;
        xp[j] = x[j];
        for i in 0..2 * n {
            jac[(i, j)] = (fp[i] - fm[i]) / (2.0 * e);
        }
    }
    cl.release_hold();
    Ok(jac)
}

/// The closed loop's Jacobian and, when `plant` (the ZOH radius or the scan needs it),
/// the plant's (else an empty matrix).
fn jacobians(cl: &mut ClosedLoop, t: f64, x: &[f64], plant: bool) -> Result<Jacobians, SimError> {
    let a_cl = jacobian(cl, t, x, false)?;
    let a_p = if plant {
        jacobian(cl, t, x, true)?
    } else {
        DMatrix::zeros(0, 0)
    };
    Ok(Jacobians { a_cl, a_p })
}

/// Most QR sweeps of the Schur decomposition before giving up.
const SCHUR_ITERATIONS: usize = 2_000;

/// Eigenvalues (re, im) by the real Schur form; None when an entry is not finite or the
/// iteration does not converge.
fn try_eigenvalues(a: &DMatrix<f64>) -> Option<Vec<(f64, f64)>> {
    if a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    // The QR iteration may stall at the strictest deflation tolerance: relax it.
    let schur = [f64::EPSILON, 1e-13, 1e-11]
        .into_iter()
        .find_map(|eps| nalgebra::linalg::Schur::try_new(a.clone(), eps, SCHUR_ITERATIONS))?;
    Some(
        schur
            .complex_eigenvalues()
            .iter()
            .map(|z| (z.re, z.im))
            .collect(),
    )
}

fn eigenvalues(a: &DMatrix<f64>) -> Vec<(f64, f64)> {
    let mut ev = try_eigenvalues(a).unwrap_or_else(|| vec![(f64::NAN, f64::NAN); a.nrows()]);
    ev.sort_by(|a, b| b.0.total_cmp(&a.0));
    ev
}

/// Spectral radius of the ZOH loop `Phi(h) + Gamma(h) BK` (see the module text).
pub fn zoh_radius(a_p: &DMatrix<f64>, bk: &DMatrix<f64>, h: f64) -> f64 {
    let m = a_p.nrows();
    let mut aug = DMatrix::zeros(2 * m, 2 * m);
    aug.view_mut((0, 0), (m, m)).copy_from(&(a_p * h));
    aug.view_mut((0, m), (m, m)).copy_from(&(bk * h));
    let e = aug.exp();
    let f = e.view((0, 0), (m, m)) + e.view((0, m), (m, m));
    match try_eigenvalues(&f) {
        Some(ev) => ev.iter().map(|z| z.0.hypot(z.1)).fold(0.0, f64::max),
        // Not finite (the exponential overflowed) or no convergence: Gelfand's formula
        // rho = lim ||F^k||^(1/k) with k = 2^20 by repeated squaring (normalized).
        None if f.iter().all(|x| x.is_finite()) => {
            let mut g = f;
            let mut log_scale = 0.0;
            for k in 0..20 {
                let nrm = g.norm();
                if !(nrm > 0.0 && nrm.is_finite()) {
                    return if nrm == 0.0 { 0.0 } else { f64::INFINITY };
                }
                log_scale += nrm.ln() / f64::powi(2.0, k);
                g /= nrm;
                g = &g * &g;
            }
            log_scale.exp()
        }
        None => f64::INFINITY,
    }
}

/// The first period at which the ZOH radius reaches 1 (None below [`MAX_PERIOD`]).
pub fn max_stable_period(a_p: &DMatrix<f64>, bk: &DMatrix<f64>) -> Option<f64> {
    let mut lo = 0.0;
    let mut h = 1e-7;
    while h <= MAX_PERIOD {
        if zoh_radius(a_p, bk, h) >= 1.0 {
            let mut hi = h;
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if zoh_radius(a_p, bk, mid) >= 1.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return Some(lo);
        }
        lo = h;
        h *= 1.1;
    }
    None
}

fn point(
    cl: &mut ClosedLoop,
    t: f64,
    x: &[f64],
    initial: bool,
    period: Option<f64>,
    with_max_period: bool,
) -> Result<(LinearPoint, Jacobians), SimError> {
    // Continuously without the scan only the closed loop's eigenvalues are asked for.
    let jac = jacobians(cl, t, x, period.is_some() || with_max_period)?;
    let eig = eigenvalues(&jac.a_cl);
    let radius = period.map(|h| zoh_radius(&jac.a_p, &(&jac.a_cl - &jac.a_p), h));
    let mut p = LinearPoint {
        t,
        initial,
        eigenvalues: eig,
        radius,
        max_period: None,
    };
    if with_max_period {
        p.max_period = scan_period(&p, &jac);
    }
    Ok((p, jac))
}

/// A reference held at one sample at every time.
#[derive(Clone)]
struct Pinned(RefSample);

impl Reference for Pinned {
    fn dof(&self) -> usize {
        self.0.q.len()
    }
    fn sample(&mut self, _t: f64, _state: &[f64], out: &mut RefSample) {
        out.q.copy_from_slice(&self.0.q);
        out.qd.copy_from_slice(&self.0.qd);
        out.qdd.copy_from_slice(&self.0.qdd);
    }
}

/// Pins `cl`'s reference at the pose of `x0` (q_r = q(0), qd_r = qd(0), the reference's
/// qdd_r(0)), so the tracking error is zero at `x0`, and returns the reference it replaced.
/// None, `cl` unchanged, when `x0` is already on the reference or the reference has an
/// internal state.
fn pin_reference(cl: &mut ClosedLoop, x0: &[f64]) -> Result<Option<Box<dyn Reference>>, SimError> {
    let n = cl.dof();
    let r = reference_sample(cl, 0.0, x0)?;
    if r.q[..] == x0[..n] && r.qd[..] == x0[n..2 * n] {
        return Ok(None);
    }
    let sample = RefSample {
        q: x0[..n].to_vec(),
        qd: x0[n..2 * n].to_vec(),
        qdd: r.qdd,
    };
    Ok(cl.replace_reference(Box::new(Pinned(sample))).ok())
}

/// The reference sample at time `t` (read through one evaluation of the loop at `x0`, whose
/// reference state it uses).
fn reference_sample(cl: &mut ClosedLoop, t: f64, x0: &[f64]) -> Result<RefSample, SimError> {
    let mut dx = vec![0.0; x0.len()];
    cl.deriv(t, x0, &mut dx)?;
    Ok(cl.outputs().r.clone())
}

/// The state at a pose on the reference at time `t`: `x0` with q = q_r(t), qd = qd_r(t).
fn on_reference(cl: &mut ClosedLoop, t: f64, x0: &[f64]) -> Result<Vec<f64>, SimError> {
    let n = cl.dof();
    let r = reference_sample(cl, t, x0)?;
    let mut x = x0.to_vec();
    x[..n].copy_from_slice(&r.q);
    x[n..2 * n].copy_from_slice(&r.qd);
    Ok(x)
}

fn badness(p: &LinearPoint) -> f64 {
    p.radius.unwrap_or_else(|| p.max_real())
}

/// Linearizes a copy of `cl` at q(0) (from `x0`) and at [`POSES`] poses on q_r over
/// `[0, t_end]`; returns both points and the warnings. A stateful reference (a reference
/// model) is sampled with its initial state.
pub fn analyze(
    cl: &ClosedLoop,
    x0: &[f64],
    t_end: f64,
    ctx: &RunContext,
) -> Result<Stability, SimError> {
    analyze_with(cl, x0, t_end, ctx, true)
}

/// As [`analyze`]; with `scan = false` the largest stable periods (the scans of
/// [`max_stable_period`], most of the cost) are computed only when a
/// `sampled_data_unstable` warning quotes them, else left `None`: the warnings are those
/// of [`analyze`] (a sweep row needs the warnings, not the periods).
pub fn analyze_with(
    cl: &ClosedLoop,
    x0: &[f64],
    t_end: f64,
    ctx: &RunContext,
    scan: bool,
) -> Result<Stability, SimError> {
    let mut cl = cl.clone();
    cl.reset_run();
    let period = ctx.control_period;
    let original = pin_reference(&mut cl, x0)?;
    let (mut initial, jac0) = point(&mut cl, 0.0, x0, true, period, scan)?;
    if let Some(r) = original {
        cl.replace_reference(r)?;
    }
    let mut worst: Option<LinearPoint> = None;
    for k in 0..=POSES {
        let t = t_end * k as f64 / POSES as f64;
        let x = on_reference(&mut cl, t, x0)?;
        let (p, _) = point(&mut cl, t, &x, false, period, false)?;
        if worst.as_ref().is_none_or(|w| badness(&p) > badness(w)) {
            worst = Some(p);
        }
    }
    let mut worst = worst.unwrap_or_else(|| initial.clone());
    let quoted = scan || (period.is_some() && needs_periods(&initial, &worst));
    if quoted {
        if !scan {
            initial.max_period = scan_period(&initial, &jac0);
        }
        // The largest stable period of the worst pose (only there: the scan is the cost).
        let x = on_reference(&mut cl, worst.t, x0)?;
        worst = point(&mut cl, worst.t, &x, false, period, true)?.0;
    }
    let warnings = warnings(&initial, &worst, ctx);
    Ok(Stability {
        initial,
        worst,
        warnings,
    })
}

/// Whether [`warnings`] quotes the largest stable periods: no continuous instability and
/// a sampled-data radius at least 1 (the radius of the worst pose does not depend on its
/// scan).
fn needs_periods(initial: &LinearPoint, worst: &LinearPoint) -> bool {
    let pts = [initial, worst];
    pts.iter().all(|p| !(p.max_real() >= 0.0))
        && pts.iter().any(|p| p.radius.is_some_and(|r| r >= 1.0))
}

/// The largest stable period of a point from its Jacobians (as [`point`] with the scan).
fn scan_period(p: &LinearPoint, jac: &Jacobians) -> Option<f64> {
    if p.eigenvalues.first().is_some_and(|e| e.0 >= 0.0) {
        Some(0.0)
    } else {
        max_stable_period(&jac.a_p, &(&jac.a_cl - &jac.a_p))
    }
}

fn fmt_period(h: Option<f64>) -> String {
    match h {
        Some(h) if h > 0.0 => format!("{h:.4e} s ({:.1} Hz)", 1.0 / h),
        Some(_) => "none (the continuous loop is already unstable)".into(),
        None => format!("above {MAX_PERIOD} s"),
    }
}

fn warnings(initial: &LinearPoint, worst: &LinearPoint, ctx: &RunContext) -> Vec<Warning> {
    let mut out = Vec::new();
    let place = |p: &LinearPoint| {
        if p.initial {
            "at q(0)".to_string()
        } else {
            format!("at the pose q_r(t = {:.4} s)", p.t)
        }
    };
    let pts = [initial, worst];
    let fastest = pts
        .iter()
        .flat_map(|p| p.eigenvalues.iter())
        .map(|e| -e.0)
        .fold(0.0, f64::max);
    let h_max = pts
        .iter()
        .filter_map(|p| p.max_period)
        .fold(None, |m: Option<f64>, h| Some(m.map_or(h, |m| m.min(h))));
    for p in pts {
        if p.max_real() >= 0.0 {
            out.push(Warning::new(
                "unstable_linearization",
                None,
                None,
                format!(
                    "the continuous closed loop linearized {} (thetahat frozen) has an \
                     eigenvalue with real part {:.4e} >= 0: the controller's model or the \
                     weights do not stabilize the plant there; check [controller.model] \
                     against [plant], or raise R{}",
                    place(p),
                    p.max_real(),
                    if ctx.adaptive {
                        " (with thetahat frozen at thetahat(0): the adaptation (49) may \
                         still stabilize the run as thetahat converges)"
                    } else {
                        ""
                    }
                ),
            ));
            return out;
        }
    }
    if let Some(h) = ctx.control_period {
        let bad = pts.iter().filter(|p| p.radius.is_some_and(|r| r >= 1.0));
        if let Some(p) =
            bad.max_by(|a, b| a.radius.unwrap_or(0.0).total_cmp(&b.radius.unwrap_or(0.0)))
        {
            let factor = h_max.map_or(f64::NAN, |hm| h / hm);
            out.push(Warning::new(
                "sampled_data_unstable",
                None,
                None,
                format!(
                    "the sampled-data loop at {:.1} Hz (period {h:e} s, zero-order hold) is \
                     unstable {}: spectral radius {:.6} > 1 of the loop linearized with \
                     thetahat frozen; the largest stable control period is {}; the fastest \
                     closed-loop rate is {fastest:.4e} 1/s (time constant {:.3e} s), set by \
                     R^-1 through M^-1: raise R by a factor of about {factor:.3} or more \
                     (the fast rate scales as 1/R), or control at >= {} Hz",
                    1.0 / h,
                    place(p),
                    p.radius.unwrap_or(f64::NAN),
                    fmt_period(h_max),
                    1.0 / fastest,
                    h_max.map_or("a higher rate".to_string(), |hm| format!("{:.1}", 1.0 / hm)),
                ),
            ));
        }
    }
    out
}
