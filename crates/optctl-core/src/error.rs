//! Errors of the synthesis of T0 and K (Theorem 1, eqs 24-25, and the remark, eqs 29-32).

use thiserror::Error;

/// Why a design could not be synthesized. Every variant names the matrix (or equation)
/// concerned and the reason, so that a message can be shown to a user as it is.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SynthError {
    /// A matrix has the wrong shape (Q must be 2n x 2n, R n x n, S n x 2n; eqs 16, 29).
    #[error("{matrix} has wrong dimensions: expected {expected}, got {rows}x{cols}")]
    Dimensions {
        /// Name of the matrix.
        matrix: String,
        /// The shape that was expected, e.g. "2x2 (n x n with n = 2)".
        expected: String,
        /// Rows of the matrix given.
        rows: usize,
        /// Columns of the matrix given.
        cols: usize,
    },
    /// A matrix holds NaN or an infinity.
    #[error("{matrix} has a non-finite entry {value} at row {row}, column {col} (0-based)")]
    NonFinite {
        /// Name of the matrix.
        matrix: String,
        /// Row of the first non-finite entry (0-based).
        row: usize,
        /// Column of the first non-finite entry (0-based).
        col: usize,
        /// The entry.
        value: f64,
    },
    /// The design is not finite although the weights are: Q and R are too large or too small
    /// in magnitude for double precision.
    #[error(
        "{what} is not finite: the weights are too large or too small in magnitude (largest |entry| of Q {q_max:e}, of R {r_max:e}); rescale Q and R"
    )]
    NonFiniteDesign {
        /// The quantity that is not finite (T11, T12, K, the gain or the residual).
        what: String,
        /// Largest |entry| of Q.
        q_max: f64,
        /// Largest |entry| of R.
        r_max: f64,
    },
    /// A weight that must be symmetric (Q = Q', R = R' of eq 24) is not, within the tolerance.
    #[error(
        "{matrix} is not symmetric: max |a_ij - a_ji| = {max_asymmetry:.3e} exceeds the tolerance {tolerance:.3e} (1e-10 times the largest |entry|)"
    )]
    NotSymmetric {
        /// Name of the matrix.
        matrix: String,
        /// Largest |a_ij - a_ji|.
        max_asymmetry: f64,
        /// The tolerance it was compared with.
        tolerance: f64,
    },
    /// A matrix that must be positive definite (Q > 0, R > 0 of eq 24, or K > 0 of eq 25)
    /// is not: its Cholesky factorization failed.
    #[error("{matrix} is not positive definite: smallest eigenvalue {min_eigenvalue:.6e}")]
    NotPositiveDefinite {
        /// Name of the matrix.
        matrix: String,
        /// Smallest eigenvalue of its symmetric part (NaN if it could not be computed).
        min_eigenvalue: f64,
    },
    /// The cross-term condition Q - S'R^-1 S > 0 of eq (30) fails.
    #[error(
        "Q - S'R^-1 S (eq 30) is not positive definite: smallest eigenvalue {min_eigenvalue:.6e}; the cross weight S is too large for Q and R"
    )]
    CrossTermNotPositive {
        /// Smallest eigenvalue of Q - S'R^-1 S.
        min_eigenvalue: f64,
    },
    /// T11 is singular, so T0 of eq (12) is not invertible and V of eq (28) not positive
    /// definite. With Q - S'R^-1 S > 0 this can only happen through rounding, near the
    /// boundary of that condition.
    #[error(
        "T11 = R1'Q1 - S1 (eq 32) is singular: smallest singular value {min_singular_value:.3e} is below 1e-12 times the scale {scale:.3e} of R1'Q1, so T0 of eq (12) is not invertible"
    )]
    SingularT11 {
        /// Smallest singular value of T11.
        min_singular_value: f64,
        /// Scale it is compared with: max of ||T11||_2 and ||R1'Q1||_F.
        scale: f64,
    },
    /// The Riccati equation A'K + KA - K G K + Sc = 0 (blocks of eq 22) was not solved.
    #[error(
        "the Riccati equation for K (A'K + KA - K G K + Sc = 0, from eq 22) failed to converge: {reason} (after {iterations} iterations, relative residual {relative_residual:.3e})"
    )]
    CareNotConverged {
        /// What went wrong.
        reason: String,
        /// Iterations spent (sign function plus Newton).
        iterations: usize,
        /// Relative residual reached, see [`crate::care::CareSolution::relative_residual`].
        relative_residual: f64,
    },
}
