//! optctl-ctrl: the control laws of R. Johansson, "Quadratic Optimization of Motion
//! Coordination and Control" (IEEE TAC 1990), on any model implementing
//! [`optctl_dyn::Dynamics`]:
//!
//! - references: the reference model (4) and explicit trajectories (step, sine, quintic,
//!   waypoints);
//! - [`OptimalLaw`]: the optimal torque law (36), with the fast path (37) for T11 = t11 I;
//! - [`AdaptiveLaw`]: the self-optimizing adaptive law (48)-(49);
//! - [`Monitor`]: x~, z1, u (11), u*, L (16), V (28), V_X (50) and their derivatives;
//! - [`baselines`]: PD + gravity compensation, computed torque + LQR and the Slotine-Li
//!   adaptive law, tunable from the same design for comparison.

#![warn(missing_docs)]

pub mod adaptive;
pub mod baselines;
pub mod controller;
pub mod error;
pub mod monitors;
pub mod optimal;
pub mod params;
pub mod reference;
pub mod reference_model;
mod sparse;
pub mod trajectory;
pub mod waypoints;

pub use adaptive::AdaptiveLaw;
pub use baselines::{ComputedTorqueLqr, PdGravity, SlotineLi};
pub use controller::{CloneController, ControlInput, ControlOutput, Controller};
pub use error::CtrlError;
pub use monitors::{CostRates, Monitor, MonitorValues};
pub use optimal::OptimalLaw;
pub use params::{
    extended_param_name, select_model_parameters, select_parameters,
    select_parameters_with_armature,
};
pub use reference::{CloneReference, RefSample, Reference};
pub use reference_model::ReferenceModel;
pub use trajectory::Trajectory;
pub use waypoints::Waypoints;
