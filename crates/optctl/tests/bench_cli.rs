//! `optctl bench` run as a process with few samples: the JSON keys, the text table, the
//! closed-loop timing, and bad input (exit code 2). Timings themselves are not checked.

mod common;

use common::{optctl, repo, stderr};

/// The timed paths as `docs/performance.md` lists them (its "What is timed" table): the
/// output has exactly these, so every timed path is documented and every documented one
/// timed.
fn documented_names() -> Vec<String> {
    let doc = std::fs::read_to_string(repo("docs/performance.md")).expect("docs/performance.md");
    let table = doc
        .split("| name | what one call computes |")
        .nth(1)
        .expect("the table of timed paths");
    let names: Vec<String> = table
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with("| `"))
        .map(|l| {
            l.split('`')
                .nth(1)
                .expect("a name in backticks")
                .to_string()
        })
        .collect();
    assert_eq!(names.len(), 11, "{names:?}");
    names
}

#[test]
fn json_has_every_timed_path() {
    for (urdf, robot, dof) in [
        ("fixtures/panda_arm.urdf", "panda", 7),
        ("fixtures/ur5_robot.urdf", "ur5", 6),
    ] {
        let path = repo(urdf);
        let o = optctl(&["bench", path.to_str().unwrap(), "--json", "--samples", "50"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
        assert_eq!(v["robot"], robot);
        assert_eq!(v["dof"], dof);
        assert_eq!(v["samples"], 50);
        let ns = v["ns_per_call"].as_object().expect("ns_per_call object");
        let mut keys: Vec<&str> = ns.keys().map(String::as_str).collect();
        keys.sort_unstable();
        let mut want = documented_names();
        want.sort_unstable();
        assert_eq!(keys, want);
        for (name, x) in ns {
            let x = x.as_f64().unwrap_or(f64::NAN);
            assert!(x.is_finite() && x > 0.0, "{name}: {x}");
        }
        let load = v["load_ms"].as_f64().unwrap_or(f64::NAN);
        assert!(load.is_finite() && load > 0.0, "load_ms {load}");
    }
}

#[test]
fn mimic_mode_changes_the_coordinates() {
    let path = repo("fixtures/corpus/panda.urdf");
    for (mode, dof) in [("coupled", 8), ("independent", 9)] {
        let o = optctl(&[
            "bench",
            path.to_str().unwrap(),
            "--json",
            "--samples",
            "20",
            "--mimic",
            mode,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
        assert_eq!(v["dof"], dof, "{mode}");
    }
}

#[test]
fn text_table_and_scenario() {
    let path = repo("fixtures/panda_arm.urdf");
    let o = optctl(&[
        "bench",
        path.to_str().unwrap(),
        "--samples",
        "20",
        "--scenario",
        "--runs",
        "1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    for name in documented_names() {
        assert!(
            text.lines().any(|l| l.starts_with(&name)),
            "{name} missing:\n{text}"
        );
    }
    assert!(text.contains("paper-fig3 closed loop"), "{text}");

    let o = optctl(&["bench", "--scenario", "--runs", "1", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let s = &v["scenario"];
    assert_eq!(s["t_end"], 10.0);
    assert_eq!(s["rtol"], 1e-9);
    assert!(s["wall_ms"].as_f64().is_some_and(|x| x > 0.0), "{s}");
    assert!(s["steps_accepted"].as_u64().is_some_and(|x| x > 0), "{s}");
    // Known parameters: J(t_end) = V0 (eq 27) up to the integration error.
    let ratio = s["J_over_V0"].as_f64().expect("J/V0");
    assert!((ratio - 1.0).abs() < 1e-3, "J/V0 = {ratio}");
}

/// `"scenario": {simulate_ms, rhs_evaluations, ns_per_rhs}` with ns_per_rhs the simulate
/// time per right-hand-side evaluation.
fn check_rhs_keys(s: &serde_json::Value) {
    let ms = s["simulate_ms"].as_f64().expect("simulate_ms");
    let evals = s["rhs_evaluations"].as_u64().expect("rhs_evaluations");
    let ns = s["ns_per_rhs"].as_f64().expect("ns_per_rhs");
    assert!(ms > 0.0 && evals > 100 && ns > 0.0, "{s}");
    let back = ns * evals as f64 * 1e-6;
    assert!(
        (back - ms).abs() <= 1e-9 * ms,
        "{ns} ns x {evals} = {back} ms vs {ms} ms"
    );
}

#[test]
fn scenario_file_is_timed_with_its_own_settings() {
    let path = repo("crates/optctl-sim/scenarios/paper-fig4.toml");
    let path = path.to_str().unwrap();
    let o = optctl(&["bench", "--scenario-file", path, "--runs", "2", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let s = &v["scenario"];
    assert!(
        s["name"]
            .as_str()
            .is_some_and(|n| n.ends_with("paper-fig4.toml")),
        "{s}"
    );
    assert_eq!(s["runs"], 2);
    assert!(s["t_end"].as_f64().is_some_and(|t| t > 0.0), "{s}");
    assert!(s["wall_ms"].as_f64() >= s["simulate_ms"].as_f64(), "{s}");
    check_rhs_keys(s);

    let o = optctl(&["bench", "--scenario", "--runs", "1", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    check_rhs_keys(&v["scenario"]);

    let o = optctl(&["bench", "--scenario-file", path, "--runs", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("ns per rhs evaluation"), "{text}");

    // The two closed-loop flags exclude each other; a missing file is bad input.
    let o = optctl(&["bench", "--scenario", "--scenario-file", path]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = optctl(&["bench", "--scenario-file", "no/such/scenario.toml"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("scenario.toml"), "{}", stderr(&o));
}

#[test]
fn bad_input_exits_with_2() {
    let o = optctl(&["bench", "no/such/robot.urdf", "--samples", "10"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("robot.urdf"), "{}", stderr(&o));

    let path = repo("fixtures/panda_arm.urdf");
    let o = optctl(&["bench", path.to_str().unwrap(), "--samples", "0"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--samples"), "{}", stderr(&o));

    // Neither a robot nor --scenario: clap's usage error, also exit code 2.
    let o = optctl(&["bench"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}
