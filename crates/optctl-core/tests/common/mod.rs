//! Independent reference computations for the tests (nalgebra only, no optctl-core code).
#![allow(dead_code)]

use nalgebra::DMatrix;

/// f(A) for symmetric A through its eigendecomposition.
pub fn sym_fn(a: &DMatrix<f64>, f: impl Fn(f64) -> f64) -> DMatrix<f64> {
    let e = a.clone().symmetric_eigen();
    let d = DMatrix::from_diagonal(&e.eigenvalues.map(f));
    &e.eigenvectors * d * e.eigenvectors.transpose()
}

/// Matrix geometric mean A # B = A^1/2 (A^-1/2 B A^-1/2)^1/2 A^1/2.
pub fn geometric_mean(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let ah = sym_fn(a, f64::sqrt);
    let aih = sym_fn(a, |x| 1.0 / x.sqrt());
    let inner = &aih * b * &aih;
    let inner = (&inner + inner.transpose()) * 0.5;
    &ah * sym_fn(&inner, f64::sqrt) * &ah
}

pub fn min_sym_eig(a: &DMatrix<f64>) -> f64 {
    a.clone().symmetric_eigen().eigenvalues.min()
}

/// Whether every eigenvalue of A has a negative real part, checked two independent ways
/// without optctl-core: the real Schur form (nalgebra, with an iteration cap, since the
/// uncapped `complex_eigenvalues` can loop forever on rare inputs) and, when that does not
/// converge, the Lyapunov criterion (A'P + PA = -I has a solution P > 0).
pub fn is_hurwitz(a: &DMatrix<f64>) -> bool {
    let n = a.nrows();
    if let Some(schur) =
        nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, 10_000 * n.max(1))
    {
        return schur.complex_eigenvalues().iter().all(|z| z.re < 0.0);
    }
    let nn = n * n;
    let mut l = DMatrix::<f64>::zeros(nn, nn);
    for j in 0..n {
        for i in 0..n {
            for k in 0..n {
                l[(i + n * j, k + n * j)] += a[(k, i)];
                l[(i + n * j, i + n * k)] += a[(k, j)];
            }
        }
    }
    let rhs = -DMatrix::<f64>::identity(n, n);
    let Some(v) = l
        .lu()
        .solve(&nalgebra::DVector::from_column_slice(rhs.as_slice()))
    else {
        return false;
    };
    let p = DMatrix::from_column_slice(n, n, v.as_slice());
    ((&p + p.transpose()) * 0.5).cholesky().is_some()
}

/// X X' + floor I from the entries of X (row-major, n*n of them).
pub fn spd_from(entries: &[f64], n: usize, floor: f64) -> DMatrix<f64> {
    let x = DMatrix::from_row_slice(n, n, &entries[..n * n]);
    &x * x.transpose() + DMatrix::identity(n, n) * floor
}

/// A 2n x 2n SPD weight with strong coupling: Q = X X' + floor I with the off-diagonal
/// blocks of X scaled by `coupling`.
pub fn coupled_q(entries: &[f64], n: usize, coupling: f64, floor: f64) -> DMatrix<f64> {
    let mut x = DMatrix::from_row_slice(2 * n, 2 * n, &entries[..4 * n * n]);
    for i in 0..2 * n {
        for j in 0..2 * n {
            if (i < n) != (j < n) {
                x[(i, j)] *= coupling;
            }
        }
    }
    &x * x.transpose() + DMatrix::identity(2 * n, 2 * n) * floor
}

pub fn block(q: &DMatrix<f64>, n: usize, i: usize, j: usize) -> DMatrix<f64> {
    q.view((i * n, j * n), (n, n)).into_owned()
}

/// Closed loop with constant inertia M (so Mdot = 0): the state is (z1, q~) with
/// M z1' = u and qd~ = T11^-1 (z1 - T12 q~). Returns dV/dt = z1'u + q~'K qd~ for
/// V = 1/2 z1'M z1 + 1/2 q~'K q~ (eq 28), from x~ = (qd~, q~) and u.
pub fn v_dot(
    t11: &DMatrix<f64>,
    t12: &DMatrix<f64>,
    k: &DMatrix<f64>,
    x: &[f64],
    u: &[f64],
) -> f64 {
    let n = t11.nrows();
    let qd = nalgebra::DVector::from_column_slice(&x[..n]);
    let q = nalgebra::DVector::from_column_slice(&x[n..]);
    let u = nalgebra::DVector::from_column_slice(u);
    let z1 = t11 * &qd + t12 * &q;
    z1.dot(&u) + q.dot(&(k * &qd))
}
