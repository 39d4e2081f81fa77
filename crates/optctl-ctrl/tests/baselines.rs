//! The comparison laws: PD + G / PD+, computed torque + LQR and Slotine-Li. Each is checked
//! against its defining identity, against the paper's law where the tuning says they
//! should agree, and in closed loop on the paper's two-link arm (a small RK4 of our own).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

mod common;

use common::{paper_design, spd};
use nalgebra::DMatrix;
use optctl_core::rng::{Lcg64, Rng64};
use optctl_core::{Design, care::care_residual, synthesize};
use optctl_ctrl::baselines::{linearized_gains, slotine_li::gamma_matching};
use optctl_ctrl::{
    AdaptiveLaw, ComputedTorqueLqr, ControlInput, ControlOutput, Controller, CtrlError, OptimalLaw,
    PdGravity, RefSample, SlotineLi,
};
use optctl_dyn::{CoriolisVariant, Dynamics, LinearInParameters, TwoLinkArm, UrdfDynamics};

/// Counts heap allocations per thread (tests run in parallel threads).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn bump() {
    // `try_with`: the allocator also runs while thread-locals are torn down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: forwards every request unchanged to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        bump();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

fn general_design(rng: &mut Lcg64) -> Design {
    let d = synthesize(&spd(rng, 4, 3.0), &spd(rng, 2, 0.05), None).unwrap();
    assert!(d.scalar_t11.is_none(), "the test wants a non-scalar T11");
    d
}

fn arm(variant: CoriolisVariant) -> TwoLinkArm {
    TwoLinkArm::paper(variant)
}

fn rest(q: &[f64]) -> RefSample {
    RefSample {
        q: q.to_vec(),
        qd: vec![0.0; q.len()],
        qdd: vec![0.0; q.len()],
    }
}

fn random_ref(rng: &mut Lcg64) -> RefSample {
    RefSample {
        q: vec![rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)],
        qd: vec![rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)],
        qdd: vec![rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)],
    }
}

fn torque(c: &mut dyn Controller, q: &[f64], qd: &[f64], r: &RefSample, th: &[f64]) -> Vec<f64> {
    let mut tau = vec![0.0; c.dof()];
    let mut dth = vec![0.0; c.num_adapted()];
    assert!(
        c.control(
            &ControlInput::new(q, qd, r).with_thetahat(th),
            ControlOutput::new(&mut tau, &mut dth)
        )
        .is_ok()
    );
    tau
}

/// d tau / d(q, qd) at (q0, 0) with the reference at rest at q0, by central differences:
/// returns (d tau/dq, d tau/dqd).
fn jacobians(c: &mut dyn Controller, q0: &[f64], th: &[f64]) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = q0.len();
    let r = rest(q0);
    let h = 1e-6;
    let mut jq = DMatrix::zeros(n, n);
    let mut jqd = DMatrix::zeros(n, n);
    for k in 0..n {
        for (j, pos) in [(&mut jq, true), (&mut jqd, false)] {
            let mut q_p = q0.to_vec();
            let mut q_m = q0.to_vec();
            let mut v_p = vec![0.0; n];
            let mut v_m = vec![0.0; n];
            if pos {
                q_p[k] += h;
                q_m[k] -= h;
            } else {
                v_p[k] = h;
                v_m[k] = -h;
            }
            let tp = torque(c, &q_p, &v_p, &r, th);
            let tm = torque(c, &q_m, &v_m, &r, th);
            for i in 0..n {
                j[(i, k)] = (tp[i] - tm[i]) / (2.0 * h);
            }
        }
    }
    (jq, jqd)
}

fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}

#[test]
fn linearized_gains_of_the_paper_example() {
    // T11 = T12 = sqrt(2) I, R^-1 = 50 I: K_p = 50 I, K_d = M0 + 50 I.
    let d = paper_design();
    let mut model = arm(CoriolisVariant::Exact);
    let mut m0 = DMatrix::zeros(2, 2);
    model.mass_matrix(&[0.0, 0.0], &mut m0);
    let g = linearized_gains(&d, &m0).unwrap();
    assert!(rel(&g.kp, &(DMatrix::identity(2, 2) * 50.0)) < 1e-12);
    assert!(rel(&g.kd, &(&m0 + DMatrix::identity(2, 2) * 50.0)) < 1e-12);
}

#[test]
fn matched_pd_and_slotine_li_have_the_linearization_of_law_36() {
    let mut rng = Lcg64::new(11);
    let q0 = [0.3, -0.7];
    for design in [
        paper_design(),
        general_design(&mut rng),
        general_design(&mut rng),
    ] {
        for variant in [CoriolisVariant::PaperHalfMdot, CoriolisVariant::Exact] {
            let mut opt = OptimalLaw::new(&design, arm(variant)).unwrap();
            let (jq, jqd) = jacobians(&mut opt, &q0, &[]);
            let mut pd = PdGravity::matched(&design, arm(variant), &q0).unwrap();
            let (pq, pqd) = jacobians(&mut pd, &q0, &[]);
            assert!(rel(&pq, &jq) < 1e-6, "PD K_p: {pq} vs {jq}");
            assert!(rel(&pqd, &jqd) < 1e-6, "PD K_d: {pqd} vs {jqd}");
            let mut sl =
                SlotineLi::matched(&design, arm(variant), &q0, &[], DMatrix::zeros(0, 0)).unwrap();
            let (sq, sqd) = jacobians(&mut sl, &q0, &[]);
            assert!(rel(&sq, &jq) < 1e-6, "Slotine-Li q: {sq} vs {jq}");
            assert!(rel(&sqd, &jqd) < 1e-6, "Slotine-Li qd: {sqd} vs {jqd}");
        }
    }
}

#[test]
fn slotine_li_equals_the_adaptive_law_48_49_when_c_is_half_mdot() {
    let d = paper_design();
    let kt = DMatrix::from_element(1, 1, 3.0);
    let unknown = vec!["link2.m".to_string()];
    let model = || arm(CoriolisVariant::PaperHalfMdot);
    let mut paper = AdaptiveLaw::new(&d, model(), &unknown, kt.clone()).unwrap();
    let gamma = gamma_matching(&d, &kt).unwrap();
    assert!((gamma[(0, 0)] - 1.5).abs() < 1e-12);
    let mut sl = SlotineLi::matched(&d, model(), &[0.0, 0.0], &unknown, gamma).unwrap();
    let mut rng = Lcg64::new(3);
    for _ in 0..20 {
        let q = [2.0 * rng.uniform(-1.0, 1.0), 2.0 * rng.uniform(-1.0, 1.0)];
        let qd = [2.0 * rng.uniform(-1.0, 1.0), 2.0 * rng.uniform(-1.0, 1.0)];
        let r = random_ref(&mut rng);
        let th = [10.0 + 5.0 * rng.uniform(-1.0, 1.0)];
        let (mut t1, mut t2) = ([0.0; 2], [0.0; 2]);
        let (mut d1, mut d2) = ([0.0; 1], [0.0; 1]);
        assert!(
            paper
                .control(
                    &ControlInput::new(&q, &qd, &r).with_thetahat(&th),
                    ControlOutput::new(&mut t1, &mut d1)
                )
                .is_ok()
        );
        assert!(
            sl.control(
                &ControlInput::new(&q, &qd, &r).with_thetahat(&th),
                ControlOutput::new(&mut t2, &mut d2)
            )
            .is_ok()
        );
        for i in 0..2 {
            assert!(
                (t1[i] - t2[i]).abs() < 1e-9 * t1[i].abs().max(1.0),
                "{t1:?} {t2:?}"
            );
        }
        assert!(
            (d1[0] - d2[0]).abs() < 1e-9 * d1[0].abs().max(1.0),
            "{d1:?} {d2:?}"
        );
    }
}

/// V = 1/2 s'M s + 1/2 theta~'Gamma theta~ and dV/dt along the plant's forward dynamics.
fn slotine_li_v_and_rate(
    sl: &mut SlotineLi<TwoLinkArm>,
    plant: &mut TwoLinkArm,
    q: &[f64],
    qd: &[f64],
    r: &RefSample,
    th: &[f64],
    theta_true: &[f64],
) -> (f64, f64, f64) {
    let (mut tau, mut dth) = ([0.0; 2], vec![0.0; th.len()]);
    sl.step(
        &ControlInput::new(q, qd, r).with_thetahat(th),
        ControlOutput::new(&mut tau, &mut dth),
    )
    .unwrap();
    let s = sl.sliding_variable().clone();
    let lambda = sl.lambda().clone();
    let gamma = sl.gamma().clone();
    let kd = sl.kd().clone();
    let mut qdd = [0.0; 2];
    assert!(plant.forward_dynamics(q, qd, &tau, &mut qdd).is_ok());
    let (mut m, mut mdot) = (DMatrix::zeros(2, 2), DMatrix::zeros(2, 2));
    plant.mass_matrix(q, &mut m);
    plant.mass_matrix_derivative(q, qd, &mut mdot);
    // s' = qdd - qdd_s = qdd - qdd_r + Lambda qd~.
    let qd_t = nalgebra::DVector::from_fn(2, |i, _| qd[i] - r.qd[i]);
    let lq = &lambda * qd_t;
    let sd = nalgebra::DVector::from_fn(2, |i, _| qdd[i] - r.qdd[i] + lq[i]);
    let th_err = nalgebra::DVector::from_fn(th.len(), |k, _| th[k] - theta_true[k]);
    let v = 0.5 * s.dot(&(&m * &s)) + 0.5 * th_err.dot(&(&gamma * &th_err));
    let dv = s.dot(&(&m * &sd))
        + 0.5 * s.dot(&(&mdot * &s))
        + th_err.dot(&(&gamma * nalgebra::DVector::from_column_slice(&dth)));
    (v, dv, -s.dot(&(&kd * &s)))
}

#[test]
fn slotine_li_lyapunov_rate_is_minus_s_kd_s_for_any_estimate() {
    let d = paper_design();
    let unknown = vec!["link2.m".to_string()];
    let mut rng = Lcg64::new(5);
    for variant in [CoriolisVariant::PaperHalfMdot, CoriolisVariant::Exact] {
        let mut plant = arm(variant);
        let truth = [plant.params()[1]];
        let gamma = DMatrix::from_element(1, 1, 1.5);
        let mut sl = SlotineLi::matched(&d, arm(variant), &[0.0, 0.0], &unknown, gamma).unwrap();
        for _ in 0..20 {
            let q = [2.0 * rng.uniform(-1.0, 1.0), 2.0 * rng.uniform(-1.0, 1.0)];
            let qd = [2.0 * rng.uniform(-1.0, 1.0), 2.0 * rng.uniform(-1.0, 1.0)];
            let r = random_ref(&mut rng);
            let th = [10.0 + 8.0 * rng.uniform(-1.0, 1.0)];
            let (_, dv, expected) =
                slotine_li_v_and_rate(&mut sl, &mut plant, &q, &qd, &r, &th, &truth);
            assert!(expected <= 0.0);
            assert!(
                (dv - expected).abs() < 1e-8 * expected.abs().max(1.0),
                "{variant:?}: dV/dt = {dv}, -s'K_D s = {expected}"
            );
        }
    }
}

#[test]
fn pd_plus_error_dynamics_are_linear_with_the_exact_model() {
    // tau = M qdd_r + C qd_r + G - K_p q~ - K_d qd~  =>  M q~'' + C q~' = -K_p q~ - K_d q~'.
    let d = paper_design();
    let mut rng = Lcg64::new(8);
    let mut plant = arm(CoriolisVariant::Exact);
    let mut pd = PdGravity::matched(&d, arm(CoriolisVariant::Exact), &[0.0, 0.0]).unwrap();
    let (kp, kd) = (pd.kp().clone(), pd.kd().clone());
    for _ in 0..20 {
        let q = [2.0 * rng.uniform(-1.0, 1.0), 2.0 * rng.uniform(-1.0, 1.0)];
        let qd = [2.0 * rng.uniform(-1.0, 1.0), 2.0 * rng.uniform(-1.0, 1.0)];
        let r = random_ref(&mut rng);
        let tau = torque(&mut pd, &q, &qd, &r, &[]);
        let mut qdd = [0.0; 2];
        assert!(plant.forward_dynamics(&q, &qd, &tau, &mut qdd).is_ok());
        let (mut m, mut c) = (DMatrix::zeros(2, 2), DMatrix::zeros(2, 2));
        plant.mass_matrix(&q, &mut m);
        plant.coriolis_matrix(&q, &qd, &mut c);
        let e = nalgebra::DVector::from_fn(2, |i, _| q[i] - r.q[i]);
        let ed = nalgebra::DVector::from_fn(2, |i, _| qd[i] - r.qd[i]);
        let edd = nalgebra::DVector::from_fn(2, |i, _| qdd[i] - r.qdd[i]);
        let lhs = &m * edd + &c * &ed;
        let rhs = -(&kp * e) - &kd * ed;
        assert!(
            (&lhs - &rhs).amax() < 1e-9 * rhs.amax().max(1.0),
            "{lhs} vs {rhs}"
        );
    }
    // Without feedforward, a reference at rest gives the same torque.
    let mut plain = PdGravity::matched(&d, arm(CoriolisVariant::Exact), &[0.0, 0.0])
        .unwrap()
        .with_feedforward(false);
    assert!(!plain.feedforward());
    let r = rest(&[0.2, -0.1]);
    let (q, qd) = ([0.5, 0.4], [0.3, -1.0]);
    let a = torque(&mut pd, &q, &qd, &r, &[]);
    let b = torque(&mut plain, &q, &qd, &r, &[]);
    assert!((a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12);
}

#[test]
fn lqr_gain_solves_its_riccati_equation() {
    let mut rng = Lcg64::new(21);
    type Weights = (DMatrix<f64>, DMatrix<f64>, Option<DMatrix<f64>>);
    let cases: Vec<Weights> = vec![
        (
            DMatrix::identity(4, 4) * 100.0,
            DMatrix::identity(2, 2) * 0.02,
            None,
        ),
        (spd(&mut rng, 4, 3.0), spd(&mut rng, 2, 0.05), None),
        (
            DMatrix::identity(4, 4) * 10.0,
            DMatrix::identity(2, 2) * 0.1,
            Some(DMatrix::from_fn(2, 4, |i, j| {
                0.1 * ((i + 2 * j) as f64).sin()
            })),
        ),
    ];
    for (q, r, s) in cases {
        let law = ComputedTorqueLqr::new(arm(CoriolisVariant::Exact), &q, &r, s.as_ref()).unwrap();
        let p = law.riccati_solution();
        let n = 2;
        let mut a = DMatrix::zeros(4, 4);
        a.view_mut((n, 0), (n, n)).fill_with_identity();
        let mut b = DMatrix::zeros(4, 2);
        b.view_mut((0, 0), (n, n)).fill_with_identity();
        let s = s.unwrap_or_else(|| DMatrix::zeros(2, 4));
        let r_inv = r.clone().try_inverse().unwrap();
        let a_s = &a - &b * &r_inv * &s;
        let q_s = &q - s.transpose() * &r_inv * &s;
        let g = &b * &r_inv * b.transpose();
        let res = care_residual(&a_s, &g, &q_s, p);
        assert!(res.amax() < 1e-9 * p.amax().max(q.amax()), "residual {res}");
        assert!(law.relative_residual() < 1e-10);
        // K = R^-1 (S + B'P) and A - B K is Hurwitz.
        let k = &r_inv * (&s + b.transpose() * p);
        assert!(rel(law.gain(), &k) < 1e-12);
        let cl = &a - &b * law.gain();
        let eig = cl.complex_eigenvalues();
        assert!(eig.iter().all(|e| e.re < 0.0), "closed loop {eig}");
        assert!(p.clone().symmetric_eigen().eigenvalues.min() > 0.0);
    }
    // Per joint with Q = q I, R = r I: k_q = sqrt(q/r), k_qd = sqrt(q/r + 2 k_q).
    let law = ComputedTorqueLqr::from_design(&paper_design(), arm(CoriolisVariant::Exact)).unwrap();
    let kq = (100.0f64 / 0.02).sqrt();
    let kqd = (100.0 / 0.02 + 2.0 * kq).sqrt();
    assert!((law.gain()[(0, 2)] - kq).abs() < 1e-9 * kq);
    assert!((law.gain()[(1, 1)] - kqd).abs() < 1e-9 * kqd);
    assert!(law.gain()[(0, 1)].abs() < 1e-9 && law.gain()[(0, 3)].abs() < 1e-9);
}

/// Closed loop `[q, qd, thetahat]` of the two-link plant and a controller, fixed-step RK4.
struct Loop<'a> {
    plant: TwoLinkArm,
    ctrl: &'a mut dyn Controller,
    r: RefSample,
}

impl Loop<'_> {
    fn deriv(&mut self, x: &[f64], dx: &mut [f64]) {
        let p = self.ctrl.num_adapted();
        let (mut tau, mut dth) = ([0.0; 2], vec![0.0; p]);
        let input = ControlInput::new(&x[..2], &x[2..4], &self.r).with_thetahat(&x[4..]);
        self.ctrl
            .control(&input, ControlOutput::new(&mut tau, &mut dth))
            .unwrap();
        let mut qdd = [0.0; 2];
        assert!(
            self.plant
                .forward_dynamics(&x[..2], &x[2..4], &tau, &mut qdd)
                .is_ok()
        );
        dx[..2].copy_from_slice(&x[2..4]);
        dx[2..4].copy_from_slice(&qdd);
        dx[4..].copy_from_slice(&dth);
    }

    fn rk4(&mut self, x: &mut [f64], h: f64) {
        let d = x.len();
        let (mut k1, mut k2, mut k3, mut k4) =
            (vec![0.0; d], vec![0.0; d], vec![0.0; d], vec![0.0; d]);
        let mut y = vec![0.0; d];
        self.deriv(x, &mut k1);
        for i in 0..d {
            y[i] = x[i] + 0.5 * h * k1[i];
        }
        self.deriv(&y, &mut k2);
        for i in 0..d {
            y[i] = x[i] + 0.5 * h * k2[i];
        }
        self.deriv(&y, &mut k3);
        for i in 0..d {
            y[i] = x[i] + h * k3[i];
        }
        self.deriv(&y, &mut k4);
        for i in 0..d {
            x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
}

const Q0: [f64; 2] = [std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2];

/// Runs the Fig. 3 regulation task (q(0) = (pi/2, pi/2) to q_r = 0) for `t_end` seconds and
/// returns the final state, calling `each` after every step.
fn regulate(
    ctrl: &mut dyn Controller,
    thetahat0: &[f64],
    t_end: f64,
    mut each: impl FnMut(&[f64]),
) -> Vec<f64> {
    let mut lp = Loop {
        plant: arm(CoriolisVariant::Exact),
        ctrl,
        r: rest(&[0.0, 0.0]),
    };
    let mut x = vec![Q0[0], Q0[1], 0.0, 0.0];
    x.extend_from_slice(thetahat0);
    let h = 1e-3;
    for _ in 0..(t_end / h).round() as usize {
        lp.rk4(&mut x, h);
        each(&x);
    }
    x
}

#[test]
fn each_law_regulates_the_two_link_arm() {
    let d = paper_design();
    let model = || arm(CoriolisVariant::Exact);
    let mut pd = PdGravity::matched(&d, model(), &[0.0, 0.0]).unwrap();
    let x = regulate(&mut pd, &[], 10.0, |_| {});
    assert!(x[0].abs().max(x[1].abs()) < 1e-3, "PD + G: {x:?}");
    let mut lqr = ComputedTorqueLqr::from_design(&d, model()).unwrap();
    let x = regulate(&mut lqr, &[], 10.0, |_| {});
    assert!(x[0].abs().max(x[1].abs()) < 1e-3, "CT + LQR: {x:?}");
    let unknown = vec!["link2.m".to_string()];
    let gamma = gamma_matching(&d, &DMatrix::from_element(1, 1, 3.0)).unwrap();
    let mut sl = SlotineLi::matched(&d, model(), &[0.0, 0.0], &unknown, gamma).unwrap();
    let x = regulate(&mut sl, &[1.0], 10.0, |_| {});
    assert!(x[0].abs().max(x[1].abs()) < 1e-3, "Slotine-Li: {x:?}");
}

#[test]
fn slotine_li_lyapunov_function_does_not_increase_along_a_run() {
    let d = paper_design();
    let unknown = vec!["link2.m".to_string()];
    let gamma = gamma_matching(&d, &DMatrix::from_element(1, 1, 3.0)).unwrap();
    let mut sl = SlotineLi::matched(
        &d,
        arm(CoriolisVariant::Exact),
        &[0.0, 0.0],
        &unknown,
        gamma.clone(),
    )
    .unwrap();
    let mut probe = SlotineLi::matched(
        &d,
        arm(CoriolisVariant::Exact),
        &[0.0, 0.0],
        &unknown,
        gamma,
    )
    .unwrap();
    let mut plant = arm(CoriolisVariant::Exact);
    let truth = [plant.params()[1]];
    let r = rest(&[0.0, 0.0]);
    let mut v_of = |x: &[f64]| {
        slotine_li_v_and_rate(
            &mut probe,
            &mut plant,
            &x[..2],
            &x[2..4],
            &r,
            &x[4..],
            &truth,
        )
        .0
    };
    let v0 = v_of(&[Q0[0], Q0[1], 0.0, 0.0, 1.0]);
    let mut last = v0;
    let mut worst = 0.0f64;
    regulate(&mut sl, &[1.0], 2.0, |x| {
        let v = v_of(x);
        worst = worst.max(v - last);
        last = v;
    });
    assert!(worst <= 1e-9 * v0, "V increased by {worst} (V0 = {v0})");
    assert!(last < 0.5 * v0, "V(2 s) = {last}, V0 = {v0}");
}

#[test]
fn bad_gains_are_rejected_with_the_quantity_named() {
    let d = paper_design();
    let model = || arm(CoriolisVariant::Exact);
    let e = PdGravity::new(model(), DMatrix::zeros(3, 3), DMatrix::zeros(2, 2))
        .err()
        .unwrap();
    assert!(e.to_string().contains("K_p"), "{e}");
    let e = SlotineLi::new(
        model(),
        DMatrix::identity(2, 2),
        -DMatrix::identity(2, 2),
        &[] as &[&str],
        DMatrix::zeros(0, 0),
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains("K_D"), "{e}");
    let e = SlotineLi::new(
        model(),
        DMatrix::identity(2, 2),
        DMatrix::identity(2, 2),
        &["link2.m"],
        DMatrix::zeros(2, 2),
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains("Gamma"), "{e}");
    let e = SlotineLi::new(
        model(),
        DMatrix::identity(2, 2),
        DMatrix::identity(2, 2),
        &["link3.m"],
        DMatrix::identity(1, 1),
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains("link3.m"), "{e}");
    let e = ComputedTorqueLqr::new(
        model(),
        &DMatrix::identity(4, 4),
        &-DMatrix::identity(2, 2),
        None,
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains('R'), "{e}");
    let mut nonscalar = d.clone();
    nonscalar.scalar_t11 = None;
    assert!(gamma_matching(&nonscalar, &DMatrix::identity(1, 1)).is_err());
}

/// Allocations of `calls` evaluations of `c` at varying states, after one warm-up call.
fn allocations_of(c: &mut dyn Controller, rng: &mut Lcg64, calls: usize) -> usize {
    let n = c.dof();
    let p = c.num_adapted();
    let mut q = vec![0.0; n];
    let mut qd = vec![0.0; n];
    let mut r = RefSample::zeros(n);
    let th = vec![0.5; p];
    let (mut tau, mut dth) = (vec![0.0; n], vec![0.0; p]);
    assert!(
        c.control(
            &ControlInput::new(&q, &qd, &r).with_thetahat(&th),
            ControlOutput::new(&mut tau, &mut dth)
        )
        .is_ok()
    );
    let before = allocations();
    for _ in 0..calls {
        for i in 0..n {
            q[i] = rng.uniform(-1.0, 1.0);
            qd[i] = rng.uniform(-1.0, 1.0);
            r.q[i] = rng.uniform(-1.0, 1.0);
            r.qd[i] = rng.uniform(-1.0, 1.0);
            r.qdd[i] = rng.uniform(-1.0, 1.0);
        }
        assert!(
            c.control(
                &ControlInput::new(&q, &qd, &r).with_thetahat(&th),
                ControlOutput::new(&mut tau, &mut dth)
            )
            .is_ok()
        );
    }
    allocations() - before
}

#[test]
fn control_calls_do_not_allocate() {
    // The counter sees allocations at all.
    let b = allocations();
    std::hint::black_box(vec![1u8; 16]);
    assert!(allocations() > b);
    let mut rng = Lcg64::new(99);
    let d = paper_design();
    let unknown = vec!["link2.m".to_string()];
    let model = || arm(CoriolisVariant::Exact);
    let mut laws: Vec<(&str, Box<dyn Controller>)> = vec![
        (
            "PD+ two-link",
            Box::new(PdGravity::matched(&d, model(), &[0.0, 0.0]).unwrap()),
        ),
        (
            "CT + LQR two-link",
            Box::new(ComputedTorqueLqr::from_design(&d, model()).unwrap()),
        ),
        (
            "Slotine-Li two-link",
            Box::new(
                SlotineLi::matched(&d, model(), &[0.0, 0.0], &unknown, DMatrix::identity(1, 1))
                    .unwrap(),
            ),
        ),
    ];
    let urdf =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/panda_arm.urdf");
    let panda = || UrdfDynamics::from_urdf_file(&urdf).unwrap();
    let n = panda().dof();
    let mut qw = DMatrix::identity(2 * n, 2 * n) * 1000.0;
    qw.view_mut((0, 0), (n, n)).fill_diagonal(10.0);
    let pd = synthesize(&qw, &(DMatrix::identity(n, n) * 0.1), None).unwrap();
    let q0 = vec![0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    laws.push((
        "PD+ Panda",
        Box::new(PdGravity::matched(&pd, panda(), &q0).unwrap()),
    ));
    laws.push((
        "CT + LQR Panda",
        Box::new(ComputedTorqueLqr::from_design(&pd, panda()).unwrap()),
    ));
    laws.push((
        "Slotine-Li Panda",
        Box::new(
            SlotineLi::matched(
                &pd,
                panda(),
                &q0,
                &["panda_link7".to_string()],
                DMatrix::identity(10, 10),
            )
            .unwrap(),
        ),
    ));
    for (name, law) in &mut laws {
        let a = allocations_of(law.as_mut(), &mut rng, 50);
        assert_eq!(a, 0, "{name}: {a} allocations in 50 calls");
    }
}

#[test]
fn every_law_reports_a_wrong_slice_length_by_name() {
    let d = paper_design();
    let model = || arm(CoriolisVariant::Exact);
    let unknown = ["link2.m".to_string()];
    let mut laws: Vec<(&str, Box<dyn Controller>)> = vec![
        ("optimal", Box::new(OptimalLaw::new(&d, model()).unwrap())),
        (
            "adaptive",
            Box::new(AdaptiveLaw::new(&d, model(), &unknown, DMatrix::identity(1, 1)).unwrap()),
        ),
        (
            "PD+",
            Box::new(PdGravity::matched(&d, model(), &[0.0, 0.0]).unwrap()),
        ),
        (
            "CT + LQR",
            Box::new(ComputedTorqueLqr::from_design(&d, model()).unwrap()),
        ),
        (
            "Slotine-Li",
            Box::new(
                SlotineLi::matched(&d, model(), &[0.0, 0.0], &unknown, DMatrix::identity(1, 1))
                    .unwrap(),
            ),
        ),
    ];
    let (q, qd, r) = ([0.3, -0.2], [0.1, 0.0], rest(&[0.0, 0.0]));
    for (name, law) in laws.iter_mut() {
        let p = law.num_adapted();
        let th = vec![1.0; p];
        let length = |res: Result<(), CtrlError>| match res {
            Err(CtrlError::Length {
                name,
                expected,
                got,
            }) => (name, expected, got),
            other => panic!("expected a length error, got {other:?}"),
        };
        // A short q.
        let mut tau = [0.0; 2];
        let mut dth = vec![0.0; p];
        let res = law.control(
            &ControlInput::new(&q[..1], &qd, &r).with_thetahat(&th),
            ControlOutput::new(&mut tau, &mut dth),
        );
        assert_eq!(length(res), ("q", 2, 1), "{name}");
        // A long tau.
        let mut tau3 = [0.0; 3];
        let res = law.control(
            &ControlInput::new(&q, &qd, &r).with_thetahat(&th),
            ControlOutput::new(&mut tau3, &mut dth),
        );
        assert_eq!(length(res), ("tau", 2, 3), "{name}");
        // The right lengths evaluate.
        let res = law.control(
            &ControlInput::new(&q, &qd, &r).with_thetahat(&th),
            ControlOutput::new(&mut tau, &mut dth),
        );
        assert!(res.is_ok(), "{name}: {res:?}");
        assert!(tau.iter().all(|t| t.is_finite() && *t != 0.0), "{name}");
        if p > 0 {
            // A thetahat of the wrong length.
            let res = law.control(
                &ControlInput::new(&q, &qd, &r).with_thetahat(&[]),
                ControlOutput::new(&mut tau, &mut dth),
            );
            assert_eq!(length(res), ("thetahat", p, 0), "{name}");
        }
    }
}
