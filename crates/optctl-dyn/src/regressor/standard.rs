//! The standard joint-torque regressor.

use super::recursive::{RegressorInput, regressor};
use crate::coriolis_variant::CoriolisVariant;
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;
use nalgebra::DMatrix;

/// Standard regressor `Y(q, qd, qdd)` with `M(q) qdd + C(q, qd) qd + G(q) = Y theta`
/// (eq 1 of Johansson 1990, linear in the inertial parameters; Atkeson, An and Hollerbach
/// 1986), the quantity of Pinocchio's `computeJointTorqueRegressor`. `y` is `n x 10 n`,
/// columns in the layout of [`Model::params`]. See [`regressor`] for the algorithm and the
/// workspace fields it overwrites.
pub fn regressor_standard<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    qd: &[T],
    qdd: &[T],
    y: &mut DMatrix<T>,
) {
    regressor(
        model,
        data,
        q,
        qd,
        RegressorInput::Standard { qdd },
        CoriolisVariant::Exact,
        y,
    );
}
