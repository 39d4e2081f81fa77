//! Mechanics identities on random kinematic trees (up to 12 joints deep; random revolute,
//! continuous and prismatic joints with aligned, negative and unaligned axes; random
//! origins, inertias and rotated inertial frames; random fixed joints with mass), built
//! through the URDF loader:
//!
//! - `M` symmetric positive definite; `Mdot - 2C` skew; `Mdot = C + C'`;
//! - `Mdot` equals the dual-number directional derivative of the CRBA and the central
//!   finite difference of `M` along `qd`;
//! - `C` is built from the Christoffel symbols of `M`;
//! - `tau = M qdd + C qd + G`, `bias = C qd + G`, `G = dU/dq`, kinetic energy `1/2 qd' M qd`;
//! - `forward(inverse)` round trip;
//! - energy balance `d/dt (1/2 qd' M qd + U) = qd' tau`, analytically and by finite
//!   differences along a trajectory step;
//! - `with_params(params())` reproduces the model.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use optctl_core::rng::{Rng64, SplitMix64};
use optctl_dyn::algorithms::{
    bias, coriolis_matrix, crba, forward_dynamics, gravity, kinetic_energy, mass_matrix_derivative,
    potential_energy, rnea,
};
use optctl_dyn::{Data, Dual, Model};
use proptest::prelude::*;
use std::fmt::Write;

fn inertial(rng: &mut SplitMix64) -> String {
    let m = rng.uniform(0.2, 3.0);
    let (a, b) = (rng.uniform(0.5, 1.5), rng.uniform(0.5, 1.5));
    let c = rng.uniform((a - b).abs() + 0.05, a + b - 0.05);
    let s = rng.uniform(0.002, 0.02);
    format!(
        r#"<inertial><origin xyz="{} {} {}" rpy="{} {} {}"/><mass value="{m}"/>
        <inertia ixx="{}" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}"/></inertial>"#,
        rng.uniform(-0.1, 0.1),
        rng.uniform(-0.1, 0.1),
        rng.uniform(-0.1, 0.1),
        rng.uniform(-3.0, 3.0),
        rng.uniform(-1.5, 1.5),
        rng.uniform(-3.0, 3.0),
        a * s,
        b * s,
        c * s
    )
}

fn origin(rng: &mut SplitMix64) -> String {
    format!(
        r#"<origin xyz="{} {} {}" rpy="{} {} {}"/>"#,
        rng.uniform(-0.3, 0.3),
        rng.uniform(-0.3, 0.3),
        rng.uniform(-0.3, 0.3),
        rng.uniform(-3.0, 3.0),
        rng.uniform(-1.5, 1.5),
        rng.uniform(-3.0, 3.0)
    )
}

/// A random tree with `n` moving joints (chains of depth up to `n`) and a few fixed joints.
fn random_urdf(seed: u64, n: usize) -> String {
    let mut rng = SplitMix64::new(seed);
    let mut s = String::from(r#"<?xml version="1.0"?><robot name="random"><link name="l0"/>"#);
    let mut links = 1usize;
    let mut moving = 0usize;
    let mut fixed = 0usize;
    while moving < n {
        // Mostly extend the newest link (deep chains), sometimes branch.
        let parent = if rng.uniform(0.0, 1.0) < 0.7 {
            links - 1
        } else {
            rng.below(links)
        };
        let child = links;
        links += 1;
        let make_fixed = fixed < 3 && rng.uniform(0.0, 1.0) < 0.2;
        let massless = !make_fixed && rng.uniform(0.0, 1.0) < 0.1;
        let _ = write!(
            s,
            r#"<link name="l{child}">{}</link>"#,
            if massless {
                String::new()
            } else {
                inertial(&mut rng)
            }
        );
        if make_fixed {
            fixed += 1;
            let _ = write!(
                s,
                r#"<joint name="f{fixed}" type="fixed"><parent link="l{parent}"/><child link="l{child}"/>{}</joint>"#,
                origin(&mut rng)
            );
            continue;
        }
        moving += 1;
        let kind = ["revolute", "continuous", "prismatic"][rng.below(3)];
        let axis = match rng.below(6) {
            0 => "1 0 0".to_string(),
            1 => "0 1 0".to_string(),
            2 => "0 0 1".to_string(),
            3 => "0 0 -1".to_string(),
            _ => format!(
                "{} {} {}",
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(0.2, 1.0)
            ),
        };
        let _ = write!(
            s,
            r#"<joint name="j{moving}" type="{kind}"><parent link="l{parent}"/><child link="l{child}"/>{}
            <axis xyz="{axis}"/><limit effort="10" lower="-3" upper="3" velocity="2"/></joint>"#,
            origin(&mut rng)
        );
        // A massless moving body must not be a leaf: give it a massive child right away.
        if massless {
            let grandchild = links;
            links += 1;
            moving += 1;
            let _ = write!(
                s,
                r#"<link name="l{grandchild}">{}</link><joint name="j{moving}" type="revolute"><parent link="l{child}"/><child link="l{grandchild}"/>{}<axis xyz="0 1 0"/><limit effort="1" lower="-3" upper="3" velocity="1"/></joint>"#,
                inertial(&mut rng),
                origin(&mut rng)
            );
        }
    }
    s.push_str("</robot>");
    s
}

struct Case {
    model: Model,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

fn case(seed: u64, n: usize) -> Case {
    let xml = random_urdf(seed, n);
    let model = Model::from_urdf_str(&xml).unwrap_or_else(|e| panic!("{e}\n{xml}"));
    let mut rng = SplitMix64::new(seed ^ 0xDEAD_BEEF);
    let k = model.dof();
    let q = (0..k).map(|_| rng.uniform(-2.0, 2.0)).collect();
    let qd = (0..k).map(|_| rng.uniform(-2.0, 2.0)).collect();
    let qdd = (0..k).map(|_| rng.uniform(-2.0, 2.0)).collect();
    Case { model, q, qd, qdd }
}

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0, |a, x| a.max(x.abs()))
}

fn rel(err: f64, scale: f64) -> f64 {
    err / scale.max(1e-12)
}

fn dual_model(model: &Model) -> Model<Dual> {
    model.cast()
}

/// dM/dq along `dir` from the CRBA over dual numbers.
fn dual_dm(model: &Model<Dual>, q: &[f64], dir: &[f64]) -> DMatrix<f64> {
    let mut data = Data::new(model);
    let qx: Vec<Dual> = q.iter().zip(dir).map(|(a, b)| Dual::new(*a, *b)).collect();
    crba(model, &mut data, &qx).map(|x| x.du)
}

const CASES: u32 = 96;

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES, ..ProptestConfig::default() })]

    #[test]
    fn inertia_matrix_and_coriolis_identities(seed in any::<u64>(), n in 1usize..=12) {
        let Case { model, q, qd, .. } = case(seed, n);
        let k = model.dof();
        let mut data = Data::new(&model);
        let m = crba(&model, &mut data, &q).clone();
        let scale = max_abs(&m);
        prop_assert!(rel(max_abs(&(&m - m.transpose())), scale) < 1e-14);
        let eig = SymmetricEigen::new(m.clone()).eigenvalues;
        prop_assert!(eig.min() > 0.0, "M not positive definite: {eig}");

        let c = coriolis_matrix(&model, &mut data, &q, &qd).clone();
        let mdot = mass_matrix_derivative(&model, &mut data, &q, &qd).clone();
        // mass_matrix_derivative also leaves M in data.m.
        prop_assert!(rel(max_abs(&(&data.m - &m)), scale) < 1e-13);
        // Scale of velocity-dependent terms: |M| |qd| (Mdot and C vanish for one joint).
        let qd_max = qd.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let ds = max_abs(&mdot).max(max_abs(&c)).max(scale * qd_max);
        let skew = &mdot - &c * 2.0;
        prop_assert!(rel(max_abs(&(&skew + skew.transpose())), ds) < 1e-11);
        prop_assert!(rel(max_abs(&(&mdot - &c - c.transpose())), ds) < 1e-11);

        // Mdot against the dual-number CRBA and central differences of M along qd.
        let dmodel = dual_model(&model);
        let exact = dual_dm(&dmodel, &q, &qd);
        prop_assert!(rel(max_abs(&(&mdot - &exact)), ds) < 1e-11);
        let h = 1e-6;
        let qp: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + h * b).collect();
        let qm: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a - h * b).collect();
        let mp = crba(&model, &mut data, &qp).clone();
        let mm = crba(&model, &mut data, &qm).clone();
        let fd = (mp - mm) / (2.0 * h);
        prop_assert!(rel(max_abs(&(&mdot - &fd)), ds) < 1e-6, "FD error {}", max_abs(&(&mdot - &fd)));

        // C from the Christoffel symbols of the first kind:
        // C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k.
        let dm: Vec<DMatrix<f64>> = (0..k)
            .map(|l| {
                let mut e = vec![0.0; k];
                e[l] = 1.0;
                dual_dm(&dmodel, &q, &e)
            })
            .collect();
        let mut christoffel = DMatrix::zeros(k, k);
        for i in 0..k {
            for j in 0..k {
                for (l, dml) in dm.iter().enumerate() {
                    christoffel[(i, j)] +=
                        0.5 * (dml[(i, j)] + dm[j][(i, l)] - dm[i][(j, l)]) * qd[l];
                }
            }
        }
        prop_assert!(rel(max_abs(&(&c - &christoffel)), ds) < 1e-11);
    }

    #[test]
    fn inverse_forward_and_energy(seed in any::<u64>(), n in 1usize..=12) {
        let Case { model, q, qd, qdd } = case(seed, n);
        let k = model.dof();
        let mut data = Data::new(&model);
        let tau = DVector::from_column_slice(rnea(&model, &mut data, &q, &qd, &qdd));
        let m = crba(&model, &mut data, &q).clone();
        let c = coriolis_matrix(&model, &mut data, &q, &qd).clone();
        let g = DVector::from_column_slice(gravity(&model, &mut data, &q));
        let b = DVector::from_column_slice(bias(&model, &mut data, &q, &qd));
        let (qdv, qddv) = (DVector::from_column_slice(&qd), DVector::from_column_slice(&qdd));
        let sum = &m * &qddv + &c * &qdv + &g;
        let ts = tau.amax().max(1e-9);
        prop_assert!((&tau - &sum).amax() / ts < 1e-11, "tau != M qdd + C qd + G");
        prop_assert!((&b - (&c * &qdv + &g)).amax() / ts < 1e-11);

        // forward(inverse): the error is bounded by the conditioning of M.
        let eig = SymmetricEigen::new(m.clone()).eigenvalues;
        let cond = eig.max() / eig.min();
        let back = forward_dynamics(&model, &mut data, &q, &qd, tau.as_slice()).unwrap().to_vec();
        let err = back.iter().zip(&qdd).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        prop_assert!(err < 1e-13 * cond * 2.0 + 1e-10, "round trip {err:e}, cond {cond:e}");

        // G = dU/dq with dual numbers.
        let dmodel = dual_model(&model);
        let mut ddata = Data::new(&dmodel);
        for l in 0..k {
            let qx: Vec<Dual> = (0..k).map(|i| Dual::new(q[i], if i == l { 1.0 } else { 0.0 })).collect();
            let du = potential_energy(&dmodel, &mut ddata, &qx).du;
            prop_assert!((du - g[l]).abs() <= 1e-11 * g.amax().max(1e-9), "G[{l}] {} vs dU {}", g[l], du);
        }
        // Kinetic energy.
        let t = kinetic_energy(&model, &mut data, &q, &qd);
        let t2 = 0.5 * qdv.dot(&(&m * &qdv));
        prop_assert!((t - t2).abs() <= 1e-12 * t2.abs().max(1e-9));

        // Energy balance, analytically: qd'(tau - G) = qd' M qdd + 1/2 qd' Mdot qd.
        let mdot = mass_matrix_derivative(&model, &mut data, &q, &qd).clone();
        let lhs = qdv.dot(&(&tau - &g));
        let rhs = qdv.dot(&(&m * &qddv)) + 0.5 * qdv.dot(&(&mdot * &qdv));
        let ps = qdv.dot(&tau).abs().max(lhs.abs()).max(1e-9);
        prop_assert!((lhs - rhs).abs() / ps < 1e-10);

        // ... and by central differences of E(t) along q(t) = q + t qd + t^2/2 qdd.
        let energy = |t: f64, data: &mut Data| {
            let qt: Vec<f64> = (0..k).map(|i| q[i] + t * qd[i] + 0.5 * t * t * qdd[i]).collect();
            let vt: Vec<f64> = (0..k).map(|i| qd[i] + t * qdd[i]).collect();
            kinetic_energy(&model, data, &qt, &vt) + potential_energy(&model, data, &qt)
        };
        let h = 1e-5;
        let de = (energy(h, &mut data) - energy(-h, &mut data)) / (2.0 * h);
        let power = qdv.dot(&tau);
        let es = power.abs().max(qdv.dot(&g).abs()).max(1e-6);
        prop_assert!((de - power).abs() / es < 1e-6, "dE/dt {de} vs qd' tau {power}");
    }

    #[test]
    fn params_round_trip(seed in any::<u64>(), n in 1usize..=12) {
        let Case { model, q, qd, qdd } = case(seed, n);
        let copy = model.with_params(&model.params()).unwrap();
        let mut a = Data::new(&model);
        let mut b = Data::new(&copy);
        prop_assert_eq!(
            rnea(&model, &mut a, &q, &qd, &qdd).to_vec(),
            rnea(&copy, &mut b, &q, &qd, &qdd).to_vec()
        );
        // Scaling every parameter scales tau (dynamics are linear in theta).
        let theta: Vec<f64> = model.params().iter().map(|x| 2.5 * x).collect();
        let scaled = model.with_params(&theta).unwrap();
        let t1 = rnea(&model, &mut a, &q, &qd, &qdd).to_vec();
        let t2 = rnea(&scaled, &mut b, &q, &qd, &qdd).to_vec();
        let s = t1.iter().fold(0.0f64, |x, y| x.max(y.abs())).max(1e-9);
        for (x, y) in t1.iter().zip(&t2) {
            prop_assert!((2.5 * x - y).abs() / s < 1e-12);
        }
    }
}

#[test]
fn gravity_is_configurable() {
    let c = case(7, 5);
    let mut data = Data::new(&c.model);
    let g0 = gravity(&c.model, &mut data, &c.q).to_vec();
    let doubled = c.model.with_gravity([0.0, 0.0, -19.62]);
    let g1 = gravity(&doubled, &mut data, &c.q).to_vec();
    for (a, b) in g0.iter().zip(&g1) {
        assert!((2.0 * a - b).abs() < 1e-12 * (1.0 + a.abs()));
    }
    let zero = c.model.with_gravity([0.0; 3]);
    assert!(gravity(&zero, &mut data, &c.q).iter().all(|x| *x == 0.0));
}
