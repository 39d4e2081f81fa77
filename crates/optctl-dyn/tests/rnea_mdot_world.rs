//! The laws' operator on a plant pass's world kinematics
//! (`LinearInParameters::inverse_dynamics_mdot_adjoint_shared`, `RneaMdotWorld`) against
//! the matrix formula `M a + C qd + G - 1/2 Mdot z` of the single algorithms and against
//! the body-frame pass with its adjoint product, for controller models whose inertias
//! differ from the plant's on some bodies (and equal it on others), on chains, a branched
//! tree with a prismatic joint and the mimic corpus robots (coupled and independent);
//! kinematics of another state or tree are not used.

use nalgebra::DVector;
use optctl_core::rng::{Lcg64, Rng64};
use optctl_dyn::algorithms::{
    AllTerms, AllTermsInput, RneaMdotInput, RneaMdotShared, RneaMdotWorld, WorldKinematics,
    all_terms, all_terms_begin, coriolis_matrix, crba, gravity, mass_matrix_derivative,
};
use optctl_dyn::{Data, DynError, LinearInParameters, MimicMode, Model, UrdfDynamics, UrdfOptions};

fn fixture(name: &str) -> String {
    format!("{}/../../fixtures/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// `|a - b|_max <= tol max(|b|_max, 1)`.
fn close(what: &str, a: &[f64], b: &[f64], tol: f64) {
    let scale = b.iter().fold(1.0f64, |m, x| m.max(x.abs()));
    let err = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(err <= tol * scale, "{what}: error {err:e} of {scale:e}");
}

fn on_pass<'a>(x: RneaMdotInput<'a>, kinematics: &'a WorldKinematics<'a>) -> RneaMdotShared<'a> {
    RneaMdotShared { x, kinematics }
}

/// `M a + C qd + G - 1/2 Mdot z` of `model` from the single algorithms' matrices.
fn matrix_formula(model: &Model, data: &mut Data, x: &RneaMdotInput<'_>) -> DVector<f64> {
    let v = |s: &[f64]| DVector::from_column_slice(s);
    let m = crba(model, data, x.q).clone();
    let c = coriolis_matrix(model, data, x.q, x.qd).clone();
    let g = v(gravity(model, data, x.q));
    let mdot = mass_matrix_derivative(model, data, x.q, x.qd).clone();
    &m * v(x.a) + &c * v(x.qd) + g - &mdot * v(x.z) * 0.5
}

/// A controller model: the plant with the parameters of every third body (and the last)
/// changed, the others as the plant's.
fn controller_of(plant: &Model) -> Model {
    let mut theta = plant.params();
    let nb = plant.nbodies();
    for k in (0..nb).filter(|k| k % 3 == 1 || *k == nb - 1) {
        let p = &mut theta[10 * k..10 * k + 10];
        p[0] = 1.3 * p[0] + 0.2;
        p[1] += 0.02;
        p[3] -= 0.01;
        for x in &mut p[4..] {
            *x *= 1.1;
        }
        p[4] += 0.01;
        p[6] += 0.01;
        p[9] += 0.01;
    }
    plant.with_params(&theta).unwrap()
}

fn check(name: &str, plant: &Model) {
    let n = plant.dof();
    let ctrl = controller_of(plant);
    let mut reference = UrdfDynamics::new(ctrl.clone());
    let mut shared = UrdfDynamics::new(ctrl.clone());
    let mut data = Data::new(&ctrl);
    let mut terms = AllTerms::for_model(plant);
    let np = ctrl.num_params();
    // Every column of the last body, and scattered ones of others.
    let mut cols: Vec<usize> = (np - 10..np).collect();
    cols.extend([3, 10 * (ctrl.nbodies() / 2) + 7, 0]);
    let mut rng = Lcg64::new(11);
    for _ in 0..10 {
        let q = rng.symmetric_vector(n, 2.0);
        let qd = rng.symmetric_vector(n, 2.0);
        let a = rng.symmetric_vector(n, 3.0);
        let z = rng.symmetric_vector(n, 1.0);
        let z_other = rng.symmetric_vector(n, 1.0);
        let x = RneaMdotInput {
            q: &q,
            qd: &qd,
            a: &a,
            z: &z,
        };
        let want = matrix_formula(&ctrl, &mut data, &x);
        // The body-frame pass and its adjoint product.
        let (mut tau_b, mut grad_b) = (vec![0.0; n], vec![0.0; cols.len()]);
        reference
            .inverse_dynamics_mdot_adjoint(&x, &cols, &mut tau_b, &mut grad_b)
            .unwrap();
        // The plant pass at the law's z (the operator from the plant's terms plus the
        // differing bodies) and at another z (the world recursions of every body).
        for (how, z_plant) in [("same z", &z), ("other z", &z_other)] {
            all_terms_begin(plant, &mut terms, &q, &qd, z_plant);
            let kin = terms.kinematics().expect("a URDF pass");
            let (mut tau, mut grad) = (vec![0.0; n], vec![0.0; cols.len()]);
            shared
                .inverse_dynamics_mdot_adjoint_shared(&on_pass(x, &kin), &cols, &mut tau, &mut grad)
                .unwrap();
            let what = format!("{name} ({how})");
            close(&format!("{what}: torque"), &tau, want.as_slice(), 1e-12);
            close(&format!("{what}: torque vs body pass"), &tau, &tau_b, 1e-12);
            close(&format!("{what}: Y' z"), &grad, &grad_b, 1e-12);
            assert!(
                grad.iter().any(|g| g.abs() > 1e-3),
                "{what}: a zero gradient"
            );
        }
        let kin = terms.kinematics().expect("a URDF pass");
        let (mut tau, mut grad) = (vec![0.0; n], vec![0.0; cols.len()]);

        // Kinematics of another state are not used: the pass refuses them and the trait
        // method takes the model's own pass.
        let q2: Vec<f64> = q.iter().map(|v| v + 0.25).collect();
        let x2 = RneaMdotInput { q: &q2, ..x };
        let mut own = Data::new(&ctrl);
        assert!(matches!(
            RneaMdotWorld::new(&ctrl, &mut own, &kin, &x2),
            Err(DynError::Kinematics)
        ));
        shared
            .inverse_dynamics_mdot_adjoint_shared(&on_pass(x2, &kin), &cols, &mut tau, &mut grad)
            .unwrap();
        reference
            .inverse_dynamics_mdot_adjoint(&x2, &cols, &mut tau_b, &mut grad_b)
            .unwrap();
        assert_eq!(tau, tau_b, "{name}: kinematics of another state were used");
        assert_eq!(grad, grad_b);
    }
}

#[test]
fn panda_and_ur5_operator_on_shared_kinematics() {
    for name in ["panda_arm.urdf", "ur5_robot.urdf"] {
        check(name, &Model::from_urdf_file(fixture(name)).unwrap());
    }
}

#[test]
fn branched_prismatic_operator_on_shared_kinematics() {
    for name in [
        "urdf-extra/branched_mixed.urdf",
        "urdf-extra/serial_prismatic.urdf",
    ] {
        check(name, &Model::from_urdf_file(fixture(name)).unwrap());
    }
}

#[test]
fn mimic_operator_on_shared_kinematics() {
    for mode in [MimicMode::Coupled, MimicMode::Independent] {
        let options = UrdfOptions::default().mimic(mode);
        let path = fixture("corpus/panda.urdf");
        let model = Model::from_urdf_file_with(path, &options).unwrap();
        check(&format!("panda with gripper ({mode:?})"), &model);
    }
}

/// Models loaded apart from one file share the tree (compared word by word); a model of
/// another tree does not, and a changed placement is another tree.
#[test]
fn kinematics_match_by_tree_and_state() {
    let panda = Model::from_urdf_file(fixture("panda_arm.urdf")).unwrap();
    let again = Model::from_urdf_file(fixture("panda_arm.urdf")).unwrap();
    let ur5 = Model::from_urdf_file(fixture("ur5_robot.urdf")).unwrap();
    let n = panda.dof();
    let (q, qd, z) = (vec![0.2; n], vec![-0.3; n], vec![0.1; n]);
    let mut terms = AllTerms::for_model(&panda);
    assert!(terms.kinematics().is_none());
    all_terms_begin(&panda, &mut terms, &q, &qd, &z);
    let kin = terms.kinematics().unwrap();
    assert!(kin.matches(&panda, &q, &qd));
    assert!(kin.matches(&again, &q, &qd));
    assert!(kin.matches(&controller_of(&panda), &q, &qd));
    assert!(!kin.matches(&panda, &q, &z));
    let m = ur5.dof();
    assert!(!kin.matches(&ur5, &q[..m], &qd[..m]));
    let xml = std::fs::read_to_string(fixture("panda_arm.urdf")).unwrap();
    let moved = xml.replacen("xyz=\"0 0 0.333\"", "xyz=\"0 0 0.334\"", 1);
    assert_ne!(moved, xml, "the fixture's first joint origin");
    let moved = Model::from_urdf_str(&moved).unwrap();
    assert!(!kin.matches(&moved, &q, &qd));
}

/// `all_terms` after `all_terms_begin` at the same state solves only, with the bits of
/// the whole pass; at another state (or after the solve, another call) it runs the whole
/// pass again.
#[test]
fn begin_then_solve_is_the_whole_pass() {
    let model = Model::from_urdf_file(fixture("panda_arm.urdf")).unwrap();
    let n = model.dof();
    let mut rng = Lcg64::new(5);
    let (q, qd) = (rng.symmetric_vector(n, 2.0), rng.symmetric_vector(n, 2.0));
    let (tau, z) = (rng.symmetric_vector(n, 20.0), rng.symmetric_vector(n, 1.0));
    let q2: Vec<f64> = q.iter().map(|v| 0.5 * v).collect();
    let mut whole = AllTerms::for_model(&model);
    let mut split = AllTerms::for_model(&model);
    for (qa, qb) in [(&q, &q), (&q2, &q)] {
        all_terms(&model, &mut whole, qb, &qd, &tau, &z).unwrap();
        all_terms_begin(&model, &mut split, qa, &qd, &z);
        all_terms(&model, &mut split, qb, &qd, &tau, &z).unwrap();
        assert_eq!(split.qdd, whole.qdd);
        assert_eq!(split.m, whole.m);
        assert_eq!(split.g, whole.g);
        assert_eq!(split.mdot_z, whole.mdot_z);
    }
    // The trait method of a URDF model: the same.
    let mut dynamics = UrdfDynamics::new(model.clone());
    use optctl_dyn::Dynamics;
    dynamics.all_terms_begin(&q, &qd, &z, &mut split).unwrap();
    let x = AllTermsInput {
        q: &q,
        qd: &qd,
        tau: &tau,
        z: &z,
    };
    dynamics.all_terms(&x, &mut split).unwrap();
    all_terms(&model, &mut whole, &q, &qd, &tau, &z).unwrap();
    assert_eq!(split.qdd, whole.qdd);
}

/// A controller model under another gravity than the plant's, at the plant pass's `z`:
/// the plant's terms do not apply, the world recursions give the controller's operator.
#[test]
fn other_gravity_takes_the_world_recursions() {
    let plant = Model::from_urdf_file(fixture("panda_arm.urdf")).unwrap();
    let ctrl = controller_of(&plant).with_gravity([0.3, -0.2, -9.7]);
    let n = plant.dof();
    let mut rng = Lcg64::new(3);
    let (q, qd) = (rng.symmetric_vector(n, 2.0), rng.symmetric_vector(n, 2.0));
    let (a, z) = (rng.symmetric_vector(n, 3.0), rng.symmetric_vector(n, 1.0));
    let mut terms = AllTerms::for_model(&plant);
    all_terms_begin(&plant, &mut terms, &q, &qd, &z);
    let kin = terms.kinematics().unwrap();
    let x = RneaMdotInput {
        q: &q,
        qd: &qd,
        a: &a,
        z: &z,
    };
    let mut data = Data::new(&ctrl);
    let tau = RneaMdotWorld::new(&ctrl, &mut data, &kin, &x)
        .unwrap()
        .torque()
        .to_vec();
    let want = matrix_formula(&ctrl, &mut data, &x);
    close("panda, other gravity", &tau, want.as_slice(), 1e-12);
}
