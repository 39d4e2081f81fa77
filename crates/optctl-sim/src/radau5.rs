//! The implicit Runge-Kutta method Radau IIA of order 5 (3-stage collocation at the Radau
//! points) for stiff systems, after Hairer & Wanner's code RADAU5 ("Solving ODEs II",
//! sec. IV.8): simplified Newton iterations on the transformed stage system (one real
//! n x n and one complex n x n matrix, the complex one solved as its real 2n x 2n form),
//! a finite-difference Jacobian kept across steps while the Newton iterations converge
//! fast, the embedded error estimate (IV.8.19) with the refined estimate after a
//! rejection, Gustafsson's predictive step control and the collocation polynomial as dense
//! output. Allocation-free after [`Radau5::new`].

use crate::dopri5::{StepStats, Tolerances};
use crate::error::SimError;
use crate::lu::Lu;
use crate::ode::OdeSystem;
use crate::stepper::AdaptiveMethod;

const SQ6: f64 = 2.449_489_742_783_178;
const C1: f64 = (4.0 - SQ6) / 10.0;
const C2: f64 = (4.0 + SQ6) / 10.0;
const C1M1: f64 = C1 - 1.0;
const C2M1: f64 = C2 - 1.0;
const C1MC2: f64 = C1 - C2;
const DD1: f64 = -(13.0 + 7.0 * SQ6) / 3.0;
const DD2: f64 = (-13.0 + 7.0 * SQ6) / 3.0;
const DD3: f64 = -1.0 / 3.0;
// T and T^-1 transform the Radau IIA matrix A^-1 to block diagonal form (RADAU5).
const T11: f64 = 9.123_239_487_089_294e-2;
const T12: f64 = -0.141_255_295_020_954_2;
const T13: f64 = -3.002_919_410_514_742_4e-2;
const T21: f64 = 0.241_717_932_707_107;
const T22: f64 = 0.204_129_352_293_799_93;
const T23: f64 = 0.382_942_112_757_261_9;
const T31: f64 = 0.966_048_182_615_093;
const TI11: f64 = 4.325_579_890_063_155;
const TI12: f64 = 0.339_199_251_815_809_87;
const TI13: f64 = 0.541_770_539_935_874_9;
const TI21: f64 = -4.178_718_591_551_905;
const TI22: f64 = -0.327_682_820_761_062_4;
const TI23: f64 = 0.476_623_554_500_550_45;
const TI31: f64 = -0.502_872_634_945_786_9;
const TI32: f64 = 2.571_926_949_855_605;
const TI33: f64 = -0.596_039_204_828_224_9;
/// Most Newton iterations per step.
const NIT: usize = 7;
/// Newton contraction below which the Jacobian is kept for the next step.
const THET: f64 = 1e-3;
const SAFE: f64 = 0.9;
/// Step ratio bounds: 1/FACL <= h_new / h <= 1/FACR.
const FACL: f64 = 5.0;
const FACR: f64 = 0.125;
/// h_new / h in [QUOT1, QUOT2] keeps h and the factorizations.
const QUOT1: f64 = 1.0;
const QUOT2: f64 = 1.2;

/// The eigenvalues of A^-1 (Radau IIA): the real one gamma and alpha +- i beta.
fn eigen() -> (f64, f64, f64) {
    let c = 81f64.cbrt();
    let d = 9f64.cbrt();
    let u1 = (6.0 + c - d) / 30.0;
    let alph = (12.0 - c + d) / 60.0;
    let beta = (c + d) * 3f64.sqrt() / 60.0;
    let cno = alph * alph + beta * beta;
    (1.0 / u1, alph / cno, beta / cno)
}

/// Stage vectors of one step.
#[derive(Debug, Clone)]
struct Stages {
    /// Stage increments Z_i = Y_i - y.
    z: [Vec<f64>; 3],
    /// Transformed increments W = T^-1 Z.
    w: [Vec<f64>; 3],
    /// f at the stages.
    k: [Vec<f64>; 3],
}

/// Radau IIA (order 5) state: Jacobian, factorizations, stages and dense output.
#[derive(Debug, Clone)]
pub struct Radau5 {
    tol: Tolerances,
    /// Tolerances as RADAU5 uses them internally: rtol' = 0.1 rtol^(2/3), atol' = rtol' atol / rtol.
    rtol: f64,
    atol: f64,
    fnewt: f64,
    gamma: f64,
    alpha: f64,
    beta: f64,
    jac: Vec<f64>,
    e1: Lu,
    e2: Lu,
    st: Stages,
    y0: Vec<f64>,
    scal: Vec<f64>,
    tmp: Vec<f64>,
    r1: Vec<f64>,
    r23: Vec<f64>,
    ef: Vec<f64>,
    cont: [Vec<f64>; 4],
    t_new: f64,
    h_old: f64,
    h: f64,
    /// Step size of the current factorizations (0 = none).
    h_dec: f64,
    y0_valid: bool,
    have_jac: bool,
    jac_fresh: bool,
    extrapolate: bool,
    first: bool,
    reject: bool,
    theta: f64,
    faccon: f64,
    hacc: f64,
    erracc: f64,
    /// Counters since construction.
    pub stats: StepStats,
}

impl Radau5 {
    /// An integrator for systems of dimension `dim` with tolerances `tol` (rtol, atol in
    /// the same sense as [`crate::Dopri5`]; transformed as RADAU5 does).
    pub fn new(dim: usize, tol: Tolerances) -> Self {
        let z = || vec![0.0; dim];
        let rtol = 0.1 * tol.rtol.powf(2.0 / 3.0);
        let atol = rtol * tol.atol / tol.rtol;
        let fnewt = (10.0 * f64::EPSILON / rtol).max(0.03f64.min(rtol.sqrt()));
        let (gamma, alpha, beta) = eigen();
        Self {
            tol,
            rtol,
            atol,
            fnewt,
            gamma,
            alpha,
            beta,
            jac: vec![0.0; dim * dim],
            e1: Lu::new(dim),
            e2: Lu::new(2 * dim),
            st: Stages {
                z: [z(), z(), z()],
                w: [z(), z(), z()],
                k: [z(), z(), z()],
            },
            y0: z(),
            scal: z(),
            tmp: z(),
            r1: z(),
            r23: vec![0.0; 2 * dim],
            ef: z(),
            cont: [z(), z(), z(), z()],
            t_new: 0.0,
            h_old: 0.0,
            h: 0.0,
            h_dec: 0.0,
            y0_valid: false,
            have_jac: false,
            jac_fresh: false,
            extrapolate: false,
            first: true,
            reject: false,
            theta: THET,
            faccon: 1.0,
            hacc: 0.0,
            erracc: 0.0,
            stats: StepStats::default(),
        }
    }

    /// Sets the next step size (e.g. the last step of the method it takes over from).
    pub fn set_step(&mut self, h: f64) {
        self.h = h;
    }

    /// Forgets f(t, y), the Jacobian and the stage predictor (call when the right-hand
    /// side changes discontinuously, e.g. a new zero-order-hold sample).
    pub fn reset(&mut self) {
        self.y0_valid = false;
        self.have_jac = false;
        self.extrapolate = false;
        self.h_dec = 0.0;
    }

    fn update_scal(&mut self, y: &[f64]) {
        for (s, v) in self.scal.iter_mut().zip(y) {
            *s = self.atol + self.rtol * v.abs();
        }
    }

    /// Forward-difference Jacobian of f at (t, y), column j with the increment
    /// sqrt(eps max(1e-5, |y_j|)) (RADAU5), row-major into `jac`.
    fn jacobian<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<(), SimError> {
        let n = y.len();
        self.tmp.copy_from_slice(y);
        for j in 0..n {
            let delt = (f64::EPSILON * 1e-5f64.max(y[j].abs())).sqrt();
            self.tmp[j] = y[j] + delt;
            let r = sys.deriv(t, &self.tmp, &mut self.ef);
            self.tmp[j] = y[j];
            r?;
            for i in 0..n {
                self.jac[i * n + j] = (self.ef[i] - self.y0[i]) / delt;
            }
        }
        self.stats.evaluations += n;
        self.have_jac = true;
        self.jac_fresh = true;
        self.h_dec = 0.0;
        Ok(())
    }

    /// E1 = (gamma/h) I - J and E2 = ((alpha + i beta)/h) I - J as the real block matrix
    /// [[a I - J, -b I], [b I, a I - J]], both factored; false when one is singular.
    fn decompose(&mut self, h: f64) -> bool {
        let n = self.y0.len();
        let (fac1, a, b) = (self.gamma / h, self.alpha / h, self.beta / h);
        let m1 = self.e1.matrix_mut();
        for (m, j) in m1.iter_mut().zip(&self.jac) {
            *m = -j;
        }
        for i in 0..n {
            m1[i * n + i] += fac1;
        }
        let m2 = self.e2.matrix_mut();
        m2.fill(0.0);
        let w = 2 * n;
        for i in 0..n {
            for j in 0..n {
                let v = -self.jac[i * n + j];
                m2[i * w + j] = v;
                m2[(n + i) * w + n + j] = v;
            }
            m2[i * w + i] += a;
            m2[(n + i) * w + n + i] += a;
            m2[i * w + n + i] = -b;
            m2[(n + i) * w + i] = b;
        }
        self.h_dec = 0.0;
        let ok = self.e1.factor() && self.e2.factor();
        if ok {
            self.h_dec = h;
        }
        ok
    }

    /// Starting stage increments: zero, or the previous collocation polynomial
    /// extrapolated to the new stage points.
    fn predict(&mut self, h: f64) {
        let n = self.y0.len();
        if !self.extrapolate || self.first {
            for s in 0..3 {
                self.st.z[s].fill(0.0);
                self.st.w[s].fill(0.0);
            }
            return;
        }
        let c3q = h / self.h_old;
        let cq = [C1 * c3q, C2 * c3q, c3q];
        for i in 0..n {
            let (a1, a2, a3) = (self.cont[1][i], self.cont[2][i], self.cont[3][i]);
            let mut zi = [0.0; 3];
            for s in 0..3 {
                zi[s] = cq[s] * (a1 + (cq[s] - C2M1) * (a2 + (cq[s] - C1M1) * a3));
                self.st.z[s][i] = zi[s];
            }
            self.st.w[0][i] = TI11 * zi[0] + TI12 * zi[1] + TI13 * zi[2];
            self.st.w[1][i] = TI21 * zi[0] + TI22 * zi[1] + TI23 * zi[2];
            self.st.w[2][i] = TI31 * zi[0] + TI32 * zi[1] + TI33 * zi[2];
        }
    }

    /// Simplified Newton iterations for the stages of the step (t, y, h). Ok(Ok(newt)) on
    /// convergence after `newt` iterations, Ok(Err(factor)) when they diverge or are too
    /// slow: retry with h times `factor`.
    fn newton<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
        h: f64,
    ) -> Result<Result<usize, f64>, SimError> {
        let n = y.len();
        let (fac1, a, b) = (self.gamma / h, self.alpha / h, self.beta / h);
        self.faccon = self.faccon.max(f64::EPSILON).powf(0.8);
        self.theta = THET;
        let (mut dynold, mut thqold) = (0.0f64, 0.0f64);
        let mut newt = 0;
        loop {
            if newt >= NIT {
                return Ok(Err(0.5));
            }
            let cs = [C1, C2, 1.0];
            for s in 0..3 {
                for i in 0..n {
                    self.tmp[i] = y[i] + self.st.z[s][i];
                }
                if sys
                    .deriv(t + cs[s] * h, &self.tmp, &mut self.st.k[s])
                    .is_err()
                {
                    self.stats.evaluations += s + 1;
                    return Ok(Err(0.5));
                }
            }
            self.stats.evaluations += 3;
            let k = &self.st.k;
            let w = &self.st.w;
            for i in 0..n {
                let (k1, k2, k3) = (k[0][i], k[1][i], k[2][i]);
                let g1 = TI11 * k1 + TI12 * k2 + TI13 * k3;
                let g2 = TI21 * k1 + TI22 * k2 + TI23 * k3;
                let g3 = TI31 * k1 + TI32 * k2 + TI33 * k3;
                self.r1[i] = g1 - fac1 * w[0][i];
                self.r23[i] = g2 - a * w[1][i] + b * w[2][i];
                self.r23[n + i] = g3 - b * w[1][i] - a * w[2][i];
            }
            self.e1.solve(&mut self.r1);
            self.e2.solve(&mut self.r23);
            newt += 1;
            let mut acc = 0.0;
            for i in 0..n {
                let s = self.scal[i];
                acc += (self.r1[i] / s).powi(2)
                    + (self.r23[i] / s).powi(2)
                    + (self.r23[n + i] / s).powi(2);
            }
            let dyno = (acc / (3 * n).max(1) as f64).sqrt();
            if !dyno.is_finite() {
                return Ok(Err(0.5));
            }
            if newt > 1 && newt < NIT {
                let thq = dyno / dynold;
                self.theta = if newt == 2 {
                    thq
                } else {
                    (thq * thqold).sqrt()
                };
                thqold = thq;
                if self.theta < 0.99 {
                    self.faccon = self.theta / (1.0 - self.theta);
                    let left = (NIT - 1 - newt) as f64;
                    let dyth = self.faccon * dyno * self.theta.powf(left) / self.fnewt;
                    if dyth >= 1.0 {
                        let qnewt = dyth.clamp(1e-4, 20.0);
                        return Ok(Err(0.8 * qnewt.powf(-1.0 / (4.0 + left))));
                    }
                } else {
                    return Ok(Err(0.5));
                }
            }
            dynold = dyno.max(f64::EPSILON);
            for i in 0..n {
                self.st.w[0][i] += self.r1[i];
                self.st.w[1][i] += self.r23[i];
                self.st.w[2][i] += self.r23[n + i];
                let (w1, w2, w3) = (self.st.w[0][i], self.st.w[1][i], self.st.w[2][i]);
                self.st.z[0][i] = T11 * w1 + T12 * w2 + T13 * w3;
                self.st.z[1][i] = T21 * w1 + T22 * w2 + T23 * w3;
                self.st.z[2][i] = T31 * w1 + w2;
            }
            if self.faccon * dyno <= self.fnewt {
                return Ok(Ok(newt));
            }
        }
    }

    fn scaled_norm(&self, v: &[f64]) -> f64 {
        let acc: f64 = v.iter().zip(&self.scal).map(|(e, s)| (e / s).powi(2)).sum();
        (acc / v.len().max(1) as f64).sqrt().max(1e-10)
    }

    /// The error estimate E1^-1 (f(t, y) + (dd1 Z1 + dd2 Z2 + dd3 Z3) / h) of RADAU5, and
    /// after a rejection (or at the first step) the refined estimate with f(t, y + err).
    fn error<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
        h: f64,
    ) -> Result<f64, SimError> {
        let n = y.len();
        let (h1, h2, h3) = (DD1 / h, DD2 / h, DD3 / h);
        for i in 0..n {
            let f2 = h1 * self.st.z[0][i] + h2 * self.st.z[1][i] + h3 * self.st.z[2][i];
            self.ef[i] = f2;
            self.r1[i] = f2 + self.y0[i];
        }
        self.e1.solve(&mut self.r1);
        let mut err = self.scaled_norm(&self.r1);
        if err >= 1.0 && (self.first || self.reject) {
            for i in 0..n {
                self.tmp[i] = y[i] + self.r1[i];
            }
            sys.deriv(t, &self.tmp, &mut self.st.k[0])?;
            self.stats.evaluations += 1;
            for i in 0..n {
                self.r1[i] = self.st.k[0][i] + self.ef[i];
            }
            self.e1.solve(&mut self.r1);
            err = self.scaled_norm(&self.r1);
        }
        Ok(err)
    }

    /// Takes the converged step: y += Z3 and the collocation polynomial's divided
    /// differences for the dense output.
    fn accept(&mut self, y: &mut [f64]) {
        for i in 0..y.len() {
            let (z1, z2, z3) = (self.st.z[0][i], self.st.z[1][i], self.st.z[2][i]);
            y[i] += z3;
            self.cont[0][i] = y[i];
            self.cont[1][i] = (z2 - z3) / C2M1;
            let ak = (z1 - z2) / C1MC2;
            let acont3 = (ak - z1 / C1) / C2;
            self.cont[2][i] = (ak - self.cont[1][i]) / C1M1;
            self.cont[3][i] = self.cont[2][i] - acont3;
        }
    }

    /// Dense output at `t` within the last accepted step (the collocation polynomial).
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        let s = if self.h_old == 0.0 {
            0.0
        } else {
            (t - self.t_new) / self.h_old
        };
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.cont[0][i]
                + s * (self.cont[1][i]
                    + (s - C2M1) * (self.cont[2][i] + (s - C1M1) * self.cont[3][i]));
        }
    }

    /// One step of size h without error control (for order tests): a fresh Jacobian,
    /// Newton iterations from zero to convergence. An error when they do not converge.
    pub fn fixed_step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        y: &mut [f64],
    ) -> Result<(), SimError> {
        sys.deriv(t, y, &mut self.y0)?;
        self.stats.evaluations += 1;
        self.update_scal(y);
        self.jacobian(sys, t, y)?;
        self.first = true;
        let fail = || {
            SimError::Config(format!(
                "Radau IIA: the Newton iterations did not converge at t = {t} s with h = {h} s"
            ))
        };
        if !self.decompose(h) {
            return Err(fail());
        }
        self.predict(h);
        if self.newton(sys, t, y, h)?.is_err() {
            return Err(fail());
        }
        self.accept(y);
        self.t_new = t + h;
        self.h_old = h;
        self.stats.accepted += 1;
        self.y0_valid = false;
        Ok(())
    }

    /// After a failed attempt (Newton failure or error too large, counted as rejected
    /// steps): a new factorization at the new h, and a new Jacobian unless the current one
    /// was computed at this step's start.
    fn retry(&mut self) {
        self.reject = true;
        self.h_dec = 0.0;
        if !self.jac_fresh {
            self.have_jac = false;
        }
    }
}

impl AdaptiveMethod for Radau5 {
    /// Radau IIA attempts: Jacobian and factorizations when due, the simplified Newton
    /// iterations, the error estimate and Gustafsson's predictive step control; a failed
    /// attempt retries with a smaller h (see `retry`).
    fn attempt_until_accepted<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
    ) -> Result<(), SimError> {
        let cfac = SAFE * (1 + 2 * NIT) as f64;
        loop {
            let (h, last) = crate::stepper::step_to(self.h, &self.tol, *t, t_end)?;
            if !self.have_jac {
                self.jacobian(sys, *t, y)?;
            }
            if self.h_dec != h && !self.decompose(h) {
                self.h = 0.5 * h;
                self.retry();
                continue;
            }
            self.predict(h);
            let newt = match self.newton(sys, *t, y, h)? {
                Ok(newt) => newt,
                Err(factor) => {
                    self.stats.rejected += 1;
                    self.h = h * factor;
                    self.retry();
                    continue;
                }
            };
            let err = self.error(sys, *t, y, h)?;
            let fac = SAFE.min(cfac / (newt + 2 * NIT) as f64);
            let mut quot = (err.powf(0.25) / fac).clamp(FACR, FACL);
            if err >= 1.0 {
                self.stats.rejected += 1;
                let factor = if self.first { 0.1 } else { 1.0 / quot };
                self.h = h * factor;
                self.retry();
                continue;
            }
            if self.stats.accepted > 0 && self.hacc > 0.0 {
                let facgus = (self.hacc / h) * (err * err / self.erracc).powf(0.25) / SAFE;
                quot = quot.max(facgus.clamp(FACR, FACL));
            }
            self.hacc = h;
            self.erracc = err.max(1e-2);
            self.accept(y);
            self.t_new = if last { t_end } else { *t + h };
            *t = self.t_new;
            self.h_old = h;
            self.stats.accepted += 1;
            self.first = false;
            self.extrapolate = true;
            self.jac_fresh = false;
            self.update_scal(y);
            sys.deriv(*t, y, &mut self.y0)?;
            self.stats.evaluations += 1;
            let mut hnew = (h / quot).min(self.tol.h_max);
            if self.reject {
                hnew = hnew.min(h);
            }
            self.reject = false;
            let qt = hnew / h;
            let keep = self.theta <= THET && (QUOT1..=QUOT2).contains(&qt);
            self.h = if last {
                self.h.min(hnew.max(h))
            } else if keep {
                h
            } else {
                hnew
            };
            if self.theta > THET {
                self.have_jac = false;
            }
            return Ok(());
        }
    }

    fn stale_start(&mut self) -> Option<&mut [f64]> {
        (!self.y0_valid).then_some(self.y0.as_mut_slice())
    }

    fn stats_mut(&mut self) -> &mut StepStats {
        &mut self.stats
    }

    /// y0 holds f(t, y); the error scaling at y; RADAU5's first step 1e-6 when none is set.
    fn started<S: OdeSystem + ?Sized>(
        &mut self,
        _sys: &mut S,
        _t: f64,
        y: &[f64],
    ) -> Result<(), SimError> {
        self.y0_valid = true;
        self.update_scal(y);
        if self.h <= 0.0 {
            self.h = 1e-6;
        }
        Ok(())
    }
}
