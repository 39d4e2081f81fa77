//! What the URDF loader builds, checked by hand: parameters of a rotated inertial frame,
//! fixed-joint lumping (parallel-axis theorem), a fixed chain at the root, joint limits,
//! `<dynamics>`, continuous joints, names and topology.

use nalgebra::Vector3;
use optctl_dyn::algorithms::crba;
use optctl_dyn::{Data, Model};
use std::f64::consts::FRAC_PI_2;

const ROBOT: &str = r#"<?xml version="1.0"?>
<robot name="hand_checked">
  <link name="world"/>
  <joint name="mount" type="fixed">
    <parent link="world"/><child link="base"/>
    <origin xyz="0 0 1" rpy="0 0 0.3"/>
  </joint>
  <link name="base">
    <inertial><mass value="7"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <joint name="yaw" type="revolute">
    <parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit effort="12.5" lower="-1.5" upper="2.5" velocity="3.5"/>
    <dynamics damping="0.25" friction="0.75"/>
  </joint>
  <link name="arm">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 1.5707963267948966"/>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.035"/>
    </inertial>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="arm"/><child link="tool"/>
    <origin xyz="1 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool">
    <inertial><mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0025"/></inertial>
  </link>
  <joint name="spin" type="continuous">
    <parent link="tool"/><child link="wheel"/>
    <axis xyz="1 0 0"/>
    <limit effort="2" velocity="10"/>
  </joint>
  <link name="wheel">
    <inertial><mass value="0.1"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/></inertial>
  </link>
</robot>"#;

#[test]
fn names_topology_limits_and_friction() {
    let m = Model::from_urdf_str(ROBOT).unwrap();
    assert_eq!(m.name(), "hand_checked");
    assert_eq!(m.source(), "<string>");
    assert_eq!(m.base_name(), "world");
    assert_eq!(m.joint_names(), ["yaw", "spin"]);
    assert_eq!(m.body_names(), ["arm", "wheel"]);
    assert_eq!(m.merged_links(0), ["arm", "tool"]);
    assert_eq!(m.parents(), [None, Some(0)]);
    assert_eq!(m.joint_index("spin"), Some(1));
    assert_eq!(m.gravity(), Vector3::new(0.0, 0.0, -9.81));
    let l = m.limits(0);
    assert_eq!(
        (l.effort, l.lower, l.upper, l.velocity),
        (12.5, -1.5, 2.5, 3.5)
    );
    let l = m.limits(1);
    assert_eq!((l.effort, l.velocity), (2.0, 10.0));
    assert!(l.lower == f64::NEG_INFINITY && l.upper == f64::INFINITY);
    assert_eq!(
        (m.friction(0).damping, m.friction(0).friction),
        (0.25, 0.75)
    );
    assert_eq!((m.friction(1).damping, m.friction(1).friction), (0.0, 0.0));
    assert_eq!(m.param_names()[..3], ["arm.m", "arm.mcx", "arm.mcy"]);
    assert_eq!(m.param_names()[19], "wheel.Izz");
}

#[test]
fn parameters_of_rotated_and_lumped_inertias() {
    let m = Model::from_urdf_str(ROBOT).unwrap();
    let p = m.params();
    // arm: the inertial frame is turned by 90 deg about z, so (0.01, 0.03) swap axes:
    // about the COM in the link frame diag(0.03, 0.01, 0.035); COM at (0.5, 0, 0).
    // tool: mass 0.5 at (1, 0, 0), diag(0.001, 0.002, 0.0025).
    let (m1, c1, m2, c2) = (2.0, 0.5, 0.5, 1.0);
    let mass = m1 + m2;
    let mcx = m1 * c1 + m2 * c2;
    let ixx = 0.03 + 0.001;
    let iyy = 0.01 + m1 * c1 * c1 + 0.002 + m2 * c2 * c2;
    let izz = 0.035 + m1 * c1 * c1 + 0.0025 + m2 * c2 * c2;
    let want = [mass, mcx, 0.0, 0.0, ixx, 0.0, iyy, 0.0, 0.0, izz];
    for (k, (a, b)) in p[..10].iter().zip(&want).enumerate() {
        assert!((a - b).abs() < 1e-15, "arm param {k}: {a} vs {b}");
    }
    // wheel: its joint frame is the tool frame, so its parameters are its own.
    let want = [0.1, 0.0, 0.0, 0.0, 0.0004, 0.0, 0.0002, 0.0, 0.0, 0.0002];
    assert_eq!(p[10..], want);
    // M(q) of this arm: M_11 = Izz(arm+tool) + wheel about the yaw axis, which depends on
    // the spin angle only through the wheel's (symmetric) y/z inertia: constant here.
    let mut data = Data::new(&m);
    for q in [[0.0, 0.0], [0.7, FRAC_PI_2], [-1.2, 2.0]] {
        let mm = crba(&m, &mut data, &q);
        let wheel_zz = 0.0002 + 0.1 * c2 * c2;
        assert!(
            (mm[(0, 0)] - (izz + wheel_zz)).abs() < 1e-14,
            "{}",
            mm[(0, 0)]
        );
        assert!((mm[(1, 1)] - 0.0004).abs() < 1e-15);
        assert!(mm[(0, 1)].abs() < 1e-15);
    }
}

#[test]
fn the_fixed_chain_at_the_root_only_moves_the_joint_frame() {
    let m = Model::from_urdf_str(ROBOT).unwrap();
    let x = m.joint(0).placement;
    assert!((x.trans - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-15);
    let (s, c) = 0.3f64.sin_cos();
    assert!((x.rot[(0, 0)] - c).abs() < 1e-15 && (x.rot[(1, 0)] - s).abs() < 1e-15);
}

#[test]
fn changed_gravity() {
    let m = Model::from_urdf_str(ROBOT)
        .unwrap()
        .with_gravity([0.0, -9.81, 0.0]);
    assert_eq!(m.gravity(), Vector3::new(0.0, -9.81, 0.0));
}
