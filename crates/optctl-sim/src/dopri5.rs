//! The Dormand-Prince 5(4) embedded Runge-Kutta method (Dormand & Prince 1980) with
//! error control (local extrapolation, FSAL) and Hairer's 4th-order dense output
//! (Hairer, Norsett, Wanner, "Solving ODEs I", sec. II.6, code DOPRI5).

use crate::error::SimError;
use crate::ode::OdeSystem;
use crate::stepper::AdaptiveMethod;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Tolerances and step limits of [`Dopri5`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Largest step \[s\].
    pub h_max: f64,
    /// Smallest step before reporting underflow \[s\].
    pub h_min: f64,
    /// Step budget for one `advance`.
    pub max_steps: usize,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            rtol: 1e-9,
            atol: 1e-12,
            h_max: 0.1,
            h_min: 1e-14,
            max_steps: 10_000_000,
        }
    }
}

/// Counters of an integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StepStats {
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

/// Dormand-Prince 5(4) state: stages, the last accepted step and its dense output.
#[derive(Debug, Clone)]
pub struct Dopri5 {
    tol: Tolerances,
    k: [Vec<f64>; 7],
    y_new: Vec<f64>,
    tmp: Vec<f64>,
    /// Argument of the sixth stage (for the stiffness estimate).
    ysti: Vec<f64>,
    cont: [Vec<f64>; 5],
    /// Start and length of the last accepted step (for dense output).
    t_old: f64,
    h_old: f64,
    h: f64,
    fsal_valid: bool,
    /// Counters since construction.
    pub stats: StepStats,
}

impl Dopri5 {
    /// An integrator for systems of dimension `dim`.
    pub fn new(dim: usize, tol: Tolerances) -> Self {
        let z = || vec![0.0; dim];
        Self {
            tol,
            k: [z(), z(), z(), z(), z(), z(), z()],
            y_new: z(),
            tmp: z(),
            ysti: z(),
            cont: [z(), z(), z(), z(), z()],
            t_old: 0.0,
            h_old: 0.0,
            h: 0.0,
            fsal_valid: false,
            stats: StepStats::default(),
        }
    }

    /// Forgets the stored derivative (call when the right-hand side changes
    /// discontinuously, e.g. a new zero-order-hold sample).
    pub fn reset(&mut self) {
        self.fsal_valid = false;
    }

    fn err_norm(&self, y: &[f64]) -> f64 {
        let mut acc = 0.0;
        let n = y.len();
        let (y_new, tmp) = (&self.y_new[..n], &self.tmp[..n]);
        for i in 0..n {
            let sk = self.tol.atol + self.tol.rtol * y[i].abs().max(y_new[i].abs());
            let e = tmp[i] / sk;
            acc += e * e;
        }
        (acc / y.len().max(1) as f64).sqrt()
    }

    /// Hairer's starting step heuristic.
    fn initial_step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<f64, SimError> {
        let n = y.len().max(1) as f64;
        let (mut dnf, mut dny) = (0.0, 0.0);
        for i in 0..y.len() {
            let sk = self.tol.atol + self.tol.rtol * y[i].abs();
            dnf += (self.k[0][i] / sk).powi(2);
            dny += (y[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            0.01 * (dny / dnf).sqrt()
        };
        h = h.min(self.tol.h_max);
        for i in 0..y.len() {
            self.tmp[i] = y[i] + h * self.k[0][i];
        }
        let (k0, rest) = self.k.split_at_mut(1);
        sys.deriv(t + h, &self.tmp, &mut rest[0])?;
        self.stats.evaluations += 1;
        let mut der2 = 0.0;
        for i in 0..y.len() {
            let sk = self.tol.atol + self.tol.rtol * y[i].abs();
            der2 += ((rest[0][i] - k0[0][i]) / sk).powi(2);
        }
        let der2 = (der2 / n).sqrt() / h;
        let der12 = der2.max((dnf / n).sqrt());
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(0.2)
        };
        Ok((100.0 * h).min(h1).min(self.tol.h_max))
    }

    /// One attempted step of size h from (t, y); fills y_new, tmp (error) and k[6].
    fn attempt<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
        h: f64,
    ) -> Result<(), SimError> {
        let n = y.len();
        let y = &y[..n];
        // Each stage's sum over slices of length n (no bounds check in the loops).
        macro_rules! stage {
            ($out:expr, $c:expr, $($a:expr => $j:expr),+) => {{
                {
                    let k: [&[f64]; 6] = std::array::from_fn(|j| &self.k[j][..n]);
                    let tmp = &mut self.tmp[..n];
                    for i in 0..n {
                        tmp[i] = y[i] + h * (0.0 $(+ $a * k[$j][i])+);
                    }
                }
                let (_, rest) = self.k.split_at_mut($out);
                sys.deriv(t + $c * h, &self.tmp, &mut rest[0])?;
            }};
        }
        stage!(1, C2, A21 => 0);
        stage!(2, C3, A31 => 0, A32 => 1);
        stage!(3, C4, A41 => 0, A42 => 1, A43 => 2);
        stage!(4, C5, A51 => 0, A52 => 1, A53 => 2, A54 => 3);
        stage!(5, 1.0, A61 => 0, A62 => 1, A63 => 2, A64 => 3, A65 => 4);
        self.ysti.copy_from_slice(&self.tmp);
        {
            let k: [&[f64]; 6] = std::array::from_fn(|j| &self.k[j][..n]);
            let y_new = &mut self.y_new[..n];
            for i in 0..n {
                y_new[i] = y[i]
                    + h * (A71 * k[0][i]
                        + A73 * k[2][i]
                        + A74 * k[3][i]
                        + A75 * k[4][i]
                        + A76 * k[5][i]);
            }
        }
        sys.deriv(t + h, &self.y_new, &mut self.k[6])?;
        self.stats.evaluations += 6;
        let k: [&[f64]; 7] = std::array::from_fn(|j| &self.k[j][..n]);
        let tmp = &mut self.tmp[..n];
        for i in 0..n {
            tmp[i] = h
                * (E1 * k[0][i]
                    + E3 * k[2][i]
                    + E4 * k[3][i]
                    + E5 * k[4][i]
                    + E6 * k[5][i]
                    + E7 * k[6][i]);
        }
        Ok(())
    }

    /// Stores the dense-output coefficients of the accepted step (t, y) -> (t + h, y_new).
    fn store_dense(&mut self, t: f64, y: &[f64], h: f64) {
        let n = y.len();
        let (y, y_new) = (&y[..n], &self.y_new[..n]);
        let k: [&[f64]; 7] = std::array::from_fn(|j| &self.k[j][..n]);
        let [c0, c1, c2, c3, c4] = &mut self.cont;
        let (c0, c1, c2, c3, c4) = (
            &mut c0[..n],
            &mut c1[..n],
            &mut c2[..n],
            &mut c3[..n],
            &mut c4[..n],
        );
        for i in 0..n {
            let ydiff = y_new[i] - y[i];
            let bspl = h * k[0][i] - ydiff;
            c0[i] = y[i];
            c1[i] = ydiff;
            c2[i] = bspl;
            c3[i] = ydiff - h * k[6][i] - bspl;
            c4[i] = h
                * (D1 * k[0][i]
                    + D3 * k[2][i]
                    + D4 * k[3][i]
                    + D5 * k[4][i]
                    + D6 * k[5][i]
                    + D7 * k[6][i]);
        }
        self.t_old = t;
        self.h_old = h;
    }

    /// Hairer's stiffness estimate of the last accepted step, h |k7 - k6| / |y1 - y6|
    /// (DOPRI5, "Solving ODEs II" sec. IV.2): both stages are at t + h, so the ratio
    /// estimates h times the dominant eigenvalue's modulus; the stability boundary of
    /// the method is near 3.3. 0 when the stages coincide.
    pub fn stiffness_estimate(&self) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..self.y_new.len() {
            num += (self.k[6][i] - self.k[5][i]).powi(2);
            den += (self.y_new[i] - self.ysti[i]).powi(2);
        }
        if den > 0.0 {
            self.h_old * (num / den).sqrt()
        } else {
            0.0
        }
    }

    /// The step size the next adaptive step will try \[s\].
    pub fn next_step(&self) -> f64 {
        self.h
    }

    /// Dense output at `t` within the last accepted step, into `out`.
    pub fn interpolate(&self, t: f64, out: &mut [f64]) {
        let th = if self.h_old == 0.0 {
            1.0
        } else {
            (t - self.t_old) / self.h_old
        };
        let th1 = 1.0 - th;
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.cont[0][i]
                + th * (self.cont[1][i]
                    + th1 * (self.cont[2][i] + th * (self.cont[3][i] + th1 * self.cont[4][i])));
        }
    }

    /// One fixed step of size h without error control (for order tests and fixed-step use).
    pub fn fixed_step<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        h: f64,
        y: &mut [f64],
    ) -> Result<(), SimError> {
        sys.deriv(t, y, &mut self.k[0])?;
        self.attempt(sys, t, y, h)?;
        self.store_dense(t, y, h);
        y.copy_from_slice(&self.y_new);
        self.stats.accepted += 1;
        Ok(())
    }
}

impl AdaptiveMethod for Dopri5 {
    /// Dormand-Prince attempts: a rejected step shrinks h by the error's 5th root (a
    /// quarter after a non-finite error), an accepted one stores the dense output and
    /// proposes the next h (not growing right after a rejection).
    fn attempt_until_accepted<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: &mut f64,
        y: &mut [f64],
        t_end: f64,
    ) -> Result<(), SimError> {
        let mut reject = false;
        loop {
            let (h, last) = crate::stepper::step_to(self.h, &self.tol, *t, t_end)?;
            self.attempt(sys, *t, y, h)?;
            let err = self.err_norm(y);
            if !err.is_finite() {
                self.stats.rejected += 1;
                self.h = 0.25 * h;
                if self.h < self.tol.h_min {
                    return Err(SimError::StepUnderflow { t: *t, h: self.h });
                }
                reject = true;
                continue;
            }
            let fac = (0.9 * err.powf(-0.2)).clamp(0.2, 10.0);
            if err <= 1.0 {
                self.store_dense(*t, y, h);
                *t = if last { t_end } else { *t + h };
                y.copy_from_slice(&self.y_new);
                let (first, rest) = self.k.split_at_mut(1);
                first[0].copy_from_slice(&rest[5]);
                self.stats.accepted += 1;
                let grow = if reject { fac.min(1.0) } else { fac };
                if !last {
                    self.h = h * grow;
                }
                return Ok(());
            }
            self.stats.rejected += 1;
            reject = true;
            self.h = h * fac.min(1.0);
        }
    }

    fn stale_start(&mut self) -> Option<&mut [f64]> {
        (!self.fsal_valid).then_some(self.k[0].as_mut_slice())
    }

    fn stats_mut(&mut self) -> &mut StepStats {
        &mut self.stats
    }

    /// The first step size by Hairer's heuristic when none is set; the FSAL stage holds
    /// f(t, y).
    fn started<S: OdeSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        y: &[f64],
    ) -> Result<(), SimError> {
        if self.h <= 0.0 {
            self.h = self.initial_step(sys, t, y)?;
        }
        self.fsal_valid = true;
        Ok(())
    }
}
