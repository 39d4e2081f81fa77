//! Inverse dynamics by the recursive Newton-Euler algorithm.

use super::check_len;
use super::kinematics::{joint_sin_cos, joint_transform};
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Force, Motion};

/// Recursive Newton-Euler algorithm (Featherstone, RBDA Table 5.1, body frames):
/// `tau = M(q) qdd + C(q, qd) qd + G(q)` (eq 1 of Johansson 1990).
///
/// Forward pass: `v_i = iXp v_p + S_i qd_i`, `a_i = iXp a_p + S_i qdd_i + v_i x S_i qd_i`
/// with the base acceleration `a_0 = (0, -g)` carrying gravity, and
/// `f_i = I_i a_i + v_i x* I_i v_i`. Backward pass: `tau_i = S_i' f_i`,
/// `f_p += pXi f_i`. Result in `data.tau`.
pub fn rnea<'a, T: Scalar>(
    model: &Model<T>,
    data: &'a mut Data<T>,
    q: &[T],
    qd: &[T],
    qdd: &[T],
) -> &'a [T] {
    check_len("qdd", qdd, model.dof());
    rnea_impl(model, data, q, qd, Some(qdd));
    &data.tau
}

/// RNEA with `qdd = 0` when `qdd` is `None` (the bias torques `C qd + G`).
#[inline(always)]
pub(crate) fn rnea_impl<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    qd: &[T],
    qdd: Option<&[T]>,
) {
    dispatch_coupled!(model, rnea_pass::<T>(model, data, q, qd, qdd))
}

#[inline(always)]
fn rnea_pass<T: Scalar, const C: bool>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    qd: &[T],
    qdd: Option<&[T]>,
) {
    let n = model.nbodies();
    check_len("q", q, model.dof());
    check_len("qd", qd, model.dof());
    joint_sin_cos::<_, C>(model, data, q);
    let a0 = Motion {
        ang: nalgebra::Vector3::zeros(),
        lin: -model.gravity,
    };
    for i in 0..n {
        let joint = &model.joints[i];
        let x = joint_transform::<_, C>(model, data, q, i);
        let qdi = model.joint_rate::<C>(qd, i);
        let vj = joint.motion(qdi);
        let (v, mut a) = match model.parents[i] {
            Some(p) => {
                let v = x.inv_act_motion(&data.v[p]) + vj;
                let a = x.inv_act_motion(&data.a[p]) + joint.cross_motion(&v, qdi);
                (v, a)
            }
            None => (vj, x.inv_act_motion(&a0)),
        };
        if let Some(qdd) = qdd {
            a += joint.motion(model.joint_rate::<C>(qdd, i));
        }
        let inertia = &model.inertias[i];
        let h = inertia.mul_motion(&v);
        data.f[i] = inertia.mul_motion(&a) + v.cross_force(&h);
        data.li_x[i] = x;
        data.v[i] = v;
        data.a[i] = a;
    }
    for i in (0..n).rev() {
        let f: Force<T> = data.f[i];
        model.put::<C>(&mut data.tau, i, model.joints[i].project(&f));
        if let Some(p) = model.parents[i] {
            let fp = data.li_x[i].act_force(&f);
            data.f[p] += fp;
        }
    }
}
