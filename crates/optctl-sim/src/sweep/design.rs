//! The design of a sweep: the varied values of every run. Grid: the Cartesian product of
//! the `values` lists (the last entry fastest). Random: run i draws entry j from the stream
//! of [`run_seed`]`(seed, i)`, u uniform in [0, 1) mapped by the inverse distribution
//! function. Latin hypercube (McKay, Beckman & Conover 1979): entry j's N draws are
//! `u_i = (pi_j(i) + v_ij) / N` with pi_j a random permutation (Fisher-Yates on the stream
//! of entry j) and v_ij uniform, then mapped the same way; a `values` list is picked at
//! `floor(u * len)`. The inverse normal distribution function is Acklam's rational
//! approximation (relative error below 1.2e-9).

use optctl_core::rng::{Rng64, SplitMix64};

use super::spec::{Sampling, Source, Sweep};

/// The seed of run `index`'s random stream: SplitMix64 of the sweep seed, run index mixed
/// in, so that a run draws the same numbers whichever worker or shard runs it.
pub fn run_seed(seed: u64, index: u64) -> u64 {
    let mut a = SplitMix64::new(seed);
    let s = a.next_u64();
    SplitMix64::new(s ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03)).next_u64()
}

/// The number of runs (perturbed scenarios) of `sweep`.
pub fn run_count(sweep: &Sweep) -> usize {
    match sweep.sampling {
        Sampling::Grid => sweep
            .vary
            .iter()
            .map(|v| match &v.source {
                Source::Values(x) => x.len(),
                _ => 1,
            })
            .product(),
        _ => sweep.samples,
    }
}

/// The varied values of every run, run by run (one value per `[[vary]]` entry).
pub fn design(sweep: &Sweep) -> Vec<Vec<toml::Value>> {
    let n = run_count(sweep);
    match sweep.sampling {
        Sampling::Grid => (0..n).map(|i| grid_point(sweep, i)).collect(),
        Sampling::Random => (0..n)
            .map(|i| {
                let mut rng = SplitMix64::new(run_seed(sweep.seed, i as u64) ^ 0x5eed);
                sweep
                    .vary
                    .iter()
                    .map(|v| map_unit(&v.source, rng.unit()))
                    .collect()
            })
            .collect(),
        Sampling::LatinHypercube => {
            let columns: Vec<Vec<toml::Value>> = sweep
                .vary
                .iter()
                .enumerate()
                .map(|(j, v)| {
                    let mut rng = SplitMix64::new(run_seed(sweep.seed, u64::MAX - j as u64));
                    let mut perm: Vec<usize> = (0..n).collect();
                    for i in (1..n).rev() {
                        perm.swap(i, rng.below(i + 1));
                    }
                    perm.iter()
                        .map(|&p| map_unit(&v.source, (p as f64 + rng.unit()) / n as f64))
                        .collect()
                })
                .collect();
            (0..n)
                .map(|i| columns.iter().map(|c| c[i].clone()).collect())
                .collect()
        }
    }
}

fn grid_point(sweep: &Sweep, mut i: usize) -> Vec<toml::Value> {
    let mut out = vec![toml::Value::Float(0.0); sweep.vary.len()];
    for (j, v) in sweep.vary.iter().enumerate().rev() {
        if let Source::Values(x) = &v.source {
            out[j] = x[i % x.len()].clone();
            i /= x.len();
        }
    }
    out
}

/// u in [0, 1) through the inverse distribution function of `source`.
pub fn map_unit(source: &Source, u: f64) -> toml::Value {
    let f = match *source {
        Source::Values(ref x) => {
            let k = ((u * x.len() as f64) as usize).min(x.len() - 1);
            return x[k].clone();
        }
        Source::Uniform(a, b) => a + (b - a) * u,
        Source::Normal(mu, s) => mu + s * inverse_normal_cdf(u),
        Source::Lognormal(mu, s) => (mu + s * inverse_normal_cdf(u)).exp(),
    };
    toml::Value::Float(f)
}

/// The standard normal quantile Phi^-1(p) (p clamped into (0, 1)).
pub fn inverse_normal_cdf(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969683028665376e1,
        2.209460984245205e2,
        -2.759285104469687e2,
        1.38357751867269e2,
        -3.066479806614716e1,
        2.506628277459239,
    ];
    const B: [f64; 5] = [
        -5.447609879822406e1,
        1.615858368580409e2,
        -1.556989798598866e2,
        6.680131188771972e1,
        -1.328068155288572e1,
    ];
    const C: [f64; 6] = [
        -7.784894002430293e-3,
        -3.223964580411365e-1,
        -2.400758277161838,
        -2.549732539343734,
        4.374664141464968,
        2.938163982698783,
    ];
    const D: [f64; 4] = [
        7.784695709041462e-3,
        3.224671290700398e-1,
        2.445134137142996,
        3.754408661907416,
    ];
    let p = p.clamp(1e-300, 1.0 - f64::EPSILON / 2.0);
    let lo = 0.02425;
    if p < lo {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else if p <= 1.0 - lo {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        let q = (-2.0 * (1.0 - p).ln()).sqrt();
        -(((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    }
}
