//! The stability diagnosis and the limit checks: the designed loop's linearization
//! against its closed form, the unstable 1 kHz fixtures, designed-weight runs whose
//! measured rates match the design, and the limit checks on a run that breaks them.

use std::path::Path;

use optctl_sim::diagnosis::{RunContext, Stability, after_run, analyze};
use optctl_sim::{Scenario, SimResult, simulate};

fn fixtures() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))
}

struct Run {
    stability: Stability,
    result: SimResult,
    after: Vec<optctl_sim::Warning>,
}

fn run(text: &str, simulate_it: bool) -> (Stability, Option<Run>) {
    let s = Scenario::parse(text, "test.toml").unwrap();
    let models = s.build_models(fixtures()).unwrap();
    let mut p = s.prepare_with(&models, fixtures(), "test.toml").unwrap();
    let ctx = RunContext::new(&s, &models, &p);
    let st = analyze(&p.closed_loop, &p.x0, p.options.t_end, &ctx).unwrap();
    if !simulate_it {
        return (st, None);
    }
    let result = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    let after = after_run(&ctx, &result.log);
    (
        st.clone(),
        Some(Run {
            stability: st,
            result,
            after,
        }),
    )
}

fn designed(urdf: &str, q: &[f64], offset: f64, amp: f64, lz: f64, extra: &str) -> String {
    let list = |v: &[f64]| format!("{v:?}");
    let q0: Vec<f64> = q.iter().map(|x| x + offset).collect();
    format!(
        "duration = 4.0\nlog_rate = 200.0\n[plant]\nmodel = \"urdf\"\nurdf = \"{urdf}\"\n\
         [weights]\ndesign = {{ lambda_q = 2.0, lambda_z = {lz:?} }}\n\
         [reference]\ntype = \"sine\"\noffset = {}\namplitude = {}\nfreq_hz = {}\n\
         [initial]\nq = {}\nqd = {}\n{extra}",
        list(q),
        list(&vec![amp; q.len()]),
        list(&vec![0.25; q.len()]),
        list(&q0),
        list(&vec![amp * 2.0 * std::f64::consts::PI * 0.25; q.len()]),
    )
}

const PANDA_Q: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

#[test]
fn designed_loop_linearizes_to_its_two_rates_and_zoh_bound() {
    let text = designed(
        "panda_arm.urdf",
        &PANDA_Q,
        0.0,
        0.0,
        8.0,
        "[integrator]\ncontrol_rate = 20.0\n",
    );
    let (st, _) = run(&text, false);
    let mut re: Vec<f64> = st.initial.eigenvalues.iter().map(|e| -e.0).collect();
    re.sort_by(f64::total_cmp);
    for (k, r) in re.iter().enumerate() {
        let want = if k < 7 { 2.0 } else { 8.0 };
        assert!(
            (r - want).abs() < 1e-4 * want,
            "rate {k}: {r} vs {want} ({re:?})"
        );
    }
    let h = st.initial.max_period.unwrap();
    let bound = 2.0 / (2.0 + 8.0);
    // With gravity the held G(q_k) misses dG/dq over the period: the bound moves a little.
    assert!(
        (h - bound).abs() < 0.2 * bound,
        "largest stable period {h} vs {bound}"
    );
    // Without gravity the loop at rest is the feedback-linearized double integrator of
    // docs/math.md section 8, whose ZOH bound is exactly 2 / (lambda_q + lambda_z).
    let text0 = text.replace(
        "urdf = \"panda_arm.urdf\"\n",
        "urdf = \"panda_arm.urdf\"\ngravity = [0.0, 0.0, 0.0]\n",
    );
    let (st0, _) = run(&text0, false);
    let h0 = st0.initial.max_period.unwrap();
    assert!(
        (h0 - bound).abs() < 1e-3 * bound,
        "without gravity: {h0} vs {bound}"
    );
    // At 20 Hz (period 0.05 s < 0.2 s) the sampled loop is stable: no warning.
    assert!(
        st.initial.radius.unwrap() < 1.0 && st.warnings.is_empty(),
        "{:?}",
        st.warnings
    );
}

#[test]
fn unstable_1khz_fixtures_warn_with_the_largest_stable_period() {
    for f in ["z1-waypoints-1khz.toml", "so100-hold-1khz.toml"] {
        let text = std::fs::read_to_string(fixtures().join(f)).unwrap();
        let (st, _) = run(&text, false);
        let w = st
            .warnings
            .iter()
            .find(|w| w.kind == "sampled_data_unstable")
            .unwrap_or_else(|| panic!("{f}: {:?}", st.warnings));
        let h = [st.initial.max_period, st.worst.max_period]
            .into_iter()
            .flatten()
            .fold(f64::INFINITY, f64::min);
        assert!(h > 0.0 && h < 1e-3, "{f}: largest stable period {h}");
        assert!(st.worst.radius.unwrap() > 1.0, "{f}");
        assert!(
            w.message.contains("largest stable control period is") && w.message.contains("raise R"),
            "{}",
            w.message
        );
        eprintln!(
            "{f}: h_max = {h:e} s, radius {:?}; {}",
            st.worst.radius, w.message
        );
    }
}

/// Decay rate of `f` between two log times.
fn rate(r: &SimResult, f: &dyn Fn(&optctl_sim::LogRow) -> f64, t1: f64, t2: f64) -> f64 {
    let at = |t: f64| {
        r.log
            .iter()
            .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
            .unwrap()
    };
    let (a, b) = (at(t1), at(t2));
    (f(a) / f(b)).ln() / (b.t - a.t)
}

#[test]
fn designed_runs_show_the_designed_rates_and_no_warning() {
    let cases: [(&str, Vec<f64>); 3] = [
        ("panda_arm.urdf", PANDA_Q.to_vec()),
        ("ur5_robot.urdf", vec![0.0, -1.2, 1.2, -1.5, -1.5, 0.0]),
        ("corpus/so100.urdf", vec![0.0, 1.0, -1.0, 0.0, 0.0, 0.5]),
    ];
    for (urdf, q) in cases {
        let text = designed(urdf, &q, 0.1, 0.1, 10.0, "");
        let (_, r) = run(&text, true);
        let r = r.unwrap();
        let n = q.len();
        let err = |row: &optctl_sim::LogRow| -> f64 {
            (0..n)
                .map(|i| (row.q[i] - row.q_r[i]).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        // z1 = qd~ + lambda_q q~ (T11 = I, T12 = lambda_q I).
        let z1 = |row: &optctl_sim::LogRow| -> f64 {
            let rq = &row.q_r;
            let t = row.t;
            let qd_r: Vec<f64> = (0..n)
                .map(|_| {
                    0.1 * 2.0
                        * std::f64::consts::PI
                        * 0.25
                        * (2.0 * std::f64::consts::PI * 0.25 * t).cos()
                })
                .collect();
            (0..n)
                .map(|i| ((row.qd[i] - qd_r[i]) + 2.0 * (row.q[i] - rq[i])).powi(2))
                .sum::<f64>()
                .sqrt()
        };
        let lq = rate(&r.result, &err, 1.5, 3.5);
        let lz = rate(&r.result, &z1, 0.0, 0.15);
        eprintln!(
            "{urdf}: lambda_q {lq:.4} (design 2), lambda_z near q(0) {lz:.4} (design 10), rms {:.3e}",
            r.result.summary.rms_tracking_error
        );
        assert!(
            (lq - 2.0).abs() < 0.2 * 2.0,
            "{urdf}: lambda_q measured {lq}"
        );
        assert!(
            (lz - 10.0).abs() < 0.2 * 10.0,
            "{urdf}: lambda_z measured {lz}"
        );
        // Tracking the sine afterwards: the error is down by e^{-lambda_q t} at the end.
        let (first, last) = (err(&r.result.log[0]), err(r.result.log.last().unwrap()));
        assert!(
            last < 1e-3 * first,
            "{urdf}: error {first} at t = 0, {last} at the end"
        );
        assert!(
            r.after.is_empty() && r.stability.warnings.is_empty(),
            "{urdf}: {:?} {:?}",
            r.after,
            r.stability.warnings
        );
    }
}

#[test]
fn limit_checks_name_the_joint_with_count_first_time_and_worst_value() {
    // The Panda held far outside joint 4's range [-3.0718, -0.0698] at q4 = 0.5, with a
    // fast reference: position, velocity and effort limits are all left.
    let text = "duration = 1.0\n[plant]\nmodel = \"urdf\"\nurdf = \"panda_arm.urdf\"\n\
        [weights]\nQ = [10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0]\nR = 0.1\n\
        [reference]\ntype = \"sine\"\noffset = [0.0, 0.0, 0.0, 0.5, 0.0, 1.571, 0.0]\namplitude = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0]\nfreq_hz = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\n\
        [initial]\nq = [0.0, 0.0, 0.0, 0.5, 0.0, 1.571, 0.0]\nqd = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 12.566370614359172]\n";
    let (_, r) = run(text, true);
    let r = r.unwrap();
    let pos = r
        .after
        .iter()
        .find(|w| w.kind == "position_limit" && w.joint.as_deref() == Some("panda_joint4"))
        .expect("position");
    assert_eq!(pos.t, Some(0.0));
    assert!(
        pos.message.contains("at 101 of 101 log samples") && pos.message.contains("worst q = 0.5"),
        "{}",
        pos.message
    );
    let vel = r
        .after
        .iter()
        .find(|w| w.kind == "velocity_limit")
        .expect("velocity");
    assert_eq!(vel.joint.as_deref(), Some("panda_joint7"));
    // |qd7| = 4 pi |cos| > 2.61 (the URDF limit) from t = 0.
    assert_eq!(vel.t, Some(0.0));
    let worst: f64 = r
        .result
        .log
        .iter()
        .map(|x| x.qd[6].abs())
        .fold(0.0, f64::max);
    assert!(
        vel.message.contains(&format!("{worst}")) || vel.message.contains(&format!("-{worst}")),
        "{} vs {worst}",
        vel.message
    );
    assert!(r.after.iter().all(|w| w.kind != "torque_clipping"));
}

#[test]
fn weights_take_either_design_or_q_and_r() {
    let base = designed("panda_arm.urdf", &PANDA_Q, 0.0, 0.0, 10.0, "");
    let both = base.replace("[weights]\n", "[weights]\nR = 0.1\n");
    let s = Scenario::parse(&both, "both.toml").unwrap();
    let e = s.prepare(fixtures(), "both.toml").unwrap_err().to_string();
    assert!(
        e.contains("weights.design") && e.contains("either design or Q and R"),
        "{e}"
    );
    let neither = base.replace(
        "design = { lambda_q = 2.0, lambda_z = 10.0 }\n",
        "R = 0.1\n",
    );
    let s = Scenario::parse(&neither, "neither.toml").unwrap();
    let e = s
        .prepare(fixtures(), "neither.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("weights.Q") && e.contains("missing"), "{e}");
    // The designed weights: T11 = I exactly, T12 = lambda_q I.
    let s = Scenario::parse(&base, "d.toml").unwrap();
    let p = s.prepare(fixtures(), "d.toml").unwrap();
    assert_eq!(p.design.scalar_t11, Some(1.0));
    assert!((p.design.t12[(3, 3)] - 2.0).abs() < 1e-12 && p.design.t12[(3, 2)].abs() < 1e-12);
}

/// A start off the reference is linearized at zero tracking error: the paper's two-link arm
/// with the exact model, from rest at q(0) = (0.5, 1) towards q_r = 0. V (28) decreases
/// between every pair of log samples (Theorem 2: the loop is stable), and the linearization
/// at q(0) agrees (every eigenvalue in the left half plane, no warning). Linearized at the
/// start itself, 0.5 and 1 rad off the reference, it had an eigenvalue 0.47 > 0.
#[test]
fn a_start_off_the_reference_is_linearized_at_zero_tracking_error() {
    let text = "duration = 3.0\nlog_rate = 50.0\n[plant]\nmodel = \"paper-two-link\"\n\
        [controller]\nlaw = \"optimal\"\n[weights]\nQ = 100.0\nR = 0.02\n\
        [initial]\nq = [0.5, 1.0]\n";
    let (st, r) = run(text, true);
    let r = r.unwrap();
    let log = &r.result.log;
    assert!(log.len() > 100);
    assert!(log.windows(2).all(|w| w[1].v < w[0].v), "V not decreasing");
    assert!(log[0].v > 100.0 * log.last().unwrap().v);
    assert!(st.initial.max_real() < 0.0, "{:?}", st.initial.eigenvalues);
    assert!(st.warnings.is_empty(), "{:?}", st.warnings);
    assert!(r.after.is_empty(), "{:?}", r.after);
}
