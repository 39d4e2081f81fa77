//! Every class of bad URDF gets its own error whose message names the source, the element
//! and the reason; nothing panics. One tiny inline fixture per class.

use optctl_dyn::{Model, ModelError, ModelWarning, UrdfOptions};

const INERTIAL: &str = r#"<inertial><origin xyz="0 0 0.1"/><mass value="1"/>
  <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;

fn link(name: &str) -> String {
    format!(r#"<link name="{name}">{INERTIAL}</link>"#)
}

fn joint(name: &str, ty: &str, parent: &str, child: &str, extra: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{ty}"><parent link="{parent}"/><child link="{child}"/>
        <axis xyz="0 0 1"/><limit effort="1" lower="-1" upper="1" velocity="1"/>{extra}</joint>"#
    )
}

fn robot(body: &str) -> String {
    format!(r#"<?xml version="1.0"?><robot name="r">{body}</robot>"#)
}

fn load(xml: &str) -> ModelError {
    match Model::from_urdf_str_named(xml, "test.urdf") {
        Ok(m) => panic!("expected an error, got a model with {} joints", m.dof()),
        Err(e) => e,
    }
}

/// The error strict loading gives; default loading gives the model with one warning whose
/// text holds the error's reason, of the kind `is_kind` accepts.
fn load_tolerated(xml: &str, is_kind: fn(&ModelWarning) -> bool) -> ModelError {
    let e = match Model::from_urdf_str_with(xml, "test.urdf", &UrdfOptions::default().strict(true))
    {
        Ok(m) => panic!(
            "strict: expected an error, got a model with {} joints",
            m.dof()
        ),
        Err(e) => e,
    };
    let m = Model::from_urdf_str_named(xml, "test.urdf").expect("loads with a warning");
    let w = m.warnings();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(is_kind(&w[0]), "{w:?}");
    let reason = e.to_string();
    let reason = reason.split(": M(q) would be singular").next().unwrap();
    assert!(
        w[0].to_string()
            .contains(reason.split("test.urdf: ").nth(1).unwrap()),
        "{} / {reason}",
        w[0]
    );
    e
}

fn singular(w: &ModelWarning) -> bool {
    matches!(w, ModelWarning::SingularMassMatrix { .. })
}

fn assert_msg(e: &ModelError, parts: &[&str]) {
    let msg = e.to_string();
    println!("{msg}");
    assert!(
        msg.starts_with("test.urdf: ") || msg.contains("test.urdf"),
        "no file in: {msg}"
    );
    for p in parts {
        assert!(msg.contains(p), "'{p}' missing from: {msg}");
    }
}

#[test]
fn valid_two_link_robot_loads() {
    let xml = robot(&(link("a") + &link("b") + &joint("j", "revolute", "a", "b", "")));
    let m = Model::from_urdf_str(&xml).unwrap();
    assert_eq!(m.dof(), 1);
    assert_eq!(m.name(), "r");
}

#[test]
fn not_xml() {
    let e = load("this is <not xml");
    assert!(matches!(e, ModelError::NotUrdf { .. }), "{e:?}");
    assert_msg(&e, &["not a URDF robot"]);
}

#[test]
fn not_a_robot() {
    let e = load(r#"<?xml version="1.0"?><world name="x"><link name="a"/></world>"#);
    assert!(matches!(e, ModelError::NotUrdf { .. }), "{e:?}");
    assert_msg(&e, &["<world>", "expected <robot>"]);
}

#[test]
fn robot_without_links() {
    let e = load(&robot(""));
    assert!(matches!(e, ModelError::NotUrdf { .. }), "{e:?}");
    assert_msg(&e, &["no <link>"]);
}

#[test]
fn duplicate_link_name() {
    let e = load(&robot(&(link("a") + &link("a"))));
    assert!(
        matches!(e, ModelError::DuplicateName { kind: "link", .. }),
        "{e:?}"
    );
    assert_msg(&e, &["duplicate link name 'a'"]);
}

#[test]
fn duplicate_joint_name() {
    let xml = robot(
        &(link("a")
            + &link("b")
            + &link("c")
            + &joint("j", "revolute", "a", "b", "")
            + &joint("j", "revolute", "b", "c", "")),
    );
    let e = load(&xml);
    assert!(
        matches!(e, ModelError::DuplicateName { kind: "joint", .. }),
        "{e:?}"
    );
    assert_msg(&e, &["duplicate joint name 'j'"]);
}

#[test]
fn joint_naming_a_missing_link() {
    let e = load(&robot(
        &(link("a") + &joint("j", "revolute", "a", "ghost", "")),
    ));
    assert!(
        matches!(e, ModelError::MissingLink { role: "child", .. }),
        "{e:?}"
    );
    assert_msg(&e, &["joint 'j'", "child link 'ghost' does not exist"]);
    let e = load(&robot(
        &(link("a") + &joint("j", "revolute", "ghost", "a", "")),
    ));
    assert!(
        matches!(e, ModelError::MissingLink { role: "parent", .. }),
        "{e:?}"
    );
}

#[test]
fn cycle_detached_from_the_root() {
    let xml = robot(
        &(link("r")
            + &link("a")
            + &link("b")
            + &joint("ab", "revolute", "a", "b", "")
            + &joint("ba", "revolute", "b", "a", "")),
    );
    let e = load(&xml);
    assert!(matches!(e, ModelError::Cycle { .. }), "{e:?}");
    assert_msg(&e, &["cycle", "link '"]);
}

#[test]
fn zero_roots() {
    let xml = robot(
        &(link("a")
            + &link("b")
            + &joint("ab", "revolute", "a", "b", "")
            + &joint("ba", "revolute", "b", "a", "")),
    );
    let e = load(&xml);
    assert!(matches!(e, ModelError::NoRoot { .. }), "{e:?}");
    assert_msg(&e, &["no root link"]);
}

#[test]
fn several_roots() {
    let xml = robot(&(link("a") + &link("b") + &link("c") + &joint("j", "revolute", "a", "b", "")));
    let e = load(&xml);
    assert!(matches!(e, ModelError::SeveralRoots { .. }), "{e:?}");
    assert_msg(&e, &["several root links (a, c)"]);
}

#[test]
fn link_with_two_parents() {
    let xml = robot(
        &(link("a")
            + &link("b")
            + &link("c")
            + &joint("j1", "revolute", "a", "c", "")
            + &joint("j2", "revolute", "b", "c", "")),
    );
    let e = load(&xml);
    assert!(matches!(e, ModelError::SeveralParents { .. }), "{e:?}");
    assert_msg(&e, &["link 'c'", "'j1'", "'j2'"]);
}

#[test]
fn floating_planar_spherical_and_unknown_joints_are_unsupported() {
    for ty in ["floating", "planar", "spherical", "ball"] {
        let e = load(&robot(
            &(link("a") + &link("b") + &joint("j", ty, "a", "b", "")),
        ));
        assert!(
            matches!(e, ModelError::UnsupportedJoint { .. }),
            "{ty}: {e:?}"
        );
        assert_msg(&e, &["joint 'j'", &format!("'{ty}' is not supported")]);
    }
}

#[test]
fn mimic_of_a_missing_joint() {
    let xml = robot(
        &(link("a")
            + &link("b")
            + &link("c")
            + &joint("j1", "revolute", "a", "b", "")
            + &joint(
                "j2",
                "revolute",
                "b",
                "c",
                r#"<mimic joint="j0" multiplier="2"/>"#,
            )),
    );
    let e = load(&xml);
    assert!(matches!(e, ModelError::MimicJoint { .. }), "{e:?}");
    assert_msg(&e, &["mimic joint 'j2'", "'j0'", "not a moving joint"]);
}

#[test]
fn zero_axis() {
    let xml = robot(
        &(link("a")
            + &link("b")
            + r#"<joint name="j" type="prismatic"><parent link="a"/><child link="b"/>
            <axis xyz="0 0 0"/><limit effort="1" lower="0" upper="1" velocity="1"/></joint>"#),
    );
    let e = load(&xml);
    assert!(matches!(e, ModelError::ZeroAxis { .. }), "{e:?}");
    assert_msg(&e, &["joint 'j'", "<axis> is zero"]);
}

#[test]
fn axis_is_normalized() {
    let xml = robot(
        &(link("a")
            + &link("b")
            + r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/>
            <axis xyz="0 0 2"/><limit effort="1" lower="-1" upper="1" velocity="1"/></joint>"#),
    );
    let m = Model::from_urdf_str(&xml).unwrap();
    assert_eq!(m.joint(0).axis.vector(), nalgebra::Vector3::z());
}

fn leaf(inertial: &str) -> String {
    robot(
        &(link("a")
            + &format!(r#"<link name="b">{inertial}</link>"#)
            + &joint("j", "revolute", "a", "b", "")),
    )
}

#[test]
fn zero_mass_on_a_moving_leaf() {
    let e = load_tolerated(
        &leaf(
            r#"<inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>"#,
        ),
        singular,
    );
    assert!(matches!(e, ModelError::SingularMass { .. }), "{e:?}");
    assert_msg(&e, &["joint 'j'", "body 'b'", "singular"]);
}

#[test]
fn negative_mass() {
    let e = load(&leaf(
        r#"<inertial><mass value="-1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#,
    ));
    assert!(matches!(e, ModelError::BadInertia { .. }), "{e:?}");
    assert_msg(&e, &["link 'b'", "negative mass"]);
}

#[test]
fn missing_inertial_on_a_leaf_is_singular() {
    let e = load_tolerated(
        &robot(&(link("a") + r#"<link name="b"/>"# + &joint("j", "revolute", "a", "b", ""))),
        singular,
    );
    assert!(matches!(e, ModelError::SingularMass { .. }), "{e:?}");
    assert_msg(&e, &["joint 'j'", "link 'b' has no <inertial>", "mass 0"]);
}

#[test]
fn missing_inertial_on_an_inner_link_is_fine() {
    // (The second joint slides, so it does not repeat the first one's motion.)
    let xml = robot(
        &(link("a")
            + r#"<link name="b"/>"#
            + &link("c")
            + &joint("j1", "revolute", "a", "b", "")
            + &joint("j2", "prismatic", "b", "c", "")),
    );
    assert_eq!(Model::from_urdf_str(&xml).unwrap().dof(), 2);
}

#[test]
fn inertia_not_positive_semidefinite() {
    // Principal moments -1, 1, 3: a negative moment far beyond rounding.
    let e = load_tolerated(
        &leaf(
            r#"<inertial><mass value="1"/><inertia ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#,
        ),
        |w| matches!(w, ModelWarning::NotPositiveSemidefinite { .. }),
    );
    assert!(matches!(e, ModelError::BadInertia { .. }), "{e:?}");
    assert_msg(
        &e,
        &[
            "link 'b'",
            "not positive semidefinite",
            "principal moments -1.0000e0, 1.0000e0, 3.0000e0",
        ],
    );
}

#[test]
fn inertia_violating_the_triangle_inequality_is_refused_in_strict_mode() {
    let xml = leaf(
        r#"<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.3"/></inertial>"#,
    );
    let strict = optctl_dyn::UrdfOptions::default().strict(true);
    let e = Model::from_urdf_str_with(&xml, "test.urdf", &strict).unwrap_err();
    assert!(matches!(e, ModelError::BadInertia { .. }), "{e:?}");
    assert_msg(
        &e,
        &[
            "link 'b'",
            "principal moments 1.0000e-1, 1.0000e-1, 3.0000e-1",
            "triangle inequality",
        ],
    );
    // The default mode loads it as written, with one warning naming the link.
    let m = Model::from_urdf_str_named(&xml, "test.urdf").unwrap();
    assert_eq!(m.params()[4..], [0.1, 0.0, 0.1, 0.0, 0.0, 0.3]);
    let w: Vec<String> = m.warnings().iter().map(|w| w.to_string()).collect();
    assert_eq!(
        w,
        [
            "test.urdf: link 'b': principal moments 1.0000e-1, 1.0000e-1, 3.0000e-1 violate the \
          triangle inequality (I1 + I2 >= I3); loaded as written (strict mode refuses it)"
        ]
    );
}

#[test]
fn non_finite_numbers() {
    for (bad, attr) in [
        (r#"<mass value="nan"/>"#, "value"),
        (r#"<mass value="inf"/>"#, "value"),
    ] {
        let e = load(&leaf(&format!(
            r#"<inertial>{bad}<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#
        )));
        assert!(matches!(e, ModelError::NonFinite { .. }), "{e:?}");
        assert_msg(&e, &["link 'b' <mass>", attr, "not finite"]);
    }
    let xml = robot(
        &(link("a")
            + &link("b")
            + r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/>
            <origin xyz="0 NaN 0"/><limit effort="1" lower="-1" upper="1" velocity="1"/></joint>"#),
    );
    let e = load(&xml);
    assert!(matches!(e, ModelError::NonFinite { .. }), "{e:?}");
    assert_msg(&e, &["joint 'j' <origin>", "xyz=\"0 NaN 0\""]);
}

/// A vector token that does not parse is an error, even when the tokens that do parse
/// have the expected count (a filtering reader would take `0 0 1abc 2` as `[0, 0, 2]`).
#[test]
fn trailing_junk_in_vectors() {
    let xml = robot(
        &(link("a")
            + &link("b")
            + r#"<joint name="j" type="revolute"><parent link="a"/><child link="b"/>
            <origin xyz="0 0 1abc 2"/><limit effort="1" lower="-1" upper="1" velocity="1"/></joint>"#),
    );
    let e = load(&xml);
    assert!(matches!(e, ModelError::BadNumber { .. }), "{e:?}");
    assert_msg(
        &e,
        &["joint 'j' <origin>", "xyz=\"0 0 1abc 2\"", "3 numbers"],
    );
}

#[test]
fn trailing_junk_in_scalars() {
    let e = load(&leaf(
        r#"<inertial><mass value="1.0abc"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>"#,
    ));
    assert!(matches!(e, ModelError::BadNumber { .. }), "{e:?}");
    assert_msg(&e, &["link 'b' <mass>", "value=\"1.0abc\"", "a number"]);
    let e = load(&robot(
        &(link("a")
            + &link("b")
            + &joint("j", "revolute", "a", "b", r#"<dynamics damping="0.1x"/>"#)),
    ));
    assert!(matches!(e, ModelError::BadNumber { .. }), "{e:?}");
    assert_msg(&e, &["joint 'j' <dynamics>", "damping"]);
}

#[test]
fn wrong_component_count() {
    let e = load(&robot(
        &(link("a") + &link("b") + &joint("j", "revolute", "a", "b", r#"<origin rpy="0 0"/>"#)),
    ));
    assert!(matches!(e, ModelError::BadNumber { .. }), "{e:?}");
    assert_msg(&e, &["rpy=\"0 0\"", "3 numbers"]);
}

#[test]
fn no_moving_joint() {
    let e = load(&robot(
        &(link("a") + &link("b") + &joint("j", "fixed", "a", "b", "")),
    ));
    assert!(matches!(e, ModelError::NoMovingJoint { .. }), "{e:?}");
    assert_msg(&e, &["no moving"]);
}

#[test]
fn missing_file() {
    let e = Model::from_urdf_file("/nonexistent/robot.urdf").unwrap_err();
    assert!(matches!(e, ModelError::Io { .. }), "{e:?}");
    assert!(e.to_string().contains("/nonexistent/robot.urdf"), "{e}");
}

#[test]
fn transmission_and_gazebo_joints_are_not_joints() {
    // <joint> elements nested in <transmission> (as in ur5_robot.urdf) carry no type.
    let xml = robot(
        &(link("a")
            + &link("b")
            + &joint("j", "revolute", "a", "b", "")
            + r#"<transmission name="t"><joint name="j"><hardwareInterface>x</hardwareInterface></joint></transmission>"#),
    );
    assert_eq!(Model::from_urdf_str(&xml).unwrap().dof(), 1);
}

#[test]
fn changed_parameters() {
    let xml = robot(
        &(link("a")
            + &link("b")
            + &link("c")
            + &joint("j1", "revolute", "a", "b", "")
            + &joint("j2", "prismatic", "b", "c", "")),
    );
    let m = Model::from_urdf_str(&xml).unwrap();
    let mut theta = m.params();
    assert_eq!(theta.len(), 20);
    assert_eq!(m.param_names()[10], "c.m");
    // Payload: double the last body's mass and first moment, inertia consistent.
    for k in 10..20 {
        theta[k] *= 2.0;
    }
    let heavy = m.with_params(&theta).unwrap();
    assert_eq!(heavy.params(), theta);
    assert!(matches!(
        m.with_params(&theta[..19]),
        Err(ModelError::ParamLength { .. })
    ));
    let mut bad = theta.clone();
    bad[10] = -1.0;
    let e = m.with_params(&bad).unwrap_err();
    assert!(matches!(e, ModelError::BadParams { .. }), "{e:?}");
    assert!(
        e.to_string().contains("body 'c'") && e.to_string().contains("theta[10..20]"),
        "{e}"
    );
    let mut zero = theta.clone();
    for x in &mut zero[10..20] {
        *x = 0.0;
    }
    let e = m.with_params(&zero).unwrap_err();
    assert!(e.to_string().contains("moves no mass"), "{e}");
}

mod mutations {
    use optctl_dyn::Model;
    use proptest::prelude::*;

    const BASE: &str = include_str!("../../../fixtures/urdf-extra/serial_prismatic.urdf");

    proptest! {
        #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

        /// Random edits of a valid URDF give a model or an error, never a panic.
        #[test]
        fn mutated_urdf_never_panics(
            edits in proptest::collection::vec((any::<usize>(), 0usize..4, any::<char>()), 1..6)
        ) {
            let mut text: Vec<char> = BASE.chars().collect();
            for (pos, kind, ch) in edits {
                let p = pos % (text.len() + 1);
                match kind {
                    0 => text.insert(p, ch),
                    1 if p < text.len() => { text.remove(p); }
                    2 if p < text.len() => text[p] = ch,
                    _ => {
                        // Duplicate a chunk (elements, attributes, numbers).
                        let end = (p + 40).min(text.len());
                        let chunk: Vec<char> = text[p..end].to_vec();
                        for (k, c) in chunk.into_iter().enumerate() {
                            text.insert(end + k, c);
                        }
                    }
                }
            }
            let text: String = text.into_iter().collect();
            let result = std::panic::catch_unwind(|| Model::from_urdf_str(&text).map(|m| m.dof()));
            prop_assert!(result.is_ok(), "panicked on:\n{text}");
        }
    }
}
