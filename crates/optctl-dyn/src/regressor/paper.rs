//! The regressor of the paper's adaptive law.

use super::recursive::{RegressorInput, regressor};
use crate::coriolis_variant::CoriolisVariant;
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;
use nalgebra::DMatrix;

/// The regressor of eq (47) of Johansson (1990), `Y(q, qd, a, z; t11)` with
/// `M(q) a - 1/2 Mdot(q, qd) z + t11 (C(q, qd) qd + G(q)) = Y theta`, where
/// `a = t11 qdd_r - T12 qd~` and `z = B' T0 x~` (psi and psi0 of eq 47 are its unknown
/// and known columns, see [`super::ParamPartition`]). `C` is Christoffel-consistent.
/// `y` is `n x 10 n`. See [`regressor`] for the algorithm and the workspace fields it
/// overwrites, and for the paper's example model with `C = 1/2 Mdot`.
#[allow(clippy::too_many_arguments)]
pub fn regressor_paper<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    qd: &[T],
    a: &[T],
    z: &[T],
    t11: T,
    y: &mut DMatrix<T>,
) {
    regressor(
        model,
        data,
        q,
        qd,
        RegressorInput::Paper { a, z, t11 },
        CoriolisVariant::Exact,
        y,
    );
}
