//! Kinetic and potential energy.

use super::check_len;
use super::kinematics::{forward_kinematics, joint_sin_cos, joint_transform};
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{dot, mat_vec};

/// Potential energy `U(q) = -g' sum_i m_i c_i(q)` (root-frame centres of mass), zero when
/// every centre of mass is at the root origin; `G(q) = dU/dq`.
pub fn potential_energy<T: Scalar>(model: &Model<T>, data: &mut Data<T>, q: &[T]) -> T {
    forward_kinematics(model, data, q);
    let mut first_moment = nalgebra::Vector3::zeros();
    for i in 0..model.nbodies() {
        let x = &data.o_x[i];
        let b = &model.inertias[i];
        first_moment += mat_vec(&x.rot, &b.h) + x.trans * b.mass;
    }
    -dot(&model.gravity, &first_moment)
}

/// Kinetic energy `1/2 qd' M(q) qd = 1/2 sum_i v_i' I_i v_i` (body-frame twists).
pub fn kinetic_energy<T: Scalar>(model: &Model<T>, data: &mut Data<T>, q: &[T], qd: &[T]) -> T {
    dispatch_coupled!(model, kinetic::<T>(model, data, q, qd))
}

fn kinetic<T: Scalar, const C: bool>(model: &Model<T>, data: &mut Data<T>, q: &[T], qd: &[T]) -> T {
    let n = model.nbodies();
    check_len("q", q, model.dof());
    check_len("qd", qd, model.dof());
    joint_sin_cos::<_, C>(model, data, q);
    let mut e = T::zero();
    for i in 0..n {
        let joint = &model.joints[i];
        let x = joint_transform::<_, C>(model, data, q, i);
        let v = match model.parents[i] {
            Some(p) => x.inv_act_motion(&data.v[p]) + joint.motion(model.joint_rate::<C>(qd, i)),
            None => joint.motion(model.joint_rate::<C>(qd, i)),
        };
        data.v[i] = v;
        e += v.dot(&model.inertias[i].mul_motion(&v));
    }
    e * T::from_f64(0.5)
}
