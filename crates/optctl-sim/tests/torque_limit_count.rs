//! The torque-limit counter counts accepted integrator steps (or control samples in
//! sampled-data mode) with a clipped torque, not right-hand-side evaluations or joints.

use std::path::PathBuf;

use optctl_sim::{OdeSystem, Prepared, Scenario, simulate};

fn bad_dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/bad"))
}

/// The two-link arm whose law asks for more than its 40 N m effort limits at the start.
fn scenario() -> Scenario {
    Scenario::from_file(bad_dir().join("run_torque_limits.toml")).unwrap()
}

fn prepare(s: &Scenario) -> Prepared {
    s.prepare(&bad_dir(), "run_torque_limits.toml").unwrap()
}

#[test]
fn evaluations_alone_do_not_count_an_accepted_step_counts_once() {
    let mut p = prepare(&scenario());
    let cl = &mut p.closed_loop;
    let mut dx = vec![0.0; cl.dim()];
    for _ in 0..10 {
        cl.deriv(0.0, &p.x0, &mut dx).unwrap();
    }
    let (hits, excess) = cl.torque_limit_report();
    assert!(excess > 0.0, "the initial torque is not clipped");
    // Ten clipped evaluations are not ten hits (the old meaning counted each one).
    assert_eq!(hits, 0);
    cl.step_accepted();
    assert_eq!(cl.torque_limit_report().0, 1);
    // No evaluation since: the next step does not count.
    cl.step_accepted();
    assert_eq!(cl.torque_limit_report().0, 1);
}

#[test]
fn a_run_counts_at_most_its_accepted_steps() {
    let mut p = prepare(&scenario());
    let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    let s = &r.summary;
    assert!(s.torque_limit_hits > 0, "no clipping");
    assert!(
        s.torque_limit_hits <= s.steps_accepted,
        "{} hits, {} accepted steps, {} evaluations",
        s.torque_limit_hits,
        s.steps_accepted,
        s.rhs_evaluations
    );
    assert_eq!(s.torque_limit_hits, p.closed_loop.torque_limit_report().0);
}

#[test]
fn sampled_data_counts_control_samples() {
    let mut s = scenario();
    s.integrator.control_rate = Some(100.0);
    let mut p = prepare(&s);
    let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    let hits = r.summary.torque_limit_hits;
    // 2 s at 100 Hz: 200 samples; the clipped ones (the start) count once each, however
    // many steps and evaluations each sample interval takes.
    assert!(hits > 0 && hits <= 200, "{hits} hits");
    assert!(
        r.summary.steps_accepted > 200,
        "{} steps",
        r.summary.steps_accepted
    );
}
