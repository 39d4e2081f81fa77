//! The regressors with the rotor armature columns appended.

use super::recursive::{RegressorInput, rigid_columns};
use crate::coriolis_variant::CoriolisVariant;
use crate::data::Data;
use crate::model::Model;
use crate::scalar::Scalar;
use nalgebra::DMatrix;

/// The regressor of every kind ([`super::regressor`]) for the parameter vector extended by
/// the rotor armature ([`crate::armature`]): `theta = [the 10 per body of
/// Model::params, a_1 .. a_n]`, the armature parameters named `<joint>.armature` in the
/// order of [`Model::joint_names`] (one per coordinate: a coupled mimic joint has none of
/// its own). `A = diag(a)` adds `A x` to the torque for the vector `x` that multiplies `M`
/// ([`RegressorInput::acceleration`]: `qdd` of the standard form, `a` of the Slotine-Li
/// form and of eq (47)), so column `10 nb + c` is `e_c x_c` and the first `10 nb` columns
/// are those of [`super::regressor`]. `out` is `n x (10 nb + n)`.
///
/// Overwrites the workspace fields of [`super::regressor`]. Panics if a slice length
/// differs from `model.dof()` or `out` has another shape (programming errors).
pub fn regressor_with_armature<T: Scalar>(
    model: &Model<T>,
    data: &mut Data<T>,
    q: &[T],
    qd: &[T],
    input: RegressorInput<'_, T>,
    coriolis: CoriolisVariant,
    out: &mut DMatrix<T>,
) {
    let n = model.dof();
    let p = model.num_params();
    assert!(
        out.nrows() == n && out.ncols() == p + n,
        "regressor output is {} x {}, the model with armature needs {n} x {}",
        out.nrows(),
        out.ncols(),
        p + n
    );
    let x = input.acceleration();
    crate::algorithms::check_len("acceleration", x, n);
    let (rigid, armature) = out.as_mut_slice().split_at_mut(n * p);
    rigid_columns(model, data, q, qd, input, coriolis, rigid);
    armature.fill(T::zero());
    for (c, xc) in x.iter().enumerate() {
        armature[c * n + c] = *xc;
    }
}
