//! optctl-dyn: multibody models for the optimal and adaptive motion control of
//! Johansson (IEEE TAC 1990): the rigid-body terms of eq (1) from any fixed-base URDF,
//! and the paper's analytic two-link arm (eqs 53-58).
//!
//! URDF models: [`Model`] (immutable, built once by [`Model::from_urdf_file`]) and a
//! [`Data`] workspace passed to the algorithms of [`algorithms`] (RNEA, CRBA, Coriolis
//! matrix, gravity, `Mdot`, bias, forward dynamics, energies), all generic over
//! [`Scalar`]; [`UrdfDynamics`] packages both behind the [`Dynamics`] trait.

pub mod algorithms;
pub mod base_params;
pub mod builder;
pub mod coriolis_variant;
pub mod data;
pub mod dual;
pub mod dynamics;
pub mod error;
pub mod joint;
pub mod model;
pub mod regressor;
pub mod scalar;
pub mod spatial;
pub mod symbolic;
pub mod trig;
pub mod two_link;
pub mod urdf;
mod urdf_check;
pub mod urdf_dynamics;
mod urdf_regressor;

pub use algorithms::{NotPositiveDefinite, RneaMdotPass};
pub use base_params::{BaseParamOptions, BaseParameters};
pub use builder::{BodySpec, ModelBuilder};
pub use coriolis_variant::CoriolisVariant;
pub use data::Data;
pub use dual::Dual;
pub use dynamics::{Dynamics, LinearInParameters};
pub use error::{DynError, ModelError};
pub use model::{JointFriction, JointLimits, Model};
pub use regressor::{ParamPartition, RegressorKind};
pub use scalar::Scalar;
pub use two_link::{TwoLinkArm, TwoLinkParams};

/// The linear algebra crate of every matrix in the API (`DMatrix`, `Vector3`).
pub use nalgebra;
pub use urdf_dynamics::UrdfDynamics;
