//! The analytic two-link arm (eqs 53-58) against finite differences, the paper's closed
//! forms (57)-(58) and the mechanics identities.

use nalgebra::{DMatrix, DVector};
use optctl_dyn::RneaMdotInput;
use optctl_dyn::{CoriolisVariant, Dynamics, LinearInParameters, TwoLinkArm};
use std::f64::consts::FRAC_PI_2;

const STATES: [[f64; 6]; 4] = [
    // q1, q2, qd1, qd2, qdd1, qdd2
    [FRAC_PI_2, FRAC_PI_2, 0.0, 0.0, 0.3, -0.2],
    [0.3, -1.1, 0.7, -2.0, 1.0, 0.5],
    [-2.5, 0.4, -1.3, 0.9, -0.4, 2.2],
    [3.0, 2.0, 2.5, 1.5, 0.1, -0.7],
];

fn mat(arm: &mut TwoLinkArm, f: impl Fn(&mut TwoLinkArm, &mut DMatrix<f64>)) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(2, 2);
    f(arm, &mut m);
    m
}

#[test]
fn mdot_is_the_derivative_of_m_along_qd() {
    for variant in [CoriolisVariant::PaperHalfMdot, CoriolisVariant::Exact] {
        let mut arm = TwoLinkArm::paper(variant);
        for s in STATES {
            let (q, qd) = ([s[0], s[1]], [s[2], s[3]]);
            let h = 1e-6;
            let qp = [q[0] + h * qd[0], q[1] + h * qd[1]];
            let qm = [q[0] - h * qd[0], q[1] - h * qd[1]];
            let fd = (mat(&mut arm, |a, m| a.mass_matrix(&qp, m))
                - mat(&mut arm, |a, m| a.mass_matrix(&qm, m)))
                / (2.0 * h);
            let mdot = mat(&mut arm, |a, m| a.mass_matrix_derivative(&q, &qd, m));
            assert!((fd - &mdot).amax() < 1e-7, "{mdot}");
        }
    }
}

#[test]
fn paper_c_is_half_mdot_and_exact_c_is_christoffel() {
    let mut paper = TwoLinkArm::paper(CoriolisVariant::PaperHalfMdot);
    let mut exact = TwoLinkArm::paper(CoriolisVariant::Exact);
    for s in STATES {
        let (q, qd) = ([s[0], s[1]], [s[2], s[3]]);
        let mdot = mat(&mut paper, |a, m| a.mass_matrix_derivative(&q, &qd, m));
        let cp = mat(&mut paper, |a, m| a.coriolis_matrix(&q, &qd, m));
        assert!((&cp - &mdot * 0.5).amax() < 1e-15);
        let ce = mat(&mut exact, |a, m| a.coriolis_matrix(&q, &qd, m));
        let skew = &mdot - &ce * 2.0;
        assert!((&skew + skew.transpose()).amax() < 1e-12);
        assert!((&mdot - &ce - ce.transpose()).amax() < 1e-12);
        // C qd = m2 l1 l2 sin(q1 - q2) [qd2^2, -qd1^2]  (DESIGN.md errata).
        let cqd = &ce * DVector::from_column_slice(&qd);
        let sn = 10.0 * (q[0] - q[1]).sin();
        assert!((cqd[0] - sn * qd[1] * qd[1]).abs() < 1e-12);
        assert!((cqd[1] + sn * qd[0] * qd[0]).abs() < 1e-12);
    }
}

#[test]
fn gravity_is_the_gradient_of_the_potential() {
    let mut arm = TwoLinkArm::paper(CoriolisVariant::Exact);
    for s in STATES {
        let q = [s[0], s[1]];
        let mut g = [0.0; 2];
        arm.gravity(&q, &mut g);
        for i in 0..2 {
            let h = 1e-6;
            let (mut qp, mut qm) = (q, q);
            qp[i] += h;
            qm[i] -= h;
            let fd = (arm.potential_energy(&qp) - arm.potential_energy(&qm)) / (2.0 * h);
            assert!((fd - g[i]).abs() < 1e-6, "G[{i}] = {} vs {fd}", g[i]);
        }
    }
}

#[test]
fn both_variants_satisfy_the_power_balance_but_differ_in_c_qd() {
    // d/dt (1/2 qd'M qd + U) = qd' tau along the motion, by a central difference in time
    // of the energy along q(t) = q + t qd + t^2/2 qdd, qd(t) = qd + t qdd.
    let energy = |arm: &mut TwoLinkArm, q: &[f64; 2], qd: &[f64; 2]| {
        let m = mat(arm, |a, m| a.mass_matrix(q, m));
        let v = DVector::from_column_slice(qd);
        0.5 * v.dot(&(&m * &v)) + arm.potential_energy(q)
    };
    for variant in [CoriolisVariant::Exact, CoriolisVariant::PaperHalfMdot] {
        let mut arm = TwoLinkArm::paper(variant);
        for s in &STATES[1..] {
            let (q, qd, qdd) = ([s[0], s[1]], [s[2], s[3]], [s[4], s[5]]);
            let mut tau = [0.0; 2];
            arm.inverse_dynamics(&q, &qd, &qdd, &mut tau);
            let h = 1e-5;
            let at = |t: f64| {
                (
                    [
                        q[0] + t * qd[0] + 0.5 * t * t * qdd[0],
                        q[1] + t * qd[1] + 0.5 * t * t * qdd[1],
                    ],
                    [qd[0] + t * qdd[0], qd[1] + t * qdd[1]],
                )
            };
            let (qp, qdp) = at(h);
            let (qm, qdm) = at(-h);
            let de = (energy(&mut arm, &qp, &qdp) - energy(&mut arm, &qm, &qdm)) / (2.0 * h);
            let power = qd[0] * tau[0] + qd[1] * tau[1];
            // qd'C qd = 1/2 qd'Mdot qd for both (C - 1/2 Mdot is skew in each), so the
            // power balance cannot tell the two apart ...
            assert!(
                (de - power).abs() < 1e-7 * (1.0 + power.abs()),
                "{de} vs {power}"
            );
        }
    }
    // ... but C qd itself differs: the paper's C = 1/2 Mdot is not the mechanism's.
    let mut paper = TwoLinkArm::paper(CoriolisVariant::PaperHalfMdot);
    let mut exact = TwoLinkArm::paper(CoriolisVariant::Exact);
    let (q, qd) = ([0.3, -1.1], [0.7, -2.0]);
    let (mut bp, mut be) = ([0.0; 2], [0.0; 2]);
    paper.bias(&q, &qd, &mut bp);
    exact.bias(&q, &qd, &mut be);
    assert!((bp[0] - be[0]).abs() > 1.0, "{bp:?} vs {be:?}");
}

#[test]
fn forward_dynamics_inverts_inverse_dynamics() {
    for variant in [CoriolisVariant::PaperHalfMdot, CoriolisVariant::Exact] {
        let mut arm = TwoLinkArm::paper(variant);
        for s in STATES {
            let (q, qd, qdd) = ([s[0], s[1]], [s[2], s[3]], [s[4], s[5]]);
            let mut tau = [0.0; 2];
            arm.inverse_dynamics(&q, &qd, &qdd, &mut tau);
            let mut back = [0.0; 2];
            assert!(arm.forward_dynamics(&q, &qd, &tau, &mut back).is_ok());
            assert!((back[0] - qdd[0]).abs() < 1e-12 && (back[1] - qdd[1]).abs() < 1e-12);
        }
    }
}

#[test]
fn paper_regressor_is_eqs_57_58() {
    // theta = m2 unknown: psi = column 2 of Y, psi0 = m1 * column 1 (eq 58).
    let mut arm = TwoLinkArm::paper(CoriolisVariant::PaperHalfMdot);
    let (l1, l2, g, m1, t11) = (1.0, 1.0, 9.81, 1.0, std::f64::consts::SQRT_2);
    for s in STATES {
        let (q, qd) = ([s[0], s[1]], [s[2], s[3]]);
        let a = [s[4], s[5]]; // v1 = t11 qdd_r - T12 qd~
        let z = [0.4 * s[2] - 0.3, -0.8 * s[3] + 0.2]; // z = B'T0 x~
        let input = RneaMdotInput {
            q: &q,
            qd: &qd,
            a: &a,
            z: &z,
        };
        let mut y = DMatrix::zeros(2, 2);
        arm.regressor_paper(&input, t11, &mut y);
        let (s1, c1, s2, c2) = (q[0].sin(), q[0].cos(), q[1].sin(), q[1].cos());
        let v2 = [t11 * qd[0] - z[0], t11 * qd[1] - z[1]];
        let d = 0.5 * l1 * l2 * (c1 * s2 - s1 * c2) * (qd[0] - qd[1]);
        let psi1 =
            l1 * l1 * a[0] + l1 * l2 * (s1 * s2 + c1 * c2) * a[1] + d * v2[1] - t11 * g * l1 * s1;
        let psi2 =
            l1 * l2 * (s1 * s2 + c1 * c2) * a[0] + l2 * l2 * a[1] + d * v2[0] - t11 * g * l2 * s2;
        let psi01 = m1 * l1 * l1 * a[0] - m1 * t11 * l1 * g * s1;
        assert!((y[(0, 1)] - psi1).abs() < 1e-12, "{} vs {psi1}", y[(0, 1)]);
        assert!((y[(1, 1)] - psi2).abs() < 1e-12);
        assert!((m1 * y[(0, 0)] - psi01).abs() < 1e-12);
        assert!((m1 * y[(1, 0)]).abs() < 1e-15);
    }
}

#[test]
fn regressors_reproduce_the_dynamics() {
    for variant in [CoriolisVariant::PaperHalfMdot, CoriolisVariant::Exact] {
        let mut arm = TwoLinkArm::paper(variant);
        let theta = DVector::from_column_slice(arm.params());
        for s in STATES {
            let (q, qd, qdd) = ([s[0], s[1]], [s[2], s[3]], [s[4], s[5]]);
            let mut y = DMatrix::zeros(2, 2);
            arm.regressor_standard(&q, &qd, &qdd, &mut y);
            let mut tau = [0.0; 2];
            arm.inverse_dynamics(&q, &qd, &qdd, &mut tau);
            assert!((&y * &theta - DVector::from_column_slice(&tau)).amax() < 1e-12);

            let (v, a) = ([s[3], -s[2]], [s[5] + 1.0, s[4]]);
            arm.regressor_slotine_li(&q, &qd, &v, &a, &mut y);
            let m = mat(&mut arm, |r, m| r.mass_matrix(&q, m));
            let c = mat(&mut arm, |r, m| r.coriolis_matrix(&q, &qd, m));
            let mut gv = [0.0; 2];
            arm.gravity(&q, &mut gv);
            let dv = |x: &[f64; 2]| DVector::from_column_slice(x);
            let expect = &m * dv(&a) + &c * dv(&v) + dv(&gv);
            assert!((&y * &theta - expect).amax() < 1e-12);
        }
    }
}

/// The paper's arm as a URDF (point masses as tiny-inertia links, relative joint angles)
/// equals eqs (54)-(56) with the exact C after the change to absolute angles:
/// q_rel = P q_abs, P = [[1, 0], [-1, 1]], so M_abs = P'M P, C_abs = P'C P, G_abs = P'G.
#[test]
fn paper_arm_urdf_matches_eqs_54_56_in_absolute_angles() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/paper_two_link.urdf"
    );
    let mut urdf = optctl_dyn::UrdfDynamics::from_urdf_file(path).unwrap();
    let mut arm = TwoLinkArm::paper(CoriolisVariant::Exact);
    let p = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, -1.0, 1.0]);
    let mut worst: f64 = 0.0;
    for s in STATES {
        let (qa, qda) = ([s[0], s[1]], [s[2], s[3]]);
        let (qr, qdr) = ([qa[0], qa[1] - qa[0]], [qda[0], qda[1] - qda[0]]);
        let mu = mat(&mut arm, |a, m| a.mass_matrix(&qa, m));
        let mut mr = DMatrix::zeros(2, 2);
        urdf.mass_matrix(&qr, &mut mr);
        let cu = mat(&mut arm, |a, m| a.coriolis_matrix(&qa, &qda, m));
        let mut cr = DMatrix::zeros(2, 2);
        urdf.coriolis_matrix(&qr, &qdr, &mut cr);
        let (mut ga, mut gr) = ([0.0; 2], [0.0; 2]);
        arm.gravity(&qa, &mut ga);
        urdf.gravity(&qr, &mut gr);
        let g_abs = p.transpose() * DVector::from_column_slice(&gr);
        let scale = mu.amax().max(1.0);
        worst = worst
            .max((p.transpose() * &mr * &p - &mu).amax() / scale)
            .max((p.transpose() * &cr * &p - &cu).amax() / scale)
            .max((g_abs - DVector::from_column_slice(&ga)).amax() / 100.0);
    }
    // The links' tiny inertias (point-mass stand-ins) set the agreement level.
    println!("URDF vs eqs (54)-(56), worst relative difference {worst:e}");
    assert!(worst < 1e-6, "URDF vs eqs (54)-(56): {worst:e}");
}
