//! tau, M, C, G, Mdot and the inertial parameters agree with Pinocchio 4.1 (JSON written by
//! scripts/gen_pinocchio_fixtures.py) to 1e-9 relative (max abs error / max abs value) at
//! every state, on real robot URDFs and on fixtures covering rotated inertial frames,
//! unaligned prismatic axes, fixed joints with mass, branched trees, and what the loader
//! accepts with warnings (semidefinite and CAD inertias, repeated elements).

use nalgebra::DMatrix;
use optctl_dyn::algorithms::{coriolis_matrix, crba, gravity, mass_matrix_derivative, rnea};
use optctl_dyn::{Data, Model};
use serde_json::Value;
use std::path::PathBuf;

const TOL: f64 = 1e-9;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn vec_of(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn mat_of(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().expect("rows").iter().map(vec_of).collect()
}

/// max |a - b| / max |b| (absolute when b is zero).
fn rel(err: f64, scale: f64) -> f64 {
    if scale > 0.0 { err / scale } else { err }
}

struct Worst {
    tau: f64,
    m: f64,
    c: f64,
    g: f64,
    mdot: f64,
}

fn check_robot(name: &str) -> Worst {
    let doc: Value = serde_json::from_str(
        &std::fs::read_to_string(root().join(format!("fixtures/pinocchio/{name}.json"))).unwrap(),
    )
    .unwrap();
    let urdf = root().join(doc["urdf"].as_str().unwrap());
    let model = Model::from_urdf_file(&urdf).unwrap();
    let mut data = Data::new(&model);
    let n = model.dof();
    let names: Vec<String> = doc["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().into())
        .collect();
    assert_eq!(names.len(), n, "{name}: number of joints");
    // perm[k]: our index of Pinocchio's joint k.
    let perm: Vec<usize> = names
        .iter()
        .map(|s| {
            model
                .joint_index(s)
                .unwrap_or_else(|| panic!("{name}: joint {s} missing"))
        })
        .collect();
    let g = vec_of(&doc["gravity"]);
    assert_eq!(model.gravity().as_slice(), g.as_slice());

    // Parameters: same order and frame, body by body.
    let ours = model.params();
    let theirs = mat_of(&doc["params"]);
    for (k, p) in theirs.iter().enumerate() {
        let i = perm[k];
        for r in 0..10 {
            let (a, b) = (ours[10 * i + r], p[r]);
            assert!(
                (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                "{name}: param {} of {}: {a} vs {b}",
                r,
                names[k]
            );
        }
    }
    // Pinocchio's regressor columns in our parameter layout.
    let mut theta_pin_order = vec![0.0; 10 * n];
    for k in 0..n {
        theta_pin_order[10 * k..10 * k + 10]
            .copy_from_slice(&ours[10 * perm[k]..10 * perm[k] + 10]);
    }

    let mut w = Worst {
        tau: 0.0,
        m: 0.0,
        c: 0.0,
        g: 0.0,
        mdot: 0.0,
    };
    let states = doc["states"].as_array().unwrap();
    assert!(states.len() >= 20);
    for (s, st) in states.iter().enumerate() {
        let to_ours = |v: Vec<f64>| {
            let mut out = vec![0.0; n];
            for k in 0..n {
                out[perm[k]] = v[k];
            }
            out
        };
        let q = to_ours(vec_of(&st["q"]));
        let qd = to_ours(vec_of(&st["qd"]));
        let qdd = to_ours(vec_of(&st["qdd"]));
        let cmp_vec = |ours: &[f64], key: &str| {
            let r = vec_of(&st[key]);
            let err = (0..n)
                .map(|k| (ours[perm[k]] - r[k]).abs())
                .fold(0.0, f64::max);
            let scale = r.iter().map(|x| x.abs()).fold(0.0, f64::max);
            rel(err, scale)
        };
        let cmp_mat = |ours: &DMatrix<f64>, key: &str| {
            let r = mat_of(&st[key]);
            let mut err: f64 = 0.0;
            let mut scale: f64 = 0.0;
            for a in 0..n {
                for b in 0..n {
                    err = err.max((ours[(perm[a], perm[b])] - r[a][b]).abs());
                    scale = scale.max(r[a][b].abs());
                }
            }
            rel(err, scale)
        };
        let e_tau = cmp_vec(rnea(&model, &mut data, &q, &qd, &qdd), "tau");
        let e_g = cmp_vec(gravity(&model, &mut data, &q), "G");
        let e_m = cmp_mat(crba(&model, &mut data, &q), "M");
        let e_c = cmp_mat(coriolis_matrix(&model, &mut data, &q, &qd), "C");
        let e_md = cmp_mat(mass_matrix_derivative(&model, &mut data, &q, &qd), "Mdot");
        for (what, e) in [
            ("tau", e_tau),
            ("G", e_g),
            ("M", e_m),
            ("C", e_c),
            ("Mdot", e_md),
        ] {
            assert!(e <= TOL, "{name} state {s}: {what} relative error {e:e}");
        }
        w.tau = w.tau.max(e_tau);
        w.g = w.g.max(e_g);
        w.m = w.m.max(e_m);
        w.c = w.c.max(e_c);
        w.mdot = w.mdot.max(e_md);

        // Pinocchio's regressor times our parameters reproduces tau.
        let y = mat_of(&st["regressor"]);
        let tau_ref = vec_of(&st["tau"]);
        let scale = tau_ref.iter().map(|x| x.abs()).fold(0.0, f64::max);
        for k in 0..n {
            let yt: f64 = y[k].iter().zip(&theta_pin_order).map(|(a, b)| a * b).sum();
            assert!(
                rel((yt - tau_ref[k]).abs(), scale) <= TOL,
                "{name} state {s}: Y theta != tau at joint {}",
                names[k]
            );
        }
    }
    println!(
        "{name:>18} n={n:2}: max rel err tau {:.1e}  M {:.1e}  C {:.1e}  G {:.1e}  Mdot {:.1e}",
        w.tau, w.m, w.c, w.g, w.mdot
    );
    w
}

#[test]
fn panda_matches_pinocchio() {
    check_robot("panda_arm");
}

#[test]
fn ur5_matches_pinocchio() {
    check_robot("ur5_robot");
}

#[test]
fn branched_tree_matches_pinocchio() {
    check_robot("branched_mixed");
}

#[test]
fn serial_prismatic_matches_pinocchio() {
    check_robot("serial_prismatic");
}

#[test]
fn chain12_matches_pinocchio() {
    check_robot("chain12");
}

/// Semidefinite inertias, triangle-inequality violations loaded as written, repeated
/// elements (the first one read) and a fixed joint's `<mimic>` and malformed `<axis>`
/// ignored: the numbers Pinocchio (through urdfdom) reads from the same file.
#[test]
fn tolerant_loading_matches_pinocchio() {
    check_robot("tolerant_loading");
}

#[test]
fn joint_order_is_depth_first_in_document_order() {
    let model =
        Model::from_urdf_file(root().join("fixtures/urdf-extra/branched_mixed.urdf")).unwrap();
    assert_eq!(
        model.joint_names(),
        [
            "z_yaw",
            "b_left_shoulder",
            "left_elbow",
            "left_wrist",
            "a_right_slide",
            "right_roll"
        ]
    );
    assert_eq!(
        model.parents(),
        [None, Some(0), Some(1), Some(2), Some(0), Some(4)]
    );
    assert_eq!(
        model.body_names(),
        [
            "torso",
            "left_upper",
            "left_forearm",
            "left_hand",
            "right_slider",
            "right_link"
        ]
    );
    assert_eq!(model.merged_links(0), ["torso", "sensor"]);
    assert_eq!(model.merged_links(1), ["left_upper", "left_mid"]);
    assert_eq!(model.merged_links(5), ["right_link", "right_tool"]);
    assert_eq!(model.base_name(), "world");
}
