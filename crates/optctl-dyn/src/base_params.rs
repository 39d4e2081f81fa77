//! Base (identifiable) inertial parameters: the independent combinations `beta = B theta`
//! of the parameters that the dynamics actually depend on, from the standard regressors
//! stacked at random states, by QR factorization with column pivoting
//! (Gautier 1990, "Numerical calculation of the base inertial parameters of robots";
//! Businger-Golub pivoting, Golub and Van Loan Alg. 5.4.1).
//!
//! With the stacked regressor `W` (`N n x p`), `W P = Q [R11 R12; 0 R22]` with
//! `|R22|` negligible: the first `r` pivoted columns are independent, and the others are
//! `W_d = W_i K` with `K = R11^-1 R12`. Hence `W theta = W_i (theta_i + K theta_d)`:
//! `beta = theta_i + K theta_d`, and the reduced regressor `Y_b = Y P[:, ..r]` (the
//! independent columns of `Y`) satisfies `Y theta = Y_b beta` at every state.
//!
//! Rank decision: `|R_kk| > rel_tol |R_00|` (default `rel_tol = 1e-8`, far above the
//! rounding level `~1e-15` of structurally dependent columns and below the smallest
//! genuine pivots of the fixtures; [`BaseParameters::gap`] reports the margin).

use crate::dynamics::LinearInParameters;
use nalgebra::DMatrix;

/// Sampling and tolerance of [`BaseParameters::identify`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseParamOptions {
    /// Number of random states N.
    pub samples: usize,
    /// Seed of the state generator.
    pub seed: u64,
    /// Relative rank tolerance on `|R_kk| / |R_00|`.
    pub rel_tol: f64,
    /// Joint velocities and accelerations are uniform in `[-scale, scale]`; positions in
    /// `[-pi, pi]`.
    pub scale: f64,
}

impl Default for BaseParamOptions {
    fn default() -> Self {
        BaseParamOptions {
            samples: 50,
            seed: 0x5eed_0ba5_e000_0001,
            rel_tol: 1e-8,
            scale: 2.0,
        }
    }
}

/// Why base parameters could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BaseParamError {
    /// The stacked regressor has no rows or no columns.
    #[error("the stacked regressor is empty ({rows} x {cols})")]
    Empty {
        /// Rows.
        rows: usize,
        /// Columns.
        cols: usize,
    },
    /// The stacked regressor contains NaN or infinity.
    #[error("the stacked regressor has a non-finite entry at row {row}, column {col}")]
    NonFinite {
        /// Row.
        row: usize,
        /// Column.
        col: usize,
    },
    /// The rank tolerance is not a positive finite number below 1.
    #[error("rank tolerance {0} must be in (0, 1)")]
    BadTolerance(f64),
}

/// Householder QR with column pivoting (largest remaining column norm first, norms
/// recomputed exactly at every step): returns the permutation and the `min(m, p) x p`
/// upper-trapezoidal `R` of `A P = Q R` (Golub and Van Loan, Alg. 5.4.1).
pub fn qr_column_pivoting(a: &DMatrix<f64>) -> (Vec<usize>, DMatrix<f64>) {
    let (m, p) = a.shape();
    let mut w = a.clone();
    let mut perm: Vec<usize> = (0..p).collect();
    let steps = m.min(p);
    for k in 0..steps {
        // Pivot: the column of largest norm in rows k..m.
        let mut best = k;
        let mut best_norm = -1.0;
        for j in k..p {
            let s: f64 = (k..m).map(|r| w[(r, j)] * w[(r, j)]).sum();
            if s > best_norm {
                best_norm = s;
                best = j;
            }
        }
        if best != k {
            w.swap_columns(k, best);
            perm.swap(k, best);
        }
        let norm = best_norm.max(0.0).sqrt();
        if norm == 0.0 {
            continue;
        }
        // Householder vector v (stored in w[k.., k]) with H x = -sign(x0) |x| e0.
        let x0 = w[(k, k)];
        let alpha = if x0 >= 0.0 { -norm } else { norm };
        let v0 = x0 - alpha;
        w[(k, k)] = v0;
        let vnorm2: f64 = (k..m).map(|r| w[(r, k)] * w[(r, k)]).sum();
        if vnorm2 > 0.0 {
            for j in k + 1..p {
                let d: f64 = (k..m).map(|r| w[(r, k)] * w[(r, j)]).sum();
                let f = 2.0 * d / vnorm2;
                for r in k..m {
                    let vr = w[(r, k)];
                    w[(r, j)] -= f * vr;
                }
            }
        }
        w[(k, k)] = alpha;
        for r in k + 1..m {
            w[(r, k)] = 0.0;
        }
    }
    let r = DMatrix::from_fn(steps, p, |i, j| if j >= i { w[(i, j)] } else { 0.0 });
    (perm, r)
}

/// The base parameters of a parameterization: rank, independent columns and the map
/// `theta -> beta` (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParameters {
    /// Number of base parameters r (the numerical rank of the stacked regressor).
    pub rank: usize,
    /// Number of parameters p.
    pub num_params: usize,
    /// The relative rank tolerance used.
    pub rel_tol: f64,
    /// The independent columns (pivot order): `beta_j` is attached to `independent[j]`.
    pub independent: Vec<usize>,
    /// The remaining columns, in pivot order.
    pub dependent: Vec<usize>,
    /// `|R_kk|` in pivot order (length `min(rows, p)`).
    pub pivots: Vec<f64>,
    /// `K = R11^-1 R12` (`r x (p - r)`): column `d` of `Y` is `Y_b K[:, d]`.
    pub combination: DMatrix<f64>,
}

impl BaseParameters {
    /// Base parameters of a stacked regressor `w` (`rows x p`) with the relative rank
    /// tolerance `rel_tol`.
    pub fn from_stacked(w: &DMatrix<f64>, rel_tol: f64) -> Result<Self, BaseParamError> {
        let (m, p) = w.shape();
        if m == 0 || p == 0 {
            return Err(BaseParamError::Empty { rows: m, cols: p });
        }
        if !(rel_tol > 0.0 && rel_tol < 1.0) {
            return Err(BaseParamError::BadTolerance(rel_tol));
        }
        if let Some(idx) = w.iter().position(|x| !x.is_finite()) {
            return Err(BaseParamError::NonFinite {
                row: idx % m,
                col: idx / m,
            });
        }
        let (perm, r) = qr_column_pivoting(w);
        let pivots: Vec<f64> = (0..r.nrows()).map(|k| r[(k, k)].abs()).collect();
        let top = pivots.first().copied().unwrap_or(0.0);
        let rank = pivots
            .iter()
            .position(|&d| !(d > rel_tol * top))
            .unwrap_or(pivots.len());
        // K = R11^-1 R12 by back substitution.
        let nd = p - rank;
        let mut k = DMatrix::zeros(rank, nd);
        for c in 0..nd {
            for i in (0..rank).rev() {
                let mut s = r[(i, rank + c)];
                for j in i + 1..rank {
                    s -= r[(i, j)] * k[(j, c)];
                }
                k[(i, c)] = s / r[(i, i)];
            }
        }
        Ok(BaseParameters {
            rank,
            num_params: p,
            rel_tol,
            independent: perm[..rank].to_vec(),
            dependent: perm[rank..].to_vec(),
            pivots,
            combination: k,
        })
    }

    /// Base parameters of `model` from its standard regressor at `opts.samples` random
    /// states (positions uniform in `[-pi, pi]`, velocities and accelerations in
    /// `[-opts.scale, opts.scale]`).
    pub fn identify<D: LinearInParameters + ?Sized>(
        model: &mut D,
        opts: &BaseParamOptions,
    ) -> Result<Self, BaseParamError> {
        let w = stacked_regressor(model, opts);
        BaseParameters::from_stacked(&w, opts.rel_tol)
    }

    /// `(smallest kept, largest dropped)` pivot relative to `|R_00|` (the dropped one is 0
    /// at full rank): the distance of the rank decision from the tolerance.
    pub fn gap(&self) -> (f64, f64) {
        let top = self.pivots.first().copied().unwrap_or(0.0);
        let rel = |d: f64| if top > 0.0 { d / top } else { 0.0 };
        let kept = self
            .rank
            .checked_sub(1)
            .map_or(0.0, |k| rel(self.pivots[k]));
        let dropped = self.pivots.get(self.rank).map_or(0.0, |&d| rel(d));
        (kept, dropped)
    }

    /// The `r x p` matrix `B` of `beta = B theta`.
    pub fn beta_map(&self) -> DMatrix<f64> {
        let mut b = DMatrix::zeros(self.rank, self.num_params);
        for (j, &c) in self.independent.iter().enumerate() {
            b[(j, c)] = 1.0;
        }
        for (d, &c) in self.dependent.iter().enumerate() {
            for j in 0..self.rank {
                b[(j, c)] = self.combination[(j, d)];
            }
        }
        b
    }

    /// `beta = theta_i + K theta_d` for a parameter vector of length p.
    pub fn beta(&self, theta: &[f64]) -> Vec<f64> {
        (0..self.rank)
            .map(|j| {
                let mut s = theta[self.independent[j]];
                for (d, &c) in self.dependent.iter().enumerate() {
                    s += self.combination[(j, d)] * theta[c];
                }
                s
            })
            .collect()
    }

    /// The reduced regressor `Y_b` (`n x r`, the independent columns of `y`, `n x p`), with
    /// `Y theta = Y_b beta`. No allocation.
    pub fn reduce(&self, y: &DMatrix<f64>, yb: &mut DMatrix<f64>) {
        assert!(
            y.ncols() == self.num_params && yb.nrows() == y.nrows() && yb.ncols() == self.rank,
            "reduce: y is {}x{}, yb {}x{}, expected p = {}, r = {}",
            y.nrows(),
            y.ncols(),
            yb.nrows(),
            yb.ncols(),
            self.num_params,
            self.rank
        );
        for (j, &c) in self.independent.iter().enumerate() {
            yb.set_column(j, &y.column(c));
        }
    }

    /// Each base parameter as text, `name_i + k1 name_d1 + ...`, leaving out coefficients
    /// below `drop` in magnitude.
    pub fn describe(&self, names: &[String], drop: f64) -> Vec<String> {
        (0..self.rank)
            .map(|j| {
                let mut s = names[self.independent[j]].clone();
                for (d, &c) in self.dependent.iter().enumerate() {
                    let k = self.combination[(j, d)];
                    if k.abs() > drop {
                        let sign = if k < 0.0 { '-' } else { '+' };
                        s.push_str(&format!(" {sign} {:.6} {}", k.abs(), names[c]));
                    }
                }
                s
            })
            .collect()
    }
}

/// The standard regressors of `model` at `opts.samples` random states stacked into a
/// `(samples n) x p` matrix (the states of [`BaseParameters::identify`]).
pub fn stacked_regressor<D: LinearInParameters + ?Sized>(
    model: &mut D,
    opts: &BaseParamOptions,
) -> DMatrix<f64> {
    let (n, p) = (model.dof(), model.num_params());
    let mut state = opts.seed | 1;
    let mut uniform = move |lo: f64, hi: f64| {
        // xorshift64*
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        let x = state.wrapping_mul(0x2545_f491_4f6c_dd1d);
        lo + (hi - lo) * ((x >> 11) as f64 / (1u64 << 53) as f64)
    };
    let mut w = DMatrix::zeros(opts.samples * n, p);
    let mut y = DMatrix::zeros(n, p);
    let pi = std::f64::consts::PI;
    for s in 0..opts.samples {
        let q: Vec<f64> = (0..n).map(|_| uniform(-pi, pi)).collect();
        let qd: Vec<f64> = (0..n).map(|_| uniform(-opts.scale, opts.scale)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| uniform(-opts.scale, opts.scale)).collect();
        model.regressor_standard(&q, &qd, &qdd, &mut y);
        w.view_mut((s * n, 0), (n, p)).copy_from(&y);
    }
    w
}
