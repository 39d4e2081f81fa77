//! The Christoffel-consistent Coriolis matrix.

use super::kinematics::world_velocities;
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{CoriolisFactor, cross, mat_vec};
use nalgebra::DMatrix;

/// Coriolis matrix `C(q, qd)` of eq (1) by the spatial algorithm of Pinocchio's
/// `computeCoriolisMatrix` (root frame). With `J_i = 0Xi S_i`, `dJ_i = v_i x J_i`, and for
/// each subtree the composite inertia `Ic_i` and `Bc_i = sum B(Y_k, v_k)` (the factors
/// [`CoriolisFactor`], derived from the inertia rates `Ydot_k`):
/// `C_ij = J_i' (Ic_j dJ_j + Bc_j J_j)` for `j` in the subtree of `i`, and
/// `C_ij = (Ic_i J_i)' dJ_j + J_i' Bc_i J_j` for `j` an ancestor of `i`.
/// It is Christoffel-consistent: `C_ij = sum_k Gamma_ijk qd_k` (first-kind symbols of
/// `M`), hence `Mdot = C + C'` and `Mdot - 2C` is skew-symmetric. Result in `data.c`.
/// Overwrites the root-frame fields `ov`, `oj`, `odj`, `oycrb`, `oydot`, `obc`, `ocf` and
/// the kinematics.
pub fn coriolis_matrix<'a, T: Scalar>(
    model: &Model<T>,
    data: &'a mut Data<T>,
    q: &[T],
    qd: &[T],
) -> &'a DMatrix<T> {
    dispatch_coupled!(model, pass::<T>(model, data, q, qd));
    &data.c
}

#[inline(always)]
fn pass<T: Scalar, const C: bool>(model: &Model<T>, data: &mut Data<T>, q: &[T], qd: &[T]) {
    let n = model.nbodies();
    world_velocities::<_, C>(model, data, q, qd);
    model.begin_matrix::<C>(&mut data.c);
    // Body factors B = 1/2 (Ydot - [l]x) from the rates and the angular momenta l.
    for i in 0..n {
        let (y, v) = (&data.oycrb[i], &data.ov[i]);
        let l = mat_vec(&y.i, &v.ang) + cross(&y.h, &v.lin);
        data.obc[i] = data.oydot[i].coriolis_factor(&l);
    }
    if C {
        coupled_backward(model, data);
        return;
    }
    // Backward.
    for i in (0..n).rev() {
        let yc = data.oycrb[i];
        let bc: CoriolisFactor<T> = data.obc[i];
        let ji = data.oj[i];
        data.ocf[i] = yc.mul_motion(&data.odj[i]) + bc.apply(&ji);
        for j in i..model.subtree_end[i] {
            let cij = ji.dot(&data.ocf[j]);
            model.put_entry::<C>(&mut data.c, i, j, cij);
        }
        let ag = yc.mul_motion(&ji);
        let r = bc.apply_transposed(&ji);
        let mut k = model.parents[i];
        while let Some(j) = k {
            let cij = data.odj[j].dot(&ag) + data.oj[j].dot(&r);
            model.put_entry::<C>(&mut data.c, i, j, cij);
            k = model.parents[j];
        }
        if let Some(p) = model.parents[i] {
            data.oycrb[p] += yc;
            data.obc[p] += bc;
        }
    }
}

/// The backward pass with coupled mimic joints, into `C_r = P' C P`. Body `i` writes the
/// entries of its whole subtree: `C_ij` (row `i`) and `C_ji` (column `i`) for each `j` in
/// it, from the forces `ocf_j`, `Ic_j J_j` and `Bc_j' J_j` that body `j` left behind
/// (composites of a subtree are final once its root is done). A run of consecutive `j`
/// on one coordinate `c` enters as one pairing with the run's sums of those forces, each
/// body's times its multiplier: `C_r[c_i, c] += mult_i J_i . sum mult_j ocf_j` and
/// `C_r[c, c_i] += mult_i (dJ_i . sum mult_j Ic_j J_j + J_i . sum mult_j Bc_j' J_j)`.
#[inline(always)]
fn coupled_backward<T: Scalar>(model: &Model<T>, data: &mut Data<T>) {
    let n = model.nbodies();
    let rows = data.c.nrows();
    let map = &model.coupling.map;
    let run_end = &model.coupling.run_end;
    // Bodies of the plain prefix have multiplier 1: no scaling of their forces and terms.
    let plain = model.coupling.plain_prefix;
    for i in (0..n).rev() {
        let yc = data.oycrb[i];
        let bc: CoriolisFactor<T> = data.obc[i];
        let (ji, dji) = (data.oj[i], data.odj[i]);
        let (ci, mi, _) = map[i];
        let (mut cf, mut icj, mut bcj) = (
            yc.mul_motion(&dji) + bc.apply(&ji),
            yc.mul_motion(&ji),
            bc.apply_transposed(&ji),
        );
        let weigh = |x: T| if i < plain { x } else { mi * x };
        if i >= plain {
            (cf, icj, bcj) = (cf.scale(mi), icj.scale(mi), bcj.scale(mi));
        }
        let s = data.c.as_mut_slice();
        s[ci + ci * rows] += weigh(ji.dot(&cf));
        let end = model.subtree_end[i];
        let mut j = i + 1;
        while j < end {
            let stop = run_end[j].min(end);
            let (mut f, mut a, mut r) = (data.ocf[j], data.oicj[j], data.obcj[j]);
            for k in j + 1..stop {
                f += data.ocf[k];
                a += data.oicj[k];
                r += data.obcj[k];
            }
            let cj = map[j].0;
            s[ci + cj * rows] += weigh(ji.dot(&f));
            s[cj + ci * rows] += weigh(dji.dot(&a) + ji.dot(&r));
            j = stop;
        }
        (data.ocf[i], data.oicj[i], data.obcj[i]) = (cf, icj, bcj);
        if let Some(p) = model.parents[i] {
            data.oycrb[p] += yc;
            data.obc[p] += bc;
        }
    }
}
