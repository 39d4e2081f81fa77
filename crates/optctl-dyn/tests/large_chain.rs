//! Large inputs: a 100-joint serial chain and a 100-joint branched tree (URDF text generated
//! here) load and give finite `M`, RNEA, forward dynamics, Coriolis matrix and regressor
//! in bounded time, satisfying `tau = M qdd + C qd + G` and forward(inverse). The bound is
//! generous (debug builds on a shared machine); `--nocapture` prints the measured times.

use nalgebra::{DMatrix, DVector};
use optctl_dyn::algorithms::{coriolis_matrix, crba, forward_dynamics, gravity, rnea};
use optctl_dyn::{Data, Dynamics, LinearInParameters, Model, UrdfDynamics};
use std::fmt::Write;
use std::time::{Duration, Instant};

const N: usize = 100;
const BOUND: Duration = Duration::from_secs(20);

/// Link `k`'s inertial: a 0.5 to 1.5 kg slender rod along z.
fn inertial(k: usize) -> String {
    let m = 0.5 + (k % 11) as f64 / 10.0;
    format!(
        r#"<inertial><origin xyz="0 0 0.05"/><mass value="{m}"/><inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{s}"/></inertial>"#,
        i = m * 0.1 * 0.1 / 12.0,
        s = m * 0.01 * 0.01 / 2.0
    )
}

/// `n` revolute and prismatic joints; `parent(k)` gives the parent link of link `k`.
fn urdf(name: &str, n: usize, parent: impl Fn(usize) -> usize) -> String {
    let mut s = format!(r#"<?xml version="1.0"?><robot name="{name}"><link name="l0"/>"#);
    for k in 1..=n {
        let axis = ["0 0 1", "0 1 0", "1 0 0"][k % 3];
        let kind = if k % 7 == 0 { "prismatic" } else { "revolute" };
        let _ = write!(
            s,
            r#"<link name="l{k}">{}</link><joint name="j{k}" type="{kind}"><parent link="l{}"/><child link="l{k}"/><origin xyz="0 0.01 0.1" rpy="0 0 0.3"/><axis xyz="{axis}"/><limit effort="100" lower="-3" upper="3" velocity="2"/></joint>"#,
            inertial(k),
            parent(k)
        );
    }
    s.push_str("</robot>");
    s
}

fn max_abs(xs: &[f64]) -> f64 {
    xs.iter().fold(0.0, |a, x| a.max(x.abs()))
}

fn check(name: &str, xml: &str) {
    let t0 = Instant::now();
    let model = Model::from_urdf_str(xml).unwrap_or_else(|e| panic!("{name}: {e}"));
    let t_load = t0.elapsed();
    assert_eq!(model.dof(), N);
    let q: Vec<f64> = (0..N).map(|i| 0.5 * (0.37 * i as f64).sin()).collect();
    let qd: Vec<f64> = (0..N).map(|i| 0.3 * (0.71 * i as f64).cos()).collect();
    let qdd: Vec<f64> = (0..N).map(|i| 0.2 * (1.3 * i as f64).sin()).collect();
    let mut data = Data::new(&model);

    let t1 = Instant::now();
    let m = crba(&model, &mut data, &q).clone();
    let t_crba = t1.elapsed();
    let t1 = Instant::now();
    let tau = rnea(&model, &mut data, &q, &qd, &qdd).to_vec();
    let t_rnea = t1.elapsed();
    let t1 = Instant::now();
    let back = forward_dynamics(&model, &mut data, &q, &qd, &tau)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .to_vec();
    let t_fwd = t1.elapsed();
    let t1 = Instant::now();
    let c = coriolis_matrix(&model, &mut data, &q, &qd).clone();
    let t_cor = t1.elapsed();
    let g = gravity(&model, &mut data, &q).to_vec();
    for (what, xs) in [
        ("M", m.as_slice()),
        ("tau", &tau[..]),
        ("qdd", &back[..]),
        ("C", c.as_slice()),
        ("G", &g[..]),
    ] {
        assert!(
            xs.iter().all(|x| x.is_finite()),
            "{name}: {what} not finite"
        );
    }
    assert!(
        m.clone().cholesky().is_some(),
        "{name}: M not positive definite"
    );

    // tau = M qdd + C qd + G and forward(inverse).
    let sum = &m * DVector::from_column_slice(&qdd)
        + &c * DVector::from_column_slice(&qd)
        + DVector::from_column_slice(&g);
    let err = (sum - DVector::from_column_slice(&tau)).amax();
    assert!(
        err <= 1e-9 * max_abs(&tau).max(1.0),
        "{name}: |tau - (M qdd + C qd + G)| = {err:e}"
    );
    let round = back
        .iter()
        .zip(&qdd)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let eig = m.clone().symmetric_eigen().eigenvalues;
    let cond = eig.max() / eig.min();
    assert!(
        round <= 1e-14 * cond + 1e-9,
        "{name}: forward(inverse) error {round:e}, cond {cond:e}"
    );

    // The regressor (100 x 1000) reproduces the inverse dynamics.
    let mut dynamics = UrdfDynamics::new(model);
    let mut y = DMatrix::zeros(N, dynamics.num_params());
    let t1 = Instant::now();
    dynamics.regressor_standard(&q, &qd, &qdd, &mut y);
    let t_reg = t1.elapsed();
    assert!(y.iter().all(|x| x.is_finite()), "{name}: Y not finite");
    let yt = &y * DVector::from_column_slice(dynamics.params());
    let err = (yt - DVector::from_column_slice(&tau)).amax();
    assert!(
        err <= 1e-9 * max_abs(&tau).max(1.0),
        "{name}: |Y theta - tau| = {err:e}"
    );
    let mut qdd2 = vec![0.0; N];
    assert!(dynamics.forward_dynamics(&q, &qd, &tau, &mut qdd2).is_ok());

    let total = t0.elapsed();
    println!(
        "{name}: {N} joints; load {t_load:?}, crba {t_crba:?}, rnea {t_rnea:?}, forward {t_fwd:?}, \
         coriolis {t_cor:?}, regressor {t_reg:?}, total {total:?}; max |tau| {:.3e}, \
         cond(M) {cond:.3e}, forward(inverse) error {round:.3e}",
        max_abs(&tau)
    );
    assert!(total < BOUND, "{name}: {total:?}");
}

#[test]
fn hundred_joint_chain() {
    check("chain", &urdf("chain100", N, |k| k - 1));
}

#[test]
fn hundred_joint_tree() {
    // Binary-heap shape: link k hangs from link k / 2 (depth about 7).
    check("tree", &urdf("tree100", N, |k| k / 2));
}

/// A 1000-joint chain loads in bounded time (the load-time checks must not grow as n^3
/// for a robot whose bodies all have mass) and its terms are finite.
#[test]
fn thousand_joint_chain_loads() {
    let n = 1000;
    let xml = urdf("chain1000", n, |k| k - 1);
    let t0 = Instant::now();
    let model = Model::from_urdf_str(&xml).unwrap();
    let t_load = t0.elapsed();
    let q: Vec<f64> = (0..n).map(|i| 0.1 * (i as f64).sin()).collect();
    let mut data = Data::new(&model);
    let tau = rnea(&model, &mut data, &q, &q, &q).to_vec();
    let back = forward_dynamics(&model, &mut data, &q, &q, &tau)
        .unwrap()
        .to_vec();
    assert!(tau.iter().chain(&back).all(|x| x.is_finite()));
    println!(
        "chain1000: load {t_load:?}, load + rnea + forward {:?}",
        t0.elapsed()
    );
    assert!(t0.elapsed() < Duration::from_secs(60), "{:?}", t0.elapsed());
}

/// Nesting deep enough to overflow a recursive reader's stack is an error, also on the
/// small stack of a test thread.
#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    let xml = format!(
        r#"<robot name="deep"><link name="l0"/><link name="l1">{}</link><joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/></joint>{}{}</robot>"#,
        inertial(1),
        "<gazebo>".repeat(100_000),
        "</gazebo>".repeat(100_000)
    );
    let e = Model::from_urdf_str(&xml).unwrap_err();
    assert!(e.to_string().contains("nested more than"), "{e}");
}
