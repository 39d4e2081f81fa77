//! The classical laws of `docs/verify.md` as scenario laws, each tuned from the scenario's
//! weights (the design of Theorem 1) on the controller's model, linearized at q_r(0):
//!
//! - `"pd-plus"`: PD+ with `K_p = M0 T11^-1 M0^-1 G_p`, `K_d = M0 T11^-1 (T12 + M0^-1 G_v)`
//!   ([`PdGravity::matched`], the law (36) linearized about rest);
//! - `"computed-torque-lqr"`: computed torque with the LQR of the double integrator for the
//!   same Q, R, S ([`ComputedTorqueLqr::from_design`]);
//! - `"computed-torque-lqr-scaled"`: the same with `R_v = M0 R M0`, `S_v = M0 S`;
//! - `"slotine-li"`: Slotine-Li with `Lambda = T11^-1 T12`, the matched `K_D` and
//!   `Gamma = K_theta / t11^2` ([`SlotineLi::matched`], [`gamma_matching`]).
//!
//! `M0 = M(q_r(0))` of the controller's model.

use nalgebra::DMatrix;
use optctl_core::Design;
use optctl_ctrl::baselines::slotine_li::gamma_matching;
use optctl_ctrl::{ComputedTorqueLqr, Controller, PdGravity, SlotineLi};
use optctl_dyn::{Dynamics, LinearInParameters};

use super::controller::{AdaptiveSetup, ControllerSpec};
use super::model::BuiltModel;
use crate::error::SpecError;

/// A built law and, for Slotine-Li, its adapted parameters.
type Built = (Box<dyn Controller>, Option<AdaptiveSetup>);

/// Builds the classical law `spec` (an error for `"optimal"` and `"adaptive"`, which
/// [`ControllerSpec::build`] builds itself).
pub(crate) fn build(
    spec: &ControllerSpec,
    design: &Design,
    cmodel: &BuiltModel,
    plant: &dyn LinearInParameters,
    q_lin: &[f64],
) -> Result<Built, SpecError> {
    let key = format!("controller (law = \"{}\")", spec.law_name());
    let law = |e: optctl_ctrl::CtrlError| SpecError::new(key.clone(), e.to_string());
    let model = cmodel.dynamics();
    Ok(match spec {
        ControllerSpec::PdPlus { .. } => (
            Box::new(PdGravity::matched(design, model, q_lin).map_err(law)?),
            None,
        ),
        ControllerSpec::ComputedTorqueLqr { .. } => (
            Box::new(ComputedTorqueLqr::from_design(design, model).map_err(law)?),
            None,
        ),
        ControllerSpec::ComputedTorqueLqrScaled { .. } => {
            let m0 = mass_at(cmodel, q_lin)?;
            let rv = &m0 * &design.r * &m0;
            let sv = design.s.as_ref().map(|s| &m0 * s);
            let c = ComputedTorqueLqr::new(model, &design.q, &rv, sv.as_ref()).map_err(law)?;
            (Box::new(c), None)
        }
        ControllerSpec::SlotineLi(a) => {
            let setup = a.setup(model.as_ref(), plant)?;
            let gamma = gamma_matching(design, &setup.k_theta).map_err(law)?;
            let c = SlotineLi::matched(design, model, q_lin, &setup.unknown, gamma).map_err(law)?;
            (Box::new(c), Some(setup))
        }
        ControllerSpec::Optimal { .. } | ControllerSpec::Adaptive(_) => {
            return Err(SpecError::new(
                "controller.law",
                format!("\"{}\" is not a classical law", spec.law_name()),
            ));
        }
    })
}

/// M(q) of the controller's model.
fn mass_at(cmodel: &BuiltModel, q: &[f64]) -> Result<DMatrix<f64>, SpecError> {
    let mut model = cmodel.dynamics();
    let n = model.dof();
    if q.len() != n {
        return Err(SpecError::new(
            "reference",
            format!("q_r(0) has {} values, the model {n} joints", q.len()),
        ));
    }
    let mut m = DMatrix::zeros(n, n);
    model.mass_matrix(q, &mut m);
    Ok(m)
}
