//! No silent NaN: every numeric path of a model the URDF loader accepts gives finite
//! outputs that satisfy the identities they stand for, on random trees with wide ranges of
//! masses (1e-3 to 1e3 kg), lengths (1e-3 to 3 m), flat and slender inertias, massless
//! intermediate links, and large states (|q| <= 50, |qd| <= 20, |qdd| <= 50):
//!
//! - RNEA, CRBA, Coriolis matrix, gravity, bias, `Mdot`, energies, forward dynamics and the
//!   standard, Slotine-Li and eq (47) regressors (through [`UrdfDynamics`]) are finite;
//! - `M` is symmetric positive definite, `Mdot - 2C` skew, `Mdot = C + C'`;
//! - `tau = M qdd + C qd + G`, forward dynamics has a small backward error;
//! - each regressor times `theta` equals the terms it stands for.
//!
//! And what the loader must reject instead of returning a model with singular or
//! non-finite terms: coaxial joints with massless links between, overflowing numbers.

use nalgebra::{DMatrix, DVector};
use optctl_core::rng::{Rng64, SplitMix64};
use optctl_dyn::RneaMdotInput;
use optctl_dyn::algorithms::{
    bias, coriolis_matrix, crba, forward_dynamics, gravity, kinetic_energy, mass_matrix_derivative,
    potential_energy, rnea,
};
use optctl_dyn::{
    Data, Dynamics, LinearInParameters, Model, ModelError, ModelWarning, UrdfDynamics, UrdfOptions,
};
use proptest::prelude::*;
use std::fmt::Write;

/// A physical inertial: mass log-uniform in [1e-3, 1e3], principal moments with a random
/// aspect ratio (rods and plates included, triangle inequality kept), a rotated frame.
fn inertial(rng: &mut SplitMix64) -> String {
    let m = rng.log_uniform(1e-3, 1e3);
    let size = rng.log_uniform(1e-3, 0.5);
    let (a, b) = (rng.log_uniform(1e-3, 1.0), rng.log_uniform(1e-3, 1.0));
    // |a - b| < c < a + b, with a margin.
    let c = (a - b).abs() + (a + b - (a - b).abs()) * rng.uniform(0.05, 0.95);
    let s = m * size * size;
    format!(
        r#"<inertial><origin xyz="{} {} {}" rpy="{} {} {}"/><mass value="{m:e}"/>
        <inertia ixx="{:e}" ixy="0" ixz="0" iyy="{:e}" iyz="0" izz="{:e}"/></inertial>"#,
        rng.uniform(-0.5, 0.5),
        rng.uniform(-0.5, 0.5),
        rng.uniform(-0.5, 0.5),
        rng.uniform(-3.0, 3.0),
        rng.uniform(-1.5, 1.5),
        rng.uniform(-3.0, 3.0),
        a * s,
        b * s,
        c * s
    )
}

fn origin(rng: &mut SplitMix64) -> String {
    let l = rng.log_uniform(1e-3, 3.0);
    format!(
        r#"<origin xyz="{} {} {}" rpy="{} {} {}"/>"#,
        l * rng.uniform(-1.0, 1.0),
        l * rng.uniform(-1.0, 1.0),
        l * rng.uniform(-1.0, 1.0),
        rng.uniform(-3.0, 3.0),
        rng.uniform(-1.5, 1.5),
        rng.uniform(-3.0, 3.0)
    )
}

fn axis(rng: &mut SplitMix64) -> String {
    match rng.below(5) {
        0 => "1 0 0".into(),
        1 => "0 -1 0".into(),
        2 => "0 0 1".into(),
        // Unnormalized and of odd magnitude.
        3 => format!(
            "{:e} {:e} {:e}",
            1e3 * rng.uniform(-1.0, 1.0),
            1e3 * rng.uniform(-1.0, 1.0),
            1e3 * rng.uniform(0.2, 1.0)
        ),
        _ => format!(
            "{} {} {}",
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(0.2, 1.0)
        ),
    }
}

/// A random tree with `n` moving joints; some links massless (always with a massive child
/// through a joint whose axis differs), some attached by fixed joints.
fn random_urdf(seed: u64, n: usize) -> String {
    let mut rng = SplitMix64::new(seed);
    let mut s = String::from(r#"<?xml version="1.0"?><robot name="wide"><link name="l0"/>"#);
    let mut links = 1usize;
    let mut moving = 0usize;
    let mut fixed = 0usize;
    while moving < n {
        let parent = if rng.uniform(0.0, 1.0) < 0.6 {
            links - 1
        } else {
            rng.below(links)
        };
        let child = links;
        links += 1;
        if fixed < 3 && rng.uniform(0.0, 1.0) < 0.15 {
            fixed += 1;
            let _ = write!(
                s,
                r#"<link name="l{child}">{}</link><joint name="f{fixed}" type="fixed"><parent link="l{parent}"/><child link="l{child}"/>{}</joint>"#,
                inertial(&mut rng),
                origin(&mut rng)
            );
            continue;
        }
        let massless = moving + 2 <= n && rng.uniform(0.0, 1.0) < 0.15;
        let body = if massless {
            String::new()
        } else {
            inertial(&mut rng)
        };
        moving += 1;
        let kind = ["revolute", "continuous", "prismatic"][rng.below(3)];
        let _ = write!(
            s,
            r#"<link name="l{child}">{body}</link><joint name="j{moving}" type="{kind}"><parent link="l{parent}"/><child link="l{child}"/>{}<axis xyz="{}"/><limit effort="10" lower="-3" upper="3" velocity="2"/></joint>"#,
            origin(&mut rng),
            axis(&mut rng)
        );
        if massless {
            // A universal-joint cross: the next joint is orthogonal to this one's z axis.
            let grandchild = links;
            links += 1;
            moving += 1;
            let _ = write!(
                s,
                r#"<link name="l{grandchild}">{}</link><joint name="j{moving}" type="revolute"><parent link="l{child}"/><child link="l{grandchild}"/><origin xyz="0 0 0.1"/><axis xyz="1 0 0"/><limit effort="1" lower="-3" upper="3" velocity="1"/></joint>"#,
                inertial(&mut rng)
            );
        }
    }
    s.push_str("</robot>");
    s
}

fn load(seed: u64, n: usize) -> Model {
    let xml = random_urdf(seed, n);
    Model::from_urdf_str(&xml).unwrap_or_else(|e| panic!("{e}\n{xml}"))
}

fn max_abs(xs: &[f64]) -> f64 {
    xs.iter().fold(0.0, |a, x| a.max(x.abs()))
}

fn all_finite(name: &str, xs: &[f64]) -> Result<(), TestCaseError> {
    if let Some(i) = xs.iter().position(|x| !x.is_finite()) {
        return Err(TestCaseError::fail(format!("{name}[{i}] = {}", xs[i])));
    }
    Ok(())
}

/// |a - b| / scale.
fn rel(a: &[f64], b: &[f64], scale: f64) -> f64 {
    let d = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    d / scale.max(1e-300)
}

/// Row-wise sum of |Y_ij theta_j|: the magnitude the rounding of `Y theta` scales with.
fn product_scale(y: &DMatrix<f64>, theta: &[f64]) -> f64 {
    (0..y.nrows())
        .map(|i| {
            (0..y.ncols())
                .map(|j| (y[(i, j)] * theta[j]).abs())
                .sum::<f64>()
        })
        .fold(0.0, f64::max)
}

const CASES: u32 = 128;
const TOL: f64 = 1e-9;

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES, ..ProptestConfig::default() })]

    #[test]
    fn rigid_body_terms_are_finite_and_consistent(seed in any::<u64>(), n in 1usize..=12) {
        let model = load(seed, n);
        let k = model.dof();
        let mut rng = SplitMix64::new(seed ^ 0x5EED);
        let (q, qd, qdd) = (rng.vector(k, -50.0, 50.0), rng.vector(k, -20.0, 20.0), rng.vector(k, -50.0, 50.0));
        let mut data = Data::new(&model);

        let tau = rnea(&model, &mut data, &q, &qd, &qdd).to_vec();
        all_finite("tau", &tau)?;
        let m = crba(&model, &mut data, &q).clone();
        all_finite("M", m.as_slice())?;
        let c = coriolis_matrix(&model, &mut data, &q, &qd).clone();
        all_finite("C", c.as_slice())?;
        let g = gravity(&model, &mut data, &q).to_vec();
        all_finite("G", &g)?;
        let b = bias(&model, &mut data, &q, &qd).to_vec();
        all_finite("bias", &b)?;
        let mdot = mass_matrix_derivative(&model, &mut data, &q, &qd).clone();
        all_finite("Mdot", mdot.as_slice())?;
        let t = kinetic_energy(&model, &mut data, &q, &qd);
        let u = potential_energy(&model, &mut data, &q);
        all_finite("energies", &[t, u])?;
        prop_assert!(t >= 0.0, "negative kinetic energy {t}");

        // M symmetric positive definite.
        let ms = max_abs(m.as_slice());
        prop_assert!(max_abs((&m - m.transpose()).as_slice()) <= 1e-13 * ms);
        prop_assert!(m.clone().cholesky().is_some(), "M not positive definite:\n{m}");

        // Mdot - 2C skew, Mdot = C + C'.
        let ds = max_abs(mdot.as_slice()).max(max_abs(c.as_slice())).max(ms * max_abs(&qd));
        let skew = &mdot - &c * 2.0;
        prop_assert!(max_abs((&skew + skew.transpose()).as_slice()) <= TOL * ds);
        prop_assert!(max_abs((&mdot - &c - c.transpose()).as_slice()) <= TOL * ds);

        // tau = M qdd + C qd + G, bias = C qd + G.
        let (qdv, qddv) = (DVector::from_column_slice(&qd), DVector::from_column_slice(&qdd));
        let mq = &m * &qddv;
        let cq = &c * &qdv;
        let sum: Vec<f64> = (0..k).map(|i| mq[i] + cq[i] + g[i]).collect();
        let scale = max_abs(&tau).max(max_abs(mq.as_slice())).max(max_abs(cq.as_slice())).max(max_abs(&g));
        prop_assert!(rel(&tau, &sum, scale) <= TOL, "tau vs M qdd + C qd + G: {}", rel(&tau, &sum, scale));
        let cg: Vec<f64> = (0..k).map(|i| cq[i] + g[i]).collect();
        prop_assert!(rel(&b, &cg, scale) <= TOL);

        // Forward dynamics: finite, small backward error M qdd + bias - tau.
        let back = forward_dynamics(&model, &mut data, &q, &qd, &tau)
            .map_err(|e| TestCaseError::fail(e.to_string()))?
            .to_vec();
        all_finite("forward qdd", &back)?;
        let mb = &m * DVector::from_column_slice(&back);
        let resid: Vec<f64> = (0..k).map(|i| mb[i] + b[i]).collect();
        let bscale = ms * max_abs(&back) + max_abs(&tau) + max_abs(&b);
        prop_assert!(rel(&resid, &tau, bscale) <= TOL, "backward error {}", rel(&resid, &tau, bscale));
    }

    #[test]
    fn regressors_are_finite_and_reproduce_the_dynamics(
        seed in any::<u64>(),
        n in 1usize..=8,
        t11 in 0.05f64..20.0,
    ) {
        let mut dynamics = UrdfDynamics::new(load(seed, n));
        let k = dynamics.dof();
        let p = dynamics.num_params();
        prop_assert_eq!(p, 10 * k);
        let theta = dynamics.params().to_vec();
        all_finite("theta", &theta)?;
        let mut rng = SplitMix64::new(seed ^ 0xC0FFEE);
        let (q, qd, a, v) = (rng.vector(k, -50.0, 50.0), rng.vector(k, -20.0, 20.0), rng.vector(k, -50.0, 50.0), rng.vector(k, -20.0, 20.0));
        let mut y = DMatrix::zeros(k, p);
        let mut m = DMatrix::zeros(k, k);
        let mut c = DMatrix::zeros(k, k);
        let mut mdot = DMatrix::zeros(k, k);
        let mut g = vec![0.0; k];
        let mut tau = vec![0.0; k];
        dynamics.mass_matrix(&q, &mut m);
        dynamics.coriolis_matrix(&q, &qd, &mut c);
        dynamics.mass_matrix_derivative(&q, &qd, &mut mdot);
        dynamics.gravity(&q, &mut g);
        let th = DVector::from_column_slice(&theta);
        let (qdv, av, vv) = (
            DVector::from_column_slice(&qd),
            DVector::from_column_slice(&a),
            DVector::from_column_slice(&v),
        );

        // Standard: Y theta = M a + C qd + G (= inverse dynamics at qdd = a).
        dynamics.regressor_standard(&q, &qd, &a, &mut y);
        all_finite("Y standard", y.as_slice())?;
        dynamics.inverse_dynamics(&q, &qd, &a, &mut tau);
        let yt = &y * &th;
        let s = product_scale(&y, &theta).max(max_abs(&tau));
        prop_assert!(rel(yt.as_slice(), &tau, s) <= TOL, "standard: {}", rel(yt.as_slice(), &tau, s));

        // Slotine-Li: Y theta = M a + C(q, qd) v + G.
        dynamics.regressor_slotine_li(&q, &qd, &v, &a, &mut y);
        all_finite("Y Slotine-Li", y.as_slice())?;
        let want = &m * &av + &c * &vv + DVector::from_column_slice(&g);
        let yt = &y * &th;
        let s = product_scale(&y, &theta).max(max_abs(want.as_slice()));
        prop_assert!(rel(yt.as_slice(), want.as_slice(), s) <= TOL, "Slotine-Li: {}", rel(yt.as_slice(), want.as_slice(), s));

        // Eq (47): Y theta = M a - 1/2 Mdot z + t11 (C qd + G).
        let z = v.clone();
        dynamics.regressor_paper(&RneaMdotInput { q: &q, qd: &qd, a: &a, z: &z }, t11, &mut y);
        all_finite("Y paper", y.as_slice())?;
        let want = &m * &av - &mdot * &vv * 0.5 + (&c * &qdv + DVector::from_column_slice(&g)) * t11;
        let yt = &y * &th;
        let s = product_scale(&y, &theta).max(max_abs(want.as_slice()));
        prop_assert!(rel(yt.as_slice(), want.as_slice(), s) <= TOL, "paper: {}", rel(yt.as_slice(), want.as_slice(), s));

        // Forward dynamics through the trait.
        let mut qdd = vec![0.0; k];
        prop_assert!(dynamics.forward_dynamics(&q, &qd, &tau, &mut qdd).is_ok());
        all_finite("qdd", &qdd)?;
    }
}

fn robot(body: &str) -> String {
    format!(r#"<?xml version="1.0"?><robot name="r"><link name="base"/>{body}</robot>"#)
}

const MASSIVE: &str = r#"<inertial><origin xyz="0.1 0 0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

fn joint(name: &str, kind: &str, parent: &str, child: &str, axis: &str, origin: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><origin xyz="{origin}"/><axis xyz="{axis}"/><limit effort="1" lower="-1" upper="1" velocity="1"/></joint>"#
    )
}

fn load_err(xml: &str) -> ModelError {
    match Model::from_urdf_str_named(xml, "t.urdf") {
        Ok(m) => panic!("loaded a model with {} joints from\n{xml}", m.dof()),
        Err(e) => e,
    }
}

/// A model whose M(q) is singular: loaded with one `SingularMassMatrix` warning (as
/// Pinocchio loads it); strict loading returns the error.
fn singular_err(xml: &str) -> ModelError {
    let m = Model::from_urdf_str_named(xml, "t.urdf").expect("loads with a warning");
    assert!(
        matches!(m.warnings(), [ModelWarning::SingularMassMatrix { .. }]),
        "{:?}",
        m.warnings()
    );
    match Model::from_urdf_str_with(xml, "t.urdf", &UrdfOptions::default().strict(true)) {
        Ok(m) => panic!("strict: loaded a model with {} joints from\n{xml}", m.dof()),
        Err(e) => e,
    }
}

#[test]
fn coaxial_joints_with_massless_links_between_are_singular() {
    for (kind, origin) in [
        ("revolute", "0 0 0"),
        ("revolute", "0 0 0.5"),
        ("prismatic", "0.3 0 0"),
    ] {
        let xml = robot(&format!(
            r#"<link name="mid"/><link name="tip">{MASSIVE}</link>{}{}"#,
            joint("j1", kind, "base", "mid", "0 0 1", "0 0 0"),
            joint("j2", kind, "mid", "tip", "0 0 2", origin),
        ));
        let e = singular_err(&xml);
        assert!(
            matches!(e, ModelError::DependentJoint { .. }),
            "{kind}: {e:?}"
        );
        let msg = e.to_string();
        for part in [
            "t.urdf",
            "joint 'j2'",
            "massless links in between: mid",
            "singular",
        ] {
            assert!(msg.contains(part), "'{part}' missing from: {msg}");
        }
    }
    // Through a massless link merged by a fixed joint, and with a zero-mass <inertial>.
    let xml = robot(&format!(
        r#"<link name="mid"/><link name="mid2"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link><link name="tip">{MASSIVE}</link>{}<joint name="weld" type="fixed"><parent link="mid"/><child link="mid2"/></joint>{}"#,
        joint("j1", "revolute", "base", "mid", "1 0 0", "0 0 0"),
        joint("j2", "revolute", "mid2", "tip", "-1 0 0", "0 0 0"),
    ));
    let e = singular_err(&xml);
    assert!(matches!(e, ModelError::DependentJoint { .. }), "{e:?}");
}

#[test]
fn massless_links_between_independent_joints_are_fine() {
    // A universal joint (massless cross) and a massless link between a revolute and a
    // prismatic joint: M is positive definite.
    let xml = robot(&format!(
        r#"<link name="cross"/><link name="arm">{MASSIVE}</link><link name="slide"/><link name="tip">{MASSIVE}</link>{}{}{}{}"#,
        joint("u1", "revolute", "base", "cross", "0 0 1", "0 0 0"),
        joint("u2", "revolute", "cross", "arm", "1 0 0", "0 0 0"),
        joint("r", "revolute", "arm", "slide", "0 1 0", "0 0 0.4"),
        joint("p", "prismatic", "slide", "tip", "0 0 1", "0 0 0"),
    ));
    let model = Model::from_urdf_str(&xml).unwrap();
    let mut data = Data::new(&model);
    for q in [[0.0; 4], [0.3, -1.2, 2.0, 0.5]] {
        let m = crba(&model, &mut data, &q).clone();
        assert!(m.cholesky().is_some(), "M not positive definite at {q:?}");
    }
}

#[test]
fn overflowing_numbers_are_rejected() {
    // A joint origin whose terms overflow.
    let xml = robot(&format!(
        r#"<link name="tip">{MASSIVE}</link>{}"#,
        joint("j", "revolute", "base", "tip", "0 1 0", "1e300 0 0")
    ));
    let e = load_err(&xml);
    assert!(matches!(e, ModelError::Overflow { .. }), "{e:?}");
    assert!(e.to_string().contains("joint 'j'"), "{e}");
    // Mass times squared offset overflows.
    let xml = robot(&format!(
        r#"<link name="tip"><inertial><origin xyz="1e200 0 0"/><mass value="1e300"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>{}"#,
        joint("j", "revolute", "base", "tip", "0 0 1", "0 0 0")
    ));
    let e = load_err(&xml);
    assert!(matches!(e, ModelError::Overflow { .. }), "{e:?}");
    assert!(e.to_string().contains("link 'tip' <inertial>"), "{e}");
}

#[test]
fn huge_and_tiny_axes_are_normalized() {
    for (axis, want) in [
        ("1e200 1e200 0", [0.5f64.sqrt(), 0.5f64.sqrt(), 0.0]),
        ("1e-320 0 0", [1.0, 0.0, 0.0]),
        ("0 0 -1e-200", [0.0, 0.0, -1.0]),
    ] {
        let xml = robot(&format!(
            r#"<link name="tip">{MASSIVE}</link>{}"#,
            joint("j", "revolute", "base", "tip", axis, "0 0 0")
        ));
        let model = Model::from_urdf_str(&xml).unwrap_or_else(|e| panic!("{axis}: {e}"));
        let a = model.joint(0).axis.vector();
        for i in 0..3 {
            assert!((a[i] - want[i]).abs() < 1e-15, "{axis}: {a:?}");
        }
    }
}

#[test]
fn every_fixture_has_finite_terms_at_large_states() {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures");
    for name in [
        "panda_arm.urdf",
        "ur5_robot.urdf",
        "paper_two_link.urdf",
        "urdf-extra/branched_mixed.urdf",
        "urdf-extra/chain12.urdf",
        "urdf-extra/serial_prismatic.urdf",
    ] {
        let model = Model::from_urdf_file(root.join(name)).unwrap();
        let k = model.dof();
        let mut data = Data::new(&model);
        for (amp_q, amp_v) in [(0.0, 0.0), (3.0, 2.0), (1e3, 1e2)] {
            let mut rng = SplitMix64::new(k as u64 + amp_q as u64);
            let (q, qd, qdd) = (
                rng.vector(k, -amp_q, amp_q),
                rng.vector(k, -amp_v, amp_v),
                rng.vector(k, -amp_v, amp_v),
            );
            let tau = rnea(&model, &mut data, &q, &qd, &qdd).to_vec();
            assert!(tau.iter().all(|x| x.is_finite()), "{name}: tau {tau:?}");
            let m = crba(&model, &mut data, &q).clone();
            assert!(m.iter().all(|x| x.is_finite()), "{name}");
            let c = coriolis_matrix(&model, &mut data, &q, &qd).clone();
            assert!(c.iter().all(|x| x.is_finite()), "{name}");
            let qdd2 = forward_dynamics(&model, &mut data, &q, &qd, &tau).unwrap();
            assert!(qdd2.iter().all(|x| x.is_finite()), "{name}");
        }
    }
}
