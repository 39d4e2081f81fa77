//! Regressors: the rigid-body terms as linear functions of the inertial parameters
//! `theta` (per moving body `[m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]` about the
//! body's joint frame origin, see [`crate::Model::params`]).
//!
//! - [`regressor_standard`]: `M qdd + C qd + G = Y theta`;
//! - [`regressor_slotine_li`]: `M a + C(q, qd) v + G = Y theta`;
//! - [`regressor_paper`]: eq (47) of Johansson (1990), `M a - 1/2 Mdot z + t11 (C qd + G)
//!   = Y theta`, whose unknown / known columns are psi / psi0 ([`ParamPartition`]);
//! - [`regressor`]: all of them, and the paper's example model with `C = 1/2 Mdot`;
//! - [`regressor_with_armature`]: any of them with the rotor armature columns appended;
//! - [`paper_two_link_symbolic`]: the paper's arm (eqs 53-58) in its own coordinates.
//!
//! All are one forward recursion generic over [`crate::Scalar`] (so `Sym` gives the
//! symbolic regressors of [`symbolic`]) writing into a caller-owned matrix, with the
//! [`crate::Data`] workspace.

pub mod armature;
pub mod body;
pub mod paper;
pub mod paper_arm;
pub mod partition;
pub mod recursive;
pub mod slotine_li;
pub mod standard;
pub mod symbolic;

pub use armature::regressor_with_armature;
pub use body::{BodyRegressor, inertia_pairing};
pub use paper::regressor_paper;
pub use paper_arm::{paper_two_link_model, paper_two_link_symbolic, paper_two_link_urdf};
pub use partition::{ParamPartition, PartitionError};
pub use recursive::{RegressorInput, regressor};
pub use slotine_li::regressor_slotine_li;
pub use standard::regressor_standard;
pub use symbolic::{
    RegressorKind, SNAP_TOLERANCE, SymbolicRegressor, UnknownKind, symbolic_regressor,
};
