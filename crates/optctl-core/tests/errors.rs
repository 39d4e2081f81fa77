//! Every SynthError variant, with a message naming the matrix and the reason.

use nalgebra::DMatrix;
use optctl_core::{SynthError, solve_care, synthesize, synthesize_literal};

fn q4() -> DMatrix<f64> {
    DMatrix::identity(4, 4) * 100.0
}
fn r2() -> DMatrix<f64> {
    DMatrix::identity(2, 2) * 0.02
}

#[test]
fn wrong_dimensions_say_expected_and_got() {
    let err = synthesize(&DMatrix::identity(3, 3), &r2(), None).unwrap_err();
    assert!(matches!(err, SynthError::Dimensions { .. }));
    let msg = err.to_string();
    assert!(msg.starts_with("Q has wrong dimensions"), "{msg}");
    assert!(msg.contains("2n x 2n") && msg.contains("got 3x3"), "{msg}");

    let msg = synthesize(&q4(), &DMatrix::identity(3, 3), None)
        .unwrap_err()
        .to_string();
    assert!(msg.starts_with("R has wrong dimensions"), "{msg}");
    assert!(
        msg.contains("expected 2x2") && msg.contains("got 3x3"),
        "{msg}"
    );

    let s = DMatrix::zeros(2, 2);
    let msg = synthesize(&q4(), &r2(), Some(&s)).unwrap_err().to_string();
    assert!(msg.starts_with("S has wrong dimensions"), "{msg}");
    assert!(
        msg.contains("expected 2x4") && msg.contains("got 2x2"),
        "{msg}"
    );

    let msg = synthesize(&DMatrix::zeros(0, 0), &r2(), None)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("got 0x0"), "{msg}");
}

#[test]
fn non_finite_entries_are_located() {
    let mut q = q4();
    q[(1, 2)] = f64::NAN;
    let err = synthesize(&q, &r2(), None).unwrap_err();
    match &err {
        SynthError::NonFinite {
            matrix,
            row,
            col,
            value,
        } => {
            assert_eq!((matrix.as_str(), *row, *col), ("Q", 1, 2));
            assert!(value.is_nan());
        }
        other => panic!("unexpected {other}"),
    }
    let msg = err.to_string();
    assert_eq!(
        msg,
        "Q has a non-finite entry NaN at row 1, column 2 (0-based)"
    );

    let mut r = r2();
    r[(0, 0)] = f64::INFINITY;
    let msg = synthesize(&q4(), &r, None).unwrap_err().to_string();
    assert!(msg.starts_with("R has a non-finite entry inf"), "{msg}");
}

#[test]
fn asymmetry_reports_size_and_tolerance() {
    let mut q = q4();
    q[(0, 1)] = 1.0;
    q[(1, 0)] = 1.5;
    let err = synthesize(&q, &r2(), None).unwrap_err();
    match &err {
        SynthError::NotSymmetric {
            matrix,
            max_asymmetry,
            tolerance,
        } => {
            assert_eq!(matrix, "Q");
            assert_eq!(*max_asymmetry, 0.5);
            assert!((tolerance - 1e-8).abs() < 1e-20, "{tolerance}");
        }
        other => panic!("unexpected {other}"),
    }
    let msg = err.to_string();
    assert!(
        msg.contains("Q is not symmetric") && msg.contains("5.000e-1"),
        "{msg}"
    );
    assert!(msg.contains("tolerance 1.000e-8"), "{msg}");

    // Asymmetry below the tolerance is accepted (and symmetrized).
    let mut q = q4();
    q[(0, 1)] = 1e-9;
    assert!(synthesize(&q, &r2(), None).is_ok());
}

#[test]
fn indefinite_weights_report_the_smallest_eigenvalue() {
    let mut q = q4();
    q[(1, 1)] = -3.0;
    let err = synthesize(&q, &r2(), None).unwrap_err();
    match &err {
        SynthError::NotPositiveDefinite {
            matrix,
            min_eigenvalue,
        } => {
            assert_eq!(matrix, "Q");
            assert!((min_eigenvalue + 3.0).abs() < 1e-12, "{min_eigenvalue}");
        }
        other => panic!("unexpected {other}"),
    }
    assert!(
        err.to_string()
            .contains("Q is not positive definite: smallest eigenvalue -3.0"),
        "{err}"
    );

    let r = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
    let msg = synthesize(&q4(), &r, None).unwrap_err().to_string();
    assert!(
        msg.contains("R is not positive definite: smallest eigenvalue -1.0"),
        "{msg}"
    );
    let msg = synthesize_literal(&q4(), &r).unwrap_err().to_string();
    assert!(msg.contains("R is not positive definite"), "{msg}");
}

#[test]
fn oversized_cross_weight_is_rejected() {
    // Q - S'R^-1 S with Q = I, R = I, S = [2 I, 0]: first block 1 - 4 = -3.
    let q = DMatrix::identity(4, 4);
    let r = DMatrix::identity(2, 2);
    let mut s = DMatrix::zeros(2, 4);
    s[(0, 0)] = 2.0;
    s[(1, 1)] = 2.0;
    let err = synthesize(&q, &r, Some(&s)).unwrap_err();
    match &err {
        SynthError::CrossTermNotPositive { min_eigenvalue } => {
            assert!((min_eigenvalue + 3.0).abs() < 1e-12, "{min_eigenvalue}");
        }
        other => panic!("unexpected {other}"),
    }
    assert!(
        err.to_string()
            .contains("Q - S'R^-1 S (eq 30) is not positive definite"),
        "{err}"
    );
}

#[test]
fn singular_t11_is_rejected() {
    // n = 1, Q = I, R = 1, S = [1 - 1e-13, 0]: Q - S'R^-1 S is still (barely) positive
    // definite, but T11 = R1'Q1 - S1 = 1e-13 cancels to rounding level.
    let q = DMatrix::identity(2, 2);
    let r = DMatrix::identity(1, 1);
    let s = DMatrix::from_row_slice(1, 2, &[1.0 - 1e-13, 0.0]);
    let err = synthesize(&q, &r, Some(&s)).unwrap_err();
    match &err {
        SynthError::SingularT11 {
            min_singular_value,
            scale,
        } => {
            assert!(*min_singular_value < 1e-12, "{min_singular_value}");
            assert_eq!(*scale, 1.0);
        }
        other => panic!("unexpected {other}"),
    }
    assert!(
        err.to_string()
            .contains("T11 = R1'Q1 - S1 (eq 32) is singular"),
        "{err}"
    );
    // A smaller S is fine.
    let s = DMatrix::from_row_slice(1, 2, &[0.9, 0.0]);
    let d = synthesize(&q, &r, Some(&s)).expect("valid");
    assert!((d.t11[(0, 0)] - 0.1).abs() < 1e-12);
}

#[test]
fn riccati_failure_is_reported() {
    // A = 1 unstable and G = 0: no feedback can stabilize A - G X.
    let a = DMatrix::from_element(1, 1, 1.0);
    let err = solve_care(&a, &DMatrix::zeros(1, 1), &DMatrix::from_element(1, 1, 1.0)).unwrap_err();
    assert!(matches!(err, SynthError::CareNotConverged { .. }));
    let msg = err.to_string();
    assert!(
        msg.contains("Riccati equation") && msg.contains("failed to converge"),
        "{msg}"
    );
    assert!(msg.contains("G is not positive definite"), "{msg}");

    let msg = solve_care(
        &DMatrix::zeros(2, 3),
        &DMatrix::zeros(2, 2),
        &DMatrix::zeros(2, 2),
    )
    .unwrap_err()
    .to_string();
    assert!(
        msg.contains("A (Riccati equation) has wrong dimensions"),
        "{msg}"
    );
}
