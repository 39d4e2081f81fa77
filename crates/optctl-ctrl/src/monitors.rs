//! Monitors of the closed loop, evaluated on the PLANT's M and Mdot: the error state x~
//! (5), z1 = T1 x~ (12), the actual control variable u of eq (11), u* (23/31), the
//! Lagrangian L (16)/(29), V (28) and its derivative, V_X (50) and its derivative, and the
//! integrand of the paper's cost convention (52).
//!
//! The weight and gain matrices are stored by their nonzero entries (row by row, columns
//! ascending) and multiplied in the order of a dense product, so a structured design
//! (diagonal `Q`, `T1 = [t11 I, T12]`) costs its nonzeros only and gives the dense
//! product's value.
//!
//! An evaluation comes in two parts: [`MonitorPass::cost_rates`] gives the integrands the
//! closed loop integrates at every right-hand side (L of (16) for u and for u*, and the
//! integrand of (52)); [`Monitor::finish`] adds V, V_X and their derivatives, which are
//! only read where the run is logged. [`MonitorPass::evaluate`] does both.

use nalgebra::{DMatrix, DVector};
use optctl_core::Design;
use optctl_dyn::algorithms::AllTerms;

use crate::reference::RefSample;
use crate::sparse::{Sparse, sized};

/// Scalars of one monitor evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MonitorValues {
    /// L(x~, u) of eq (16) (or (29) with S), with the 1/2 factors, for the actual u (11).
    pub lagrangian: f64,
    /// L(x~, u*): the Lagrangian at the optimal control.
    pub lagrangian_star: f64,
    /// Integrand of eq (52): x~'Q x~ + (tau - G)'R(tau - G) (no 1/2, u = tau - G).
    pub integrand_eq52: f64,
    /// V of eq (28).
    pub v: f64,
    /// dV/dt = z1'u + q~'K qd~ (exact along the motion, with u of eq 11).
    pub dv_dt: f64,
    /// V_X of eq (50) (= V without adaptation).
    pub v_x: f64,
    /// dV_X/dt = dV/dt + theta~' K_theta thetahat'.
    pub dvx_dt: f64,
}

/// The integrands of the costs at one instant (the rates of J, J* and J_(52)).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CostRates {
    /// L(x~, u) of eq (16) (or (29)) for the actual u (11).
    pub lagrangian: f64,
    /// L(x~, u*).
    pub lagrangian_star: f64,
    /// Integrand of eq (52): x~'Q x~ + (tau - G)'R(tau - G).
    pub integrand_eq52: f64,
}

/// Preallocated evaluator of the monitors for one design.
#[derive(Debug, Clone)]
pub struct Monitor {
    n: usize,
    t1: Sparse,
    k: Sparse,
    gain: Sparse,
    q: Sparse,
    r: Sparse,
    s: Option<Sparse>,
    ktheta: Option<Sparse>,
    /// x~ = (qd~, q~).
    pub x_tilde: DVector<f64>,
    /// z1 = T1 x~.
    pub z1: DVector<f64>,
    /// z1' = T1 x~'.
    pub z1_dot: DVector<f64>,
    /// The actual control variable u = M z1' + 1/2 Mdot z1 of eq (11).
    pub u: DVector<f64>,
    /// u* = -R^-1 (S + B'T0) x~.
    pub u_star: DVector<f64>,
    xd_tilde: DVector<f64>,
    tmp2n: DVector<f64>,
    tmpn: DVector<f64>,
    tau_g: Vec<f64>,
    kth: DVector<f64>,
}

/// One monitor evaluation after [`Monitor::errors`]: the error state and z1 are set, so
/// the plant terms (which need z1 for `Mdot z1`) can be computed before
/// [`MonitorPass::evaluate`].
#[derive(Debug)]
pub struct MonitorPass<'a> {
    mon: &'a mut Monitor,
    r: &'a RefSample,
}

impl MonitorPass<'_> {
    /// z1 = T1 x~ at the state of [`Monitor::errors`].
    pub fn z1(&self) -> &[f64] {
        self.mon.z1.as_slice()
    }

    /// The cost rates at the state of [`Monitor::errors`] (and u of eq (11) and u* into
    /// the monitor's fields). `plant` holds the plant's acceleration, M, G and `Mdot z1`
    /// ([`optctl_dyn::Dynamics::all_terms`] with `z = z1`), `tau` the applied torque.
    /// [`Monitor::finish`] then gives V and V_X at this state. Allocation-free.
    pub fn cost_rates(self, plant: &AllTerms, tau: &[f64]) -> CostRates {
        self.mon.rates(self.r, plant, tau)
    }

    /// All monitors at the state of [`Monitor::errors`]: [`MonitorPass::cost_rates`] then
    /// [`Monitor::finish`]. `theta_err` = thetahat - theta and `dthetahat` its rate (both
    /// empty without adaptation). Allocation-free.
    pub fn evaluate(
        self,
        plant: &AllTerms,
        tau: &[f64],
        theta_err: &[f64],
        dthetahat: &[f64],
    ) -> MonitorValues {
        let mon = self.mon;
        let rates = mon.rates(self.r, plant, tau);
        mon.finish(rates, &plant.m, theta_err, dthetahat)
    }
}

impl Monitor {
    /// Monitors for `design`; `ktheta` (p x p) when the law adapts.
    pub fn new(design: &Design, ktheta: Option<DMatrix<f64>>) -> Self {
        let n = design.n;
        let p = ktheta.as_ref().map_or(0, |k| k.nrows());
        Self {
            n,
            t1: Sparse::new(&design.t1()),
            k: Sparse::new(&design.k),
            gain: Sparse::new(&design.gain),
            q: Sparse::new(&design.q),
            r: Sparse::new(&design.r),
            s: design.s.as_ref().map(Sparse::new),
            ktheta: ktheta.as_ref().map(Sparse::new),
            x_tilde: DVector::zeros(2 * n),
            z1: DVector::zeros(n),
            z1_dot: DVector::zeros(n),
            u: DVector::zeros(n),
            u_star: DVector::zeros(n),
            xd_tilde: DVector::zeros(2 * n),
            tmp2n: DVector::zeros(2 * n),
            tmpn: DVector::zeros(n),
            tau_g: vec![0.0; n],
            kth: DVector::zeros(p),
        }
    }

    /// V of eq (28) alone, on the plant's `m`.
    pub fn lyapunov(&mut self, q: &[f64], qd: &[f64], r: &RefSample, m: &DMatrix<f64>) -> f64 {
        self.set_errors(q, qd, r);
        self.v_of(m)
    }

    /// Starts an evaluation at `(q, qd)` and the reference sample `r`: sets x~ (5) and
    /// z1 = T1 x~ (12).
    pub fn errors<'a>(&'a mut self, q: &[f64], qd: &[f64], r: &'a RefSample) -> MonitorPass<'a> {
        self.set_errors(q, qd, r);
        MonitorPass { mon: self, r }
    }

    /// All monitors at one instant: [`Monitor::errors`] then [`MonitorPass::evaluate`]
    /// (`plant` must hold `Mdot z1` for this state's z1).
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate(
        &mut self,
        q: &[f64],
        qd: &[f64],
        r: &RefSample,
        plant: &AllTerms,
        tau: &[f64],
        theta_err: &[f64],
        dthetahat: &[f64],
    ) -> MonitorValues {
        self.errors(q, qd, r)
            .evaluate(plant, tau, theta_err, dthetahat)
    }

    /// x~ (5) and z1 = T1 x~ (12), with n a constant for the sizes of [`sized!`].
    fn set_errors(&mut self, q: &[f64], qd: &[f64], r: &RefSample) {
        let n = self.n;
        sized!(n => {
            let xt = &mut self.x_tilde.as_mut_slice()[..2 * n];
            r.error_state(q, qd, xt);
            self.t1.mul(1.0, xt, &mut self.z1.as_mut_slice()[..n]);
        })
    }

    fn v_of(&mut self, m: &DMatrix<f64>) -> f64 {
        let n = self.n;
        self.tmpn.gemv(1.0, m, &self.z1, 0.0);
        let kin = self.z1.dot(&self.tmpn);
        self.k
            .mul(1.0, &self.x_tilde.as_slice()[n..], self.tmpn.as_mut_slice());
        let qt = self.x_tilde.rows(n, n);
        0.5 * (kin + qt.dot(&self.tmpn))
    }

    /// The cost rates at the state of [`Monitor::set_errors`]: [`Monitor::rates_sized`]
    /// with n a constant for the sizes of [`sized!`].
    fn rates(&mut self, r: &RefSample, plant: &AllTerms, tau: &[f64]) -> CostRates {
        let n = self.n;
        sized!(n => self.rates_sized(n, r, plant, tau))
    }

    /// x~' = (qdd - qdd_r, qd~), z1' = T1 x~', u = M z1' + 1/2 Mdot z1 (11), u* (23/31),
    /// L (16)/(29) for u and u*, and the integrand of (52), every slice cut to its length
    /// once. The products are those of the dense expressions in their order ([`Sparse`];
    /// [`mat_vec`] and [`dot`] sum as nalgebra's `gemv` and `dot`).
    #[inline(always)]
    fn rates_sized(&mut self, n: usize, r: &RefSample, plant: &AllTerms, tau: &[f64]) -> CostRates {
        let xt = &self.x_tilde.as_slice()[..2 * n];
        let (qdd, qdd_r) = (&plant.qdd[..n], &r.qdd[..n]);
        let xd = &mut self.xd_tilde.as_mut_slice()[..2 * n];
        for i in 0..n {
            xd[i] = qdd[i] - qdd_r[i];
            xd[n + i] = xt[i];
        }
        let z1_dot = &mut self.z1_dot.as_mut_slice()[..n];
        self.t1.mul(1.0, xd, z1_dot);
        let u = &mut self.u.as_mut_slice()[..n];
        mat_vec(&plant.m.as_slice()[..n * n], z1_dot, u);
        let mdot_z = &plant.mdot_z[..n];
        for i in 0..n {
            u[i] += 0.5 * mdot_z[i];
        }
        let u_star = &mut self.u_star.as_mut_slice()[..n];
        self.gain.mul(-1.0, xt, u_star);

        let qx = &mut self.tmp2n.as_mut_slice()[..2 * n];
        self.q.mul(1.0, xt, qx);
        let xqx = dot(xt, qx);
        let (rw, sw) = (&self.r, self.s.as_ref());
        let tmp = &mut self.tmpn.as_mut_slice()[..n];
        let lagrangian = lagrangian_of(rw, sw, xqx, xt, u, tmp);
        let lagrangian_star = lagrangian_of(rw, sw, xqx, xt, u_star, tmp);

        // eq (52): u = tau - G, no 1/2 factors.
        let (tau, g, tau_g) = (&tau[..n], &plant.g[..n], &mut self.tau_g[..n]);
        for i in 0..n {
            tau_g[i] = tau[i] - g[i];
        }
        let integrand_eq52 = xqx + rw.quadratic(tau_g);
        CostRates {
            lagrangian,
            lagrangian_star,
            integrand_eq52,
        }
    }

    /// All monitors at the state of the last [`MonitorPass::cost_rates`], which returned
    /// `rates`: V of eq (28) on the plant's `m` (the M of that pass), dV/dt = z1'u + q~'K
    /// qd~, and V_X of eq (50) and its rate from `theta_err` = thetahat - theta and
    /// `dthetahat` (both empty without adaptation). Allocation-free.
    pub fn finish(
        &mut self,
        rates: CostRates,
        m: &DMatrix<f64>,
        theta_err: &[f64],
        dthetahat: &[f64],
    ) -> MonitorValues {
        let n = self.n;
        let v = self.v_of(m);
        let qt = self.x_tilde.rows(n, n);
        self.k
            .mul(1.0, &self.x_tilde.as_slice()[..n], self.tmpn.as_mut_slice());
        let dv_dt = self.z1.dot(&self.u) + qt.dot(&self.tmpn);

        let (mut v_x, mut dvx_dt) = (v, dv_dt);
        if let Some(kt) = &self.ktheta {
            kt.mul(1.0, theta_err, self.kth.as_mut_slice());
            for k in 0..theta_err.len() {
                v_x += 0.5 * theta_err[k] * self.kth[k];
                dvx_dt += self.kth[k] * dthetahat[k];
            }
        }
        MonitorValues {
            lagrangian: rates.lagrangian,
            lagrangian_star: rates.lagrangian_star,
            integrand_eq52: rates.integrand_eq52,
            v,
            dv_dt,
            v_x,
            dvx_dt,
        }
    }
}

/// `1/2 x~'Q x~ + 1/2 u'R u (+ u'S x~)` of (16)/(29) given `xqx = x~'Q x~`, with `tmp`
/// (length n) as workspace for `R u` and `S x~`.
#[inline(always)]
fn lagrangian_of(
    r: &Sparse,
    s: Option<&Sparse>,
    xqx: f64,
    x_tilde: &[f64],
    u: &[f64],
    tmp: &mut [f64],
) -> f64 {
    r.mul(1.0, u, tmp);
    let mut l = 0.5 * xqx + 0.5 * dot(u, tmp);
    if let Some(s) = s {
        s.mul(1.0, x_tilde, tmp);
        l += dot(u, tmp);
    }
    l
}

/// `a' b` (`b` at least as long as `a`) summed as nalgebra's `Matrix::dot` sums a
/// dynamic vector, so the bits are the same: the products of whole chunks of 8 into eight
/// partial sums `acc_k += a_(8c+k) b_(8c+k)` (from `+0`), then from `res = +0`
/// `res += acc_0 + acc_4`, `res += acc_1 + acc_5`, `res += acc_2 + acc_6`,
/// `res += acc_3 + acc_7`, and `res += a_i b_i` for the remaining i in order.
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len();
    let b = &b[..n];
    let mut acc = [0.0; 8];
    let mut i = 0;
    while n - i >= 8 {
        for k in 0..8 {
            acc[k] += a[i + k] * b[i + k];
        }
        i += 8;
    }
    let mut res = 0.0;
    res += acc[0] + acc[4];
    res += acc[1] + acc[5];
    res += acc[2] + acc[6];
    res += acc[3] + acc[7];
    for k in i..n {
        res += a[k] * b[k];
    }
    res
}

/// `y = M x` for the column-major n x n entries `m` of M (n = `y.len()`), summed as
/// nalgebra's `gemv(1, M, x, 0)` sums it, so the bits are the same: `y = M_(:,0) x_0`,
/// then `y = M_(:,j) x_j + y` for the columns j = 1 .. n-1 in order (written `y +=`: a
/// floating-point sum of two terms does not depend on their order).
#[inline(always)]
fn mat_vec(m: &[f64], x: &[f64], y: &mut [f64]) {
    let n = y.len();
    if n == 0 {
        return;
    }
    let (m, x) = (&m[..n * n], &x[..n]);
    let col = &m[..n];
    for i in 0..n {
        y[i] = col[i] * x[0];
    }
    for j in 1..n {
        let col = &m[j * n..j * n + n];
        for i in 0..n {
            y[i] += col[i] * x[j];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;
    use optctl_core::rng::{Rng64, SplitMix64};

    /// Random entries with exact zeros of both signs mixed in (the signs of zero sums
    /// depend on the order of the operations).
    fn entries(rng: &mut SplitMix64, len: usize) -> Vec<f64> {
        (0..len)
            .map(|_| match rng.uniform(0.0, 1.0) {
                p if p < 0.1 => 0.0,
                p if p < 0.2 => -0.0,
                _ => rng.uniform(-5.0, 5.0) * 10f64.powf(rng.uniform(-8.0, 8.0)),
            })
            .collect()
    }

    /// `dot` and `mat_vec` give nalgebra's `dot` and `gemv(1, M, x, 0)` bit for bit.
    #[test]
    fn dot_and_mat_vec_equal_nalgebra_bitwise() {
        let mut rng = SplitMix64::new(0x5eed_0fd0);
        for n in 0..=20 {
            for _ in 0..50 {
                let a = DVector::from_vec(entries(&mut rng, n));
                let b = DVector::from_vec(entries(&mut rng, n));
                assert_eq!(
                    dot(a.as_slice(), b.as_slice()).to_bits(),
                    a.dot(&b).to_bits()
                );
                let m = DMatrix::from_vec(n, n, entries(&mut rng, n * n));
                let mut want = DVector::from_element(n, f64::NAN);
                want.gemv(1.0, &m, &a, 0.0);
                let mut got = vec![f64::NAN; n];
                mat_vec(m.as_slice(), a.as_slice(), &mut got);
                for i in 0..n {
                    assert_eq!(got[i].to_bits(), want[i].to_bits(), "n = {n}, row {i}");
                }
            }
        }
    }
}
