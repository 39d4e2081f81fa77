//! Scenario laws (the classical laws wired through `controller.law`), the perturbations
//! of sampled-data runs and the sweep engine.

use nalgebra::DMatrix;
use optctl_ctrl::baselines::slotine_li::gamma_matching;
use optctl_ctrl::{ComputedTorqueLqr, Controller, Monitor, PdGravity, SlotineLi};
use optctl_dyn::Dynamics;
use optctl_sim::perturb::{DisturbanceModel, Perturbation, SensorModel};
use optctl_sim::scenario::reference_at_start;
use optctl_sim::sweep::{Engine, Sweep, table};
use optctl_sim::{ClosedLoop, ControllerSpec, PAPER_FIG3, PAPER_FIG4, Scenario, simulate};
use std::path::Path;

fn short(text: &str, law: &str) -> Scenario {
    let mut s = Scenario::parse(text, "t").unwrap();
    s.duration = 0.5;
    let model = s.controller.model().cloned();
    s.controller = match law {
        "pd-plus" => ControllerSpec::PdPlus { model },
        "computed-torque-lqr" => ControllerSpec::ComputedTorqueLqr { model },
        "computed-torque-lqr-scaled" => ControllerSpec::ComputedTorqueLqrScaled { model },
        "slotine-li" => ControllerSpec::SlotineLi(s.controller.adaptive_spec().unwrap().clone()),
        _ => s.controller.clone(),
    };
    s
}

/// (J(t_end), q(t_end)) of the scenario's own closed loop and of one built by hand from
/// the same pieces with the law `hand`.
/// A law built by hand and its thetahat(0).
type HandLaw = (Box<dyn Controller>, Vec<f64>);

fn compare(s: &Scenario, hand: &dyn Fn(&Scenario) -> HandLaw) {
    let base = Path::new(".");
    let mut p = s.prepare(base, "t").unwrap();
    let a = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    let models = s.build_models(base).unwrap();
    let n = p.design.n;
    let (ctrl, th0) = hand(s);
    let p_adapt = th0.len();
    let ktheta = s
        .controller
        .adaptive_spec()
        .map(|a| a.k_theta.to_matrix(p_adapt, "k").unwrap());
    let theta_true = match s.controller.adaptive_spec() {
        Some(a) => {
            a.setup(
                models.controller.dynamics().as_ref(),
                models.plant.dynamics().as_ref(),
            )
            .unwrap()
            .theta_true
        }
        None => vec![],
    };
    let mut cl = ClosedLoop::new(
        models.plant.dynamics(),
        ctrl,
        s.reference.build(n, base).unwrap(),
        Monitor::new(&p.design, ktheta),
        theta_true,
        None,
    )
    .unwrap();
    let (q0, qd0) = s.initial.check(n).unwrap();
    let x0 = cl.initial_state(&q0, &qd0, &th0).unwrap();
    let b = simulate(&mut cl, &x0, &p.options, None).unwrap();
    assert_eq!(a.summary.j_final.to_bits(), b.summary.j_final.to_bits());
    assert_eq!(a.log.last().unwrap().q, b.log.last().unwrap().q);
    assert!(a.summary.j_final > 0.0);
}

fn q_lin(s: &Scenario) -> Vec<f64> {
    let mut r = s.reference.build(2, Path::new(".")).unwrap();
    reference_at_start(r.as_mut())
}

#[test]
fn each_classical_law_in_a_scenario_is_the_law_built_by_hand() {
    for law in [
        "pd-plus",
        "computed-torque-lqr",
        "computed-torque-lqr-scaled",
    ] {
        let s = short(PAPER_FIG3, law);
        compare(&s, &|s| {
            let models = s.build_models(Path::new(".")).unwrap();
            let d = s.weights.design(2, || DMatrix::zeros(2, 2), None).unwrap();
            let m = models.controller.dynamics();
            let q = q_lin(s);
            let c: Box<dyn Controller> = match law {
                "pd-plus" => Box::new(PdGravity::matched(&d, m, &q).unwrap()),
                "computed-torque-lqr" => Box::new(ComputedTorqueLqr::from_design(&d, m).unwrap()),
                _ => {
                    let mut mm = models.controller.dynamics();
                    let mut m0 = DMatrix::zeros(2, 2);
                    mm.mass_matrix(&q, &mut m0);
                    let rv = &m0 * &d.r * &m0;
                    Box::new(ComputedTorqueLqr::new(m, &d.q, &rv, None).unwrap())
                }
            };
            (c, vec![])
        });
    }
    let s = short(PAPER_FIG4, "slotine-li");
    compare(&s, &|s| {
        let models = s.build_models(Path::new(".")).unwrap();
        let d = s.weights.design(2, || DMatrix::zeros(2, 2), None).unwrap();
        let a = s.controller.adaptive_spec().unwrap();
        let k = a.k_theta.to_matrix(1, "k").unwrap();
        let g = gamma_matching(&d, &k).unwrap();
        let c =
            SlotineLi::matched(&d, models.controller.dynamics(), &q_lin(s), &a.unknown, g).unwrap();
        (Box::new(c), a.thetahat0.clone().unwrap())
    });
}

#[test]
fn the_law_names_parse_and_a_misspelt_one_is_refused() {
    for law in [
        "pd-plus",
        "computed-torque-lqr",
        "computed-torque-lqr-scaled",
    ] {
        let t = PAPER_FIG3.replace("law = \"optimal\"", &format!("law = \"{law}\""));
        assert_eq!(Scenario::parse(&t, "t").unwrap().controller.law_name(), law);
    }
    let t = PAPER_FIG3.replace("law = \"optimal\"", "law = \"pd-pluss\"");
    let e = Scenario::parse(&t, "t").unwrap_err().to_string();
    assert!(e.contains("pd-plus"), "{e}");
}

fn sensor(q_std: f64, quantum: f64, delay: usize) -> SensorModel {
    SensorModel {
        q_std: vec![q_std],
        qd_std: vec![],
        q_quantum: if quantum > 0.0 { vec![quantum] } else { vec![] },
        velocity_filter_hz: None,
        delay_steps: delay,
    }
}

#[test]
fn sensor_noise_has_the_requested_statistics_and_repeats_after_reset() {
    let mut p = Perturbation::new(1, 1e-3, sensor(0.01, 0.0, 0), None, (7, 0));
    let n = 40_000;
    let (mut s1, mut s2) = (0.0, 0.0);
    let (mut q, mut qd) = ([0.0], [0.0]);
    let mut first = Vec::new();
    for k in 0..n {
        p.measure(&[0.5], &[0.0], &mut q, &mut qd);
        if k < 5 {
            first.push(q[0]);
        }
        s1 += q[0] - 0.5;
        s2 += (q[0] - 0.5) * (q[0] - 0.5);
    }
    let mean = s1 / n as f64;
    let std = (s2 / n as f64 - mean * mean).sqrt();
    assert!(mean.abs() < 4.0 * 0.01 / (n as f64).sqrt(), "mean {mean}");
    assert!((std / 0.01 - 1.0).abs() < 0.02, "std {std}");
    p.reset();
    for v in first {
        p.measure(&[0.5], &[0.0], &mut q, &mut qd);
        assert_eq!(q[0], v);
    }
}

#[test]
fn a_delay_returns_the_measurement_of_d_samples_before() {
    let mut p = Perturbation::new(1, 1e-3, sensor(0.0, 0.0, 3), None, (0, 0));
    let (mut q, mut qd) = ([0.0], [0.0]);
    for k in 0usize..20 {
        p.measure(&[k as f64], &[-(k as f64)], &mut q, &mut qd);
        let want = k.saturating_sub(3) as f64;
        assert_eq!((q[0], qd[0]), (want, -want), "sample {k}");
    }
}

#[test]
fn quantized_positions_are_levels_and_differencing_recovers_the_velocity() {
    let quantum = 1e-3;
    let mut p = Perturbation::new(1, 1e-3, sensor(0.0, quantum, 0), None, (0, 0));
    let (mut q, mut qd) = ([0.0], [0.0]);
    let v = 0.37;
    let mut vsum = 0.0;
    let n = 2000;
    for k in 0..n {
        let t = k as f64 * 1e-3;
        p.measure(&[0.1234 + v * t], &[v], &mut q, &mut qd);
        let level = q[0] / quantum;
        assert!((level - level.round()).abs() < 1e-9);
        assert!((q[0] - 0.1234 - v * t).abs() <= quantum / 2.0 + 1e-12);
        if k > 0 {
            vsum += qd[0];
        }
    }
    // The differences telescope: their mean is the level change over the span.
    assert!((vsum / (n - 1) as f64 - v).abs() < quantum / ((n - 1) as f64 * 1e-3));
}

#[test]
fn a_constant_disturbance_is_in_the_torque_log_and_noise_needs_a_control_rate() {
    let base = PAPER_FIG3.to_string() + "\n";
    let with_rate = base.clone() + "control_rate = 200.0\n";
    let mut a = Scenario::parse(&with_rate, "t").unwrap();
    a.duration = 0.2;
    let mut b = a.clone();
    b.disturbance = Some(
        toml::from_str::<optctl_sim::scenario::DisturbanceSpec>(
            "type = \"constant\"\ntau = [1.5, -2.0]",
        )
        .unwrap(),
    );
    let run = |s: &Scenario| {
        let mut p = s.prepare(Path::new("."), "t").unwrap();
        simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap()
    };
    let (ra, rb) = (run(&a), run(&b));
    let d: Vec<f64> = rb.log[0]
        .tau
        .iter()
        .zip(&ra.log[0].tau)
        .map(|(x, y)| x - y)
        .collect();
    assert!(
        (d[0] - 1.5).abs() < 1e-9 && (d[1] + 2.0).abs() < 1e-9,
        "{d:?}"
    );
    assert_ne!(ra.summary.j_final, rb.summary.j_final);
    let mut c = Scenario::parse(PAPER_FIG3, "t").unwrap();
    c.noise = Some(toml::from_str("q_std = 0.001").unwrap());
    let e = c.prepare(Path::new("."), "t").unwrap_err().to_string();
    assert!(e.contains("noise") && e.contains("control_rate"), "{e}");
    let _ = DisturbanceModel::Constant(vec![0.0]);
}

fn sweep(extra: &str) -> Sweep {
    let text = format!(
        "seed = 3\nlaws = [\"optimal\", \"adaptive\"]\n{extra}\n[base]\n{}",
        PAPER_FIG4
            .replace("duration = 10.0", "duration = 1.0")
            .replace("[plant]", "[base.plant]")
            .replace("[controller]", "[base.controller]")
            .replace("[weights]", "[base.weights]")
            .replace("[reference]", "[base.reference]")
            .replace("[initial]", "[base.initial]")
            .replace("[integrator]", "[base.integrator]")
    );
    Sweep::parse(&text, "sweep.toml", Path::new(".")).unwrap()
}

#[test]
fn a_sweep_varies_the_plant_only_and_its_rows_do_not_depend_on_jobs_or_shards() {
    let sw = sweep(
        "[[vary]]\nkey = \"plant.m2\"\nvalues = [10.0, 12.0]\n[[vary]]\nkey = \"initial.q[0]\"\nvalues = [1.0, 1.5]",
    );
    let e = Engine::new(sw);
    assert_eq!(e.runs(), 4);
    let all = e.pairs((0, 1));
    let one = e.run(&all, 1, &|| {}).unwrap();
    let two = e.run(&all, 2, &|| {}).unwrap();
    let text = |rows: &[optctl_sim::sweep::RunRow]| table::lines(rows) + &table::trace_lines(rows);
    assert_eq!(text(&one), text(&two));
    let mut sharded = Vec::new();
    for i in 0..3 {
        sharded.extend(e.run(&e.pairs((i, 3)), 2, &|| {}).unwrap());
    }
    assert_eq!(text(&one), text(&sharded));
    assert!(one.iter().all(|r| r.reason.is_empty()), "{one:?}");
    // Run 2 = (m2 = 12, q0 = 1.0) under "optimal": the controller keeps m2 = 10.
    let mut s = Scenario::parse(PAPER_FIG4, "t").unwrap();
    s.duration = 1.0;
    s.initial.q = optctl_sim::PerJoint::Each(vec![1.0, std::f64::consts::FRAC_PI_2]);
    let c = "[controller]\nlaw = \"optimal\"\n[controller.model]\nmodel = \"paper-two-link\"\ncoriolis = \"paper\"\nm2 = 10.0";
    let tc: toml::Table = toml::from_str(c).unwrap();
    s.controller = tc["controller"].clone().try_into().unwrap();
    if let optctl_sim::ModelSpec::PaperTwoLink(p) = &mut s.plant {
        p.m2 = 12.0;
    }
    let mut p = s.prepare(Path::new("."), "t").unwrap();
    let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    let row = &one[4];
    assert_eq!((row.run, row.law.as_str()), (2, "optimal"));
    assert_eq!(row.metrics.j.to_bits(), r.summary.j_final.to_bits());
    assert_eq!(
        row.metrics.rms_tracking_error.to_bits(),
        r.summary.rms_tracking_error.to_bits()
    );
    assert_eq!(row.metrics.max_abs_tau, r.summary.max_abs_tau);
    // The adaptive law's estimate moves toward the plant's m2.
    assert!(one[5].metrics.thetahat_error < 11.0);
    assert!(row.metrics.thetahat_error.is_nan());
}

#[test]
fn a_diverging_or_invalid_run_is_a_row_with_its_reason() {
    let sw = sweep("[[vary]]\nkey = \"plant.m2\"\nvalues = [10.0, -1.0, 1e30]");
    let e = Engine::new(sw);
    let rows = e.run(&e.pairs((0, 1)), 2, &|| {}).unwrap();
    assert_eq!(rows.len(), 6);
    assert!(rows[0].reason.is_empty());
    assert!(rows[2].reason.contains("m2"), "{}", rows[2].reason);
    assert!(!rows[2].diverged && rows[2].metrics.j.is_nan());
    assert!(!rows[4].reason.is_empty(), "{:?}", rows[4]);
}

#[test]
fn latin_hypercube_puts_one_sample_in_each_stratum() {
    let sw = Sweep::parse(
        "sampling = \"latin-hypercube\"\nsamples = 50\nseed = 9\nbase = { }\n[[vary]]\nkey = \"a\"\nuniform = [2.0, 4.0]\n[[vary]]\nkey = \"b\"\nnormal = [0.0, 1.0]",
        "s",
        Path::new("."),
    )
    .unwrap();
    let d = optctl_sim::sweep::design::design(&sw);
    let mut strata = [0; 50];
    for row in &d {
        let a = row[0].as_float().unwrap();
        strata[((a - 2.0) / 2.0 * 50.0) as usize] += 1;
    }
    assert!(strata.iter().all(|&c| c == 1));
    let mean: f64 = d.iter().map(|r| r[1].as_float().unwrap()).sum::<f64>() / 50.0;
    assert!(mean.abs() < 0.1, "{mean}");
    let z = optctl_sim::sweep::design::inverse_normal_cdf(0.975);
    assert!((z - 1.959963984540054).abs() < 1e-8, "{z}");
}
