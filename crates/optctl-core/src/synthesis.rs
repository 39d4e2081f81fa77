//! Synthesis of T0 and K for every Q > 0, R > 0 (Theorem 1 generalized; eqs 22-26 and,
//! with the cross weight S, eqs 29-32). The derivation is in `docs/math.md`.
//!
//! Steps of [`synthesize`]:
//! 1. Q1 = chol(Q11), upper triangular with Q1'Q1 = Q11 (eq 24).
//! 2. K = the stabilizing solution of the CARE
//!    A'K + KA - K Q11^-1 K + Sc = 0, A = -Q11^-1 Q12, Sc = Q22 - Q12' Q11^-1 Q12
//!    ([`crate::care::solve_care`]); it is symmetric positive definite.
//! 3. Q2 = Q1^-T (K + Q12), so that Q1'Q2 = K + Q12 and Q2'Q2 = Q22 (the blocks of eq 22).
//! 4. R1 with R1'R1 = R: R1 = t11 Q1^-T when R = t11^2 Q11^-1 (relative tolerance
//!    [`PROPORTIONAL_TOLERANCE`]), which makes T11 = t11 I exactly; otherwise
//!    R1 = chol(R), upper triangular. See [`R1Choice`].
//! 5. T11 = R1'Q1 - S1, T12 = R1'Q2 - S2 (S = [S1 S2], zero when absent), which makes
//!    S + B'T0 = R1'[Q1 Q2] and solves eq (32). T11 must be invertible.
//! 6. gain = R^-1 (S + B'T0), u* = -gain x~ (eqs 23/26/31), and the residual of (22)/(32).
//!
//! With S the factorization is of Q itself, not of Q - S'R^-1 S: eq (32) asks
//! W'R^-1W = Q + [[0, K], [K, 0]] for W = S + B'T0, which fixes W = R1'[Q1 Q2] with Q1, Q2
//! from Q. The condition Q - S'R^-1 S > 0 of eq (30) is checked (it makes the Lagrangian
//! (29) positive definite, hence dV/dt = -L1(x~, u*) < 0) but enters no formula.

use nalgebra::{DMatrix, DVector};

use crate::care::{CareSolution, solve_care};
use crate::dense::{exact_scalar_multiple_of_identity, symmetrize};
use crate::error::SynthError;
use crate::factor::{
    cholesky_upper, lu_solve, min_eigenvalue, singular_values, upper_triangular_inverse,
};
use crate::residual::residual_22;
use crate::validate;

/// Relative tolerance for detecting R = t11^2 Q11^-1 (the condition for T11 = t11 I,
/// DESIGN point 6): with P = R Q11 and c = trace(P)/n > 0 the test is
/// ||P - c I||_F <= `PROPORTIONAL_TOLERANCE` * c * sqrt(n), and then t11 = sqrt(c).
pub const PROPORTIONAL_TOLERANCE: f64 = 1e-10;

/// Smallest accepted ratio of the smallest singular value of T11 to the scale of R1'Q1
/// (invertibility of T0, eq 12).
pub const T11_RCOND_TOLERANCE: f64 = 1e-12;

/// Which construction produced a [`Design`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The general construction: K from the Riccati equation behind eq (22) (matrix sign
    /// function + Newton-Kleinman), Q2 = Q1^-T (K + Q12). Solves (22)/(32) for every
    /// Q > 0, R > 0.
    GeneralCare,
    /// Theorem 1 / eq (25) as printed: plain Cholesky factors of Q11, Q22 and R. Solves
    /// eq (22) only in special cases (e.g. diagonal Q); check [`Design::residual`].
    LiteralTheorem1,
}

impl Method {
    /// Short stable name: "general-care" or "literal-theorem-1".
    pub fn as_str(self) -> &'static str {
        match self {
            Method::GeneralCare => "general-care",
            Method::LiteralTheorem1 => "literal-theorem-1",
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Which factor R1 (R = R1'R1, eq 24) a [`Design`] uses. Any R1 with R1'R1 = R solves
/// eq (22); the choice changes T11, T12 (by the same left factor) but neither K nor the
/// surface dynamics -T11^-1 T12.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum R1Choice {
    /// R1 = chol(R), upper triangular.
    Cholesky,
    /// R1 = t11 Q1^-T, chosen when R = t11^2 Q11^-1 so that T11 = R1'Q1 = t11 I exactly.
    ScaledInverseQ1,
}

/// A synthesized design: T0 (eq 12), K (eq 28) and the optimal feedback (eqs 23/26/31).
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    /// Number of joints n.
    pub n: usize,
    /// T11 (eq 12, 25 or 32), n x n.
    pub t11: DMatrix<f64>,
    /// T12 (eq 12, 25 or 32), n x n.
    pub t12: DMatrix<f64>,
    /// The spring matrix K of V (eq 28), symmetric positive definite.
    pub k: DMatrix<f64>,
    /// The state weight Q of eq (16), symmetrized, 2n x 2n.
    pub q: DMatrix<f64>,
    /// The control weight R of eq (16), symmetrized.
    pub r: DMatrix<f64>,
    /// R^-1.
    pub r_inv: DMatrix<f64>,
    /// The cross weight S of eq (29), n x 2n, when given.
    pub s: Option<DMatrix<f64>>,
    /// Q1, upper triangular Cholesky factor of Q11 (eq 24).
    pub q1: DMatrix<f64>,
    /// Q2 (eq 24/25): Q1^-T (K + Q12) for [`Method::GeneralCare`], chol(Q22) for
    /// [`Method::LiteralTheorem1`].
    pub q2: DMatrix<f64>,
    /// The factor R1 with R1'R1 = R (eq 24).
    pub r1: DMatrix<f64>,
    /// How R1 was chosen.
    pub r1_choice: R1Choice,
    /// Feedback gain R^-1 (S + B'T0), n x 2n: u* = -gain x~ (eqs 23, 26, 31).
    pub gain: DMatrix<f64>,
    /// Frobenius norm of the left side of eq (22), or eq (32) with S. Near rounding level
    /// for [`Method::GeneralCare`]; large for [`Method::LiteralTheorem1`] on a general Q.
    pub residual: f64,
    /// Some(t11) when T11 = t11 I exactly (needed by the torque law (37) and the adaptive
    /// law (48)).
    pub scalar_t11: Option<f64>,
    /// The construction used.
    pub method: Method,
    /// Riccati solver report ([`Method::GeneralCare`] only).
    pub care: Option<CareSolution>,
}

impl Design {
    /// T0 = [[T11, T12], [0, I]] of eq (12), 2n x 2n.
    pub fn t0(&self) -> DMatrix<f64> {
        let n = self.n;
        let mut t0 = DMatrix::<f64>::identity(2 * n, 2 * n);
        t0.view_mut((0, 0), (n, n)).copy_from(&self.t11);
        t0.view_mut((0, n), (n, n)).copy_from(&self.t12);
        t0
    }

    /// B'T0 = T1 = [T11 T12] (eqs 12, 14), n x 2n: z1 = T1 x~.
    pub fn t1(&self) -> DMatrix<f64> {
        let n = self.n;
        let mut t1 = DMatrix::<f64>::zeros(n, 2 * n);
        t1.view_mut((0, 0), (n, n)).copy_from(&self.t11);
        t1.view_mut((0, n), (n, n)).copy_from(&self.t12);
        t1
    }

    /// The dynamics of q~ on the surface z1 = T11 qd~ + T12 q~ = 0 (eq 12):
    /// qd~ = -T11^-1 T12 q~. For [`Method::GeneralCare`] with S = 0 this is
    /// A - Q11^-1 K, Hurwitz. None if T11 is singular.
    pub fn surface_dynamics(&self) -> Option<DMatrix<f64>> {
        lu_solve(&self.t11, &self.t12).map(|m| -m)
    }

    /// The optimal control u* = -R^-1 (S + B'T0) x~ (eqs 23, 26, 31). None when
    /// `x_tilde` does not have 2n entries.
    pub fn optimal_control(&self, x_tilde: &[f64]) -> Option<DVector<f64>> {
        (x_tilde.len() == 2 * self.n).then(|| -(&self.gain * DVector::from_column_slice(x_tilde)))
    }
}

/// Validated inputs shared by [`synthesize`] and [`crate::literal::synthesize_literal`].
pub(crate) struct Weights {
    pub n: usize,
    pub q: DMatrix<f64>,
    pub r: DMatrix<f64>,
    pub s: Option<DMatrix<f64>>,
}

/// Check shapes, finiteness, symmetry and positivity of Q, R (eq 24) and S (eq 29), and
/// Q - S'R^-1 S > 0 (eq 30). Returns the symmetrized weights.
pub(crate) fn validate_weights(
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
) -> Result<Weights, SynthError> {
    let n = validate::state_dimension(q, "Q")?;
    validate::dimensions(r, "R", n, n, &format!("n x n with n = {n} from Q"))?;
    if let Some(s) = s {
        validate::dimensions(s, "S", n, 2 * n, &format!("n x 2n with n = {n} from Q"))?;
    }
    validate::finite(q, "Q")?;
    validate::finite(r, "R")?;
    if let Some(s) = s {
        validate::finite(s, "S")?;
    }
    validate::symmetric(q, "Q")?;
    validate::symmetric(r, "R")?;
    let q = symmetrize(q);
    let r = symmetrize(r);
    validate::positive_definite(&q, "Q")?;
    validate::positive_definite(&r, "R")?;
    if let Some(s) = s {
        let r1 = cholesky_upper(&r, "R")?;
        let v = lu_solve(&r1.transpose(), s).ok_or(SynthError::CrossTermNotPositive {
            min_eigenvalue: f64::NAN,
        })?;
        let q_eff = symmetrize(&(&q - v.transpose() * v));
        if cholesky_upper(&q_eff, "Q - S'R^-1 S").is_err() {
            return Err(SynthError::CrossTermNotPositive {
                min_eigenvalue: min_eigenvalue(&q_eff),
            });
        }
    }
    Ok(Weights {
        n,
        q,
        r,
        s: s.cloned(),
    })
}

/// The blocks (Q11, Q12, Q22) of Q.
pub(crate) fn blocks(q: &DMatrix<f64>, n: usize) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    (
        q.view((0, 0), (n, n)).into_owned(),
        q.view((0, n), (n, n)).into_owned(),
        q.view((n, n), (n, n)).into_owned(),
    )
}

/// Some(t11) when R = t11^2 Q11^-1 within [`PROPORTIONAL_TOLERANCE`].
fn proportional_to_inverse(r: &DMatrix<f64>, q11: &DMatrix<f64>) -> Option<f64> {
    let n = r.nrows();
    let p = r * q11;
    let c = p.trace() / n as f64;
    if !(c > 0.0 && c.is_finite()) {
        return None;
    }
    let dev = (&p - DMatrix::<f64>::identity(n, n) * c).norm();
    (dev <= PROPORTIONAL_TOLERANCE * c * (n as f64).sqrt()).then(|| c.sqrt())
}

/// Check T11 invertible (eq 12): its smallest singular value must be at least
/// [`T11_RCOND_TOLERANCE`] times `scale`, the size of the terms it was computed from
/// (max of ||T11||_2 and ||R1'Q1||_F), so that cancellation in R1'Q1 - S1 is caught.
pub(crate) fn check_t11(t11: &DMatrix<f64>, scale: f64) -> Result<(), SynthError> {
    let sv = singular_values(t11).unwrap_or_default();
    let max = sv.first().copied().unwrap_or(f64::NAN);
    let min = sv.last().copied().unwrap_or(f64::NAN);
    let scale = scale.max(max);
    // Written so that NaN fails.
    if scale > 0.0 && min >= T11_RCOND_TOLERANCE * scale {
        Ok(())
    } else {
        Err(SynthError::SingularT11 {
            min_singular_value: min,
            scale,
        })
    }
}

/// R^-1 through the Cholesky factor of R.
pub(crate) fn spd_inverse(r: &DMatrix<f64>, name: &str) -> Result<DMatrix<f64>, SynthError> {
    let u = cholesky_upper(r, name)?;
    let u_inv = upper_triangular_inverse(&u);
    Ok(symmetrize(&(&u_inv * u_inv.transpose())))
}

/// Optimal design (T0, K, gain) for the Lagrangian (16) (`s` = None) or (29) with the
/// cross weight S (n x 2n): the general construction described in the module docs.
/// Solves eq (22)/(32) for every Q > 0, R > 0 (with Q - S'R^-1 S > 0), with K the
/// stabilizing, positive definite solution of the Riccati equation.
///
/// # Errors
/// Wrong dimensions, non-finite entries, non-symmetric or non-positive-definite Q or R,
/// Q - S'R^-1 S not positive definite, a failed Riccati solve, or a singular T11.
pub fn synthesize(
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    s: Option<&DMatrix<f64>>,
) -> Result<Design, SynthError> {
    let Weights { n, q, r, s } = validate_weights(q, r, s)?;
    let (q11, q12, q22) = blocks(&q, n);

    // Q11 = Q1'Q1; Y = Q1^-T Q12, so Q12' Q11^-1 Q12 = Y'Y and Q11^-1 Q12 = Q1^-1 Y.
    let q1 = cholesky_upper(&q11, "Q11 (upper-left block of Q)")?;
    let q1_inv = upper_triangular_inverse(&q1);
    let y = q1_inv.transpose() * &q12;
    let a = -(&q1_inv * &y);
    let g = symmetrize(&(&q1_inv * q1_inv.transpose()));
    let sc = symmetrize(&(&q22 - y.transpose() * &y));
    validate::positive_definite(&sc, "Schur complement Q22 - Q12' Q11^-1 Q12")?;

    // A NaN residual means the iteration overflowed: the weights' magnitude, not the
    // problem, is at fault.
    let care = solve_care(&a, &g, &sc).map_err(|e| match e {
        SynthError::CareNotConverged {
            relative_residual, ..
        } if relative_residual.is_nan() => SynthError::NonFiniteDesign {
            what: "K (the solution of the Riccati equation)".into(),
            q_max: q.amax(),
            r_max: r.amax(),
        },
        e => e,
    })?;
    let k = symmetrize(&care.x);
    cholesky_upper(&k, "K (stabilizing solution of the Riccati equation)")?;

    let k_plus_q12 = &k + &q12;
    let q2 = q1_inv.transpose() * &k_plus_q12;

    let (r1, r1_choice, mut t11, mut t12) = match proportional_to_inverse(&r, &q11) {
        Some(t) => {
            // R1 = t Q1^-T: T11 = t Q1^-1 Q1 = t I exactly, T12 = t Q1^-1 Q2.
            let r1 = q1_inv.transpose() * t;
            let t11 = DMatrix::<f64>::identity(n, n) * t;
            let t12 = &q1_inv * &q2 * t;
            (r1, R1Choice::ScaledInverseQ1, t11, t12)
        }
        None => {
            let r1 = cholesky_upper(&r, "R")?;
            let t11 = r1.transpose() * &q1;
            let t12 = r1.transpose() * &q2;
            (r1, R1Choice::Cholesky, t11, t12)
        }
    };
    let t11_scale = crate::residual::scaled_norm(&t11);
    if let Some(s) = &s {
        t11 -= s.view((0, 0), (n, n));
        t12 -= s.view((0, n), (n, n));
    }
    check_t11(&t11, t11_scale)?;

    let r_inv = spd_inverse(&r, "R")?;
    let mut w = DMatrix::<f64>::zeros(n, 2 * n);
    w.view_mut((0, 0), (n, n)).copy_from(&t11);
    w.view_mut((0, n), (n, n)).copy_from(&t12);
    if let Some(s) = &s {
        w += s;
    }
    let gain = &r_inv * w;
    let residual = residual_22(&q, &r, s.as_ref(), &t11, &t12, &k);
    check_finite_design(&q, &r, &t11, &t12, &k, &gain, residual)?;
    let scalar_t11 = exact_scalar_multiple_of_identity(&t11);

    Ok(Design {
        n,
        t11,
        t12,
        k,
        q,
        r,
        r_inv,
        s,
        q1,
        q2,
        r1,
        r1_choice,
        gain,
        residual,
        scalar_t11,
        method: Method::GeneralCare,
        care: Some(care),
    })
}

/// A design from finite weights can still overflow (e.g. entries near 1e300): every
/// output must be finite, else [`SynthError::NonFiniteDesign`].
pub(crate) fn check_finite_design(
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
    t11: &DMatrix<f64>,
    t12: &DMatrix<f64>,
    k: &DMatrix<f64>,
    gain: &DMatrix<f64>,
    residual: f64,
) -> Result<(), SynthError> {
    let what = [
        ("T11", t11),
        ("T12", t12),
        ("K", k),
        ("the gain R^-1 B'T0", gain),
    ]
    .into_iter()
    .find(|(_, m)| m.iter().any(|x| !x.is_finite()))
    .map(|(name, _)| name.to_string())
    .or_else(|| (!residual.is_finite()).then(|| "the residual of eq (22)".to_string()));
    match what {
        Some(what) => Err(SynthError::NonFiniteDesign {
            what,
            q_max: q.amax(),
            r_max: r.amax(),
        }),
        None => Ok(()),
    }
}
