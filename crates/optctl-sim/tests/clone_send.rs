//! Prepared runs and closed loops are `Clone + Send + Sync`: a copy, simulated on another
//! thread, gives the original's trajectory to the bit.

use std::path::Path;

use optctl_ctrl::{AdaptiveLaw, Controller, OptimalLaw, Reference, ReferenceModel, Trajectory};
use optctl_dyn::{TwoLinkArm, UrdfDynamics};
use optctl_sim::scenario::BoxModel;
use optctl_sim::{ClosedLoop, Models, PAPER_FIG4, Plant, Prepared, Scenario, SimResult, simulate};

fn fixtures() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))
}

fn assert_send_sync<T: Send + Sync>() {}
fn assert_clone<T: Clone>() {}

#[test]
fn loops_laws_references_and_models_are_clone_send_sync() {
    assert_send_sync::<Prepared>();
    assert_send_sync::<ClosedLoop>();
    assert_send_sync::<Models>();
    assert_send_sync::<Plant>();
    assert_send_sync::<BoxModel>();
    assert_send_sync::<Box<dyn Controller>>();
    assert_send_sync::<Box<dyn Reference>>();
    assert_send_sync::<OptimalLaw<BoxModel>>();
    assert_send_sync::<AdaptiveLaw<BoxModel>>();
    assert_send_sync::<ReferenceModel>();
    assert_clone::<Prepared>();
    assert_clone::<ClosedLoop>();
    assert_clone::<Plant>();
    assert_clone::<BoxModel>();
    assert_clone::<Box<dyn Controller>>();
    assert_clone::<Box<dyn Reference>>();
    assert_clone::<OptimalLaw<BoxModel>>();
    assert_clone::<AdaptiveLaw<BoxModel>>();
    assert_clone::<AdaptiveLaw<UrdfDynamics>>();
    assert_clone::<ReferenceModel>();
}

fn run(p: &mut Prepared) -> SimResult {
    simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap()
}

/// Every number of the log and the summary, to the bit (`{:?}` of an f64 is its shortest
/// round-trip form, so equal text is equal bits, signed zeros included).
fn bits(r: &SimResult) -> String {
    format!("{:?}\n{:?}", r.log, r.summary)
}

/// The original and a copy made before the run (moved to another thread), and a copy of
/// the original made after its run, give the same log and summary.
fn check_copies(mut original: Prepared) {
    let copy = original.clone();
    let on_thread = std::thread::spawn(move || {
        let mut copy = copy;
        run(&mut copy)
    });
    let a = run(&mut original);
    let b = on_thread.join().unwrap();
    assert_eq!(bits(&a), bits(&b), "copy on another thread differs");
    // A copy of a loop that has already run (workspaces and counters written) runs like a
    // fresh one: every run starts from x0 with the counters at zero.
    let mut after = original.clone();
    let c = run(&mut after);
    assert_eq!(bits(&a), bits(&c), "copy of a used loop differs");
    assert!(a.log.len() > 10 && a.summary.rhs_evaluations > 100);
    // And so does the original run again.
    let d = run(&mut original);
    assert_eq!(bits(&a), bits(&d), "second run of the same loop differs");
}

fn prepared(text: &str, key: &str, duration: f64) -> Prepared {
    let mut s = Scenario::parse(text, key).unwrap();
    s.duration = duration;
    s.prepare(fixtures(), key).unwrap()
}

#[test]
fn panda_adaptive_copy_runs_bitwise_identically() {
    let mut s = Scenario::from_file(fixtures().join("panda-sine-payload.toml")).unwrap();
    s.duration = 0.2;
    check_copies(s.prepare(fixtures(), "panda").unwrap());
}

#[test]
fn adaptive_two_link_copy_runs_bitwise_identically() {
    check_copies(prepared(PAPER_FIG4, "paper-fig4", 2.0));
}

#[test]
fn reference_model_sampled_data_and_torque_limits_copy_runs_bitwise_identically() {
    // The reference model (4) keeps a workspace, the held controller and the clipping
    // counters are state of the loop: all are copied.
    let text = r#"
        name = "copy"
        duration = 0.3
        [plant]
        model = "urdf"
        urdf = "panda_arm.urdf"
        [weights]
        Q = [10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0]
        R = 0.1
        [reference]
        type = "model"
        K_d = 8.0
        K_p = 16.0
        r = [0.5, -0.5, 0.5, -2.0, 0.5, 1.5, 1.0]
        t_step = 0.05
        q = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
        [initial]
        q = [0.2, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
        [integrator]
        method = "rk4"
        h = 0.001
        control_rate = 500.0
        torque_limits = true
    "#;
    let p = prepared(text, "copy", 0.3);
    let mut probe = p.clone();
    assert!(
        run(&mut probe).summary.torque_limit_hits > 0,
        "no torque was clipped"
    );
    check_copies(p);
}

#[test]
fn a_loop_built_by_hand_copies_its_law_and_reference() {
    let d = optctl_core::synthesize(
        &(nalgebra::DMatrix::identity(4, 4) * 100.0),
        &(nalgebra::DMatrix::identity(2, 2) * 0.02),
        None,
    )
    .unwrap();
    let arm = || TwoLinkArm::paper(optctl_dyn::CoriolisVariant::Exact);
    let law = OptimalLaw::new(&d, arm()).unwrap();
    let mut cl = ClosedLoop::new(
        Box::new(arm()),
        Box::new(law),
        Box::new(Trajectory::Hold { q: vec![0.0, 0.0] }),
        optctl_ctrl::Monitor::new(&d, None),
        vec![],
        None,
    )
    .unwrap();
    let x0 = cl.initial_state(&[1.0, 0.5], &[0.0, 0.0], &[]).unwrap();
    let opts = optctl_sim::SimOptions {
        t_end: 1.0,
        integrator: optctl_sim::Integrator::Rk4 { h: 0.01 },
        log_rate: 50.0,
        control_period: None,
        blowup: 1e8,
    };
    let mut copy = cl.clone();
    let a = simulate(&mut cl, &x0, &opts, None).unwrap();
    let b = simulate(&mut copy, &x0, &opts, None).unwrap();
    assert_eq!(bits(&a), bits(&b));
    // The run moved the state: the final q is not the initial one.
    assert!((a.log.last().unwrap().q[0] - 1.0).abs() > 1e-3);
}
