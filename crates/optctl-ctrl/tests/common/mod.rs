//! Helpers shared by the law tests: the paper's design and seeded random weights.

use nalgebra::DMatrix;
use optctl_core::rng::{Lcg64, Rng64};
use optctl_core::{Design, synthesize};

/// The paper's design for the two-link example: Q = 100 I, R = 0.02 I (T11 = T12 =
/// sqrt(2) I, K = 100 I).
pub fn paper_design() -> Design {
    synthesize(
        &(DMatrix::identity(4, 4) * 100.0),
        &(DMatrix::identity(2, 2) * 0.02),
        None,
    )
    .unwrap()
}

/// A random symmetric positive definite n x n matrix `coupling A A' + c I`, with A
/// uniform in [-1, 1) and c in [0.5, 1.5).
pub fn spd(rng: &mut Lcg64, n: usize, coupling: f64) -> DMatrix<f64> {
    let a = DMatrix::from_fn(n, n, |_, _| rng.uniform(-1.0, 1.0));
    &a * a.transpose() * coupling + DMatrix::identity(n, n) * (0.5 + rng.uniform(-1.0, 1.0).abs())
}
