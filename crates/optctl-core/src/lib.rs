//! optctl-core
