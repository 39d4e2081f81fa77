//! The `[weights]` section: Q (2n x 2n), R (n x n) and the optional cross weight S
//! (n x 2n) of eqs (16), (29), and the design of Theorem 1 / eqs (29)-(32) from them.

use nalgebra::{DMatrix, DVector};
use optctl_core::{Design, synthesize};
use serde::Deserialize;

use crate::error::SpecError;

/// A matrix written as a number (times I), a diagonal, or rows.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum MatrixSpec {
    /// `s`: the matrix s I.
    Scalar(f64),
    /// `[d1, .., dn]`: diag(d1, .., dn).
    Diagonal(Vec<f64>),
    /// `[[..], ..]`: the rows of a full matrix.
    Rows(Vec<Vec<f64>>),
}

impl MatrixSpec {
    /// The n x n matrix, or an error naming `what`.
    pub fn to_matrix(&self, n: usize, what: &str) -> Result<DMatrix<f64>, String> {
        match self {
            MatrixSpec::Scalar(s) => Ok(DMatrix::identity(n, n) * *s),
            MatrixSpec::Diagonal(d) if d.len() == n => {
                Ok(DMatrix::from_diagonal(&DVector::from_column_slice(d)))
            }
            MatrixSpec::Diagonal(d) => Err(format!(
                "{what}: a diagonal of {} values, expected {n}",
                d.len()
            )),
            MatrixSpec::Rows(rows) => {
                if rows.len() != n || rows.iter().any(|r| r.len() != n) {
                    return Err(format!("{what}: expected {n} rows of {n} values"));
                }
                Ok(DMatrix::from_fn(n, n, |i, j| rows[i][j]))
            }
        }
    }
}

/// Weights Q (2n x 2n), R (n x n), optional S (n x 2n) of eqs (16), (29).
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Weights {
    /// Q of L (16) / (29), weighting the error state x~ = (qdot~, q~) (2n x 2n).
    #[serde(rename = "Q")]
    pub q: MatrixSpec,
    /// R of L (16) / (29), weighting the control u (n x n).
    #[serde(rename = "R")]
    pub r: MatrixSpec,
    /// Cross weight S of (29) (n rows of 2n values); absent means S = 0, the case (16).
    #[serde(rename = "S", default)]
    pub s: Option<Vec<Vec<f64>>>,
}

impl Weights {
    /// The design for `n` joints (Theorem 1; eqs 29-32 with S). Errors name the key
    /// relative to the scenario (`weights.Q`, `weights`).
    pub fn design(&self, n: usize) -> Result<Design, SpecError> {
        let bad = |reason: String| SpecError::new("", reason);
        let q = self.q.to_matrix(2 * n, "weights.Q").map_err(bad)?;
        let r = self.r.to_matrix(n, "weights.R").map_err(bad)?;
        let s = match &self.s {
            None => None,
            Some(rows) => {
                if rows.len() != n || rows.iter().any(|row| row.len() != 2 * n) {
                    return Err(SpecError::new(
                        "weights.S",
                        format!("expected {n} rows of {} values", 2 * n),
                    ));
                }
                Some(DMatrix::from_fn(n, 2 * n, |i, j| rows[i][j]))
            }
        };
        synthesize(&q, &r, s.as_ref()).map_err(|e| SpecError::new("weights", e.to_string()))
    }
}
