//! `optctl design`, `synth --urdf` and the shorthands, and the warnings of `simulate`
//! (stderr, summary.json, `--deny-warnings`) run as a process.

mod common;

use common::{
    assert_success, json_out, matrix, optctl, repo, scratch, scratch_dir, stderr, stdout,
};

fn path(p: &str) -> String {
    repo(p).to_str().expect("utf-8").to_string()
}

#[test]
fn design_prints_the_closed_form_and_round_trips() {
    let urdf = path("fixtures/panda_arm.urdf");
    let q0 = "0,-0.785,0,-2.356,0,1.571,0.785";
    let v = json_out(&["design", &urdf, "--q0", q0, "--lambda-q", "2", "--json"]);
    assert_eq!(v["lambda_z"].as_f64(), Some(10.0), "default 5 lambda_q");
    let (t11, t12, k, q) = (
        matrix(&v["T11"]),
        matrix(&v["T12"]),
        matrix(&v["K"]),
        matrix(&v["Q"]),
    );
    let n = 7;
    for i in 0..n {
        for j in 0..n {
            let d = if i == j { 1.0 } else { 0.0 };
            assert!((t11[i][j] - d).abs() < 1e-12, "T11");
            assert!((t12[i][j] - 2.0 * d).abs() < 1e-11, "T12");
            // K = lambda_q lambda_z M0 = lambda_q Q11.
            assert!(
                (k[i][j] - 2.0 * q[i][j]).abs() < 1e-10 * (1.0 + k[i][j].abs()),
                "K"
            );
        }
    }
    let tc = v["time_constants"].as_array().unwrap();
    assert_eq!(tc[3]["joint"], "panda_joint4");
    assert!((tc[3]["slow_time_constant"].as_f64().unwrap() - 0.5).abs() < 1e-9);
    assert!((tc[3]["fast_time_constant"].as_f64().unwrap() - 0.1).abs() < 1e-9);
    // The text output is TOML whose [weights] give T11 = I exactly when read back.
    let o = optctl(&["design", &urdf, "--q0", q0, "--lambda-q", "2"]);
    assert_success("design", &o);
    let text = stdout(&o);
    let doc: toml::Value = toml::from_str(&text).expect("TOML");
    let w = toml::to_string(&doc["weights"]).unwrap();
    let f = scratch("designed_weights.toml", &w);
    let s = json_out(&["synth", f.to_str().unwrap(), "--json"]);
    assert_eq!(
        s["scalar_t11"].as_f64(),
        Some(1.0),
        "R Q11 = I after the round trip"
    );
}

#[test]
fn design_caps_lambda_z_for_the_control_rate() {
    let urdf = path("fixtures/panda_arm.urdf");
    let v = json_out(&[
        "design",
        &urdf,
        "--lambda-q",
        "2",
        "--lambda-z",
        "500",
        "--control-rate",
        "100",
        "--json",
    ]);
    assert_eq!(v["lambda_z"].as_f64(), Some(98.0));
    assert_eq!(v["lambda_z_capped"].as_bool(), Some(true));
    let o = optctl(&[
        "design",
        &urdf,
        "--lambda-q",
        "200",
        "--control-rate",
        "100",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("too fast for a 100 Hz controller"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn synth_accepts_scenario_shorthands_and_prints_time_constants() {
    // The paper's example as shorthands: Q = 100 I4 (diagonal), R = 0.02 I2.
    let f = scratch("short.toml", "Q = [100.0, 100.0, 100.0, 100.0]\nR = 0.02\n");
    let v = json_out(&["synth", f.to_str().unwrap(), "--json"]);
    assert!((v["scalar_t11"].as_f64().unwrap() - 2f64.sqrt()).abs() < 1e-12);
    let both = scratch("both_scalar.toml", "Q = 100.0\nR = 0.02\n");
    let o = optctl(&["synth", both.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("joint count is unknown"),
        "{}",
        stderr(&o)
    );
    // With --urdf the joint count comes from the robot, and the time constants are named.
    let urdf = path("fixtures/panda_arm.urdf");
    let f = scratch(
        "panda_w.toml",
        "Q = [10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0]\nR = 0.1\n",
    );
    let v = json_out(&["synth", f.to_str().unwrap(), "--urdf", &urdf, "--json"]);
    let tc = v["time_constants"].as_array().unwrap();
    assert_eq!(tc.len(), 7);
    assert_eq!(tc[0]["joint"], "panda_joint1");
    // Slow rate eig(Q11^-1 K) = sqrt(Q22 / Q11) = 10 for these diagonal weights.
    for t in tc {
        assert!((t["slow"].as_f64().unwrap() - 0.1).abs() < 1e-9, "{t}");
    }
    let o = optctl(&["synth", f.to_str().unwrap(), "--urdf", &urdf]);
    assert_success("synth --urdf", &o);
    assert!(
        stdout(&o).contains("\"panda_joint7\" = { slow = "),
        "{}",
        stdout(&o)
    );
}

fn simulate(fixture: &str, out: &str, deny: bool) -> std::process::Output {
    let dir = scratch_dir(out);
    let sc = path(fixture);
    let mut args = vec![
        "simulate",
        sc.as_str(),
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ];
    if deny {
        args.push("--deny-warnings");
    }
    optctl(&args)
}

#[test]
fn unstable_1khz_runs_warn_and_deny_warnings_fails() {
    for (fixture, name) in [
        ("fixtures/z1-waypoints-1khz.toml", "z1"),
        ("fixtures/so100-hold-1khz.toml", "so100"),
    ] {
        let o = simulate(fixture, &format!("diag_{name}"), false);
        assert_success(fixture, &o);
        let err = stderr(&o);
        assert!(
            err.contains("warning: sampled_data_unstable")
                && err.contains("largest stable control period is"),
            "{fixture}: {err}"
        );
        let dir =
            std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("diag_{name}"));
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap())
                .unwrap();
        let ws = summary["warnings"].as_array().unwrap();
        assert!(
            ws.iter().any(|w| w["kind"] == "sampled_data_unstable"),
            "{fixture}"
        );
        for w in ws {
            let keys: Vec<&String> = w.as_object().unwrap().keys().collect();
            assert_eq!(keys, ["joint", "kind", "message", "t"]);
        }
        eprintln!(
            "{fixture}: {} warnings; rms {}",
            ws.len(),
            summary["rms_tracking_error"]
        );
        let o = simulate(fixture, &format!("diag_{name}_deny"), true);
        assert_eq!(o.status.code(), Some(1), "{fixture}: {}", stderr(&o));
        assert!(stderr(&o).contains("--deny-warnings"));
    }
}

#[test]
fn divergence_names_the_joint_and_the_cause() {
    let text = std::fs::read_to_string(repo("fixtures/z1-waypoints-1khz.toml"))
        .unwrap()
        .replace("torque_limits = true", "torque_limits = false")
        .replace(
            "urdf = \"corpus/z1.urdf\"",
            &format!("urdf = {:?}", path("fixtures/corpus/z1.urdf")),
        )
        .replace(
            "file = \"z1-waypoints.csv\"",
            &format!("file = {:?}", path("fixtures/z1-waypoints.csv")),
        );
    let f = scratch("z1_noclip.toml", &text);
    let dir = scratch_dir("diag_z1_noclip");
    let o = optctl(&[
        "simulate",
        f.to_str().unwrap(),
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("simulation diverged") && err.contains("the closed loop is unstable"),
        "{err}"
    );
    let names = [
        "joint1",
        "joint2",
        "joint3",
        "joint4",
        "joint5",
        "joint6",
        "jointGripper",
    ];
    assert!(
        names.iter().any(|n| err.contains(&format!("[{n}]|"))),
        "{err}"
    );
    assert!(!err.contains("qd[6]") && !err.contains("q[6]"), "{err}");
}
