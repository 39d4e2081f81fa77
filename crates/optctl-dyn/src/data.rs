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
    /// Coriolis entry `C_ji` of an ancestor `j` (Coriolis matrix). With coupled mimic
    /// joints, times the joint's multiplier `mult_i` (as are `oicj` and `obcj`).
    pub ocf: Vec<Force<T>>,
    /// `Ic_i J_i`, root frame: with `obcj`, the force whose pairing with `(dJ_j, J_j)` is
    /// the Coriolis entry `C_ij` of an ancestor `j` (coupled Coriolis pass).
    pub oicj: Vec<Force<T>>,
    /// `Bc_i' J_i`, root frame (coupled Coriolis pass; see `oicj`).
    pub obcj: Vec<Force<T>>,
    /// The rate of `Ic_i J_i`, `dIc_i J_i + Ic_i dJ_i`, root frame, times `mult_i` (coupled
    /// `Mdot` pass, which leaves `mult_i Ic_i J_i` in `oicj`).
    pub oicj_rate: Vec<Force<T>>,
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
    /// The inputs at the joints, gathered from the coordinates once per call with coupled
    /// mimic joints (see [`JointInputs`]).
    pub joints: JointInputs<T>,
}

/// A recursion's coordinate inputs at the joints of the bodies, `x_i = mult_i x_c` (and
/// `q_i = mult_i q_c + offset_i`), gathered once per call with coupled mimic joints so
/// that the recursion reads each body's value by its index (see [`crate::mimic`]).
#[derive(Clone, Debug)]
pub struct JointInputs<T: Scalar = f64> {
    /// Positions `q_i`.
    pub q: Vec<T>,
    /// Velocities `qd_i`.
    pub qd: Vec<T>,
    /// The acceleration-like input (`qdd` or `a`).
    pub acc: Vec<T>,
    /// The second velocity-like input (`v`, `z`), when the recursion has one.
    pub w: Vec<T>,
}

impl<T: Scalar> Default for JointInputs<T> {
    /// Empty (no allocation): the state while a recursion holds the vectors.
    fn default() -> Self {
        JointInputs {
            q: Vec::new(),
            qd: Vec::new(),
            acc: Vec::new(),
            w: Vec::new(),
        }
    }
}

impl<T: Scalar> Data<T> {
    /// A workspace for `model`.
    pub fn new(model: &Model<T>) -> Self {
        let n = model.nbodies();
        let motions = || vec![Motion::zero(); n];
        let nc = model.dof();
        Data {
            jq: vec![T::zero(); n],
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
                joints: JointInputs {
                    q: vec![T::zero(); n],
                    qd: vec![T::zero(); n],
                    acc: vec![T::zero(); n],
                    w: vec![T::zero(); n],
                },
            },
            tau: vec![T::zero(); nc],
            g: vec![T::zero(); nc],
            qdd: vec![T::zero(); nc],
            m: DMatrix::zeros(nc, nc),
            c: DMatrix::zeros(nc, nc),
            mdot: DMatrix::zeros(nc, nc),
            chol: DMatrix::zeros(nc, nc),
            oicj: vec![Force::zero(); n],
            obcj: vec![Force::zero(); n],
            oicj_rate: vec![Force::zero(); n],
        }
    }

    /// Number of coordinates the workspace was built for.
    pub fn dof(&self) -> usize {
        self.tau.len()
    }
}
