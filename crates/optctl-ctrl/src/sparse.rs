//! Constant design matrices by their nonzero entries, multiplied in the order of a dense
//! product: a structured design (diagonal `Q`, `K`, `K_theta`, `T1 = [t11 I, T12]` with a
//! diagonal `T12`) costs its nonzeros only and gives the dense product's value (each
//! entry summed over ascending columns; the skipped products are exact zeros, which add
//! nothing but, at most, the sign of a zero sum).

use nalgebra::DMatrix;

/// A matrix by its nonzero entries, row by row with ascending columns.
#[derive(Debug, Clone)]
pub(crate) struct Sparse {
    /// Entries of row `i` are `start[i]..start[i + 1]`.
    start: Vec<usize>,
    /// (column, value) of each entry.
    entries: Vec<(usize, f64)>,
}

impl Sparse {
    pub(crate) fn new(a: &DMatrix<f64>) -> Self {
        let mut sp = Sparse {
            start: vec![0],
            entries: Vec::new(),
        };
        for i in 0..a.nrows() {
            for j in 0..a.ncols() {
                if a[(i, j)] != 0.0 {
                    sp.entries.push((j, a[(i, j)]));
                }
            }
            sp.start.push(sp.entries.len());
        }
        sp
    }

    /// The entries of row `i`.
    #[inline(always)]
    fn row(&self, i: usize) -> &[(usize, f64)] {
        &self.entries[self.start[i]..self.start[i + 1]]
    }

    /// `acc - sum_j A_ij x_j`, subtracting over ascending `j` (the dense loop
    /// `for j { acc -= a[i][j] * x[j] }` without its zero terms).
    #[inline(always)]
    pub(crate) fn row_sub(&self, i: usize, mut acc: f64, x: &[f64]) -> f64 {
        for &(j, a) in self.row(i) {
            acc -= a * x[j];
        }
        acc
    }

    /// Row `i` of `A x`: `sum_j A_ij x_j` accumulated from `+0` over ascending `j`.
    #[inline(always)]
    pub(crate) fn row_dot(&self, i: usize, x: &[f64]) -> f64 {
        let mut acc = 0.0;
        for &(j, a) in self.row(i) {
            acc += a * x[j];
        }
        acc
    }

    /// `y = alpha A x` (`alpha` is 1 or -1 at the call sites, so the scaling is exact).
    #[inline(always)]
    pub(crate) fn mul(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
        for (yi, w) in y.iter_mut().zip(self.start.windows(2)) {
            let mut acc = 0.0;
            for &(j, a) in &self.entries[w[0]..w[1]] {
                acc += a * x[j];
            }
            *yi = alpha * acc;
        }
    }

    /// `x' A x`, summed over the rows in order (`x' (A x)` with `A x` as [`Sparse::mul`]).
    #[inline(always)]
    pub(crate) fn quadratic(&self, x: &[f64]) -> f64 {
        let mut acc = 0.0;
        for (i, xi) in x.iter().enumerate() {
            acc += xi * self.row_dot(i, x);
        }
        acc
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use optctl_core::rng::{Rng64, SplitMix64};

    /// With zeros in the matrix, the products equal the dense loops bit for bit.
    #[test]
    fn products_equal_the_dense_loops() {
        let mut rng = SplitMix64::new(17);
        for n in [1, 3, 7] {
            let a = DMatrix::from_fn(n, n, |i, j| {
                if (i + 2 * j) % 3 == 0 {
                    0.0
                } else {
                    rng.uniform(-2.0, 2.0)
                }
            });
            let sp = Sparse::new(&a);
            let x = rng.vector(n, -3.0, 3.0);
            let mut y = vec![0.0; n];
            sp.mul(-1.0, &x, &mut y);
            let mut quad = 0.0;
            for i in 0..n {
                let mut dot = 0.0;
                let mut sub = 1.5;
                for j in 0..n {
                    dot += a[(i, j)] * x[j];
                    sub -= a[(i, j)] * x[j];
                }
                assert_eq!(sp.row_dot(i, &x).to_bits(), dot.to_bits());
                assert_eq!(sp.row_sub(i, 1.5, &x).to_bits(), sub.to_bits());
                assert_eq!(y[i].to_bits(), (-dot).to_bits());
                quad += x[i] * dot;
            }
            assert_eq!(sp.quadratic(&x).to_bits(), quad.to_bits());
        }
    }
}
