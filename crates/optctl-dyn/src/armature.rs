//! Rotor armature: the reflected inertia `a_c >= 0` of the motor and gearing of each
//! coordinate `c` (Pinocchio's `model.armature`, MuJoCo's joint `armature`). It adds the
//! constant diagonal `A = diag(a)` to the joint-space inertia of eq (1):
//!
//! `(M(q) + A) qdd + C(q, qd) qd + G(q) = tau`.
//!
//! `A` does not depend on `q`, so `C`, `G` and `Mdot` are unchanged, `Mdot - 2C` stays
//! skew-symmetric, and every term that multiplies `M` gains the same diagonal: the RNEA
//! `tau += A qdd`, the CRBA `M += A`, the forward dynamics `qdd = (M + A)^-1 (tau - C qd -
//! G)`, the kinetic energy `+ 1/2 qd' A qd` and the operator of the laws (37) and (48)
//! `M a + C qd + G - 1/2 Mdot z += A a`. The torque is linear in `a` (the column of `a_c`
//! in the regressor is `qdd_c`, resp. `a_c` of the law's operator).
//!
//! The rigid-body recursions of [`crate::algorithms`] compute the terms without armature
//! (except [`algorithms::all_terms()`], which adds `A` to `M` before its one solve);
//! [`crate::UrdfDynamics`] adds the term after the others with the functions below, and
//! only when [`Model::has_armature`] (a model without armature pays nothing).
//!
//! ```
//! use optctl_dyn::{Dynamics, Model, UrdfDynamics};
//!
//! let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/panda_arm.urdf");
//! let model = Model::from_urdf_file(urdf)?;
//! let geared = model.with_armature(vec![0.1; 7])?;
//! let (mut plain, mut with_a) = (UrdfDynamics::new(model), UrdfDynamics::new(geared));
//! let q = [0.1, -0.3, 0.2, -1.5, 0.0, 1.2, 0.4];
//! let (mut m0, mut m1) = (optctl_dyn::nalgebra::DMatrix::zeros(7, 7), optctl_dyn::nalgebra::DMatrix::zeros(7, 7));
//! plain.mass_matrix(&q, &mut m0);
//! with_a.mass_matrix(&q, &mut m1);
//! assert!(((m1 - m0) - optctl_dyn::nalgebra::DMatrix::identity(7, 7) * 0.1).amax() < 1e-15);
//! # Ok::<(), optctl_dyn::ModelError>(())
//! ```

use crate::algorithms::{self, NotPositiveDefinite};
use crate::data::Data;
use crate::error::ModelError;
use crate::model::Model;
use crate::scalar::Scalar;
use nalgebra::DMatrix;

impl<T: Scalar> Model<T> {
    /// Rotor armature `a_c` per coordinate (reflected motor inertia, kg m^2 or kg), empty
    /// when the model has none. See [`crate::armature`].
    pub fn armature(&self) -> &[f64] {
        &self.armature
    }
    /// Whether the model has a rotor armature (a nonzero diagonal `A` in `M + A`).
    pub fn has_armature(&self) -> bool {
        !self.armature.is_empty()
    }
}

impl Model<f64> {
    /// A copy of this model with the rotor armature `armature` (one value per coordinate,
    /// in the order of [`Model::joint_names`]): `M(q) + diag(armature)` in every term (see
    /// [`crate::armature`]). All zeros gives a model without armature. Errors when the
    /// length is not `dof()` or a value is negative or not finite (naming the joint).
    pub fn with_armature(&self, armature: Vec<f64>) -> Result<Model<f64>, ModelError> {
        let bad = |reason: String| ModelError::Armature {
            file: self.source.clone(),
            reason,
        };
        let n = self.dof();
        if armature.len() != n {
            return Err(bad(format!(
                "{} values given, the model has {n} coordinates ({})",
                armature.len(),
                self.joint_names().join(", ")
            )));
        }
        if let Some(c) = armature.iter().position(|a| !(a.is_finite() && *a >= 0.0)) {
            return Err(bad(format!(
                "joint '{}': {} is not a finite value >= 0",
                self.joint_names()[c],
                armature[c]
            )));
        }
        let mut out = self.clone();
        out.armature = if armature.iter().all(|a| *a == 0.0) {
            Vec::new()
        } else {
            armature
        };
        Ok(out)
    }
}

/// The names `<joint>.armature` of the armature parameters, one per coordinate (see
/// [`crate::LinearInParameters::armature_param_names`]).
pub(crate) fn param_names<T: Scalar>(model: &Model<T>) -> Vec<String> {
    model
        .joint_names()
        .iter()
        .map(|j| format!("{j}.armature"))
        .collect()
}

/// The armature values of every coordinate (zeros for a model without armature).
pub(crate) fn values(model: &Model<f64>) -> Vec<f64> {
    let mut out = vec![0.0; model.dof()];
    out[..model.armature.len()].copy_from_slice(&model.armature);
    out
}

/// The override `a_c = value` of one armature parameter, without physical checks (the
/// estimates of the adaptive law). A model without armature gets its zero vector first
/// (allocated once; afterwards the override writes in place).
pub(crate) fn set_value(model: &mut Model<f64>, c: usize, value: f64) {
    if model.armature.is_empty() {
        model.armature = vec![0.0; model.dof()];
    }
    model.armature[c] = value;
}

/// A piece of an index list into the parameter vector extended by the armature (`p`
/// rigid-body parameters, then one per coordinate).
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Segment {
    /// `cols[range]` are all rigid-body parameters (`< p`).
    Rigid(std::ops::Range<usize>),
    /// `cols[at]` is the armature of coordinate `coordinate`.
    Armature { at: usize, coordinate: usize },
}

/// Splits `cols` into maximal runs of rigid-body indices and single armature indices, in
/// order, without allocating (so list-taking rigid-body passes run on each run).
pub(crate) fn segments(cols: &[usize], p: usize) -> impl Iterator<Item = Segment> + '_ {
    let mut j = 0;
    std::iter::from_fn(move || {
        let c = *cols.get(j)?;
        if c >= p {
            j += 1;
            return Some(Segment::Armature {
                at: j - 1,
                coordinate: c - p,
            });
        }
        let start = j;
        while j < cols.len() && cols[j] < p {
            j += 1;
        }
        Some(Segment::Rigid(start..j))
    })
}

/// `m += diag(armature)` (the CRBA's `M + A`); nothing for an empty armature.
#[inline]
pub(crate) fn add_to_matrix(armature: &[f64], m: &mut DMatrix<f64>) {
    for (c, a) in armature.iter().enumerate() {
        m[(c, c)] += a;
    }
}

/// `tau += diag(armature) x` (the RNEA's `A qdd`, the law operator's `A a`); nothing for an
/// empty armature.
#[inline]
pub(crate) fn add_times(armature: &[f64], x: &[f64], tau: &mut [f64]) {
    for ((t, a), x) in tau.iter_mut().zip(armature).zip(x) {
        *t += a * x;
    }
}

/// The armature's kinetic energy `1/2 qd' A qd` (zero for an empty armature).
#[inline]
pub(crate) fn kinetic_energy(armature: &[f64], qd: &[f64]) -> f64 {
    0.5 * armature.iter().zip(qd).map(|(a, v)| a * v * v).sum::<f64>()
}

/// Forward dynamics with armature `qdd = (M + A)^-1 (tau - C qd - G)`: the bias by the RNEA
/// with `qdd = 0`, `M` by the CRBA, `M + A` and the tree-sparse Cholesky solve. The same
/// operations as [`algorithms::forward_dynamics`] with `A` added before the factorization.
/// Result in `data.qdd`, `M + A` in `data.m`.
pub(crate) fn forward_dynamics<'a>(
    model: &Model<f64>,
    data: &'a mut Data<f64>,
    q: &[f64],
    qd: &[f64],
    tau: &[f64],
) -> Result<&'a [f64], NotPositiveDefinite> {
    algorithms::bias(model, data, q, qd);
    for (i, t) in tau.iter().enumerate() {
        data.qdd[i] = t - data.tau[i];
    }
    algorithms::crba(model, data, q);
    add_to_matrix(&model.armature, &mut data.m);
    algorithms::solve_mass_matrix(model, data)
}
