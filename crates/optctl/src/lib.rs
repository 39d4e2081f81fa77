//! optctl: facade over the layers.
#![warn(missing_docs)]
pub use optctl_core as core;
pub use optctl_ctrl as ctrl;
pub use optctl_dyn as dynamics;
pub use optctl_sim as sim;

pub mod rng;
