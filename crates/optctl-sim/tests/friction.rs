//! Joint friction (`friction = "urdf"`, [`optctl_sim::friction`]) and rotor armature in
//! scenarios: the energy balance of a free-swinging damped plant (a coupled mimic joint
//! included) against the work of the URDF damping written here, the closed-form rest
//! angle of a Coulomb-only pendulum, exact compensation by the controller's model, the
//! sweep keys `plant.friction` / `plant.coulomb_velocity`, and the scenario errors.

use std::path::{Path, PathBuf};

use optctl_dyn::algorithms::{AllTerms, AllTermsInput};
use optctl_dyn::{Dynamics, Model, UrdfDynamics};
use optctl_sim::friction::{Friction, WithFriction};
use optctl_sim::sweep::{Engine, Sweep};
use optctl_sim::{AdaptiveMethod, Dopri5, OdeSystem, Scenario, SimError, Tolerances, simulate};

/// A link of mass `m` with its centre of mass at `com` and a small diagonal inertia.
fn link(name: &str, m: f64, com: &str) -> String {
    format!(
        r#"<link name="{name}"><inertial><origin xyz="{com}"/><mass value="{m}"/>
        <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>"#
    )
}

/// A revolute joint about `axis` with `<dynamics damping friction>`.
fn joint(name: &str, parent: &str, child: &str, xyz: &str, axis: &str, d: f64, f: f64) -> String {
    format!(
        r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>
        <origin xyz="{xyz}"/><axis xyz="{axis}"/><limit effort="100" lower="-10" upper="10" velocity="10"/>
        <dynamics damping="{d}" friction="{f}"/></joint>"#
    )
}

/// Three links about y; j3 mimics j2 with multiplier 0.5 (coupled: two coordinates).
/// Damping d1, d2, d3 = 0.3, 0.2, 0.4; no Coulomb friction.
fn damped_chain() -> String {
    format!(
        r#"<robot name="damped">{}{}{}{}{}{}<joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
        <origin xyz="0 0 -0.4"/><axis xyz="0 1 0"/><limit effort="100" lower="-10" upper="10" velocity="10"/>
        <dynamics damping="0.4" friction="0"/><mimic joint="j2" multiplier="0.5"/></joint></robot>"#,
        r#"<link name="base"/>"#,
        link("l1", 1.0, "0 0 -0.25"),
        link("l2", 0.8, "0 0 -0.2"),
        link("l3", 0.5, "0 0 -0.15"),
        joint("j1", "base", "l1", "0 0 0", "0 1 0", 0.3, 0.0),
        joint("j2", "l1", "l2", "0 0 -0.5", "0 1 0", 0.2, 0.0),
    )
}

/// Free swing (tau = 0) of a plant with friction through the closed loop's one-pass
/// terms; the last state is the work `W` of the damping, `W' = sum_j d_j w_j^2` with the
/// joint rates `w = (qd1, qd2, 0.5 qd2)` of the URDF above.
struct FreeSwing {
    plant: WithFriction<UrdfDynamics>,
    terms: AllTerms,
    zero: Vec<f64>,
}

impl OdeSystem for FreeSwing {
    fn dim(&self) -> usize {
        5
    }
    fn deriv(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), SimError> {
        let (q, qd) = (&x[0..2], &x[2..4]);
        let input = AllTermsInput {
            q,
            qd,
            tau: &self.zero,
            z: &self.zero,
        };
        self.plant
            .all_terms(&input, &mut self.terms)
            .map_err(|_| SimError::SingularInertia { t: 0.0 })?;
        dx[0..2].copy_from_slice(qd);
        dx[2..4].copy_from_slice(&self.terms.qdd);
        let w = [qd[0], qd[1], 0.5 * qd[1]];
        dx[4] = 0.3 * w[0] * w[0] + 0.2 * w[1] * w[1] + 0.4 * w[2] * w[2];
        Ok(())
    }
}

#[test]
fn a_damped_free_swing_loses_exactly_the_work_of_the_damping() {
    let model = Model::from_urdf_str(&damped_chain()).unwrap();
    assert_eq!(model.dof(), 2, "j3 is coupled to j2");
    let friction = Friction::from_model(&model, 0.01);
    let mut energy = UrdfDynamics::new(model.clone());
    let mut sys = FreeSwing {
        plant: WithFriction::new(UrdfDynamics::new(model.clone()), friction),
        terms: AllTerms::for_model(&model),
        zero: vec![0.0; 2],
    };
    let tol = Tolerances {
        rtol: 1e-11,
        atol: 1e-13,
        ..Tolerances::default()
    };
    let mut dp = Dopri5::new(5, tol);
    let mut x = [1.2, -0.8, 0.5, 2.0, 0.0];
    let mut e =
        |x: &[f64]| energy.kinetic_energy(&x[..2], &x[2..4]) + energy.potential_energy(&x[..2]);
    let e0 = e(&x);
    let (mut t, mut worst) = (0.0, 0.0f64);
    while t < 6.0 {
        dp.adaptive_step(&mut sys, &mut t, &mut x, 6.0).unwrap();
        // E(t) + W(t) = E(0): d/dt (kinetic + potential) = -qd' tau_f.
        worst = worst.max((e(&x) + x[4] - e0).abs());
    }
    let scale = x[4];
    assert!(
        scale > 1.0,
        "the damping removed {scale} J: too little to test"
    );
    assert!(
        worst < 1e-8 * scale,
        "energy balance off by {worst:e} (W = {scale})"
    );
    // Without the mimic joint's damping in coordinate 2 the balance would not hold.
    assert!(x[4] > 0.0);
}

/// One joint about z with gravity along z (no gravity torque): inertia 0.5 kg m^2 about
/// the axis, Coulomb friction f = 0.25 N m, no damping.
fn coulomb_wheel() -> Model {
    let xml = format!(
        r#"<robot name="wheel"><link name="base"/><link name="disc"><inertial><mass value="1"/>
        <inertia ixx="0.3" iyy="0.3" izz="0.5" ixy="0" ixz="0" iyz="0"/></inertial></link>{}</robot>"#,
        joint("spin", "base", "disc", "0 0 0", "0 0 1", 0.0, 0.25)
    );
    Model::from_urdf_str(&xml).unwrap()
}

struct Coast(WithFriction<UrdfDynamics>);

impl OdeSystem for Coast {
    fn dim(&self) -> usize {
        2
    }
    fn deriv(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), SimError> {
        let mut qdd = [0.0];
        self.0
            .forward_dynamics(&x[..1], &x[1..], &[0.0], &mut qdd)
            .unwrap();
        dx[0] = x[1];
        dx[1] = qdd[0];
        Ok(())
    }
}

#[test]
fn a_coulomb_only_pendulum_comes_to_rest_at_the_predicted_angle() {
    let (inertia, f, w0) = (0.5, 0.25, 2.0);
    for vc in [0.01, 0.05] {
        let model = coulomb_wheel();
        let mut sys = Coast(WithFriction::new(
            UrdfDynamics::new(model.clone()),
            Friction::from_model(&model, vc),
        ));
        let tol = Tolerances {
            rtol: 1e-11,
            atol: 1e-13,
            ..Tolerances::default()
        };
        let mut dp = Dopri5::new(2, tol);
        let (mut t, mut x) = (0.0, [0.0, w0]);
        // Pure Coulomb stops at t* = I w0 / f = 4 s; the smoothed sign then decays with the
        // time constant I vc / f <= 0.1 s.
        while t < 8.0 {
            dp.adaptive_step(&mut sys, &mut t, &mut x, 8.0).unwrap();
        }
        // I w dw/dq = -f tanh(w / vc): the angle travelled is
        // (I / f) int_0^w0 w coth(w / vc) dw = (I / f) (w0^2 / 2 + pi^2 vc^2 / 12).
        let predicted =
            inertia / f * (w0 * w0 / 2.0 + std::f64::consts::PI.powi(2) * vc * vc / 12.0);
        let coulomb = inertia * w0 * w0 / (2.0 * f);
        assert!(x[1].abs() < 1e-9, "still moving at {} rad/s", x[1]);
        assert!((x[0] - predicted).abs() < 1e-7, "{} vs {predicted}", x[0]);
        // Within the band above the sharp-sign angle that the smoothing allows.
        assert!(
            x[0] > coulomb && x[0] < coulomb + inertia * vc * vc / f,
            "{}",
            x[0]
        );
    }
}

/// A folder with the damped chain's URDF and a scenario over it.
fn scenario_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("optctl-friction-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let chain = damped_chain().replace("friction=\"0\"", "friction=\"0.5\"");
    std::fs::write(dir.join("chain.urdf"), chain).unwrap();
    dir
}

const SCENARIO: &str = r#"
name = "chain-friction"
duration = 2.0
log_rate = 50.0

[plant]
model = "urdf"
urdf = "chain.urdf"
PLANT

[weights]
Q = [10.0, 10.0, 100.0, 100.0]
R = 1.0

[reference]
type = "sine"
offset = [0.2, -0.3]
amplitude = [0.5, 0.4]
freq_hz = [0.5, 0.4]

[initial]
q = [0.2, -0.3]
qd = [0.0, 0.0]

CONTROLLER
"#;

fn run(dir: &Path, plant: &str, controller: &str) -> Result<f64, String> {
    let text = SCENARIO
        .replace("PLANT", plant)
        .replace("CONTROLLER", controller);
    let s = Scenario::parse(&text, "chain.toml").map_err(|e| e.to_string())?;
    let mut p = s.prepare(dir, "chain.toml").map_err(|e| e.to_string())?;
    let r = simulate(&mut p.closed_loop, &p.x0, &p.options, None).map_err(|e| e.to_string())?;
    Ok(r.summary.rms_tracking_error)
}

#[test]
fn the_controllers_model_compensates_the_friction_it_knows() {
    let dir = scenario_dir("comp");
    let plain = run(&dir, "", "").unwrap();
    // The default controller's model is the plant's, friction included: exact compensation
    // gives the frictionless loop.
    let compensated = run(&dir, "friction = \"urdf\"", "").unwrap();
    assert!(
        (compensated - plain).abs() < 1e-6 * plain,
        "{compensated} vs {plain}"
    );
    // A controller's model without friction leaves it acting on the loop.
    // The controller's model inherits the plant's friction unless it sets its own.
    let model = "[controller.model]\nmodel = \"urdf\"\nurdf = \"chain.urdf\"\nfriction = \"none\"";
    let uncompensated = run(&dir, "friction = \"urdf\"\ncoulomb_velocity = 0.05", model).unwrap();
    let inherited = run(
        &dir,
        "friction = \"urdf\"\ncoulomb_velocity = 0.05",
        "[controller.model]\nurdf = \"chain.urdf\"",
    )
    .unwrap();
    assert!(
        (inherited - plain).abs() < 1e-6 * plain,
        "{inherited} vs {plain}"
    );
    assert!(uncompensated > 1.05 * plain, "{uncompensated} vs {plain}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn friction_and_armature_keys_are_checked() {
    let dir = scenario_dir("keys");
    let e = run(&dir, "coulomb_velocity = 0.1", "").unwrap_err();
    assert!(
        e.contains("plant.coulomb_velocity") && e.contains("friction = \"urdf\""),
        "{e}"
    );
    let e = run(&dir, "friction = \"urdf\"\ncoulomb_velocity = 0.0", "").unwrap_err();
    assert!(
        e.contains("plant.coulomb_velocity") && e.contains("positive"),
        "{e}"
    );
    let e = run(&dir, "friction = \"coulomb\"", "").unwrap_err();
    assert!(e.contains("coulomb") && e.contains("urdf"), "{e}");
    let e = run(&dir, "armature = { j9 = 0.1 }", "").unwrap_err();
    assert!(
        e.contains("plant.armature.j9") && e.contains("j1, j2"),
        "{e}"
    );
    let e = run(&dir, "armature = { j3 = 0.1 }", "").unwrap_err();
    assert!(e.contains("mimic joint"), "{e}");
    let e = run(&dir, "armature = [0.1, 0.1, 0.1]", "").unwrap_err();
    assert!(
        e.contains("plant.armature") && e.contains("3 values"),
        "{e}"
    );
    let e = run(&dir, "armature = [0.1, -0.1]", "").unwrap_err();
    assert!(e.contains("joint 'j2'"), "{e}");
    // The three spellings give the same model.
    let build = |a: &str| {
        let text = SCENARIO.replace("PLANT", a).replace("CONTROLLER", "");
        let s = Scenario::parse(&text, "chain.toml").unwrap();
        let m = s.build_models(&dir).unwrap();
        m.plant.urdf_model().unwrap().armature().to_vec()
    };
    assert_eq!(build("armature = 0.2"), vec![0.2, 0.2]);
    assert_eq!(build("armature = [0.2, 0.2]"), vec![0.2, 0.2]);
    assert_eq!(build("armature = { j2 = 0.2 }"), vec![0.0, 0.2]);
    assert!(build("").is_empty());
    // The armature changes the loop (M + A moves the rate of z1, eig(M^-1 R^-1)); the
    // default controller's model carries the plant's, as a [controller.model] that gives
    // it does, to the bit; one without it controls another loop.
    let geared = run(&dir, "armature = 0.5", "").unwrap();
    let model = "[controller.model]\nmodel = \"urdf\"\nurdf = \"chain.urdf\"";
    let aware = run(&dir, "armature = 0.5", &format!("{model}\narmature = 0.5")).unwrap();
    let unaware = run(&dir, "armature = 0.5", &format!("{model}\narmature = 0")).unwrap();
    let inherited = run(&dir, "armature = 0.5", model).unwrap();
    assert_eq!(geared.to_bits(), inherited.to_bits());
    let plain = run(&dir, "", "").unwrap();
    assert_eq!(geared.to_bits(), aware.to_bits());
    assert!((geared - plain).abs() > 0.05 * plain, "{geared} vs {plain}");
    assert!(
        (unaware - geared).abs() > 0.01 * geared,
        "{unaware} vs {geared}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_sweep_varies_plant_friction_and_coulomb_velocity() {
    let dir = scenario_dir("sweep");
    let base = SCENARIO
        .replace("PLANT", "")
        .replace("CONTROLLER", "")
        .replace("duration = 2.0", "duration = 1.0");
    std::fs::write(dir.join("base.toml"), base).unwrap();
    let text = "base = \"base.toml\"\nlaws = [\"optimal\"]\n\
        [[vary]]\nkey = \"plant.friction\"\nvalues = [\"none\", \"urdf\"]\n\
        [[vary]]\nkey = \"plant.coulomb_velocity\"\nvalues = [0.01, 0.2]\n";
    let sw = Sweep::parse(text, "sweep.toml", &dir).unwrap();
    let e = Engine::new(sw);
    assert_eq!(e.runs(), 4);
    // The keys reach the plant; the controller keeps the base plant (no friction).
    let mut seen = Vec::new();
    for r in 0..4 {
        let s = e.scenario(r, 0).unwrap();
        let (optctl_sim::ModelSpec::Urdf(p), Some(optctl_sim::ModelSpec::Urdf(c))) =
            (&s.plant, s.controller.model())
        else {
            panic!("URDF plant and controller model expected");
        };
        seen.push((format!("{:?}", p.friction), p.coulomb_velocity));
        assert_eq!(format!("{:?}", c.friction), "None");
        assert_eq!(c.coulomb_velocity, None);
    }
    seen.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(
        seen,
        [
            ("None".into(), Some(0.01)),
            ("None".into(), Some(0.2)),
            ("Urdf".into(), Some(0.01)),
            ("Urdf".into(), Some(0.2)),
        ]
    );
    let rows = e.run(&e.pairs((0, 1)), 1, &|| {}).unwrap();
    // friction = "none" with a coulomb_velocity is refused, the two friction runs run and
    // differ (the Coulomb velocity changes the friction near rest).
    let mut errs = 0;
    let mut rms = Vec::new();
    for row in &rows {
        let s = e.scenario(row.run, 0).unwrap();
        let optctl_sim::ModelSpec::Urdf(p) = &s.plant else {
            unreachable!()
        };
        if format!("{:?}", p.friction) == "None" {
            assert!(row.reason.contains("coulomb_velocity"), "{}", row.reason);
            errs += 1;
        } else {
            assert!(row.reason.is_empty(), "{}", row.reason);
            rms.push(row.metrics.rms_tracking_error);
        }
    }
    assert_eq!((errs, rms.len()), (2, 2));
    assert!(
        rms[0] != rms[1] && rms.iter().all(|x| x.is_finite()),
        "{rms:?}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
