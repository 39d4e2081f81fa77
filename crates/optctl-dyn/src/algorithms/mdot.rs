//! Time derivative of the joint-space inertia matrix.

use super::kinematics::world_velocities;
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;
use nalgebra::DMatrix;

/// `Mdot(q, qd) = sum_k dM/dq_k qd_k`, the time derivative of the CRBA expression
/// `M_ji = J_j' Ic_i J_i` (root frame): with `dJ_i = v_i x J_i` and the subtree inertia rate
/// `dIc_i = sum_k (v_k x* Y_k - Y_k v_k x)` ([`crate::spatial::Inertia::variation`]),
/// `Mdot_ji = dJ_j' (Ic_i J_i) + J_j' (dIc_i J_i + Ic_i dJ_i)`.
/// Results: `Mdot` in `data.mdot` and, as a by-product, `M(q)` in `data.m`. Overwrites the
/// root-frame fields `ov`, `oj`, `odj`, `oycrb`, `oydot` and the kinematics.
pub fn mass_matrix_derivative<'a, T: Scalar>(
    model: &Model<T>,
    data: &'a mut Data<T>,
    q: &[T],
    qd: &[T],
) -> &'a DMatrix<T> {
    dispatch_coupled!(model, pass::<T>(model, data, q, qd));
    &data.mdot
}

#[inline(always)]
fn pass<T: Scalar, const C: bool>(model: &Model<T>, data: &mut Data<T>, q: &[T], qd: &[T]) {
    let n = model.nbodies();
    world_velocities::<_, C>(model, data, q, qd);
    let plan = &model.coupling.tree_plan;
    model.begin_planned::<C>(plan, &mut data.m);
    model.begin_planned::<C>(plan, &mut data.mdot);
    for i in (0..n).rev() {
        let yc = data.oycrb[i];
        let yd = data.oydot[i];
        let (ji, dji) = (data.oj[i], data.odj[i]);
        let f = yc.mul_motion(&ji);
        let df = yd.apply(&ji) + yc.mul_motion(&dji);
        // Bit d: whether the d-th put of this body stores (else it adds), as planned.
        let mut first = model.first_writes::<C>(plan, i);
        let store = first & 1 != 0;
        model.write_entry::<C>(&mut data.m, i, i, ji.dot(&f), store);
        model.write_entry::<C>(&mut data.mdot, i, i, dji.dot(&f) + ji.dot(&df), store);
        let mut k = model.parents[i];
        while let Some(j) = k {
            let mji = data.oj[j].dot(&f);
            let dji = data.odj[j].dot(&f) + data.oj[j].dot(&df);
            first >>= 1;
            let out = (&mut data.m, &mut data.mdot);
            model.write_symmetric2::<C>(out, j, i, (mji, dji), first & 1 != 0);
            k = model.parents[j];
        }
        if let Some(p) = model.parents[i] {
            data.oycrb[p] += yc;
            data.oydot[p] += yd;
        }
    }
}
