//! Synthesize the optimal design of Johansson (1990) for the paper's weights
//! (Q = 100 I, R = 0.02 I on a two-joint arm) and print T11, T12, K and the residual of
//! eq (22).
//!
//!     cargo run -p optctl-core --example synthesize

use nalgebra::DMatrix;
use optctl_core::synthesize;

fn main() -> Result<(), optctl_core::SynthError> {
    let n = 2;
    let q = DMatrix::identity(2 * n, 2 * n) * 100.0;
    let r = DMatrix::identity(n, n) * 0.02;
    let design = synthesize(&q, &r, None)?;
    println!("T11 = {}", design.t11);
    println!("T12 = {}", design.t12);
    println!("K = {}", design.k);
    println!("residual of (22) = {:.3e}", design.residual);
    // The paper's example: T11 = T12 = sqrt(2) I, K = 100 I.
    let err = (&design.k - DMatrix::identity(n, n) * 100.0).abs().max();
    println!("|K - 100 I|_max = {err:.3e}");
    Ok(())
}
