//! Small seeded pseudo-random number generators for reproducible inputs: the states that
//! `optctl bench` times and the random states of the tests and benches of every optctl
//! crate. Not for cryptography, and not part of the math API.
//!
//! Two generators, both behind [`Rng64`] (which maps the 64 bits to numbers):
//!
//! - [`SplitMix64`] (Steele, Lea and Flood, "Fast splittable pseudorandom number
//!   generators", OOPSLA 2014; Vigna's `splitmix64.c`): the default;
//! - [`Lcg64`], the 64-bit linear congruential generator of Knuth's MMIX
//!   (`s = 6364136223846793005 s + 1442695040888963407`, output the state), kept because
//!   tests with committed numbers were written on its sequence.

/// A source of 64 random bits and the numbers made from them. Every mapping takes the
/// top 53 bits as a fraction `u` in `[0, 1)` ([`Rng64::unit`]).
pub trait Rng64 {
    /// The next 64 random bits.
    fn next_u64(&mut self) -> u64;

    /// Uniform in `[0, 1)`: the top 53 bits over `2^53`.
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`: `lo + (hi - lo) u`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform in `[-amp, amp)` as `amp (2u - 1)` (for `amp = 1`, or a power of two, the
    /// same number as `uniform(-amp, amp)`).
    fn symmetric(&mut self, amp: f64) -> f64 {
        amp * (self.unit() * 2.0 - 1.0)
    }

    /// Log-uniform in `[lo, hi)`: `exp(uniform(ln lo, ln hi))`.
    fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.uniform(lo.ln(), hi.ln()).exp()
    }

    /// An index below `n` (`n > 0`), from all 64 bits.
    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// `n` draws of [`Rng64::uniform`]`(lo, hi)`.
    fn vector(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }

    /// `n` draws of [`Rng64::symmetric`]`(amp)`.
    fn symmetric_vector(&mut self, n: usize, amp: f64) -> Vec<f64> {
        (0..n).map(|_| self.symmetric(amp)).collect()
    }
}

/// SplitMix64: state `s`; each draw adds the golden-ratio increment `0x9E3779B97F4A7C15`
/// to `s` and returns `mix(s)`, a bijective avalanche of xor-shifts and multiplications.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// The generator with the given seed (any value, 0 included).
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
}

impl Rng64 for SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

/// The 64-bit LCG of Knuth's MMIX: `s = 6364136223846793005 s + 1442695040888963407`
/// (mod 2^64), each draw the new state. Its low bits are weak, so [`Rng64::below`] takes
/// the top 31 bits.
#[derive(Debug, Clone)]
pub struct Lcg64(u64);

impl Lcg64 {
    /// The generator with the given seed (the state before the first draw).
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
}

impl Rng64 for Lcg64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() >> 33) as usize % n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_matches_the_reference_sequence() {
        // The first outputs of the reference implementation (Vigna's splitmix64.c) from
        // state 0.
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(r.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(r.next_u64(), 0x06C4_5D18_8009_454F);
    }

    #[test]
    fn lcg_is_the_mmix_recurrence() {
        let mut r = Lcg64::new(1);
        assert_eq!(r.next_u64(), 6364136223846793005 + 1442695040888963407);
        // From state 0 the first draw is the increment, the second A c + c (mod 2^64).
        let mut r = Lcg64::new(0);
        assert_eq!(r.next_u64(), 1442695040888963407);
        assert_eq!(
            r.next_u64(),
            1442695040888963407u64
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407)
        );
    }

    #[test]
    fn mappings_stay_in_range_and_fill_it() {
        let mut s = SplitMix64::new(12345);
        let mut l = Lcg64::new(12345);
        let gens: [&mut dyn Rng64; 2] = [&mut s, &mut l];
        for r in gens {
            let v = r.vector(10_000, -2.0, 2.0);
            assert!(v.iter().all(|x| (-2.0..2.0).contains(x)));
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            assert!(mean.abs() < 0.05, "mean {mean}");
            assert!(v.iter().any(|&x| x < -1.9) && v.iter().any(|&x| x > 1.9));
            let w: Vec<f64> = (0..1000).map(|_| r.symmetric(3.0)).collect();
            assert!(w.iter().all(|x| (-3.0..3.0).contains(x)));
            let g: Vec<f64> = (0..1000).map(|_| r.log_uniform(1e-3, 1e3)).collect();
            assert!(g.iter().all(|x| (1e-3..1e3 * (1.0 + 1e-12)).contains(x)));
            // Half of a log-uniform sample on [1e-3, 1e3) lies below 1.
            let below_one = g.iter().filter(|&&x| x < 1.0).count();
            assert!((400..600).contains(&below_one), "{below_one}");
            let mut seen = [false; 7];
            for _ in 0..1000 {
                seen[r.below(7)] = true;
            }
            assert!(seen.iter().all(|&b| b));
        }
    }

    #[test]
    fn symmetric_with_unit_or_power_of_two_amplitude_is_uniform() {
        // amp (2u - 1) and -amp + 2 amp u are the same number when 2 amp u is exact.
        let (mut a, mut b) = (Lcg64::new(99), Lcg64::new(99));
        for _ in 0..1000 {
            assert_eq!(a.symmetric(1.0).to_bits(), b.uniform(-1.0, 1.0).to_bits());
            assert_eq!(a.symmetric(2.0).to_bits(), b.uniform(-2.0, 2.0).to_bits());
        }
    }
}
