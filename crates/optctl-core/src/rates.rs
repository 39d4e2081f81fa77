//! The two rates of the closed loop under the exact law with S = 0 (see
//! `docs/math.md`, section 8): on `z1 = 0`, `q~' = -T11^-1 T12 q~` with
//! `T11^-1 T12 = Q11^-1 K`; and `M z1' = -(R^-1 + 1/2 Mdot) z1`, so at rest the rates of z1
//! are `eig(M^-1 R^-1)`.
//!
//! Both are generalized symmetric eigenproblems `A v = lambda B v` (A = K, B = Q11; A =
//! R^-1, B = M), solved as `L^-1 A L^-T w = lambda w` with `B = L L'`, `v = L^-T w`. Each
//! rate is attributed to a joint: eigenvalues in ascending order, each to the not yet
//! used joint with the largest |v_i| (a one-to-one assignment, exact for diagonal
//! problems).

use nalgebra::{DMatrix, SymmetricEigen};

/// Rates \[1/s\] attributed to joints: `rates[i]` belongs to joint `i`.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopRates {
    /// Rate of q~ on z1 = 0, per joint (eig of Q11^-1 K).
    pub slow: Vec<f64>,
    /// Rate of z1 at rest at the pose, per joint (eig of M^-1 R^-1).
    pub fast: Vec<f64>,
}

/// Eigenvalues of `B^-1 A` (A symmetric, B symmetric positive definite), attributed to
/// joints as described in the module text. None when B is not positive definite.
pub fn generalized_by_joint(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Option<Vec<f64>> {
    let n = a.nrows();
    let l = b.clone().cholesky()?.l();
    let li = l.solve_lower_triangular(&DMatrix::identity(n, n))?;
    let s = &li * a * li.transpose();
    let eig = SymmetricEigen::new((&s + s.transpose()) * 0.5);
    let v = li.transpose() * &eig.eigenvectors;
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let mut out = vec![f64::NAN; n];
    let mut used = vec![false; n];
    for k in order {
        let col = v.column(k);
        let scale = col.amax().max(f64::MIN_POSITIVE);
        let joint = (0..n)
            .filter(|&i| !used[i])
            .max_by(|&i, &j| (col[i].abs() / scale).total_cmp(&(col[j].abs() / scale)))?;
        used[joint] = true;
        out[joint] = eig.eigenvalues[k];
    }
    Some(out)
}

/// The loop's rates for weights `q` (2n x 2n), Riccati solution `k` and `r` at the pose
/// with inertia `m`. None when Q11, M or R is not positive definite.
pub fn loop_rates(
    q: &DMatrix<f64>,
    k: &DMatrix<f64>,
    r: &DMatrix<f64>,
    m: &DMatrix<f64>,
) -> Option<LoopRates> {
    let n = m.nrows();
    let q11 = q.view((0, 0), (n, n)).into_owned();
    let r_inv = r.clone().cholesky()?.inverse();
    Some(LoopRates {
        slow: generalized_by_joint(k, &q11)?,
        fast: generalized_by_joint(&r_inv, m)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diagonal_problems_map_to_their_joints() {
        let a = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&[3.0, 1.0, 2.0]));
        let b = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&[1.0, 2.0, 8.0]));
        let r = generalized_by_joint(&a, &b).unwrap();
        for (x, want) in r.iter().zip([3.0, 0.5, 0.25]) {
            assert!((x - want).abs() < 1e-15, "{r:?}");
        }
    }

    #[test]
    fn eigenvalues_of_b_inverse_a() {
        let b = DMatrix::from_row_slice(2, 2, &[2.0, 0.5, 0.5, 1.0]);
        let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.2, 0.2, 3.0]);
        let mut r = generalized_by_joint(&a, &b).unwrap();
        let mut e: Vec<f64> = (b.clone().try_inverse().unwrap() * &a)
            .complex_eigenvalues()
            .iter()
            .map(|z| z.re)
            .collect();
        r.sort_by(f64::total_cmp);
        e.sort_by(f64::total_cmp);
        assert!(
            (r[0] - e[0]).abs() < 1e-12 && (r[1] - e[1]).abs() < 1e-12,
            "{r:?} {e:?}"
        );
    }
}
