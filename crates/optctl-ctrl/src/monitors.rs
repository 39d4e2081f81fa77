//! Monitors of the closed loop, evaluated on the PLANT's M and Mdot: the error state x~
//! (5), z1 = T1 x~ (12), the actual control variable u of eq (11), u* (23/31), the
//! Lagrangian L (16)/(29), V (28) and its derivative, V_X (50) and its derivative, and the
//! integrand of the paper's cost convention (52).

use nalgebra::{DMatrix, DVector};
use optctl_core::Design;

use crate::reference::RefSample;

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

/// Preallocated evaluator of the monitors for one design.
#[derive(Debug, Clone)]
pub struct Monitor {
    n: usize,
    t1: DMatrix<f64>,
    k: DMatrix<f64>,
    gain: DMatrix<f64>,
    q: DMatrix<f64>,
    r: DMatrix<f64>,
    s: Option<DMatrix<f64>>,
    ktheta: Option<DMatrix<f64>>,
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
    kth: DVector<f64>,
}

impl Monitor {
    /// Monitors for `design`; `ktheta` (p x p) when the law adapts.
    pub fn new(design: &Design, ktheta: Option<DMatrix<f64>>) -> Self {
        let n = design.n;
        let p = ktheta.as_ref().map_or(0, |k| k.nrows());
        Self {
            n,
            t1: design.t1(),
            k: design.k.clone(),
            gain: design.gain.clone(),
            q: design.q.clone(),
            r: design.r.clone(),
            s: design.s.clone(),
            ktheta,
            x_tilde: DVector::zeros(2 * n),
            z1: DVector::zeros(n),
            z1_dot: DVector::zeros(n),
            u: DVector::zeros(n),
            u_star: DVector::zeros(n),
            xd_tilde: DVector::zeros(2 * n),
            tmp2n: DVector::zeros(2 * n),
            tmpn: DVector::zeros(n),
            kth: DVector::zeros(p),
        }
    }

    /// V of eq (28) alone, on the plant's `m`.
    pub fn lyapunov(&mut self, q: &[f64], qd: &[f64], r: &RefSample, m: &DMatrix<f64>) -> f64 {
        self.set_errors(q, qd, r);
        self.v_of(m)
    }

    fn set_errors(&mut self, q: &[f64], qd: &[f64], r: &RefSample) {
        let n = self.n;
        for i in 0..n {
            self.x_tilde[i] = qd[i] - r.qd[i];
            self.x_tilde[n + i] = q[i] - r.q[i];
        }
        self.z1.gemv(1.0, &self.t1, &self.x_tilde, 0.0);
    }

    fn v_of(&mut self, m: &DMatrix<f64>) -> f64 {
        let n = self.n;
        self.tmpn.gemv(1.0, m, &self.z1, 0.0);
        let kin = self.z1.dot(&self.tmpn);
        let qt = self.x_tilde.rows(n, n);
        self.tmpn.gemv(1.0, &self.k, &qt, 0.0);
        0.5 * (kin + qt.dot(&self.tmpn))
    }

    /// All monitors at one instant. `qdd` is the plant's acceleration, `m`, `mdot`, `g` the
    /// plant's M, Mdot, G, `tau` the applied torque, `theta_err` = thetahat - theta and
    /// `dthetahat` its rate (both empty without adaptation). Allocation-free.
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate(
        &mut self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        r: &RefSample,
        m: &DMatrix<f64>,
        mdot: &DMatrix<f64>,
        g: &[f64],
        tau: &[f64],
        theta_err: &[f64],
        dthetahat: &[f64],
    ) -> MonitorValues {
        let n = self.n;
        self.set_errors(q, qd, r);
        for i in 0..n {
            self.xd_tilde[i] = qdd[i] - r.qdd[i];
            self.xd_tilde[n + i] = qd[i] - r.qd[i];
        }
        self.z1_dot.gemv(1.0, &self.t1, &self.xd_tilde, 0.0);
        self.u.gemv(1.0, m, &self.z1_dot, 0.0);
        self.u.gemv(0.5, mdot, &self.z1, 1.0);
        self.u_star.gemv(-1.0, &self.gain, &self.x_tilde, 0.0);

        self.tmp2n.gemv(1.0, &self.q, &self.x_tilde, 0.0);
        let xqx = self.x_tilde.dot(&self.tmp2n);
        let lag = |u: &DVector<f64>,
                   tmpn: &mut DVector<f64>,
                   r: &DMatrix<f64>,
                   s: &Option<DMatrix<f64>>,
                   x: &DVector<f64>| {
            tmpn.gemv(1.0, r, u, 0.0);
            let mut l = 0.5 * xqx + 0.5 * u.dot(tmpn);
            if let Some(s) = s {
                tmpn.gemv(1.0, s, x, 0.0);
                l += u.dot(tmpn);
            }
            l
        };
        let lagrangian = lag(&self.u, &mut self.tmpn, &self.r, &self.s, &self.x_tilde);
        let lagrangian_star = lag(
            &self.u_star,
            &mut self.tmpn,
            &self.r,
            &self.s,
            &self.x_tilde,
        );

        // eq (52): u = tau - G, no 1/2 factors.
        let mut ugr = 0.0;
        for i in 0..n {
            let mut ri = 0.0;
            for j in 0..n {
                ri += self.r[(i, j)] * (tau[j] - g[j]);
            }
            ugr += (tau[i] - g[i]) * ri;
        }
        let integrand_eq52 = xqx + ugr;

        let v = self.v_of(m);
        let qt = self.x_tilde.rows(n, n);
        let qdt = self.x_tilde.rows(0, n);
        self.tmpn.gemv(1.0, &self.k, &qdt, 0.0);
        let dv_dt = self.z1.dot(&self.u) + qt.dot(&self.tmpn);

        let (mut v_x, mut dvx_dt) = (v, dv_dt);
        if let Some(kt) = &self.ktheta {
            for (k, kv) in self.kth.iter_mut().enumerate() {
                *kv = (0..theta_err.len())
                    .map(|l| kt[(k, l)] * theta_err[l])
                    .sum();
            }
            for k in 0..theta_err.len() {
                v_x += 0.5 * theta_err[k] * self.kth[k];
                dvx_dt += self.kth[k] * dthetahat[k];
            }
        }
        MonitorValues {
            lagrangian,
            lagrangian_star,
            integrand_eq52,
            v,
            dv_dt,
            v_x,
            dvx_dt,
        }
    }
}
