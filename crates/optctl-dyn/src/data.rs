//! The mutable workspace every algorithm writes into, built once per model so that no
//! algorithm call allocates.
//!
//! Each field has one meaning and one frame, as Pinocchio's `Data` (`v` body frame, `ov`
//! root frame): the `o`-prefixed fields are expressed in the root frame, the others in the
//! body frame of their index. Intermediate quantities of one algorithm live in that
//! algorithm's workspace ([`RneaMdotWorkspace`], [`RegressorWorkspace`]) instead of
//! borrowing a field of another meaning.

use crate::model::Model;
use crate::scalar::Scalar;
use crate::spatial::{CoriolisFactor, Force, Inertia, InertiaRate, Motion, Transform};
use nalgebra::DMatrix;

/// Preallocated workspace and results for a [`Model`] with the same number of joints.
///
/// Per-body quantities are indexed like the model's bodies. Results (`tau`, `g`, `qdd`,
/// `m`, `c`, `mdot`) stay valid until the next algorithm that writes them; every
/// algorithm documents the fields it overwrites.
#[derive(Clone, Debug)]
pub struct Data<T: Scalar = f64> {
    /// `pXi(q)`: pose of body `i` in its parent's frame.
    pub li_x: Vec<Transform<T>>,
    /// `0Xi(q)`: pose of body `i` in the root frame.
    pub o_x: Vec<Transform<T>>,
    /// Joint positions of the bodies, `q_i = mult_i q_c + offset_i` (written by the
    /// kinematics of a model with coupled mimic joints only; see [`crate::mimic`]).
    pub jq: Vec<T>,
    /// `sin`, `cos` of the coordinates (kinematics of a coupled model only).
    pub csin: Vec<T>,
    /// See `csin`.
    pub ccos: Vec<T>,
    /// `sin q_i` (revolute joints; from the last kinematics pass).
    pub sin: Vec<T>,
    /// `cos q_i`.
    pub cos: Vec<T>,
    /// Body twists `v_i`, body frame (RNEA family, energies).
    pub v: Vec<Motion<T>>,
    /// Body spatial accelerations `a_i`, body frame (RNEA, bias, gravity).
    pub a: Vec<Motion<T>>,
    /// Body forces `f_i`, body frame; after a backward pass the force transmitted by
    /// joint `i` (the sum over the subtree of `i`).
    pub f: Vec<Force<T>>,
    /// Composite (subtree) inertias, body frame (CRBA).
    pub ycrb: Vec<Inertia<T>>,
    /// Body twists, root frame (Coriolis matrix, `Mdot`).
    pub ov: Vec<Motion<T>>,
    /// Joint motion subspaces `J_i = 0Xi S_i`, root frame.
    pub oj: Vec<Motion<T>>,
    /// Their time derivatives `dJ_i = ov_i x J_i`, root frame.
    pub odj: Vec<Motion<T>>,
    /// Composite (subtree) inertias, root frame.
    pub oycrb: Vec<Inertia<T>>,
    /// Composite inertia rates `sum_k (v_k x* Y_k - Y_k v_k x)` over the subtree, root
    /// frame.
    pub oydot: Vec<InertiaRate<T>>,
    /// Composite Coriolis factors `sum_k B(Y_k, v_k)` over the subtree, root frame.
    pub obc: Vec<CoriolisFactor<T>>,
    /// `Ic_i dJ_i + Bc_i J_i`, root frame: the force whose pairing with `J_j` is the
    /// Coriolis entry `C_ji` of an ancestor `j` (Coriolis matrix).
    pub ocf: Vec<Force<T>>,
    /// Workspace of the direct torque [`crate::algorithms::rnea_mdot()`].
    pub rnea_mdot: RneaMdotWorkspace<T>,
    /// Workspace of the direct torque in world coordinates
    /// ([`crate::algorithms::RneaMdotWorld`]).
    pub rnea_mdot_world: RneaMdotWorldWorkspace<T>,
    /// Workspace of the recursive regressor ([`crate::regressor::regressor`]).
    pub regressor: RegressorWorkspace<T>,
    /// Joint torques from `rnea` / `bias` / `rnea_mdot`.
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
    /// Cholesky factor workspace of `forward_dynamics`.
    pub chol: DMatrix<T>,
}

/// The body quantities of the direct torque `M a + C qd + G - 1/2 Mdot z`
/// ([`crate::algorithms::rnea_mdot()`]), all in the body frame.
#[derive(Clone, Debug)]
pub struct RneaMdotWorkspace<T: Scalar = f64> {
    /// `u_k = v_k - V_k / 2`, with `V_k` the twist of the joint rates `z`.
    pub u: Vec<Motion<T>>,
    /// `beta_k = b_k - v_k x u_k`.
    pub beta: Vec<Motion<T>>,
    /// The momenta `h_k = I_k (v_k - u_k)`, summed over the subtree by the backward pass.
    pub h: Vec<Force<T>>,
    /// `dV_k`, the time derivative of `V_k` (only when the adjoint is requested).
    pub dv: Vec<Motion<T>>,
}

/// The body quantities of the direct torque in world (root) coordinates
/// ([`crate::algorithms::RneaMdotWorld`]).
#[derive(Clone, Debug)]
pub struct RneaMdotWorldWorkspace<T: Scalar = f64> {
    /// `u_k = v_k - V_k / 2`, root frame.
    pub ou: Vec<Motion<T>>,
    /// `b_k = a_k - e_k / 2` (`a_k` the acceleration of the RNEA for the acceleration
    /// `a`, `e_k = Jdot_k z - v_k x V_k`), root frame.
    pub ob: Vec<Motion<T>>,
    /// `Jdot_k z`, root frame.
    pub od: Vec<Motion<T>>,
    /// `J_k a`, the twist of the acceleration `a` (the pass on another model's terms).
    pub oja: Vec<Motion<T>>,
    /// Body forces `f_k = I_k b_k + v_k x* I_k u_k`, summed over the subtree by the
    /// backward pass, root frame.
    pub of: Vec<Force<T>>,
    /// The momenta `h_k = I_k (v_k - u_k)`, summed over the subtree by the backward pass,
    /// root frame.
    pub oh: Vec<Force<T>>,
}

/// The body quantities of the recursive regressor ([`crate::regressor::regressor`]), body
/// frame.
#[derive(Clone, Debug)]
pub struct RegressorWorkspace<T: Scalar = f64> {
    /// `b'_k`, the acceleration-like twist of the regressor recursion.
    pub bp: Vec<Motion<T>>,
    /// The second velocity-like twist (`W_k` or `U_k`).
    pub second: Vec<Motion<T>>,
    /// `s_ip = pXi S_i`: the joint axes of the ancestors `i` of the body processed last,
    /// seen from its parent `p`.
    pub axes: Vec<Motion<T>>,
}

impl<T: Scalar> Data<T> {
    /// A workspace for `model`.
    pub fn new(model: &Model<T>) -> Self {
        let n = model.nbodies();
        let motions = || vec![Motion::zero(); n];
        let nc = model.dof();
        Data {
            jq: vec![T::zero(); n],
            csin: vec![T::zero(); nc],
            ccos: vec![T::zero(); nc],
            li_x: vec![Transform::identity(); n],
            o_x: vec![Transform::identity(); n],
            sin: vec![T::zero(); n],
            cos: vec![T::zero(); n],
            v: motions(),
            a: motions(),
            f: vec![Force::zero(); n],
            ycrb: vec![Inertia::zero(); n],
            ov: motions(),
            oj: motions(),
            odj: motions(),
            oycrb: vec![Inertia::zero(); n],
            oydot: vec![InertiaRate::zero(); n],
            obc: vec![CoriolisFactor::zero(); n],
            ocf: vec![Force::zero(); n],
            rnea_mdot: RneaMdotWorkspace {
                u: motions(),
                beta: motions(),
                h: vec![Force::zero(); n],
                dv: motions(),
            },
            rnea_mdot_world: RneaMdotWorldWorkspace {
                ou: motions(),
                ob: motions(),
                od: motions(),
                oja: motions(),
                of: vec![Force::zero(); n],
                oh: vec![Force::zero(); n],
            },
            regressor: RegressorWorkspace {
                bp: motions(),
                second: motions(),
                axes: motions(),
            },
            tau: vec![T::zero(); nc],
            g: vec![T::zero(); nc],
            qdd: vec![T::zero(); nc],
            m: DMatrix::zeros(nc, nc),
            c: DMatrix::zeros(nc, nc),
            mdot: DMatrix::zeros(nc, nc),
            chol: DMatrix::zeros(nc, nc),
        }
    }

    /// Number of coordinates the workspace was built for.
    pub fn dof(&self) -> usize {
        self.tau.len()
    }
}
