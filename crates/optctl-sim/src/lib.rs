//! optctl-sim
