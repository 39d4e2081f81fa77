//! `optctl regressor` and `optctl codegen` run as processes: the standard regressor of the
//! Panda against Pinocchio's `computeJointTorqueRegressor`, every kind against the library,
//! psi and psi0 of the paper's arm (eqs 57-58), the symbolic output, the generated code,
//! and bad input (exit code 2, messages naming the file, sample and field).

mod common;

use common::{json_out, matrix, optctl, repo, scratch, stderr, stdout, vector};

use nalgebra::DMatrix;
use optctl_dyn::regressor::{regressor_paper, regressor_slotine_li};
use optctl_dyn::{Data, Model};
use serde_json::{Value, json};
use std::path::PathBuf;

#[test]
fn standard_regressor_of_the_panda_equals_pinocchio() {
    let text = std::fs::read_to_string(repo("fixtures/pinocchio/panda_arm.json")).unwrap();
    let reference: Value = serde_json::from_str(&text).unwrap();
    let model = Model::from_urdf_file(repo("fixtures/panda_arm.urdf")).unwrap();
    // The Panda is a chain: Pinocchio's joint order is ours.
    let names: Vec<&str> = reference["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert_eq!(names, model.joint_names());
    let states = &reference["states"].as_array().unwrap()[..8];
    let samples: Vec<Value> = states
        .iter()
        .map(|s| json!({"q": s["q"], "qd": s["qd"], "qdd": s["qdd"]}))
        .collect();
    let file = scratch(
        "regressor_panda_states.json",
        &json!({ "samples": samples }).to_string(),
    );
    let out = json_out(&[
        "regressor",
        repo("fixtures/panda_arm.urdf").to_str().unwrap(),
        "--states",
        file.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out["joints"].as_array().unwrap().len(), 7);
    assert_eq!(out["bodies"][6], "panda_link7");
    assert_eq!(out["param_names"][0], "panda_link1.m");
    assert_eq!(out["param_names"][69], "panda_link7.Izz");
    let params = vector(&out["params"]);
    assert_eq!(params.len(), 70);
    for (a, b) in params.iter().zip(model.params()) {
        assert!((a - b).abs() <= 1e-15 * b.abs(), "{a} vs {b}");
    }
    for (k, st) in states.iter().enumerate() {
        let y = matrix(&out["samples"][k]["Y"]);
        let want = matrix(&st["regressor"]);
        let scale = want.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
        let err = y
            .iter()
            .flatten()
            .zip(want.iter().flatten())
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(err <= 1e-9 * scale, "sample {k}: {err:e} (scale {scale})");
    }
}

#[test]
fn slotine_li_and_paper_kinds_equal_the_library() {
    let urdf = repo("fixtures/ur5_robot.urdf");
    let model = Model::from_urdf_file(&urdf).unwrap();
    let mut data = Data::new(&model);
    let (q, qd, v, a) = (
        [0.3, -1.2, 0.7, 2.0, -0.4, 1.1],
        [0.5, -0.3, 1.2, -0.8, 0.2, 0.9],
        [-0.6, 0.4, 0.1, 1.5, -1.0, 0.3],
        [1.0, -2.0, 0.5, 0.25, -0.75, 1.5],
    );
    let file = scratch(
        "regressor_ur5_sl.json",
        &json!({"samples": [{"q": q, "qd": qd, "v": v, "a": a}]}).to_string(),
    );
    let out = json_out(&[
        "regressor",
        urdf.to_str().unwrap(),
        "--states",
        file.to_str().unwrap(),
        "--kind",
        "slotine-li",
        "--json",
    ]);
    let mut y = DMatrix::zeros(6, 60);
    regressor_slotine_li(&model, &mut data, &q, &qd, &v, &a, &mut y);
    let got = matrix(&out["samples"][0]["Y"]);
    for i in 0..6 {
        for j in 0..60 {
            assert!((got[i][j] - y[(i, j)]).abs() <= 1e-15 * (1.0 + y[(i, j)].abs()));
        }
    }
    let file = scratch(
        "regressor_ur5_paper.json",
        &json!({"samples": [{"q": q, "qd": qd, "a": a, "z": v}]}).to_string(),
    );
    let out = json_out(&[
        "regressor",
        urdf.to_str().unwrap(),
        "--states",
        file.to_str().unwrap(),
        "--kind",
        "paper",
        "--t11",
        "1.5",
        "--unknown",
        "wrist_3_link",
        "--json",
    ]);
    regressor_paper(&model, &mut data, &q, &qd, &a, &v, 1.5, &mut y);
    let got = matrix(&out["samples"][0]["Y"]);
    let psi = matrix(&out["samples"][0]["psi"]);
    let psi0 = vector(&out["samples"][0]["psi0"]);
    let theta = model.params();
    assert_eq!(out["unknown"].as_array().unwrap().len(), 10);
    assert_eq!(out["unknown"][0], "wrist_3_link.m");
    for i in 0..6 {
        for j in 0..60 {
            assert!((got[i][j] - y[(i, j)]).abs() <= 1e-15 * (1.0 + y[(i, j)].abs()));
        }
        // psi theta_u + psi0 = Y theta.
        let full: f64 = (0..60).map(|j| y[(i, j)] * theta[j]).sum();
        let split: f64 = (0..10).map(|c| psi[i][c] * theta[50 + c]).sum::<f64>() + psi0[i];
        assert!((full - split).abs() <= 1e-12 * (1.0 + full.abs()));
    }
}

/// psi of eq (57) and psi0 of eq (58) (m1 = 1, l1 = l2 = 1, g = 9.81), theta = m2.
fn eqs_57_58(q: &[f64], qd: &[f64], a: &[f64], z: &[f64], t11: f64) -> [f64; 4] {
    let (s1, c1, s2, c2) = (q[0].sin(), q[0].cos(), q[1].sin(), q[1].cos());
    let v2 = [t11 * qd[0] - z[0], t11 * qd[1] - z[1]];
    let d = 0.5 * (c1 * s2 - s1 * c2) * (qd[0] - qd[1]);
    [
        a[0] + (s1 * s2 + c1 * c2) * a[1] + d * v2[1] - t11 * 9.81 * s1,
        (s1 * s2 + c1 * c2) * a[0] + a[1] + d * v2[0] - t11 * 9.81 * s2,
        a[0] - t11 * 9.81 * s1,
        0.0,
    ]
}

#[test]
fn paper_arm_psi_and_psi0_are_eqs_57_58() {
    let states = [
        ([0.3, -1.1], [0.7, -2.0], [1.0, 0.5], [0.1, 0.2]),
        ([2.5, 0.4], [-1.3, 0.9], [-0.4, 2.2], [-0.7, 1.4]),
    ];
    let samples: Vec<Value> = states
        .iter()
        .map(|(q, qd, a, z)| json!({"q": q, "qd": qd, "a": a, "z": z}))
        .collect();
    let file = scratch(
        "regressor_paper_arm.json",
        &json!({ "samples": samples }).to_string(),
    );
    let t11 = std::f64::consts::SQRT_2;
    let out = json_out(&[
        "regressor",
        "paper-two-link",
        "--states",
        file.to_str().unwrap(),
        "--kind",
        "paper",
        "--t11",
        &t11.to_string(),
        "--unknown",
        "link2.m",
        "--json",
    ]);
    assert_eq!(vector(&out["params"]), [1.0, 10.0]);
    for (k, (q, qd, a, z)) in states.iter().enumerate() {
        let want = eqs_57_58(q, qd, a, z, t11);
        let psi = matrix(&out["samples"][k]["psi"]);
        let psi0 = vector(&out["samples"][k]["psi0"]);
        let got = [psi[0][0], psi[1][0], psi0[0], psi0[1]];
        for i in 0..4 {
            assert!((got[i] - want[i]).abs() < 1e-12, "sample {k} entry {i}");
        }
    }
}

#[test]
fn symbolic_output_of_the_paper_arm() {
    let o = optctl(&[
        "regressor",
        "paper-two-link",
        "--symbolic",
        "--kind",
        "paper",
        "--unknown",
        "link2.m",
        "--simplify",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("C = 1/2 Mdot, the paper's example model (eq 55)"),
        "{text}"
    );
    let line = |prefix: &str| {
        text.lines()
            .find(|l| l.starts_with(prefix))
            .unwrap_or_else(|| panic!("no {prefix} in\n{text}"))
            .to_string()
    };
    // psi_1 of eq (57): l1^2 v11 + l1 l2 cos(q1 - q2) v12 + ... - t11 g l1 s1.
    let psi1 = line("psi[0, 0] (link2.m) = ");
    for term in ["a0", "9.81*t_11*sin(q0)", "a1*cos(q0 - q1)"] {
        assert!(psi1.contains(term), "{term} not in {psi1}");
    }
    // psi0 of eq (58): m1 l1^2 v11 - m1 t11 l1 g s1, and 0.
    assert_eq!(line("psi0[0] = "), "psi0[0] = a0 - 9.81*t_11*sin(q0)");
    assert_eq!(line("psi0[1] = "), "psi0[1] = 0");

    let o = optctl(&["regressor", "paper-two-link", "--symbolic", "--latex"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let tex = stdout(&o);
    assert!(tex.starts_with("% standard regressor"), "{tex}");
    assert!(tex.contains("Y_{1,\\,\\mathrm{link2.m}} &= "), "{tex}");
    assert!(tex.contains("\\ddot{q}_{1}"), "{tex}");

    let o = optctl(&[
        "regressor",
        repo("fixtures/ur5_robot.urdf").to_str().unwrap(),
        "--symbolic",
        "--kind",
        "slotine-li",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let t = stdout(&o);
    assert!(
        t.contains("Y[0, shoulder_link.Izz] = "),
        "{}",
        &t[..500.min(t.len())]
    );
    assert!(t.lines().last().unwrap().ends_with("entries are zero"));
}

#[test]
fn codegen_writes_the_committed_panda_function() {
    for kind in ["standard", "slotine-li", "paper"] {
        let file = kind.replace('-', "_");
        let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("panda_{file}.rs"));
        let o = optctl(&[
            "codegen",
            repo("fixtures/panda_arm.urdf").to_str().unwrap(),
            "--kind",
            kind,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stdout(&o).contains(&format!("pub fn regressor_{file}(q: &[f64; 7]")));
        let committed = std::fs::read_to_string(repo(&format!(
            "crates/optctl-dyn/benches/generated/panda_{file}.rs"
        )))
        .unwrap();
        assert!(
            std::fs::read_to_string(&out).unwrap() == committed,
            "{kind}"
        );
    }
    let o = optctl(&[
        "codegen",
        "paper-two-link",
        "--out",
        "/nonexistent/dir/x.rs",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("/nonexistent/dir/x.rs: cannot write"));
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad_name.rs");
    let o = optctl(&[
        "codegen",
        "paper-two-link",
        "--out",
        out.to_str().unwrap(),
        "--name",
        "t1",
    ]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn bad_input_is_exit_code_2_with_file_sample_and_field() {
    let urdf = repo("fixtures/paper_two_link.urdf");
    let urdf = urdf.to_str().unwrap();
    let run = |name: &str, text: &str, extra: &[&str]| {
        let f = scratch(name, text);
        let mut args = vec!["regressor", urdf, "--states", f.to_str().unwrap()];
        args.extend_from_slice(extra);
        let o = optctl(&args);
        (o.status.code(), stderr(&o), f)
    };
    let ok = r#"{"samples": [{"q": [0, 0], "qd": [0, 0], "qdd": [0, 0]}]}"#;
    let (code, err, _) = run("r_ok.json", ok, &[]);
    assert_eq!(code, Some(0), "{err}");
    for (name, text, extra, needle) in [
        (
            "r_missing.json",
            r#"{"samples": [{"qd": [0, 0], "qdd": [0, 0]}]}"#,
            &[][..],
            "sample 0: q is missing (--kind standard needs q; qd, qdd default to zeros)",
        ),
        (
            "r_length.json",
            r#"{"samples": [{"q": [0, 0], "qd": [0, 0], "qdd": [0, 0]}, {"q": [0], "qd": [0, 0], "qdd": [0, 0]}]}"#,
            &[],
            "sample 1: q has 1 values, the robot has 2 joints",
        ),
        (
            "r_nonfinite.json",
            r#"{"samples": [{"q": [0, 0], "qd": [0, "x"], "qdd": [0, 0]}]}"#,
            &[],
            "sample 0: qd[1] = \"x\" is not a finite number",
        ),
        (
            "r_kind.json",
            r#"{"samples": [{"q": [0, 0], "qd": [0, 0], "v": [0, 0], "a": [0, 0]}]}"#,
            &["--kind", "paper", "--t11", "1"],
            "sample 0: unknown key \"v\" (the inputs of --kind paper are q, qd, a, z)",
        ),
        (
            "r_t11.json",
            r#"{"samples": []}"#,
            &["--kind", "paper"],
            "needs --t11",
        ),
        ("r_json.json", "{", &[], "not valid JSON"),
        (
            "r_key.json",
            r#"{"states": []}"#,
            &[],
            "unknown key \"states\"",
        ),
        ("r_unknown.json", ok, &["--unknown", "link3"], "--unknown: "),
    ] {
        let (code, err, f) = run(name, text, extra);
        assert_eq!(code, Some(2), "{name}: {err}");
        assert!(err.contains(needle), "{name}: {err}");
        if !needle.starts_with("--") {
            assert!(err.contains(f.to_str().unwrap()), "{name}: {err}");
        }
    }
    for args in [
        &["regressor", "paper-two-link"][..],
        &["regressor", "paper-two-link", "--symbolic", "--json"],
        &["regressor", "no/such/robot.urdf", "--symbolic"],
        &["regressor", "paper-two-link", "--symbolic", "--t11", "1"],
    ] {
        let o = optctl(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).starts_with("error: "), "{args:?}");
    }
}
