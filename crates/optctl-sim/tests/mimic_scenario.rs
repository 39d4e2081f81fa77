//! The full Panda with its gripper (one mimic joint, coupled): the adaptive law (48)-(49)
//! on 8 coordinates, the finger coordinate tracking its own sine; V_X (50) non-increasing
//! as for the arm alone; and plant/controller models that disagree on the mimic mode are
//! refused.

use std::path::Path;

use optctl_sim::{Scenario, simulate};

fn fixtures() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))
}

fn scenario() -> Scenario {
    Scenario::from_file(fixtures().join("panda-gripper-adaptive.toml")).unwrap()
}

#[test]
fn gripper_coupled_adaptive_tracking_obeys_theorem_3() {
    let mut s = scenario();
    s.duration = 3.0;
    let mut p = s.prepare(fixtures(), "test").unwrap();
    let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    let log = &r.log;
    assert_eq!(log[0].q.len(), 8, "7 arm joints and one finger coordinate");
    let vx0 = log[0].v_x;
    assert!(
        log.windows(2).all(|w| w[1].v_x <= w[0].v_x + 1e-9 * vx0),
        "V_X increased"
    );
    assert!(
        r.summary.max_dvx_dt <= 1e-9 * vx0,
        "max dV_X/dt {}",
        r.summary.max_dvx_dt
    );
    // The finger coordinate (both fingers) follows its sine once the transient is over.
    let finger = log
        .iter()
        .filter(|row| row.t >= 1.0)
        .map(|row| (row.q[7] - row.q_r[7]).abs())
        .fold(0.0, f64::max);
    assert!(finger < 1e-6, "finger tracking error {finger}");
    let span = log
        .iter()
        .map(|row| row.q_r[7])
        .fold(f64::NEG_INFINITY, f64::max)
        - log
            .iter()
            .map(|row| row.q_r[7])
            .fold(f64::INFINITY, f64::min);
    assert!(span > 0.02, "the finger reference moves: {span}");
}

#[test]
fn plant_and_controller_must_agree_on_mimic() {
    let text = std::fs::read_to_string(fixtures().join("panda-gripper-adaptive.toml")).unwrap();
    let at = text.find("[controller.model]").unwrap();
    let (head, tail) = text.split_at(at);
    let bad = format!(
        "{head}{}",
        tail.replacen(r#"mimic = "coupled""#, r#"mimic = "independent""#, 1)
    );
    let s = Scenario::parse(&bad, "gripper.toml").unwrap();
    let e = s
        .prepare(fixtures(), "gripper.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("controller.model.mimic") && e.contains("different coordinates"),
        "{e}"
    );
    // Initial values for the mimic joint too: the error names the coordinates and mimics.
    let nine = text.replacen(
        "q = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785, 0.02]",
        "q = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785, 0.02, 0.02]",
        1,
    );
    let e = Scenario::parse(&nine, "gripper.toml")
        .unwrap()
        .prepare(fixtures(), "gripper.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("initial.q")
            && e.contains("'panda_finger_joint2' follows 'panda_finger_joint1'")
            && e.contains("mimic = \"independent\""),
        "{e}"
    );
    // An unknown mode is a parse error naming the value.
    let e = Scenario::parse(
        &text.replacen(r#"mimic = "coupled""#, r#"mimic = "loose""#, 1),
        "gripper.toml",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("loose"), "{e}");
}
