//! The all-terms pass against the single algorithms: bias, M and qdd bit for bit, G to
//! rounding (it comes from the composite inertias), `Mdot z` against the matrix `Mdot`
//! times `z`, on chains, a branched tree with a prismatic joint and the analytic two-link
//! arm (the trait's default).

use nalgebra::DMatrix;
use optctl_core::rng::{Lcg64, Rng64};
use optctl_dyn::algorithms::{
    AllTerms, AllTermsInput, all_terms, bias, crba, forward_dynamics, gravity,
    mass_matrix_derivative,
};
use optctl_dyn::{Data, Dynamics, Model, TwoLinkArm, UrdfDynamics};

fn fixture(name: &str) -> String {
    format!("{}/../../fixtures/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn check_model(name: &str) {
    let model = Model::from_urdf_file(fixture(name)).unwrap();
    let n = model.dof();
    let mut data = Data::new(&model);
    let mut terms = AllTerms::new(n);
    let mut rng = Lcg64::new(7);
    for _ in 0..20 {
        let q = rng.symmetric_vector(n, 2.0);
        let qd = rng.symmetric_vector(n, 2.0);
        let tau = rng.symmetric_vector(n, 20.0);
        let z = rng.symmetric_vector(n, 1.0);
        all_terms(&model, &mut terms, &q, &qd, &tau, &z).unwrap();

        let b = bias(&model, &mut data, &q, &qd).to_vec();
        let m = crba(&model, &mut data, &q).clone();
        let g = gravity(&model, &mut data, &q).to_vec();
        let qdd = forward_dynamics(&model, &mut data, &q, &qd, &tau)
            .unwrap()
            .to_vec();
        let mdot = mass_matrix_derivative(&model, &mut data, &q, &qd).clone();
        assert_eq!(terms.m, m, "{name}: M");
        // G from the composite inertias: the gravity recursion's value to rounding.
        let gscale = g.iter().fold(1.0f64, |a, x| a.max(x.abs()));
        for i in 0..n {
            let err = (terms.g[i] - g[i]).abs();
            assert!(
                err < 1e-13 * gscale,
                "{name}: G[{i}] = {} vs {} (error {err:e})",
                terms.g[i],
                g[i]
            );
        }
        assert_eq!(terms.qdd, qdd, "{name}: qdd");
        // qdd solves M qdd = tau - bias.
        let res = &m * nalgebra::DVector::from_column_slice(&qdd);
        for i in 0..n {
            assert!((res[i] - (tau[i] - b[i])).abs() < 1e-9 * (1.0 + tau[i].abs()));
        }
        let mz = &mdot * nalgebra::DVector::from_column_slice(&z);
        let scale = mdot.amax().max(1.0);
        for i in 0..n {
            let err = (terms.mdot_z[i] - mz[i]).abs();
            assert!(
                err < 1e-12 * scale,
                "{name}: (Mdot z)[{i}] = {} vs {} (error {err:e})",
                terms.mdot_z[i],
                mz[i]
            );
        }
    }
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
    assert_eq!(out.qdd, qdd);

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
