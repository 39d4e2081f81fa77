//! Every class of bad input, run through the built `optctl` binary on the fixtures in
//! `fixtures/bad/`: bad input exits with code 2, a failed run with code 1, and stderr
//! names the file, the element and the reason, without a panic or a backtrace (the tests
//! run the binary with `RUST_BACKTRACE=1`, so a panic would show one).

mod common;

use std::path::Path;
use std::process::Output;

use common::{command, repo};

/// `fixtures/bad/NAME`, relative to the repository root (the tests run there).
fn bad(name: &str) -> String {
    format!("fixtures/bad/{name}")
}

fn optctl(args: &[&str]) -> Output {
    command()
        .args(args)
        .current_dir(repo(""))
        .env("RUST_BACKTRACE", "1")
        .output()
        .expect("run optctl")
}

fn out_dir(name: &str) -> String {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("bad_input_cli")
        .join(name);
    dir.display().to_string()
}

/// Exit code `code`; stderr holds every part, starts with `error: ` (after warnings), and
/// shows no panic.
fn check(what: &str, o: &Output, code: i32, parts: &[&str]) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(
        o.status.code(),
        Some(code),
        "{what}: exit code; stderr:\n{err}"
    );
    // The stability diagnosis may warn before a failed run: only `warning: ` lines
    // precede the error.
    let first_error = err.find("error: ");
    assert!(
        first_error.is_some_and(|i| err[..i].lines().all(|l| l.starts_with("warning: "))),
        "{what}: stderr:\n{err}"
    );
    for bad in [
        "panicked",
        "stack backtrace",
        "RUST_BACKTRACE",
        "thread 'main'",
    ] {
        assert!(!err.contains(bad), "{what}: '{bad}' in stderr:\n{err}");
    }
    for p in parts {
        assert!(err.contains(p), "{what}: '{p}' missing from stderr:\n{err}");
    }
}

/// One bad URDF per class: the fixture and what its message must contain.
const URDFS: &[(&str, &[&str])] = &[
    ("not_xml.urdf", &["not a URDF robot", "XML error near line"]),
    (
        "not_robot.urdf",
        &["not a URDF robot", "<world>", "expected <robot>"],
    ),
    ("empty_robot.urdf", &["not a URDF robot", "no <link>"]),
    ("duplicate_link.urdf", &["duplicate link name 'arm'"]),
    ("duplicate_joint.urdf", &["duplicate joint name 'j1'"]),
    (
        "missing_link.urdf",
        &["joint 'shoulder'", "child link 'forearm' does not exist"],
    ),
    ("cycle.urdf", &["cycle through link '", "(joint 'j_"]),
    ("no_root.urdf", &["no root link"]),
    ("several_roots.urdf", &["several root links (base, stray)"]),
    (
        "several_parents.urdf",
        &[
            "link 'b'",
            "child of several joints",
            "'j_base_b'",
            "'j_a_b'",
        ],
    ),
    (
        "floating_joint.urdf",
        &["joint 'free_floating'", "'floating' is not supported"],
    ),
    (
        "planar_joint.urdf",
        &["joint 'free_planar'", "'planar' is not supported"],
    ),
    (
        "spherical_joint.urdf",
        &["joint 'free_spherical'", "'spherical' is not supported"],
    ),
    (
        "unknown_joint_type.urdf",
        &["joint 'hip'", "'ball' is not supported"],
    ),
    (
        "mimic_cycle.urdf",
        &[
            "mimic joint 'finger_joint1'",
            "the mimic joints form a cycle: finger_joint1 -> finger_joint2 -> finger_joint1",
        ],
    ),
    ("zero_axis.urdf", &["joint 'slide'", "<axis> is zero"]),
    ("negative_mass.urdf", &["link 'tip'", "negative mass -1.5"]),
    (
        "nan_mass.urdf",
        &["link 'tip' <mass>", "value=\"NaN\"", "not finite"],
    ),
    (
        "inf_inertia.urdf",
        &["link 'tip' <inertia>", "ixx=\"inf\"", "not finite"],
    ),
    (
        "nan_origin.urdf",
        &["joint 'shoulder' <origin>", "xyz=\"0 NaN 0\"", "not finite"],
    ),
    (
        "trailing_junk_scalar.urdf",
        &["link 'tip' <mass>", "value=\"1.0kg\"", "is not a number"],
    ),
    (
        "trailing_junk_vector.urdf",
        &[
            "joint 'shoulder' <origin>",
            "xyz=\"0 0 1abc 2\"",
            "is not 3 numbers",
        ],
    ),
    (
        "wrong_component_count.urdf",
        &[
            "joint 'shoulder' <origin>",
            "rpy=\"0 0\"",
            "is not 3 numbers",
        ],
    ),
    ("no_moving_joint.urdf", &["no moving"]),
    (
        "deep_nesting.urdf",
        &[
            "not a URDF robot",
            "nested more than 128 levels deep",
            "<gazebo> at line",
        ],
    ),
    (
        "overflow_inertial.urdf",
        &["link 'tip' <inertial>", "overflow"],
    ),
    (
        "overflow_origin.urdf",
        &["joint 'j1'", "not finite", "too large"],
    ),
];

/// The URDF errors, through both commands that load a URDF with a states file.
#[test]
fn bad_urdfs_through_dynamics_and_regressor() {
    let states = bad("states_one_joint.json");
    for command in ["dynamics", "regressor"] {
        for (name, parts) in URDFS {
            let urdf = bad(name);
            let o = optctl(&[command, &urdf, "--states", &states]);
            let mut all = vec![urdf.as_str()];
            all.extend_from_slice(parts);
            check(&format!("{command} {name}"), &o, 2, &all);
            assert!(o.stdout.is_empty(), "{command} {name}: output on stdout");
        }
    }
    let o = optctl(&["dynamics", "fixtures/bad/no_such.urdf", "--states", &states]);
    check(
        "missing file",
        &o,
        2,
        &["fixtures/bad/no_such.urdf", "cannot read the file"],
    );
}

/// What loads with a warning by default is refused by `--strict` on every command that
/// loads a URDF (exit 2, no warning line then), and by `strict = true` in a scenario
/// (`bad_scenarios_through_simulate`).
#[test]
fn strict_refuses_a_triangle_violation_on_every_urdf_command() {
    let urdf = bad("inertia_triangle.urdf");
    let states = bad("states_one_joint.json");
    let code = out_dir("strict_codegen.rs");
    let _ = std::fs::create_dir_all(out_dir(""));
    let commands: [&[&str]; 4] = [
        &["dynamics", &urdf, "--states", &states],
        &["regressor", &urdf, "--states", &states],
        &["codegen", &urdf, "--out", &code],
        &["bench", &urdf, "--samples", "1"],
    ];
    let reason = "link 'tip': principal moments 1.0000e-2, 1.0000e-2, 3.0000e-2 violate the \
                  triangle inequality (I1 + I2 >= I3)";
    for args in commands {
        let what = args.join(" ");
        let mut strict = args.to_vec();
        strict.push("--strict");
        let o = optctl(&strict);
        check(&format!("{what} --strict"), &o, 2, &[&urdf, reason]);
        assert!(!String::from_utf8_lossy(&o.stderr).contains("warning:"));
        assert!(o.stdout.is_empty(), "{what} --strict: output on stdout");
        // Without --strict: loaded as written, one warning line, success.
        let o = optctl(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{what}: stderr:\n{err}");
        assert_eq!(
            err,
            format!("warning: {urdf}: {reason}; loaded as written (strict mode refuses it)\n"),
            "{what}"
        );
    }
}

/// What Pinocchio loads as written but no body has, or makes M(q) singular: refused by
/// `--strict` (exit 2, the file, element and reason), loaded with one warning line naming
/// the same reason otherwise; and a singular M(q) cannot be the plant of a simulation.
const STRICT_URDFS: &[(&str, &[&str])] = &[
    (
        "zero_mass_leaf.urdf",
        &["joint 'wrist'", "body 'tip'", "moves no mass", "singular"],
    ),
    (
        "missing_inertial.urdf",
        &[
            "joint 'wrist'",
            "link 'tip' has no <inertial>",
            "mass 0",
            "singular",
        ],
    ),
    (
        "dependent_joints.urdf",
        &[
            "joint 'j2'",
            "adds no motion",
            "massless links in between: mid",
            "singular",
        ],
    ),
    (
        "inertia_not_pd.urdf",
        &[
            "link 'tip'",
            "inertia tensor is not positive semidefinite",
            "-4.0000e-2",
        ],
    ),
];

#[test]
fn strict_refuses_what_loads_with_a_warning() {
    let _ = std::fs::create_dir_all(out_dir(""));
    for (name, parts) in STRICT_URDFS {
        let urdf = bad(name);
        let text = std::fs::read_to_string(repo(&urdf)).unwrap();
        let n = text.matches("<joint ").count();
        let states = out_dir(&format!("{name}.states.json"));
        let q = vec!["0.3"; n].join(",");
        std::fs::write(&states, format!(r#"{{"samples":[{{"q":[{q}]}}]}}"#)).unwrap();
        let args = [
            "dynamics",
            urdf.as_str(),
            "--states",
            states.as_str(),
            "--json",
        ];
        let mut strict = args.to_vec();
        strict.push("--strict");
        let o = optctl(&strict);
        let mut all = vec![urdf.as_str()];
        all.extend_from_slice(parts);
        check(&format!("{name} --strict"), &o, 2, &all);
        assert!(o.stdout.is_empty(), "{name} --strict: output on stdout");
        // Without --strict: one warning line with the same reason, and the terms.
        let o = optctl(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "{name}: stderr:\n{err}");
        assert_eq!(err.lines().count(), 1, "{name}: stderr:\n{err}");
        assert!(err.starts_with("warning: "), "{name}: stderr:\n{err}");
        for p in all
            .iter()
            .chain(&["loaded as written", "strict mode refuses it"])
        {
            assert!(err.contains(p), "{name}: '{p}' missing from:\n{err}");
        }
        let out: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let m = &out["samples"][0]["M"];
        assert_eq!(m.as_array().map(Vec::len), Some(n), "{name}: M = {m}");
    }
}

/// The states errors: one reader, so the same messages from both commands.
#[test]
fn bad_states_through_dynamics_and_regressor() {
    let cases: &[(&str, &[&str])] = &[
        (
            "states_wrong_length.json",
            &["sample 0", "q has 3 values", "2 joints"],
        ),
        ("states_one_joint.json", &["sample 0", "q has 1 values"]),
        (
            "states_nan.json",
            &["sample 0", "qd[1]", "not a finite number"],
        ),
        ("states_nan_literal.json", &["not valid JSON", "finite"]),
        (
            "states_overflow.json",
            &["not valid JSON", "number out of range"],
        ),
        (
            "states_unknown_key.json",
            &["sample 0", "unknown key \"qdot\""],
        ),
        ("states_missing_q.json", &["sample 0", "q is missing"]),
        (
            "states_unknown_joint.json",
            &["\"joints\": unknown joint 'elbow' (the robot's joints: q1, q2)"],
        ),
        (
            "states_missing_joint.json",
            &["\"joints\": joint 'q1' is missing"],
        ),
        (
            "states_repeated_joint.json",
            &["\"joints\": joint 'q2' is listed twice"],
        ),
        (
            "states_joints_not_array.json",
            &["\"joints\" is not an array of joint names"],
        ),
        ("states_not_json.json", &["not valid JSON"]),
    ];
    for command in ["dynamics", "regressor"] {
        for (name, parts) in cases {
            let states = bad(name);
            let o = optctl(&[command, "fixtures/paper_two_link.urdf", "--states", &states]);
            let mut all = vec![states.as_str()];
            all.extend_from_slice(parts);
            check(&format!("{command} {name}"), &o, 2, &all);
        }
    }
}

#[test]
fn bad_weights_through_synth() {
    let cases: &[(&str, &[&str])] = &[
        ("synth_q_not_spd.toml", &["Q is not positive definite"]),
        ("synth_r_not_spd.toml", &["R is not positive definite"]),
        (
            "synth_wrong_shape.toml",
            &["Q has wrong dimensions", "got 3x3"],
        ),
        (
            "synth_nan.toml",
            &["Q has a non-finite entry NaN", "row 1, column 1"],
        ),
        (
            "synth_unknown_key.toml",
            &["unknown field `Ss`", "expected one of `Q`, `R`, `S`"],
        ),
        (
            "synth_cross_too_large.toml",
            &["Q - S'R^-1 S (eq 30) is not positive definite"],
        ),
        (
            "synth_overflow.toml",
            &[
                "is not finite",
                "too large or too small in magnitude",
                "rescale Q and R",
            ],
        ),
    ];
    for (name, parts) in cases {
        let file = bad(name);
        let o = optctl(&["synth", &file]);
        let mut all = vec![file.as_str()];
        all.extend_from_slice(parts);
        check(name, &o, 2, &all);
    }
}

/// Extreme but valid weights give a finite design and a finite residual (JSON has no NaN:
/// serde writes a non-finite number as null).
#[test]
fn extreme_weights_give_finite_numbers() {
    let o = optctl(&["synth", &bad("synth_extreme_scale.toml"), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for key in ["T11", "T12", "K"] {
        for row in v[key].as_array().unwrap() {
            for x in row.as_array().unwrap() {
                assert!(x.as_f64().is_some_and(f64::is_finite), "{key}: {x}");
            }
        }
    }
    let residual = v["residual"].as_f64().expect("a finite residual");
    assert!(residual <= 1e-12 * 1e300, "residual {residual:e}");
}

#[test]
fn bad_scenarios_through_simulate() {
    let cases: &[(&str, &[&str])] = &[
        (
            "scenario_unknown_key.toml",
            &["unknown field `duraton`", "did you mean `duration`?"],
        ),
        (
            "scenario_unknown_nested_key.toml",
            &["line 20", "unknown field `rtoll`", "did you mean `rtol`?"],
        ),
        (
            "scenario_not_toml.toml",
            &["TOML parse error", "unclosed array"],
        ),
        (
            "scenario_wrong_length.toml",
            &["initial.q", "3 values", "2 joints"],
        ),
        (
            "scenario_nan_initial.toml",
            &["initial.qd[1]", "not finite"],
        ),
        ("scenario_inf_initial.toml", &["initial.q[0]", "not finite"]),
        (
            "scenario_unknown_parameter.toml",
            &[
                "controller.unknown",
                "unknown parameter 'link3.m'",
                "did you mean",
            ],
        ),
        (
            "scenario_q_not_spd.toml",
            &["weights", "Q is not positive definite"],
        ),
        (
            "scenario_r_not_spd.toml",
            &["weights", "R is not positive definite"],
        ),
        (
            "scenario_q_not_symmetric.toml",
            &["weights", "Q is not symmetric"],
        ),
        (
            "scenario_q_wrong_size.toml",
            &["weights.Q", "3 values, expected 4"],
        ),
        (
            "scenario_adaptive_nonscalar_t11.toml",
            &["adaptive law", "T11 = t11 I", "R = t11^2 Q11^-1"],
        ),
        (
            "scenario_ktheta_not_spd.toml",
            &["K_theta is not symmetric positive definite"],
        ),
        (
            "scenario_negative_duration.toml",
            &["duration must be a positive finite number"],
        ),
        (
            "scenario_unknown_model.toml",
            &["plant", "model = \"three-link\""],
        ),
        ("scenario_negative_mass.toml", &["plant", "m2 = -10"]),
        (
            "scenario_singular_plant.toml",
            &[
                "plant.urdf",
                "cannot be simulated",
                "joint 'wrist' moves no mass",
                "forward dynamics and simulation do not",
            ],
        ),
        (
            "scenario_strict_triangle.toml",
            &[
                "plant",
                "fixtures/bad/inertia_triangle.urdf",
                "link 'tip'",
                "violate the triangle inequality",
            ],
        ),
        (
            "scenario_bad_urdf.toml",
            &[
                "plant",
                "fixtures/bad/zero_axis.urdf",
                "joint 'slide'",
                "<axis> is zero",
            ],
        ),
        (
            "scenario_log_samples_limit.toml",
            &["log samples", "more than the limit", "lower the log rate"],
        ),
        ("scenario_rk4_tiny_step.toml", &["RK4 step", "raise h"]),
        (
            "scenario_control_rate_budget.toml",
            &["integrator.control_rate", "step budget"],
        ),
        (
            "scenario_h_max_budget.toml",
            &["integrator.h_max", "step budget"],
        ),
        (
            "scenario_missing_waypoints.toml",
            &["reference.file", "no_such_waypoints.csv", "cannot read"],
        ),
    ];
    for (name, parts) in cases {
        let file = bad(name);
        let out = out_dir(name);
        let o = optctl(&["simulate", &file, "--out", &out, "--quiet"]);
        let mut all = vec![file.as_str()];
        all.extend_from_slice(parts);
        check(name, &o, 2, &all);
        assert!(
            !Path::new(&out).join("trajectory.csv").exists(),
            "{name}: wrote output"
        );
    }
    let o = optctl(&[
        "simulate",
        "fixtures/bad/no_such.toml",
        "--out",
        &out_dir("missing"),
    ]);
    check("missing scenario", &o, 2, &["fixtures/bad/no_such.toml"]);
}

/// Valid scenarios whose runs fail: exit code 1, naming the scenario, the time and the
/// quantity.
#[test]
fn failed_runs_exit_1() {
    let cases: &[(&str, &[&str])] = &[
        (
            "run_divergence_gain.toml",
            &[
                "diverged at t = ",
                "|q[q1]| = ",
                "the closed loop is unstable",
                "exceeds 1e8",
            ],
        ),
        (
            "run_divergence_nonfinite.toml",
            &["diverged at t = ", " is inf"],
        ),
        (
            "run_divergence_tiny_mass.toml",
            &["diverged at t = ", "|qd[", "exceeds 1e8"],
        ),
        ("run_step_underflow.toml", &["step size underflow at t = "]),
        (
            "run_too_many_steps.toml",
            &["too many steps", "before t = ", "raise max_steps"],
        ),
    ];
    for (name, parts) in cases {
        let file = bad(name);
        let out = out_dir(name);
        let o = optctl(&["simulate", &file, "--out", &out, "--quiet"]);
        let mut all = vec![file.as_str()];
        all.extend_from_slice(parts);
        check(name, &o, 1, &all);
    }
}

/// Torque limits are a valid run: clipped torques are counted in the summary and reported
/// on stdout, and no applied torque exceeds the limit.
#[test]
fn torque_limits_are_clipped_counted_and_reported() {
    let out = out_dir("torque_limits");
    let o = optctl(&[
        "simulate",
        &bad("run_torque_limits.toml"),
        "--out",
        &out,
        "--quiet",
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "stderr:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let line = stdout
        .lines()
        .find(|l| l.starts_with("torque limits"))
        .unwrap_or_else(|| panic!("no torque limit report in:\n{stdout}"));
    let hits: usize = line
        .split_whitespace()
        .find_map(|w| w.parse().ok())
        .expect("a count");
    assert!(hits > 0, "{line}");
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(Path::new(&out).join("summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["torque_limit_hits"].as_u64(), Some(hits as u64));
    let max_tau = summary["max_abs_tau"].as_f64().unwrap();
    assert!(max_tau <= 40.0 + 1e-9, "max |tau| = {max_tau}");
}

#[test]
fn command_line_misuse_exits_2() {
    for args in [
        &["dynamics", "fixtures/paper_two_link.urdf"][..],
        &["simulate"][..],
        &["no-such-command"][..],
        &["synth", "--no-such-flag", "x.toml"][..],
    ] {
        let o = optctl(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

/// Every fixture in `fixtures/bad/` is exercised by a test in this file.
#[test]
fn every_bad_fixture_is_covered() {
    let source = include_str!("bad_input_cli.rs");
    let dir = repo("fixtures/bad");
    for entry in std::fs::read_dir(&dir).unwrap() {
        let name = entry.unwrap().file_name().into_string().unwrap();
        // The valid URDF behind run_torque_limits.toml is used through that scenario.
        if name == "torque_limited_two_link.urdf" {
            continue;
        }
        assert!(
            source.contains(&format!("\"{name}\"")),
            "fixtures/bad/{name} is not used by any test"
        );
    }
}
