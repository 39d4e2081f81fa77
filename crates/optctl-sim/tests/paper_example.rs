//! The paper's example (eqs 52-60) in closed loop: Theorem 1/2 (eq 27 J(inf) = V0, V
//! decreasing, dV/dt = -L), Theorem 3 (V_X non-increasing) and DESIGN.md point 3 (the
//! known-parameter motion does not depend on C).

use nalgebra::DMatrix;
use optctl_core::{Design, synthesize};
use optctl_ctrl::{AdaptiveLaw, Controller, Monitor, OptimalLaw, Trajectory};
use optctl_dyn::{CoriolisVariant, TwoLinkArm};
use optctl_sim::{
    ClosedLoop, Dopri5, Integrator, OdeSystem, Rk4, SimOptions, SimResult, Tolerances, simulate,
};
use std::f64::consts::FRAC_PI_2;

fn design() -> Design {
    synthesize(
        &(DMatrix::identity(4, 4) * 100.0),
        &(DMatrix::identity(2, 2) * 0.02),
        None,
    )
    .unwrap()
}

fn run(variant: CoriolisVariant, adaptive: bool, integrator: Integrator) -> SimResult {
    let d = design();
    let (controller, ktheta, th0, th_true): (Box<dyn Controller>, _, Vec<f64>, Vec<f64>) =
        if adaptive {
            let k = DMatrix::from_element(1, 1, 3.0);
            let law =
                AdaptiveLaw::new(&d, TwoLinkArm::paper(variant), &["link2.m"], k.clone()).unwrap();
            (Box::new(law), Some(k), vec![1.0], vec![10.0])
        } else {
            (
                Box::new(OptimalLaw::new(&d, TwoLinkArm::paper(variant)).unwrap()),
                None,
                vec![],
                vec![],
            )
        };
    let mut cl = ClosedLoop::new(
        Box::new(TwoLinkArm::paper(variant)),
        controller,
        Box::new(Trajectory::Hold { q: vec![0.0, 0.0] }),
        Monitor::new(&d, ktheta),
        th_true,
        None,
    )
    .unwrap();
    let x0 = cl
        .initial_state(&[FRAC_PI_2, FRAC_PI_2], &[0.0, 0.0], &th0)
        .unwrap();
    let opts = SimOptions {
        t_end: 10.0,
        integrator,
        log_rate: 100.0,
        control_period: None,
        blowup: 1e8,
    };
    simulate(&mut cl, &x0, &opts, None).unwrap()
}

fn tight() -> Integrator {
    Integrator::Dopri5(Tolerances {
        rtol: 1e-11,
        atol: 1e-13,
        ..Tolerances::default()
    })
}

#[test]
fn fig3_cost_equals_v0_and_v_decreases() {
    let r = run(CoriolisVariant::PaperHalfMdot, false, tight());
    let s = &r.summary;
    // V0 = 1/2 x~'T0'diag(M, K)T0 x~ at q = (pi/2, pi/2), qd = 0.
    let m = DMatrix::from_row_slice(2, 2, &[11.0, 10.0, 10.0, 10.0]);
    let z1 = DMatrix::from_column_slice(2, 1, &[2f64.sqrt() * FRAC_PI_2, 2f64.sqrt() * FRAC_PI_2]);
    let v0 = 0.5 * (z1.transpose() * &m * &z1)[(0, 0)] + 0.5 * 100.0 * 2.0 * FRAC_PI_2 * FRAC_PI_2;
    assert!((s.v0 - v0).abs() < 1e-12 * v0, "V0 {} vs {v0}", s.v0);
    let rel = (s.j_final - s.v0).abs() / s.v0;
    assert!(
        rel < 1e-6,
        "J(10) = {} vs V0 = {}: rel {rel:e}",
        s.j_final,
        s.v0
    );
    assert!(s.max_dv_dt < 0.0, "max dV/dt = {}", s.max_dv_dt);
    assert!(r.log.windows(2).all(|w| w[1].v <= w[0].v), "V increased");
    assert!(
        s.max_abs_dv_dt_plus_l < 1e-6 * s.v0,
        "dV/dt + L = {}",
        s.max_abs_dv_dt_plus_l
    );
}

#[test]
fn known_parameter_motion_is_independent_of_c() {
    let a = run(CoriolisVariant::PaperHalfMdot, false, tight());
    let b = run(CoriolisVariant::Exact, false, tight());
    let mut dq: f64 = 0.0;
    let mut dtau: f64 = 0.0;
    for (ra, rb) in a.log.iter().zip(&b.log) {
        for i in 0..2 {
            dq = dq.max((ra.q[i] - rb.q[i]).abs());
            dtau = dtau.max((ra.tau[i] - rb.tau[i]).abs());
        }
    }
    assert!(dq < 1e-8, "q(t) differs by {dq:e}");
    assert!(
        dtau > 0.05,
        "tau(t) should differ between the C variants (got {dtau})"
    );
}

#[test]
fn fig4_adaptive_lyapunov_function_never_increases() {
    for variant in [CoriolisVariant::PaperHalfMdot, CoriolisVariant::Exact] {
        let r = run(variant, true, tight());
        let s = &r.summary;
        assert!(
            s.max_dvx_dt <= 1e-9 * r.log[0].v_x,
            "max dV_X/dt = {}",
            s.max_dvx_dt
        );
        assert!(
            r.log
                .windows(2)
                .all(|w| w[1].v_x <= w[0].v_x * (1.0 + 1e-12)),
            "V_X increased"
        );
        // Bound (46): the cost of the adaptive run stays below V_X(0).
        assert!(s.j_final <= r.log[0].v_x);
        assert!(s.thetahat_final.is_some());
    }
}

/// The Fig. 3 closed loop as a bare ODE, for order tests.
fn fig3_loop() -> (ClosedLoop, Vec<f64>) {
    let d = design();
    let law = OptimalLaw::new(&d, TwoLinkArm::paper(CoriolisVariant::Exact)).unwrap();
    let cl = ClosedLoop::new(
        Box::new(TwoLinkArm::paper(CoriolisVariant::Exact)),
        Box::new(law),
        Box::new(Trajectory::Hold { q: vec![0.0, 0.0] }),
        Monitor::new(&d, None),
        vec![],
        None,
    )
    .unwrap();
    let x0 = cl
        .initial_state(&[FRAC_PI_2, FRAC_PI_2], &[0.0, 0.0], &[])
        .unwrap();
    (cl, x0)
}

/// Lotka-Volterra x' = (x0 (1.5 - x1), x1 (x0 - 3)): smooth and non-stiff, for order
/// tests of the integrators themselves.
struct LotkaVolterra;
impl OdeSystem for LotkaVolterra {
    fn dim(&self) -> usize {
        2
    }
    fn deriv(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), optctl_sim::SimError> {
        dx[0] = x[0] * (1.5 - x[1]);
        dx[1] = x[1] * (x[0] - 3.0);
        Ok(())
    }
}

/// x(4) with `steps` fixed steps of RK4 or of Dormand-Prince without error control.
fn lv_at_4(steps: usize, dopri: bool) -> [f64; 2] {
    let mut x = vec![2.0, 1.0];
    let h = 4.0 / steps as f64;
    let mut rk4 = Rk4::new(2);
    let mut dp = Dopri5::new(2, Tolerances::default());
    for k in 0..steps {
        let t = k as f64 * h;
        if dopri {
            dp.fixed_step(&mut LotkaVolterra, t, h, &mut x).unwrap();
        } else {
            rk4.step(&mut LotkaVolterra, t, h, &mut x).unwrap();
        }
    }
    [x[0], x[1]]
}

/// q(1 s) of the Fig. 3 loop with `steps` RK4 steps.
fn q_at_1s(steps: usize) -> [f64; 2] {
    let (mut cl, mut x) = fig3_loop();
    let h = 1.0 / steps as f64;
    let mut rk4 = Rk4::new(x.len());
    for k in 0..steps {
        rk4.step(&mut cl, k as f64 * h, h, &mut x).unwrap();
    }
    [x[0], x[1]]
}

#[test]
fn integrators_converge_at_their_order() {
    // Observed order from three step sizes: log2(|x_h - x_h/2| / |x_h/2 - x_h/4|).
    for (dopri, expect) in [(false, 4.0), (true, 5.0)] {
        let (a, b, c) = (lv_at_4(80, dopri), lv_at_4(160, dopri), lv_at_4(320, dopri));
        let d1 = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
        let d2 = ((b[0] - c[0]).powi(2) + (b[1] - c[1]).powi(2)).sqrt();
        let order = (d1 / d2).log2();
        assert!(
            (order - expect).abs() < 0.3,
            "dopri={dopri}: observed order {order} ({d1:e}, {d2:e})"
        );
    }
    // RK4 on the Fig. 3 closed loop itself: 4th order too.
    let (a, b, c) = (q_at_1s(100), q_at_1s(200), q_at_1s(400));
    let order = ((a[0] - b[0]).abs().max((a[1] - b[1]).abs())
        / (b[0] - c[0]).abs().max((b[1] - c[1]).abs()))
    .log2();
    assert!((order - 4.0).abs() < 0.4, "closed-loop RK4 order {order}");
    // The adaptive run meets its tolerance with a moderate number of steps.
    let r = run(CoriolisVariant::Exact, false, tight());
    let steps = r.summary.steps_accepted;
    assert!(steps > 10 && steps < 20000, "adaptive steps {steps}");
}

/// The loop evaluates only the cost rates at every right-hand side; `outputs` completes V,
/// V_X and their rates from the same evaluation: equal, to the bit, to an independent
/// full monitor evaluation at that state.
#[test]
fn outputs_complete_the_monitors_of_the_last_evaluation() {
    use optctl_ctrl::{Reference, Trajectory};
    use optctl_dyn::Dynamics;
    use optctl_dyn::algorithms::AllTerms;
    let (mut cl, x0) = fig3_loop();
    let d = design();
    let mut x = x0.clone();
    let mut dx = vec![0.0; cl.dim()];
    for k in 0..5 {
        x[0] = FRAC_PI_2 - 0.1 * k as f64;
        x[3] = 0.3 * k as f64;
        cl.deriv(0.1 * k as f64, &x, &mut dx).unwrap();
        let got = cl.outputs();
        let (tau, values) = (got.tau.to_vec(), got.values);
        // The same state through a fresh plant, reference and monitor.
        let mut plant = TwoLinkArm::paper(CoriolisVariant::Exact);
        let mut r = optctl_ctrl::RefSample::zeros(2);
        Trajectory::Hold { q: vec![0.0, 0.0] }.sample(0.0, &[], &mut r);
        let mut mon = Monitor::new(&d, None);
        let pass = mon.errors(&x[..2], &x[2..4], &r);
        let mut terms = AllTerms::new(2);
        let input = optctl_dyn::algorithms::AllTermsInput {
            q: &x[..2],
            qd: &x[2..4],
            tau: &tau,
            z: pass.z1(),
        };
        plant.all_terms(&input, &mut terms).unwrap();
        let want = pass.evaluate(&terms, &tau, &[], &[]);
        assert_eq!(format!("{values:?}"), format!("{want:?}"), "state {k}");
        // The integrated rates are the ones the right-hand side returned.
        let c = cl.cost_offset();
        assert_eq!(dx[c].to_bits(), want.lagrangian.to_bits());
        assert_eq!(dx[c + 1].to_bits(), want.integrand_eq52.to_bits());
        assert_eq!(dx[c + 2].to_bits(), want.lagrangian_star.to_bits());
        assert!(values.v > 0.0 && values.dv_dt.is_finite());
    }
}
