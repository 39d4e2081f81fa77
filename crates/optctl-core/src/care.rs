//! Continuous algebraic Riccati equation (CARE)
//!
//! ```text
//! A'X + XA - X G X + Q = 0,   G = G' >= 0,  Q = Q' >= 0,
//! ```
//!
//! solved for its stabilizing solution (A - G X Hurwitz). In optctl the equation arises
//! from the blocks of eq (22) with A = -Q11^-1 Q12, G = Q11^-1 and Q the Schur complement
//! Q22 - Q12' Q11^-1 Q12 (see `docs/math.md`).
//!
//! Algorithm:
//! 1. Matrix sign function of the Hamiltonian H = [[A, -G], [-Q, -A']] by the Newton
//!    iteration Z <- (Z/c + c Z^-1)/2 with determinant scaling c = |det Z|^(1/2n)
//!    (Byers 1987). It needs no eigenvectors, so repeated eigenvalues (K = 100 I in the
//!    paper's example) are no difficulty. The stable invariant subspace span [I; X] is the
//!    kernel of sign(H) + I, which gives X from the overdetermined system
//!    [W12; W22 + I] X = -[W11 + I; W21] (least squares, QR with column pivoting).
//! 2. Newton-Kleinman refinement in residual form: with F = A - G X solve the Lyapunov
//!    equation F'D + DF = -Res(X) ([`crate::lyapunov`]) and set X <- X + D, until the
//!    relative residual stops decreasing or reaches rounding level.
//! 3. When the sign function fails (a singular iterate, non-finite values, or a result that
//!    is not stabilizing) and G is positive definite, Newton-Kleinman starts instead from
//!    X0 = a G^-1 with a = ||A||_F + 1, which is stabilizing because A - G X0 = A - a I.
//!
//! The result is accepted when the relative residual (see
//! [`CareSolution::relative_residual`]) is at most [`CARE_TOLERANCE`] and A - G X is
//! Hurwitz.

use nalgebra::DMatrix;

use crate::dense::symmetrize;
use crate::error::SynthError;
use crate::factor::{
    cholesky_upper, lstsq, lu_inverse_logdet, spectral_abscissa, upper_triangular_inverse,
};
use crate::lyapunov::solve_lyapunov;
use crate::validate;

/// Largest accepted relative residual of the CARE.
pub const CARE_TOLERANCE: f64 = 1e-10;

const MAX_SIGN_ITERATIONS: usize = 100;
const MAX_NEWTON_ITERATIONS: usize = 100;

/// How the Newton-Kleinman refinement was started.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CareStart {
    /// From the stable invariant subspace given by the matrix sign function of the Hamiltonian.
    SignFunction,
    /// From the shifted guess X0 = (||A||_F + 1) G^-1, after the sign function failed.
    ShiftedGuess,
}

/// The stabilizing solution of the CARE and how it was obtained.
#[derive(Debug, Clone, PartialEq)]
pub struct CareSolution {
    /// The stabilizing solution X (symmetric).
    pub x: DMatrix<f64>,
    /// Iterations of the matrix sign function (0 when it was not used or failed at once).
    pub sign_iterations: usize,
    /// Newton-Kleinman steps taken.
    pub newton_iterations: usize,
    /// ||A'X + XA - XGX + Q||_F / (||A'X||_F + ||XA||_F + ||XGX||_F + ||Q||_F).
    pub relative_residual: f64,
    /// Largest real part of the eigenvalues of A - G X (negative; NaN in the rare case
    /// that the eigenvalue iteration did not converge and the Lyapunov criterion
    /// confirmed stability instead).
    pub closed_loop_abscissa: f64,
    /// Where the refinement started.
    pub start: CareStart,
}

/// The residual matrix A'X + XA - XGX + Q of the CARE (shapes must agree).
pub fn care_residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> DMatrix<f64> {
    let ax = a.transpose() * x;
    ax.transpose() + &ax - x * g * x + q
}

/// The relative residual ||Res(X)||_F / (||A'X||_F + ||XA||_F + ||XGX||_F + ||Q||_F) of the
/// CARE (0 when every term vanishes).
pub fn relative_care_residual(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x: &DMatrix<f64>,
) -> f64 {
    let ax = a.transpose() * x;
    let xgx = x * g * x;
    let res = ax.transpose() + &ax - &xgx + q;
    let scale = 2.0 * ax.norm() + xgx.norm() + q.norm();
    if scale == 0.0 {
        0.0
    } else {
        res.norm() / scale
    }
}

/// Solve the CARE A'X + XA - X G X + Q = 0 for its stabilizing solution (matrix sign
/// function of the Hamiltonian, then Newton-Kleinman refinement; see the module docs).
/// `g` and `q` are symmetrized before use.
///
/// # Errors
/// [`SynthError::Dimensions`] / [`SynthError::NonFinite`] on bad input, and
/// [`SynthError::CareNotConverged`] when no stabilizing solution with a relative residual
/// of at most [`CARE_TOLERANCE`] was found.
pub fn solve_care(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Result<CareSolution, SynthError> {
    let n = a.nrows();
    validate::dimensions(a, "A (Riccati equation)", n, n, "square")?;
    validate::dimensions(g, "G (Riccati equation)", n, n, "same size as A")?;
    validate::dimensions(q, "Q (Riccati equation)", n, n, "same size as A")?;
    validate::finite(a, "A (Riccati equation)")?;
    validate::finite(g, "G (Riccati equation)")?;
    validate::finite(q, "Q (Riccati equation)")?;
    if n == 0 {
        return Ok(CareSolution {
            x: DMatrix::zeros(0, 0),
            sign_iterations: 0,
            newton_iterations: 0,
            relative_residual: 0.0,
            closed_loop_abscissa: f64::NEG_INFINITY,
            start: CareStart::SignFunction,
        });
    }
    let g = symmetrize(g);
    let q = symmetrize(q);

    let (sign_start, sign_iterations) = match sign_function_start(a, &g, &q) {
        Some((x0, it)) => (Some(x0), it),
        None => (None, 0),
    };
    let mut last_failure = None;
    if let Some(x0) = sign_start {
        match refine(a, &g, &q, x0) {
            Ok((x, steps)) => {
                return finish(
                    a,
                    &g,
                    &q,
                    x,
                    sign_iterations,
                    steps,
                    CareStart::SignFunction,
                );
            }
            Err(f) => last_failure = Some(f),
        }
    }
    // Fallback: a stabilizing shifted start, available when G is positive definite.
    let Ok(gu) = cholesky_upper(&g, "G") else {
        let (reason, it, rel) = last_failure.unwrap_or((
            "the matrix sign function failed and G is not positive definite, so no stabilizing start is known".to_string(),
            sign_iterations,
            f64::NAN,
        ));
        return Err(SynthError::CareNotConverged {
            reason,
            iterations: it,
            relative_residual: rel,
        });
    };
    let gu_inv = upper_triangular_inverse(&gu);
    let g_inv = symmetrize(&(&gu_inv * gu_inv.transpose()));
    let shift = a.norm() + 1.0;
    let x0 = g_inv * shift;
    match refine(a, &g, &q, x0) {
        Ok((x, steps)) => finish(
            a,
            &g,
            &q,
            x,
            sign_iterations,
            steps,
            CareStart::ShiftedGuess,
        ),
        Err((reason, it, rel)) => Err(SynthError::CareNotConverged {
            reason,
            iterations: sign_iterations + it,
            relative_residual: rel,
        }),
    }
}

fn finish(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x: DMatrix<f64>,
    sign_iterations: usize,
    newton_iterations: usize,
    start: CareStart,
) -> Result<CareSolution, SynthError> {
    let relative_residual = relative_care_residual(a, g, q, &x);
    let f = a - g * &x;
    let abscissa = spectral_abscissa(&f).unwrap_or(f64::NAN);
    // A NaN abscissa (eigenvalue iteration failed) leaves the decision to the Lyapunov
    // criterion.
    let stabilizing = if abscissa.is_nan() {
        hurwitz_by_lyapunov(&f)
    } else {
        abscissa < 0.0
    };
    if !stabilizing {
        return Err(SynthError::CareNotConverged {
            reason: format!(
                "the solution found is not stabilizing (largest real part of eig(A - G X) = {abscissa:.3e})"
            ),
            iterations: sign_iterations + newton_iterations,
            relative_residual,
        });
    }
    Ok(CareSolution {
        x,
        sign_iterations,
        newton_iterations,
        relative_residual,
        closed_loop_abscissa: abscissa,
        start,
    })
}

/// Stabilizing initial guess from the matrix sign function of the Hamiltonian; None when
/// the iteration breaks down or its result is not stabilizing.
fn sign_function_start(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
) -> Option<(DMatrix<f64>, usize)> {
    let n = a.nrows();
    let m = 2 * n;
    let mut z = DMatrix::<f64>::zeros(m, m);
    z.view_mut((0, 0), (n, n)).copy_from(a);
    z.view_mut((0, n), (n, n)).copy_from(&(-g));
    z.view_mut((n, 0), (n, n)).copy_from(&(-q));
    z.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));

    let mut scaling = true;
    let mut prev_change = f64::INFINITY;
    let mut iterations = 0;
    let mut finishing = false;
    for _ in 0..MAX_SIGN_ITERATIONS {
        let (z_inv, logdet) = lu_inverse_logdet(&z)?;
        let c = if scaling {
            (logdet / m as f64).exp()
        } else {
            1.0
        };
        if !(c.is_finite() && c > 0.0) {
            return None;
        }
        let z_next = (&z / c + z_inv * c) * 0.5;
        iterations += 1;
        let change = (&z_next - &z).norm() / z_next.norm().max(f64::MIN_POSITIVE);
        z = z_next;
        if !change.is_finite() {
            return None;
        }
        if finishing {
            break;
        }
        if change < 1e-2 {
            scaling = false;
        }
        // Converged, or stagnating at rounding level: one more step, then stop.
        if change < 1e-10 || (change < 1e-6 && change >= prev_change) {
            finishing = true;
        }
        prev_change = change;
    }
    let w11 = z.view((0, 0), (n, n));
    let w12 = z.view((0, n), (n, n));
    let w21 = z.view((n, 0), (n, n));
    let w22 = z.view((n, n), (n, n));
    let id = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::<f64>::zeros(m, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&w12);
    lhs.view_mut((n, 0), (n, n)).copy_from(&(w22 + &id));
    let mut rhs = DMatrix::<f64>::zeros(m, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-(w11 + &id)));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-w21));
    let x = symmetrize(&lstsq(&lhs, &rhs)?);
    let f = a - g * &x;
    let stabilizing = match spectral_abscissa(&f) {
        Some(abscissa) => abscissa < 0.0,
        None => hurwitz_by_lyapunov(&f),
    };
    stabilizing.then_some((x, iterations))
}

/// Lyapunov criterion: F is Hurwitz iff F'P + PF = -I has a positive definite solution.
/// Used only when the eigenvalue iteration does not converge.
fn hurwitz_by_lyapunov(f: &DMatrix<f64>) -> bool {
    let n = f.nrows();
    solve_lyapunov(f, &(-DMatrix::<f64>::identity(n, n)))
        .is_some_and(|p| cholesky_upper(&p, "P").is_ok())
}

/// Newton-Kleinman refinement from a stabilizing X0. Returns the refined X and the number
/// of steps, or (reason, steps, relative residual) on failure.
fn refine(
    a: &DMatrix<f64>,
    g: &DMatrix<f64>,
    q: &DMatrix<f64>,
    x0: DMatrix<f64>,
) -> Result<(DMatrix<f64>, usize), (String, usize, f64)> {
    let mut x = x0;
    let mut rel = relative_care_residual(a, g, q, &x);
    let mut steps = 0;
    while steps < MAX_NEWTON_ITERATIONS {
        if rel <= 4.0 * f64::EPSILON {
            break;
        }
        let f = a - g * &x;
        let res = care_residual(a, g, q, &x);
        let Some(d) = solve_lyapunov(&f, &(-res)) else {
            break;
        };
        let x_next = symmetrize(&(&x + &d));
        let rel_next = relative_care_residual(a, g, q, &x_next);
        if !rel_next.is_finite() {
            break;
        }
        // Near the solution the residual decreases quadratically; once it no longer
        // decreases it has reached rounding level.
        if rel <= CARE_TOLERANCE && rel_next >= rel {
            break;
        }
        steps += 1;
        let small_step = d.norm() <= f64::EPSILON * x_next.norm();
        x = x_next;
        rel = rel_next;
        if small_step {
            break;
        }
    }
    if rel <= CARE_TOLERANCE {
        Ok((x, steps))
    } else {
        Err((
            format!("Newton-Kleinman refinement stalled above the tolerance {CARE_TOLERANCE:e}"),
            steps,
            rel,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scalar_case_matches_closed_form() {
        // a x + x a - g x^2 + q = 0: x = (a + sqrt(a^2 + g q)) / g.
        let (a, g, q) = (0.7, 2.0, 3.0);
        let sol = solve_care(
            &DMatrix::from_element(1, 1, a),
            &DMatrix::from_element(1, 1, g),
            &DMatrix::from_element(1, 1, q),
        )
        .expect("solvable");
        let exact = (a + (a * a + g * q).sqrt()) / g;
        assert!(
            (sol.x[(0, 0)] - exact).abs() < 1e-14 * exact,
            "{} vs {exact}",
            sol.x[(0, 0)]
        );
        assert!(sol.closed_loop_abscissa < 0.0);
    }

    #[test]
    fn shifted_start_agrees_with_sign_function() {
        let a = DMatrix::from_row_slice(2, 2, &[0.3, 2.0, -1.0, 0.5]);
        let g = DMatrix::from_row_slice(2, 2, &[2.0, 0.5, 0.5, 1.0]);
        let q = DMatrix::from_row_slice(2, 2, &[1.0, 0.2, 0.2, 3.0]);
        let sol = solve_care(&a, &g, &q).expect("solvable");
        assert_eq!(sol.start, CareStart::SignFunction);
        let g_inv = g.clone().try_inverse().expect("invertible");
        let (x, steps) = refine(&a, &g, &q, g_inv * (a.norm() + 1.0)).expect("converges");
        assert!(steps > 3);
        assert!((&x - &sol.x).norm() < 1e-10 * sol.x.norm());
        assert!(sol.relative_residual < 1e-14, "{}", sol.relative_residual);
    }

    #[test]
    fn no_stabilizing_solution_is_an_error() {
        // A unstable and G = 0: nothing can stabilize A - G X.
        let a = DMatrix::from_element(1, 1, 1.0);
        let g = DMatrix::zeros(1, 1);
        let q = DMatrix::from_element(1, 1, 1.0);
        let err = solve_care(&a, &g, &q).unwrap_err();
        assert!(matches!(err, SynthError::CareNotConverged { .. }), "{err}");
        assert!(err.to_string().contains("failed to converge"), "{err}");
    }
}
