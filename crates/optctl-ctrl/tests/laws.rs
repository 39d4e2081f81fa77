//! The torque laws against the paper's identities: with the law applied exactly, the
//! closed loop satisfies dV/dt = -L(x~, u*) (eq 33) for ANY Q > 0, R > 0 (general T11,
//! law 36), and with adaptation dV_X/dt = -L(x~, u*) (eq 51) for any thetahat.

mod common;

use common::{paper_design, spd};
use nalgebra::DMatrix;
use optctl_core::rng::{Lcg64, Rng64};
use optctl_core::synthesize;
use optctl_ctrl::{
    AdaptiveLaw, ControlInput, ControlOutput, Controller, Monitor, OptimalLaw, RefSample,
};
use optctl_dyn::{CoriolisVariant, Dynamics, LinearInParameters, TwoLinkArm};

struct Probe {
    q: [f64; 2],
    qd: [f64; 2],
    r: RefSample,
}

fn probes(rng: &mut Lcg64) -> Vec<Probe> {
    (0..12)
        .map(|_| Probe {
            q: [2.0 * rng.uniform(-1.0, 1.0), 2.0 * rng.uniform(-1.0, 1.0)],
            qd: [2.0 * rng.uniform(-1.0, 1.0), 2.0 * rng.uniform(-1.0, 1.0)],
            r: RefSample {
                q: vec![rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)],
                qd: vec![rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)],
                qdd: vec![rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)],
            },
        })
        .collect()
}

/// Applies `tau` to the plant and returns the monitor values.
fn closed_loop_monitor(
    plant: &mut TwoLinkArm,
    mon: &mut Monitor,
    p: &Probe,
    tau: &[f64],
    theta_err: &[f64],
    dth: &[f64],
) -> optctl_ctrl::MonitorValues {
    let mut terms = optctl_dyn::algorithms::AllTerms::new(2);
    let pass = mon.errors(&p.q, &p.qd, &p.r);
    let x = optctl_dyn::algorithms::AllTermsInput {
        q: &p.q,
        qd: &p.qd,
        tau,
        z: pass.z1(),
    };
    assert!(plant.all_terms(&x, &mut terms).is_ok());
    pass.evaluate(&terms, tau, theta_err, dth)
}

#[test]
fn general_law_36_gives_dv_dt_equal_minus_l_for_general_q() {
    let mut rng = Lcg64::new(7);
    for trial in 0..6 {
        let q = spd(&mut rng, 4, 3.0);
        let r = spd(&mut rng, 2, 0.05);
        let design = synthesize(&q, &r, None).unwrap();
        assert!(
            design.scalar_t11.is_none(),
            "trial {trial}: want a non-scalar T11"
        );
        for variant in [CoriolisVariant::PaperHalfMdot, CoriolisVariant::Exact] {
            let mut law = OptimalLaw::new(&design, TwoLinkArm::paper(variant)).unwrap();
            let mut plant = TwoLinkArm::paper(variant);
            let mut mon = Monitor::new(&design, None);
            for p in probes(&mut rng) {
                let mut tau = [0.0; 2];
                assert!(
                    law.torque(&ControlInput::new(&p.q, &p.qd, &p.r), &mut tau)
                        .is_ok()
                );
                let mv = closed_loop_monitor(&mut plant, &mut mon, &p, &tau, &[], &[]);
                let scale = 1.0 + mv.lagrangian_star.abs();
                assert!(
                    (mv.dv_dt + mv.lagrangian_star).abs() < 1e-9 * scale,
                    "dV/dt = {} vs -L = {}",
                    mv.dv_dt,
                    -mv.lagrangian_star
                );
                // The law realizes u = u* exactly (eq 11 vs eq 23).
                assert!((&mon.u - &mon.u_star).amax() < 1e-9 * (1.0 + mon.u_star.amax()));
                assert!(mv.lagrangian > 0.0);
            }
        }
    }
}

#[test]
fn fast_law_37_equals_general_law_36_for_scalar_t11() {
    let design = paper_design();
    assert!((design.scalar_t11.unwrap() - 2f64.sqrt()).abs() < 1e-12);
    let mut fast = OptimalLaw::new(&design, TwoLinkArm::paper(CoriolisVariant::Exact)).unwrap();
    let mut general = OptimalLaw::new(&design, TwoLinkArm::paper(CoriolisVariant::Exact))
        .unwrap()
        .force_general();
    let mut rng = Lcg64::new(11);
    for p in probes(&mut rng) {
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        assert!(
            fast.torque(&ControlInput::new(&p.q, &p.qd, &p.r), &mut a)
                .is_ok()
        );
        assert!(
            general
                .torque(&ControlInput::new(&p.q, &p.qd, &p.r), &mut b)
                .is_ok()
        );
        assert!(
            (a[0] - b[0]).abs() < 1e-10 * (1.0 + a[0].abs()),
            "{a:?} vs {b:?}"
        );
        assert!((a[1] - b[1]).abs() < 1e-10 * (1.0 + a[1].abs()));
    }
}

#[test]
fn paper_law_59_at_rest_at_the_reference() {
    // At q~ = qd~ = 0 with q_r = 0 the law (59) reduces to gravity compensation, and for
    // q = 0 to zero torque; at q = (pi/2, pi/2), qd = 0 it gives G - 50 q (eq 59).
    let design = paper_design();
    let mut law =
        OptimalLaw::new(&design, TwoLinkArm::paper(CoriolisVariant::PaperHalfMdot)).unwrap();
    let r = RefSample::zeros(2);
    let h = std::f64::consts::FRAC_PI_2;
    let mut tau = [0.0; 2];
    assert!(
        law.torque(&ControlInput::new(&[h, h], &[0.0, 0.0], &r), &mut tau)
            .is_ok()
    );
    let mut arm = TwoLinkArm::paper(CoriolisVariant::PaperHalfMdot);
    let mut g = [0.0; 2];
    arm.gravity(&[h, h], &mut g);
    // (59): tau = (psi theta + psi0)/sqrt2 - 50 qd - 50 q with v1 = -T12 qd~ = 0 here,
    // z = T12 q~ = sqrt2 q: the psi terms give t11 G / t11 = G plus -1/2 Mdot z = 0.
    for i in 0..2 {
        assert!((tau[i] - (g[i] - 50.0 * h)).abs() < 1e-9, "{tau:?}");
    }
}

#[test]
fn adaptive_law_satisfies_theorem_3_identity_for_any_estimate() {
    let design = paper_design();
    let ktheta = DMatrix::from_element(1, 1, 3.0);
    for variant in [CoriolisVariant::PaperHalfMdot, CoriolisVariant::Exact] {
        let mut law = AdaptiveLaw::new(
            &design,
            TwoLinkArm::paper(variant),
            &["link2.m"],
            ktheta.clone(),
        )
        .unwrap();
        let mut optimal = OptimalLaw::new(&design, TwoLinkArm::paper(variant)).unwrap();
        let mut plant = TwoLinkArm::paper(variant);
        let theta = plant.params()[1];
        let mut mon = Monitor::new(&design, Some(ktheta.clone()));
        let mut rng = Lcg64::new(3);
        for p in probes(&mut rng) {
            let thetahat = [1.0 + 15.0 * rng.uniform(-1.0, 1.0).abs()];
            let (mut tau, mut dth) = ([0.0; 2], [0.0; 1]);
            assert!(
                law.control(
                    &ControlInput::new(&p.q, &p.qd, &p.r).with_thetahat(&thetahat),
                    ControlOutput::new(&mut tau, &mut dth)
                )
                .is_ok()
            );
            let mv =
                closed_loop_monitor(&mut plant, &mut mon, &p, &tau, &[thetahat[0] - theta], &dth);
            let scale = 1.0 + mv.lagrangian_star.abs();
            assert!(
                (mv.dvx_dt + mv.lagrangian_star).abs() < 1e-9 * scale,
                "{mv:?}"
            );
            // With the true parameter the adaptive law is the optimal law (eq 38).
            let (mut ta, mut to) = ([0.0; 2], [0.0; 2]);
            law.control(
                &ControlInput::new(&p.q, &p.qd, &p.r).with_thetahat(&[theta]),
                ControlOutput::new(&mut ta, &mut dth),
            )
            .unwrap();
            optimal
                .torque(&ControlInput::new(&p.q, &p.qd, &p.r), &mut to)
                .unwrap();
            assert!((ta[0] - to[0]).abs() < 1e-9 * (1.0 + to[0].abs()));
            assert!((ta[1] - to[1]).abs() < 1e-9 * (1.0 + to[1].abs()));
        }
    }
}

#[test]
fn adaptive_law_rejects_non_scalar_t11_and_unknown_names() {
    let mut rng = Lcg64::new(5);
    let design = synthesize(&spd(&mut rng, 4, 3.0), &spd(&mut rng, 2, 0.05), None).unwrap();
    let k = DMatrix::from_element(1, 1, 3.0);
    let err = AdaptiveLaw::new(
        &design,
        TwoLinkArm::paper(CoriolisVariant::Exact),
        &["link2.m"],
        k.clone(),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(
        err.contains("t11 I") && err.contains("R = t11^2 Q11^-1"),
        "{err}"
    );
    let design = paper_design();
    let err = AdaptiveLaw::new(
        &design,
        TwoLinkArm::paper(CoriolisVariant::Exact),
        &["link2.n"],
        k.clone(),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(
        err.contains("link2.n") && err.contains("did you mean link2.m"),
        "{err}"
    );
    let err = AdaptiveLaw::new(
        &design,
        TwoLinkArm::paper(CoriolisVariant::Exact),
        &["link2"],
        DMatrix::from_element(1, 1, -1.0),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(
        err.contains("K_theta") && err.contains("eigenvalue"),
        "{err}"
    );
}
