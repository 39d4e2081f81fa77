//! Joint-space inertia matrix by the composite-rigid-body algorithm.

use super::kinematics::{joint_sin_cos, joint_transform};
use crate::data::Data;
use crate::mimic::PutRow;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::Force;
use nalgebra::DMatrix;

/// Composite-rigid-body algorithm (Featherstone, RBDA Table 6.2, body frames): `M(q)` of
/// eq (1). Composite inertias `Ic_i = I_i + sum_c pXc Ic_c` (leaves first); then
/// `F = Ic_i S_i`, `M_ii = S_i' F`, and up the path to the root `F <- pXj F`,
/// `M_ij = M_ji = S_j' F` for each ancestor `j`. Result (full, symmetric) in `data.m`.
pub fn crba<'a, T: Scalar>(model: &Model<T>, data: &'a mut Data<T>, q: &[T]) -> &'a DMatrix<T> {
    dispatch_coupled!(model, crba_pass::<T>(model, data, q));
    &data.m
}

#[inline(always)]
fn crba_pass<T: Scalar, const C: bool>(model: &Model<T>, data: &mut Data<T>, q: &[T]) {
    let n = model.nbodies();
    joint_sin_cos::<_, C>(model, data, q);
    model.begin_run_matrix::<C>(&mut data.m);
    for i in 0..n {
        data.li_x[i] = joint_transform::<_, C>(model, data, q, i);
        data.ycrb[i] = model.inertias[i];
    }
    // The contribution of body i + 1 to its parent i when that is the chain step: the
    // last one added to the parent (children are visited from the highest index, and no
    // index lies between i and i + 1), carried in a local instead of a store and a load.
    let mut carried: Option<crate::spatial::Inertia<T>> = None;
    // The forces of the bodies of a run, carried to its exit body and summed.
    let mut run_sum = Force::zero();
    // Their diagonal terms `mult_i^2 S_i' Ic_i S_i`, summed and written at the run's first
    // body (an entry added to right after it was written costs more than the sum).
    let mut run_diagonal = T::zero();
    for i in (0..n).rev() {
        let mut yc = data.ycrb[i];
        if let Some(c) = carried.take() {
            yc += c;
            data.ycrb[i] = yc;
        }
        if let Some(p) = model.parents[i] {
            let yp = data.li_x[i].act_inertia(&yc);
            if p + 1 == i {
                carried = Some(yp);
            } else {
                data.ycrb[p] += yp;
            }
        }
        let f = model.joints[i].inertia_times_subspace(&yc);
        let mii = model.joints[i].project(&f);
        if C && !model.coupling.solo[i] {
            // Body i's coordinate, column offset and multiplier, looked up once per column.
            let row = model.put_row::<C>(data.m.nrows(), i);
            if let Some(e) = model.coupling.run_exit[i] {
                run_diagonal += row.weight(mii);
                if model.coupling.run_starts_at(i) {
                    model.write_run(data.m.as_mut_slice(), row.diagonal(), run_diagonal);
                    run_diagonal = T::zero();
                }
                run_sum = run_member(model, data, &row, (i, e), f, run_sum);
                continue;
            }
            model.put_diagonal::<C>(&mut data.m, i, mii);
            to_root::<T, C>(model, data, &row, i, f);
        } else {
            // Without coupling, or a body whose entries are as without (`Coupling::solo`).
            model.put_diagonal::<false>(&mut data.m, i, mii);
            let row = model.put_row::<false>(data.m.nrows(), i);
            to_root::<T, false>(model, data, &row, i, f);
        }
    }
}

/// The entries `M_ij = M_ji = S_j' F` of body `i`'s column for every ancestor `j`, with
/// `F = Ic_i S_i` carried up the path (`F <- pXj F`).
#[inline(always)]
fn to_root<T: Scalar, const C: bool>(
    model: &Model<T>,
    data: &mut Data<T>,
    row: &PutRow<T>,
    i: usize,
    mut f: Force<T>,
) {
    let mut j = i;
    while let Some(p) = model.parents[j] {
        f = data.li_x[j].act_force(&f);
        j = p;
        let mij = model.joints[j].project(&f);
        model.put_symmetric_from::<C>(&mut data.m, row, j, mij);
    }
}

/// Body `i` of a run on one coordinate whose paths to the root all leave the run at body
/// `e` (`Coupling::run_exit`), with its force `f = Ic_i S_i`: the entries up to `e` body by
/// body, then `mult_i eXi f` added to the run's `sum`, which the run's first body (visited
/// last) carries from `e` to the root as one force. Returns the sum still to carry.
#[inline(always)]
fn run_member<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    row: &PutRow<T>,
    (i, e): (usize, usize),
    mut f: Force<T>,
    sum: Force<T>,
) -> Force<T> {
    let mut j = i;
    while let Some(p) = model.parents[j].filter(|&p| p != e) {
        f = data.li_x[j].act_force(&f);
        j = p;
        model.put_symmetric_from::<true>(&mut data.m, row, j, model.joints[j].project(&f));
    }
    let sum = sum
        + data.li_x[j]
            .act_force(&f)
            .scale(model.joint_coordinate(i).1);
    if !model.coupling.run_starts_at(i) {
        return sum;
    }
    let (row, mut f, mut j) = (row.unit(), sum, e);
    loop {
        model.put_symmetric_from::<true>(&mut data.m, &row, j, model.joints[j].project(&f));
        let Some(p) = model.parents[j] else { break };
        f = data.li_x[j].act_force(&f);
        j = p;
    }
    Force::zero()
}
