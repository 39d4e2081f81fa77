//! Forward dynamics.

use super::check_len;
use super::crba::crba;
use super::rnea::rnea_impl;
use crate::data::Data;
use crate::model::Model;
use nalgebra::DMatrix;

/// `M(q)` is numerically not positive definite (a pivot `D_k` of its factorization
/// `M = L' D L` is not positive at joint `joint`).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("M(q) is not positive definite (pivot {pivot:e} at joint index {joint})")]
pub struct NotPositiveDefinite {
    /// Joint index of the failing pivot.
    pub joint: usize,
    /// The pivot value.
    pub pivot: f64,
}

/// Forward dynamics `qdd = M(q)^-1 (tau - C(q, qd) qd - G(q))`: `M` by the CRBA, the bias
/// by the RNEA with `qdd = 0`, then the tree-sparse square-root-free Cholesky
/// factorization `M = L' D L` computed in place in `data.chol`, and two triangular solves.
/// Result in `data.qdd`.
pub fn forward_dynamics<'a>(
    model: &Model<f64>,
    data: &'a mut Data<f64>,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'a [f64], NotPositiveDefinite> {
    let n = model.dof();
    check_len("tau", tau, n);
    rnea_impl(model, data, q, qd, None);
    for i in 0..n {
        data.qdd[i] = tau[i] - data.tau[i];
    }
    crba(model, data, q);
    solve_mass_matrix(model, data)
}

/// Solves `M x = b` in place for the `M` in `data.m` and `b` in `data.qdd` (the `M^-1 b`
/// of forward dynamics and of law (36)): the tree-sparse factorization `M = L' D L`
/// (Featherstone, RBDA sec. 6.5: `L_ij` nonzero only for `j` an ancestor of `i`, no
/// fill-in) computed in place in `data.chol`, and two triangular solves. Result in
/// `data.qdd`.
pub fn solve_mass_matrix<'a>(
    model: &Model<f64>,
    data: &'a mut Data<f64>,
) -> Result<&'a [f64], NotPositiveDefinite> {
    data.chol.copy_from(&data.m);
    tree_cholesky_solve(model.coordinate_parents(), &mut data.chol, &mut data.qdd)?;
    Ok(&data.qdd)
}

/// Solves `H x = b` in place (`x` holds `b` on entry) for a joint-space inertia matrix `H`
/// of a kinematic tree with the given `parents`, by the tree-sparse square-root-free
/// Cholesky factorization `H = L' D L` (Featherstone, RBDA sec. 6.5 and Table 6.3, LTDL:
/// `L` unit lower triangular, `L_ij` nonzero only for `j` an ancestor of `i`, no fill-in)
/// computed in place in `h`, then `L' y = b` (leaves first), `y = D^-1 y` and `L x = y`
/// (root first). Each pivot costs one division (its reciprocal is kept) and no square
/// root. `H` must be symmetric (both triangles filled); `L` is stored transposed in the
/// upper triangle (`L_kj` in column `k`, so the ancestors of a joint of a serial chain are
/// one contiguous slice) with `1 / D_k` on the diagonal, the strict lower triangle keeps
/// `H`. A serial chain
/// (`parents[i] = i - 1`) runs dense loops over those slices, for up to 8 joints with the
/// size as a constant (loops the compiler unrolls); the operations and their order are
/// those of the tree walk either way.
#[inline]
pub(crate) fn tree_cholesky_solve(
    parents: &[Option<usize>],
    h: &mut DMatrix<f64>,
    x: &mut [f64],
) -> Result<(), NotPositiveDefinite> {
    let chain = parents
        .iter()
        .enumerate()
        .all(|(i, &p)| p == i.checked_sub(1));
    if !chain {
        return cholesky_solve::<false>(x.len(), parents, h, x);
    }
    macro_rules! sized {
        ($($k:literal)*) => {
            match x.len() {
                $($k => cholesky_solve::<true>($k, parents, h, x),)*
                n => cholesky_solve::<true>(n, parents, h, x),
            }
        };
    }
    sized!(1 2 3 4 5 6 7 8)
}

/// [`tree_cholesky_solve`] with the dense loops of a serial chain (`CHAIN`) or the walk
/// along `parents`, for `n = x.len()` joints.
#[inline(always)]
fn cholesky_solve<const CHAIN: bool>(
    n: usize,
    parents: &[Option<usize>],
    h: &mut DMatrix<f64>,
    x: &mut [f64],
) -> Result<(), NotPositiveDefinite> {
    let chain = CHAIN;
    assert!(
        x.len() == n && h.len() == n * n && parents.len() == n,
        "tree_cholesky_solve: size"
    );
    let (s, x) = (&mut h.as_mut_slice()[..n * n], &mut x[..n]);
    // Factorization, leaves first (RBDA Table 6.3, LTDL): H = L' D L with L unit lower
    // triangular; L_kj (j an ancestor of k) at s[k n + j], 1 / D_k at s[k n + k].
    for k in (0..n).rev() {
        let (head, col_k) = s.split_at_mut(k * n);
        let d = col_k[k];
        if d.is_nan() || d <= 0.0 || d.is_infinite() {
            return Err(NotPositiveDefinite { joint: k, pivot: d });
        }
        let r = 1.0 / d;
        col_k[k] = r;
        // H_ij -= H_ki H_kj / H_kk for i, j ancestors of k (j an ancestor of i or i),
        // each H_kj read before it is replaced by L_kj = H_kj / H_kk.
        if chain {
            let lk = &mut col_k[..k];
            for i in (0..k).rev() {
                let a = lk[i] * r;
                let col_i = &mut head[i * n..i * n + i + 1];
                for (hij, hkj) in col_i.iter_mut().zip(&lk[..=i]) {
                    *hij -= a * hkj;
                }
                lk[i] = a;
            }
        } else {
            let mut a = parents[k];
            while let Some(i) = a {
                let lki = col_k[i] * r;
                let mut b = Some(i);
                while let Some(j) = b {
                    head[i * n + j] -= lki * col_k[j];
                    b = parents[j];
                }
                col_k[i] = lki;
                a = parents[i];
            }
        }
    }
    // Solve L' y = b (leaves first), scale by D^-1, then L x = y (root first).
    for i in (0..n).rev() {
        let col_i = &s[i * n..i * n + i + 1];
        let (xa, xi) = x.split_at_mut(i);
        let xi = xi[0];
        if chain {
            for (xj, lij) in xa.iter_mut().zip(col_i) {
                *xj -= lij * xi;
            }
        } else {
            let mut a = parents[i];
            while let Some(j) = a {
                xa[j] -= col_i[j] * xi;
                a = parents[j];
            }
        }
    }
    for i in 0..n {
        x[i] *= s[i * n + i];
    }
    for i in 0..n {
        let col_i = &s[i * n..i * n + i + 1];
        let (xa, xi) = x.split_at_mut(i);
        let mut sum = xi[0];
        if chain {
            for (lij, xj) in col_i[..i].iter().zip(xa.iter()).rev() {
                sum -= lij * xj;
            }
        } else {
            let mut a = parents[i];
            while let Some(j) = a {
                sum -= col_i[j] * xa[j];
                a = parents[j];
            }
        }
        xi[0] = sum;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    /// A random `H = L' L` with the sparsity of the tree (`L_ij` nonzero only for `j` an
    /// ancestor of `i` or `i` itself), and a right-hand side.
    fn tree_system(parents: &[Option<usize>], seed: u64) -> (DMatrix<f64>, Vec<f64>) {
        let n = parents.len();
        let mut state = seed;
        let mut rnd = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut l = DMatrix::zeros(n, n);
        for i in 0..n {
            l[(i, i)] = 1.0 + rnd().abs();
            let mut a = parents[i];
            while let Some(j) = a {
                l[(i, j)] = rnd();
                a = parents[j];
            }
        }
        let b = (0..n).map(|_| rnd() * 3.0).collect();
        (l.transpose() * l, b)
    }

    /// The tree-sparse solve equals nalgebra's dense Cholesky solve, on a serial chain
    /// and on branched trees; on a chain the dense loops give the walk's bits.
    #[test]
    fn solves_like_the_dense_cholesky() {
        let chain = |n: usize| -> Vec<Option<usize>> { (0..n).map(|i| i.checked_sub(1)).collect() };
        let branched = vec![None, Some(0), Some(1), Some(0), Some(3), Some(3), Some(1)];
        let forest = vec![None, Some(0), None, Some(2), Some(2)];
        // Chains of constant size (7) and of run-time size (9).
        let cases = [chain(7), chain(9), branched, forest];
        for (case, parents) in cases.iter().enumerate() {
            for seed in 1..6u64 {
                let (h, b) = tree_system(parents, seed * 7919 + case as u64);
                let want = h
                    .clone()
                    .cholesky()
                    .unwrap()
                    .solve(&DVector::from_column_slice(&b));
                let mut f = h.clone();
                let mut x = b.clone();
                tree_cholesky_solve(parents, &mut f, &mut x).unwrap();
                let scale = want.amax().max(1.0);
                for i in 0..b.len() {
                    assert!(
                        (x[i] - want[i]).abs() <= 1e-12 * scale,
                        "case {case} row {i}"
                    );
                }
                if case < 2 {
                    let (mut f2, mut x2) = (h.clone(), b.clone());
                    cholesky_solve::<false>(b.len(), parents, &mut f2, &mut x2).unwrap();
                    for i in 0..b.len() {
                        assert_eq!(x[i].to_bits(), x2[i].to_bits(), "chain row {i}");
                    }
                }
            }
        }
        // A pivot that is not positive names its joint.
        let mut h = DMatrix::<f64>::identity(3, 3);
        h[(1, 1)] = -1.0;
        let err = tree_cholesky_solve(&chain(3), &mut h, &mut [1.0, 1.0, 1.0]).unwrap_err();
        assert_eq!(err.joint, 1);
    }
}
