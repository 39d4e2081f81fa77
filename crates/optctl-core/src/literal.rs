//! Theorem 1 exactly as printed (eqs 24-25): T11 = R1'Q1, T12 = R1'Q2,
//! K = (Q1'Q2 + Q2'Q1)/2 - (Q12' + Q12)/2 with plain (upper) Cholesky factors
//! Q1'Q1 = Q11, Q2'Q2 = Q22, R1'R1 = R.
//!
//! Only the off-diagonal blocks of eq (22) can fail: the upper-right one reads
//! K + Q12 - Q1'Q2 = skew(Q12) - skew(Q1'Q2) with skew(X) = (X - X')/2. It vanishes
//! exactly when Q1'Q2 - Q12 is symmetric, e.g. for diagonal Q11 and Q22 with a symmetric
//! Q12 (in particular diagonal Q), but not in general, not even for Q12 = 0 with full
//! Q11, Q22 (the solution is then the geometric mean Q11 # Q22). On a general Q the
//! construction does not solve (22); [`synthesize_literal`] therefore always reports the
//! residual and never claims more. Use [`crate::synthesize`] for a design that solves (22).

use nalgebra::DMatrix;

use crate::dense::{exact_scalar_multiple_of_identity, symmetrize};
use crate::error::SynthError;
use crate::factor::cholesky_upper;
use crate::residual::residual_22;
use crate::synthesis::{
    Design, Method, R1Choice, blocks, check_t11, spd_inverse, validate_weights,
};

/// The construction of Theorem 1, eq (25), with plain Cholesky factors (see the module
/// docs). The returned [`Design::residual`] is the Frobenius norm of the left side of
/// eq (22) for this K and T0: 0 (to rounding) for diagonal Q, generally large otherwise,
/// in which case the design is not optimal and V of eq (28) is not a Hamilton's principal
/// function. [`Design::method`] is [`Method::LiteralTheorem1`].
///
/// # Errors
/// The input errors of [`crate::synthesize`], and [`SynthError::NotPositiveDefinite`]
/// naming K when the hypothesis K > 0 of eq (24) fails.
pub fn synthesize_literal(q: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<Design, SynthError> {
    let w = validate_weights(q, r, None)?;
    let n = w.n;
    let (q11, q12, q22) = blocks(&w.q, n);
    let q1 = cholesky_upper(&q11, "Q11 (upper-left block of Q)")?;
    let q2 = cholesky_upper(&q22, "Q22 (lower-right block of Q)")?;
    let r1 = cholesky_upper(&w.r, "R")?;
    let t11 = r1.transpose() * &q1;
    let t12 = r1.transpose() * &q2;
    let q1tq2 = q1.transpose() * &q2;
    let k = symmetrize(&q1tq2) - symmetrize(&q12);
    cholesky_upper(
        &k,
        "K = (Q1'Q2 + Q2'Q1)/2 - (Q12' + Q12)/2 (hypothesis of eq 24)",
    )?;
    check_t11(&t11, 0.0)?;
    let r_inv = spd_inverse(&w.r, "R")?;
    let mut t1 = DMatrix::<f64>::zeros(n, 2 * n);
    t1.view_mut((0, 0), (n, n)).copy_from(&t11);
    t1.view_mut((0, n), (n, n)).copy_from(&t12);
    let gain = &r_inv * t1;
    let residual = residual_22(&w.q, &w.r, None, &t11, &t12, &k);
    crate::synthesis::check_finite_design(&w.q, &w.r, &t11, &t12, &k, &gain, residual)?;
    let scalar_t11 = exact_scalar_multiple_of_identity(&t11);
    Ok(Design {
        n,
        t11,
        t12,
        k,
        q: w.q,
        r: w.r,
        r_inv,
        s: None,
        q1,
        q2,
        r1,
        r1_choice: R1Choice::Cholesky,
        gain,
        residual,
        scalar_t11,
        method: Method::LiteralTheorem1,
        care: None,
    })
}
