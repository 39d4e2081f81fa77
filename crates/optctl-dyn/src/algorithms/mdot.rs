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
/// root-frame fields `ov`, `oj`, `odj`, `oycrb`, `oydot` and the kinematics (and, with
/// coupled mimic joints, `oicj` and `oicj_rate`).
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
    if C {
        coupled_backward(model, data);
        return;
    }
    for i in (0..n).rev() {
        let yc = data.oycrb[i];
        let yd = data.oydot[i];
        let (ji, dji) = (data.oj[i], data.odj[i]);
        let f = yc.mul_motion(&ji);
        let df = yd.apply(&ji) + yc.mul_motion(&dji);
        data.m[(i, i)] = ji.dot(&f);
        data.mdot[(i, i)] = dji.dot(&f) + ji.dot(&df);
        let mut k = model.parents[i];
        while let Some(j) = k {
            let mji = data.oj[j].dot(&f);
            let dji = data.odj[j].dot(&f) + data.oj[j].dot(&df);
            (data.m[(j, i)], data.m[(i, j)]) = (mji, mji);
            (data.mdot[(j, i)], data.mdot[(i, j)]) = (dji, dji);
            k = model.parents[j];
        }
        if let Some(p) = model.parents[i] {
            data.oycrb[p] += yc;
            data.oydot[p] += yd;
        }
    }
}

/// The backward pass with coupled mimic joints, into `P' M P` and `P' Mdot P`. Body `j`
/// writes the entries of its whole subtree, `M_ji = J_j . f_i` and
/// `Mdot_ji = dJ_j . f_i + J_j . df_i` (and their transposes), from the forces
/// `f_i = Ic_i J_i` and `df_i = dIc_i J_i + Ic_i dJ_i` that body `i` left behind
/// (composites of a subtree are final once its root is done). A run of consecutive `i` on
/// one coordinate `c` enters as one pairing with the run's sums of those forces, each
/// body's times its multiplier (`Coupling::run_end`).
#[inline(always)]
fn coupled_backward<T: Scalar>(model: &Model<T>, data: &mut Data<T>) {
    let n = model.nbodies();
    let rows = data.m.nrows();
    let (map, run_end) = (&model.coupling.map, &model.coupling.run_end);
    // Bodies of the plain prefix have multiplier 1: no scaling of their forces and terms.
    let plain = model.coupling.plain_prefix;
    model.begin_run_matrix::<true>(&mut data.m);
    model.begin_run_matrix::<true>(&mut data.mdot);
    for j in (0..n).rev() {
        let yc = data.oycrb[j];
        let yd = data.oydot[j];
        let (jj, djj) = (data.oj[j], data.odj[j]);
        let (cj, mj, _) = map[j];
        let (mut f, mut df) = (yc.mul_motion(&jj), yd.apply(&jj) + yc.mul_motion(&djj));
        let weigh = |x: T| if j < plain { x } else { mj * x };
        if j >= plain {
            (f, df) = (f.scale(mj), df.scale(mj));
        }
        let (sm, sd) = (data.m.as_mut_slice(), data.mdot.as_mut_slice());
        model.add_diagonal(sm, rows, j, weigh(jj.dot(&f)));
        model.add_diagonal(sd, rows, j, weigh(djj.dot(&f) + jj.dot(&df)));
        let end = model.subtree_end[j];
        let mut i = j + 1;
        while i < end {
            let stop = run_end[i].min(end);
            let (mut a, mut b) = (data.oicj[i], data.oicj_rate[i]);
            for k in i + 1..stop {
                a += data.oicj[k];
                b += data.oicj_rate[k];
            }
            let ci = map[i].0;
            let (mji, dji) = (weigh(jj.dot(&a)), weigh(djj.dot(&a) + jj.dot(&b)));
            let (k, l) = (cj + ci * rows, ci + cj * rows);
            model.write_run(sm, k, mji);
            model.write_run(sm, l, mji);
            model.write_run(sd, k, dji);
            model.write_run(sd, l, dji);
            i = stop;
        }
        (data.oicj[j], data.oicj_rate[j]) = (f, df);
        if let Some(p) = model.parents[j] {
            data.oycrb[p] += yc;
            data.oydot[p] += yd;
        }
    }
}
