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

use crate::controller::ControlInput;
use crate::reference::RefSample;
use crate::sparse::Sparse;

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

    fn set_errors(&mut self, q: &[f64], qd: &[f64], r: &RefSample) {
        ControlInput::new(q, qd, r).error_state(self.x_tilde.as_mut_slice());
        self.t1
            .mul(1.0, self.x_tilde.as_slice(), self.z1.as_mut_slice());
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

    /// `1/2 x~'Q x~ + 1/2 u'R u (+ u'S x~)` given `xqx = x~'Q x~`.
    fn lagrangian(&mut self, xqx: f64, star: bool) -> f64 {
        let u = if star { &self.u_star } else { &self.u };
        self.r.mul(1.0, u.as_slice(), self.tmpn.as_mut_slice());
        let mut l = 0.5 * xqx + 0.5 * u.dot(&self.tmpn);
        if let Some(s) = &self.s {
            s.mul(1.0, self.x_tilde.as_slice(), self.tmpn.as_mut_slice());
            l += u.dot(&self.tmpn);
        }
        l
    }

    fn rates(&mut self, r: &RefSample, plant: &AllTerms, tau: &[f64]) -> CostRates {
        let n = self.n;
        let (qdd, m, g) = (&plant.qdd, &plant.m, &plant.g);
        // x~' = (qdd - qdd_r, qd~).
        let (xd_acc, xd_vel) = self.xd_tilde.as_mut_slice().split_at_mut(n);
        for ((x, a), b) in xd_acc.iter_mut().zip(qdd).zip(&r.qdd) {
            *x = a - b;
        }
        xd_vel.copy_from_slice(&self.x_tilde.as_slice()[..n]);
        self.t1
            .mul(1.0, self.xd_tilde.as_slice(), self.z1_dot.as_mut_slice());
        self.u.gemv(1.0, m, &self.z1_dot, 0.0);
        for i in 0..n {
            self.u[i] += 0.5 * plant.mdot_z[i];
        }
        self.gain
            .mul(-1.0, self.x_tilde.as_slice(), self.u_star.as_mut_slice());

        self.q
            .mul(1.0, self.x_tilde.as_slice(), self.tmp2n.as_mut_slice());
        let xqx = self.x_tilde.dot(&self.tmp2n);
        let lagrangian = self.lagrangian(xqx, false);
        let lagrangian_star = self.lagrangian(xqx, true);

        // eq (52): u = tau - G, no 1/2 factors.
        for i in 0..n {
            self.tau_g[i] = tau[i] - g[i];
        }
        let integrand_eq52 = xqx + self.r.quadratic(&self.tau_g);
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
