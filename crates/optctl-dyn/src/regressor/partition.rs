//! The split of a regressor into the unknown and the known parameters of eq (47).

use nalgebra::DMatrix;

/// Why a [`ParamPartition`] cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PartitionError {
    /// A column index is not below the number of parameters.
    #[error("parameter index {index} is out of range (the model has {num_params} parameters)")]
    OutOfRange {
        /// The offending index.
        index: usize,
        /// The number of parameters p.
        num_params: usize,
    },
    /// A column index appears twice.
    #[error("parameter index {0} is listed twice")]
    Duplicate(usize),
    /// A known parameter value is NaN or infinite.
    #[error("known parameter {index} has the non-finite value {value}")]
    NonFinite {
        /// Its index.
        index: usize,
        /// Its value.
        value: f64,
    },
}

/// The partition `Y theta = psi theta_u + psi0` of eq (47) of Johansson (1990): `psi` is
/// the columns of `Y` for the unknown parameters (in the order given), `psi0 = Y_k
/// theta_k` the known columns times their known values.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamPartition {
    num_params: usize,
    unknown: Vec<usize>,
    known: Vec<usize>,
    known_values: Vec<f64>,
}

impl ParamPartition {
    /// The partition of the parameters `theta` (the model's values; those at `unknown`
    /// are ignored) with the unknown column indices `unknown`.
    pub fn new(theta: &[f64], unknown: &[usize]) -> Result<Self, PartitionError> {
        let p = theta.len();
        let mut is_unknown = vec![false; p];
        for &i in unknown {
            if i >= p {
                return Err(PartitionError::OutOfRange {
                    index: i,
                    num_params: p,
                });
            }
            if is_unknown[i] {
                return Err(PartitionError::Duplicate(i));
            }
            is_unknown[i] = true;
        }
        let known: Vec<usize> = (0..p).filter(|&i| !is_unknown[i]).collect();
        if let Some(&i) = known.iter().find(|&&i| !theta[i].is_finite()) {
            return Err(PartitionError::NonFinite {
                index: i,
                value: theta[i],
            });
        }
        Ok(ParamPartition {
            num_params: p,
            unknown: unknown.to_vec(),
            known_values: known.iter().map(|&i| theta[i]).collect(),
            known,
        })
    }

    /// Number of parameters p of the full vector.
    pub fn num_params(&self) -> usize {
        self.num_params
    }
    /// The unknown column indices (the order of `theta_u` and of `psi`'s columns).
    pub fn unknown(&self) -> &[usize] {
        &self.unknown
    }
    /// The known column indices, increasing.
    pub fn known(&self) -> &[usize] {
        &self.known
    }
    /// The known values, aligned with [`ParamPartition::known`].
    pub fn known_values(&self) -> &[f64] {
        &self.known_values
    }

    /// `psi` (`n x unknown().len()`) and `psi0` (length n) from a regressor `y`
    /// (`n x p`), without allocating. Panics on mismatched shapes (programming errors).
    pub fn split(&self, y: &DMatrix<f64>, psi: &mut DMatrix<f64>, psi0: &mut [f64]) {
        let n = y.nrows();
        assert!(
            y.ncols() == self.num_params
                && psi.nrows() == n
                && psi.ncols() == self.unknown.len()
                && psi0.len() == n,
            "partition shapes: y {}x{}, psi {}x{}, psi0 {} (p = {}, unknown {})",
            y.nrows(),
            y.ncols(),
            psi.nrows(),
            psi.ncols(),
            psi0.len(),
            self.num_params,
            self.unknown.len()
        );
        for (c, &j) in self.unknown.iter().enumerate() {
            psi.set_column(c, &y.column(j));
        }
        psi0.fill(0.0);
        for (&j, &v) in self.known.iter().zip(&self.known_values) {
            if v != 0.0 {
                for (r, out) in psi0.iter_mut().enumerate() {
                    *out += y[(r, j)] * v;
                }
            }
        }
    }

    /// The full parameter vector with `theta_u` at the unknown indices and the known
    /// values elsewhere (`theta_u.len()` must equal `unknown().len()`).
    pub fn assemble(&self, theta_u: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; self.num_params];
        for (&j, &v) in self.unknown.iter().zip(theta_u) {
            out[j] = v;
        }
        for (&j, &v) in self.known.iter().zip(&self.known_values) {
            out[j] = v;
        }
        out
    }
}
