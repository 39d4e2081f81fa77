//! Theorem 1 / eq (25) as printed versus the general construction.

mod common;

use common::*;
use nalgebra::DMatrix;
use optctl_core::{Method, SynthError, synthesize, synthesize_literal};

fn assemble(q11: &DMatrix<f64>, q12: &DMatrix<f64>, q22: &DMatrix<f64>) -> DMatrix<f64> {
    let n = q11.nrows();
    let mut q = DMatrix::<f64>::zeros(2 * n, 2 * n);
    q.view_mut((0, 0), (n, n)).copy_from(q11);
    q.view_mut((0, n), (n, n)).copy_from(q12);
    q.view_mut((n, 0), (n, n)).copy_from(&q12.transpose());
    q.view_mut((n, n), (n, n)).copy_from(q22);
    q
}

fn upper_chol(a: &DMatrix<f64>) -> DMatrix<f64> {
    a.clone().cholesky().expect("SPD").l().transpose()
}

fn skew(a: &DMatrix<f64>) -> DMatrix<f64> {
    (a - a.transpose()) * 0.5
}

#[test]
fn literal_construction_leaves_a_large_residual_on_general_q() {
    let q11 = DMatrix::from_row_slice(2, 2, &[4.0, 1.0, 1.0, 3.0]);
    let q22 = DMatrix::from_row_slice(2, 2, &[5.0, 2.0, 2.0, 4.0]);
    let q12 = DMatrix::from_row_slice(2, 2, &[0.3, 1.5, -1.2, 0.1]);
    let q = assemble(&q11, &q12, &q22);
    assert!(min_sym_eig(&q) > 0.0);
    let r = DMatrix::from_row_slice(2, 2, &[0.3, 0.05, 0.05, 0.2]);

    let lit = synthesize_literal(&q, &r).expect("K of eq (25) is positive definite here");
    assert_eq!(lit.method, Method::LiteralTheorem1);
    // Independent value: only the off-diagonal blocks of (22) fail, each by
    // skew(Q12) - skew(Q1'Q2), so the Frobenius norm is sqrt(2) times its norm.
    let q1 = upper_chol(&q11);
    let q2 = upper_chol(&q22);
    let expected = 2f64.sqrt() * (skew(&q12) - skew(&(q1.transpose() * &q2))).norm();
    assert!(
        (lit.residual - expected).abs() < 1e-12,
        "{} vs {expected}",
        lit.residual
    );
    assert!(
        lit.residual > 0.05 * q.norm(),
        "residual {} vs ||Q|| {}",
        lit.residual,
        q.norm()
    );

    // The general construction solves (22) on the same weights.
    let gen_design = synthesize(&q, &r, None).expect("valid");
    assert!(
        gen_design.residual < 1e-13 * q.norm(),
        "residual {:e}",
        gen_design.residual
    );
    assert!((&gen_design.k - &lit.k).norm() > 0.01, "the two K differ");
}

#[test]
fn literal_construction_is_exact_on_diagonal_q() {
    let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![4.0, 9.0, 25.0, 1.0]));
    let r = DMatrix::from_row_slice(2, 2, &[0.3, 0.05, 0.05, 0.2]);
    let lit = synthesize_literal(&q, &r).expect("diagonal Q");
    assert!(
        lit.residual < 1e-14 * q.norm(),
        "residual {:e}",
        lit.residual
    );
    // K = Q1'Q2 = diag(2*5, 3*1), the same as the general construction.
    let k = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![10.0, 3.0]));
    assert!((&lit.k - &k).amax() < 1e-14);
    let gen_design = synthesize(&q, &r, None).expect("valid");
    assert!((&gen_design.k - &k).amax() < 1e-12);
}

#[test]
fn literal_residual_vanishes_iff_q1tq2_minus_q12_is_symmetric() {
    // Diagonal Q11, Q22 with a symmetric Q12: exact.
    let q11 = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![4.0, 2.0]));
    let q22 = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![3.0, 5.0]));
    let q12 = DMatrix::from_row_slice(2, 2, &[0.5, 0.4, 0.4, -0.2]);
    let q = assemble(&q11, &q12, &q22);
    let r = DMatrix::identity(2, 2);
    let lit = synthesize_literal(&q, &r).expect("valid");
    assert!(
        lit.residual < 1e-14 * q.norm(),
        "residual {:e}",
        lit.residual
    );

    // Q12 = 0 but full Q11, Q22: not exact; the solution is the geometric mean instead.
    let q11 = DMatrix::from_row_slice(2, 2, &[4.0, 1.5, 1.5, 2.0]);
    let q22 = DMatrix::from_row_slice(2, 2, &[3.0, -1.0, -1.0, 5.0]);
    let q = assemble(&q11, &DMatrix::zeros(2, 2), &q22);
    let lit = synthesize_literal(&q, &r).expect("valid");
    assert!(lit.residual > 0.1, "residual {}", lit.residual);
    let gen_design = synthesize(&q, &r, None).expect("valid");
    let gm = geometric_mean(&q11, &q22);
    assert!((&gen_design.k - &gm).norm() < 1e-12 * gm.norm());
}

#[test]
fn literal_hypothesis_can_fail_although_q_is_positive_definite() {
    // Q12 = 0 and Q > 0, yet sym(Q1'Q2) = diag(1, -0.9602) is indefinite: condition (24)
    // fails and the literal K is not positive definite.
    let q11 = DMatrix::from_row_slice(2, 2, &[1.0, 0.99, 0.99, 1.0]);
    let q22 = DMatrix::from_row_slice(2, 2, &[1.0, -0.99, -0.99, 1.0]);
    let q = assemble(&q11, &DMatrix::zeros(2, 2), &q22);
    let r = DMatrix::identity(2, 2);
    let err = synthesize_literal(&q, &r).unwrap_err();
    match &err {
        SynthError::NotPositiveDefinite {
            matrix,
            min_eigenvalue,
        } => {
            assert!(matrix.contains("eq 24"), "{matrix}");
            assert!((min_eigenvalue + 0.9602).abs() < 1e-12, "{min_eigenvalue}");
        }
        other => panic!("unexpected error {other}"),
    }
    assert!(err.to_string().contains("not positive definite"), "{err}");
    // The general construction has no such restriction.
    let d = synthesize(&q, &r, None).expect("every Q > 0 works");
    assert!(d.residual < 1e-13 * q.norm());
    assert!(min_sym_eig(&d.k) > 0.0);
}
