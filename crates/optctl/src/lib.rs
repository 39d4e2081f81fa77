//! optctl: facade over the layers.
pub use optctl_core as core;
pub use optctl_ctrl as ctrl;
pub use optctl_dyn as dynamics;
pub use optctl_sim as sim;

pub mod rng;
