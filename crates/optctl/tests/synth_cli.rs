//! `optctl synth` run as a process: the paper's weights, a general Q, and bad input.

mod common;

use common::{matrix, optctl, repo, scratch};

use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    repo("fixtures/synth").join(name)
}

#[test]
fn paper_weights_as_json() {
    let path = fixture("paper.toml");
    let out = optctl(&["synth", path.to_str().expect("utf-8"), "--json"]);
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let obj = v.as_object().expect("object");
    let mut keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(
        keys,
        ["K", "T11", "T12", "method", "residual", "scalar_t11"]
    );

    let s2 = 2f64.sqrt();
    for (name, diag) in [("T11", s2), ("T12", s2), ("K", 100.0)] {
        let m = matrix(&v[name]);
        assert_eq!(m.len(), 2, "{name}");
        for (i, row) in m.iter().enumerate() {
            assert_eq!(row.len(), 2, "{name}");
            for (j, x) in row.iter().enumerate() {
                let expected = if i == j { diag } else { 0.0 };
                assert!((x - expected).abs() < 1e-12, "{name}[{i}][{j}] = {x}");
            }
        }
    }
    let t11 = v["scalar_t11"].as_f64().expect("number");
    assert!((t11 - s2).abs() < 1e-12, "{t11}");
    assert!(v["residual"].as_f64().expect("number") < 1e-12);
    assert_eq!(v["method"], "general-care");
}

#[test]
fn general_q_human_output_and_literal_residual() {
    let path = fixture("coupled.toml");
    let p = path.to_str().expect("utf-8");
    let out = optctl(&["synth", p]);
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).expect("utf-8");
    for needle in [
        "method: general-care",
        "residual of eq (22)",
        "scalar_t11: none",
        "T11 =",
        "T12 =",
        "K =",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }

    let gen_json = optctl(&["synth", p, "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&gen_json.stdout).expect("JSON");
    assert!(v["residual"].as_f64().expect("number") < 1e-13);
    assert!(v["scalar_t11"].is_null());

    let lit = optctl(&["synth", p, "--json", "--literal"]);
    assert!(lit.status.success());
    let v: serde_json::Value = serde_json::from_slice(&lit.stdout).expect("JSON");
    assert_eq!(v["method"], "literal-theorem-1");
    let res = v["residual"].as_f64().expect("number");
    assert!((res - 2.0292).abs() < 1e-3, "literal residual {res}");

    let cross = fixture("cross_term.json");
    let out = optctl(&["synth", cross.to_str().expect("utf-8")]);
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("residual of eq (32)"));
}

#[test]
fn bad_input_exits_2_with_file_and_reason() {
    let unknown = scratch(
        "synth_unknown_key.toml",
        "Q = [[1.0, 0.0], [0.0, 1.0]]\nR = [[1.0]]\nW = 3\n",
    );
    let out = optctl(&["synth", unknown.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("synth_unknown_key.toml"), "{err}");
    assert!(err.contains("unknown field `W`"), "{err}");

    let asym = scratch(
        "synth_asymmetric.json",
        r#"{"Q": [[1.0, 0.5], [0.0, 1.0]], "R": [[1.0]]}"#,
    );
    let out = optctl(&["synth", asym.to_str().expect("utf-8"), "--json"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("synth_asymmetric.json: Q is not symmetric"),
        "{err}"
    );
    assert!(out.stdout.is_empty());

    let ragged = scratch(
        "synth_ragged.toml",
        "Q = [[1.0, 0.0], [0.0]]\nR = [[1.0]]\n",
    );
    let out = optctl(&["synth", ragged.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("synth_ragged.toml: Q row 2 has 1 entries, row 1 has 2"),
        "{err}"
    );

    let out = optctl(&["synth", "/nonexistent/weights.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("/nonexistent/weights.toml: cannot read")
    );
}
