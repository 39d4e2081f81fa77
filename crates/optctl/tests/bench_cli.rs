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

/// `--compare-mimic`: both modes in one run, every timed path with the two times and
/// their ratio; a robot without mimic joints, or with `--mimic`, is bad input.
#[test]
fn compare_mimic_times_both_modes() {
    let path = repo("fixtures/corpus/panda.urdf");
    let path = path.to_str().unwrap();
    let o = optctl(&[
        "bench",
        path,
        "--compare-mimic",
        "--json",
        "--samples",
        "20",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert_eq!(
        (v["dof"].as_u64(), v["dof_independent"].as_u64()),
        (Some(8), Some(9))
    );
    let mut want = documented_names();
    want.sort_unstable();
    for key in ["ns_per_call", "ns_per_call_independent", "ratio"] {
        let mut keys: Vec<&str> = v[key]
            .as_object()
            .expect(key)
            .keys()
            .map(String::as_str)
            .collect();
        keys.sort_unstable();
        assert_eq!(keys, want, "{key}");
    }
    for name in &want {
        let c = v["ns_per_call"][name].as_f64().unwrap_or(f64::NAN);
        let i = v["ns_per_call_independent"][name]
            .as_f64()
            .unwrap_or(f64::NAN);
        let r = v["ratio"][name].as_f64().unwrap_or(f64::NAN);
        assert!(
            c > 0.0 && i > 0.0 && (r - c / i).abs() <= 1e-12 * r,
            "{name}: {c} {i} {r}"
        );
    }
    let o = optctl(&["bench", path, "--compare-mimic", "--samples", "20"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("coupled 8 joints, independent 9 joints"),
        "{text}"
    );

    let arm = repo("fixtures/panda_arm.urdf");
    let o = optctl(&[
        "bench",
        arm.to_str().unwrap(),
        "--compare-mimic",
        "--samples",
        "20",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("no mimic joints"), "{}", stderr(&o));
    let o = optctl(&["bench", path, "--compare-mimic", "--mimic", "independent"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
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
