//! Generalized gravity.

use super::check_len;
use super::kinematics::{joint_sin_cos, joint_transform};
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Force, cross, mat_tr_vec};

/// Generalized gravity `G(q) = dU/dq`, the RNEA with `qd = qdd = 0`: the base accelerates
/// by `-g`, body `i` by `a_i = iXp a_p` (a pure linear acceleration), its force is
/// `f_i = I_i a_i = (h_i x a_i, m_i a_i)`, and `G_i = S_i' f_i`, `f_p += pXi f_i`.
/// Result in `data.g`.
pub fn gravity<'a, T: Scalar>(model: &Model<T>, data: &'a mut Data<T>, q: &[T]) -> &'a [T] {
    dispatch_coupled!(model, gravity_pass::<T>(model, data, q));
    &data.g
}

#[inline(always)]
fn gravity_pass<T: Scalar, const C: bool>(model: &Model<T>, data: &mut Data<T>, q: &[T]) {
    let n = model.nbodies();
    check_len("q", q, model.dof());
    joint_sin_cos::<_, C>(model, data, q);
    let a0 = -model.gravity;
    for i in 0..n {
        let x = joint_transform::<_, C>(model, data, q, i);
        let ap = match model.parents[i] {
            Some(p) => data.a[p].lin,
            None => a0,
        };
        let a = mat_tr_vec(&x.rot, &ap);
        let inertia = &model.inertias[i];
        data.f[i] = Force {
            ang: cross(&inertia.h, &a),
            lin: a * inertia.mass,
        };
        data.a[i].lin = a;
        data.li_x[i] = x;
    }
    for i in (0..n).rev() {
        let f = data.f[i];
        model.put::<C>(&mut data.g, i, model.joints[i].project(&f));
        if let Some(p) = model.parents[i] {
            let fp = data.li_x[i].act_force(&f);
            data.f[p] += fp;
        }
    }
}
