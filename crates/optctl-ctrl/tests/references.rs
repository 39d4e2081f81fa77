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
    assert!(
        e.contains("p.csv:2") && e.contains("2 columns, line 1 has 3"),
        "{e}"
    );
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

/// Position, velocity and acceleration of a reference at `t`.
fn at(r: &mut dyn Reference, t: f64) -> RefSample {
    let mut s = RefSample::zeros(r.dof());
    r.sample(t, &[], &mut s);
    s
}

#[test]
fn waypoint_spline_starts_and_ends_with_zero_velocity_and_acceleration() {
    let csv = "t,q1,q2\n0,0,1\n1,1,0.5\n2.5,0.2,-0.3\n4,0.5,0\n";
    let mut w = Waypoints::from_csv(csv, "test.csv").unwrap();
    let h = 1e-5;
    for (t_end, inside) in [(0.0, 1.0), (4.0, -1.0)] {
        for eps in [1e-2, 1e-3, 1e-4] {
            let t = t_end + inside * eps;
            let s = at(&mut w, t);
            // Finite differences of the position (independent of the analytic qd, qdd).
            let (a, c) = (at(&mut w, t - h), at(&mut w, t + h));
            for i in 0..2 {
                let qd_fd = (c.q[i] - a.q[i]) / (2.0 * h);
                let qdd_fd = (c.q[i] - 2.0 * s.q[i] + a.q[i]) / (h * h);
                // At rest with zero acceleration: qd = O(eps^2), qdd = O(eps), with the
                // jerk bounded by C = 200 rad/s^3 here (a cubic's qdd tends to s_0 != 0).
                let c_jerk = 200.0;
                assert!(qd_fd.abs() < c_jerk * eps * eps, "t={t} qd {qd_fd}");
                assert!(qdd_fd.abs() < c_jerk * eps + 1e-3, "t={t} qdd {qdd_fd}");
                assert!(s.qdd[i].abs() < c_jerk * eps, "t={t} qdd {}", s.qdd[i]);
                assert!((qd_fd - s.qd[i]).abs() < 1e-8, "t={t}");
            }
        }
        // No jump at the end: the held value has qdd = 0 and the spline tends to it.
        let outside = at(&mut w, t_end - inside * 0.1);
        assert_eq!(outside.qdd, vec![0.0, 0.0]);
    }
    // C2 through the interior knots: q, qd, qdd agree just left and right.
    for tk in [1.0, 2.5] {
        let (l, r) = (at(&mut w, tk - 1e-9), at(&mut w, tk + 1e-9));
        for i in 0..2 {
            assert!((l.q[i] - r.q[i]).abs() < 1e-8);
            assert!((l.qd[i] - r.qd[i]).abs() < 1e-7, "qd at {tk}");
            assert!((l.qdd[i] - r.qdd[i]).abs() < 1e-6, "qdd at {tk}");
        }
    }
    fd_check(&mut w, 0.01, 3.99);
}

#[test]
fn waypoint_interior_segments_are_the_clamped_cubic_spline() {
    // Five equally spaced waypoints of y = t^3 - 6 t^2 + 9 t on [0, 4], h = 1: the clamped
    // cubic spline's knot moments s_k solve the tridiagonal system by hand below; the
    // middle segment [1, 3] keeps them, so qdd there is linear between s_1 and s_2.
    let y = |t: f64| t * t * t - 6.0 * t * t + 9.0 * t;
    let csv: String = (0..5).map(|k| format!("{k},{}\n", y(k as f64))).collect();
    let mut w = Waypoints::from_csv(&csv, "cubic.csv").unwrap();
    // Clamped cubic spline moments for h = 1 (rows: s0/3 + s1/6 = y1 - y0, ...).
    let yk: Vec<f64> = (0..5).map(|k| y(k as f64)).collect();
    let mut a = nalgebra::DMatrix::<f64>::zeros(5, 5);
    let mut b = nalgebra::DVector::<f64>::zeros(5);
    a[(0, 0)] = 1.0 / 3.0;
    a[(0, 1)] = 1.0 / 6.0;
    b[0] = yk[1] - yk[0];
    for k in 1..4 {
        a[(k, k - 1)] = 1.0 / 6.0;
        a[(k, k)] = 2.0 / 3.0;
        a[(k, k + 1)] = 1.0 / 6.0;
        b[k] = yk[k + 1] - 2.0 * yk[k] + yk[k - 1];
    }
    a[(4, 3)] = 1.0 / 6.0;
    a[(4, 4)] = 1.0 / 3.0;
    b[4] = -(yk[4] - yk[3]);
    let s = a.lu().solve(&b).unwrap();
    for (t, k) in [(1.25, 1), (1.5, 1), (2.75, 2)] {
        let u = t - k as f64;
        let expect = (1.0 - u) * s[k] + u * s[k + 1];
        let got = at(&mut w, t).qdd[0];
        assert!((got - expect).abs() < 1e-9, "t={t}: {got} vs {expect}");
    }
}

#[test]
fn waypoint_csv_separator_is_detected_semicolon_and_tab() {
    let comma = Waypoints::from_csv("t,q1,q2\n0,0,1\n1,0.5,0\n2,1,2\n", "c.csv").unwrap();
    for (text, what) in [
        ("t;q1;q2\n0;0;1\n1;0.5;0\n2;1;2\n", "semicolon with header"),
        ("0;0;1\n1;0.5;0\n2;1;2\n", "semicolon without header"),
        ("t\tq1\tq2\n0\t0\t1\n1\t0.5\t0\n2\t1\t2\n", "tab"),
    ] {
        let w = Waypoints::from_csv(text, "s.csv").unwrap_or_else(|e| panic!("{what}: {e}"));
        assert_eq!(w, comma, "{what}");
    }
    // The first row of a semicolon file is data, not a header: three waypoints, and
    // the start is the first row's position.
    let mut w = Waypoints::from_csv("0;0.25;1\n1;0.5;0\n", "s.csv").unwrap();
    assert_eq!(at(&mut w, 0.0).q, vec![0.25, 1.0]);
}

#[test]
fn waypoint_csv_with_decimal_commas_or_mixed_separators_is_refused_naming_the_line() {
    let e = Waypoints::from_csv("t;q1\n0;0,5\n1;1\n", "eu.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("eu.csv:2") && e.contains("'0,5'") && e.contains("decimals with '.'"),
        "{e}"
    );
    let e = Waypoints::from_csv("0;0;1\n1,0.5,0\n", "mixed.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("mixed.csv:2") && e.contains("separator ';'"),
        "{e}"
    );
    let e = Waypoints::from_csv("t,q1\n0,0,1\n1,0.5,0\n", "hdr.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("hdr.csv:1") && e.contains("header has 2 columns"),
        "{e}"
    );
    let e = Waypoints::from_csv("0,0,1\n1,0.5\n", "w.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("w.csv:2") && e.contains("2 columns, line 1 has 3"),
        "{e}"
    );
}
