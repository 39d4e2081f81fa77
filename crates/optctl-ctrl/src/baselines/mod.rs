//! Classical torque laws to compare the paper's optimal law (36)/(37) and adaptive law
//! (48)-(49) against:
//!
//! - [`PdGravity`]: PD with gravity compensation (Takegaki & Arimoto 1981), optionally with
//!   the model feedforward `M qdd_r + C qd_r` of "PD+" (Paden & Panja 1988) for tracking;
//! - [`ComputedTorqueLqr`]: computed torque (exact linearization, refs \[8\], \[19\], \[23\] of
//!   Johansson 1990) with an LQR on the resulting double integrator;
//! - [`SlotineLi`]: the adaptive law of Slotine & Li (1987), ref \[27\] of the paper.
//!
//! Each law can be tuned from a paper [`Design`] so that the comparison is like for like:
//! [`linearized_gains`] gives the stiffness and damping of the paper's law (36) about rest,
//! which PD + G uses directly and Slotine-Li reproduces with the same sliding surface.

pub mod computed_torque_lqr;
pub mod pd_gravity;
pub mod slotine_li;

pub use computed_torque_lqr::ComputedTorqueLqr;
pub use pd_gravity::PdGravity;
pub use slotine_li::SlotineLi;

use nalgebra::DMatrix;
use optctl_core::Design;

use crate::error::CtrlError;

/// Stiffness and damping of a torque law `tau ~ G(q) - K_p q~ - K_d qd~` about rest.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearizedGains {
    /// K_p (n x n).
    pub kp: DMatrix<f64>,
    /// K_d (n x n).
    pub kd: DMatrix<f64>,
}

/// The gains of the paper's law (36) linearized about rest at a configuration with inertia
/// `m0` (the controller model's M there), with the reference at rest too.
///
/// With `u* = -[G_v G_p] x~` (the design's `gain`, eqs 23/31) the first-order terms of (36)
/// in `(qd~, q~)` are `-M0 T11^-1 T12 qd~ + M0 T11^-1 M0^-1 u*` (the `Mdot z1` and `C qd`
/// terms are of second order), so
///
/// ```text
/// K_p = M0 T11^-1 M0^-1 G_p,    K_d = M0 T11^-1 (T12 + M0^-1 G_v).
/// ```
///
/// For T11 = t11 I and S = 0 this is `K_p = R^-1 T12 / t11`, `K_d = M0 T12 / t11 + R^-1`:
/// the stiffness does not depend on the configuration, the damping does.
pub fn linearized_gains(design: &Design, m0: &DMatrix<f64>) -> Result<LinearizedGains, CtrlError> {
    let n = design.n;
    let (t11_inv, m0_inv) = inverses(design, m0)?;
    let gv = design.gain.columns(0, n).into_owned();
    let gp = design.gain.columns(n, n).into_owned();
    let a = m0 * &t11_inv;
    let kp = &a * &m0_inv * gp;
    let kd = &a * (&design.t12 + &m0_inv * gv);
    Ok(LinearizedGains { kp, kd })
}

/// T11^-1 and M0^-1, with the errors of a bad design or configuration.
pub(crate) fn inverses(
    design: &Design,
    m0: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DMatrix<f64>), CtrlError> {
    let n = design.n;
    if m0.shape() != (n, n) {
        return Err(CtrlError::Dimension {
            name: "M0".into(),
            expected: format!("{n} x {n}"),
            got: format!("{} x {}", m0.nrows(), m0.ncols()),
        });
    }
    check_finite("M0", m0)?;
    let t11_inv = crate::optimal::t11_inverse(design)?;
    let m0_inv = spd_inverse("M0", m0, "a symmetric positive definite inertia matrix")?;
    Ok((t11_inv, m0_inv))
}

/// The inverse of the symmetric positive definite `m` by its Cholesky factor, or an error
/// naming the matrix (`name`) and what it must be (`expected`).
pub(crate) fn spd_inverse(
    name: &str,
    m: &DMatrix<f64>,
    expected: &str,
) -> Result<DMatrix<f64>, CtrlError> {
    m.clone()
        .cholesky()
        .map(|c| c.inverse())
        .ok_or_else(|| CtrlError::Dimension {
            name: name.into(),
            expected: expected.into(),
            got: "one that is not positive definite".into(),
        })
}

/// Checks that `m` is `rows x cols` with finite entries.
pub(crate) fn check_matrix(
    name: &str,
    m: &DMatrix<f64>,
    rows: usize,
    cols: usize,
) -> Result<(), CtrlError> {
    if m.shape() != (rows, cols) {
        return Err(CtrlError::Dimension {
            name: name.into(),
            expected: format!("{rows} x {cols}"),
            got: format!("{} x {}", m.nrows(), m.ncols()),
        });
    }
    check_finite(name, m)
}

fn check_finite(name: &str, m: &DMatrix<f64>) -> Result<(), CtrlError> {
    match m.iter().position(|x| !x.is_finite()) {
        Some(index) => Err(CtrlError::NonFinite {
            name: name.into(),
            index,
        }),
        None => Ok(()),
    }
}

/// Checks that the symmetric part of the square matrix `m` is positive definite (so that
/// `x' m x > 0` for every x != 0); `symmetric` additionally requires `m = m'`.
pub(crate) fn check_positive(
    name: &str,
    m: &DMatrix<f64>,
    symmetric: bool,
) -> Result<(), CtrlError> {
    let sym = (m + m.transpose()) * 0.5;
    let asym = (m - m.transpose()).amax();
    if symmetric && asym > 1e-12 * m.amax().max(1.0) {
        return Err(CtrlError::Dimension {
            name: name.into(),
            expected: "a symmetric matrix".into(),
            got: format!("asymmetry {asym:e}"),
        });
    }
    let eig_min = sym.symmetric_eigen().eigenvalues.min();
    if !(eig_min > 0.0) {
        return Err(CtrlError::Dimension {
            name: name.into(),
            expected: if symmetric {
                "a positive definite matrix".into()
            } else {
                "a matrix with a positive definite symmetric part".into()
            },
            got: format!("smallest eigenvalue {eig_min:e}"),
        });
    }
    Ok(())
}
