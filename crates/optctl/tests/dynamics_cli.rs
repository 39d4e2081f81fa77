//! `optctl dynamics` run as a process: JSON and text output on the Panda arm (checked
//! against the Pinocchio reference states), and bad input (exit code 2, clear messages).

mod common;

use common::{matrix, optctl, repo, scratch, stderr, vector};

use std::path::PathBuf;

/// Writes the first `count` Pinocchio reference states of the Panda as a states file.
fn panda_states(count: usize) -> (PathBuf, serde_json::Value) {
    let text = std::fs::read_to_string(repo("fixtures/pinocchio/panda_arm.json")).unwrap();
    let reference: serde_json::Value = serde_json::from_str(&text).unwrap();
    let samples: Vec<serde_json::Value> = reference["states"].as_array().unwrap()[..count]
        .iter()
        .map(|s| serde_json::json!({"q": s["q"], "qd": s["qd"], "qdd": s["qdd"]}))
        .collect();
    let file = scratch(
        "panda_states.json",
        &serde_json::json!({ "samples": samples }).to_string(),
    );
    (file, reference)
}

fn close(a: &[f64], b: &[f64]) -> bool {
    let scale = b.iter().fold(1e-300f64, |m, x| m.max(x.abs()));
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-9 * scale)
}

#[test]
fn json_output_matches_the_reference() {
    let (states, reference) = panda_states(3);
    let urdf = repo("fixtures/panda_arm.urdf");
    let out = optctl(&[
        "dynamics",
        urdf.to_str().unwrap(),
        "--states",
        states.to_str().unwrap(),
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON on stdout");
    assert_eq!(doc["robot"], "panda");
    assert_eq!(doc["joints"], reference["joint_names"]);
    assert_eq!(vector(&doc["gravity"]), [0.0, 0.0, -9.81]);
    let samples = doc["samples"].as_array().unwrap();
    assert_eq!(samples.len(), 3);
    for (k, s) in samples.iter().enumerate() {
        let r = &reference["states"][k];
        assert!(
            close(&vector(&s["tau"]), &vector(&r["tau"])),
            "tau, sample {k}"
        );
        assert!(close(&vector(&s["G"]), &vector(&r["G"])), "G, sample {k}");
        for key in ["M", "C", "Mdot"] {
            let (a, b) = (matrix(&s[key]), matrix(&r[key]));
            assert_eq!(a.len(), 7);
            let flat = |m: &Vec<Vec<f64>>| m.iter().flatten().copied().collect::<Vec<_>>();
            assert!(close(&flat(&a), &flat(&b)), "{key}, sample {k}");
        }
    }
}

#[test]
fn text_output_and_default_velocities() {
    let states = scratch(
        "text_states.json",
        r#"{"samples": [{"q": [0, 0.1, 0, -1.5, 0, 1.6, 0.7]}]}"#,
    );
    let urdf = repo("fixtures/panda_arm.urdf");
    let out = optctl(&[
        "dynamics",
        urdf.to_str().unwrap(),
        "--states",
        states.to_str().unwrap(),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.starts_with("robot panda (7 joints), gravity [0, 0, -9.81]"),
        "{text}"
    );
    for part in [
        "joints: panda_joint1, panda_joint2",
        "sample 0",
        "  tau ",
        "  G ",
        "  M ",
        "  C ",
        "  Mdot ",
    ] {
        assert!(text.contains(part), "'{part}' missing:\n{text}");
    }
    // qd = 0: C and Mdot vanish, tau = G.
    let out = optctl(&[
        "dynamics",
        urdf.to_str().unwrap(),
        "--states",
        states.to_str().unwrap(),
        "--json",
    ]);
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let s = &doc["samples"][0];
    assert!(matrix(&s["C"]).iter().flatten().all(|x| *x == 0.0));
    assert!(matrix(&s["Mdot"]).iter().flatten().all(|x| *x == 0.0));
    assert!(close(&vector(&s["tau"]), &vector(&s["G"])));
}

#[test]
fn a_urdf_that_does_not_load_is_bad_input() {
    let states = scratch("any_states.json", r#"{"samples": [{"q": [0]}]}"#);
    let bad = scratch(
        "bad_robot.urdf",
        r#"<robot name="x"><link name="a"/><link name="b"/></robot>"#,
    );
    let out = optctl(&[
        "dynamics",
        bad.to_str().unwrap(),
        "--states",
        states.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("bad_robot.urdf") && err.contains("several root links"),
        "{err}"
    );
    let out = optctl(&[
        "dynamics",
        "/nonexistent/robot.urdf",
        "--states",
        states.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("/nonexistent/robot.urdf"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn bad_states_are_bad_input() {
    let urdf = repo("fixtures/ur5_robot.urdf");
    let run = |name: &str, text: &str| {
        let states = scratch(name, text);
        let out = optctl(&[
            "dynamics",
            urdf.to_str().unwrap(),
            "--states",
            states.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{text}");
        stderr(&out)
    };
    let ok = "[0, 0, 0, 0, 0, 0]";
    let err = run(
        "short.json",
        &format!(r#"{{"samples": [{{"q": {ok}}}, {{"q": {ok}, "qd": [1, 2]}}]}}"#),
    );
    assert!(
        err.contains("short.json")
            && err.contains("sample 1: qd has 2 values, the robot has 6 joints"),
        "{err}"
    );
    let err = run(
        "null.json",
        &format!(r#"{{"samples": [{{"q": {ok}, "qdd": [0, 0, null, 0, 0, 0]}}]}}"#),
    );
    assert!(
        err.contains("sample 0: qdd[2] = null is not a finite number"),
        "{err}"
    );
    let err = run(
        "string.json",
        r#"{"samples": [{"q": [0, 0, 0, 0, "NaN", 0]}]}"#,
    );
    assert!(
        err.contains("sample 0: q[4] = \"NaN\" is not a finite number"),
        "{err}"
    );
    let err = run("nan.json", r#"{"samples": [{"q": [0, 0, 0, 0, NaN, 0]}]}"#);
    assert!(
        err.contains("nan.json: not valid JSON") && err.contains("finite JSON numbers"),
        "{err}"
    );
    let err = run(
        "huge.json",
        r#"{"samples": [{"q": [0, 0, 0, 0, 1e999, 0]}]}"#,
    );
    assert!(err.contains("number out of range"), "{err}");
    let err = run("noq.json", r#"{"samples": [{"qd": [0, 0, 0, 0, 0, 0]}]}"#);
    assert!(err.contains("sample 0: q is missing"), "{err}");
    let err = run(
        "key.json",
        &format!(r#"{{"samples": [{{"q": {ok}, "tau": {ok}}}]}}"#),
    );
    assert!(err.contains("sample 0: unknown key \"tau\""), "{err}");
    let err = run("shape.json", "[1, 2]");
    assert!(
        err.contains("not a states file") && err.contains("expected a JSON object"),
        "{err}"
    );
    for (name, text, reason) in [
        (
            "top_key.json",
            r#"{"samples": [], "rate": 1}"#,
            "unknown key \"rate\"",
        ),
        (
            "no_samples.json",
            r#"{"samples": 3}"#,
            "no \"samples\" array",
        ),
        (
            "not_object.json",
            r#"{"samples": [[0]]}"#,
            "sample 0 is not an object",
        ),
        (
            "twice.json",
            r#"{"samples": [], "samples": []}"#,
            "duplicate field `samples`",
        ),
    ] {
        let err = run(name, text);
        assert!(
            err.contains(name) && err.contains("not a states file") && err.contains(reason),
            "{name}: {err}"
        );
    }
    let err = run("q_number.json", r#"{"samples": [{"q": 0}]}"#);
    assert!(err.contains("sample 0: q is not an array"), "{err}");
}

/// `--mimic`: the full Panda (the second finger follows the first) in coupled coordinates
/// equals the independent model reduced, `P' X P`, with `q_full = P q`; the JSON names the
/// coupling.
#[test]
fn mimic_coupled_is_the_reduced_independent_model() {
    let urdf = repo("fixtures/corpus/panda.urdf");
    let q = [0.1, -0.3, 0.2, -1.9, 0.3, 1.4, 0.6, 0.021];
    let qd = [0.3, -0.2, 0.1, 0.4, -0.5, 0.2, 0.7, 0.05];
    let qdd = [1.0, -0.5, 0.3, 0.2, -0.1, 0.4, 0.9, 0.2];
    let full = |x: &[f64]| {
        let mut v = x.to_vec();
        v.push(x[7]);
        v
    };
    let coupled_states = scratch(
        "panda_mimic_coupled.json",
        &serde_json::json!({"samples": [{"q": q, "qd": qd, "qdd": qdd}]}).to_string(),
    );
    let full_states = scratch(
        "panda_mimic_full.json",
        &serde_json::json!({"samples": [{"q": full(&q), "qd": full(&qd), "qdd": full(&qdd)}]})
            .to_string(),
    );
    let run = |states: &PathBuf, mode: &str| {
        let out = optctl(&[
            "dynamics",
            urdf.to_str().unwrap(),
            "--states",
            states.to_str().unwrap(),
            "--json",
            "--mimic",
            mode,
        ]);
        assert!(out.status.success(), "{}", stderr(&out));
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let c = run(&coupled_states, "coupled");
    let f = run(&full_states, "independent");
    assert_eq!(c["joints"].as_array().unwrap().len(), 8);
    assert_eq!(f["joints"].as_array().unwrap().len(), 9);
    assert_eq!(
        c["mimic"],
        serde_json::json!([{"joint": "panda_finger_joint2", "follows": "panda_finger_joint1",
            "multiplier": 1.0, "offset": 0.0}])
    );
    assert_eq!(f["mimic"], serde_json::json!([]));
    let (sc, sf) = (&c["samples"][0], &f["samples"][0]);
    // P' x: the last (follower) entry adds onto the finger coordinate.
    let reduce = |x: Vec<f64>| {
        let mut r = x[..8].to_vec();
        r[7] += x[8];
        r
    };
    assert!(
        close(&vector(&sc["tau"]), &reduce(vector(&sf["tau"]))),
        "tau"
    );
    assert!(close(&vector(&sc["G"]), &reduce(vector(&sf["G"]))), "G");
    for key in ["M", "C", "Mdot"] {
        let (a, b) = (matrix(&sc[key]), matrix(&sf[key]));
        let rows: Vec<Vec<f64>> = b.into_iter().map(reduce).collect();
        let mut red = rows[..8].to_vec();
        for j in 0..8 {
            red[7][j] += rows[8][j];
        }
        let flat = |m: &Vec<Vec<f64>>| m.iter().flatten().copied().collect::<Vec<_>>();
        assert!(close(&flat(&a), &flat(&red)), "{key}");
    }
    // In coupled mode a states file naming the mimic joint is an error naming it.
    let named = scratch(
        "panda_mimic_named.json",
        &serde_json::json!({"joints": f["joints"], "samples": [{"q": full(&q)}]}).to_string(),
    );
    let out = optctl(&[
        "dynamics",
        urdf.to_str().unwrap(),
        "--states",
        named.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(
        e.contains(
            "joint 'panda_finger_joint2' is a mimic joint (it follows 'panda_finger_joint1')"
        ) && e.contains("--mimic independent"),
        "{e}"
    );
    // A bad mode is a usage error (exit 2).
    let out = optctl(&[
        "dynamics",
        urdf.to_str().unwrap(),
        "--states",
        coupled_states.to_str().unwrap(),
        "--mimic",
        "loose",
    ]);
    assert_eq!(out.status.code(), Some(2));
}
