//! The paper's example (eqs 52-59): Q = 100 I4, R = 0.02 I2.

use nalgebra::DMatrix;
use optctl_core::{Method, R1Choice, synthesize, synthesize_literal};

fn paper() -> (DMatrix<f64>, DMatrix<f64>) {
    (
        DMatrix::identity(4, 4) * 100.0,
        DMatrix::identity(2, 2) * 0.02,
    )
}

#[test]
fn paper_weights_give_t11_t12_sqrt2_and_k_100() {
    let (q, r) = paper();
    let d = synthesize(&q, &r, None).expect("paper weights are valid");
    let s2 = 2.0_f64.sqrt();
    let id = DMatrix::<f64>::identity(2, 2);
    assert_eq!(d.method, Method::GeneralCare);
    assert_eq!(d.r1_choice, R1Choice::ScaledInverseQ1);
    assert!((&d.t11 - &id * s2).amax() < 1e-12, "T11 = {}", d.t11);
    assert!((&d.t12 - &id * s2).amax() < 1e-12, "T12 = {}", d.t12);
    assert!((&d.k - &id * 100.0).amax() < 1e-12, "K = {}", d.k);
    let t = d.scalar_t11.expect("T11 = t11 I exactly");
    assert!((t - s2).abs() < 1e-12, "t11 = {t}");
    // T11 is t11 I exactly, not just to rounding.
    assert_eq!(d.t11[(0, 1)], 0.0);
    assert_eq!(d.t11[(1, 0)], 0.0);
    assert_eq!(d.t11[(0, 0)], d.t11[(1, 1)]);
    assert!(d.residual < 1e-12, "residual {}", d.residual);
    // Gain R^-1 [T11 T12] = 50 sqrt(2) [I I]; T11^-1 u* = -50 (qd + q) as in eq (59).
    let g = 50.0 * s2;
    for i in 0..2 {
        for j in 0..4 {
            let expected = if j % 2 == i { g } else { 0.0 };
            assert!(
                (d.gain[(i, j)] - expected).abs() < 1e-10,
                "gain = {}",
                d.gain
            );
        }
    }
    let u = d
        .optimal_control(&[1.0, 2.0, 3.0, 4.0])
        .expect("2n entries");
    assert!((u[0] / s2 + 50.0 * (1.0 + 3.0)).abs() < 1e-9);
    assert!((u[1] / s2 + 50.0 * (2.0 + 4.0)).abs() < 1e-9);
}

#[test]
fn literal_theorem_agrees_on_the_paper_weights() {
    let (q, r) = paper();
    let d = synthesize_literal(&q, &r).expect("diagonal Q");
    assert_eq!(d.method, Method::LiteralTheorem1);
    let s2 = 2.0_f64.sqrt();
    assert!((&d.t11 - DMatrix::<f64>::identity(2, 2) * s2).amax() < 1e-12);
    assert!((&d.t12 - DMatrix::<f64>::identity(2, 2) * s2).amax() < 1e-12);
    assert!((&d.k - DMatrix::<f64>::identity(2, 2) * 100.0).amax() < 1e-12);
    assert!(d.residual < 1e-12, "residual {}", d.residual);
    let t = d.scalar_t11.expect("diagonal Cholesky factors");
    assert!((t - s2).abs() < 1e-12);
}

#[test]
fn t11_is_scalar_iff_r_is_proportional_to_inverse_q11() {
    // Coupled Q with a full Q11, R = 3 Q11^-1: T11 = sqrt(3) I exactly.
    let q = DMatrix::from_row_slice(
        4,
        4,
        &[
            4.0, 1.0, 0.5, -0.3, //
            1.0, 3.0, 0.2, 0.4, //
            0.5, 0.2, 5.0, 1.0, //
            -0.3, 0.4, 1.0, 2.0,
        ],
    );
    let q11 = q.view((0, 0), (2, 2)).into_owned();
    let r = q11.clone().try_inverse().expect("invertible") * 3.0;
    let d = synthesize(&q, &r, None).expect("valid");
    assert_eq!(d.r1_choice, R1Choice::ScaledInverseQ1);
    let t = d.scalar_t11.expect("scalar");
    assert!((t - 3.0_f64.sqrt()).abs() < 1e-12, "t11 = {t}");
    assert!(d.residual < 1e-12 * q.norm(), "residual {}", d.residual);
    // R1'R1 = R for the chosen factor.
    assert!((d.r1.transpose() * &d.r1 - &r).norm() < 1e-12 * r.norm());

    // A generic R: Cholesky factor, T11 not a multiple of I.
    let r = DMatrix::from_row_slice(2, 2, &[0.5, 0.1, 0.1, 0.2]);
    let d = synthesize(&q, &r, None).expect("valid");
    assert_eq!(d.r1_choice, R1Choice::Cholesky);
    assert_eq!(d.scalar_t11, None);
    assert!(d.residual < 1e-12 * q.norm(), "residual {}", d.residual);
}

#[test]
fn scalar_factor_with_a_scalar_cross_weight() {
    // Paper weights with S = [0.4 I, 0.1 I]: R1 = t11 Q1^-T still, T11 = (sqrt(2) - 0.4) I.
    let (q, r) = paper();
    let mut s = DMatrix::<f64>::zeros(2, 4);
    for i in 0..2 {
        s[(i, i)] = 0.4;
        s[(i, i + 2)] = 0.1;
    }
    let d = synthesize(&q, &r, Some(&s)).expect("Q - S'R^-1 S = 100 I - 8.5 blocks > 0");
    assert_eq!(d.r1_choice, R1Choice::ScaledInverseQ1);
    let s2 = 2.0_f64.sqrt();
    let t = d.scalar_t11.expect("S1 is a multiple of I");
    assert!((t - (s2 - 0.4)).abs() < 1e-12, "t11 = {t}");
    assert!((&d.t12 - DMatrix::<f64>::identity(2, 2) * (s2 - 0.1)).amax() < 1e-12);
    assert!((&d.k - DMatrix::<f64>::identity(2, 2) * 100.0).amax() < 1e-12);
    assert!(d.residual < 1e-12, "residual of (32) {}", d.residual);
}
