//! One input language across the commands, run as processes: a states file's missing
//! rates mean zeros in `regressor` as in `dynamics`; `--coriolis paper` and `half-mdot`
//! are one choice on the command line and in scenarios; `--q0` takes one number for
//! every joint; the symbolic and generated regressors start with a header mapping every
//! index to its joint or parameter name; and the symbolic UR5 has no coefficient of
//! rounding size (its URDF writes pi/2 as 1.57079632679).

mod common;

use common::{json_out, matrix, optctl, repo, scratch, stderr, stdout, vector};

use optctl_dyn::Model;
use serde_json::json;
use std::path::PathBuf;

const Q_PANDA: [f64; 7] = [0.3, -0.5, 0.2, -1.8, 0.1, 1.4, 0.6];

/// Y theta of a regressor sample of `out` (the JSON of `optctl regressor --json`).
fn y_theta(out: &serde_json::Value, k: usize) -> Vec<f64> {
    let theta = vector(&out["params"]);
    matrix(&out["samples"][k]["Y"])
        .iter()
        .map(|row| row.iter().zip(&theta).map(|(y, t)| y * t).sum())
        .collect()
}

#[test]
fn missing_rates_are_zeros_in_regressor_as_in_dynamics() {
    let urdf = repo("fixtures/panda_arm.urdf");
    let urdf = urdf.to_str().unwrap();
    let zeros = [0.0; 7];
    // Only q: standard Y(q, 0, 0) theta is G(q), which `dynamics` gives for the same file.
    let only_q = scratch(
        "lang_only_q.json",
        &json!({"samples": [{"q": Q_PANDA}]}).to_string(),
    );
    let only_q = only_q.to_str().unwrap();
    let dynamics = json_out(&["dynamics", urdf, "--states", only_q, "--json"]);
    let g = vector(&dynamics["samples"][0]["G"]);
    let reg = json_out(&["regressor", urdf, "--states", only_q, "--json"]);
    let yt = y_theta(&reg, 0);
    let scale = g.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    for (a, b) in yt.iter().zip(&g) {
        assert!((a - b).abs() <= 1e-12 * scale, "Y theta {a} vs G {b}");
    }
    // Every kind: a sample with only q equals the sample with explicit zeros.
    for (kind, fields, extra) in [
        ("standard", &["qd", "qdd"][..], &[][..]),
        ("slotine-li", &["qd", "v", "a"], &[]),
        ("paper", &["qd", "a", "z"], &["--t11", "1.5"]),
    ] {
        let mut full = serde_json::Map::new();
        full.insert("q".into(), json!(Q_PANDA));
        for f in fields {
            full.insert((*f).into(), json!(zeros));
        }
        let full = scratch(
            &format!("lang_zeros_{kind}.json"),
            &json!({ "samples": [full] }).to_string(),
        );
        let run = |file: &str| {
            let mut args = vec![
                "regressor",
                urdf,
                "--states",
                file,
                "--kind",
                kind,
                "--json",
            ];
            args.extend_from_slice(extra);
            matrix(&json_out(&args)["samples"][0]["Y"])
        };
        assert_eq!(run(only_q), run(full.to_str().unwrap()), "{kind}");
    }
    // q stays required, and the message says what defaults.
    let no_q = scratch(
        "lang_no_q.json",
        &json!({"samples": [{"qd": zeros}]}).to_string(),
    );
    let o = optctl(&["regressor", urdf, "--states", no_q.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o)
            .contains("sample 0: q is missing (--kind standard needs q; qd, qdd default to zeros)"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn coriolis_paper_and_half_mdot_are_one_spelling_set() {
    let run = |c: &str| {
        let o = optctl(&["regressor", "paper-two-link", "--symbolic", "--coriolis", c]);
        assert!(o.status.success(), "{c}: {}", stderr(&o));
        stdout(&o)
    };
    let half = run("half-mdot");
    assert!(half.contains("C = 1/2 Mdot"), "{half}");
    assert_eq!(run("paper"), half);
    assert_ne!(run("exact"), half);
    let out = |c: &str| {
        let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("lang_{c}.rs"));
        let o = optctl(&[
            "codegen",
            "paper-two-link",
            "--coriolis",
            c,
            "--out",
            path.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{c}: {}", stderr(&o));
        std::fs::read_to_string(path).unwrap()
    };
    assert_eq!(out("paper"), out("half-mdot"));
    // In a scenario, "half-mdot" is the same model as "paper".
    let scenario = |c: &str| {
        let text = format!(
            "duration = 0.1\n[plant]\nmodel = \"paper-two-link\"\ncoriolis = \"{c}\"\n\
             [weights]\nQ = 100\nR = 0.01\n[initial]\nq = [0.1, 0.2]\nqd = [0, 0]\n"
        );
        optctl_sim::scenario::Scenario::parse(&text, "coriolis.toml")
            .unwrap_or_else(|e| panic!("{c}: {e}"))
    };
    assert_eq!(scenario("half-mdot").plant, scenario("paper").plant);
    assert_ne!(scenario("exact").plant, scenario("paper").plant);
}

#[test]
fn one_q0_value_is_every_joint() {
    let urdf = repo("fixtures/panda_arm.urdf");
    let urdf = urdf.to_str().unwrap();
    let one = json_out(&["design", urdf, "--lambda-q", "2", "--q0", "0.4", "--json"]);
    let all = json_out(&[
        "design",
        urdf,
        "--lambda-q",
        "2",
        "--q0",
        "0.4,0.4,0.4,0.4,0.4,0.4,0.4",
        "--json",
    ]);
    assert_eq!(vector(&one["q0"]), vec![0.4; 7]);
    assert_eq!(one, all);
    let o = optctl(&["design", urdf, "--lambda-q", "2", "--q0", "0.4,0.4"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--q0 has 2 values, the robot has 7 joints"));
}

#[test]
fn symbolic_and_generated_regressors_map_indices_to_names() {
    let urdf = repo("fixtures/panda_arm.urdf");
    let model = Model::from_urdf_file(&urdf).unwrap();
    let (joints, params) = (model.joint_names(), model.param_names());
    assert_eq!((joints.len(), params.len()), (7, 70));
    let o = optctl(&["regressor", urdf.to_str().unwrap(), "--symbolic"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    // The header: comment lines before the first entry, one per joint and per parameter.
    let header: Vec<&str> = text.lines().take_while(|l| l.starts_with("# ")).collect();
    for (i, name) in joints.iter().enumerate() {
        let want = format!("# joint {i} = {name}: q{i}, qd{i}, qdd{i}; row {i} of Y");
        assert!(header.contains(&want.as_str()), "{want} not in {header:?}");
    }
    for (j, name) in params.iter().enumerate() {
        let want = format!("# parameter {j} = {name}: column {j} of Y");
        assert!(header.contains(&want.as_str()), "{want} not in {header:?}");
    }
    assert_eq!(
        header.iter().filter(|l| l.starts_with("# joint ")).count(),
        7
    );
    assert_eq!(
        header
            .iter()
            .filter(|l| l.starts_with("# parameter "))
            .count(),
        70
    );
    // The generated file: the same map in the function's doc comment, in its indexing.
    let path = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("lang_panda_sl.rs");
    let o = optctl(&[
        "codegen",
        urdf.to_str().unwrap(),
        "--kind",
        "slotine-li",
        "--out",
        path.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let code = std::fs::read_to_string(&path).unwrap();
    let doc: Vec<&str> = code.lines().take_while(|l| l.starts_with("///")).collect();
    for (i, name) in joints.iter().enumerate() {
        let want = format!("/// joint {i} = {name}: q[{i}], qd[{i}], v[{i}], a[{i}]; y[{i}]");
        assert!(doc.contains(&want.as_str()), "{want} not in {doc:?}");
    }
    for (j, name) in params.iter().enumerate() {
        let want = format!("/// parameter {j} = {name}: y[..][{j}]");
        assert!(doc.contains(&want.as_str()), "{want} not in {doc:?}");
    }
}

/// The numbers written in an expression's text (not the digits of variable names).
fn literals(expr: &str) -> Vec<f64> {
    let b = expr.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit()
            && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'));
        if !starts {
            i += 1;
            continue;
        }
        let mut j = i;
        while j < b.len()
            && (b[j].is_ascii_digit()
                || b[j] == b'.'
                || b[j] == b'e'
                || ((b[j] == b'-' || b[j] == b'+') && b[j - 1] == b'e'))
        {
            j += 1;
        }
        out.push(
            expr[i..j]
                .parse()
                .unwrap_or_else(|_| panic!("{}", &expr[i..j])),
        );
        i = j;
    }
    out
}

#[test]
fn symbolic_ur5_has_no_coefficient_of_rounding_size() {
    assert_eq!(
        literals("4.9e-12*q0 + 0.5*qd1^2 - 3"),
        [4.9e-12, 0.5, 2.0, 3.0]
    );
    for file in ["fixtures/ur5_robot.urdf", "fixtures/panda_arm.urdf"] {
        let o = optctl(&["regressor", repo(file).to_str().unwrap(), "--symbolic"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let text = stdout(&o);
        let mut entries = 0;
        for line in text.lines().filter(|l| l.starts_with("Y[")) {
            let rhs = line.split_once(" = ").unwrap().1;
            let xs = literals(rhs);
            let max = xs.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for x in &xs {
                assert!(*x >= 1e-9 * max, "{file}: {x:e} in {line}");
            }
            entries += 1;
        }
        assert!(entries > 100, "{file}: {entries} entries");
    }
}
