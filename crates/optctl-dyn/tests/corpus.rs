//! Robots of example-robot-data 6.0.0 (fixtures/corpus, with their licenses) against Pinocchio
//! 4.1 (fixtures/pinocchio/corpus/*.json, written by scripts/gen_corpus_fixtures.py): tau, M,
//! C, G, Mdot and the standard regressor to 1e-9 relative (max abs error / max abs value),
//! joints and bodies matched by name. Each fixture stands for one class of real-robot content
//! (mimic joints, a `<mimic>` on a fixed joint, semidefinite and CAD inertias, textures).
//!
//! Every fixture loads (romeo with a warning: its massless hands make M(q) singular) and is
//! compared with Pinocchio.
//!
//! The model's coordinates decide the reference: all joints (no mimic coupling) compare with
//! Pinocchio's mimic=False values directly; the independent joints only (mimic joints
//! coupled, q = P q_r + offset) compare with P' X P of them (tau_r = P' tau, M_r = P' M P,
//! C_r = P' C P, Mdot_r = P' Mdot P, G_r = P' G, Y_r = P' Y) and, where Pinocchio loads the
//! file with mimic=True, tau, M, G with that model to 1e-12. The fixtures' states are
//! coupled (the mimic joints follow), so both apply to the same numbers.

use nalgebra::DMatrix;
use optctl_dyn::algorithms::{coriolis_matrix, crba, gravity, mass_matrix_derivative, rnea};
use optctl_dyn::regressor::regressor_standard;
use optctl_dyn::{Data, Model};
use serde_json::Value;
use std::path::PathBuf;

const TOL: f64 = 1e-9;
const TOL_MIMIC_TRUE: f64 = 1e-12;
/// C and Mdot are compared against at least `FLOOR * max|M| * max|qd|`: where they vanish in
/// exact arithmetic (a rotor about its symmetry axis) the libraries' rounding noise differs.
const FLOOR: f64 = 1e-3;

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

fn mat_of(v: &Value) -> DMatrix<f64> {
    let rows: Vec<Vec<f64>> = v.as_array().expect("rows").iter().map(vec_of).collect();
    let ncols = rows.first().map_or(0, Vec::len);
    DMatrix::from_fn(rows.len(), ncols, |i, j| rows[i][j])
}

fn strings(v: &Value) -> Vec<String> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|s| s.as_str().expect("string").to_string())
        .collect()
}

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0, |a, x| a.max(x.abs()))
}

/// max |ours - reference| / max(max |reference|, floor), absolute where both scales are zero.
fn rel(ours: &DMatrix<f64>, reference: &DMatrix<f64>, floor: f64) -> f64 {
    assert_eq!(ours.shape(), reference.shape(), "shapes");
    let err = max_abs(&(ours - reference));
    let scale = max_abs(reference).max(floor);
    if scale > 0.0 { err / scale } else { err }
}

fn column(v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_column_slice(v.len(), 1, v)
}

fn fixture(robot: &str) -> Value {
    let path = root().join(format!("fixtures/pinocchio/corpus/{robot}.json"));
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

/// P (joints in the fixture's order x `coords`): the velocity of joint i is
/// `sum_j P[i][j] qd_coords[j]`. With `coupled`, a mimic joint's row holds its multiplier in
/// the column of the joint it follows (the fixture's flattened map); otherwise every joint is
/// its own coordinate and P is a permutation.
fn coupling(doc: &Value, coords: &[String], coupled: bool) -> DMatrix<f64> {
    let names = strings(&doc["joint_names"]);
    let col = |name: &str| {
        coords
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("joint {name} is not a coordinate of the model"))
    };
    let mut p = DMatrix::zeros(names.len(), coords.len());
    for (i, name) in names.iter().enumerate() {
        let mimic = doc["mimic"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["joint"] == name.as_str());
        match mimic {
            Some(m) if coupled => {
                p[(i, col(m["follows"].as_str().unwrap()))] = m["multiplier"].as_f64().unwrap();
            }
            _ => p[(i, col(name))] = 1.0,
        }
    }
    p
}

/// Worst relative error per quantity over the fixture's states.
#[derive(Default, Debug)]
struct Worst {
    tau: f64,
    m: f64,
    c: f64,
    g: f64,
    mdot: f64,
    y: f64,
    mimic_true: f64,
}

fn compare(robot: &str, model: &Model<f64>, doc: &Value) -> Worst {
    let names = strings(&doc["joint_names"]);
    let independent = strings(&doc["independent_joints"]);
    let coords: Vec<String> = model.joint_names().to_vec();
    let mut sorted = coords.clone();
    sorted.sort();
    let coupled = if sorted == sorted_of(&names) {
        false
    } else if sorted == sorted_of(&independent) {
        true
    } else {
        panic!(
            "{robot}: the model's coordinates {coords:?} are neither all joints nor the independent ones"
        );
    };
    let p = coupling(doc, &coords, coupled);
    let pt = p.transpose();
    let g = vec_of(&doc["gravity"]);
    assert_eq!(model.gravity().as_slice(), g.as_slice(), "{robot}: gravity");

    // The regressor's and the parameters' columns: Pinocchio's body k is the model's body b.
    let bodies = strings(&doc["bodies"]);
    let cols: Vec<usize> = bodies
        .iter()
        .flat_map(|b| {
            let k = model
                .body_names()
                .iter()
                .position(|x| x == b)
                .unwrap_or_else(|| panic!("{robot}: no body {b} in the model"));
            (0..10).map(move |r| 10 * k + r)
        })
        .collect();
    assert_eq!(
        model.num_params(),
        cols.len(),
        "{robot}: number of parameters"
    );
    let theta = model.params();
    let ours_theta = DMatrix::from_fn(cols.len(), 1, |i, _| theta[cols[i]]);
    let ref_theta = DMatrix::from_fn(cols.len(), 1, |i, _| {
        doc["params"][i / 10][i % 10].as_f64().unwrap()
    });
    let e_theta = rel(&ours_theta, &ref_theta, 0.0);
    assert!(
        e_theta <= TOL,
        "{robot}: parameters, relative error {e_theta:e}"
    );

    // Model-order inputs: coordinate j is joint `coords[j]` of the (coupled) full state.
    let at = |v: &[f64]| -> Vec<f64> {
        coords
            .iter()
            .map(|c| v[names.iter().position(|n| n == c).unwrap()])
            .collect()
    };
    let mut data = Data::new(model);
    let mut y = DMatrix::zeros(model.dof(), model.num_params());
    let mut w = Worst::default();
    let states = doc["states"].as_array().unwrap();
    assert_eq!(states.len(), 4, "{robot}: states");
    for (s, st) in states.iter().enumerate() {
        let (q, qd, qdd) = (
            at(&vec_of(&st["q"])),
            at(&vec_of(&st["qd"])),
            at(&vec_of(&st["qdd"])),
        );
        let tau_ref = &pt * column(&vec_of(&st["tau"]));
        let g_ref = &pt * column(&vec_of(&st["G"]));
        let m_ref = &pt * mat_of(&st["M"]) * &p;
        let c_ref = &pt * mat_of(&st["C"]) * &p;
        let mdot_ref = &pt * mat_of(&st["Mdot"]) * &p;
        let y_ref = &pt * mat_of(&st["regressor"]);
        let floor = FLOOR * max_abs(&m_ref) * qd.iter().fold(0.0, |a: f64, x| a.max(x.abs()));

        let tau = column(rnea(model, &mut data, &q, &qd, &qdd));
        let grav = column(gravity(model, &mut data, &q));
        let m = crba(model, &mut data, &q).clone();
        let c = coriolis_matrix(model, &mut data, &q, &qd).clone();
        let mdot = mass_matrix_derivative(model, &mut data, &q, &qd).clone();
        regressor_standard(model, &mut data, &q, &qd, &qdd, &mut y);
        let y_cols = DMatrix::from_fn(model.dof(), cols.len(), |i, j| y[(i, cols[j])]);
        let errors = [
            ("tau", rel(&tau, &tau_ref, 0.0)),
            ("M", rel(&m, &m_ref, 0.0)),
            ("C", rel(&c, &c_ref, floor)),
            ("G", rel(&grav, &g_ref, 0.0)),
            ("Mdot", rel(&mdot, &mdot_ref, floor)),
            ("Y", rel(&y_cols, &y_ref, 0.0)),
        ];
        for (what, e) in errors {
            assert!(e <= TOL, "{robot} state {s}: {what} relative error {e:e}");
        }
        let [tau_e, m_e, c_e, g_e, mdot_e, y_e] = errors.map(|(_, e)| e);
        w.tau = w.tau.max(tau_e);
        w.m = w.m.max(m_e);
        w.c = w.c.max(c_e);
        w.g = w.g.max(g_e);
        w.mdot = w.mdot.max(mdot_e);
        w.y = w.y.max(y_e);

        if coupled && st.get("mimic_true").is_some() {
            // Pinocchio's mimic=True values, in the order of `independent`.
            let pm = coupling_of_names(&independent, &coords);
            let mt = &st["mimic_true"];
            let e = [
                rel(&tau, &(&pm * column(&vec_of(&mt["tau"]))), 0.0),
                rel(&m, &(&pm * mat_of(&mt["M"]) * pm.transpose()), 0.0),
                rel(&grav, &(&pm * column(&vec_of(&mt["G"]))), 0.0),
            ]
            .into_iter()
            .fold(0.0, f64::max);
            assert!(
                e <= TOL_MIMIC_TRUE,
                "{robot} state {s}: tau, M, G against Pinocchio's mimic=True model: {e:e}"
            );
            w.mimic_true = w.mimic_true.max(e);
        }
    }
    println!(
        "{robot:>18} coupled={coupled} n={:2}: tau {:.1e}  M {:.1e}  C {:.1e}  G {:.1e}  \
         Mdot {:.1e}  Y {:.1e}  mimic=True {:.1e}",
        model.dof(),
        w.tau,
        w.m,
        w.c,
        w.g,
        w.mdot,
        w.y,
        w.mimic_true
    );
    w
}

fn sorted_of(v: &[String]) -> Vec<String> {
    let mut v = v.to_vec();
    v.sort();
    v
}

/// The permutation (coords x names) taking values in the order `names` to the order `coords`.
fn coupling_of_names(names: &[String], coords: &[String]) -> DMatrix<f64> {
    DMatrix::from_fn(coords.len(), names.len(), |i, j| {
        f64::from(u8::from(coords[i] == names[j]))
    })
}

fn check(robot: &str) {
    let doc = fixture(robot);
    let urdf = root().join(doc["urdf"].as_str().unwrap());
    match Model::from_urdf_file(&urdf) {
        Ok(model) => {
            compare(robot, &model, &doc);
        }
        Err(e) => panic!("{robot}: refused: {e}"),
    }
}

#[test]
fn kinova_continuous_joints() {
    check("kinova");
}

#[test]
fn panda_with_gripper_mimic() {
    check("panda");
}

#[test]
fn talos_left_arm_mimic_on_fixed_joints() {
    check("talos_left_arm");
}

#[test]
fn tiago_no_hand_semidefinite_inertia() {
    check("tiago_no_hand");
}

#[test]
fn so101_nano_gram_link() {
    check("so101");
}

#[test]
fn allegro_hand_triangle_violations() {
    check("allegro_right_hand");
}

#[test]
fn icub_reduced_texture_without_filename() {
    check("icub_reduced");
}

#[test]
fn romeo_mimic_fingers() {
    // Its hands are massless finger links: M(q) is singular, and the model loads with a
    // warning (as Pinocchio loads it), equal to Pinocchio in both modes.
    check("romeo");
    let urdf = root().join(fixture("romeo")["urdf"].as_str().unwrap());
    let model = Model::from_urdf_file(&urdf).unwrap();
    let singular: Vec<String> = model
        .warnings()
        .iter()
        .filter(|w| matches!(w, optctl_dyn::ModelWarning::SingularMassMatrix { .. }))
        .map(ToString::to_string)
        .collect();
    assert_eq!(singular.len(), 1, "{singular:?}");
    assert!(
        singular[0].contains(
            "joint 'LHand' moves no mass (body 'LFinger11Link'; every body it moves is massless)"
        ),
        "{}",
        singular[0]
    );
}

/// The fixtures' own consistency, independent of the loader: at every (coupled) state, P' X P
/// of the mimic=False values with P from the fixture's mimic map equals Pinocchio's mimic=True
/// tau, M, G, where that model loads (panda). Checks the map, the states and [`coupling`].
#[test]
fn fixture_mimic_map_reproduces_pinocchio_mimic_true() {
    let mut checked = 0;
    for robot in ["panda", "romeo"] {
        let doc = fixture(robot);
        let independent = strings(&doc["independent_joints"]);
        let p = coupling(&doc, &independent, true);
        let pt = p.transpose();
        let names = strings(&doc["joint_names"]);
        assert!(independent.len() < names.len(), "{robot}: mimic joints");
        for st in doc["states"].as_array().unwrap() {
            // The state is coupled: each mimic joint's q is multiplier * q_followed + offset.
            let q = vec_of(&st["q"]);
            for m in doc["mimic"].as_array().unwrap() {
                let at = |key: &str| {
                    names
                        .iter()
                        .position(|n| n == m[key].as_str().unwrap())
                        .unwrap()
                };
                let want = m["multiplier"].as_f64().unwrap() * q[at("follows")]
                    + m["offset"].as_f64().unwrap();
                let got = q[at("joint")];
                assert!(
                    (got - want).abs() <= 1e-15 * (1.0 + want.abs()),
                    "{robot}: coupled state: {got} vs {want}"
                );
            }
            let Some(mt) = st.get("mimic_true") else {
                continue;
            };
            let e = [
                rel(
                    &(&pt * column(&vec_of(&st["tau"]))),
                    &column(&vec_of(&mt["tau"])),
                    0.0,
                ),
                rel(&(&pt * mat_of(&st["M"]) * &p), &mat_of(&mt["M"]), 0.0),
                rel(
                    &(&pt * column(&vec_of(&st["G"]))),
                    &column(&vec_of(&mt["G"])),
                    0.0,
                ),
            ]
            .into_iter()
            .fold(0.0, f64::max);
            assert!(e <= TOL_MIMIC_TRUE, "{robot}: P' X P vs mimic=True: {e:e}");
            checked += 1;
        }
    }
    assert_eq!(checked, 4, "panda's four states have mimic=True values");
}
