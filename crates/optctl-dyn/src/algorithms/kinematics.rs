//! Forward kinematics of the body frames.

use super::check_len;
use crate::data::Data;
use crate::joint::JointKind;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::Transform;
use std::any::TypeId;

/// Fills `data.sin`, `data.cos` with `sin q_i`, `cos q_i` for the revolute joints (for
/// `f64` for all joints, in one pass that pipelines ahead of the recursions).
#[inline(always)]
pub(crate) fn joint_sin_cos<T: Scalar>(model: &Model<T>, data: &mut Data<T>, q: &[T]) {
    let n = model.dof();
    check_len("q", q, n);
    if TypeId::of::<T>() == TypeId::of::<f64>() {
        crate::trig::sin_cos_into(q, &mut data.sin, &mut data.cos);
    } else {
        for i in 0..n {
            if model.joints[i].kind == JointKind::Revolute {
                data.sin[i] = q[i].sin();
                data.cos[i] = q[i].cos();
            }
        }
    }
}

/// `pXi(q_i)` from the sines and cosines of [`joint_sin_cos`].
#[inline(always)]
pub(crate) fn joint_transform<T: Scalar>(
    model: &Model<T>,
    data: &Data<T>,
    q: &[T],
    i: usize,
) -> Transform<T> {
    model.joints[i].transform_sc(q[i], data.sin[i], data.cos[i])
}

/// Forward kinematics: `pXi(q) = placement_i XJ_i(q_i)` into `data.li_x` and
/// `0Xi = 0Xp pXi` into `data.o_x` (poses of the body frames in the root frame).
#[inline]
pub fn forward_kinematics<T: Scalar>(model: &Model<T>, data: &mut Data<T>, q: &[T]) {
    let n = model.dof();
    joint_sin_cos(model, data, q);
    for i in 0..n {
        let x = joint_transform(model, data, q, i);
        data.li_x[i] = x;
        data.o_x[i] = match model.parents[i] {
            Some(p) => data.o_x[p].compose(&x),
            None => x,
        };
    }
}
