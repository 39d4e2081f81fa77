//! Weights from two rates: `Q = lambda_z diag(M0, lambda_q^2 M0)`, `R = (lambda_z M0)^-1`
//! with `M0 = M(q0)` (derivation in `docs/math.md`, section 8).
//!
//! With S = 0 and the law (36)/(37) applied exactly, the closed loop is
//! `M z1' = -(R^-1 + 1/2 Mdot) z1` and `q~' = -T11^-1 T12 q~ + T11^-1 z1`. For these
//! weights the Riccati solution is `K = lambda_q lambda_z M0` (it solves
//! `K Q11^-1 K = Q22` of eq 22 with `Q12 = 0`), `R Q11 = I` gives `T11 = I` and
//! `T12 = Q11^-1 K = lambda_q I`. The poles are `-lambda_q` (n of them, at every pose) and
//! `-lambda_z eig(M(q)^-1 M0)` (`= -lambda_z` at `q0`).

use nalgebra::{DMatrix, SymmetricEigen};

/// Default ratio `lambda_z / lambda_q` when only `lambda_q` is given: the surface
/// `z1 = 0` is reached five times faster than `q~` decays on it.
pub const DEFAULT_LAMBDA_RATIO: f64 = 5.0;

/// Why rates or a pose matrix cannot give weights.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RateDesignError {
    /// A rate is not a positive finite number of 1/s.
    #[error("{name} = {value} is not a positive finite rate in 1/s")]
    BadRate {
        /// `lambda_q`, `lambda_z` or `control_rate`.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// M0 is not symmetric positive definite (or not finite).
    #[error("M(q0) is not symmetric positive definite: {0}")]
    BadInertia(String),
    /// The control rate leaves no stable fast rate above zero.
    #[error(
        "lambda_q = {lambda_q} 1/s is too fast for a {control_rate} Hz controller: the \
         sampled-data loop needs lambda_q + lambda_z <= {control_rate} (half the ZOH \
         stability bound 2 / (lambda_q + lambda_z) on the period); lower lambda_q or \
         control at >= {needed} Hz"
    )]
    TooFastForRate {
        /// Slow rate asked for.
        lambda_q: f64,
        /// Controller rate \[Hz\].
        control_rate: f64,
        /// The smallest rate that fits `lambda_q` with the default ratio.
        needed: f64,
    },
}

/// Weights of the two-rate design and the rates they came from.
#[derive(Debug, Clone, PartialEq)]
pub struct RateDesign {
    /// Rate of q~ on z1 = 0 \[1/s\].
    pub lambda_q: f64,
    /// Rate of z1 at q0 \[1/s\] (after the cap).
    pub lambda_z: f64,
    /// Whether `lambda_z` was lowered to fit the control rate.
    pub capped: bool,
    /// M(q0).
    pub m0: DMatrix<f64>,
    /// Q = lambda_z diag(M0, lambda_q^2 M0) (2n x 2n, x~ = (qd~, q~)).
    pub q: DMatrix<f64>,
    /// R = (lambda_z M0)^-1.
    pub r: DMatrix<f64>,
    /// Predicted T11 = I.
    pub t11: DMatrix<f64>,
    /// Predicted T12 = lambda_q I.
    pub t12: DMatrix<f64>,
    /// Predicted K = lambda_q lambda_z M0.
    pub k: DMatrix<f64>,
}

fn check_rate(name: &'static str, value: f64) -> Result<f64, RateDesignError> {
    if value > 0.0 && value.is_finite() {
        Ok(value)
    } else {
        Err(RateDesignError::BadRate { name, value })
    }
}

/// The largest `lambda_z` a controller at `control_rate` Hz keeps stable with margin 2
/// on the period: the ZOH loop of a feedback-linearized joint (double integrator with
/// PD gains `lambda_q lambda_z`, `lambda_q + lambda_z`) is stable for periods below
/// `2 / (lambda_q + lambda_z)` (Jury test; derivation in `docs/math.md`, section 8), and
/// the cap asks for half that: `lambda_z <= control_rate - lambda_q`.
pub fn lambda_z_cap(lambda_q: f64, control_rate: f64) -> f64 {
    control_rate - lambda_q
}

/// The ZOH stability bound on the control period at q0 for the designed loop:
/// `2 / (lambda_q + lambda_z)` \[s\].
pub fn zoh_period_bound(lambda_q: f64, lambda_z: f64) -> f64 {
    2.0 / (lambda_q + lambda_z)
}

/// The weights of the two-rate design for `m0 = M(q0)`. `lambda_z` defaults to
/// [`DEFAULT_LAMBDA_RATIO`] `lambda_q`; with `control_rate` \[Hz\] it is capped at
/// [`lambda_z_cap`].
pub fn design_from_rates(
    m0: &DMatrix<f64>,
    lambda_q: f64,
    lambda_z: Option<f64>,
    control_rate: Option<f64>,
) -> Result<RateDesign, RateDesignError> {
    let lq = check_rate("lambda_q", lambda_q)?;
    let mut lz = match lambda_z {
        Some(v) => check_rate("lambda_z", v)?,
        None => DEFAULT_LAMBDA_RATIO * lq,
    };
    let mut capped = false;
    if let Some(f) = control_rate {
        let f = check_rate("control_rate", f)?;
        let cap = lambda_z_cap(lq, f);
        if !(cap > 0.0) {
            return Err(RateDesignError::TooFastForRate {
                lambda_q: lq,
                control_rate: f,
                needed: (1.0 + DEFAULT_LAMBDA_RATIO) * lq,
            });
        }
        if lz > cap {
            lz = cap;
            capped = true;
        }
    }
    let n = m0.nrows();
    if m0.ncols() != n || m0.iter().any(|v| !v.is_finite()) {
        return Err(RateDesignError::BadInertia(format!(
            "{}x{} matrix with finite entries expected",
            m0.nrows(),
            m0.ncols()
        )));
    }
    let m0 = (m0 + m0.transpose()) * 0.5;
    let chol = m0
        .clone()
        .cholesky()
        .ok_or_else(|| RateDesignError::BadInertia("Cholesky factorization failed".into()))?;
    let m0_inv = chol.inverse();
    let r = (&m0_inv + m0_inv.transpose()) * (0.5 / lz);
    let mut q = DMatrix::zeros(2 * n, 2 * n);
    q.view_mut((0, 0), (n, n)).copy_from(&(&m0 * lz));
    q.view_mut((n, n), (n, n))
        .copy_from(&(&m0 * (lz * lq * lq)));
    Ok(RateDesign {
        lambda_q: lq,
        lambda_z: lz,
        capped,
        t11: DMatrix::identity(n, n),
        t12: DMatrix::identity(n, n) * lq,
        k: &m0 * (lq * lz),
        m0,
        q,
        r,
    })
}

/// The rates of z1 at the pose with inertia `m`: `lambda_z eig(M^-1 M0)`, ascending.
/// `M^-1 M0` is similar to the symmetric `L^-1 M0 L^-T` (`M = L L'`), so the rates are
/// real and positive. None when `m` is not positive definite.
pub fn surface_rates(m: &DMatrix<f64>, m0: &DMatrix<f64>, lambda_z: f64) -> Option<Vec<f64>> {
    let l = m.clone().cholesky()?.l();
    let li = l.solve_lower_triangular(&DMatrix::identity(m.nrows(), m.nrows()))?;
    let s = &li * m0 * li.transpose();
    let s = (&s + s.transpose()) * 0.5;
    let mut ev: Vec<f64> = SymmetricEigen::new(s)
        .eigenvalues
        .iter()
        .map(|e| lambda_z * e)
        .collect();
    ev.sort_by(f64::total_cmp);
    Some(ev)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synthesize;

    fn spd(n: usize) -> DMatrix<f64> {
        let a = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 5) as f64 * 0.1 + 0.05);
        &a * a.transpose() + DMatrix::identity(n, n) * 0.3
    }

    fn max_rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
        (a - b).amax() / b.amax()
    }

    #[test]
    fn riccati_solution_matches_the_closed_form() {
        for n in [1, 2, 6, 7] {
            let m0 = spd(n);
            let d = design_from_rates(&m0, 3.0, Some(17.0), None).unwrap();
            let s = synthesize(&d.q, &d.r, None).unwrap();
            assert!(
                max_rel(&s.k, &d.k) < 1e-12,
                "K n={n}: {}",
                max_rel(&s.k, &d.k)
            );
            assert!((&s.t11 - &d.t11).amax() < 1e-12, "T11 n={n}");
            assert!((&s.t12 - &d.t12).amax() < 1e-12 * 3.0, "T12 n={n}");
            assert_eq!(s.scalar_t11.map(|t| (t - 1.0).abs() < 1e-12), Some(true));
        }
    }

    #[test]
    fn default_ratio_and_cap() {
        let m0 = spd(3);
        let d = design_from_rates(&m0, 2.0, None, None).unwrap();
        assert_eq!(d.lambda_z, 10.0);
        let d = design_from_rates(&m0, 2.0, Some(500.0), Some(100.0)).unwrap();
        assert!(d.capped && d.lambda_z == 98.0);
        assert!(zoh_period_bound(d.lambda_q, d.lambda_z) >= 2.0 / 100.0 - 1e-15);
        assert!(matches!(
            design_from_rates(&m0, 200.0, None, Some(100.0)),
            Err(RateDesignError::TooFastForRate { .. })
        ));
        assert!(design_from_rates(&m0, -1.0, None, None).is_err());
    }

    /// Spectral radius of the ZOH double integrator with PD gains (kp, kd) at period h.
    fn zoh_radius(kp: f64, kd: f64, h: f64) -> f64 {
        let a = DMatrix::from_row_slice(
            2,
            2,
            &[
                1.0 - kp * h * h / 2.0,
                h - kd * h * h / 2.0,
                -kp * h,
                1.0 - kd * h,
            ],
        );
        a.complex_eigenvalues()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
    }

    #[test]
    fn zoh_bound_is_the_first_radius_crossing() {
        for (lq, lz) in [(1.0, 5.0), (2.0, 300.0), (10.0, 10.0)] {
            let (kp, kd) = (lq * lz, lq + lz);
            let hb = zoh_period_bound(lq, lz);
            for k in 1..100 {
                let h = hb * k as f64 / 100.0;
                assert!(zoh_radius(kp, kd, h) < 1.0, "({lq}, {lz}) h = {h}");
            }
            assert!(zoh_radius(kp, kd, hb * 1.001) > 1.0, "({lq}, {lz})");
        }
    }

    #[test]
    fn surface_rates_at_q0_equal_lambda_z() {
        let m0 = spd(4);
        let r = surface_rates(&m0, &m0, 7.0).unwrap();
        assert!(r.iter().all(|x| (x - 7.0).abs() < 1e-12), "{r:?}");
        let r2 = surface_rates(&(&m0 * 2.0), &m0, 7.0).unwrap();
        assert!(r2.iter().all(|x| (x - 3.5).abs() < 1e-12), "{r2:?}");
    }
}
