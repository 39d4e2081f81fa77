//! Conversions between nalgebra (the public interface) and faer (the factorizations),
//! plus the few elementwise helpers the synthesis needs.

use faer::Mat;
use nalgebra::DMatrix;

/// Copy a nalgebra matrix into a faer matrix.
pub(crate) fn to_faer(m: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// Copy a faer matrix (or view) into a nalgebra matrix.
pub(crate) fn from_faer(m: faer::MatRef<'_, f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// (A + A') / 2.
pub(crate) fn symmetrize(a: &DMatrix<f64>) -> DMatrix<f64> {
    // Halved first: a_ij + a_ji overflows for entries near f64::MAX.
    a * 0.5 + a.transpose() * 0.5
}

/// Largest |a_ij| (0 for an empty matrix).
pub(crate) fn max_abs(a: &DMatrix<f64>) -> f64 {
    a.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// Some(c) when `a` equals c I exactly: zero off the diagonal, one value on it.
pub(crate) fn exact_scalar_multiple_of_identity(a: &DMatrix<f64>) -> Option<f64> {
    if a.nrows() != a.ncols() || a.nrows() == 0 {
        return None;
    }
    let c = a[(0, 0)];
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            let expected = if i == j { c } else { 0.0 };
            if a[(i, j)] != expected {
                return None;
            }
        }
    }
    Some(c)
}
