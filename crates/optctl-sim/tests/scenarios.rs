//! Scenario files end to end: the Panda adaptive scenario (Theorem 3 on a 7-DoF URDF),
//! sampled-data mode, torque limits and scenario errors.

use std::path::Path;

use optctl_sim::{ControllerSpec, PAPER_FIG3, Scenario, SimResult, simulate};

fn fixtures() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))
}

fn run(mut s: Scenario, duration: f64) -> SimResult {
    s.duration = duration;
    let mut p = s.prepare(fixtures(), "test").unwrap();
    simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap()
}

#[test]
fn panda_adaptive_tracking_obeys_theorem_3() {
    let s = Scenario::from_file(fixtures().join("panda-sine-payload.toml")).unwrap();
    let r = run(s, 3.0);
    let log = &r.log;
    let vx0 = log[0].v_x;
    // V_X (50) never increases and dV_X/dt = -L(x~, u*) <= 0 (eq 51).
    assert!(
        log.windows(2).all(|w| w[1].v_x <= w[0].v_x + 1e-9 * vx0),
        "V_X increased"
    );
    assert!(
        r.summary.max_dvx_dt <= 1e-9 * vx0,
        "max dV_X/dt {}",
        r.summary.max_dvx_dt
    );
    let e51 = log
        .iter()
        .map(|row| (row.dvx_dt + row.l_star).abs())
        .fold(0.0, f64::max);
    assert!(e51 < 1e-6 * vx0, "dV_X/dt + L = {e51}");
    // Tracking error shrinks: the last second's error is far below the first's.
    let err = |row: &optctl_sim::LogRow| {
        row.q
            .iter()
            .zip(&row.q_r)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let early = log
        .iter()
        .filter(|row| row.t <= 0.5)
        .map(err)
        .fold(0.0, f64::max);
    let late = log
        .iter()
        .filter(|row| row.t >= 2.0)
        .map(err)
        .fold(0.0, f64::max);
    assert!(
        late < 0.2 * early,
        "tracking error early {early}, late {late}"
    );
    // The bound (46): the integral of L(x~, u*) stays below V_X(0).
    assert!(r.summary.j_star_final <= vx0);
}

#[test]
fn sampled_data_mode_approaches_continuous_control() {
    let cont = run(Scenario::parse(PAPER_FIG3, "fig3").unwrap(), 2.0);
    let mut s = Scenario::parse(PAPER_FIG3, "fig3").unwrap();
    let mut dev = Vec::new();
    for rate in [200.0, 2000.0] {
        s.integrator.control_rate = Some(rate);
        let zoh = run(s.clone(), 2.0);
        let d = cont
            .log
            .iter()
            .zip(&zoh.log)
            .map(|(a, b)| (a.q[0] - b.q[0]).abs().max((a.q[1] - b.q[1]).abs()))
            .fold(0.0, f64::max);
        dev.push(d);
    }
    // Zero-order hold error is first order in the period.
    assert!(
        dev[0] > 3.0 * dev[1] && dev[1] < 1e-3,
        "deviation at 200 Hz {}, 2 kHz {}",
        dev[0],
        dev[1]
    );
}

#[test]
fn torque_limits_clip_and_are_counted() {
    let text = std::fs::read_to_string(fixtures().join("panda-sine-payload.toml")).unwrap();
    let mut s = Scenario::parse(&text, "panda").unwrap();
    // The optimal law on the controller's (1 kg payload) model.
    s.controller = ControllerSpec::Optimal {
        model: s.controller.model().cloned(),
    };
    s.integrator.torque_limits = true;
    // Start far from the reference so the law asks for more than the Panda's 12 N m wrist limit.
    let (mut q0, _) = s.initial.check(7).unwrap();
    q0[6] += 1.5;
    s.initial.q = optctl_sim::PerJoint::Each(q0);
    s.duration = 0.5;
    let mut p = s.prepare(fixtures(), "panda").unwrap();
    let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    let (hits, excess) = p.closed_loop.torque_limit_report();
    assert!(hits > 0 && excess > 0.0, "no clipping: {hits}, {excess}");
    assert!(
        r.log.iter().all(|row| row.tau[6].abs() <= 12.0 + 1e-12),
        "limit exceeded"
    );
    assert_eq!(r.summary.torque_limit_hits, hits);
}

#[test]
fn scenario_errors_name_the_key() {
    let bad = PAPER_FIG3.replace("log_rate", "log_rat");
    let e = Scenario::parse(&bad, "f.toml").unwrap_err().to_string();
    assert!(
        e.contains("f.toml") && e.contains("log_rat") && e.contains("did you mean `log_rate`"),
        "{e}"
    );
    let bad = PAPER_FIG3.replace(
        "law = \"optimal\"",
        "law = \"adaptive\"\nunknown = [\"link2.mass\"]\nk_theta = 3.0",
    );
    let s = Scenario::parse(&bad, "f.toml").unwrap();
    let e = s.prepare(fixtures(), "f.toml").err().unwrap().to_string();
    assert!(
        e.contains("link2.mass") && e.contains("did you mean"),
        "{e}"
    );
    let bad = PAPER_FIG3
        .replace("R = 0.02", "R = [[0.02, 0.0], [0.0, 0.05]]")
        .replace(
            "law = \"optimal\"",
            "law = \"adaptive\"\nunknown = [\"link2.m\"]\nk_theta = 3.0",
        );
    let e = Scenario::parse(&bad, "f.toml")
        .unwrap()
        .prepare(fixtures(), "f.toml")
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("t11 I") && e.contains("R = t11^2 Q11^-1"), "{e}");
    let bad = PAPER_FIG3.replace("q = [1.5707963267948966, 1.5707963267948966]", "q = [1.0]");
    let e = Scenario::parse(&bad, "f.toml")
        .unwrap()
        .prepare(fixtures(), "f.toml")
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("initial.q") && e.contains("2 joints"), "{e}");
}

/// Absurd but valid numbers whose derived quantities overflow are scenario errors naming
/// the key, found before the run (not a diverged run).
#[test]
fn overflowing_gravity_is_a_scenario_error() {
    let panda = std::fs::read_to_string(fixtures().join("panda-sine-payload.toml")).unwrap();
    let with_gravity = |g: &str| {
        panda.replace(
            "payload = [{ body = \"panda_link7\", mass = 2.0",
            &format!(
                "gravity = [0.0, 0.0, -{g}]\npayload = [{{ body = \"panda_link7\", mass = 2.0"
            ),
        )
    };
    // 1e308: G(q0) is NaN (inf - inf); 1e200: G(q0) is finite but its square, the cost
    // rate, is not.
    for g in ["1e308", "1e200"] {
        let s = Scenario::parse(&with_gravity(g), "g.toml").unwrap();
        match s.prepare(fixtures(), "g.toml") {
            Err(e @ optctl_sim::SimError::Scenario { .. }) => {
                let msg = e.to_string();
                assert!(
                    msg.contains("g.toml")
                        && msg.contains("plant.gravity")
                        && msg.contains("overflows"),
                    "{g}: {msg}"
                );
            }
            other => panic!("{g}: expected a scenario error, got {other:?}"),
        }
    }
    // A large but representable gravity is a valid scenario.
    let s = Scenario::parse(&with_gravity("1e100"), "g.toml").unwrap();
    assert!(s.prepare(fixtures(), "g.toml").is_ok());
}

/// Prepared runs move between threads; the shared models are cloned, not re-read.
#[test]
fn prepared_runs_are_send_and_share_their_models() {
    fn assert_send<T: Send>() {}
    assert_send::<optctl_sim::Prepared>();
    assert_send::<optctl_sim::Models>();
    let s = Scenario::from_file(fixtures().join("panda-sine-payload.toml")).unwrap();
    let models = s.build_models(fixtures()).unwrap();
    let (a, b) = (
        models.plant.urdf_model().unwrap(),
        models.controller.urdf_model().unwrap(),
    );
    // Plant (2 kg) and controller model (1 kg) differ in the payload only.
    assert_eq!(a.inertia(6).mass, b.inertia(6).mass + 1.0);
    let shared = models.clone();
    assert!(std::sync::Arc::ptr_eq(
        shared.plant.urdf_model().unwrap(),
        models.plant.urdf_model().unwrap()
    ));
    // Two runs prepared from the same models give the same numbers as a fresh prepare.
    let mut s = s;
    s.duration = 0.05;
    let run = |p: &mut optctl_sim::Prepared| {
        simulate(&mut p.closed_loop, &p.x0, &p.options, None)
            .unwrap()
            .summary
    };
    let mut fresh = s.prepare(fixtures(), "panda").unwrap();
    let mut injected = s.prepare_with(&shared, fixtures(), "panda").unwrap();
    assert_eq!(run(&mut fresh), run(&mut injected));
    let dbg = format!("{injected:?}");
    assert!(
        dbg.contains("panda-sine-payload") && dbg.contains("adaptive: true"),
        "{dbg}"
    );
}

/// summary.json reads back into the same Summary (non-finite numbers as NaN).
#[test]
fn summary_reads_back() {
    let mut s = Scenario::parse(PAPER_FIG3, "fig3").unwrap();
    s.duration = 0.1;
    let r = run(s, 0.1);
    let text = serde_json::to_string(&r.summary).unwrap();
    let back: optctl_sim::Summary = serde_json::from_str(&text).unwrap();
    // serde_json's default float parser may be one ulp off: compare numbers to 1e-15.
    let (a, b) = (
        serde_json::to_value(&back).unwrap(),
        serde_json::to_value(&r.summary).unwrap(),
    );
    let (a, b) = (a.as_object().unwrap(), b.as_object().unwrap());
    assert_eq!(a.len(), b.len());
    for (key, x) in a {
        match (x.as_f64(), b[key].as_f64()) {
            (Some(x), Some(y)) => assert!((x - y).abs() <= 1e-15 * y.abs(), "{key}: {x} vs {y}"),
            _ => assert_eq!(x, &b[key], "{key}"),
        }
    }
    assert_eq!(back.steps_accepted, r.summary.steps_accepted);
    let nan = text.replace(
        &format!("\"V0\":{}", serde_json::to_string(&r.summary.v0).unwrap()),
        "\"V0\":null",
    );
    let back: optctl_sim::Summary = serde_json::from_str(&nan).unwrap();
    assert!(back.v0.is_nan() && back.j_final == r.summary.j_final);
}

/// Section kinds are checked by serde: an unknown Coriolis variant or reference type is a
/// parse error naming the table and the valid kinds, a misspelt kind gets a suggestion.
#[test]
fn unknown_kinds_are_parse_errors() {
    let bad = PAPER_FIG3.replace("coriolis = \"paper\"", "coriolis = \"exakt\"");
    let e = Scenario::parse(&bad, "f.toml").unwrap_err().to_string();
    assert!(
        e.contains("plant") && e.contains("exakt") && e.contains("did you mean `exact`"),
        "{e}"
    );
    let bad = PAPER_FIG3.replace("type = \"hold\"", "type = \"sinus\"");
    let e = Scenario::parse(&bad, "f.toml").unwrap_err().to_string();
    assert!(
        e.contains("reference") && e.contains("sinus") && e.contains("quintic"),
        "{e}"
    );
    let bad = PAPER_FIG3.replace("q = [0.0, 0.0]\n", "q = [0.0, 0.0]\nafter = [1.0, 1.0]\n");
    let e = Scenario::parse(&bad, "f.toml").unwrap_err().to_string();
    assert!(
        e.contains("reference") && e.contains("unknown field `after`"),
        "{e}"
    );
    // Absent tags take their defaults.
    let s = Scenario::parse(&PAPER_FIG3.replace("type = \"hold\"\n", ""), "f.toml").unwrap();
    assert_eq!(
        s.reference,
        optctl_sim::ReferenceSpec::Hold {
            q: Some(optctl_sim::PerJoint::Each(vec![0.0, 0.0]))
        }
    );
    let s = Scenario::parse(&PAPER_FIG3.replace("law = \"optimal\"\n", ""), "f.toml").unwrap();
    assert_eq!(s.controller, ControllerSpec::default());
}
