//! Reference trajectories: derivatives against central finite differences, boundary
//! conditions, and the reference model (4)'s stability check.

use nalgebra::DMatrix;
use optctl_ctrl::{RefSample, Reference, ReferenceModel, Trajectory, Waypoints};

fn fd_check(r: &mut dyn Reference, t0: f64, t1: f64) {
    let n = r.dof();
    let (mut a, mut b, mut c) = (
        RefSample::zeros(n),
        RefSample::zeros(n),
        RefSample::zeros(n),
    );
    let h = 1e-5;
    let mut t = t0;
    while t <= t1 {
        r.sample(t - h, &[], &mut a);
        r.sample(t, &[], &mut b);
        r.sample(t + h, &[], &mut c);
        for i in 0..n {
            let qd = (c.q[i] - a.q[i]) / (2.0 * h);
            let qdd = (c.qd[i] - a.qd[i]) / (2.0 * h);
            assert!(
                (qd - b.qd[i]).abs() < 1e-6 * (1.0 + b.qd[i].abs()),
                "t={t} qd {qd} vs {}",
                b.qd[i]
            );
            assert!(
                (qdd - b.qdd[i]).abs() < 1e-5 * (1.0 + b.qdd[i].abs()),
                "t={t} qdd {qdd} vs {}",
                b.qdd[i]
            );
        }
        t += 0.0737;
    }
}

#[test]
fn sine_and_quintic_derivatives_match_finite_differences() {
    let mut sine = Trajectory::Sine {
        offset: vec![0.1, -0.2],
        amplitude: vec![0.5, 0.3],
        freq_hz: vec![0.7, 1.3],
        phase: vec![0.0, 1.0],
    };
    sine.validate().unwrap();
    fd_check(&mut sine, 0.0, 3.0);
    let mut quintic = Trajectory::Quintic {
        q0: vec![0.0, 1.0],
        q1: vec![1.0, -1.0],
        t0: 0.5,
        t1: 2.5,
    };
    quintic.validate().unwrap();
    fd_check(&mut quintic, 0.6, 2.4);
    let mut s = RefSample::zeros(2);
    quintic.sample(2.5, &[], &mut s);
    assert_eq!(s.q, vec![1.0, -1.0]);
    assert_eq!(s.qd, vec![0.0, 0.0]);
    quintic.sample(1.5, &[], &mut s);
    assert!((s.q[0] - 0.5).abs() < 1e-15, "midpoint {}", s.q[0]);
}

#[test]
fn waypoint_spline_interpolates_is_smooth_and_rests_at_the_ends() {
    let csv = "t,q1,q2\n# a comment\n0,0,1\n1,1,0.5\n2.5,0.2,-0.3\n4,0.5,0\n";
    let mut w = Waypoints::from_csv(csv, "test.csv").unwrap();
    let mut s = RefSample::zeros(2);
    for (t, q) in [
        (0.0, [0.0, 1.0]),
        (1.0, [1.0, 0.5]),
        (2.5, [0.2, -0.3]),
        (4.0, [0.5, 0.0]),
    ] {
        w.sample(t, &[], &mut s);
        assert!(
            (s.q[0] - q[0]).abs() < 1e-12 && (s.q[1] - q[1]).abs() < 1e-12,
            "t={t}: {:?}",
            s.q
        );
    }
    w.sample(0.0, &[], &mut s);
    assert_eq!(s.qd, vec![0.0, 0.0]);
    // qd continuous at an interior knot (C2 spline): compare just left and right.
    let (mut l, mut r) = (RefSample::zeros(2), RefSample::zeros(2));
    w.sample(1.0 - 1e-9, &[], &mut l);
    w.sample(1.0 + 1e-9, &[], &mut r);
    assert!((l.qd[0] - r.qd[0]).abs() < 1e-6 && (l.qdd[0] - r.qdd[0]).abs() < 1e-5);
    fd_check(&mut w, 0.05, 3.9);
    // Clamped start: the slope just after t0 tends to zero.
    w.sample(1e-7, &[], &mut s);
    assert!(s.qd[0].abs() < 1e-5);
}

#[test]
fn waypoint_errors_name_the_file_and_line() {
    let e = Waypoints::from_csv("0,0\n1,abc\n", "path.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("path.csv:2") && e.contains("abc"), "{e}");
    let e = Waypoints::from_csv("0,0\n0,1\n", "p.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("increase strictly"), "{e}");
    let e = Waypoints::from_csv("0,0,1\n1,1\n", "p.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("row 1") && e.contains("expected 2"), "{e}");
}

#[test]
fn reference_model_follows_eq_4_and_rejects_unstable_gains() {
    let step = Trajectory::Step {
        t_step: 0.0,
        before: vec![0.0],
        after: vec![1.0],
    };
    let m = |kd: f64, kp: f64| {
        ReferenceModel::new(
            DMatrix::from_element(1, 1, kd),
            DMatrix::from_element(1, 1, kp),
            DMatrix::from_element(1, 1, kp),
            Box::new(step.clone()),
            vec![0.0],
            vec![0.0],
        )
    };
    let e = m(-1.0, 4.0).err().unwrap().to_string();
    assert!(e.contains("not stable") && e.contains("eigenvalue"), "{e}");
    // Critically damped: q_r(t) = 1 - (1 + 2t) e^{-2t} for K_d = 4, K_p = 4.
    let mut rm = m(4.0, 4.0).unwrap();
    assert_eq!(rm.state_dim(), 2);
    let mut x = vec![0.0; 2];
    rm.initial_state(&mut x);
    let h = 1e-3;
    let mut dx = vec![0.0; 2];
    let mut k = [[0.0; 2]; 4];
    let mut t = 0.0;
    for _ in 0..2000 {
        // RK4 on the reference model's own state.
        let mut tmp = x.clone();
        rm.state_derivative(t, &tmp, &mut dx);
        k[0] = [dx[0], dx[1]];
        for (s, c) in [(1usize, 0.5), (2, 0.5), (3, 1.0)] {
            tmp = vec![x[0] + c * h * k[s - 1][0], x[1] + c * h * k[s - 1][1]];
            rm.state_derivative(t + c * h, &tmp, &mut dx);
            k[s] = [dx[0], dx[1]];
        }
        for i in 0..2 {
            x[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
        }
        t += h;
    }
    let exact = 1.0 - (1.0 + 2.0 * t) * (-2.0 * t).exp();
    assert!((x[0] - exact).abs() < 1e-10, "{} vs {exact}", x[0]);
    let mut s = RefSample::zeros(1);
    rm.sample(t, &x, &mut s);
    assert!((s.qdd[0] - (4.0 - 4.0 * x[1] - 4.0 * x[0])).abs() < 1e-12);
}
