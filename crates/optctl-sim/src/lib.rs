//! optctl-sim: closed-loop simulation of the optimal (36)/(37) and adaptive (48)-(49)
//! laws of Johansson (IEEE TAC 1990): fixed-step RK4, adaptive Dormand-Prince 5(4) with
//! dense output, implicit Radau IIA for stiff loops and automatic switching between them, sampled-data (zero-order hold) mode, torque limits, logging and output.
//!
//! Features: `plot` (default) writes the SVG/PNG figures with plotters and an embedded font
//! (DejaVu Sans, license in `assets/fonts/`); without it a run writes CSV and JSON only.
#![warn(missing_docs)]

pub mod auto;
pub mod closed_loop;
pub mod diagnosis;
pub mod dopri5;
pub mod error;
pub mod friction;
pub mod lu;
pub mod ode;
pub mod output;
pub mod perturb;
#[cfg(feature = "plot")]
pub mod plot;
pub mod radau5;
pub mod rk4;
pub mod run_dir;
pub mod run_info;
#[cfg(feature = "plot")]
pub mod run_plots;
pub mod scenario;
pub mod simulate;
pub mod stepper;
pub mod stiffness;
pub mod sweep;

pub use closed_loop::{ClosedLoop, Plant, PlantModel};
pub use diagnosis::Warning;
pub use dopri5::{Dopri5, StepStats, Tolerances};
pub use error::{SimError, SpecError};
pub use ode::OdeSystem;
pub use radau5::Radau5;
pub use rk4::Rk4;
pub use scenario::{
    AdaptiveSetup, BuiltModel, ControllerSpec, ModelSpec, Models, PAPER_FIG3, PAPER_FIG4, PerJoint,
    Prepared, ReferenceSpec, Scenario,
};
pub use simulate::{
    Integrator, LogRow, Progress, RunEnd, SimOptions, SimResult, Summary, integrate, simulate,
};
pub use stepper::{Adaptive, AdaptiveMethod, IntegratorReport};
