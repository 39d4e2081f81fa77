//! The rotor armature as adapted parameters (`<joint>.armature` in `controller.unknown`):
//! a Panda plant with armature 0.05..0.2 controlled by the adaptive law (48)-(49) on a
//! model without armature: V_X (50) non-increasing (Theorem 3), the loop tracks its sine
//! better than the optimal law on the same wrong model, and the plant's true armature is
//! the `true` value of each `thetahat` entry; one armature alone is accepted, a misspelt
//! one refused naming the candidates; Slotine-Li adapts the same names; a sweep over
//! `plant.armature` changes the plant only.

use std::path::{Path, PathBuf};

use optctl_sim::sweep::{Engine, Sweep};
use optctl_sim::{Scenario, simulate};

fn fixtures() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))
}

const ARMATURE: [f64; 7] = [0.2, 0.18, 0.15, 0.12, 0.1, 0.08, 0.05];

fn all_armatures() -> String {
    let names: Vec<String> = (1..=7)
        .map(|j| format!("\"panda_joint{j}.armature\""))
        .collect();
    names.join(", ")
}

/// Panda tracking a sine with the plant's armature `ARMATURE`; the controller's model
/// has none. `LAW` is the `[controller]` section's body.
fn scenario_text(law: &str) -> String {
    format!(
        r#"name = "panda-armature"
duration = 2.0
log_rate = 200.0

[plant]
model = "urdf"
urdf = "panda_arm.urdf"
armature = {ARMATURE:?}

[controller]
{law}

[controller.model]
armature = 0.0

[weights]
Q = [10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 10.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0, 1000.0]
R = 0.1

[reference]
type = "sine"
offset = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
amplitude = [0.4, 0.3, 0.4, 0.3, 0.5, 0.4, 0.5]
freq_hz = [0.5, 0.4, 0.6, 0.5, 0.7, 0.6, 0.8]

[initial]
q = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]

[integrator]
method = "dopri5"
rtol = 1e-8
atol = 1e-10
"#
    )
}

fn parse(text: &str) -> Scenario {
    Scenario::parse(text, "armature.toml").unwrap()
}

/// max |q - q_r| over the joints and the samples with t >= t0.
fn max_error_after(log: &[optctl_sim::LogRow], t0: f64) -> f64 {
    log.iter()
        .filter(|r| r.t >= t0)
        .flat_map(|r| r.q.iter().zip(&r.q_r).map(|(a, b)| (a - b).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn adapted_armature_obeys_theorem_3_and_tracks() {
    let law = format!(
        "law = \"adaptive\"\nunknown = [{}]\nk_theta = 0.02",
        all_armatures()
    );
    let mut p = parse(&scenario_text(&law))
        .prepare(fixtures(), "t")
        .unwrap();
    let info = p.run_info();
    let names: Vec<String> = (1..=7)
        .map(|j| format!("panda_joint{j}.armature"))
        .collect();
    assert_eq!(info.theta_names, names);
    let truth: Vec<Option<f64>> = ARMATURE.iter().map(|a| Some(*a)).collect();
    assert_eq!(info.theta_true, truth);
    let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    let log = &r.log;
    let vx0 = log[0].v_x;
    // V_X(0) holds 1/2 theta~' K_theta theta~ with theta~ = 0 - a (thetahat(0) = the
    // controller model's zeros).
    let prior: f64 = ARMATURE.iter().map(|a| 0.5 * 0.02 * a * a).sum();
    assert!(vx0 >= prior, "V_X(0) = {vx0} < {prior}");
    assert!(
        log.windows(2).all(|w| w[1].v_x <= w[0].v_x + 1e-9 * vx0),
        "V_X increased"
    );
    assert!(
        r.summary.max_dvx_dt <= 1e-9 * vx0,
        "max dV_X/dt {}",
        r.summary.max_dvx_dt
    );
    // The estimates left zero and the summary names them with the plant's values.
    let fin = r.summary.thetahat_final.clone().unwrap();
    // The sine excites every joint: the estimates reach the plant's armature (within 5 %
    // after 2 s).
    for (k, (f, a)) in fin.iter().zip(ARMATURE).enumerate() {
        assert!((f - a).abs() < 0.05 * a, "joint {k}: {f} vs {a}");
    }
    let json = info.summary_json(&r.summary);
    for (k, entry) in json["thetahat"].as_array().unwrap().iter().enumerate() {
        assert_eq!(entry["name"], names[k].as_str());
        assert_eq!(entry["true"].as_f64(), Some(ARMATURE[k]));
        assert_eq!(entry["final"].as_f64(), Some(fin[k]));
    }
    // Tracking: the adaptive loop ends closer to the reference than the optimal law on
    // the same model without armature.
    let adaptive = max_error_after(log, 1.5);
    let mut fixed = parse(&scenario_text("law = \"optimal\""))
        .prepare(fixtures(), "t")
        .unwrap();
    let rf = simulate(&mut fixed.closed_loop, &fixed.x0, &fixed.options, None).unwrap();
    let optimal = max_error_after(&rf.log, 1.5);
    eprintln!("max |q - q_r| for t >= 1.5 s: adaptive {adaptive:e}, optimal {optimal:e}");
    assert!(
        adaptive < 0.5 * optimal,
        "adaptive {adaptive} vs optimal {optimal}"
    );
    assert!(adaptive < 1e-3, "adaptive {adaptive}");
}

#[test]
fn one_armature_is_an_unknown_and_a_misspelt_one_is_refused() {
    let law = "law = \"adaptive\"\nunknown = [\"panda_joint1.armature\"]\nk_theta = 0.1";
    let mut s = parse(&scenario_text(law));
    s.duration = 0.2;
    let mut p = s.prepare(fixtures(), "t").unwrap();
    assert_eq!(p.run_info().theta_names, ["panda_joint1.armature"]);
    assert_eq!(p.run_info().theta_true, [Some(0.2)]);
    let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    assert!(r.summary.thetahat_final.unwrap()[0] != 0.0);
    let bad = law.replace("joint1.armature", "joint1.armatur");
    let e = parse(&scenario_text(&bad))
        .prepare(fixtures(), "t")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("controller.unknown") && e.contains("panda_joint1.armature"),
        "{e}"
    );
    // A body name still means its ten inertial parameters only.
    let body =
        "law = \"adaptive\"\nunknown = [\"panda_link7\", \"panda_joint7.armature\"]\nk_theta = 1.0";
    let p = parse(&scenario_text(body))
        .prepare(fixtures(), "t")
        .unwrap();
    let names = p.run_info().theta_names;
    assert_eq!(names.len(), 11);
    assert_eq!(names[10], "panda_joint7.armature");
    assert!(names[..10].iter().all(|n| n.starts_with("panda_link7.")));
}

#[test]
fn slotine_li_adapts_the_armature_too() {
    let law = format!(
        "law = \"slotine-li\"\nunknown = [{}]\nk_theta = 0.02",
        all_armatures()
    );
    let mut s = parse(&scenario_text(&law));
    s.duration = 1.0;
    let mut p = s.prepare(fixtures(), "t").unwrap();
    assert_eq!(p.run_info().theta_names.len(), 7);
    let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None).unwrap();
    let fin = r.summary.thetahat_final.unwrap();
    assert!(fin.iter().all(|x| x.is_finite()) && fin.iter().any(|x| x.abs() > 1e-3));
    assert!(max_error_after(&r.log, 0.5) < 5e-2);
}

#[test]
fn a_sweep_over_plant_armature_changes_the_plant_only() {
    let dir: PathBuf = std::env::temp_dir().join(format!("optctl-armature-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(
        fixtures().join("panda_arm.urdf"),
        dir.join("panda_arm.urdf"),
    )
    .unwrap();
    let law = "law = \"adaptive\"\nunknown = [\"panda_joint2.armature\"]\nk_theta = 0.1";
    let base = scenario_text(law).replace("[controller.model]\narmature = 0.0\n", "");
    std::fs::write(dir.join("base.toml"), base).unwrap();
    let text = "base = \"base.toml\"\nlaws = [\"adaptive\"]\n\
        [[vary]]\nkey = \"plant.armature\"\nvalues = [0.0, 0.3]\n";
    let e = Engine::new(Sweep::parse(text, "sweep.toml", &dir).unwrap());
    assert_eq!(e.runs(), 2);
    let mut truths = Vec::new();
    for r in 0..2 {
        let s = e.scenario(r, 0).unwrap();
        let (optctl_sim::ModelSpec::Urdf(plant), Some(optctl_sim::ModelSpec::Urdf(c))) =
            (&s.plant, s.controller.model())
        else {
            panic!("URDF plant and controller model expected");
        };
        assert!(plant.armature.is_some());
        // The controller keeps the base plant's armature (the base's ARMATURE).
        assert_eq!(format!("{:?}", c.armature), base_armature());
        let p = s.prepare(&dir, "sweep").unwrap();
        truths.push(p.run_info().theta_true[0].unwrap());
    }
    truths.sort_by(f64::total_cmp);
    assert_eq!(truths, [0.0, 0.3]);
    let _ = std::fs::remove_dir_all(dir);
}

/// The base scenario's plant armature as parsed, as text.
fn base_armature() -> String {
    let Some(optctl_sim::ModelSpec::Urdf(p)) =
        Some(parse(&scenario_text("law = \"optimal\"")).plant)
    else {
        unreachable!()
    };
    format!("{:?}", p.armature)
}
