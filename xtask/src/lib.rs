//! `cargo xtask verify`: reproduces Figures 3 and 4 of Johansson (IEEE TAC 1990), checks
//! every claim of its example numerically, and writes the report.

pub mod baselines;
pub mod claims;
pub mod figures;
pub mod report;
pub mod runs;
pub mod snapshots;
