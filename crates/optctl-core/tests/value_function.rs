//! V of eq (28), L of eqs (16)/(29), and J(u*) = V(x~(0)) of eq (27) for constant M.

mod common;

use common::*;
use nalgebra::DMatrix;
use optctl_core::{lagrangian, lyapunov_v, synthesize};

#[test]
fn v_by_hand_on_the_paper_design() {
    let d = synthesize(
        &(DMatrix::identity(4, 4) * 100.0),
        &(DMatrix::identity(2, 2) * 0.02),
        None,
    )
    .expect("paper weights");
    let m = DMatrix::from_row_slice(2, 2, &[2.0, 0.5, 0.5, 1.0]);
    // z1 = sqrt(2) (qd + q) = sqrt(2) (4, 6); 1/2 z1'M z1 = (4, 6) M (4, 6)' = 92;
    // 1/2 q'K q = 50 (9 + 16) = 1250.
    let v = lyapunov_v(&d, &[1.0, 2.0, 3.0, 4.0], &m);
    assert!((v - 1342.0).abs() < 1e-9, "V = {v}");
}

#[test]
fn v_matches_the_matrix_form() {
    let q = DMatrix::from_row_slice(
        4,
        4,
        &[
            4.0, 1.0, 0.5, -0.3, 1.0, 3.0, 0.2, 0.4, 0.5, 0.2, 5.0, 1.0, -0.3, 0.4, 1.0, 2.0,
        ],
    );
    let r = DMatrix::from_row_slice(2, 2, &[0.5, 0.1, 0.1, 0.2]);
    let d = synthesize(&q, &r, None).expect("valid");
    let m = DMatrix::from_row_slice(2, 2, &[3.0, -0.7, -0.7, 1.5]);
    let x = [0.3, -1.2, 0.8, 2.0];
    // 1/2 x' T0' diag(M, K) T0 x built explicitly.
    let mut dm = DMatrix::<f64>::zeros(4, 4);
    dm.view_mut((0, 0), (2, 2)).copy_from(&m);
    dm.view_mut((2, 2), (2, 2)).copy_from(&d.k);
    let t0 = d.t0();
    assert_eq!(t0[(2, 2)], 1.0);
    assert_eq!(t0[(3, 0)], 0.0);
    let xv = nalgebra::DVector::from_column_slice(&x);
    let expected = 0.5 * (t0.transpose() * dm * &t0 * &xv).dot(&xv);
    let v = lyapunov_v(&d, &x, &m);
    assert!(
        (v - expected).abs() < 1e-12 * expected.abs(),
        "{v} vs {expected}"
    );
    assert!(v > 0.0);
    // Wrong shapes give NaN, not a panic.
    assert!(lyapunov_v(&d, &x[..3], &m).is_nan());
    assert!(lyapunov_v(&d, &x, &DMatrix::identity(3, 3)).is_nan());
}

#[test]
fn lagrangian_by_hand() {
    // n = 1: x~ = (1, 2), u = 3.
    let q = DMatrix::from_row_slice(2, 2, &[2.0, 1.0, 1.0, 3.0]);
    let r = DMatrix::from_element(1, 1, 4.0);
    let s = DMatrix::from_row_slice(1, 2, &[0.5, -1.0]);
    // 1/2 x'Qx = 1/2 (2 + 2*2 + 12) = 9; 1/2 u'Ru = 18; u'Sx = 3 (0.5 - 2) = -4.5.
    assert_eq!(lagrangian(&q, &r, None, &[1.0, 2.0], &[3.0]), 27.0);
    assert_eq!(lagrangian(&q, &r, Some(&s), &[1.0, 2.0], &[3.0]), 22.5);
    assert!(lagrangian(&q, &r, None, &[1.0], &[3.0]).is_nan());
    assert!(lagrangian(&q, &r, Some(&DMatrix::zeros(1, 1)), &[1.0, 2.0], &[3.0]).is_nan());
}

/// J(u*) = integral of L(x~, u*) = V(x~(0)) (eq 27), for a constant inertia M, where the
/// closed loop is linear: M (T11 qdd~ + T12 qd~) = u* = -gain x~ (eq 14 with Mdot = 0).
/// Then J = 1/2 x0' P x0 with Acl'P + P Acl = -(Q + gain' R gain), solved here by a
/// Kronecker system in nalgebra.
#[test]
fn cost_to_go_equals_v_for_constant_inertia() {
    let n = 2;
    let q = DMatrix::from_row_slice(
        4,
        4,
        &[
            4.0, 1.0, 0.5, -0.3, 1.0, 3.0, 0.2, 0.4, 0.5, 0.2, 5.0, 1.0, -0.3, 0.4, 1.0, 2.0,
        ],
    );
    let r = DMatrix::from_row_slice(2, 2, &[0.5, 0.1, 0.1, 0.2]);
    let d = synthesize(&q, &r, None).expect("valid");
    let m = DMatrix::from_row_slice(2, 2, &[3.0, -0.7, -0.7, 1.5]);

    let t11_inv = d.t11.clone().try_inverse().expect("invertible");
    let m_inv = m.clone().try_inverse().expect("invertible");
    // qdd~ = T11^-1 (M^-1 (-gain x~) - T12 qd~)
    let mut acl = DMatrix::<f64>::zeros(2 * n, 2 * n);
    let top = -(&t11_inv * &m_inv * &d.gain);
    acl.view_mut((0, 0), (n, 2 * n)).copy_from(&top);
    let t12_term = -(&t11_inv * &d.t12);
    let mut tl = acl.view_mut((0, 0), (n, n));
    tl += t12_term;
    acl.view_mut((n, 0), (n, n))
        .copy_from(&DMatrix::identity(n, n));
    assert!(is_hurwitz(&acl));

    let w = &q + d.gain.transpose() * &r * &d.gain;
    let nn = 4 * n * n;
    let dim = 2 * n;
    let mut l = DMatrix::<f64>::zeros(nn, nn);
    for j in 0..dim {
        for i in 0..dim {
            for k in 0..dim {
                l[(i + dim * j, k + dim * j)] += acl[(k, i)];
                l[(i + dim * j, i + dim * k)] += acl[(k, j)];
            }
        }
    }
    let p = l
        .lu()
        .solve(&nalgebra::DVector::from_column_slice((-w).as_slice()))
        .expect("stable");
    let p = DMatrix::from_column_slice(dim, dim, p.as_slice());
    for x in [
        [1.0, 0.0, 0.0, 0.0],
        [0.3, -1.2, 0.8, 2.0],
        [0.0, 0.0, 1.0, 1.0],
    ] {
        let xv = nalgebra::DVector::from_column_slice(&x);
        let j = 0.5 * (&p * &xv).dot(&xv);
        let v = lyapunov_v(&d, &x, &m);
        assert!((j - v).abs() < 1e-9 * v, "J {j} vs V {v}");
    }
}
