//! Forward kinematics of the body frames, and the root-frame velocity pass shared by the
//! Coriolis matrix and `Mdot`.

use super::check_len;
use crate::data::Data;
use crate::joint::JointKind;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::Transform;

/// Fills `data.sin`, `data.cos` with `sin q_i`, `cos q_i` for the revolute joints
/// ([`Scalar::sin_cos_slice`]: for `f64` all joints, in one pass that pipelines ahead of
/// the recursions). With coupled mimic joints that pass runs over the coordinates, into the
/// first `dof` slots: the bodies before the first mimic joint (`Coupling::plain_prefix`)
/// are coordinates `0, 1, ...` in order, so their values are in place. From the last body
/// down to that prefix, one loop reads each body's entry `(c, mult, offset)` and spreads
/// `q_i = mult q_c + offset` into `data.jq` (read by [`Model::joint_q`]) and `sin q_i = mult sin q_c`,
/// `cos q_i = cos q_c` (exact for the multipliers 1 and -1 with offset 0 of published
/// grippers); such a body's coordinate is below its own index, so its slot is read before
/// it is overwritten. The other revolute joints (`Coupling::own_trig`) then evaluate their
/// own.
#[inline(always)]
pub(crate) fn joint_sin_cos<T: Scalar, const C: bool>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
) {
    check_len("q", q, model.dof());
    let joints = &model.joints;
    let revolute = |i: usize| joints[i].kind == JointKind::Revolute;
    if C {
        let coupling = &model.coupling;
        let cb = &coupling.coord_body;
        let (n, nc, k0) = (coupling.map.len(), q.len(), coupling.plain_prefix);
        let (jq, sin, cos) = (&mut data.jq[..n], &mut data.sin[..n], &mut data.cos[..n]);
        T::sin_cos_slice(q, &mut sin[..nc], &mut cos[..nc], |c| revolute(cb[c]));
        for i in (k0..n).rev() {
            let (c, m, o) = coupling.map[i];
            jq[i] = m * q[c] + o;
            sin[i] = m * sin[c];
            cos[i] = cos[c];
        }
        for &i in &coupling.own_trig {
            let (s, c) = jq[i].sin_and_cos();
            sin[i] = s;
            cos[i] = c;
        }
    } else {
        T::sin_cos_slice(q, &mut data.sin, &mut data.cos, revolute);
    }
}

/// `pXi(q_i)` from the sines and cosines of [`joint_sin_cos`].
#[inline(always)]
pub(crate) fn joint_transform<T: Scalar, const C: bool>(
    model: &Model<T>,
    data: &Data<T>,
    q: &[T],
    i: usize,
) -> Transform<T> {
    let qi = model.joint_q::<C>(&data.jq, q, i);
    model.joints[i].transform_sc(qi, data.sin[i], data.cos[i])
}

/// Forward kinematics: `pXi(q) = placement_i XJ_i(q_i)` into `data.li_x` and
/// `0Xi = 0Xp pXi` into `data.o_x` (poses of the body frames in the root frame).
#[inline]
pub fn forward_kinematics<T: Scalar>(model: &Model<T>, data: &mut Data<T>, q: &[T]) {
    dispatch_coupled!(model, forward_kinematics_impl::<T>(model, data, q))
}

#[inline(always)]
pub(crate) fn forward_kinematics_impl<T: Scalar, const C: bool>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
) {
    let n = model.nbodies();
    joint_sin_cos::<_, C>(model, data, q);
    for i in 0..n {
        let x = joint_transform::<_, C>(model, data, q, i);
        data.li_x[i] = x;
        data.o_x[i] = match model.parents[i] {
            Some(p) => data.o_x[p].compose(&x),
            None => x,
        };
    }
}

/// The root-frame forward pass of the Coriolis matrix and `Mdot` (Pinocchio's
/// `computeCoriolisMatrix` / `computeJointJacobiansTimeVariation` forward step): forward
/// kinematics, then per body `J_i = 0Xi S_i` (`data.oj`), the twist `ov_i = ov_p + J_i
/// qd_i` (`data.ov`), `dJ_i = ov_i x J_i` (`data.odj`), the body inertia `Y_i = 0Xi I_i`
/// (`data.oycrb`, to be accumulated by the caller's backward pass) and its rate
/// `Ydot_i = Y_i.variation(ov_i)` (`data.oydot`).
#[inline(always)]
pub(crate) fn world_velocities<T: Scalar, const C: bool>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    qd: &[T],
) {
    check_len("qd", qd, model.dof());
    forward_kinematics_impl::<T, C>(model, data, q);
    for i in 0..model.nbodies() {
        let x = data.o_x[i];
        let ji = model.joints[i].subspace_in(&x);
        let qdi = model.joint_rate::<C>(qd, i);
        let vi = match model.parents[i] {
            Some(p) => data.ov[p] + ji.scale(qdi),
            None => ji.scale(qdi),
        };
        let y = x.act_inertia(&model.inertias[i]);
        data.ov[i] = vi;
        data.oj[i] = ji;
        data.odj[i] = vi.cross_motion(&ji);
        data.oycrb[i] = y;
        data.oydot[i] = y.variation(&vi);
    }
}
