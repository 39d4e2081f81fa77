//! What the checks need to know about a run besides its log: joint names and URDF
//! limits, the control period, the torque limits in force, and whether Theorem 2
//! applies (optimal law, plant = model).

use crate::scenario::{Models, Prepared, Scenario};

/// Per-joint limits and the run's setting, from the scenario and its models.
#[derive(Debug, Clone, PartialEq)]
pub struct RunContext {
    /// Joint names in the order of q.
    pub joints: Vec<String>,
    /// URDF position limits (lower, upper) per joint (infinite where none).
    pub position: Vec<(f64, f64)>,
    /// URDF velocity limit per joint (infinite where none).
    pub velocity: Vec<f64>,
    /// URDF effort limit per joint (infinite where none).
    pub effort: Vec<f64>,
    /// Torques are clipped to `effort` (`integrator.torque_limits`).
    pub clipping: bool,
    /// Sampled-data controller period \[s\].
    pub control_period: Option<f64>,
    /// The optimal law on the plant's own model (no `[controller.model]`, no adaptation):
    /// Theorem 2's dV/dt = -L(x~, u*) <= 0 holds exactly.
    pub exact_optimal: bool,
    /// The adaptive law (48)-(49): the linearization freezes thetahat at thetahat(0).
    pub adaptive: bool,
}

fn finite_pos(x: f64) -> f64 {
    if x > 0.0 && x.is_finite() {
        x
    } else {
        f64::INFINITY
    }
}

impl RunContext {
    /// The context of `scenario` prepared as `prep` from `models`.
    pub fn new(scenario: &Scenario, models: &Models, prep: &Prepared) -> Self {
        let n = prep.joint_names.len();
        let (mut position, mut velocity) = (
            vec![(f64::NEG_INFINITY, f64::INFINITY); n],
            vec![f64::INFINITY; n],
        );
        if let Some(m) = models.plant.urdf_model() {
            for (i, l) in m.all_limits().iter().enumerate().take(n) {
                // A joint without a range (lower = upper, as URDF defaults) has none.
                if l.lower < l.upper {
                    position[i] = (l.lower, l.upper);
                }
                velocity[i] = finite_pos(l.velocity);
            }
        }
        let effort = models
            .plant
            .limits()
            .iter()
            .map(|e| finite_pos(*e))
            .collect();
        Self {
            joints: prep.joint_names.clone(),
            position,
            velocity,
            effort,
            clipping: scenario.integrator.torque_limits,
            control_period: prep.options.control_period,
            adaptive: scenario.controller.is_adaptive(),
            // Theorem 2 (V non-increasing) holds for the optimal law on the plant's own
            // model only, not for the adaptive or the classical laws.
            exact_optimal: matches!(
                scenario.controller,
                crate::scenario::ControllerSpec::Optimal { model: None }
            ),
        }
    }
}
