//! Forward dynamics.

use super::check_len;
use super::crba::crba;
use super::rnea::rnea_impl;
use crate::data::Data;
use crate::model::Model;
use nalgebra::DMatrix;

/// `M(q)` is numerically not positive definite (a pivot of its Cholesky factorization is
/// not positive at joint `joint`).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("M(q) is not positive definite (pivot {pivot:e} at joint index {joint})")]
pub struct NotPositiveDefinite {
    /// Joint index of the failing pivot.
    pub joint: usize,
    /// The pivot value.
    pub pivot: f64,
}

/// Forward dynamics `qdd = M(q)^-1 (tau - C(q, qd) qd - G(q))`: `M` by the CRBA, the bias
/// by the RNEA with `qdd = 0`, then the tree-sparse Cholesky factorization `M = L' L`
/// computed in place in `data.chol`, and two triangular solves.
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
/// of forward dynamics and of law (36)): the tree-sparse Cholesky factorization `M = L' L`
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
/// of a kinematic tree with the given `parents`, by the tree-sparse Cholesky factorization
/// `H = L' L` (Featherstone, RBDA sec. 6.5: `L_ij` nonzero only for `j` an ancestor of `i`,
/// no fill-in) computed in place in `h` (`L` in the lower triangle), then `L' y = b`
/// (leaves first) and `L x = y` (root first).
#[inline]
pub(crate) fn tree_cholesky_solve(
    parents: &[Option<usize>],
    h: &mut DMatrix<f64>,
    x: &mut [f64],
) -> Result<(), NotPositiveDefinite> {
    let n = x.len();
    // Factorization, leaves first: H = L' L with L stored in the lower triangle.
    for k in (0..n).rev() {
        let d = h[(k, k)];
        if d.is_nan() || d <= 0.0 || d.is_infinite() {
            return Err(NotPositiveDefinite { joint: k, pivot: d });
        }
        let d = d.sqrt();
        h[(k, k)] = d;
        let mut a = parents[k];
        while let Some(i) = a {
            h[(k, i)] /= d;
            a = parents[i];
        }
        let mut a = parents[k];
        while let Some(i) = a {
            let lki = h[(k, i)];
            let mut b = Some(i);
            while let Some(j) = b {
                let lkj = h[(k, j)];
                h[(i, j)] -= lki * lkj;
                b = parents[j];
            }
            a = parents[i];
        }
    }
    // Solve L' y = b (leaves first), then L x = y (root first).
    for i in (0..n).rev() {
        x[i] /= h[(i, i)];
        let xi = x[i];
        let mut a = parents[i];
        while let Some(j) = a {
            x[j] -= h[(i, j)] * xi;
            a = parents[j];
        }
    }
    for i in 0..n {
        let mut s = x[i];
        let mut a = parents[i];
        while let Some(j) = a {
            s -= h[(i, j)] * x[j];
            a = parents[j];
        }
        x[i] = s / h[(i, i)];
    }
    Ok(())
}
