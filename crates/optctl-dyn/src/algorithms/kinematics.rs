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
/// the recursions). With coupled mimic joints that pass runs over the coordinates, and one
/// loop over the bodies reads the one entry `(c, mult, offset)` of each to gather
/// `q_i = mult q_c + offset` into `data.jq` and `sin q_i = mult sin q_c`,
/// `cos q_i = cos q_c` (exact for the multipliers 1 and -1 with offset 0 of published
/// grippers); the other revolute joints (`Coupling::own_trig`) then evaluate their own.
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
        T::sin_cos_slice(q, &mut data.csin, &mut data.ccos, |c| revolute(cb[c]));
        let n = coupling.map.len();
        let (jq, sin, cos) = (&mut data.jq[..n], &mut data.sin[..n], &mut data.cos[..n]);
        // One length for the three coordinate vectors: one bound check per body, not three.
        let nc = q.len();
        let (q, csin, ccos) = (&q[..nc], &data.csin[..nc], &data.ccos[..nc]);
        let out = jq.iter_mut().zip(sin.iter_mut()).zip(cos.iter_mut());
        for (&(c, m, o), ((jq, sin), cos)) in coupling.map.iter().zip(out) {
            *jq = m * q[c] + o;
            *sin = m * csin[c];
            *cos = ccos[c];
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
    let qi = if C { data.jq[i] } else { q[i] };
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
