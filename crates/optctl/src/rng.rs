//! Small seeded random number generators for reproducible inputs (the states `optctl
//! bench` times, the states of the tests): [`SplitMix64`] (Steele, Lea and Flood, "Fast
//! splittable pseudorandom number generators", OOPSLA 2014) and the MMIX LCG [`Lcg64`],
//! with the number mappings of [`Rng64`]. The same generators serve the tests and benches
//! of every optctl crate. Not for cryptography.

pub use optctl_core::rng::{Lcg64, Rng64, SplitMix64};
