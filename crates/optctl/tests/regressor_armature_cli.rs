//! `optctl regressor --armature` run as a process: the seven `<joint>.armature` columns
//! after the 70 inertial ones (those byte-identical to the output without the flag), each
//! `e_c qdd_c`; `Y [theta, a]` equals Pinocchio's rnea with `model.armature`
//! (fixtures/pinocchio/panda_arm_armature.json) to 1e-12 relative; `--unknown` may name an
//! armature only with the flag; bad combinations exit 2.

mod common;

use common::{json_out, matrix, optctl, repo, scratch, stderr, stdout, vector};
use serde_json::{Value, json};

fn fixture() -> Value {
    let text = std::fs::read_to_string(repo("fixtures/pinocchio/panda_arm_armature.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

fn states_file(doc: &Value) -> std::path::PathBuf {
    let samples: Vec<Value> = doc["states"].as_array().unwrap()[..6]
        .iter()
        .map(|s| json!({"q": s["q"], "qd": s["qd"], "qdd": s["qdd"]}))
        .collect();
    scratch(
        "regressor_armature_states.json",
        &json!({ "joints": doc["joint_names"], "samples": samples }).to_string(),
    )
}

#[test]
fn armature_columns_follow_the_inertial_ones_and_match_pinocchio() {
    let doc = fixture();
    let file = states_file(&doc);
    let urdf = repo("fixtures/panda_arm.urdf");
    let args = [
        "regressor",
        urdf.to_str().unwrap(),
        "--states",
        file.to_str().unwrap(),
        "--json",
    ];
    let plain = json_out(&args);
    let mut with = args.to_vec();
    with.push("--armature");
    let geared = json_out(&with);
    let names: Vec<&str> = geared["param_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert_eq!(names.len(), 77);
    assert_eq!(plain["param_names"].as_array().unwrap().len(), 70);
    for j in 0..7 {
        assert_eq!(names[70 + j], format!("panda_joint{}.armature", j + 1));
        assert_eq!(names[j * 10], plain["param_names"][j * 10]);
    }
    let params = vector(&geared["params"]);
    assert_eq!(params[..70], vector(&plain["params"])[..]);
    assert_eq!(params[70..], [0.0; 7]);
    let armature = vector(&doc["armature"]);
    let mut theta = params[..70].to_vec();
    theta.extend_from_slice(&armature);
    for (k, s) in doc["states"].as_array().unwrap()[..6].iter().enumerate() {
        let (y, y0) = (
            matrix(&geared["samples"][k]["Y"]),
            matrix(&plain["samples"][k]["Y"]),
        );
        let qdd = vector(&s["qdd"]);
        let tau = vector(&s["tau"]);
        let scale = tau.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for i in 0..7 {
            assert_eq!(y[i].len(), 77);
            assert_eq!(
                y[i][..70],
                y0[i][..],
                "sample {k} row {i}: inertial columns"
            );
            for c in 0..7 {
                let want = if c == i { qdd[i] } else { 0.0 };
                assert_eq!(y[i][70 + c], want, "sample {k} Y[{i}, {c}.armature]");
            }
            let t: f64 = y[i].iter().zip(&theta).map(|(a, b)| a * b).sum();
            assert!(
                (t - tau[i]).abs() <= 1e-12 * scale,
                "sample {k} row {i}: {t} vs Pinocchio {}",
                tau[i]
            );
        }
    }
    // --unknown names an armature: psi is its column, psi0 the rest times the values.
    let mut part = with.clone();
    part.extend(["--unknown", "panda_joint3.armature,panda_link2.m"]);
    let out = json_out(&part);
    assert_eq!(
        out["unknown"],
        json!(["panda_joint3.armature", "panda_link2.m"])
    );
    let psi = matrix(&out["samples"][0]["psi"]);
    let qdd = vector(&doc["states"][0]["qdd"]);
    for (i, row) in psi.iter().enumerate() {
        assert_eq!(row[0], if i == 2 { qdd[2] } else { 0.0 });
    }
    // The text report lists the armature parameters.
    let mut t_args = args[..4].to_vec();
    t_args.push("--armature");
    let text_out = optctl(&t_args);
    assert!(text_out.status.success(), "{}", stderr(&text_out));
    assert!(
        stdout(&text_out).contains("77 parameters")
            && stdout(&text_out).contains("then the rotor armature: panda_joint1.armature"),
        "{}",
        stdout(&text_out)
    );
}

#[test]
fn armature_names_need_the_flag_and_a_urdf() {
    let doc = fixture();
    let file = states_file(&doc);
    let urdf = repo("fixtures/panda_arm.urdf");
    let base = [
        "regressor",
        urdf.to_str().unwrap(),
        "--states",
        file.to_str().unwrap(),
    ];
    let mut no_flag = base.to_vec();
    no_flag.extend(["--unknown", "panda_joint3.armature"]);
    let o = optctl(&no_flag);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("panda_joint3.armature"),
        "{}",
        stderr(&o)
    );
    let two_link = scratch(
        "regressor_armature_two_link.json",
        r#"{"samples": [{"q": [0.1, 0.2]}]}"#,
    );
    let o = optctl(&[
        "regressor",
        "paper-two-link",
        "--states",
        two_link.to_str().unwrap(),
        "--armature",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--armature"), "{}", stderr(&o));
    let o = optctl(&[
        "regressor",
        urdf.to_str().unwrap(),
        "--symbolic",
        "--armature",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}
