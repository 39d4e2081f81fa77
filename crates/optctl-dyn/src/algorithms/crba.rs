//! Joint-space inertia matrix by the composite-rigid-body algorithm.

use super::kinematics::forward_kinematics;
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;
use nalgebra::DMatrix;

/// Composite-rigid-body algorithm (Featherstone, RBDA Table 6.2, in the root frame):
/// `M(q)` of eq (1), `M_ji = M_ij = J_j' (Ic_i J_i)` for `j` an ancestor of `i` (or `i`),
/// where `J_i = 0Xi S_i` is joint `i`'s motion subspace and `Ic_i` the composite inertia
/// of the subtree of `i`, both in the root frame. Result (full, symmetric) in `data.m`.
pub fn crba<'a, T: Scalar>(model: &Model<T>, data: &'a mut Data<T>, q: &[T]) -> &'a DMatrix<T> {
    let n = model.dof();
    forward_kinematics(model, data, q);
    for i in 0..n {
        let x = data.o_x[i];
        data.ycrb[i] = x.act_inertia(&model.inertias[i]);
        data.j[i] = model.joints[i].subspace_in(&x);
    }
    for i in (0..n).rev() {
        let yc = data.ycrb[i];
        let f = yc.mul_motion(&data.j[i]);
        data.m[(i, i)] = data.j[i].dot(&f);
        let mut k = model.parents[i];
        while let Some(j) = k {
            let mji = data.j[j].dot(&f);
            data.m[(j, i)] = mji;
            data.m[(i, j)] = mji;
            k = model.parents[j];
        }
        if let Some(p) = model.parents[i] {
            data.ycrb[p] += yc;
        }
    }
    &data.m
}
