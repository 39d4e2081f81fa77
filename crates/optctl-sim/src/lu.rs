//! Dense LU factorization with partial pivoting, PA = LU (Golub & Van Loan, "Matrix
//! Computations", Algorithm 3.4.1, outer-product form with row interchanges), in place on
//! a preallocated row-major n x n buffer, and the triangular solves. Allocation-free after
//! [`Lu::new`]: it factors the small Newton matrices of the implicit integrator on the
//! hot path.

/// An n x n matrix (row-major) and, after [`Lu::factor`], its LU factors and pivots.
#[derive(Debug, Clone)]
pub struct Lu {
    n: usize,
    a: Vec<f64>,
    piv: Vec<usize>,
}

impl Lu {
    /// Storage for an n x n matrix (zeros).
    pub fn new(n: usize) -> Self {
        Self {
            n,
            a: vec![0.0; n * n],
            piv: vec![0; n],
        }
    }

    /// Order n.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// The matrix, row-major (entry (i, j) at `i * n + j`), to be filled before
    /// [`Lu::factor`]; afterwards it holds L (unit lower, below the diagonal) and U.
    pub fn matrix_mut(&mut self) -> &mut [f64] {
        &mut self.a
    }

    /// Factors the matrix in place: at column k the row with the largest |a_ik|
    /// (i >= k) is swapped up, the multipliers l_ik = a_ik / a_kk are stored below the
    /// diagonal and the trailing block gets a_ij -= l_ik a_kj. Returns false (and leaves
    /// the factors unusable) when a pivot is zero or not finite.
    pub fn factor(&mut self) -> bool {
        let n = self.n;
        let a = &mut self.a;
        for k in 0..n {
            let mut p = k;
            let mut best = a[k * n + k].abs();
            for i in k + 1..n {
                let v = a[i * n + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            self.piv[k] = p;
            if !(best > 0.0 && best.is_finite()) {
                return false;
            }
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
            }
            let inv = 1.0 / a[k * n + k];
            for i in k + 1..n {
                let l = a[i * n + k] * inv;
                a[i * n + k] = l;
                if l != 0.0 {
                    for j in k + 1..n {
                        a[i * n + j] -= l * a[k * n + j];
                    }
                }
            }
        }
        true
    }

    /// Solves A x = b in place (b becomes x) with the factors of [`Lu::factor`]:
    /// the row interchanges, L y = P b forward, U x = y backward.
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        let a = &self.a;
        for k in 0..n {
            b.swap(k, self.piv[k]);
        }
        for i in 0..n {
            let mut s = b[i];
            for j in 0..i {
                s -= a[i * n + j] * b[j];
            }
            b[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for j in i + 1..n {
                s -= a[i * n + j] * b[j];
            }
            b[i] = s / a[i * n + i];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Lu;

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        // a_11 = 0 forces a row swap; A x = b with x = (1, 2, 3).
        let m = [0.0, 2.0, 1.0, 1.0, 1.0, 1.0, 4.0, -1.0, 2.0];
        let x = [1.0, 2.0, 3.0];
        let mut b = [0.0; 3];
        for i in 0..3 {
            b[i] = (0..3).map(|j| m[i * 3 + j] * x[j]).sum();
        }
        let mut lu = Lu::new(3);
        lu.matrix_mut().copy_from_slice(&m);
        assert!(lu.factor());
        lu.solve(&mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14, "{b:?}");
        }
    }

    #[test]
    fn reports_a_singular_matrix() {
        let mut lu = Lu::new(2);
        lu.matrix_mut().copy_from_slice(&[1.0, 2.0, 2.0, 4.0]);
        assert!(!lu.factor());
    }
}
