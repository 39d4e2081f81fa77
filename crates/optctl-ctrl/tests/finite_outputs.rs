//! No silent NaN in the control laws: on random URDF trees (revolute, continuous and
//! prismatic joints, branches, fixed joints, massless intermediate links) with a random
//! symmetric positive definite design Q, R and random states and references,
//!
//! - the optimal law (36) (general T11) and (37) (T11 = t11 I) give finite torques, and the
//!   torque applied to the same model makes the control variable of eq (11),
//!   `u = M z1' + 1/2 Mdot z1`, equal `u* = -R^-1 B'T0 x~` (eq 23): the law is exact;
//! - the adaptive law (48)-(49) gives finite torques and parameter rates; with the true
//!   parameters it equals (37), its torque is affine in thetahat with slope psi / t11, and
//!   `thetahat' = -K_theta^-1 psi' z1` with that psi;
//! - a design whose T11 is not scalar is refused by the adaptive law with
//!   `CtrlError::NonScalarT11`.

use nalgebra::{DMatrix, DVector};
use optctl_core::rng::{Rng64, SplitMix64};
use optctl_core::{Design, synthesize};
use optctl_ctrl::{
    AdaptiveLaw, ControlInput, ControlOutput, Controller, CtrlError, OptimalLaw, RefSample,
};
use optctl_dyn::{Dynamics, LinearInParameters, UrdfDynamics};
use proptest::prelude::*;
use std::fmt::Write;

/// A random symmetric positive definite matrix of scale `scale`.
fn spd(rng: &mut SplitMix64, n: usize, scale: f64) -> DMatrix<f64> {
    let a = DMatrix::from_fn(n, n, |_, _| rng.uniform(-1.0, 1.0));
    (&a * a.transpose() + DMatrix::identity(n, n) * rng.uniform(0.2, 1.0)) * scale
}

fn inertial(rng: &mut SplitMix64) -> String {
    let m = rng.log_uniform(0.05, 20.0);
    let (a, b) = (rng.uniform(0.3, 1.5), rng.uniform(0.3, 1.5));
    let c = rng.uniform((a - b).abs() + 0.05, a + b - 0.05);
    let s = m * rng.log_uniform(1e-3, 0.05);
    format!(
        r#"<inertial><origin xyz="{} {} {}" rpy="{} {} {}"/><mass value="{m}"/>
        <inertia ixx="{}" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}"/></inertial>"#,
        rng.uniform(-0.2, 0.2),
        rng.uniform(-0.2, 0.2),
        rng.uniform(-0.2, 0.2),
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
        rng.uniform(-0.4, 0.4),
        rng.uniform(-0.4, 0.4),
        rng.uniform(-0.4, 0.4),
        rng.uniform(-3.0, 3.0),
        rng.uniform(-1.5, 1.5),
        rng.uniform(-3.0, 3.0)
    )
}

/// A random tree with `n` moving joints.
fn random_urdf(seed: u64, n: usize) -> String {
    let mut rng = SplitMix64::new(seed);
    let mut s = String::from(r#"<?xml version="1.0"?><robot name="rand"><link name="l0"/>"#);
    let (mut links, mut moving, mut fixed) = (1usize, 0usize, 0usize);
    while moving < n {
        let parent = if rng.uniform(0.0, 1.0) < 0.65 {
            links - 1
        } else {
            rng.below(links)
        };
        let child = links;
        links += 1;
        if fixed < 2 && rng.uniform(0.0, 1.0) < 0.15 {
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
        let axis = match rng.below(4) {
            0 => "1 0 0".to_string(),
            1 => "0 1 0".to_string(),
            2 => "0 0 -1".to_string(),
            _ => format!(
                "{} {} {}",
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.0, 1.0),
                rng.uniform(0.2, 1.0)
            ),
        };
        let _ = write!(
            s,
            r#"<link name="l{child}">{body}</link><joint name="j{moving}" type="{kind}"><parent link="l{parent}"/><child link="l{child}"/>{}<axis xyz="{axis}"/><limit effort="50" lower="-3" upper="3" velocity="2"/></joint>"#,
            origin(&mut rng)
        );
        if massless {
            let grandchild = links;
            links += 1;
            moving += 1;
            let _ = write!(
                s,
                r#"<link name="l{grandchild}">{}</link><joint name="j{moving}" type="revolute"><parent link="l{child}"/><child link="l{grandchild}"/><origin xyz="0 0 0.1"/><axis xyz="1 0 0"/><limit effort="5" lower="-3" upper="3" velocity="1"/></joint>"#,
                inertial(&mut rng)
            );
        }
    }
    s.push_str("</robot>");
    s
}

fn model(seed: u64, n: usize) -> UrdfDynamics {
    let xml = random_urdf(seed, n);
    UrdfDynamics::from_urdf_str(&xml).unwrap_or_else(|e| panic!("{e}\n{xml}"))
}

/// Q (2n x 2n) and R: a general SPD pair, or one with R = t11^2 Q11^-1 (T11 = t11 I).
fn weights(rng: &mut SplitMix64, n: usize, scalar_t11: bool) -> (DMatrix<f64>, DMatrix<f64>) {
    let scale = rng.log_uniform(0.1, 100.0);
    let q = spd(rng, 2 * n, scale);
    let r = if scalar_t11 {
        let t11 = rng.log_uniform(0.1, 10.0);
        let q11 = q.view((0, 0), (n, n)).into_owned();
        let inv = q11.cholesky().expect("Q11 > 0").inverse();
        (&inv + inv.transpose()) * (0.5 * t11 * t11)
    } else {
        let scale = rng.log_uniform(0.01, 10.0);
        spd(rng, n, scale)
    };
    (q, r)
}

fn reference(rng: &mut SplitMix64, n: usize) -> RefSample {
    let mut r = RefSample::zeros(n);
    r.q = rng.vector(n, -2.0, 2.0);
    r.qd = rng.vector(n, -2.0, 2.0);
    r.qdd = rng.vector(n, -5.0, 5.0);
    r
}

fn finite(name: &str, xs: &[f64]) -> Result<(), TestCaseError> {
    if let Some(i) = xs.iter().position(|x| !x.is_finite()) {
        return Err(TestCaseError::fail(format!("{name}[{i}] = {}", xs[i])));
    }
    Ok(())
}

fn max_abs(xs: &[f64]) -> f64 {
    xs.iter().fold(0.0, |a, x| a.max(x.abs()))
}

/// |u - u*| / scale for torque `tau` applied to `plant` at (q, qd) with reference `r`, where
/// u = M z1' + 1/2 Mdot z1 (eq 11) and u* = -gain x~ (eq 23).
fn law_error(
    plant: &mut UrdfDynamics,
    design: &Design,
    q: &[f64],
    qd: &[f64],
    r: &RefSample,
    tau: &[f64],
) -> Result<f64, TestCaseError> {
    let n = q.len();
    let mut qdd = vec![0.0; n];
    prop_assert!(
        plant.forward_dynamics(q, qd, tau, &mut qdd).is_ok(),
        "M not positive definite"
    );
    finite("qdd", &qdd)?;
    let mut m = DMatrix::zeros(n, n);
    let mut mdot = DMatrix::zeros(n, n);
    plant.mass_matrix(q, &mut m);
    plant.mass_matrix_derivative(q, qd, &mut mdot);
    let x = DVector::from_iterator(
        2 * n,
        (0..n)
            .map(|i| qd[i] - r.qd[i])
            .chain((0..n).map(|i| q[i] - r.q[i])),
    );
    let qdd_t = DVector::from_iterator(n, (0..n).map(|i| qdd[i] - r.qdd[i]));
    let qd_t = x.rows(0, n).into_owned();
    let z1 = &design.t11 * &qd_t + &design.t12 * x.rows(n, n);
    let z1_dot = &design.t11 * &qdd_t + &design.t12 * &qd_t;
    let u = &m * &z1_dot + &mdot * &z1 * 0.5;
    let u_star = -(&design.gain * &x);
    let scale = max_abs(u_star.as_slice())
        .max(max_abs((&m * &z1_dot).as_slice()))
        .max(max_abs((&mdot * &z1).as_slice()))
        .max(1e-300);
    Ok((u - u_star).amax() / scale)
}

fn condition(m: &DMatrix<f64>) -> f64 {
    let e = m.clone().symmetric_eigen().eigenvalues;
    e.max() / e.min()
}

const CASES: u32 = 64;

proptest! {
    #![proptest_config(ProptestConfig { cases: CASES, ..ProptestConfig::default() })]

    #[test]
    fn optimal_law_is_finite_and_exact(
        seed in any::<u64>(),
        n in 1usize..=7,
        scalar in any::<bool>(),
        force_general in any::<bool>(),
    ) {
        let mut rng = SplitMix64::new(seed ^ 0xAB);
        let (q_w, r_w) = weights(&mut rng, n, scalar);
        let design = synthesize(&q_w, &r_w, None)
            .map_err(|e| TestCaseError::fail(format!("synthesis: {e}")))?;
        finite("T11", design.t11.as_slice())?;
        finite("T12", design.t12.as_slice())?;
        finite("gain", design.gain.as_slice())?;
        let mut law = OptimalLaw::new(&design, model(seed, n))
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        if force_general {
            law = law.force_general();
        }
        let mut plant = model(seed, n);
        let k = plant.dof();
        let (q, qd) = (rng.vector(k, -3.0, 3.0), rng.vector(k, -3.0, 3.0));
        let r = reference(&mut rng, k);
        let mut tau = vec![0.0; k];
        prop_assert!(law.control(&ControlInput::new(&q, &qd, &r), ControlOutput::new(&mut tau, &mut [])).is_ok());
        finite("tau", &tau)?;
        // Rounding grows with the conditioning of M (solved twice) and of T11.
        let mut m = DMatrix::zeros(k, k);
        plant.mass_matrix(&q, &mut m);
        let tol = 1e-12 * condition(&m) * condition(&(design.t11.transpose() * &design.t11)).sqrt() + 1e-9;
        let err = law_error(&mut plant, &design, &q, &qd, &r, &tau)?;
        prop_assert!(err <= tol, "|u - u*| / scale = {err:e} > {tol:e}");
    }

    #[test]
    fn adaptive_law_is_finite_and_consistent(
        seed in any::<u64>(),
        n in 1usize..=6,
        pick in any::<u64>(),
    ) {
        let mut rng = SplitMix64::new(seed ^ 0xCD);
        let (q_w, r_w) = weights(&mut rng, n, true);
        let design = synthesize(&q_w, &r_w, None)
            .map_err(|e| TestCaseError::fail(format!("synthesis: {e}")))?;
        let t11 = design.scalar_t11.ok_or_else(|| TestCaseError::fail("T11 not scalar"))?;
        let ctrl_model = model(seed, n);
        let k = ctrl_model.dof();
        // Unknown set: one whole body, or a few single parameters.
        let names = ctrl_model.param_names().to_vec();
        let bodies = ctrl_model.body_names().to_vec();
        let mut pr = SplitMix64::new(pick);
        let unknown: Vec<String> = if pr.below(2) == 0 {
            vec![bodies[pr.below(bodies.len())].clone()]
        } else {
            let mut picked: Vec<usize> = (0..1 + pr.below(4)).map(|_| pr.below(names.len())).collect();
            picked.sort_unstable();
            picked.dedup();
            picked.iter().map(|&i| names[i].clone()).collect()
        };
        let idx: Vec<usize> = optctl_ctrl::select_parameters(&unknown, &names, &bodies)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        let p = idx.len();
        let kscale = rng.log_uniform(0.1, 100.0);
        let ktheta = spd(&mut rng, p, kscale);
        let truth: Vec<f64> = idx.iter().map(|&i| ctrl_model.params()[i]).collect();
        let mut law = AdaptiveLaw::new(&design, ctrl_model, &unknown, ktheta.clone())
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(law.num_adapted(), p);
        let mut optimal = OptimalLaw::new(&design, model(seed, n))
            .map_err(|e| TestCaseError::fail(e.to_string()))?;

        let (q, qd) = (rng.vector(k, -3.0, 3.0), rng.vector(k, -3.0, 3.0));
        let r = reference(&mut rng, k);
        let mut tau = vec![0.0; k];
        let mut dth = vec![0.0; p];
        // With the true parameters, (48) is (37).
        prop_assert!(law.control(&ControlInput::new(&q, &qd, &r).with_thetahat(&truth), ControlOutput::new(&mut tau, &mut dth)).is_ok());
        finite("tau", &tau)?;
        finite("thetahat rate", &dth)?;
        let mut tau37 = vec![0.0; k];
        prop_assert!(optimal.control(&ControlInput::new(&q, &qd, &r), ControlOutput::new(&mut tau37, &mut [])).is_ok());
        let scale = max_abs(&tau37).max(1e-9);
        let diff = tau.iter().zip(&tau37).fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        prop_assert!(diff <= 1e-9 * scale, "(48) with true theta vs (37): {diff:e} (scale {scale:e})");

        // Away from the truth: finite, affine in thetahat with slope psi / t11.
        let thetahat: Vec<f64> = truth.iter().map(|x| x + rng.uniform(-2.0, 2.0) * x.abs().max(0.1)).collect();
        let mut tau_h = vec![0.0; k];
        let mut dth_h = vec![0.0; p];
        prop_assert!(law.control(&ControlInput::new(&q, &qd, &r).with_thetahat(&thetahat), ControlOutput::new(&mut tau_h, &mut dth_h)).is_ok());
        finite("tau(thetahat)", &tau_h)?;
        finite("thetahat rate", &dth_h)?;
        let mut psi = DMatrix::zeros(k, p);
        for c in 0..p {
            let mut th = thetahat.clone();
            th[c] += 1.0;
            let mut t = vec![0.0; k];
            let mut d = vec![0.0; p];
            prop_assert!(law.control(&ControlInput::new(&q, &qd, &r).with_thetahat(&th), ControlOutput::new(&mut t, &mut d)).is_ok());
            for i in 0..k {
                psi[(i, c)] = t11 * (t[i] - tau_h[i]);
            }
            // (49) does not depend on thetahat.
            let dd = d.iter().zip(&dth_h).fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
            prop_assert!(dd <= 1e-12 * max_abs(&dth_h).max(1e-300) + 1e-300, "thetahat' depends on thetahat");
        }
        // thetahat' = -K_theta^-1 psi' z1.
        let x_qd: Vec<f64> = (0..k).map(|i| qd[i] - r.qd[i]).collect();
        let x_q: Vec<f64> = (0..k).map(|i| q[i] - r.q[i]).collect();
        let z1 = &design.t11 * DVector::from_column_slice(&x_qd)
            + &design.t12 * DVector::from_column_slice(&x_q);
        let g = psi.transpose() * &z1;
        let want = -(ktheta.clone().cholesky().expect("K_theta > 0").solve(&g));
        let err = want.iter().zip(&dth_h).fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        // psi by differences of tau carries the rounding of tau (absolute, scale |tau| t11).
        let kinv = 1.0 / ktheta.clone().symmetric_eigen().eigenvalues.min();
        let tol = 1e-11 * (k * p) as f64 * (max_abs(&tau_h) * t11 + psi.amax()) * z1.amax() * kinv
            + 1e-9 * max_abs(want.as_slice());
        prop_assert!(err <= tol, "thetahat' vs -K_theta^-1 psi' z1: {err:e} > {tol:e}");
    }

    #[test]
    fn adaptive_law_refuses_a_non_scalar_t11(seed in any::<u64>(), n in 2usize..=5) {
        let mut rng = SplitMix64::new(seed ^ 0xEF);
        let (q_w, r_w) = weights(&mut rng, n, false);
        let design = synthesize(&q_w, &r_w, None)
            .map_err(|e| TestCaseError::fail(format!("synthesis: {e}")))?;
        prop_assume!(design.scalar_t11.is_none());
        let m = model(seed, n);
        let body = m.body_names()[0].clone();
        let p = m.params().len().min(10);
        match AdaptiveLaw::new(&design, m, &[body], DMatrix::identity(p, p)) {
            Err(CtrlError::NonScalarT11) => {}
            Err(e) => prop_assert!(false, "wrong error {e}"),
            Ok(_) => prop_assert!(false, "accepted a non-scalar T11"),
        }
    }
}
