//! The all-terms pass (world coordinates) against the single algorithms (body
//! coordinates): M, G and `Mdot z` (against the matrix `Mdot` times `z`) to 1e-13 x the
//! largest entry of each, qdd solving `M qdd = tau - bias` of `crba` and `bias` to 1e-13
//! (and so forward_dynamics' qdd to 1e-13 times the condition of M), on chains, a branched tree with a prismatic joint,
//! the mimic corpus robots coupled and independent, and the analytic two-link arm (the
//! trait's default).

use nalgebra::{DMatrix, DVector};
use optctl_core::rng::{Lcg64, Rng64};
use optctl_dyn::algorithms::{
    AllTerms, AllTermsInput, all_terms, bias, crba, forward_dynamics, gravity,
    mass_matrix_derivative,
};
use optctl_dyn::{Data, Dynamics, MimicMode, Model, TwoLinkArm, UrdfDynamics, UrdfOptions};

fn fixture(name: &str) -> String {
    format!("{}/../../fixtures/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// `|a - b|_max <= tol max(|b|_max, floor)`.
fn close(name: &str, what: &str, a: &[f64], b: &[f64], tol: f64, floor: f64) {
    assert_eq!(a.len(), b.len(), "{name}: {what}");
    let scale = b.iter().fold(floor, |m, x| m.max(x.abs()));
    let err = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(
        err <= tol * scale,
        "{name}: {what}: error {err:e} of {scale:e}"
    );
}

fn check_model(name: &str) {
    let model = Model::from_urdf_file(fixture(name)).unwrap();
    check(name, &model, true);
}

/// `regular`: whether `M(q)` is positive definite (romeo's is not: bodies without inertia).
fn check_mimic(name: &str, regular: bool) {
    for mode in [MimicMode::Coupled, MimicMode::Independent] {
        let options = UrdfOptions::default().mimic(mode);
        let model = Model::from_urdf_file_with(fixture(name), &options).unwrap();
        check(&format!("{name} ({mode:?})"), &model, regular);
    }
}

fn check(name: &str, model: &Model, regular: bool) {
    let n = model.dof();
    let mut data = Data::new(model);
    let mut terms = AllTerms::for_model(model);
    let mut rng = Lcg64::new(7);
    let mut solved = 0;
    for _ in 0..20 {
        let q = rng.symmetric_vector(n, 2.0);
        let qd = rng.symmetric_vector(n, 2.0);
        let tau = rng.symmetric_vector(n, 20.0);
        let z = rng.symmetric_vector(n, 1.0);
        let ok = all_terms(model, &mut terms, &q, &qd, &tau, &z);

        let b = bias(model, &mut data, &q, &qd).to_vec();
        let m = crba(model, &mut data, &q).clone();
        let g = gravity(model, &mut data, &q).to_vec();
        let mdot = mass_matrix_derivative(model, &mut data, &q, &qd).clone();
        close(name, "M", terms.m.as_slice(), m.as_slice(), 1e-13, 0.0);
        close(name, "G", &terms.g, &g, 1e-13, 0.0);
        let mz = (&mdot * DVector::from_column_slice(&z)).as_slice().to_vec();
        close(name, "Mdot z", &terms.mdot_z, &mz, 1e-13, 0.0);
        match forward_dynamics(model, &mut data, &q, &qd, &tau) {
            Ok(qdd) => {
                assert!(ok.is_ok(), "{name}: all_terms refused a regular M");
                // qdd solves the single algorithms' M qdd = tau - bias to 1e-13 (backward
                // error), so it is forward_dynamics' qdd to 1e-13 times the condition of M.
                let x = DVector::from_column_slice(&terms.qdd);
                let lhs = (&m * &x).as_slice().to_vec();
                let rhs: Vec<f64> = (0..n).map(|i| tau[i] - b[i]).collect();
                close(name, "M qdd + bias", &lhs, &rhs, 1e-13, m.amax() * x.amax());
                let norm = |a: &DMatrix<f64>| {
                    (0..n).fold(0.0f64, |s, i| s.max(a.row(i).iter().map(|v| v.abs()).sum()))
                };
                let cond = norm(&m) * norm(&m.clone().try_inverse().unwrap());
                close(name, "qdd", &terms.qdd, qdd, 1e-13 * cond.max(1.0), 0.0);
                solved += 1;
            }
            Err(_) => assert!(ok.is_err(), "{name}: all_terms solved a singular M"),
        }
    }
    assert!(solved > 0 || !regular, "{name}: no regular M");
}

#[test]
fn panda_terms_equal_the_single_algorithms() {
    check_model("panda_arm.urdf");
}

#[test]
fn ur5_terms_equal_the_single_algorithms() {
    check_model("ur5_robot.urdf");
}

#[test]
fn branched_prismatic_terms_equal_the_single_algorithms() {
    check_model("urdf-extra/branched_mixed.urdf");
    check_model("urdf-extra/serial_prismatic.urdf");
}

#[test]
fn mimic_corpus_terms_equal_the_single_algorithms() {
    check_mimic("corpus/panda.urdf", true);
    check_mimic("corpus/romeo.urdf", false);
}

#[test]
fn the_trait_method_matches_the_default_composition() {
    // UrdfDynamics overrides `all_terms`; the two-link arm uses the default.
    let mut urdf = UrdfDynamics::from_urdf_file(fixture("panda_arm.urdf")).unwrap();
    let n = urdf.dof();
    let (q, qd) = (vec![0.3; n], vec![-0.7; n]);
    let (tau, z) = (vec![2.0; n], vec![0.4; n]);
    let mut out = AllTerms::new(n);
    let x = AllTermsInput {
        q: &q,
        qd: &qd,
        tau: &tau,
        z: &z,
    };
    assert!(urdf.all_terms(&x, &mut out).is_ok());
    let mut qdd = vec![0.0; n];
    assert!(urdf.forward_dynamics(&q, &qd, &tau, &mut qdd).is_ok());
    close("panda_arm", "qdd", &out.qdd, &qdd, 1e-13, 0.0);

    let mut arm = TwoLinkArm::paper(optctl_dyn::CoriolisVariant::Exact);
    let mut out = AllTerms::new(2);
    let (q, qd, tau, z) = ([0.4, -0.2], [1.0, 0.5], [3.0, -1.0], [0.3, -0.6]);
    let x = AllTermsInput {
        q: &q,
        qd: &qd,
        tau: &tau,
        z: &z,
    };
    assert!(arm.all_terms(&x, &mut out).is_ok());
    let mut m = DMatrix::zeros(2, 2);
    let mut mdot = DMatrix::zeros(2, 2);
    let mut g = vec![0.0; 2];
    let mut qdd = vec![0.0; 2];
    arm.mass_matrix(&q, &mut m);
    arm.mass_matrix_derivative(&q, &qd, &mut mdot);
    arm.gravity(&q, &mut g);
    assert!(arm.forward_dynamics(&q, &qd, &tau, &mut qdd).is_ok());
    assert_eq!(out.m, m);
    assert_eq!(out.g, g);
    assert_eq!(out.qdd, qdd);
    for i in 0..2 {
        let want = mdot[(i, 0)] * z[0] + mdot[(i, 1)] * z[1];
        assert!((out.mdot_z[i] - want).abs() < 1e-14 * (1.0 + want.abs()));
    }
    assert!(out.mdot_z.iter().any(|v| v.abs() > 1e-3));
}
