//! The interface the integrators work on: `x' = f(t, x)`.

use crate::error::SimError;

/// An ODE system `x' = f(t, x)` of fixed dimension.
pub trait OdeSystem {
    /// Dimension of x.
    fn dim(&self) -> usize;
    /// Writes f(t, x) into `dx`. Allocation-free in every implementation here.
    fn deriv(&mut self, t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), SimError>;
}
