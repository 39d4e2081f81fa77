//! What the URDF reader takes from a document and what it skips: elements the dynamics do
//! not use change nothing, of a repeated element the first is read (with a warning, as
//! urdfdom), a fixed joint's `<axis>` and `<mimic>` change nothing, numbers read as Rust's
//! `f64::from_str`, and the URDF 1.1/1.2 rules for `quat_xyzw` and `<limit>`.

use optctl_dyn::algorithms::{crba, gravity};
use optctl_dyn::{Data, Model, ModelError};

/// Two moving joints behind a fixed one, with an offset and rotated inertial frame.
const PLAIN: &str = r#"<?xml version="1.0"?>
<robot name="r">
  <link name="base"/>
  <joint name="mount" type="fixed"><parent link="base"/><child link="plate"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.4"/></joint>
  <link name="plate"/>
  <joint name="j1" type="revolute"><parent link="plate"/><child link="arm"/>
    <origin xyz="0.1 0 0.3" rpy="0.2 0 0"/><axis xyz="0 1 1"/>
    <limit effort="5" lower="-2" upper="2" velocity="3"/><dynamics damping="0.1" friction="0.2"/></joint>
  <link name="arm">
    <inertial><origin xyz="0.3 0.01 -0.02" rpy="0.1 0.2 0.3"/><mass value="1.5"/>
      <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.03" iyz="0.002" izz="0.025"/></inertial>
  </link>
  <joint name="j2" type="prismatic"><parent link="arm"/><child link="slider"/>
    <origin xyz="0.6 0 0"/><axis xyz="1 0 0"/>
    <limit effort="50" lower="0" upper="0.4" velocity="1"/></joint>
  <link name="slider">
    <inertial><mass value="0.7"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.006"/></inertial>
  </link>
</robot>"#;

/// `PLAIN` with everything a dynamics model does not read: visuals, collisions, materials
/// (a `<texture/>` without `filename` too), Gazebo, transmissions (whose `<joint>` has no
/// type), sensors, calibration, safety controllers, comments, unknown elements and
/// attributes, and a `<mass>` outside `<inertial>`.
const DECORATED: &str = r#"<?xml version="1.0"?>
<!-- a comment -->
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro" unknown="1">
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/><texture/></material>
  <material/>
  <link name="base">
    <visual><geometry><mesh filename="package://x/base.dae" scale="1 1 1"/></geometry>
      <material name="grey"><texture/></material></visual>
    <visual/>
  </link>
  <gazebo reference="base"><material>Gazebo/Grey</material><mu1>0.2</mu1></gazebo>
  <joint name="mount" type="fixed" extra="x"><parent link="base"/><child link="plate"/>
    <origin xyz="0 0 0.2" rpy="0 0 0.4"/><calibration rising="junk"/></joint>
  <link name="plate"><collision><origin xyz="nan 0 0"/><geometry><box size="1 2"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="plate"/><child link="arm"/>
    <origin xyz="0.1 0 0.3" rpy="0.2 0 0"/><axis xyz="0 1 1"/>
    <limit effort="5" lower="-2" upper="2" velocity="3"/><dynamics damping="0.1" friction="0.2"/>
    <safety_controller soft_lower_limit="-1"/><unknown><origin xyz="9 9 9"/></unknown></joint>
  <link name="arm">
    <mass value="100"/>
    <inertial><origin xyz="0.3 0.01 -0.02" rpy="0.1 0.2 0.3"/><mass value="1.5"/>
      <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.03" iyz="0.002" izz="0.025"/>
      <note>text</note></inertial>
    <visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.1" length="0.6"/></geometry></visual>
    <collision><geometry><sphere radius="-1"/></geometry></collision>
    <sensor name="cam" type="camera"><pose>0 0 0 0 0 0</pose></sensor>
  </link>
  <joint name="j2" type="prismatic"><parent link="arm"/><child link="slider"/>
    <origin xyz="0.6 0 0"/><axis xyz="1 0 0"/>
    <limit effort="50" lower="0" upper="0.4" velocity="1"/></joint>
  <link name="slider">
    <inertial><mass value="0.7"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.006"/></inertial>
  </link>
  <transmission name="t1"><type>transmission_interface/SimpleTransmission</type>
    <joint name="j1"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="m1"><mechanicalReduction>1</mechanicalReduction></actuator></transmission>
  <xacro:property name="p" value="1"/>
</robot>"#;

/// M(q) and G(q) at one state, as raw numbers.
fn terms(m: &Model<f64>) -> (Vec<f64>, Vec<f64>) {
    let q = [0.7, 0.15];
    let mut data = Data::new(m);
    let mm = crba(m, &mut data, &q).as_slice().to_vec();
    let g = gravity(m, &mut data, &q).to_vec();
    (mm, g)
}

fn load(xml: &str) -> Model<f64> {
    match Model::from_urdf_str_named(xml, "test.urdf") {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    }
}

fn load_err(xml: &str) -> ModelError {
    match Model::from_urdf_str_named(xml, "test.urdf") {
        Ok(m) => panic!("expected an error, got a model with {} joints", m.dof()),
        Err(e) => e,
    }
}

#[test]
fn skipped_elements_change_nothing() {
    let plain = load(PLAIN);
    let decorated = load(DECORATED);
    assert_eq!(decorated.name(), "r");
    assert_eq!(decorated.joint_names(), plain.joint_names());
    assert_eq!(decorated.merged_links(0), ["arm"]);
    assert_eq!(decorated.params(), plain.params());
    assert_eq!(decorated.all_limits(), plain.all_limits());
    assert_eq!(decorated.friction(0).damping, 0.1);
    let (m0, g0) = terms(&plain);
    let (m1, g1) = terms(&decorated);
    assert_eq!(m1, m0);
    assert_eq!(g1, g0);
    assert!(m0.iter().all(|x| x.is_finite()) && m0[0] > 0.0);
    assert!(g0.iter().any(|x| *x != 0.0));
}

#[test]
fn a_repeated_element_is_ignored_with_a_warning() {
    // Two <origin> (or <axis>, <limit>, <parent>, ...) in one joint, two <inertial> in a
    // link or two <mass> in one: urdfdom reads the first and never parses the others, so the
    // model is PLAIN's (even with junk in the second) and one warning names the element.
    let cases = [
        (
            r#"<origin xyz="0.1 0 0.3" rpy="0.2 0 0"/>"#,
            r#"<origin xyz="junk"/>"#,
            "test.urdf: joint 'j1': a second <origin> (line 8) is ignored; the first one is \
             used, as urdfdom does",
        ),
        (
            r#"<axis xyz="0 1 1"/>"#,
            r#"<axis xyz="0 0 1"/>"#,
            "test.urdf: joint 'j1': a second <axis> (line 8)",
        ),
        (
            r#"<dynamics damping="0.1" friction="0.2"/>"#,
            "<dynamics/>",
            "test.urdf: joint 'j1': a second <dynamics> (line 9)",
        ),
        (
            r#"<limit effort="50" lower="0" upper="0.4" velocity="1"/>"#,
            r#"<limit effort="x"/>"#,
            "test.urdf: joint 'j2': a second <limit> (line 16)",
        ),
        (
            r#"<parent link="arm"/>"#,
            r#"<parent link="base"/>"#,
            "test.urdf: joint 'j2': a second <parent> (line 14)",
        ),
        (
            r#"<mass value="1.5"/>"#,
            r#"<mass value="2"/>"#,
            "test.urdf: link 'arm' <inertial>: a second <mass> (line 11)",
        ),
        (
            "<inertial><mass value=\"0.7\"/>\n      <inertia ixx=\"0.004\" ixy=\"0\" ixz=\"0\" iyy=\"0.005\" iyz=\"0\" izz=\"0.006\"/></inertial>",
            "<inertial><mass value=\"1\"/></inertial>",
            "test.urdf: link 'slider': a second <inertial> (line 19)",
        ),
    ];
    let plain = load(PLAIN);
    assert!(plain.warnings().is_empty());
    for (first, second, warning) in cases {
        let xml = PLAIN.replacen(first, &format!("{first}{second}"), 1);
        assert_ne!(xml, PLAIN, "{first}");
        let m = load(&xml);
        assert_eq!(m.params(), plain.params(), "{second}");
        assert_eq!(m.joint(0).axis.vector(), plain.joint(0).axis.vector());
        assert_eq!(m.joint(1).placement.trans, plain.joint(1).placement.trans);
        assert_eq!(m.all_limits(), plain.all_limits(), "{second}");
        assert_eq!(terms(&m), terms(&plain), "{second}");
        let w: Vec<String> = m.warnings().iter().map(|w| w.to_string()).collect();
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].starts_with(warning), "{} vs {warning}", w[0]);
    }
}

#[test]
fn a_fixed_joint_has_no_axis_and_its_mimic_is_ignored() {
    // urdfdom reads no <axis> of a fixed joint (so a malformed one is fine) and a <mimic>
    // there couples nothing; its attributes are still checked.
    let with = |extra: &str| {
        PLAIN.replacen(
            r#"<origin xyz="0 0 0.2" rpy="0 0 0.4"/></joint>"#,
            &format!(r#"<origin xyz="0 0 0.2" rpy="0 0 0.4"/>{extra}</joint>"#),
            1,
        )
    };
    let xml = with(r#"<axis xyz="junk"/><mimic joint="j1" multiplier="-1"/>"#);
    assert_ne!(xml, PLAIN);
    let m = load(&xml);
    assert_eq!(terms(&m), terms(&load(PLAIN)));
    let w: Vec<String> = m.warnings().iter().map(|w| w.to_string()).collect();
    assert_eq!(
        w,
        [
            "test.urdf: joint 'mount': <mimic> (of 'j1') in a fixed joint is ignored: a fixed \
          joint has no motion to couple"
        ]
    );
    let e = load_err(&with(r#"<mimic joint="j1" multiplier="2x"/>"#));
    assert!(matches!(e, ModelError::BadNumber { .. }), "{e:?}");
    // A moving joint's <axis> is still read and checked.
    let e = load_err(&PLAIN.replacen(r#"<axis xyz="0 1 1"/>"#, r#"<axis xyz="junk"/>"#, 1));
    assert!(e.to_string().contains("joint 'j1' <axis>"), "{e}");
}

#[test]
fn numbers_read_as_f64_from_str() {
    // Surrounding whitespace, a sign, exponent forms and a bare trailing dot.
    let xml = PLAIN
        .replacen(r#"<mass value="0.7"/>"#, r#"<mass value="  +7e-1 "/>"#, 1)
        .replacen(r#"ixx="0.004""#, r#"ixx="4E-3""#, 1)
        .replacen(
            r#"<origin xyz="0.6 0 0"/>"#,
            "<origin xyz=\" 6e-1\t0.  -0 \"/>",
            1,
        );
    let m = load(&xml);
    assert_eq!(m.params(), load(PLAIN).params());
    assert_eq!(terms(&m), terms(&load(PLAIN)));
    // Infinite limits are accepted, NaN ones are not.
    let m = load(&PLAIN.replacen(r#"effort="50""#, r#"effort="inf""#, 1));
    assert_eq!(m.limits(1).effort, f64::INFINITY);
    let e = load_err(&PLAIN.replacen(r#"effort="50""#, r#"effort="NaN""#, 1));
    assert!(matches!(e, ModelError::NonFinite { .. }), "{e:?}");
    assert!(
        e.to_string().contains("joint 'j2' <limit> (line 16)"),
        "{e}"
    );
}

#[test]
fn defaults_of_omitted_values() {
    // No <origin>, <axis>, <limit>, <dynamics>: origin zero, axis 1 0 0, limits 0.
    let xml = r#"<robot name="d"><link name="a"/><link name="b"><inertial><mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/></inertial></link>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint></robot>"#;
    let m = load(xml);
    assert_eq!(m.joint(0).axis.vector(), nalgebra::Vector3::x());
    assert_eq!(m.joint(0).placement.trans, nalgebra::Vector3::zeros());
    let l = m.limits(0);
    assert_eq!(
        (l.lower, l.upper, l.effort, l.velocity),
        (0.0, 0.0, 0.0, 0.0)
    );
    assert_eq!((m.friction(0).damping, m.friction(0).friction), (0.0, 0.0));
    // A <limit> of URDF 1.0 needs velocity; the other three default to 0.
    let e = load_err(&xml.replacen("</joint>", r#"<limit effort="1"/></joint>"#, 1));
    assert!(
        e.to_string()
            .contains("joint 'j' <limit> (line 3): the attribute velocity is missing"),
        "{e}"
    );
    // Inside <inertial>, <mass> and <inertia> are required.
    let e = load_err(&xml.replacen(r#"<mass value="1"/>"#, "", 1));
    assert!(
        e.to_string()
            .contains("link 'b' <inertial>: no <mass> element"),
        "{e}"
    );
    let e = load_err(&xml.replacen(r#"iyy="2" "#, "", 1));
    assert!(
        e.to_string().contains("the attribute iyy is missing"),
        "{e}"
    );
}

#[test]
fn urdf_1_2_limits_default_to_infinite_and_are_checked() {
    let xml = |limit: &str| {
        format!(
            r#"<robot name="v" version="1.2"><link name="a"/><link name="b"><inertial><mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/></inertial></link>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/>{limit}</joint></robot>"#
        )
    };
    let l = *load(&xml("<limit/>")).limits(0);
    assert_eq!(
        (l.lower, l.upper, l.effort, l.velocity),
        (
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::INFINITY,
            f64::INFINITY
        )
    );
    let l = *load(&xml(r#"<limit lower="-1" effort="2"/>"#)).limits(0);
    assert_eq!((l.lower, l.upper, l.effort), (-1.0, f64::INFINITY, 2.0));
    for (limit, reason) in [
        (r#"<limit lower="1" upper="0"/>"#, "is below the lower"),
        (r#"<limit velocity="-1"/>"#, "velocity -1 is negative"),
        (r#"<limit jerk="-2"/>"#, "jerk -2 is negative"),
    ] {
        let e = load_err(&xml(limit));
        assert!(matches!(e, ModelError::NotUrdf { .. }), "{e:?}");
        assert!(e.to_string().contains(reason), "{e}");
    }
}

#[test]
fn quat_xyzw_from_urdf_1_1() {
    let xml = |version: &str, origin: &str| {
        format!(
            r#"<robot name="q"{version}><link name="a"/><link name="b"><inertial><origin xyz="0.1 0.2 0"/><mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/></inertial></link>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/>{origin}<axis xyz="0 0 1"/>
      <limit velocity="1"/></joint></robot>"#
        )
    };
    // The roll-pitch-yaw urdf-rs 0.10 computed for this quaternion.
    let rpy = r#"<origin rpy="0.3392926144540447 0.3212885892648104 0.6989996140390012"/>"#;
    let quat = r#"<origin quat_xyzw="0.1 0.2 0.3 0.9"/>"#;
    let from_quat = load(&xml(r#" version="1.1""#, quat));
    let from_rpy = load(&xml("", rpy));
    assert_eq!(
        from_quat.joint(0).placement.rot,
        from_rpy.joint(0).placement.rot
    );
    assert_eq!(terms1(&from_quat), terms1(&from_rpy));
    // Before 1.1 it is ignored (the origin stays unrotated) ...
    let old = load(&xml("", quat));
    assert_eq!(old.joint(0).placement.rot, nalgebra::Matrix3::identity());
    // ... and from 1.1 on it excludes rpy.
    let both = r#"<origin rpy="0 0 1" quat_xyzw="0 0 0 1"/>"#;
    let e = load_err(&xml(r#" version="1.1""#, both));
    assert!(e.to_string().contains("both rpy and quat_xyzw"), "{e}");
}

fn terms1(m: &Model<f64>) -> Vec<f64> {
    let mut data = Data::new(m);
    gravity(m, &mut data, &[0.4]).to_vec()
}

#[test]
fn mimic_is_read_with_its_multiplier_and_offset() {
    let xml = PLAIN.replacen(
        "</joint>\n  <link name=\"slider\">",
        "<mimic joint=\"j1\" multiplier=\"2\" offset=\"0.5\"/></joint>\n  <link name=\"slider\">",
        1,
    );
    let m = Model::from_urdf_str(&xml).unwrap();
    assert_eq!(m.joint_names(), ["j1"]);
    let mimic = &m.mimic_joints()[0];
    assert_eq!(
        (
            mimic.joint.as_str(),
            mimic.follows.as_str(),
            mimic.multiplier,
            mimic.offset
        ),
        ("j2", "j1", 2.0, 0.5)
    );
    // Defaults: multiplier 1, offset 0.
    let plain = xml.replacen(r#" multiplier="2" offset="0.5""#, "", 1);
    let mimic = Model::from_urdf_str(&plain).unwrap().mimic_joints()[0].clone();
    assert_eq!((mimic.multiplier, mimic.offset), (1.0, 0.0));
    // Its numbers are checked like every number read.
    let e = load_err(&xml.replacen(r#"multiplier="2""#, r#"multiplier="2x""#, 1));
    assert!(matches!(e, ModelError::BadNumber { .. }), "{e:?}");
    assert!(e.to_string().contains("joint 'j2' <mimic>"), "{e}");
    let e = load_err(&xml.replacen(r#"joint="j1" "#, "", 1));
    assert!(
        e.to_string().contains("the attribute joint is missing"),
        "{e}"
    );
}
