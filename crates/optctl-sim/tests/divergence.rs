//! Runs that fail stop with an error naming the time and the quantity, never with numbers
//! that look valid: divergence (absurd gains, a tiny mass, overflow), step size underflow,
//! an exhausted step budget; settings that would exhaust memory or never finish are
//! refused before the run; torque limits clip, count and report. Scenarios from
//! `fixtures/bad/`.

use std::path::{Path, PathBuf};

use optctl_sim::simulate::{MAX_LOG_SAMPLES, validate};
use optctl_sim::{Integrator, Prepared, Scenario, SimError, SimOptions, Tolerances, simulate};

fn bad_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/bad")
}

fn prepare(name: &str) -> Result<Prepared, SimError> {
    let path = bad_dir().join(name);
    let s = Scenario::from_file(&path)?;
    s.prepare(&bad_dir(), &path.display().to_string())
}

fn run(name: &str) -> Result<optctl_sim::SimResult, SimError> {
    let mut p = prepare(name).unwrap_or_else(|e| panic!("{name}: {e}"));
    simulate(&mut p.closed_loop, &p.x0, &p.options, None)
}

#[test]
fn absurd_gain_blows_up_with_time_and_quantity() {
    match run("run_divergence_gain.toml") {
        Err(SimError::BlowUp {
            t,
            quantity,
            value,
            limit,
        }) => {
            assert!(t > 0.0 && t < 2.0, "t = {t}");
            assert!(quantity.starts_with("q"), "{quantity}");
            assert!(value > limit && value.is_finite(), "{value} vs {limit}");
        }
        other => panic!("expected BlowUp, got {other:?}"),
    }
}

#[test]
fn overflow_is_reported_as_non_finite() {
    match run("run_divergence_nonfinite.toml") {
        Err(SimError::NonFinite { t, quantity, value }) => {
            assert!(t > 0.0 && t < 1.0, "t = {t}");
            assert!(!value.is_finite());
            assert!(!quantity.is_empty());
            let msg = SimError::NonFinite { t, quantity, value }.to_string();
            assert!(msg.contains("diverged at t = "), "{msg}");
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }
}

#[test]
fn tiny_mass_blows_up() {
    match run("run_divergence_tiny_mass.toml") {
        Err(SimError::BlowUp { t, quantity, .. }) => {
            assert!(t > 0.0 && t < 0.1, "t = {t}");
            assert!(
                quantity.starts_with("qd") || quantity.starts_with('q'),
                "{quantity}"
            );
        }
        other => panic!("expected BlowUp, got {other:?}"),
    }
}

#[test]
fn step_size_underflow() {
    match run("run_step_underflow.toml") {
        Err(SimError::StepUnderflow { t, h }) => {
            assert!((0.0..1.0).contains(&t), "t = {t}");
            assert!(h < Tolerances::default().h_min, "h = {h}");
        }
        other => panic!("expected StepUnderflow, got {other:?}"),
    }
}

#[test]
fn step_budget() {
    match run("run_too_many_steps.toml") {
        Err(SimError::TooManySteps { t, steps }) => {
            assert!(steps > 50 && t < 2.0, "{steps} steps, t = {t}");
        }
        other => panic!("expected TooManySteps, got {other:?}"),
    }
}

#[test]
fn torque_limits_clip_count_and_report() {
    let mut p = prepare("run_torque_limits.toml").unwrap();
    let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    let (hits, excess) = p.closed_loop.torque_limit_report();
    assert!(hits > 0 && excess > 0.0, "{hits} hits, excess {excess}");
    assert_eq!(r.summary.torque_limit_hits, hits);
    assert!(
        r.summary.max_abs_tau <= 40.0 + 1e-9,
        "{}",
        r.summary.max_abs_tau
    );
    for row in &r.log {
        assert!(
            row.tau.iter().all(|t| t.abs() <= 40.0 + 1e-9),
            "t = {}",
            row.t
        );
        assert!(row.q.iter().chain(&row.qd).all(|x| x.is_finite()));
    }
}

/// Settings that would exhaust memory or never finish are refused before the run, naming
/// the scenario file and the key.
#[test]
fn unbounded_settings_are_refused_up_front() {
    for (name, parts) in [
        (
            "scenario_log_samples_limit.toml",
            &["log samples", "more than the limit"][..],
        ),
        ("scenario_rk4_tiny_step.toml", &["RK4 step", "raise h"][..]),
        (
            "scenario_control_rate_budget.toml",
            &["integrator.control_rate", "step budget"][..],
        ),
        (
            "scenario_h_max_budget.toml",
            &["integrator.h_max", "step budget"][..],
        ),
        (
            "scenario_negative_duration.toml",
            &["duration must be a positive"][..],
        ),
    ] {
        match prepare(name) {
            Err(e @ SimError::Scenario { .. }) => {
                let msg = e.to_string();
                assert!(msg.contains(name), "{msg}");
                for p in parts {
                    assert!(msg.contains(p), "'{p}' missing from {msg}");
                }
            }
            Err(e) => panic!("{name}: expected a scenario error, got {e:?}"),
            Ok(_) => panic!("{name}: prepared"),
        }
    }
}

/// The same bounds hold for callers that build `SimOptions` themselves.
#[test]
fn simulate_validates_its_options() {
    let ok = SimOptions::default();
    assert!(validate(&ok).is_ok());
    let cases = [
        SimOptions {
            t_end: f64::NAN,
            ..ok
        },
        SimOptions {
            t_end: f64::INFINITY,
            ..ok
        },
        SimOptions {
            log_rate: 0.0,
            ..ok
        },
        SimOptions {
            log_rate: 2.0 * MAX_LOG_SAMPLES / ok.t_end,
            ..ok
        },
        SimOptions {
            integrator: Integrator::Rk4 { h: 1e-300 },
            ..ok
        },
        SimOptions {
            integrator: Integrator::Rk4 { h: f64::NAN },
            ..ok
        },
        SimOptions {
            control_period: Some(0.0),
            ..ok
        },
        SimOptions {
            integrator: Integrator::Dopri5(Tolerances {
                rtol: -1.0,
                ..Tolerances::default()
            }),
            ..ok
        },
    ];
    for opts in cases {
        assert!(
            matches!(validate(&opts), Err(SimError::Config(_))),
            "{opts:?}"
        );
    }
    // simulate itself refuses them too, before touching the loop.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/paper-fig3.toml");
    let s = Scenario::from_file(&path).unwrap();
    let mut p = s
        .prepare(path.parent().unwrap(), &path.display().to_string())
        .unwrap();
    let opts = SimOptions {
        integrator: Integrator::Rk4 { h: 1e-300 },
        ..p.options
    };
    assert!(matches!(
        simulate(&mut p.closed_loop, &p.x0, &opts, None),
        Err(SimError::Config(_))
    ));
}

/// A law that fails from t = 0.5 s on (as law (36) does when its model's M(q) is not
/// positive definite).
#[derive(Clone)]
struct FailsLater {
    law: optctl_ctrl::OptimalLaw<optctl_dyn::TwoLinkArm>,
}

impl optctl_ctrl::Controller for FailsLater {
    fn dof(&self) -> usize {
        2
    }
    fn control(
        &mut self,
        x: &optctl_ctrl::ControlInput<'_>,
        out: optctl_ctrl::ControlOutput<'_>,
    ) -> Result<(), optctl_ctrl::CtrlError> {
        if x.r.q[0] > 0.0 {
            return Err(optctl_ctrl::CtrlError::MassMatrixNotPositiveDefinite);
        }
        self.law.torque(x, out.tau)
    }
}

#[test]
fn a_failing_law_stops_the_run_with_its_reason() {
    let d = optctl_core::synthesize(
        &(nalgebra::DMatrix::identity(4, 4) * 100.0),
        &(nalgebra::DMatrix::identity(2, 2) * 0.02),
        None,
    )
    .unwrap();
    let arm = || optctl_dyn::TwoLinkArm::paper(optctl_dyn::CoriolisVariant::Exact);
    let law = FailsLater {
        law: optctl_ctrl::OptimalLaw::new(&d, arm()).unwrap(),
    };
    // The reference steps to q_r = (1, 0) at t = 0.5 s.
    let step = optctl_ctrl::Trajectory::Step {
        t_step: 0.5,
        before: vec![0.0, 0.0],
        after: vec![1.0, 0.0],
    };
    let mut cl = optctl_sim::ClosedLoop::new(
        Box::new(arm()),
        Box::new(law),
        Box::new(step),
        optctl_ctrl::Monitor::new(&d, None),
        vec![],
        None,
    )
    .unwrap();
    let x0 = cl.initial_state(&[0.1, 0.0], &[0.0, 0.0], &[]).unwrap();
    let opts = SimOptions {
        t_end: 1.0,
        integrator: Integrator::Rk4 { h: 0.01 },
        log_rate: 10.0,
        control_period: None,
        blowup: 1e8,
    };
    match simulate(&mut cl, &x0, &opts, None) {
        Err(e @ SimError::ControllerFailed { t, .. }) => {
            assert!((t - 0.5).abs() < 0.011, "t = {t}");
            let msg = e.to_string();
            assert!(
                msg.contains(
                    "could not be evaluated: M(q) of the controller model is not positive definite"
                ),
                "{msg}"
            );
        }
        other => panic!("expected ControllerFailed, got {other:?}"),
    }
}
