//! optctl-dyn: multibody models for the optimal and adaptive motion control of
//! Johansson (IEEE TAC 1990): the rigid-body terms of eq (1) from any fixed-base URDF
//! or a model built in code, and the paper's analytic two-link arm (eqs 53-58).
//!
//! - [`Model`] (immutable, built once by [`Model::from_urdf_file`] or [`ModelBuilder`])
//!   and a [`Data`] workspace passed to the algorithms of [`algorithms`] (RNEA, CRBA,
//!   Coriolis matrix, gravity, `Mdot`, bias, forward dynamics, energies, and the direct
//!   torque `M a + C qd + G - 1/2 Mdot z` of the laws with its regressor and adjoint,
//!   [`RneaMdotPass`]), all generic over [`Scalar`];
//! - the [`Dynamics`] / [`LinearInParameters`] traits the controllers stand on, for
//!   [`UrdfDynamics`] (a model with its workspace, either [`CoriolisVariant`]) and the
//!   analytic [`two_link::TwoLinkArm`]; failures are [`DynError`] / [`ModelError`], and
//!   what a URDF load accepted with a remark is [`ModelWarning`] ([`Model::warnings`]);
//! - helpers in named modules: [`spatial`] (the spatial algebra), [`regressor`],
//!   [`symbolic`] (code generation), [`trig`] (the `sin`/`cos` kernel), [`base_params`],
//!   [`forward_kinematics`] (the placement of every URDF link, end-effector poses),
//!   [`urdf_geometry`] (visual and collision shapes, mesh file resolution).
//!
//! [`nalgebra`] is re-exported: every matrix of the API is one of its types.

#![warn(missing_docs)]

pub mod algorithms;
pub mod armature;
pub mod base_params;
pub mod builder;
pub mod coriolis_variant;
pub mod data;
pub mod dual;
pub mod dynamics;
pub mod error;
pub mod forward_kinematics;
pub mod joint;
mod kinematic_key;
pub mod mimic;
pub mod model;
pub mod payload;
pub mod regressor;
pub mod scalar;
pub mod spatial;
pub mod symbolic;
pub mod trig;
pub mod two_link;
pub mod urdf;
mod urdf_checks;
pub mod urdf_dynamics;
pub mod urdf_geometry;
pub mod urdf_options;
mod urdf_regressor;
mod urdf_xml;
pub mod warning;

pub use algorithms::{NotPositiveDefinite, RneaMdotAdjoint, RneaMdotInput, RneaMdotPass};
pub use base_params::{BaseParamOptions, BaseParameters};
pub use builder::{BodySpec, ModelBuilder};
pub use coriolis_variant::CoriolisVariant;
pub use data::Data;
pub use dual::Dual;
pub use dynamics::{Dynamics, LinearInParameters};
pub use error::{DynError, ModelError};
pub use mimic::{MimicJoint, MimicMode, MimicSpec};
pub use model::{JointFriction, JointLimits, Model};
pub use payload::{PayloadError, point_mass};
pub use regressor::{ParamPartition, RegressorKind};
pub use scalar::Scalar;
pub use two_link::{TwoLinkArm, TwoLinkParams};
pub use urdf_options::UrdfOptions;
pub use warning::ModelWarning;

/// The linear algebra crate of every matrix in the API (`DMatrix`, `Vector3`).
pub use nalgebra;
pub use urdf_dynamics::UrdfDynamics;
