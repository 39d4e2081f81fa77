//! optctl-ctrl
