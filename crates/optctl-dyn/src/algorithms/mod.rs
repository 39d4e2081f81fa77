//! The rigid-body algorithms, one per file, each generic over the [`Scalar`](crate::Scalar)
//! (except the Cholesky-based forward dynamics, which is `f64`). Every function takes the
//! immutable [`Model`](crate::Model) and a [`Data`](crate::Data) workspace built for it,
//! writes its result into the workspace and returns a reference to it; none allocates.
//!
//! Slices have length `model.dof()`; a wrong length is a programming error and panics.

// Index loops over bodies read like the recursions they implement.
#![allow(clippy::needless_range_loop)]

pub mod bias;
pub mod coriolis;
pub mod crba;
pub mod energy;
pub mod forward;
pub mod gravity;
pub mod kinematics;
pub mod mdot;
pub mod rnea;

pub use bias::bias;
pub use coriolis::coriolis_matrix;
pub use crba::crba;
pub use energy::{kinetic_energy, potential_energy};
pub use forward::{NotPositiveDefinite, forward_dynamics};
pub use gravity::gravity;
pub use kinematics::forward_kinematics;
pub use mdot::mass_matrix_derivative;
pub use rnea::rnea;

#[inline(always)]
pub(crate) fn check_len<T>(name: &str, s: &[T], n: usize) {
    assert!(
        s.len() == n,
        "{name} has length {}, the model has {n} joints",
        s.len()
    );
}
