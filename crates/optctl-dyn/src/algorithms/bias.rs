//! Bias torques (nonlinear effects).

use super::rnea::rnea_impl;
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;

/// Bias torques `b(q, qd) = C(q, qd) qd + G(q)`: the RNEA with `qdd = 0`. Result in
/// `data.tau`.
pub fn bias<'a, T: Scalar>(model: &Model<T>, data: &'a mut Data<T>, q: &[T], qd: &[T]) -> &'a [T] {
    rnea_impl(model, data, q, qd, None);
    &data.tau
}
