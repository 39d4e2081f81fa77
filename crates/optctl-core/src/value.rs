//! The value function V of eq (28) and the Lagrangians L of eq (16) and L1 of eq (29).

use nalgebra::{DMatrix, DVector};

use crate::synthesis::Design;

/// V(x~) = 1/2 x~' T0' diag(M, K) T0 x~ (eqs 21, 28), evaluated as
/// 1/2 z1' M z1 + 1/2 q~' K q~ with z1 = T11 qd~ + T12 q~ (eq 12) and x~ = (qd~, q~).
/// `m` is the inertia matrix M(q) (n x n). Returns NaN when `x_tilde` does not have 2n
/// entries or `m` is not n x n.
pub fn lyapunov_v(design: &Design, x_tilde: &[f64], m: &DMatrix<f64>) -> f64 {
    let n = design.n;
    if x_tilde.len() != 2 * n || m.nrows() != n || m.ncols() != n {
        return f64::NAN;
    }
    let qd = DVector::from_column_slice(&x_tilde[..n]);
    let q = DVector::from_column_slice(&x_tilde[n..]);
    let z1 = &design.t11 * &qd + &design.t12 * &q;
    0.5 * (z1.dot(&(m * &z1)) + q.dot(&(&design.k * &q)))
}

/// L(x~, u) = 1/2 x~'Q x~ + 1/2 u'R u (eq 16) when `s` is None, and
/// L1(x~, u) = 1/2 x~'Q x~ + 1/2 u'R u + u'S x~ (eq 29) otherwise. Returns NaN when the
/// shapes disagree (Q 2n x 2n, R n x n, S n x 2n, x~ of length 2n, u of length n).
pub fn lagrangian(
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
    x_tilde: &[f64],
    u: &[f64],
) -> f64 {
    let n = u.len();
    let ok = q.nrows() == 2 * n
        && q.ncols() == 2 * n
        && r.nrows() == n
        && r.ncols() == n
        && x_tilde.len() == 2 * n
        && s.is_none_or(|s| s.nrows() == n && s.ncols() == 2 * n);
    if !ok {
        return f64::NAN;
    }
    let x = DVector::from_column_slice(x_tilde);
    let u = DVector::from_column_slice(u);
    let mut l = 0.5 * x.dot(&(q * &x)) + 0.5 * u.dot(&(r * &u));
    if let Some(s) = s {
        l += u.dot(&(s * &x));
    }
    l
}
