//! Checks on the weights Q, R, S before synthesis (the hypotheses Q = Q' > 0, R = R' > 0
//! of eq 24 and the shapes of eqs 16 and 29).

use nalgebra::DMatrix;

use crate::dense::max_abs;
use crate::error::SynthError;
use crate::factor::cholesky_upper;

/// Relative tolerance of the symmetry check: a matrix passes when
/// max |a_ij - a_ji| <= `SYMMETRY_TOLERANCE` * max |a_ij|.
pub const SYMMETRY_TOLERANCE: f64 = 1e-10;

/// Check that `m` is `rows` x `cols`.
///
/// # Errors
/// [`SynthError::Dimensions`] stating the expected and the actual shape.
pub fn dimensions(
    m: &DMatrix<f64>,
    name: &str,
    rows: usize,
    cols: usize,
    what: &str,
) -> Result<(), SynthError> {
    if m.nrows() == rows && m.ncols() == cols {
        Ok(())
    } else {
        Err(SynthError::Dimensions {
            matrix: name.to_string(),
            expected: format!("{rows}x{cols} ({what})"),
            rows: m.nrows(),
            cols: m.ncols(),
        })
    }
}

/// Check that the state weight Q of eq (16) is square of even size 2n, n >= 1, and
/// return n.
///
/// # Errors
/// [`SynthError::Dimensions`] otherwise.
pub fn state_dimension(q: &DMatrix<f64>, name: &str) -> Result<usize, SynthError> {
    let (r, c) = q.shape();
    if r == c && r >= 2 && r % 2 == 0 {
        Ok(r / 2)
    } else {
        Err(SynthError::Dimensions {
            matrix: name.to_string(),
            expected: "a square 2n x 2n matrix with n >= 1 (weight of x~ = (qd~, q~), eq 16)"
                .to_string(),
            rows: r,
            cols: c,
        })
    }
}

/// Check that every entry of `m` is finite.
///
/// # Errors
/// [`SynthError::NonFinite`] naming the first offending entry.
pub fn finite(m: &DMatrix<f64>, name: &str) -> Result<(), SynthError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let v = m[(i, j)];
            if !v.is_finite() {
                return Err(SynthError::NonFinite {
                    matrix: name.to_string(),
                    row: i,
                    col: j,
                    value: v,
                });
            }
        }
    }
    Ok(())
}

/// Check symmetry within [`SYMMETRY_TOLERANCE`] (relative to the largest entry).
/// `m` must be square (check [`dimensions`] first).
///
/// # Errors
/// [`SynthError::NotSymmetric`] with the largest asymmetry and the tolerance.
pub fn symmetric(m: &DMatrix<f64>, name: &str) -> Result<(), SynthError> {
    let n = m.nrows().min(m.ncols());
    let mut max_asym = 0.0_f64;
    for j in 0..n {
        for i in (j + 1)..n {
            max_asym = max_asym.max((m[(i, j)] - m[(j, i)]).abs());
        }
    }
    let tolerance = SYMMETRY_TOLERANCE * max_abs(m);
    if max_asym <= tolerance {
        Ok(())
    } else {
        Err(SynthError::NotSymmetric {
            matrix: name.to_string(),
            max_asymmetry: max_asym,
            tolerance,
        })
    }
}

/// Check positive definiteness by a Cholesky factorization (eq 24).
///
/// # Errors
/// [`SynthError::NotPositiveDefinite`] reporting the smallest eigenvalue.
pub fn positive_definite(m: &DMatrix<f64>, name: &str) -> Result<(), SynthError> {
    cholesky_upper(m, name).map(|_| ())
}

/// Finite, symmetric and positive definite, in that order.
///
/// # Errors
/// The first failing check.
pub fn weight(m: &DMatrix<f64>, name: &str) -> Result<(), SynthError> {
    finite(m, name)?;
    symmetric(m, name)?;
    positive_definite(m, name)
}
