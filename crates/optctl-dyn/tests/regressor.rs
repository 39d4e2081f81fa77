//! The numeric regressors reproduce the dynamics they stand for, `Y theta`, to 1e-10
//! relative (max abs error / max abs value) on the Panda and UR5 URDFs, the extra URDF
//! fixtures, the paper's arm and random kinematic trees:
//!
//! - standard: `rnea(q, qd, qdd)`;
//! - Slotine-Li: `crba(q) a + coriolis_matrix(q, qd) v + gravity(q)`;
//! - paper (eq 47): `M a - 1/2 mass_matrix_derivative(q, qd) z + t11 (C qd + G)`;
//! - the paper's example model (`C = 1/2 Mdot`) for each kind;
//!
//! and the standard one equals Pinocchio's `computeJointTorqueRegressor` to 1e-9.

use nalgebra::{DMatrix, DVector};
use optctl_core::rng::{Lcg64, Rng64};
use optctl_dyn::RneaMdotInput;
use optctl_dyn::algorithms::{coriolis_matrix, crba, gravity, mass_matrix_derivative, rnea};
use optctl_dyn::regressor::{
    ParamPartition, RegressorInput, regressor, regressor_paper, regressor_slotine_li,
    regressor_standard,
};
use optctl_dyn::{
    CoriolisVariant, Data, Dynamics, LinearInParameters, Model, TwoLinkArm, UrdfDynamics,
};
use serde_json::Value;
use std::path::PathBuf;

const TOL: f64 = 1e-10;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A random URDF tree with `n` moving joints (revolute, continuous, prismatic; aligned,
/// negative and unaligned axes), random origins and inertias with rotated inertial
/// frames, and a few fixed joints carrying mass.
fn random_urdf(seed: u64, n: usize) -> String {
    let mut rng = Lcg64::new(seed ^ 0x9e37_79b9_7f4a_7c15);
    let mut s = String::from(r#"<?xml version="1.0"?><robot name="random"><link name="base"/>"#);
    let mut links = vec!["base".to_string()];
    let xyz = |rng: &mut Lcg64| {
        format!(
            "{} {} {}",
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.5, 0.5),
            rng.uniform(-0.5, 0.5)
        )
    };
    let rpy = |rng: &mut Lcg64| {
        format!(
            "{} {} {}",
            rng.uniform(-3.0, 3.0),
            rng.uniform(-1.5, 1.5),
            rng.uniform(-3.0, 3.0)
        )
    };
    let inertial = |rng: &mut Lcg64| {
        let m = rng.uniform(0.2, 3.0);
        let (a, b) = (rng.uniform(0.01, 0.2), rng.uniform(0.01, 0.2));
        let c = rng.uniform((a - b).abs() + 0.005, a + b);
        format!(
            r#"<inertial><origin xyz="{}" rpy="{}"/><mass value="{m}"/><inertia ixx="{a}" ixy="0" ixz="0" iyy="{b}" iyz="0" izz="{c}"/></inertial>"#,
            xyz(rng),
            rpy(rng)
        )
    };
    let mut moving = 0;
    let mut k = 0;
    while moving < n {
        k += 1;
        let parent = links[if links.len() > 1 && rng.below(4) == 0 {
            rng.below(links.len())
        } else {
            links.len() - 1
        }]
        .clone();
        let name = format!("l{k}");
        s.push_str(&format!(
            r#"<link name="{name}">{}</link>"#,
            inertial(&mut rng)
        ));
        let fixed = rng.below(6) == 0;
        let kind = if fixed {
            "fixed"
        } else {
            ["revolute", "continuous", "prismatic"][rng.below(3)]
        };
        let axis = match rng.below(5) {
            0 => "1 0 0".to_string(),
            1 => "0 -1 0".to_string(),
            2 => "0 0 1".to_string(),
            _ => {
                let v = [
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(-1.0, 1.0),
                    rng.uniform(0.2, 1.0),
                ];
                let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                format!("{} {} {}", v[0] / l, v[1] / l, v[2] / l)
            }
        };
        s.push_str(&format!(
            r#"<joint name="j{k}" type="{kind}"><parent link="{parent}"/><child link="{name}"/><origin xyz="{}" rpy="{}"/><axis xyz="{axis}"/><limit lower="-2" upper="2" effort="10" velocity="2"/></joint>"#,
            xyz(&mut rng),
            rpy(&mut rng)
        ));
        links.push(name);
        if !fixed {
            moving += 1;
        }
    }
    s.push_str("</robot>");
    s
}

fn fixture_models() -> Vec<(String, Model)> {
    let mut out = Vec::new();
    for f in [
        "fixtures/panda_arm.urdf",
        "fixtures/ur5_robot.urdf",
        "fixtures/paper_two_link.urdf",
    ] {
        out.push((
            f.to_string(),
            Model::from_urdf_file(root().join(f)).unwrap(),
        ));
    }
    let extra = root().join("fixtures/urdf-extra");
    if let Ok(dir) = std::fs::read_dir(&extra) {
        let mut files: Vec<PathBuf> = dir
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|e| e == "urdf"))
            .collect();
        files.sort();
        for f in files {
            out.push((f.display().to_string(), Model::from_urdf_file(&f).unwrap()));
        }
    }
    out
}

fn mul(y: &DMatrix<f64>, theta: &[f64]) -> DVector<f64> {
    y * DVector::from_column_slice(theta)
}

fn rel_err(got: &DVector<f64>, want: &DVector<f64>) -> f64 {
    let scale = want.amax();
    let err = (got - want).amax();
    if scale > 0.0 { err / scale } else { err }
}

/// Worst relative errors of the three kinds (and of the `C = 1/2 Mdot` variants) on
/// `model` over `states` random states.
fn check_model(label: &str, model: &Model, states: usize, seed: u64) -> [f64; 6] {
    let n = model.dof();
    let theta = model.params();
    let mut data = Data::new(model);
    let mut y = DMatrix::zeros(n, model.num_params());
    let mut rng = Lcg64::new(seed);
    let mut worst = [0.0f64; 6];
    for s in 0..states {
        let q = rng.vector(n, -3.0, 3.0);
        let qd = rng.vector(n, -2.0, 2.0);
        let qdd = rng.vector(n, -2.0, 2.0);
        let v = rng.vector(n, -2.0, 2.0);
        let a = rng.vector(n, -2.0, 2.0);
        let z = rng.vector(n, -2.0, 2.0);
        let t11 = rng.uniform(0.3, 3.0);
        let m = crba(model, &mut data, &q).clone();
        let c = coriolis_matrix(model, &mut data, &q, &qd).clone();
        let g = DVector::from_column_slice(gravity(model, &mut data, &q));
        let mdot = mass_matrix_derivative(model, &mut data, &q, &qd).clone();
        let dv = |x: &[f64]| DVector::from_column_slice(x);
        let tau = dv(rnea(model, &mut data, &q, &qd, &qdd));

        regressor_standard(model, &mut data, &q, &qd, &qdd, &mut y);
        let e0 = rel_err(&mul(&y, &theta), &tau);
        regressor_slotine_li(model, &mut data, &q, &qd, &v, &a, &mut y);
        let e1 = rel_err(&mul(&y, &theta), &(&m * dv(&a) + &c * dv(&v) + &g));
        regressor_paper(model, &mut data, &q, &qd, &a, &z, t11, &mut y);
        let want = &m * dv(&a) - &mdot * dv(&z) * 0.5 + (&c * dv(&qd) + &g) * t11;
        let e2 = rel_err(&mul(&y, &theta), &want);

        let half = CoriolisVariant::PaperHalfMdot;
        regressor(
            model,
            &mut data,
            &q,
            &qd,
            RegressorInput::Standard { qdd: &qdd },
            half,
            &mut y,
        );
        let e3 = rel_err(
            &mul(&y, &theta),
            &(&m * dv(&qdd) + &mdot * dv(&qd) * 0.5 + &g),
        );
        let input = RegressorInput::SlotineLi { v: &v, a: &a };
        regressor(model, &mut data, &q, &qd, input, half, &mut y);
        let e4 = rel_err(&mul(&y, &theta), &(&m * dv(&a) + &mdot * dv(&v) * 0.5 + &g));
        let input = RegressorInput::Paper { a: &a, z: &z, t11 };
        regressor(model, &mut data, &q, &qd, input, half, &mut y);
        let w = dv(&qd) * t11 - dv(&z);
        let e5 = rel_err(
            &mul(&y, &theta),
            &(&m * dv(&a) + &mdot * w * 0.5 + &g * t11),
        );

        for (k, e) in [e0, e1, e2, e3, e4, e5].into_iter().enumerate() {
            assert!(e <= TOL, "{label} state {s}: kind {k} relative error {e:e}");
            worst[k] = worst[k].max(e);
        }
    }
    worst
}

#[test]
fn regressors_reproduce_the_dynamics_on_the_fixtures() {
    for (label, model) in fixture_models() {
        let w = check_model(&label, &model, 30, 7);
        println!(
            "{label:>45}: standard {:.1e}  slotine-li {:.1e}  paper {:.1e}  | C = Mdot/2: {:.1e} {:.1e} {:.1e}",
            w[0], w[1], w[2], w[3], w[4], w[5]
        );
    }
}

#[test]
fn regressors_reproduce_the_dynamics_on_random_trees() {
    let mut worst = [0.0f64; 6];
    for seed in 0..60u64 {
        let n = 1 + (seed as usize % 12);
        let xml = random_urdf(seed, n);
        let model =
            Model::from_urdf_str(&xml).unwrap_or_else(|e| panic!("seed {seed}: {e}\n{xml}"));
        let w = check_model(
            &format!("random seed {seed} (n = {n})"),
            &model,
            5,
            seed + 100,
        );
        for k in 0..6 {
            worst[k] = worst[k].max(w[k]);
        }
    }
    println!("random trees, worst relative errors: {worst:?}");
}

fn vec_of(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

/// Our standard regressor against Pinocchio's `computeJointTorqueRegressor` from the
/// reference JSON (Pinocchio's joint order; blocks and rows mapped by joint name).
fn check_pinocchio(name: &str) -> f64 {
    let path = root().join(format!("fixtures/pinocchio/{name}.json"));
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let model = Model::from_urdf_file(root().join(doc["urdf"].as_str().unwrap())).unwrap();
    let n = model.dof();
    let perm: Vec<usize> = doc["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| model.joint_index(s.as_str().unwrap()).unwrap())
        .collect();
    let mut data = Data::new(&model);
    let mut y = DMatrix::zeros(n, 10 * n);
    let mut worst: f64 = 0.0;
    let states = doc["states"].as_array().unwrap();
    assert!(states.len() >= 20);
    for (s, st) in states.iter().enumerate() {
        let ours = |key: &str| {
            let v = vec_of(&st[key]);
            let mut out = vec![0.0; n];
            for k in 0..n {
                out[perm[k]] = v[k];
            }
            out
        };
        let (q, qd, qdd) = (ours("q"), ours("qd"), ours("qdd"));
        regressor_standard(&model, &mut data, &q, &qd, &qdd, &mut y);
        let theirs: Vec<Vec<f64>> = st["regressor"]
            .as_array()
            .unwrap()
            .iter()
            .map(vec_of)
            .collect();
        let mut err: f64 = 0.0;
        let mut scale: f64 = 0.0;
        for a in 0..n {
            for b in 0..n {
                for p in 0..10 {
                    let t = theirs[a][10 * b + p];
                    err = err.max((y[(perm[a], 10 * perm[b] + p)] - t).abs());
                    scale = scale.max(t.abs());
                }
            }
        }
        let e = err / scale;
        assert!(
            e <= 1e-9,
            "{name} state {s}: regressor relative error {e:e}"
        );
        worst = worst.max(e);
    }
    println!("{name:>18}: standard regressor vs Pinocchio, max relative error {worst:.1e}");
    worst
}

#[test]
fn standard_regressor_equals_pinocchio() {
    for name in [
        "panda_arm",
        "ur5_robot",
        "branched_mixed",
        "serial_prismatic",
        "chain12",
    ] {
        check_pinocchio(name);
    }
}

#[test]
fn urdf_dynamics_implements_linear_in_parameters() {
    let mut d = UrdfDynamics::from_urdf_file(root().join("fixtures/panda_arm.urdf")).unwrap();
    let (n, p) = (d.dof(), d.num_params());
    assert_eq!((n, p), (7, 70));
    assert_eq!(d.param_names()[69], "panda_link7.Izz");
    assert_eq!(d.body_names()[0], "panda_link1");
    let theta = d.params().to_vec();
    assert_eq!(theta, d.model().params());
    // The same slice is lent out every time.
    assert!(std::ptr::eq(d.params(), d.params()));
    let mut rng = Lcg64::new(3);
    let (q, qd, a, z) = (
        rng.vector(n, -2.0, 2.0),
        rng.vector(n, -1.0, 1.0),
        rng.vector(n, -1.0, 1.0),
        rng.vector(n, -1.0, 1.0),
    );
    let t11 = std::f64::consts::SQRT_2;
    let mut y = DMatrix::zeros(n, p);
    let x = RneaMdotInput {
        q: &q,
        qd: &qd,
        a: &a,
        z: &z,
    };
    d.regressor_paper(&x, t11, &mut y);
    let (mut m, mut c, mut md) = (
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, n),
    );
    let mut g = vec![0.0; n];
    d.mass_matrix(&q, &mut m);
    d.coriolis_matrix(&q, &qd, &mut c);
    d.mass_matrix_derivative(&q, &qd, &mut md);
    d.gravity(&q, &mut g);
    let dv = |x: &[f64]| DVector::from_column_slice(x);
    let want = &m * dv(&a) - &md * dv(&z) * 0.5 + (&c * dv(&qd) + dv(&g)) * t11;
    assert!(rel_err(&mul(&y, &theta), &want) < TOL);
    let mut tau = vec![0.0; n];
    d.inverse_dynamics(&q, &qd, &a, &mut tau);
    d.regressor_standard(&q, &qd, &a, &mut y);
    assert!(rel_err(&mul(&y, &theta), &dv(&tau)) < TOL);
    d.regressor_slotine_li(&q, &qd, &qd, &a, &mut y);
    assert!(rel_err(&mul(&y, &theta), &dv(&tau)) < TOL);

    // psi theta_u + psi0 = Y theta for the unknown payload link.
    let unknown: Vec<usize> = (60..70).collect();
    let part = ParamPartition::new(&theta, &unknown).unwrap();
    let (mut psi, mut psi0) = (DMatrix::zeros(n, 10), vec![0.0; n]);
    d.regressor_paper(&x, t11, &mut y);
    part.split(&y, &mut psi, &mut psi0);
    let recon = &psi * dv(&theta[60..70]) + dv(&psi0);
    assert!(rel_err(&recon, &mul(&y, &theta)) < 1e-13);
    assert_eq!(part.assemble(&theta[60..70]), theta);
}

#[test]
fn partition_of_the_paper_arm_gives_eqs_57_58() {
    // theta = m2 unknown: psi = column 2, psi0 = m1 * column 1 (eqs 57-58), with the
    // paper's model C = 1/2 Mdot.
    let mut arm = TwoLinkArm::paper(CoriolisVariant::PaperHalfMdot);
    let part = ParamPartition::new(arm.params(), &[1]).unwrap();
    assert_eq!(part.known(), [0]);
    let (l1, l2, g, m1, t11) = (1.0, 1.0, 9.81, 1.0, std::f64::consts::SQRT_2);
    let mut rng = Lcg64::new(11);
    for _ in 0..20 {
        let (q, qd, a, z) = (
            rng.vector(2, -3.0, 3.0),
            rng.vector(2, -2.0, 2.0),
            rng.vector(2, -2.0, 2.0),
            rng.vector(2, -2.0, 2.0),
        );
        let mut y = DMatrix::zeros(2, 2);
        let x = RneaMdotInput {
            q: &q,
            qd: &qd,
            a: &a,
            z: &z,
        };
        arm.regressor_paper(&x, t11, &mut y);
        let (mut psi, mut psi0) = (DMatrix::zeros(2, 1), vec![0.0; 2]);
        part.split(&y, &mut psi, &mut psi0);
        let (s1, c1, s2, c2) = (q[0].sin(), q[0].cos(), q[1].sin(), q[1].cos());
        let v2 = [t11 * qd[0] - z[0], t11 * qd[1] - z[1]];
        let d = 0.5 * l1 * l2 * (c1 * s2 - s1 * c2) * (qd[0] - qd[1]);
        let psi1 =
            l1 * l1 * a[0] + l1 * l2 * (s1 * s2 + c1 * c2) * a[1] + d * v2[1] - t11 * g * l1 * s1;
        let psi2 =
            l1 * l2 * (s1 * s2 + c1 * c2) * a[0] + l2 * l2 * a[1] + d * v2[0] - t11 * g * l2 * s2;
        assert!((psi[(0, 0)] - psi1).abs() < 1e-12 && (psi[(1, 0)] - psi2).abs() < 1e-12);
        assert!((psi0[0] - (m1 * l1 * l1 * a[0] - m1 * t11 * l1 * g * s1)).abs() < 1e-12);
        assert!(psi0[1].abs() < 1e-15);
    }
}

#[test]
fn partition_rejects_bad_indices() {
    use optctl_dyn::regressor::PartitionError;
    let theta = [1.0, 2.0, f64::NAN];
    assert_eq!(
        ParamPartition::new(&theta, &[3]),
        Err(PartitionError::OutOfRange {
            index: 3,
            num_params: 3
        })
    );
    assert_eq!(
        ParamPartition::new(&theta, &[0, 0]),
        Err(PartitionError::Duplicate(0))
    );
    assert!(matches!(
        ParamPartition::new(&theta, &[0]),
        Err(PartitionError::NonFinite { index: 2, .. })
    ));
    assert!(ParamPartition::new(&theta, &[2]).is_ok());
}
