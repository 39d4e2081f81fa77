//! The cross weight S (eqs 29-32): why Q itself, not Q - S'R^-1 S, is factored.

use nalgebra::DMatrix;
use optctl_core::{residual_22, synthesize};

#[test]
fn factoring_the_reduced_weight_would_not_solve_eq_32() {
    let q = DMatrix::from_row_slice(
        4,
        4,
        &[
            4.0, 1.0, 0.3, 1.5, 1.0, 3.0, -1.2, 0.1, 0.3, -1.2, 5.0, 2.0, 1.5, 0.1, 2.0, 4.0,
        ],
    );
    let r = DMatrix::from_row_slice(2, 2, &[0.3, 0.05, 0.05, 0.2]);
    let s = DMatrix::from_row_slice(2, 4, &[0.2, 0.0, 0.1, 0.0, 0.0, -0.1, 0.0, 0.05]);

    let d = synthesize(&q, &r, Some(&s)).expect("valid");
    assert!(
        d.residual < 1e-13 * q.norm(),
        "residual of (32) {:e}",
        d.residual
    );

    // The alternative: design for Q - S'R^-1 S and shift by S. Eq (32) is not solved.
    let q_eff = &q - s.transpose() * r.clone().try_inverse().expect("invertible") * &s;
    let q_eff = (&q_eff + q_eff.transpose()) * 0.5;
    let alt = synthesize(&q_eff, &r, None).expect("Q - S'R^-1 S > 0 here");
    let t11 = &alt.t11 - s.view((0, 0), (2, 2));
    let t12 = &alt.t12 - s.view((0, 2), (2, 2));
    let res = residual_22(&q, &r, Some(&s), &t11, &t12, &alt.k);
    assert!(
        res > 0.05,
        "residual of (32) for the reduced-weight design: {res}"
    );
}
