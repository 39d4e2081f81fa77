//! `optctl simulate`: the embedded Fig. 3 default, the output files and keys, and exit codes.

mod common;

use common::{assert_success, command, repo, scratch_dir, stderr};

#[test]
fn default_run_is_the_papers_fig3_and_writes_every_output() {
    let dir = scratch_dir("simulate_fig3");
    let out = command()
        .args(["simulate", "--out"])
        .arg(&dir)
        .output()
        .unwrap();
    assert_success("simulate", &out);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for key in [
        "V0",
        "J_final",
        "t_end",
        "max_dVdt",
        "max_dVXdt",
        "thetahat_final",
        "max_abs_tau",
        "rms_tracking_error",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    let v0 = summary["V0"].as_f64().unwrap();
    let j = summary["J_final"].as_f64().unwrap();
    assert!((j - v0).abs() < 1e-6 * v0, "J(10) = {j}, V0 = {v0}");
    assert!(summary["thetahat_final"].is_null());
    assert!(summary["max_dVdt"].as_f64().unwrap() < 0.0);
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let head = csv.lines().next().unwrap();
    // Columns are named by the model's joints (the paper's arm: q1, q2).
    for col in [
        "t", "q[q1]", "qd[q2]", "q_r[q1]", "tau[q2]", "u[q1]", "V", "V_X", "J",
    ] {
        assert!(
            head.split(',').any(|c| c == col),
            "no column {col} in {head}"
        );
    }
    assert_eq!(csv.lines().count(), 1 + 1001);
    assert!(std::fs::metadata(dir.join("plots.svg")).unwrap().len() > 10_000);
    assert!(
        std::fs::read(dir.join("plots.png"))
            .unwrap()
            .starts_with(b"\x89PNG")
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn adaptive_scenario_reports_thetahat() {
    let dir = scratch_dir("simulate_fig4");
    let out = command()
        .arg("simulate")
        .arg(repo("crates/optctl-sim/scenarios/paper-fig4.toml"))
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert_success("simulate", &out);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let th = summary["thetahat_final"].as_array().unwrap();
    assert_eq!(th.len(), 1);
    // Fig. 4: the load m2 = 10 kg is the plant's true value of the adapted parameter.
    assert_eq!(summary["joints"], serde_json::json!(["q1", "q2"]));
    assert_eq!(summary["effort_limits"], serde_json::json!([null, null]));
    let p = &summary["thetahat"][0];
    assert_eq!(p["name"], "link2.m");
    assert_eq!(p["unit"], "kg");
    assert_eq!(p["true"].as_f64(), Some(10.0));
    assert_eq!(p["final"].as_f64(), th[0].as_f64());
    let err = p["error"].as_f64().unwrap();
    assert_eq!(err, th[0].as_f64().unwrap() - 10.0);
    assert!(
        err.abs() > 1e-3,
        "thetahat(10) = {} should still be off 10 kg",
        th[0]
    );
    assert!(summary["max_dVXdt"].as_f64().unwrap() <= 0.0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_scenarios_exit_2_with_the_reason() {
    let dir = scratch_dir("simulate_bad");
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "duration = 1.0\nlog_rat = 3\n").unwrap();
    let out = command()
        .args(["simulate"])
        .arg(&bad)
        .arg("--out")
        .arg(dir.join("o"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("bad.toml")
            && err.contains("log_rat")
            && err.contains("did you mean `log_rate`"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
    let out = command()
        .args(["simulate", "/nonexistent/x.toml", "--out"])
        .arg(dir.join("o"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A plant URDF that loads with a warning: the run succeeds and the warning is printed once
/// on stderr (the controller shares the plant's model); `strict = true` refuses it
/// (fixtures/bad/scenario_strict_triangle.toml).
#[test]
fn the_plant_model_warnings_are_printed() {
    let dir = scratch_dir("simulate_warning");
    let urdf = repo("fixtures/bad/inertia_triangle.urdf");
    let scenario = dir.join("triangle.toml");
    std::fs::write(
        &scenario,
        format!(
            "name = \"triangle\"\nduration = 0.05\n[plant]\nmodel = \"urdf\"\nurdf = {:?}\n\
             [controller]\nlaw = \"optimal\"\n[weights]\nQ = 100.0\nR = 0.02\n[initial]\n\
             q = [0.1]\n",
            urdf.display().to_string()
        ),
    )
    .unwrap();
    let out = command()
        .arg("simulate")
        .arg(&scenario)
        .arg("--out")
        .arg(dir.join("out"))
        .arg("--quiet")
        .output()
        .unwrap();
    assert_success("simulate", &out);
    let err = stderr(&out);
    assert_eq!(
        err,
        format!(
            "warning: {}: link 'tip': principal moments 1.0000e-2, 1.0000e-2, 3.0000e-2 violate \
             the triangle inequality (I1 + I2 >= I3); loaded as written (strict mode refuses \
             it)\n",
            urdf.display()
        )
    );
}
