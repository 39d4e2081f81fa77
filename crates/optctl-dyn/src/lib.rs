//! optctl-dyn: multibody models for the optimal and adaptive motion control of
//! Johansson (IEEE TAC 1990): the rigid-body terms of eq (1) from any fixed-base URDF,
//! and the paper's analytic two-link arm (eqs 53-58).

pub mod dynamics;
pub mod scalar;
pub mod two_link;

pub use dynamics::{Dynamics, LinearInParameters};
pub use scalar::Scalar;
pub use two_link::{CoriolisVariant, TwoLinkArm, TwoLinkParams};
