//! Robustness sweeps: many perturbed closed loops of one base scenario, under several
//! laws, run in parallel and reduced to one row of metrics each ([`Engine`]); the file
//! format ([`Sweep`]), the design ([`design`]), the metrics ([`metrics`]), the table and
//! its statistics ([`table`]), the throughput benchmark ([`mod@bench`]).

pub mod bench;
pub mod design;
pub mod engine;
pub mod metrics;
#[cfg(feature = "plot")]
pub mod plots;
pub mod spec;
pub mod table;

pub use engine::{Engine, RunRow};
pub use metrics::{Metrics, TRACE_POINTS};
pub use spec::{Keep, Sampling, Sweep};
