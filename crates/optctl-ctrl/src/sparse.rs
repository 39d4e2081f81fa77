//! Constant design matrices by their nonzero entries, multiplied in the order of a dense
//! product: a structured design (diagonal `Q`, `K`, `K_theta`, `T1 = [t11 I, T12]` with a
//! diagonal `T12`) costs its nonzeros only and gives the dense product's value (each
//! entry summed over ascending columns; the skipped products are exact zeros, which add
//! nothing but, at most, the sign of a zero sum).
//!
//! A matrix whose row `i` holds exactly the columns `i + o_1 < i + o_2 < ...` for one
//! list of offsets `o_k` (a diagonal matrix: `o = [0]`; `[t11 I, T12]` with a diagonal
//! `T12`: `o = [0, n]`) is also kept by those diagonals, so that a product runs one
//! contiguous loop per diagonal over all rows, without column indices or bounds checks.
//! Each row's sum takes the same operations in the same order as by its entries (start at
//! `+0`, add the products over ascending columns), so both forms give the same bits.

use nalgebra::DMatrix;

/// `sized!(n => expr)` evaluates `expr` with `n` rebound to a literal when it is 1 to 8
/// (the joint counts of arms), else to its run-time value: the inlined loops of `expr`
/// over slices cut to `n` then have a constant trip count, which the compiler unrolls
/// (one copy of `expr` per size; the operations and their order are the same in each).
macro_rules! sized {
    ($n:ident => $e:expr) => {
        sized!(@ $n => $e; 1 2 3 4 5 6 7 8)
    };
    (@ $n:ident => $e:expr; $($k:literal)*) => {
        match $n {
            $($k => {
                let $n = $k;
                $e
            })*
            _ => $e,
        }
    };
}
pub(crate) use sized;

/// A matrix by its nonzero entries, row by row with ascending columns.
#[derive(Debug, Clone)]
pub(crate) struct Sparse {
    /// Entries of row `i` are `start[i]..start[i + 1]`.
    start: Vec<usize>,
    /// (column, value) of each entry.
    entries: Vec<(usize, f64)>,
    /// The same entries by diagonals, when every row has one entry on each of them.
    diagonals: Option<Diagonals>,
}

/// The entries of a matrix whose row `i` holds exactly the columns `i + offsets[k]`:
/// `values[k * nrows + i]` is the entry at `(i, i + offsets[k])`.
#[derive(Debug, Clone)]
struct Diagonals {
    nrows: usize,
    /// Ascending column offsets (at least one).
    offsets: Vec<usize>,
    values: Vec<f64>,
}

impl Diagonals {
    /// The diagonal form of the entries `(start, entries)` of a matrix with `ncols`
    /// columns, if there is one.
    fn of(start: &[usize], entries: &[(usize, f64)], ncols: usize) -> Option<Self> {
        let nrows = start.len() - 1;
        let first = &entries[start[0]..start[1.min(nrows)]];
        if nrows == 0 || first.is_empty() {
            return None;
        }
        let offsets: Vec<usize> = first.iter().map(|&(j, _)| j).collect();
        let mut values = vec![0.0; offsets.len() * nrows];
        for i in 0..nrows {
            let row = &entries[start[i]..start[i + 1]];
            if row.len() != offsets.len() {
                return None;
            }
            for (k, (&(j, a), &o)) in row.iter().zip(&offsets).enumerate() {
                if j != i + o {
                    return None;
                }
                values[k * nrows + i] = a;
            }
        }
        // Every column reached must exist (the last row's last entry is the largest).
        (nrows - 1 + offsets[offsets.len() - 1] < ncols).then_some(Self {
            nrows,
            offsets,
            values,
        })
    }

    /// `y = alpha A x` (`y` of length `nrows`), one diagonal at a time over all rows:
    /// row i's sum starts at `+0` and adds the diagonals' products in ascending order,
    /// then is scaled by `alpha` (a pass the compiler drops for a literal `alpha = 1`).
    #[inline(always)]
    fn mul(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
        let n = y.len();
        for (k, &o) in self.offsets.iter().enumerate() {
            let (d, x) = (&self.values[k * n..k * n + n], &x[o..o + n]);
            if k == 0 {
                for i in 0..n {
                    y[i] = 0.0 + d[i] * x[i];
                }
            } else {
                for i in 0..n {
                    y[i] += d[i] * x[i];
                }
            }
        }
        for yi in y {
            *yi *= alpha;
        }
    }
}

impl Sparse {
    pub(crate) fn new(a: &DMatrix<f64>) -> Self {
        let (mut start, mut entries) = (vec![0], Vec::new());
        for i in 0..a.nrows() {
            for j in 0..a.ncols() {
                if a[(i, j)] != 0.0 {
                    entries.push((j, a[(i, j)]));
                }
            }
            start.push(entries.len());
        }
        let diagonals = Diagonals::of(&start, &entries, a.ncols());
        Sparse {
            start,
            entries,
            diagonals,
        }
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
        if let Some(d) = &self.diagonals {
            if let [o] = d.offsets.as_slice() {
                // One diagonal: the row's only entry is `values[i]`, at column `i + o`.
                return acc - d.values[i] * x[i + o];
            }
        }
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
        if let Some(d) = &self.diagonals {
            if y.len() == d.nrows {
                return d.mul(alpha, x, y);
            }
        }
        self.mul_by_entries(alpha, x, y);
    }

    /// [`Sparse::mul`] by the entries, row by row (kept out of line: the diagonal form
    /// is the one inlined into the sized loops).
    #[inline(never)]
    fn mul_by_entries(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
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
        if let Some(d) = &self.diagonals {
            if let ([o], true) = (d.offsets.as_slice(), x.len() == d.nrows) {
                // One diagonal: row i of `A x` is `+0 + a_i x_(i + o)`.
                let n = x.len();
                let (a, x, xo) = (&d.values[..n], &x[..n], &x[*o..*o + n]);
                for i in 0..n {
                    acc += x[i] * (0.0 + a[i] * xo[i]);
                }
                return acc;
            }
        }
        self.quadratic_by_entries(x)
    }

    /// [`Sparse::quadratic`] by the entries, row by row (out of line).
    #[inline(never)]
    fn quadratic_by_entries(&self, x: &[f64]) -> f64 {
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

    /// The products of `sp` equal the dense loops over `a` bit for bit (`quadratic` for a
    /// square `a`).
    fn assert_dense_loops(a: &DMatrix<f64>, sp: &Sparse, x: &[f64]) {
        let (nr, nc) = a.shape();
        let mut y = vec![0.0; nr];
        sp.mul(-1.0, x, &mut y);
        let mut quad = 0.0;
        for i in 0..nr {
            let mut dot = 0.0;
            let mut sub = 1.5;
            for j in 0..nc {
                dot += a[(i, j)] * x[j];
                sub -= a[(i, j)] * x[j];
            }
            assert_eq!(sp.row_dot(i, x).to_bits(), dot.to_bits());
            assert_eq!(sp.row_sub(i, 1.5, x).to_bits(), sub.to_bits());
            assert_eq!(y[i].to_bits(), (-dot).to_bits());
            quad += x[i] * dot;
        }
        if nr == nc {
            assert_eq!(sp.quadratic(x).to_bits(), quad.to_bits());
        }
    }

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
            assert!(sp.diagonals.is_none());
            let x = rng.vector(n, -3.0, 3.0);
            assert_dense_loops(&a, &sp, &x);
        }
    }

    /// The same bits, or both NaN (whose sign and payload the hardware picks by operand
    /// order, which the compiler may swap; they are not values).
    fn same(a: f64, b: f64) -> bool {
        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
    }

    /// Matrices with full diagonals (`Q`, `K` diagonal; `[t11 I, T12]` with a diagonal
    /// `T12`; a band) take the diagonal form, whose products equal the dense loops and,
    /// including the sign of zero sums and non-finite entries, the products by entries.
    #[test]
    fn diagonal_form_equals_the_entries() {
        let mut rng = SplitMix64::new(23);
        for n in [1, 2, 3, 7, 10] {
            let diag = DMatrix::from_fn(
                n,
                n,
                |i, j| {
                    if i == j { rng.uniform(-2.0, 2.0) } else { 0.0 }
                },
            );
            let t1 = DMatrix::from_fn(n, 2 * n, |i, j| {
                if j == i || j == i + n {
                    rng.uniform(-2.0, 2.0)
                } else {
                    0.0
                }
            });
            let band = DMatrix::from_fn(n, n + 2, |i, j| {
                if j == i + 1 || j == i + 2 {
                    rng.uniform(-2.0, 2.0)
                } else {
                    0.0
                }
            });
            for (a, offsets) in [(diag, vec![0]), (t1, vec![0, n]), (band, vec![1, 2])] {
                let sp = Sparse::new(&a);
                let d = sp.diagonals.as_ref().expect("a diagonal form");
                assert_eq!(d.offsets, offsets);
                let by_entries = Sparse {
                    diagonals: None,
                    ..sp.clone()
                };
                let x = rng.vector(a.ncols(), -3.0, 3.0);
                assert_dense_loops(&a, &sp, &x);
                // Zeros of either sign, and infinities, in x: the same bits both ways.
                let specials = [0.0, -0.0, f64::INFINITY, f64::NAN];
                let x: Vec<f64> = (0..a.ncols())
                    .map(|j| specials[(j + n) % 4] * if j % 3 == 0 { 1.0 } else { -1.0 })
                    .collect();
                for x in [x.clone(), x.iter().map(|v| -v).collect()] {
                    let (mut y, mut z) = (vec![0.0; n], vec![0.0; n]);
                    for alpha in [1.0, -1.0] {
                        sp.mul(alpha, &x, &mut y);
                        by_entries.mul(alpha, &x, &mut z);
                        for (y, z) in y.iter().zip(&z) {
                            assert!(same(*y, *z), "{y} vs {z}");
                        }
                    }
                    if a.is_square() {
                        let (q, r) = (sp.quadratic(&x), by_entries.quadratic(&x));
                        assert!(same(q, r), "{q} vs {r}");
                    }
                    for (i, acc) in (0..n).zip([0.0, -0.0, 1.5, f64::INFINITY].iter().cycle()) {
                        let (y, z) = (sp.row_sub(i, *acc, &x), by_entries.row_sub(i, *acc, &x));
                        assert!(same(y, z), "{y} vs {z}");
                    }
                }
            }
        }
    }

    /// A row that misses an entry of a diagonal, or an entry past the last column,
    /// keeps the products by entries.
    #[test]
    fn no_diagonal_form_without_full_diagonals() {
        let mut a = DMatrix::from_fn(4, 8, |i, j| if j == i || j == i + 4 { 1.5 } else { 0.0 });
        assert!(Sparse::new(&a).diagonals.is_some());
        a[(2, 6)] = 0.0;
        assert!(Sparse::new(&a).diagonals.is_none());
        let lower = DMatrix::from_fn(3, 3, |i, j| if j + 1 == i || i == j { 2.0 } else { 0.0 });
        assert!(Sparse::new(&lower).diagonals.is_none());
        assert!(Sparse::new(&DMatrix::zeros(3, 3)).diagonals.is_none());
    }
}
