//! The random states of the benches: seeded (the same states in every run), q uniform
//! within the joint limits (or [-pi, pi] where a joint has none), velocities and
//! accelerations uniform in [-2, 2], as the Pinocchio baseline in
//! ../shared/bench/pinocchio does.

use optctl_core::rng::{Lcg64, Rng64};
use optctl_dyn::Model;

/// Number of distinct states visited in turn.
pub const NSTATES: usize = 1000;

/// The generator of the bench states.
pub fn rng() -> Lcg64 {
    Lcg64::new(12345)
}

/// A configuration q uniform within the joint limits.
pub fn positions(model: &Model, rng: &mut Lcg64) -> Vec<f64> {
    (0..model.dof())
        .map(|i| {
            let l = model.limits(i);
            if l.lower.is_finite() && l.upper.is_finite() && l.upper > l.lower {
                rng.uniform(l.lower, l.upper)
            } else {
                rng.uniform(-std::f64::consts::PI, std::f64::consts::PI)
            }
        })
        .collect()
}

/// A velocity or acceleration uniform in [-2, 2]^n.
pub fn rates(n: usize, rng: &mut Lcg64) -> Vec<f64> {
    rng.vector(n, -2.0, 2.0)
}
