//! The `[weights]` section: Q (2n x 2n), R (n x n) and the optional cross weight S
//! (n x 2n) of eqs (16), (29), and the design of Theorem 1 / eqs (29)-(32) from them.

use nalgebra::{DMatrix, DVector};
use optctl_core::{Design, design_from_rates, synthesize};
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

/// The two-rate design `[weights] design = { lambda_q = .., lambda_z = .. }`
/// ([`optctl_core::weight_design`]): Q = lambda_z diag(M0, lambda_q^2 M0),
/// R = (lambda_z M0)^-1 with M0 = M(initial.q) of the controller's model.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RateSpec {
    /// Rate of q~ on the surface z1 = 0 \[1/s\].
    pub lambda_q: f64,
    /// Rate of z1 at q0 \[1/s\] (default 5 lambda_q, capped for `integrator.control_rate`).
    #[serde(default)]
    pub lambda_z: Option<f64>,
}

/// Weights Q (2n x 2n), R (n x n), optional S (n x 2n) of eqs (16), (29), or the
/// two-rate design in their place.
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Weights {
    /// Q of L (16) / (29), weighting the error state x~ = (qdot~, q~) (2n x 2n).
    #[serde(rename = "Q", default)]
    pub q: Option<MatrixSpec>,
    /// R of L (16) / (29), weighting the control u (n x n).
    #[serde(rename = "R", default)]
    pub r: Option<MatrixSpec>,
    /// Cross weight S of (29) (n rows of 2n values); absent means S = 0, the case (16).
    #[serde(rename = "S", default)]
    pub s: Option<Vec<Vec<f64>>>,
    /// Q and R from two rates (instead of `Q`, `R`).
    #[serde(default)]
    pub design: Option<RateSpec>,
}

/// Q (2n x 2n), R (n x n) and the optional S (n x 2n).
pub type WeightMatrices = (DMatrix<f64>, DMatrix<f64>, Option<DMatrix<f64>>);

impl Weights {
    /// Q, R and S for `n` joints; `m0` = M(q0) of the controller's model and the
    /// controller rate are used by `design` only. Errors name the key.
    pub fn matrices(
        &self,
        n: usize,
        m0: impl FnOnce() -> DMatrix<f64>,
        control_rate: Option<f64>,
    ) -> Result<WeightMatrices, SpecError> {
        let bad = |reason: String| SpecError::new("", reason);
        let (q, r) = match (&self.design, &self.q, &self.r) {
            (Some(d), None, None) => {
                if self.s.is_some() {
                    return Err(SpecError::new(
                        "weights.S",
                        "not with weights.design (S = 0)",
                    ));
                }
                let rd = design_from_rates(&m0(), d.lambda_q, d.lambda_z, control_rate)
                    .map_err(|e| SpecError::new("weights.design", e.to_string()))?;
                (rd.q, rd.r)
            }
            (Some(_), _, _) => {
                return Err(SpecError::new(
                    "weights.design",
                    "replaces Q and R: give either design or Q and R",
                ));
            }
            (None, Some(q), Some(r)) => (
                q.to_matrix(2 * n, "weights.Q").map_err(bad)?,
                r.to_matrix(n, "weights.R").map_err(bad)?,
            ),
            (None, q, _) => {
                let missing = if q.is_none() { "Q" } else { "R" };
                return Err(SpecError::new(
                    format!("weights.{missing}"),
                    "missing: give Q and R, or design = { lambda_q = .., lambda_z = .. }",
                ));
            }
        };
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
        Ok((q, r, s))
    }

    /// The design for `n` joints (Theorem 1; eqs 29-32 with S), see
    /// [`Weights::matrices`]. Errors name the key relative to the scenario
    /// (`weights.Q`, `weights`).
    pub fn design(
        &self,
        n: usize,
        m0: impl FnOnce() -> DMatrix<f64>,
        control_rate: Option<f64>,
    ) -> Result<Design, SpecError> {
        let (q, r, s) = self.matrices(n, m0, control_rate)?;
        synthesize(&q, &r, s.as_ref()).map_err(|e| SpecError::new("weights", e.to_string()))
    }
}
