//! Dense factorizations, computed with faer: Cholesky factors (Q11 = Q1'Q1 and R = R1'R1
//! of eq 24), symmetric eigenvalues (positivity diagnostics), LU (inverses and
//! determinants for the matrix sign function) and singular values (invertibility of T11).

use faer::Side;
use faer::linalg::solvers::DenseSolveCore;
use nalgebra::DMatrix;

use crate::dense::{from_faer, to_faer};
use crate::error::SynthError;

/// Upper triangular Cholesky factor U with U'U = A (the factorization Q11 = Q1'Q1,
/// R = R1'R1 of eq 24). `A` is read as symmetric from its lower triangle.
///
/// # Errors
/// [`SynthError::NotPositiveDefinite`] (naming `name` and the smallest eigenvalue) when
/// the factorization breaks down.
pub fn cholesky_upper(a: &DMatrix<f64>, name: &str) -> Result<DMatrix<f64>, SynthError> {
    let fa = to_faer(a);
    match fa.llt(Side::Lower) {
        Ok(llt) => {
            let l = from_faer(llt.L());
            if l.iter().all(|x| x.is_finite()) && (0..l.nrows()).all(|i| l[(i, i)] > 0.0) {
                Ok(l.transpose())
            } else {
                Err(not_pd(a, name))
            }
        }
        Err(_) => Err(not_pd(a, name)),
    }
}

fn not_pd(a: &DMatrix<f64>, name: &str) -> SynthError {
    SynthError::NotPositiveDefinite {
        matrix: name.to_string(),
        min_eigenvalue: min_eigenvalue(a),
    }
}

/// Smallest eigenvalue of the symmetric part (A + A')/2 (symmetric eigenvalue
/// decomposition): the positivity diagnostic for Q > 0, R > 0 (eq 24), K > 0 (eq 25) and
/// Q - S'R^-1 S > 0 (eq 30). NaN when it cannot be computed (empty or non-finite input).
pub fn min_eigenvalue(a: &DMatrix<f64>) -> f64 {
    symmetric_eigenvalues(a)
        .and_then(|v| v.first().copied())
        .unwrap_or(f64::NAN)
}

/// Eigenvalues of the symmetric part (A + A')/2 in nondecreasing order (symmetric
/// eigenvalue decomposition, as for [`min_eigenvalue`]); None when they cannot be computed
/// (non-square, empty or non-finite input).
pub fn symmetric_eigenvalues(a: &DMatrix<f64>) -> Option<Vec<f64>> {
    if a.nrows() != a.ncols() || a.nrows() == 0 || a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let sym = crate::dense::symmetrize(a);
    to_faer(&sym).self_adjoint_eigenvalues(Side::Lower).ok()
}

/// Inverse of an upper triangular matrix with a nonzero diagonal (used for Q1^-1).
pub(crate) fn upper_triangular_inverse(u: &DMatrix<f64>) -> DMatrix<f64> {
    let fu = to_faer(u);
    let mut x = faer::Mat::<f64>::identity(u.nrows(), u.ncols());
    fu.solve_upper_triangular_in_place(x.as_mut());
    from_faer(x.as_ref())
}

/// Inverse and log |det A| by LU with partial pivoting; None when A is singular to working
/// precision (a zero pivot) or the result is not finite.
pub(crate) fn lu_inverse_logdet(a: &DMatrix<f64>) -> Option<(DMatrix<f64>, f64)> {
    if a.nrows() != a.ncols() || a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let lu = to_faer(a).partial_piv_lu();
    let u = lu.U();
    let mut logdet = 0.0;
    for i in 0..u.nrows() {
        let p = u[(i, i)].abs();
        if p == 0.0 || !p.is_finite() {
            return None;
        }
        logdet += p.ln();
    }
    let inv = from_faer(lu.inverse().as_ref());
    if inv.iter().all(|x| x.is_finite()) {
        Some((inv, logdet))
    } else {
        None
    }
}

/// Solve A X = B by LU with partial pivoting; None when a pivot is zero or the result is
/// not finite.
pub(crate) fn lu_solve(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    use faer::linalg::solvers::Solve;
    if a.nrows() != a.ncols() || a.nrows() != b.nrows() || a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let lu = to_faer(a).partial_piv_lu();
    let u = lu.U();
    if (0..u.nrows()).any(|i| u[(i, i)] == 0.0) {
        return None;
    }
    let x = from_faer(lu.solve(to_faer(b).as_ref()).as_ref());
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Least-squares solution of A X = B (A tall, full column rank) by QR with column
/// pivoting; None when the result is not finite.
pub(crate) fn lstsq(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    use faer::linalg::solvers::SolveLstsq;
    if a.nrows() < a.ncols() || a.nrows() != b.nrows() || a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let qr = to_faer(a).col_piv_qr();
    let x = from_faer(qr.solve_lstsq(to_faer(b).as_ref()).as_ref());
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Largest real part of the eigenvalues of a general square matrix (the spectral
/// abscissa; negative iff A is Hurwitz), by faer's nonsymmetric eigenvalue solver (real
/// Schur form). Used to check that A - Q11^-1 K = -T11^-1 T12, the sliding-surface
/// dynamics of eq (12), is stable. None when it cannot be computed.
pub fn spectral_abscissa(a: &DMatrix<f64>) -> Option<f64> {
    if a.nrows() != a.ncols() || a.nrows() == 0 || a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let ev = to_faer(a).eigenvalues().ok()?;
    ev.iter().map(|z| z.re).reduce(f64::max)
}

/// Singular values of A in nonincreasing order; None when they cannot be computed.
pub(crate) fn singular_values(a: &DMatrix<f64>) -> Option<Vec<f64>> {
    if a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    to_faer(a).singular_values().ok()
}
