//! Rotor armature (`Model::with_armature`, `M + diag(a)` in every term): the RNEA, CRBA and
//! forward dynamics agree with Pinocchio 4.1's `model.armature` (JSON written by
//! scripts/gen_armature_fixture.py) to 1e-12 relative; the one-pass `all_terms`, the
//! kinetic energy, the law's operator and its adjoint agree with the terms formed from the
//! matrices, for both Coriolis variants; bad armature vectors are refused naming the joint.
//!
//! The armature as parameters of the regressors (`<joint>.armature`, one per coordinate,
//! after the ten per body): `Y_arm theta_arm` is Pinocchio's `rnea` with `model.armature`
//! to 1e-12 relative; in the standard, Slotine-Li and eq (47) forms and for both Coriolis
//! variants each armature column is the central difference of the terms formed from
//! `M + A`, `C`, `Mdot`, `G` in that armature; the law's adjoint product and the
//! parameter override take armature indices mixed with inertial ones in any order.

use nalgebra::{DMatrix, DVector};
use optctl_dyn::algorithms::{AllTerms, AllTermsInput, RneaMdotInput};
use optctl_dyn::regressor::{RegressorInput, regressor, regressor_with_armature};
use optctl_dyn::{
    CoriolisVariant, Data, DynError, Dynamics, LinearInParameters, Model, ModelError, UrdfDynamics,
    UrdfOptions,
};
use serde_json::Value;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn panda() -> Model {
    Model::from_urdf_file(root().join("fixtures/panda_arm.urdf")).unwrap()
}

fn vec_of(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// max |a - b| / max |b|.
fn rel(a: &[f64], b: &[f64]) -> f64 {
    let err = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let scale = b.iter().map(|y| y.abs()).fold(0.0, f64::max);
    err / scale
}

#[test]
fn rnea_crba_and_forward_dynamics_match_pinocchio_armature() {
    let doc: Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("fixtures/pinocchio/panda_arm_armature.json"))
            .unwrap(),
    )
    .unwrap();
    let base = panda();
    let names: Vec<&str> = doc["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert_eq!(names, base.joint_names());
    let armature = vec_of(&doc["armature"]);
    let mut dynamics = UrdfDynamics::new(base.with_armature(armature.clone()).unwrap());
    let mut plain = UrdfDynamics::new(base);
    let n = 7;
    let (mut tau, mut qdd) = (vec![0.0; n], vec![0.0; n]);
    let mut m = DMatrix::zeros(n, n);
    let mut worst = [0.0f64; 3];
    let states = doc["states"].as_array().unwrap();
    assert_eq!(states.len(), 12);
    for s in states {
        let (q, qd, a) = (vec_of(&s["q"]), vec_of(&s["qd"]), vec_of(&s["qdd"]));
        dynamics.inverse_dynamics(&q, &qd, &a, &mut tau);
        worst[0] = worst[0].max(rel(&tau, &vec_of(&s["tau"])));
        dynamics.mass_matrix(&q, &mut m);
        let theirs: Vec<f64> = s["M"].as_array().unwrap().iter().flat_map(vec_of).collect();
        // Row-major from JSON; M is symmetric.
        worst[1] = worst[1].max(rel(m.as_slice(), &theirs));
        dynamics
            .forward_dynamics(&q, &qd, &vec_of(&s["tau_aba"]), &mut qdd)
            .unwrap();
        worst[2] = worst[2].max(rel(&qdd, &vec_of(&s["qdd_aba"])));
        // The armature is really in the fixture: without it the torques differ by A qdd.
        plain.inverse_dynamics(&q, &qd, &a, &mut tau);
        let expected: Vec<f64> = (0..n).map(|i| armature[i] * a[i]).collect();
        let diff: Vec<f64> = (0..n).map(|i| vec_of(&s["tau"])[i] - tau[i]).collect();
        assert!(rel(&diff, &expected) < 1e-10, "{diff:?} vs {expected:?}");
    }
    for (what, w) in ["rnea", "crba", "aba"].iter().zip(worst) {
        assert!(w < 1e-12, "{what}: relative error {w:e}");
    }
}

fn state(n: usize, k: f64) -> Vec<f64> {
    (0..n).map(|i| (0.7 * i as f64 + k).sin()).collect()
}

/// The law's operator, the kinetic energy and the one-pass terms from the matrices
/// `M + A`, `C`, `G`, `Mdot` of the same model.
fn check_against_matrices(mut d: UrdfDynamics, armature: &[f64]) {
    let n = d.dof();
    let (q, qd, a, z) = (state(n, 0.3), state(n, 1.1), state(n, 2.0), state(n, -0.4));
    let tau = state(n, 0.9).iter().map(|x| 10.0 * x).collect::<Vec<_>>();
    let (mut m, mut c, mut mdot) = (
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, n),
    );
    let mut g = vec![0.0; n];
    d.mass_matrix(&q, &mut m);
    d.coriolis_matrix(&q, &qd, &mut c);
    d.mass_matrix_derivative(&q, &qd, &mut mdot);
    d.gravity(&q, &mut g);
    let v = |x: &[f64]| DVector::from_column_slice(x);
    // M carries A on its diagonal; Mdot and G do not (A is constant).
    let mut m_rigid = m.clone();
    for i in 0..n {
        m_rigid[(i, i)] -= armature[i];
    }
    let law = &m * v(&a) + &c * v(&qd) + v(&g) - 0.5 * &mdot * v(&z);
    let mut out = vec![0.0; n];
    d.inverse_dynamics_mdot(
        &RneaMdotInput {
            q: &q,
            qd: &qd,
            a: &a,
            z: &z,
        },
        &mut out,
    );
    assert!(rel(&out, law.as_slice()) < 1e-12, "law operator");
    // The adjoint's torque is the same operator.
    let cols: Vec<usize> = (0..d.num_params()).step_by(7).collect();
    let mut grad = vec![0.0; cols.len()];
    let x = RneaMdotInput {
        q: &q,
        qd: &qd,
        a: &a,
        z: &z,
    };
    d.inverse_dynamics_mdot_adjoint(&x, &cols, &mut out, &mut grad)
        .unwrap();
    assert!(rel(&out, law.as_slice()) < 1e-12, "adjoint torque");
    // Forward dynamics inverts (M + A) qdd + C qd + G.
    let qdd_ref = m
        .clone()
        .cholesky()
        .unwrap()
        .solve(&(v(&tau) - &c * v(&qd) - v(&g)));
    let mut qdd = vec![0.0; n];
    d.forward_dynamics(&q, &qd, &tau, &mut qdd).unwrap();
    assert!(rel(&qdd, qdd_ref.as_slice()) < 1e-10, "forward dynamics");
    // The one-pass terms.
    let mut terms = AllTerms::new(n);
    let input = AllTermsInput {
        q: &q,
        qd: &qd,
        tau: &tau,
        z: &z,
    };
    d.all_terms(&input, &mut terms).unwrap();
    assert!(rel(&terms.qdd, qdd_ref.as_slice()) < 1e-10, "all_terms qdd");
    assert!(rel(terms.m.as_slice(), m.as_slice()) < 1e-14, "all_terms M");
    assert!(rel(&terms.g, &g) < 1e-14, "all_terms G");
    assert!(
        rel(&terms.mdot_z, (&mdot * v(&z)).as_slice()) < 1e-12,
        "all_terms Mdot z"
    );
    // Kinetic energy 1/2 qd' (M + A) qd.
    let ke = 0.5 * v(&qd).dot(&(&m * v(&qd)));
    assert!((d.kinetic_energy(&q, &qd) - ke).abs() < 1e-12 * ke);
    assert!(m_rigid.iter().zip(m.iter()).any(|(x, y)| x != y));
}

#[test]
fn every_term_carries_the_armature_for_both_coriolis_variants() {
    let armature = [0.3, 0.25, 0.2, 0.15, 0.1, 0.05, 0.02];
    let model = panda().with_armature(armature.to_vec()).unwrap();
    check_against_matrices(UrdfDynamics::new(model.clone()), &armature);
    let half = UrdfDynamics::new(model).with_coriolis(CoriolisVariant::PaperHalfMdot);
    check_against_matrices(half, &armature);
}

#[test]
fn armature_on_a_coupled_mimic_model_is_per_coordinate() {
    let path = root().join("fixtures/urdf-extra/mimic_tree.urdf");
    let Ok(model) = Model::from_urdf_file(&path) else {
        panic!("{} must load", path.display());
    };
    let n = model.dof();
    let armature: Vec<f64> = (0..n).map(|i| 0.01 * (i + 1) as f64).collect();
    check_against_matrices(
        UrdfDynamics::new(model.with_armature(armature.clone()).unwrap()),
        &armature,
    );
}

#[test]
fn bad_armature_vectors_are_refused_naming_the_joint() {
    let model = panda();
    let err = model.with_armature(vec![0.1; 6]).unwrap_err();
    assert!(matches!(err, ModelError::Armature { .. }));
    assert!(
        err.to_string().contains("6 values given, the model has 7"),
        "{err}"
    );
    let mut a = vec![0.1; 7];
    a[3] = -0.5;
    let err = model.with_armature(a.clone()).unwrap_err().to_string();
    assert!(
        err.contains("joint 'panda_joint4'") && err.contains("-0.5"),
        "{err}"
    );
    a[3] = f64::NAN;
    let err = model.with_armature(a).unwrap_err().to_string();
    assert!(
        err.contains("joint 'panda_joint4'") && err.contains("NaN"),
        "{err}"
    );
    // All zeros is no armature at all: the same numbers as the model without it.
    let zero = model.with_armature(vec![0.0; 7]).unwrap();
    assert!(!zero.has_armature() && zero.armature().is_empty());
    assert!(model.with_armature(vec![0.2; 7]).unwrap().has_armature());
}

/// `theta` followed by the armature.
fn extended(d: &UrdfDynamics) -> DVector<f64> {
    DVector::from_iterator(
        d.num_params() + d.dof(),
        d.params().iter().chain(d.armature_params()).copied(),
    )
}

#[test]
fn names_and_values_follow_the_coordinates() {
    let armature = vec![0.3, 0.25, 0.2, 0.15, 0.1, 0.05, 0.02];
    let d = UrdfDynamics::new(panda().with_armature(armature.clone()).unwrap());
    let names: Vec<String> = (1..=7)
        .map(|j| format!("panda_joint{j}.armature"))
        .collect();
    assert_eq!(d.armature_param_names(), names);
    assert_eq!(d.armature_params(), armature);
    assert_eq!(d.params().len(), 70);
    let plain = UrdfDynamics::new(panda());
    assert_eq!(plain.armature_params(), vec![0.0; 7]);
    // A coupled mimic joint has no armature of its own: one name per coordinate.
    let mimic = Model::from_urdf_file_with(
        root().join("fixtures/urdf-extra/mimic_tree.urdf"),
        &UrdfOptions::default(),
    )
    .unwrap();
    let d = UrdfDynamics::new(mimic.clone());
    let expected: Vec<String> = mimic
        .joint_names()
        .iter()
        .map(|j| format!("{j}.armature"))
        .collect();
    assert!(mimic.all_joint_names().len() > mimic.dof());
    assert_eq!(d.armature_param_names(), expected);
    // Coupled: Y_arm theta_arm is the inverse dynamics of the model with that armature.
    let n = mimic.dof();
    let a: Vec<f64> = (0..n).map(|c| 0.05 + 0.03 * c as f64).collect();
    let mut geared = UrdfDynamics::new(mimic.with_armature(a).unwrap());
    let (q, qd, qdd) = (state(n, 0.2), state(n, 1.3), state(n, -0.7));
    let mut y = DMatrix::zeros(n, geared.num_params() + n);
    geared.regressor_standard(&q, &qd, &qdd, &mut y);
    let mut tau = vec![0.0; n];
    geared.inverse_dynamics(&q, &qd, &qdd, &mut tau);
    let e = rel((&y * extended(&geared)).as_slice(), &tau);
    assert!(e < 1e-12, "coupled mimic: {e:e}");
}

#[test]
fn armature_regressor_times_theta_matches_pinocchio_rnea() {
    let doc: Value = serde_json::from_str(
        &std::fs::read_to_string(root().join("fixtures/pinocchio/panda_arm_armature.json"))
            .unwrap(),
    )
    .unwrap();
    let model = panda().with_armature(vec_of(&doc["armature"])).unwrap();
    let names: Vec<&str> = doc["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap())
        .collect();
    assert_eq!(names, model.joint_names());
    let mut d = UrdfDynamics::new(model.clone());
    let theta = extended(&d);
    let mut data = Data::new(&model);
    let (mut y, mut y_trait) = (DMatrix::zeros(7, 77), DMatrix::zeros(7, 77));
    let mut worst = 0.0f64;
    for s in doc["states"].as_array().unwrap() {
        let (q, qd, qdd) = (vec_of(&s["q"]), vec_of(&s["qd"]), vec_of(&s["qdd"]));
        let input = RegressorInput::Standard { qdd: &qdd };
        regressor_with_armature(
            &model,
            &mut data,
            &q,
            &qd,
            input,
            CoriolisVariant::Exact,
            &mut y,
        );
        let tau = &y * &theta;
        worst = worst.max(rel(tau.as_slice(), &vec_of(&s["tau"])));
        d.regressor_standard(&q, &qd, &qdd, &mut y_trait);
        assert_eq!(y, y_trait);
        // Without the armature columns the product misses exactly A qdd.
        let rigid = y.columns(0, 70) * theta.rows(0, 70);
        let a_qdd: Vec<f64> = (0..7).map(|c| theta[70 + c] * qdd[c]).collect();
        let gap: Vec<f64> = (0..7).map(|i| tau[i] - rigid[i]).collect();
        assert!(rel(&gap, &a_qdd) < 1e-9, "{gap:?} vs {a_qdd:?}");
    }
    assert!(worst < 1e-12, "relative error {worst:e}");
}

/// The terms of each form from the matrices of `d`: standard `M x + C qd + G`,
/// Slotine-Li `M a + C v + G`, eq (47) `M a - 1/2 Mdot z + t11 (C qd + G)`.
fn from_matrices(d: &mut UrdfDynamics, form: usize, u: &[Vec<f64>; 4], t11: f64) -> DVector<f64> {
    let n = d.dof();
    let (q, qd, x, w) = (&u[0], &u[1], &u[2], &u[3]);
    let (mut m, mut c, mut mdot) = (
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, n),
    );
    let mut g = vec![0.0; n];
    d.mass_matrix(q, &mut m);
    d.coriolis_matrix(q, qd, &mut c);
    d.mass_matrix_derivative(q, qd, &mut mdot);
    d.gravity(q, &mut g);
    let v = |x: &[f64]| DVector::from_column_slice(x);
    match form {
        0 => &m * v(x) + &c * v(qd) + v(&g),
        1 => &m * v(x) + &c * v(w) + v(&g),
        _ => &m * v(x) - 0.5 * &mdot * v(w) + t11 * (&c * v(qd) + v(&g)),
    }
}

fn wide_regressor(d: &mut UrdfDynamics, form: usize, u: &[Vec<f64>; 4], t11: f64) -> DMatrix<f64> {
    let n = d.dof();
    let mut y = DMatrix::zeros(n, d.num_params() + n);
    let (q, qd, x, w) = (&u[0], &u[1], &u[2], &u[3]);
    match form {
        0 => d.regressor_standard(q, qd, x, &mut y),
        1 => d.regressor_slotine_li(q, qd, w, x, &mut y),
        _ => d.regressor_paper(&RneaMdotInput { q, qd, a: x, z: w }, t11, &mut y),
    }
    y
}

#[test]
fn armature_columns_are_finite_differences_in_every_form() {
    let base = panda();
    let armature = vec![0.12, 0.2, 0.05, 0.08, 0.15, 0.03, 0.1];
    let n = 7;
    let u = [state(n, 0.3), state(n, 1.1), state(n, 2.0), state(n, -0.4)];
    let (t11, h) = (0.8, 1e-3);
    for coriolis in [CoriolisVariant::Exact, CoriolisVariant::PaperHalfMdot] {
        let mk = |a: &[f64]| {
            UrdfDynamics::new(base.with_armature(a.to_vec()).unwrap()).with_coriolis(coriolis)
        };
        let mut d = mk(&armature);
        for form in 0..3 {
            let y = wide_regressor(&mut d, form, &u, t11);
            let theta = extended(&d);
            let terms = from_matrices(&mut d, form, &u, t11);
            let e = rel((&y * &theta).as_slice(), terms.as_slice());
            assert!(
                e < 1e-12,
                "{coriolis:?} form {form}: Y theta vs terms {e:e}"
            );
            // The rigid columns are those of the narrow regressor.
            let mut narrow = DMatrix::zeros(n, 70);
            let (model, data) = d.parts_mut();
            let input = match form {
                0 => RegressorInput::Standard { qdd: &u[2] },
                1 => RegressorInput::SlotineLi { v: &u[3], a: &u[2] },
                _ => RegressorInput::Paper {
                    a: &u[2],
                    z: &u[3],
                    t11,
                },
            };
            regressor(model, data, &u[0], &u[1], input, coriolis, &mut narrow);
            assert_eq!(y.columns(0, 70), narrow);
            for c in 0..n {
                let (mut up, mut down) = (armature.clone(), armature.clone());
                up[c] += h;
                down[c] -= h;
                let fd = (from_matrices(&mut mk(&up), form, &u, t11)
                    - from_matrices(&mut mk(&down), form, &u, t11))
                    / (2.0 * h);
                let col = y.column(70 + c).into_owned();
                assert!(
                    (&fd - &col).amax() < 1e-9,
                    "{coriolis:?} form {form} column {c}: {fd} vs {col}"
                );
                // Closed form: e_c times the entry of the vector that multiplies M.
                assert_eq!(col[c], u[2][c]);
                assert_eq!(col.iter().filter(|v| **v != 0.0).count(), 1);
            }
        }
    }
}

#[test]
fn adjoint_and_override_take_armature_indices() {
    let base = panda();
    let n = 7;
    let truth = vec![0.12, 0.2, 0.05, 0.08, 0.15, 0.03, 0.1];
    let u = [state(n, 0.3), state(n, 1.1), state(n, 2.0), state(n, -0.4)];
    let x = RneaMdotInput {
        q: &u[0],
        qd: &u[1],
        a: &u[2],
        z: &u[3],
    };
    // Mixed, out of order: armature, body 6 inertial, armature, body 0 inertial.
    let cols = [73, 61, 60, 70, 5, 76, 3];
    for coriolis in [CoriolisVariant::Exact, CoriolisVariant::PaperHalfMdot] {
        let mut geared =
            UrdfDynamics::new(base.with_armature(truth.clone()).unwrap()).with_coriolis(coriolis);
        let y = wide_regressor(&mut geared, 2, &u, 1.0);
        let theta = extended(&geared);
        // A model without armature, overridden to the true armature and the same inertial
        // values, is the geared model.
        let mut d = UrdfDynamics::new(base.clone()).with_coriolis(coriolis);
        let values: Vec<f64> = cols.iter().map(|&c| theta[c]).collect();
        d.set_param_values(&cols, &values).unwrap();
        assert_eq!(d.armature_params()[3], truth[3]);
        assert_eq!(d.armature_params()[0], truth[0]);
        let all: Vec<usize> = (70..77).collect();
        d.set_param_values(&all, &truth).unwrap();
        assert_eq!(d.armature_params(), truth);
        let (mut tau, mut grad) = (vec![0.0; n], vec![0.0; cols.len()]);
        d.inverse_dynamics_mdot_adjoint(&x, &cols, &mut tau, &mut grad)
            .unwrap();
        let yz = y.transpose() * DVector::from_column_slice(&u[3]);
        let want: Vec<f64> = cols.iter().map(|&c| yz[c]).collect();
        assert!(
            rel(&grad, &want) < 1e-12,
            "{coriolis:?}: {grad:?} vs {want:?}"
        );
        assert_eq!(grad[0], u[2][3] * u[3][3]);
        assert!(rel(&tau, (&y * &theta).as_slice()) < 1e-12);
        // Out of range: beyond the armature.
        let e = d.inverse_dynamics_mdot_adjoint(&x, &[77], &mut tau, &mut grad[..1]);
        assert!(
            matches!(
                e,
                Err(DynError::Params(ModelError::ParamIndex {
                    index: 77,
                    count: 77
                }))
            ),
            "{e:?}"
        );
        assert!(d.set_param_values(&[3, 77], &[0.0, 0.0]).is_err());
    }
}
