//! optctl-core: the dense offline math of R. Johansson, "Quadratic Optimization of Motion
//! Coordination and Control" (IEEE TAC 1990).
//!
//! - [`synthesize`]: T0 = [[T11, T12], [0, I]] and K solving the algebraic matrix equation
//!   (22), or (32) with a cross weight S, for every Q > 0, R > 0. K is the stabilizing
//!   solution of a continuous algebraic Riccati equation ([`care`]); see `docs/math.md`.
//! - [`synthesize_literal`]: Theorem 1, eq (25), as printed, with its residual.
//! - [`residual_22`]: the residual of (22)/(32) for any T11, T12, K.
//! - [`lyapunov_v`], [`lagrangian`]: V of eq (28) and L of eqs (16)/(29).
//!
//! Matrices are nalgebra `DMatrix<f64>`; the factorizations run on faer. Nothing here
//! panics on user data: bad input is a [`SynthError`].

#![warn(missing_docs)]

pub mod care;
mod dense;
pub mod error;
pub mod factor;
pub mod literal;
pub mod lyapunov;
pub mod rates;
pub mod residual;
// Seeded generators for reproducible test and benchmark inputs (not part of the math API).
#[doc(hidden)]
pub mod rng;
pub mod synthesis;
pub mod validate;
pub mod value;
pub mod weight_design;

pub use care::{CareSolution, CareStart, solve_care};
pub use error::SynthError;
pub use literal::synthesize_literal;
pub use rates::{LoopRates, loop_rates};
pub use residual::{residual_22, residual_matrix};
pub use synthesis::{Design, Method, R1Choice, synthesize};
pub use value::{lagrangian, lyapunov_v};
pub use weight_design::{RateDesign, RateDesignError, design_from_rates, surface_rates};
