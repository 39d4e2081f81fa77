//! Properties of the general construction over random weights (eqs 22, 28, 32, 33).

mod common;

use common::*;
use nalgebra::DMatrix;
use optctl_core::rng::{Lcg64, Rng64};
use optctl_core::{lagrangian, residual_22, synthesize};
use proptest::collection::vec;
use proptest::prelude::*;

/// (n, entries of X for Q, entries of Y for R, coupling, scale exponent, x~ and S entries)
fn weights() -> impl Strategy<Value = (usize, Vec<f64>, Vec<f64>, f64, i32, Vec<f64>)> {
    (1usize..=8).prop_flat_map(|n| {
        (
            Just(n),
            vec(-1.0..1.0f64, 4 * n * n),
            vec(-1.0..1.0f64, n * n),
            0.5..4.0f64,
            -2i32..=3,
            vec(-1.0..1.0f64, 2 * n * n + 2 * n),
        )
    })
}

fn rel_close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1e-300)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn general_q_solves_eq_22(
        (n, xq, yr, coupling, e, extra) in weights()
    ) {
        let scale = 10f64.powi(e);
        let q = coupled_q(&xq, n, coupling, 0.05) * scale;
        let r = spd_from(&yr, n, 0.05);
        let d = synthesize(&q, &r, None).map_err(|e| TestCaseError::fail(e.to_string()))?;

        // Residual of (22), recomputed here from the returned matrices.
        let res = residual_22(&q, &r, None, &d.t11, &d.t12, &d.k);
        prop_assert!(res <= 1e-9 * q.norm(), "residual {res:e}, ||Q|| {:e}", q.norm());
        prop_assert!((res - d.residual).abs() <= 1e-12 * q.norm());

        // K symmetric positive definite.
        prop_assert_eq!(&d.k, &d.k.transpose());
        prop_assert!(min_sym_eig(&d.k) > 0.0, "K min eig {}", min_sym_eig(&d.k));

        // Surface dynamics -T11^-1 T12 = A - Q11^-1 K, Hurwitz.
        let t11_inv = d.t11.clone().try_inverse().expect("T11 invertible");
        let surf = -(&t11_inv * &d.t12);
        let q11 = block(&q, n, 0, 0);
        let q12 = block(&q, n, 0, 1);
        let q11_inv = q11.clone().try_inverse().expect("Q11 invertible");
        let a_minus_gk = -(&q11_inv * (&q12 + &d.k));
        prop_assert!((&surf - &a_minus_gk).norm() <= 1e-8 * a_minus_gk.norm());
        prop_assert!(is_hurwitz(&surf), "surface dynamics not Hurwitz: {surf}");

        // Gain = R^-1 B'T0 and, for constant M, dV/dt = -L(x~, u*) (eq 33).
        let x = &extra[..2 * n];
        let u = d.optimal_control(x).expect("2n entries");
        let vd = v_dot(&d.t11, &d.t12, &d.k, x, u.as_slice());
        let l = lagrangian(&q, &r, None, x, u.as_slice());
        prop_assert!(l > 0.0);
        prop_assert!(rel_close(vd, -l, 1e-8), "dV/dt {vd} vs -L {}", -l);
    }

    #[test]
    fn uncoupled_q_gives_the_geometric_mean(
        (n, xq, yr, _c, e, _x) in weights()
    ) {
        let scale = 10f64.powi(e);
        let q11 = spd_from(&xq[..n * n], n, 0.05) * scale;
        let q22 = spd_from(&xq[n * n..2 * n * n], n, 0.05) * scale;
        let mut q = DMatrix::<f64>::zeros(2 * n, 2 * n);
        q.view_mut((0, 0), (n, n)).copy_from(&q11);
        q.view_mut((n, n), (n, n)).copy_from(&q22);
        let r = spd_from(&yr, n, 0.05);
        let d = synthesize(&q, &r, None).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let gm = geometric_mean(&q11, &q22);
        prop_assert!((&d.k - &gm).norm() <= 1e-8 * gm.norm(), "K {} vs Q11 # Q22 {}", d.k, gm);
    }

    #[test]
    fn symmetric_coupling_matches_the_closed_form(
        (n, xq, yr, coupling, _e, _x) in weights()
    ) {
        // Q12 = Q12': with Q1 = chol(Q11), At = -Q1^-T Q12 Q1^-1 is symmetric and
        // K = Q1' (At + (At^2 + St)^1/2) Q1, St = Q1^-T Sc Q1^-1.
        let q11 = spd_from(&xq[..n * n], n, 0.5);
        let q22 = spd_from(&xq[n * n..2 * n * n], n, 0.5) + DMatrix::identity(n, n) * (2.0 * coupling * coupling);
        let m = DMatrix::from_row_slice(n, n, &xq[2 * n * n..3 * n * n]) * (0.3 * coupling);
        let q12 = (&m + m.transpose()) * 0.5;
        let mut q = DMatrix::<f64>::zeros(2 * n, 2 * n);
        q.view_mut((0, 0), (n, n)).copy_from(&q11);
        q.view_mut((0, n), (n, n)).copy_from(&q12);
        q.view_mut((n, 0), (n, n)).copy_from(&q12.transpose());
        q.view_mut((n, n), (n, n)).copy_from(&q22);
        prop_assume!(min_sym_eig(&q) > 1e-3);
        let r = spd_from(&yr, n, 0.05);
        let d = synthesize(&q, &r, None).map_err(|e| TestCaseError::fail(e.to_string()))?;

        let q1 = q11.clone().cholesky().expect("SPD").l().transpose();
        let q1_inv = q1.clone().try_inverse().expect("invertible");
        let at = -(q1_inv.transpose() * &q12 * &q1_inv);
        let at = (&at + at.transpose()) * 0.5;
        let sc = &q22 - q12.transpose() * q11.clone().try_inverse().expect("invertible") * &q12;
        let st = q1_inv.transpose() * sc * &q1_inv;
        let st = (&st + st.transpose()) * 0.5;
        let inner = &at * &at + st;
        let x = &at + sym_fn(&((&inner + inner.transpose()) * 0.5), f64::sqrt);
        let k = q1.transpose() * x * &q1;
        prop_assert!((&d.k - &k).norm() <= 1e-8 * k.norm(), "K {} vs closed form {}", d.k, k);
    }

    #[test]
    fn cross_weight_solves_eq_32(
        (n, xq, yr, coupling, _e, extra) in weights()
    ) {
        let q = coupled_q(&xq, n, coupling, 0.05);
        let r = spd_from(&yr, n, 0.05);
        // S scaled so that Q - S'R^-1 S >= Q/2 > 0 (eq 30).
        let s_raw = DMatrix::from_row_slice(n, 2 * n, &extra[2 * n..]);
        let r_inv = r.clone().try_inverse().expect("invertible");
        let big = s_raw.transpose() * &r_inv * &s_raw;
        let lam = big.clone().symmetric_eigen().eigenvalues.max();
        let beta = if lam > 0.0 { (0.5 * min_sym_eig(&q) / lam).sqrt() } else { 1.0 };
        let s = s_raw * beta;
        prop_assert!(min_sym_eig(&(&q - s.transpose() * &r_inv * &s)) > 0.0);

        let d = synthesize(&q, &r, Some(&s)).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let res = residual_22(&q, &r, Some(&s), &d.t11, &d.t12, &d.k);
        prop_assert!(res <= 1e-9 * q.norm(), "residual of (32) {res:e}");
        prop_assert!(min_sym_eig(&d.k) > 0.0);

        // Same K as without S; T1 shifted by -S.
        let d0 = synthesize(&q, &r, None).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!((&d.k - &d0.k).norm() <= 1e-10 * d0.k.norm());
        prop_assert!((&d.t11 - (&d0.t11 - s.view((0, 0), (n, n)))).norm() <= 1e-10 * d0.t11.norm());

        // u* = -R^-1 (S + B'T0) x~ (eq 31) and dV/dt = -L1(x~, u*).
        let x = &extra[..2 * n];
        let u = d.optimal_control(x).expect("2n entries");
        let vd = v_dot(&d.t11, &d.t12, &d.k, x, u.as_slice());
        let l1 = lagrangian(&q, &r, Some(&s), x, u.as_slice());
        prop_assert!(l1 > 0.0);
        prop_assert!(rel_close(vd, -l1, 1e-8), "dV/dt {vd} vs -L1 {}", -l1);
    }
}

#[test]
fn twelve_joints_with_coupling() {
    let n = 12;
    // Deterministic pseudo-random entries (a fixed linear congruential sequence).
    let mut rng = Lcg64::new(12345);
    let mut next = move || rng.symmetric(1.0);
    let xq: Vec<f64> = (0..4 * n * n).map(|_| next()).collect();
    let yr: Vec<f64> = (0..n * n).map(|_| next()).collect();
    let q = coupled_q(&xq, n, 3.0, 0.01);
    let r = spd_from(&yr, n, 0.01);
    let d = synthesize(&q, &r, None).expect("solvable");
    assert!(d.residual <= 1e-9 * q.norm(), "residual {:e}", d.residual);
    assert!(min_sym_eig(&d.k) > 0.0);
    let t11_inv = d.t11.clone().try_inverse().expect("invertible");
    assert!(is_hurwitz(&(-(t11_inv * &d.t12))));
    let care = d.care.as_ref().expect("general construction");
    assert!(
        care.relative_residual < 1e-13,
        "{:e}",
        care.relative_residual
    );
}

#[test]
fn repeated_eigenvalues_with_coupling() {
    // Q = [[a I, b I], [b I, c I]]: K = k I with k^2 + 2 b k + b^2 - a c = 0 ... i.e.
    // (k + b)^2 = a c, k = sqrt(a c) - b, an n-fold repeated eigenvalue of everything.
    let (a, b, c, n) = (4.0, 1.5, 9.0, 5);
    let id = DMatrix::<f64>::identity(n, n);
    let mut q = DMatrix::<f64>::zeros(2 * n, 2 * n);
    q.view_mut((0, 0), (n, n)).copy_from(&(&id * a));
    q.view_mut((0, n), (n, n)).copy_from(&(&id * b));
    q.view_mut((n, 0), (n, n)).copy_from(&(&id * b));
    q.view_mut((n, n), (n, n)).copy_from(&(&id * c));
    let d = synthesize(&q, &(&id * 0.1), None).expect("solvable");
    let k = (a * c).sqrt() - b;
    assert!((&d.k - &id * k).amax() < 1e-12, "K = {}", d.k);
    assert!(d.residual < 1e-12 * q.norm());
}

#[test]
fn hurwitz_check_can_fail() {
    let unstable = DMatrix::from_row_slice(2, 2, &[-1.0, 3.0, 0.0, 0.5]);
    assert!(!is_hurwitz(&unstable));
    let stable = DMatrix::from_row_slice(2, 2, &[-1.0, 3.0, 0.0, -0.5]);
    assert!(is_hurwitz(&stable));
}
