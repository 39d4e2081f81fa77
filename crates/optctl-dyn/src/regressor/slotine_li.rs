//! The Slotine-Li regressor.

use super::recursive::{RegressorInput, regressor};
use crate::coriolis_variant::CoriolisVariant;
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;
use nalgebra::DMatrix;

/// Slotine-Li regressor `Y(q, qd, v, a)` with `M(q) a + C(q, qd) v + G(q) = Y theta`
/// (Slotine and Li 1987), `C` the Christoffel-consistent Coriolis matrix of
/// [`crate::algorithms::coriolis_matrix`]. `y` is `n x 10 n`. See [`regressor`] for the
/// algorithm and the workspace fields it overwrites.
pub fn regressor_slotine_li<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    qd: &[T],
    v: &[T],
    a: &[T],
    y: &mut DMatrix<T>,
) {
    regressor(
        model,
        data,
        q,
        qd,
        RegressorInput::SlotineLi { v, a },
        CoriolisVariant::Exact,
        y,
    );
}
