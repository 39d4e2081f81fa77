//! Radau IIA and the automatic method choice: order of convergence on a linear problem
//! with a known solution, the stiff Van der Pol oscillator against its published reference,
//! the stiff SO-100 hold under `method = "auto"` against a tight-tolerance Dormand-Prince
//! run, and the fixed-step RK4 log times.

use std::path::Path;

use optctl_sim::{
    AdaptiveMethod, Dopri5, Integrator, OdeSystem, PAPER_FIG3, Radau5, Scenario, SimError,
    SimResult, Tolerances, simulate,
};

fn fixtures() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))
}

/// x' = A x with A = [[-1, 10], [-10, -1]]: x(t) = e^-t (cos 10t, -sin 10t) from (1, 0).
struct Spiral;

impl OdeSystem for Spiral {
    fn dim(&self) -> usize {
        2
    }
    fn deriv(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), SimError> {
        dx[0] = -x[0] + 10.0 * x[1];
        dx[1] = -10.0 * x[0] - x[1];
        Ok(())
    }
}

fn spiral_exact(t: f64) -> [f64; 2] {
    let e = (-t).exp();
    [e * (10.0 * t).cos(), -e * (10.0 * t).sin()]
}

fn tight() -> Tolerances {
    Tolerances {
        rtol: 1e-14,
        atol: 1e-14,
        ..Tolerances::default()
    }
}

#[test]
fn radau5_converges_with_order_five() {
    let mut errs = Vec::new();
    for steps in [20usize, 40, 80] {
        let h = 1.0 / steps as f64;
        let mut r = Radau5::new(2, tight());
        let mut y = [1.0, 0.0];
        for k in 0..steps {
            r.fixed_step(&mut Spiral, k as f64 * h, h, &mut y).unwrap();
        }
        let ex = spiral_exact(1.0);
        errs.push(((y[0] - ex[0]).powi(2) + (y[1] - ex[1]).powi(2)).sqrt());
    }
    for w in errs.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            (4.6..5.6).contains(&order),
            "order {order}, errors {errs:?}"
        );
    }
}

#[test]
fn radau5_dense_output_is_the_collocation_polynomial() {
    // At both ends of a step it meets the step's values; inside it is accurate to the
    // stage order 3 (error O(h^4)): halving h divides the midpoint error by about 16.
    let mut mid = Vec::new();
    for h in [0.04, 0.02] {
        let mut r = Radau5::new(2, tight());
        let mut y = [1.0, 0.0];
        r.fixed_step(&mut Spiral, 0.0, h, &mut y).unwrap();
        let mut out = [0.0; 2];
        r.interpolate(0.0, &mut out);
        assert!(
            (out[0] - 1.0).abs() < 1e-13 && out[1].abs() < 1e-13,
            "{out:?}"
        );
        r.interpolate(h, &mut out);
        assert_eq!(out, y);
        r.interpolate(0.5 * h, &mut out);
        let ex = spiral_exact(0.5 * h);
        mid.push((out[0] - ex[0]).abs().max((out[1] - ex[1]).abs()));
    }
    let order = (mid[0] / mid[1]).log2();
    assert!((3.6..4.6).contains(&order), "midpoint errors {mid:?}");
}

/// Van der Pol in Hairer's scaling: y1' = y2, eps y2' = (1 - y1^2) y2 - y1, eps = 1e-6
/// (mu = 1000 with time scaled by mu), y(0) = (2, 0).
struct VanDerPol;

impl OdeSystem for VanDerPol {
    fn dim(&self) -> usize {
        2
    }
    fn deriv(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), SimError> {
        dy[0] = y[1];
        dy[1] = ((1.0 - y[0] * y[0]) * y[1] - y[0]) / 1e-6;
        Ok(())
    }
}

#[test]
fn radau5_solves_stiff_van_der_pol() {
    // Reference y(2) of the Test Set for IVP Solvers (Mazzia & Magherini, problem VDPOL,
    // eps = 1e-6): (1.706167732170483, -0.8928097010247975).
    let tol = Tolerances {
        rtol: 1e-10,
        atol: 1e-10,
        h_max: 1.0,
        ..Tolerances::default()
    };
    let mut r = Radau5::new(2, tol);
    let (mut t, mut y) = (0.0, [2.0, 0.0]);
    while t < 2.0 {
        r.adaptive_step(&mut VanDerPol, &mut t, &mut y, 2.0)
            .unwrap();
    }
    assert_eq!(t, 2.0);
    let e1 = (y[0] - 1.706_167_732_170_483).abs() / 1.706_167_732_170_483;
    let e2 = (y[1] + 0.892_809_701_024_797_5).abs() / 0.892_809_701_024_797_5;
    assert!(
        e1 < 1e-6 && e2 < 1e-6,
        "y = {y:?}, relative errors {e1:e} {e2:e}, {:?}",
        r.stats
    );
    // Stiff: an explicit method needs tens of thousands of steps, Radau IIA a few hundred.
    assert!(r.stats.accepted < 3000, "{:?}", r.stats);
}

#[test]
fn auto_switches_on_the_stiff_oscillator_and_not_on_a_mild_one() {
    let tol = Tolerances {
        rtol: 1e-8,
        atol: 1e-8,
        h_max: 1e3,
        ..Tolerances::default()
    };
    let mut a = optctl_sim::auto::Auto::new(2, tol);
    let (mut t, mut y) = (0.0, [2.0, 0.0]);
    while t < 100.0 {
        a.adaptive_step(&mut VanDerPol, &mut t, &mut y, 100.0)
            .unwrap();
    }
    assert!(
        a.switched_at.is_some_and(|ts| ts < 1.0),
        "{:?}",
        a.switched_at
    );
    // The spiral is not stiff: auto is Dormand-Prince step for step.
    let mut a = optctl_sim::auto::Auto::new(2, tol);
    let mut d = Dopri5::new(2, tol);
    let (mut ta, mut ya, mut td, mut yd) = (0.0, [1.0, 0.0], 0.0, [1.0, 0.0]);
    while ta < 5.0 {
        a.adaptive_step(&mut Spiral, &mut ta, &mut ya, 5.0).unwrap();
        d.adaptive_step(&mut Spiral, &mut td, &mut yd, 5.0).unwrap();
        assert_eq!((ta, ya), (td, yd));
    }
    assert_eq!(a.switched_at, None);
}

fn so100(method: &str, rtol: Option<f64>) -> SimResult {
    let mut s = Scenario::from_file(fixtures().join("so100-hold.toml")).unwrap();
    s.integrator.method = serde_json::from_value(serde_json::json!(method)).unwrap();
    s.integrator.rtol = rtol.or(s.integrator.rtol);
    s.integrator.atol = rtol.map(|r| 1e-3 * r).or(s.integrator.atol);
    let mut p = s.prepare(fixtures(), "so100-hold.toml").unwrap();
    simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap()
}

#[test]
fn auto_integrates_the_stiff_so100_hold_in_few_steps() {
    let r = so100("auto", None);
    let s = &r.summary;
    assert_eq!(s.integrator.method, "auto");
    let ts = s.integrator.switched_at.expect("the SO-100 hold is stiff");
    assert!(ts < 0.1, "switched at {ts}");
    assert!(s.integrator.steps_radau5 > 0);
    assert_eq!(
        s.integrator.steps_dopri5 + s.integrator.steps_radau5,
        s.steps_accepted
    );
    assert!(s.steps_accepted <= 5000, "{} steps", s.steps_accepted);
    // The reference: Dormand-Prince at rtol = 1e-12, atol = 1e-15 (tools in
    // fixtures/so100-hold-dopri5.json, written by scripts/so100_reference.sh).
    let text = std::fs::read_to_string(fixtures().join("so100-hold-dopri5.json")).unwrap();
    let reference: serde_json::Value = serde_json::from_str(&text).unwrap();
    let rows = reference["rows"].as_array().unwrap();
    assert_eq!(rows.len(), r.log.len());
    let mut worst = 0.0f64;
    for (row, refrow) in r.log.iter().zip(rows) {
        // (serde_json reads decimals to within an ulp, not always exactly)
        assert!((row.t - refrow["t"].as_f64().unwrap()).abs() < 1e-12);
        for (key, vals) in [("q", &row.q), ("qd", &row.qd)] {
            for (v, rv) in vals.iter().zip(refrow[key].as_array().unwrap()) {
                worst = worst.max((v - rv.as_f64().unwrap()).abs());
            }
        }
    }
    assert!(
        worst < 1e-6,
        "largest deviation from the reference {worst:e}"
    );
}

#[test]
fn auto_is_dopri5_on_the_non_stiff_paper_example() {
    let mut s = Scenario::parse(PAPER_FIG3, "fig3").unwrap();
    s.duration = 2.0;
    let mut p = s.prepare(Path::new("."), "fig3").unwrap();
    let d = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    let tol = p.options.integrator.tolerances().unwrap();
    p.options.integrator = Integrator::Auto(tol);
    let a = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    assert_eq!(a.summary.integrator.switched_at, None);
    assert_eq!(a.summary.integrator.steps_radau5, 0);
    assert_eq!(d.summary.integrator.method, "dopri5");
    assert_eq!(a.stats, d.stats);
    assert_eq!(a.log, d.log);
}

#[test]
fn radau5_closed_loop_matches_dopri5_under_sampled_data_control() {
    // Zero-order hold at 200 Hz: Radau IIA restarts at each sample like Dormand-Prince.
    let mut s = Scenario::parse(PAPER_FIG3, "fig3").unwrap();
    s.duration = 1.0;
    s.integrator.control_rate = Some(200.0);
    let mut p = s.prepare(Path::new("."), "fig3").unwrap();
    let d = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    let tol = p.options.integrator.tolerances().unwrap();
    p.options.integrator = Integrator::Radau5(tol);
    let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    assert_eq!(r.summary.integrator.method, "radau5");
    assert_eq!(r.log.len(), d.log.len());
    let worst = d
        .log
        .iter()
        .zip(&r.log)
        .flat_map(|(a, b)| a.q.iter().zip(&b.q).map(|(x, y)| (x - y).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-7, "deviation {worst:e}");
}

#[test]
fn rk4_log_times_do_not_drift() {
    // h = 0.1 ms, 10 s, 100 Hz log: rows at exactly k / 100 s for k = 0..=1000, each the
    // state after exactly 100 k steps (compared with stepping by hand).
    let mut s = Scenario::parse(PAPER_FIG3, "fig3").unwrap();
    s.integrator.method = serde_json::from_value(serde_json::json!("rk4")).unwrap();
    s.integrator.h = Some(1e-4);
    (s.integrator.rtol, s.integrator.atol) = (None, None);
    let mut p = s.prepare(Path::new("."), "fig3").unwrap();
    let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    assert_eq!(r.log.len(), 1001);
    assert_eq!(r.log.last().unwrap().t, 10.0);
    let mut rk4 = optctl_sim::Rk4::new(p.x0.len());
    let mut x = p.x0.clone();
    let n = 2;
    for (k, row) in r.log.iter().enumerate() {
        assert_eq!(row.t, k as f64 * 0.01, "row {k}");
        assert_eq!(&row.q[..], &x[..n], "row {k}");
        if k < 1000 {
            for i in 0..100 {
                let step = 100 * k + i;
                rk4.step(&mut p.closed_loop, step as f64 * 1e-4, 1e-4, &mut x)
                    .unwrap();
            }
        }
    }
}

#[test]
fn auto_integrates_the_stiff_xarm7_hold_in_few_steps() {
    // Dormand-Prince alone takes about 1.1e5 steps for these 5 s.
    let s = Scenario::from_file(fixtures().join("xarm7-hold.toml")).unwrap();
    let mut p = s.prepare(fixtures(), "xarm7-hold.toml").unwrap();
    assert_eq!(p.options.integrator.key(), "auto");
    let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    assert!(r.summary.integrator.switched_at.is_some());
    assert!(r.summary.steps_accepted <= 5000, "{:?}", r.stats);
    assert_eq!(r.log.len(), 501);
}
