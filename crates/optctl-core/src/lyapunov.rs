//! Continuous Lyapunov equation F'X + XF = C, solved through its Kronecker form
//! (I (x) F' + F' (x) I) vec X = vec C with an LU factorization (faer).
//!
//! This is the inner solve of each Newton-Kleinman step of [`crate::care`]. The linear
//! system has n^2 unknowns, so the cost is O(n^6): negligible for the joint counts of
//! manipulators (n <= 12 takes well under a millisecond per solve) and still well under a
//! second at n = 30. Synthesis is offline, so this simplicity is preferred over a
//! Bartels-Stewart solve.

use nalgebra::DMatrix;

use crate::factor::lu_solve;

/// Solve F'X + XF = C for X (the Lyapunov step of the Newton-Kleinman iteration for the
/// Riccati equation behind eq 22). The solution is unique iff no two eigenvalues of F sum
/// to zero, which holds for Hurwitz F. Returns None when F is not square, the shapes
/// differ, or the Kronecker system is singular to working precision. For symmetric C the
/// returned X is symmetrized.
pub fn solve_lyapunov(f: &DMatrix<f64>, c: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = f.nrows();
    if f.ncols() != n || c.nrows() != n || c.ncols() != n {
        return None;
    }
    if n == 0 {
        return Some(DMatrix::zeros(0, 0));
    }
    let nn = n * n;
    // Column-major vec: X_{ij} sits at i + n j.
    let mut l = DMatrix::<f64>::zeros(nn, nn);
    for j in 0..n {
        for i in 0..n {
            let row = i + n * j;
            for k in 0..n {
                // (F'X)_{ij} = sum_k F_{ki} X_{kj}
                l[(row, k + n * j)] += f[(k, i)];
                // (XF)_{ij} = sum_k X_{ik} F_{kj}
                l[(row, i + n * k)] += f[(k, j)];
            }
        }
    }
    let rhs = DMatrix::from_column_slice(nn, 1, c.as_slice());
    let v = lu_solve(&l, &rhs)?;
    let x = DMatrix::from_column_slice(n, n, v.as_slice());
    if c == &c.transpose() {
        Some((&x + x.transpose()) * 0.5)
    } else {
        Some(x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_small_nonsymmetric_case() {
        let f = DMatrix::from_row_slice(3, 3, &[-2.0, 1.0, 0.3, 0.0, -1.0, 0.5, 0.2, -0.4, -3.0]);
        let c = DMatrix::from_row_slice(3, 3, &[1.0, 0.2, 0.0, 0.2, 2.0, -0.1, 0.0, -0.1, 3.0]);
        let x = solve_lyapunov(&f, &c).expect("stable F");
        let r = f.transpose() * &x + &x * &f - &c;
        assert!(r.norm() < 1e-13, "residual {}", r.norm());
        // -C negative definite and F Hurwitz give X negative definite.
        assert!(x.clone().symmetric_eigen().eigenvalues.max() < 0.0);
    }

    #[test]
    fn rejects_mismatched_shapes() {
        assert!(solve_lyapunov(&DMatrix::zeros(2, 3), &DMatrix::zeros(2, 2)).is_none());
        assert!(solve_lyapunov(&DMatrix::zeros(2, 2), &DMatrix::zeros(3, 3)).is_none());
    }

    #[test]
    fn singular_operator_is_reported() {
        // Eigenvalues 1 and -1 sum to zero: the operator is singular.
        let f = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        assert!(solve_lyapunov(&f, &DMatrix::identity(2, 2)).is_none());
    }
}
