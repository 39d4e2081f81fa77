//! A states file may give its joint order (`"joints": [names]`): the values are mapped by
//! name into the model's order, so a file in another order gives exactly the output of the
//! same states written in the model's order, for `optctl dynamics` and `optctl regressor`.

mod common;

use common::{matrix, optctl, repo, scratch, stderr, vector};
use serde_json::{Value, json};

/// The branched fixture's Pinocchio reference: its joint names and states are in
/// Pinocchio's order (children sorted by name), which is not the model's (document order).
fn reference() -> Value {
    let text = std::fs::read_to_string(repo("fixtures/pinocchio/branched_mixed.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

const URDF: &str = "fixtures/urdf-extra/branched_mixed.urdf";

/// The model's joint order, as `optctl dynamics --json` prints it (asked once: the tests
/// run in parallel and would otherwise rewrite the same scratch file while another reads it).
fn model_joints() -> Vec<String> {
    static JOINTS: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
    JOINTS.get_or_init(ask_model_joints).clone()
}

fn ask_model_joints() -> Vec<String> {
    let empty = scratch("by_name_empty.json", r#"{"samples": []}"#);
    let o = optctl(&[
        "dynamics",
        repo(URDF).to_str().unwrap(),
        "--states",
        empty.to_str().unwrap(),
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: Value = serde_json::from_slice(&o.stdout).unwrap();
    doc["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect()
}

/// The reference states, each field `(name, source)` taken from the reference's `source`
/// vector: once as written with `"joints"` (Pinocchio's order), once permuted here into
/// the model's order without it.
fn both_files(tag: &str, fields: &[(&str, &str)]) -> (std::path::PathBuf, std::path::PathBuf) {
    let r = reference();
    let names: Vec<String> = r["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect();
    let ours = model_joints();
    assert_ne!(
        names, ours,
        "the two orders must differ for the test to mean something"
    );
    let states = &r["states"].as_array().unwrap()[..4];
    let pick = |s: &Value, permute: bool| {
        let mut out = serde_json::Map::new();
        for (field, source) in fields {
            let v = vector(&s[*source]);
            let v: Vec<f64> = if permute {
                ours.iter()
                    .map(|j| v[names.iter().position(|n| n == j).unwrap()])
                    .collect()
            } else {
                v
            };
            out.insert((*field).into(), json!(v));
        }
        Value::Object(out)
    };
    let named: Vec<Value> = states.iter().map(|s| pick(s, false)).collect();
    let ordered: Vec<Value> = states.iter().map(|s| pick(s, true)).collect();
    (
        scratch(
            &format!("by_name_{tag}.json"),
            &json!({"joints": names, "samples": named}).to_string(),
        ),
        scratch(
            &format!("model_order_{tag}.json"),
            &json!({"samples": ordered}).to_string(),
        ),
    )
}

const STANDARD: [(&str, &str); 3] = [("q", "q"), ("qd", "qd"), ("qdd", "qdd")];

#[test]
fn dynamics_by_name_equals_the_model_order_exactly() {
    let (named, ordered) = both_files("dynamics", &STANDARD);
    let run = |states: &std::path::Path| {
        optctl(&[
            "dynamics",
            repo(URDF).to_str().unwrap(),
            "--states",
            states.to_str().unwrap(),
            "--json",
        ])
    };
    let (a, b) = (run(&named), run(&ordered));
    assert!(a.status.success(), "{}", stderr(&a));
    assert!(b.status.success(), "{}", stderr(&b));
    assert_eq!(a.stdout, b.stdout);
    // And the numbers are Pinocchio's (rows in the model's order).
    let doc: Value = serde_json::from_slice(&a.stdout).unwrap();
    let r = reference();
    let names: Vec<&str> = r["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    let ours = model_joints();
    for (k, s) in doc["samples"].as_array().unwrap().iter().enumerate() {
        let tau = vector(&s["tau"]);
        let m = matrix(&s["M"]);
        let tau_ref = vector(&r["states"][k]["tau"]);
        let m_ref = matrix(&r["states"][k]["M"]);
        for (i, j) in ours.iter().enumerate() {
            let p = names.iter().position(|n| n == j).unwrap();
            assert!((tau[i] - tau_ref[p]).abs() <= 1e-9 * 100.0, "tau {j}");
            for (i2, j2) in ours.iter().enumerate() {
                let p2 = names.iter().position(|n| n == j2).unwrap();
                assert!((m[i][i2] - m_ref[p][p2]).abs() <= 1e-9 * 10.0, "M {j} {j2}");
            }
        }
    }
}

#[test]
fn regressor_by_name_equals_the_model_order_exactly() {
    let slotine_li = [("q", "q"), ("qd", "qd"), ("v", "qdd"), ("a", "qd")];
    for (kind, fields) in [("standard", &STANDARD[..]), ("slotine-li", &slotine_li[..])] {
        let (named, ordered) = both_files(kind, fields);
        let run = |states: &std::path::Path| {
            optctl(&[
                "regressor",
                repo(URDF).to_str().unwrap(),
                "--kind",
                kind,
                "--states",
                states.to_str().unwrap(),
                "--json",
            ])
        };
        let (a, b) = (run(&named), run(&ordered));
        assert!(a.status.success(), "{kind}: {}", stderr(&a));
        assert!(b.status.success(), "{kind}: {}", stderr(&b));
        assert_eq!(a.stdout, b.stdout, "{kind}");
        let doc: Value = serde_json::from_slice(&a.stdout).unwrap();
        assert_eq!(doc["samples"].as_array().unwrap().len(), 4, "{kind}");
        assert!(
            matrix(&doc["samples"][0]["Y"])
                .iter()
                .flatten()
                .any(|y| *y != 0.0)
        );
    }
}

#[test]
fn the_help_of_states_says_how_joints_are_ordered() {
    for command in ["dynamics", "regressor"] {
        let o = optctl(&[command, "--help"]);
        let help = String::from_utf8_lossy(&o.stdout);
        assert!(
            help.contains("\"joints\": [..]") && help.contains("mapped by name"),
            "{command}:\n{help}"
        );
    }
}
