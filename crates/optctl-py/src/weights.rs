//! Weight arguments (`Q`, `R`, `S`, `K_theta`) as a scenario writes them: a number (times
//! the identity of the size the context gives), a 1-D diagonal, or a 2-D matrix.

use nalgebra::DMatrix;
use optctl_sim::scenario::MatrixSpec;
use pyo3::prelude::*;

use crate::arrays::{Arg, shape_text};

/// A weight as given.
#[derive(Clone, Debug, PartialEq)]
pub enum Weight {
    /// `s`: the matrix `s I`.
    Scalar(f64),
    /// `[d1, .., dn]`: `diag(d1, .., dn)`.
    Diagonal(Vec<f64>),
    /// A full matrix.
    Matrix(DMatrix<f64>),
}

impl Weight {
    /// Reads `obj` (a number, a 1-D or a 2-D array or sequence). The error is the reason.
    pub fn extract(obj: &Bound<'_, PyAny>, name: &'static str) -> Result<Self, String> {
        let a = Arg::extract(obj, name)?;
        if let Some(s) = a.scalar() {
            return Ok(Weight::Scalar(s));
        }
        let raw = a.raw();
        match a.shape() {
            [n] => {
                let mut v = vec![0.0; *n];
                // SAFETY: GIL held, the array lives in `a`; row 0 of a 1-D view.
                let d = unsafe { raw.row(0, &mut v) }.to_vec();
                Ok(Weight::Diagonal(d))
            }
            [r, c] => Ok(Weight::Matrix(DMatrix::from_fn(*r, *c, |i, j| {
                // SAFETY: GIL held, the array lives in `a`, `i < r`, `j < c`.
                unsafe { raw.at(i, j) }
            }))),
            s => Err(format!(
                "{name} has shape {}: expected a number, a diagonal (1-D) or a matrix (2-D)",
                shape_text(s)
            )),
        }
    }

    /// The size it fixes (`None` for a number).
    pub fn size(&self) -> Option<usize> {
        match self {
            Weight::Scalar(_) => None,
            Weight::Diagonal(d) => Some(d.len()),
            Weight::Matrix(m) => Some(m.nrows()),
        }
    }

    /// The `n x n` matrix: a number or a diagonal as a scenario's [`MatrixSpec`] builds it
    /// (the same error for a diagonal of the wrong length); a full matrix is passed as it
    /// is (the synthesis checks its size and names the matrix).
    pub fn to_matrix(&self, n: usize, name: &str) -> Result<DMatrix<f64>, String> {
        match self {
            Weight::Scalar(s) => MatrixSpec::Scalar(*s).to_matrix(n, name),
            Weight::Diagonal(d) => MatrixSpec::Diagonal(d.clone()).to_matrix(n, name),
            Weight::Matrix(m) => Ok(m.clone()),
        }
    }
}
