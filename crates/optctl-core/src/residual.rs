//! Residual of the algebraic matrix equation (22), or (32) with the cross weight S:
//!
//! ```text
//! [[0, K'], [K, 0]] + Q - W' R^-1 W,   W = S + B'T0 = [S1 + T11, S2 + T12]
//! ```
//!
//! (S = 0 gives eq 22; the transpose dropped in (22) and in the appendix is restored:
//! the last term is T0'B R^-1 B'T0.) A design solves the Hamilton-Jacobi equation (19)
//! exactly when this matrix vanishes, so its norm is reported with every design.

use nalgebra::DMatrix;

use crate::factor::{cholesky_upper, lu_solve};

/// The left-hand side of eq (22) (`s` = None) or eq (32) as a 2n x 2n matrix. None when
/// the shapes are inconsistent (Q 2n x 2n, R, T11, T12, K n x n, S n x 2n) or R is
/// singular. R^-1 is applied through its Cholesky factor when R > 0, else by LU.
pub fn residual_matrix(
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
    t11: &DMatrix<f64>,
    t12: &DMatrix<f64>,
    k: &DMatrix<f64>,
) -> Option<DMatrix<f64>> {
    let n = r.nrows();
    let square = |m: &DMatrix<f64>| m.nrows() == n && m.ncols() == n;
    if n == 0 || !square(r) || !square(t11) || !square(t12) || !square(k) {
        return None;
    }
    if q.nrows() != 2 * n || q.ncols() != 2 * n {
        return None;
    }
    let mut w = DMatrix::<f64>::zeros(n, 2 * n);
    w.view_mut((0, 0), (n, n)).copy_from(t11);
    w.view_mut((0, n), (n, n)).copy_from(t12);
    if let Some(s) = s {
        if s.nrows() != n || s.ncols() != 2 * n {
            return None;
        }
        w += s;
    }
    // W' R^-1 W, symmetric by construction when R = R1'R1: (R1^-T W)'(R1^-T W).
    let wrw = match cholesky_upper(r, "R") {
        Ok(r1) => {
            let v = lu_solve(&r1.transpose(), &w)?;
            v.transpose() * v
        }
        Err(_) => w.transpose() * lu_solve(r, &w)?,
    };
    let mut out = q - wrw;
    {
        let mut ur = out.view_mut((0, n), (n, n));
        ur += k.transpose();
    }
    {
        let mut ll = out.view_mut((n, 0), (n, n));
        ll += k;
    }
    Some(out)
}

/// Frobenius norm of the left-hand side of eq (22) (`s` = None) or eq (32); see
/// [`residual_matrix`]. NaN when the shapes are inconsistent or R is singular.
pub fn residual_22(
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
    t11: &DMatrix<f64>,
    t12: &DMatrix<f64>,
    k: &DMatrix<f64>,
) -> f64 {
    residual_matrix(q, r, s, t11, t12, k).map_or(f64::NAN, |m| scaled_norm(&m))
}

/// Frobenius norm without overflow or underflow of the squares: `s |m / s|` with
/// `s = max |m_ij|`.
pub(crate) fn scaled_norm(m: &DMatrix<f64>) -> f64 {
    let s = m.amax();
    if s == 0.0 || !s.is_finite() {
        return if m.iter().all(|x| x.is_finite()) {
            0.0
        } else {
            f64::NAN
        };
    }
    s * (m / s).norm()
}
