//! Forward kinematics of the body frames.

use super::check_len;
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;

/// Forward kinematics: `pXi(q) = placement_i XJ_i(q_i)` into `data.li_x` and
/// `0Xi = 0Xp pXi` into `data.o_x` (poses of the body frames in the root frame).
#[inline]
pub fn forward_kinematics<T: Scalar>(model: &Model<T>, data: &mut Data<T>, q: &[T]) {
    let n = model.dof();
    check_len("q", q, n);
    for i in 0..n {
        let x = model.joints[i].transform(q[i]);
        data.li_x[i] = x;
        data.o_x[i] = match model.parents[i] {
            Some(p) => data.o_x[p].compose(&x),
            None => x,
        };
    }
}
