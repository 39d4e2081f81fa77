//! The mutable workspace every algorithm writes into, built once per model so that no
//! algorithm call allocates.

use crate::algorithms::coriolis::BodyCoriolis;
use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{Force, Inertia, Motion, Transform};
use nalgebra::DMatrix;

/// Preallocated workspace and results for a [`Model`] with the same number of joints.
///
/// Per-body quantities are indexed like the model's bodies. Results (`tau`, `m`, `c`, `g`,
/// `qdd`) stay valid until the next algorithm that writes them.
#[derive(Clone, Debug)]
pub struct Data<T: Scalar = f64> {
    /// `pXi(q)`: pose of body `i` in its parent's frame.
    pub li_x: Vec<Transform<T>>,
    /// `0Xi(q)`: pose of body `i` in the root frame.
    pub o_x: Vec<Transform<T>>,
    /// Body twists (body frame, or root frame for the algorithms that say so).
    pub v: Vec<Motion<T>>,
    /// Body spatial accelerations (body frame).
    pub a: Vec<Motion<T>>,
    /// Body forces (body frame), or momenta.
    pub f: Vec<Force<T>>,
    /// Composite (subtree) inertias.
    pub ycrb: Vec<Inertia<T>>,
    /// Joint motion subspaces in the root frame.
    pub j: Vec<Motion<T>>,
    /// Their time derivatives `v x J`.
    pub dj: Vec<Motion<T>>,
    /// Subtree Coriolis factors (root frame).
    pub bc: Vec<BodyCoriolis<T>>,
    /// Scratch forces.
    pub df: Vec<Force<T>>,
    /// Joint torques from `rnea` / `bias` / `gravity`.
    pub tau: Vec<T>,
    /// Generalized gravity `G(q)`.
    pub g: Vec<T>,
    /// Accelerations from `forward_dynamics`.
    pub qdd: Vec<T>,
    /// Joint-space inertia matrix `M(q)` (full, symmetric).
    pub m: DMatrix<T>,
    /// Coriolis matrix `C(q, qd)`.
    pub c: DMatrix<T>,
    /// Time derivative of the inertia matrix `Mdot(q, qd)`.
    pub mdot: DMatrix<T>,
    /// Subtree inertia rates (root frame).
    pub ydot: Vec<crate::algorithms::mdot::InertiaRate<T>>,
    /// Cholesky factor workspace of `forward_dynamics`.
    pub chol: DMatrix<T>,
    /// `sin q_i` (revolute joints; from the last kinematics pass).
    pub sin: Vec<T>,
    /// `cos q_i`.
    pub cos: Vec<T>,
    /// Scratch joint vector.
    pub qbuf: Vec<T>,
}

impl<T: Scalar> Data<T> {
    /// A workspace for `model`.
    pub fn new(model: &Model<T>) -> Self {
        let n = model.dof();
        Data {
            li_x: vec![Transform::identity(); n],
            o_x: vec![Transform::identity(); n],
            v: vec![Motion::zero(); n],
            a: vec![Motion::zero(); n],
            f: vec![Force::zero(); n],
            ycrb: vec![Inertia::zero(); n],
            j: vec![Motion::zero(); n],
            dj: vec![Motion::zero(); n],
            bc: vec![BodyCoriolis::zero(); n],
            df: vec![Force::zero(); n],
            tau: vec![T::zero(); n],
            g: vec![T::zero(); n],
            qdd: vec![T::zero(); n],
            m: DMatrix::zeros(n, n),
            c: DMatrix::zeros(n, n),
            mdot: DMatrix::zeros(n, n),
            ydot: vec![crate::algorithms::mdot::InertiaRate::zero(); n],
            chol: DMatrix::zeros(n, n),
            sin: vec![T::zero(); n],
            cos: vec![T::zero(); n],
            qbuf: vec![T::zero(); n],
        }
    }

    /// Number of joints the workspace was built for.
    pub fn dof(&self) -> usize {
        self.tau.len()
    }
}
