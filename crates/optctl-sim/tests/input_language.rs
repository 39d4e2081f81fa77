//! One input language for scenarios: per-joint vectors broadcast a number, keys of other
//! kinds are refused naming the kind, `;` and tab CSVs are read, `[controller.model]`
//! inherits the plant as written (and a sweep's `plant.` keys stay plant-only), payloads on
//! links fixed to a body.

use std::path::Path;

use optctl_ctrl::RefSample;
use optctl_dyn::{Dynamics, Model, UrdfDynamics};
use optctl_sim::scenario::reference_at_start;
use optctl_sim::sweep::{Engine, Sweep};
use optctl_sim::{ModelSpec, PAPER_FIG3, Scenario};

fn fixtures() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))
}

/// The two-link arm with `reference` and `initial` sections.
fn two_link(reference: &str, initial: &str) -> String {
    format!(
        "duration = 0.5\n[plant]\nmodel = \"paper-two-link\"\n[weights]\nQ = 100.0\nR = 0.02\n\
         [reference]\n{reference}\n[initial]\n{initial}\n"
    )
}

/// q_r, qd_r, qdd_r of a scenario's reference at `t`.
fn sample(s: &Scenario, t: f64) -> RefSample {
    let mut r = s.reference.build(2, fixtures()).unwrap();
    let mut st = vec![0.0; r.state_dim()];
    r.initial_state(&mut st);
    let mut out = RefSample::zeros(2);
    r.sample(t, &st, &mut out);
    out
}

#[test]
fn a_number_is_broadcast_to_every_joint_of_a_per_joint_vector() {
    let short = two_link(
        "type = \"sine\"\noffset = 0.1\namplitude = 0.3\nfreq_hz = 0.25\nphase = 0.5",
        "q = 0.2\nqd = -1",
    );
    let long = two_link(
        "type = \"sine\"\noffset = [0.1, 0.1]\namplitude = [0.3, 0.3]\nfreq_hz = [0.25, 0.25]\n\
         phase = [0.5, 0.5]",
        "q = [0.2, 0.2]\nqd = [-1.0, -1.0]",
    );
    let (a, b) = (
        Scenario::parse(&short, "short.toml").unwrap(),
        Scenario::parse(&long, "long.toml").unwrap(),
    );
    for t in [0.0, 0.3, 1.7] {
        let (x, y) = (sample(&a, t), sample(&b, t));
        assert_eq!((x.q, x.qd, x.qdd), (y.q, y.qd, y.qdd), "t = {t}");
    }
    // The closed-form value: 0.1 + 0.3 sin(2 pi 0.25 t + 0.5) on both joints.
    let q = sample(&a, 1.0).q;
    let expect = 0.1 + 0.3 * (std::f64::consts::PI * 0.5 + 0.5).sin();
    assert!(q.iter().all(|v| (v - expect).abs() < 1e-15), "{q:?}");
    let (pa, pb) = (
        a.prepare(fixtures(), "short.toml").unwrap(),
        b.prepare(fixtures(), "long.toml").unwrap(),
    );
    assert_eq!(pa.x0, pb.x0);
    assert_eq!(&pa.x0[..4], &[0.2, 0.2, -1.0, -1.0]);
    // Every other vector-valued reference kind broadcasts too.
    for (r, q) in [
        ("type = \"hold\"\nq = 0.4", [0.4, 0.4]),
        (
            "type = \"step\"\nbefore = 1\nafter = 0.4\nt_step = 0.5",
            [1.0, 1.0],
        ),
        (
            "type = \"quintic\"\nq0 = -0.4\nq1 = 0.4\nt1 = 1.0",
            [-0.4, -0.4],
        ),
        (
            "type = \"model\"\nK_d = 4.0\nK_p = 4.0\nr = 1\nq = -0.4",
            [-0.4, -0.4],
        ),
    ] {
        let s = Scenario::parse(&two_link(r, "q = 0"), "r.toml").unwrap();
        let mut built = s.reference.build(2, fixtures()).unwrap();
        assert_eq!(reference_at_start(built.as_mut()), q.to_vec(), "{r}");
    }
    // A list of the wrong length is still refused, naming the key.
    let s = Scenario::parse(
        &two_link(
            "type = \"sine\"\namplitude = [1, 2, 3]\nfreq_hz = 1",
            "q = 0",
        ),
        "bad.toml",
    )
    .unwrap();
    let e = s.prepare(fixtures(), "bad.toml").unwrap_err().to_string();
    assert!(
        e.contains("reference.amplitude") && e.contains("3 values"),
        "{e}"
    );
}

#[test]
fn a_key_of_another_reference_type_law_or_method_names_the_key_the_kind_and_its_keys() {
    let text = two_link(
        "type = \"sine\"\namplitude = 0.1\nfreq_hz = 1.0\nt1 = 3.0",
        "q = 0",
    );
    let e = Scenario::parse(&text, "s.toml").unwrap_err().to_string();
    for part in [
        "unknown field `t1`",
        "type = \"sine\"",
        "`offset`, `amplitude`, `freq_hz`, `phase`",
        "t1 is a key of type = \"quintic\"",
        "in table [reference]",
    ] {
        assert!(e.contains(part), "missing {part:?} in {e}");
    }
    let text = PAPER_FIG3.replace("law = \"optimal\"", "law = \"optimal\"\nk_theta = 3.0");
    let e = Scenario::parse(&text, "c.toml").unwrap_err().to_string();
    assert!(
        e.contains("unknown field `k_theta` for law = \"optimal\", which takes `model`")
            && e.contains("law = \"adaptive\"")
            && e.contains("law = \"slotine-li\""),
        "{e}"
    );
    // A misspelling keeps its suggestion and belongs to no kind.
    let text = two_link("type = \"sine\"\namplitud = 0.1\nfreq_hz = 1.0", "q = 0");
    let e = Scenario::parse(&text, "s.toml").unwrap_err().to_string();
    assert!(
        e.contains("did you mean `amplitude`?") && !e.contains("is a key of"),
        "{e}"
    );
    // Integrator keys of the other kind of method.
    let text = PAPER_FIG3.replace("rtol = 1e-10", "h = 0.001");
    let s = Scenario::parse(&text, "i.toml").unwrap();
    let e = s.prepare(fixtures(), "i.toml").unwrap_err().to_string();
    assert!(
        e.contains("integrator.h: not a key of method = \"dopri5\"")
            && e.contains("h is a key of method = \"rk4\""),
        "{e}"
    );
    let text = PAPER_FIG3.replace("method = \"dopri5\"", "method = \"rk4\"\nh = 0.001");
    let s = Scenario::parse(&text, "i.toml").unwrap();
    let e = s.prepare(fixtures(), "i.toml").unwrap_err().to_string();
    assert!(
        e.contains("integrator.rtol: not a key of method = \"rk4\", which takes h"),
        "{e}"
    );
}

#[test]
fn a_semicolon_or_tab_waypoint_csv_gives_the_same_reference_as_a_comma_one() {
    let dir = std::env::temp_dir().join(format!("optctl-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rows = [[0.0, 0.0, 0.5], [1.0, 0.4, -0.2], [2.5, -0.1, 0.3]];
    let write = |name: &str, sep: &str| {
        let body: String = rows
            .iter()
            .map(|r| format!("{}{sep}{}{sep}{}\n", r[0], r[1], r[2]))
            .collect();
        std::fs::write(dir.join(name), format!("t{sep}q1{sep}q2\n{body}")).unwrap();
    };
    write("comma.csv", ",");
    write("semi.csv", ";");
    write("tab.csv", "\t");
    let at = |file: &str, t: f64| {
        let s = Scenario::parse(
            &two_link(&format!("type = \"waypoints\"\nfile = \"{file}\""), "q = 0"),
            "w.toml",
        )
        .unwrap();
        let mut r = s.reference.build(2, &dir).unwrap();
        let mut out = RefSample::zeros(2);
        r.sample(t, &[], &mut out);
        out.q
    };
    for t in [0.0, 0.7, 2.0, 2.5] {
        assert_eq!(at("semi.csv", t), at("comma.csv", t), "t = {t}");
        assert_eq!(at("tab.csv", t), at("comma.csv", t), "t = {t}");
    }
    assert_eq!(at("semi.csv", 2.5), vec![-0.1, 0.3]);
    std::fs::write(dir.join("eu.csv"), "t;q1;q2\n0;0,5;0\n1;1;1\n").unwrap();
    let s = Scenario::parse(
        &two_link("type = \"waypoints\"\nfile = \"eu.csv\"", "q = 0"),
        "w.toml",
    )
    .unwrap();
    let e = s.reference.build(2, &dir).err().unwrap().to_string();
    assert!(e.contains("eu.csv:2") && e.contains("'0,5'"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// G(q) of a model.
fn gravity(model: &optctl_sim::BuiltModel, q: &[f64]) -> Vec<f64> {
    let mut d = model.dynamics();
    let mut g = vec![0.0; q.len()];
    d.gravity(q, &mut g);
    g
}

const PANDA_Q: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

#[test]
fn controller_model_inherits_the_plant_as_written_and_overrides_only_its_keys() {
    let text = "duration = 0.1\n[plant]\nmodel = \"urdf\"\nurdf = \"panda_arm.urdf\"\n\
                gravity = [0.0, 0.0, -5.0]\n\
                payload = [{ body = \"panda_link7\", mass = 2.0, com = [0.0, 0.0, 0.2] }]\n\
                [controller.model]\n\
                payload = [{ body = \"panda_link7\", mass = 1.0, com = [0.0, 0.0, 0.2] }]\n\
                [weights]\nQ = 100.0\nR = 0.01\n[initial]\nq = 0.0\n";
    let s = Scenario::parse(text, "inherit.toml").unwrap();
    let Some(ModelSpec::Urdf(c)) = s.controller.model() else {
        panic!("{:?}", s.controller);
    };
    assert_eq!(
        (c.urdf.as_str(), c.gravity),
        ("panda_arm.urdf", Some([0.0, 0.0, -5.0]))
    );
    let models = s.build_models(fixtures()).unwrap();
    // Reference: the URDF with gravity -5 and the controller's 1 kg, built by hand.
    let by_hand = Model::from_urdf_file(fixtures().join("panda_arm.urdf"))
        .unwrap()
        .with_gravity([0.0, 0.0, -5.0])
        .with_payload("panda_link7", 1.0, [0.0, 0.0, 0.2])
        .unwrap();
    let mut d = UrdfDynamics::new(by_hand);
    let mut g = vec![0.0; 7];
    d.gravity(&PANDA_Q, &mut g);
    let gc = gravity(&models.controller, &PANDA_Q);
    let gp = gravity(&models.plant, &PANDA_Q);
    for i in 0..7 {
        assert!(
            (gc[i] - g[i]).abs() < 1e-12,
            "joint {i}: {} vs {}",
            gc[i],
            g[i]
        );
    }
    assert!((gp[1] - gc[1]).abs() > 0.1, "the plant keeps its 2 kg");
    // A section of another kind inherits nothing.
    let other = text.replace(
        "[controller.model]\n",
        "[controller.model]\nmodel = \"paper-two-link\"\n",
    );
    // (The two-link section takes no `urdf` or `gravity`: inherited, they would be refused.)
    let s = Scenario::parse(&other, "other.toml").unwrap();
    assert!(matches!(
        s.controller.model(),
        Some(ModelSpec::PaperTwoLink(_))
    ));
}

#[test]
fn a_sweep_plant_key_changes_the_plant_only_also_a_key_the_base_plant_lacks() {
    let text = "laws = [\"optimal\"]\n\
                [[vary]]\nkey = \"plant.payload[0].mass\"\nvalues = [3.0]\n\
                [[vary]]\nkey = \"plant.gravity\"\nvalues = [[0.0, 0.0, -5.0]]\n\
                [base]\nduration = 0.05\n\
                [base.plant]\nmodel = \"urdf\"\nurdf = \"panda_arm.urdf\"\n\
                payload = [{ body = \"panda_link7\", mass = 2.0, com = [0.0, 0.0, 0.2] }]\n\
                [base.controller.model]\nstrict = false\n\
                [base.weights]\nQ = 100.0\nR = 0.01\n[base.initial]\nq = 0.0\n";
    let engine = Engine::new(Sweep::parse(text, "sweep.toml", fixtures()).unwrap());
    let s = engine.scenario(0, 0).unwrap();
    let (ModelSpec::Urdf(p), Some(ModelSpec::Urdf(c))) = (&s.plant, s.controller.model()) else {
        panic!("{s:?}");
    };
    assert_eq!(
        (p.payload[0].mass, p.gravity),
        (3.0, Some([0.0, 0.0, -5.0]))
    );
    assert_eq!((c.payload[0].mass, c.gravity), (2.0, None));
    assert_eq!(c.urdf, "panda_arm.urdf");
    // The built models: the controller's G is the base plant's (2 kg, g = -9.81), the
    // plant's the perturbed one (3 kg, g = -5), each against the URDF loaded by hand.
    let models = s.build_models(fixtures()).unwrap();
    let raw = Model::from_urdf_file(fixtures().join("panda_arm.urdf")).unwrap();
    for (built, model) in [
        (
            &models.controller,
            raw.with_payload("panda_link7", 2.0, [0.0, 0.0, 0.2]),
        ),
        (
            &models.plant,
            raw.with_gravity([0.0, 0.0, -5.0])
                .with_payload("panda_link7", 3.0, [0.0, 0.0, 0.2]),
        ),
    ] {
        let mut d = UrdfDynamics::new(model.unwrap());
        let mut g = vec![0.0; 7];
        d.gravity(&PANDA_Q, &mut g);
        let got = gravity(built, &PANDA_Q);
        for i in 0..7 {
            assert!(
                (got[i] - g[i]).abs() < 1e-12,
                "joint {i}: {} vs {}",
                got[i],
                g[i]
            );
        }
    }
    let row = &engine.run(&engine.pairs((0, 1)), 1, &|| {}).unwrap()[0];
    assert!(row.reason.is_empty(), "{}", row.reason);
}

#[test]
fn a_payload_on_a_link_fixed_to_a_body_builds_from_a_scenario() {
    let plant = |body: &str, com: &str| {
        format!(
            "duration = 0.1\n[plant]\nmodel = \"urdf\"\nurdf = \"ur5_robot.urdf\"\n\
             payload = [{{ body = \"{body}\", mass = 1.5, com = {com} }}]\n\
             [weights]\nQ = 100.0\nR = 0.01\n[initial]\nq = 0.3\n"
        )
    };
    // The URDF's literal (rounded pi/2), not FRAC_PI_2.
    #[allow(clippy::approx_constant)]
    let a: f64 = -1.57079632679;
    let (s, c) = a.sin_cos();
    let cb = format!("[0.0, {}, {}]", 0.0823 - s * 0.1, c * 0.1);
    let on_tool0 = Scenario::parse(&plant("tool0", "[0.0, 0.0, 0.1]"), "t.toml").unwrap();
    let on_wrist = Scenario::parse(&plant("wrist_3_link", &cb), "w.toml").unwrap();
    let q = [0.3, -1.1, 0.7, -0.4, 1.2, 2.0];
    let ga = gravity(&on_tool0.build_models(fixtures()).unwrap().plant, &q);
    let gb = gravity(&on_wrist.build_models(fixtures()).unwrap().plant, &q);
    for i in 0..6 {
        assert!(
            (ga[i] - gb[i]).abs() < 1e-12,
            "joint {i}: {} vs {}",
            ga[i],
            gb[i]
        );
    }
    let e = Scenario::parse(&plant("world", "[0.0, 0.0, 0.0]"), "x.toml")
        .unwrap()
        .build_models(fixtures())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("plant.payload") && e.contains("fixed to the base"),
        "{e}"
    );
}
