//! `sin` and `cos` of one joint angle together, the only transcendental work of the
//! algorithms. For `f64` a branch-free kernel computes both (about half the time of
//! `f64::sin` plus `f64::cos`, within 1 ulp of them); other scalars use `Scalar::sin` and
//! `Scalar::cos`.
//!
//! Kernel: `x = k pi/2 + r` with `k = round(2x/pi)` and `|r| <= pi/4`, `r` computed by
//! Cody-Waite reduction with `pi/2` split in three parts (the first two of 33 bits, so
//! `k * part` is exact for `|k| < 2^20`); then the Taylor polynomials of `sin r` (to
//! `r^15`) and `cos r` (to `r^16`), whose truncation errors are below `5e-17` on
//! `|r| <= pi/4`, and the quadrant of `k`. Arguments with `|x| >= 2^19` (or not finite)
//! fall back to `f64::sin` and `f64::cos`. [`sin_cos_into`] fills whole joint vectors, so
//! that the independent evaluations pipeline (or vectorize) ahead of the recursions.

use crate::scalar::Scalar;

/// `(sin q, cos q)` for any scalar ([`Scalar::sin_and_cos`]: the kernel for `f64`).
#[inline(always)]
pub fn sin_cos<T: Scalar>(q: T) -> (T, T) {
    q.sin_and_cos()
}

const PIO2_1: f64 = 1.570_796_326_734_125_6; // first 33 bits of pi/2
const PIO2_2: f64 = 6.077_100_506_303_966e-11; // next 33 bits
const PIO2_3: f64 = 2.022_266_248_795_950_6e-21; // the rest, rounded
const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52: x + ROUND - ROUND rounds to an integer

/// Arguments at least this large (or NaN) take the `f64::sin` / `f64::cos` path.
const KERNEL_LIMIT: f64 = 524_288.0;

/// `(sin x, cos x)` for `f64`.
#[inline(always)]
pub fn sin_cos_f64(x: f64) -> (f64, f64) {
    if x.abs() < KERNEL_LIMIT {
        kernel(x)
    } else {
        (x.sin(), x.cos())
    }
}

/// Fills `sin[i], cos[i]` with the sine and cosine of `q[i]`: a loop over the branch-free
/// kernel (which the compiler can vectorize), then a fix-up of huge or non-finite angles.
/// (Other scalars: [`Scalar::sin_cos_slice`].)
#[inline]
pub fn sin_cos_into(q: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    let n = q.len().min(sin.len()).min(cos.len());
    let (q, sin, cos) = (&q[..n], &mut sin[..n], &mut cos[..n]);
    for i in 0..n {
        let (s, c) = kernel(q[i]);
        sin[i] = s;
        cos[i] = c;
    }
    for i in 0..n {
        let x = q[i];
        if !(x.abs() < KERNEL_LIMIT) {
            sin[i] = x.sin();
            cos[i] = x.cos();
        }
    }
}

/// The kernel, valid for `|x| < 2^19`.
#[inline(always)]
fn kernel(x: f64) -> (f64, f64) {
    // kr = 1.5 2^52 + k exactly, so k mod 4 is in the low mantissa bits of kr.
    let kr = x * std::f64::consts::FRAC_2_PI + ROUND;
    let k = kr - ROUND;
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let z = r * r;
    const S: [f64; 7] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
    ];
    const C: [f64; 8] = [
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
        -1.0 / 6_402_373_705_728_000.0,
    ];
    // Estrin's scheme: short dependency chains.
    let z2 = z * z;
    let z4 = z2 * z2;
    let ps = (S[0] + z * S[1]) + z2 * (S[2] + z * S[3]) + z4 * ((S[4] + z * S[5]) + z2 * S[6]);
    let pc = (C[0] + z * C[1])
        + z2 * (C[2] + z * C[3])
        + z4 * ((C[4] + z * C[5]) + z2 * (C[6] + z * C[7]));
    let s = r + r * z * ps;
    let c = 1.0 - 0.5 * z + z2 * pc;
    // Quadrant k mod 4: (s, c), (c, -s), (-s, -c), (-c, s), without branches.
    let k = kr.to_bits();
    let (a, b) = if k & 1 == 0 { (s, c) } else { (c, s) };
    let a = if k & 2 == 0 { a } else { -a };
    let b = if (k + 1) & 2 == 0 { b } else { -b };
    (a, b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_libm_within_about_one_ulp() {
        let mut worst: f64 = 0.0;
        let mut x = -40.0;
        while x < 40.0 {
            let (s, c) = sin_cos_f64(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
            x += 1.234_567e-4;
        }
        assert!(worst <= 2.5e-16, "max abs error {worst:e}");
        for x in [1e-300, -1e-10, 1e-5, 3.0e5, -5.0e5, 524_287.9] {
            let (s, c) = sin_cos_f64(x);
            assert!(
                (s - x.sin()).abs() <= 4e-16 && (c - x.cos()).abs() <= 4e-16,
                "{x}: {s} {c}"
            );
        }
        for x in [524_288.0, 1e6, -1e12, 1e300] {
            assert_eq!(sin_cos_f64(x), (x.sin(), x.cos()));
        }
        assert_eq!(sin_cos_f64(0.0), (0.0, 1.0));
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos_f64(x);
            assert!(s.is_nan() && c.is_nan());
        }
    }

    #[test]
    fn other_scalars_use_their_own_functions() {
        let d = crate::dual::Dual::new(0.4, 1.0);
        let (s, c) = sin_cos(d);
        assert_eq!(s, d.sin());
        assert_eq!(c, d.cos());
        let q = [d, crate::dual::Dual::new(-2.0, 0.5)];
        let (mut sv, mut cv) = ([d; 2], [d; 2]);
        Scalar::sin_cos_slice(&q, &mut sv, &mut cv, |_| true);
        assert_eq!(sv, [q[0].sin(), q[1].sin()]);
        assert_eq!(cv, [q[0].cos(), q[1].cos()]);
    }

    #[test]
    fn slices_match_scalars() {
        let q = [0.3, -7.0, 1e6, f64::NAN, 2.5, -1e-9, 600_000.0, 3.0];
        let (mut s, mut c) = ([0.0; 8], [0.0; 8]);
        sin_cos_into(&q, &mut s, &mut c);
        for i in 0..8 {
            let (a, b) = sin_cos_f64(q[i]);
            assert!(
                a.to_bits() == s[i].to_bits() && b.to_bits() == c[i].to_bits(),
                "{}",
                q[i]
            );
        }
    }
}
