//! Positive semidefinite inertias (point masses, rods, zero tensors with mass) and massless
//! bodies load wherever `M(q)` stays positive definite, with the numbers of a hand-derived
//! closed form; where a joint's subtree has no inertia about it, the error names the joint
//! and says why. The warnings of a file that needs several of the loader's allowances, and
//! strict mode refusing it.

use optctl_dyn::algorithms::{crba, gravity};
use optctl_dyn::{Data, Model, ModelError, ModelWarning, UrdfOptions};

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A planar arm turning about y: link 1 a point mass `M1` at `L1` (zero tensor), link 2 a
/// thin rod of mass `M2` and length `L2` along x (zero moment about its own axis), and a
/// point mass `M3` fixed at the rod's end through a fixed joint (a tool with a zero tensor).
const M1: f64 = 1.5;
const L1: f64 = 0.7;
const M2: f64 = 2.0;
const L2: f64 = 0.5;
const M3: f64 = 0.25;

fn planar_arm() -> String {
    let rod = M2 * L2 * L2 / 12.0;
    format!(
        r#"<?xml version="1.0"?>
<robot name="planar">
  <link name="base"/>
  <joint name="shoulder" type="continuous"><parent link="base"/><child link="upper"/>
    <axis xyz="0 1 0"/></joint>
  <link name="upper"><inertial><origin xyz="{L1} 0 0"/><mass value="{M1}"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="elbow" type="continuous"><parent link="upper"/><child link="rod"/>
    <origin xyz="{L1} 0 0"/><axis xyz="0 1 0"/></joint>
  <link name="rod"><inertial><origin xyz="{half} 0 0"/><mass value="{M2}"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="{rod}" iyz="0" izz="{rod}"/></inertial></link>
  <joint name="tool_mount" type="fixed"><parent link="rod"/><child link="tool"/>
    <origin xyz="{L2} 0 0"/></joint>
  <link name="tool"><inertial><mass value="{M3}"/>
    <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
</robot>"#,
        half = L2 / 2.0
    )
}

/// M(q) and G(q) of [`planar_arm`] by hand. With x along the arm and rotations about +y, a
/// point at distance r along the arm at absolute angle a is at height z = -r sin a, so
/// U = -g sum m z-terms and G = dU/dq; the rod adds m2 L2^2 / 12 about its centre.
fn closed_form(q1: f64, q2: f64) -> ([[f64; 2]; 2], [f64; 2]) {
    let g = 9.81;
    let r2 = L2 / 2.0;
    let i2 = M2 * L2 * L2 / 12.0;
    let c2 = q2.cos();
    let m22 = M2 * r2 * r2 + i2 + M3 * L2 * L2;
    let m12 = m22 + (M2 * r2 + M3 * L2) * L1 * c2;
    let m11 = M1 * L1 * L1 + (M2 + M3) * L1 * L1 + 2.0 * (M2 * r2 + M3 * L2) * L1 * c2 + m22;
    let (ca, cb) = (q1.cos(), (q1 + q2).cos());
    let g2 = -g * (M2 * r2 + M3 * L2) * cb;
    let g1 = -g * (M1 + M2 + M3) * L1 * ca + g2;
    ([[m11, m12], [m12, m22]], [g1, g2])
}

#[test]
fn point_masses_rods_and_zero_tensors_load_with_their_closed_form() {
    let model = Model::from_urdf_str_named(&planar_arm(), "planar.urdf").unwrap();
    assert_eq!(model.dof(), 2);
    assert!(model.warnings().is_empty(), "{:?}", model.warnings());
    assert_eq!(model.merged_links(1), ["rod", "tool"]);
    let mut data = Data::new(&model);
    for (q1, q2) in [(0.3, -1.1), (2.0, 0.4), (-0.7, 2.9)] {
        let (m_ref, g_ref) = closed_form(q1, q2);
        let m = crba(&model, &mut data, &[q1, q2]).clone();
        let g = gravity(&model, &mut data, &[q1, q2]).to_vec();
        for r in 0..2 {
            assert!(
                (g[r] - g_ref[r]).abs() <= 1e-13 * 30.0,
                "G{r}: {} vs {}",
                g[r],
                g_ref[r]
            );
            for c in 0..2 {
                let (a, b) = (m[(r, c)], m_ref[r][c]);
                assert!((a - b).abs() <= 1e-14 * 3.0, "M{r}{c}: {a} vs {b}");
            }
        }
    }
    // The same parameters are accepted again by with_params (the semidefinite bodies).
    let again = model.with_params(&model.params()).unwrap();
    assert_eq!(again.params(), model.params());
}

/// The error strict loading gives, after checking that default loading gives the model with
/// one warning, a singular M(q) (as Pinocchio loads it).
fn singular_err(xml: &str) -> ModelError {
    let m = Model::from_urdf_str_named(xml, "test.urdf").expect("loads with a warning");
    assert!(
        matches!(m.warnings(), [ModelWarning::SingularMassMatrix { .. }]),
        "{:?}",
        m.warnings()
    );
    match Model::from_urdf_str_with(xml, "test.urdf", &UrdfOptions::default().strict(true)) {
        Ok(m) => panic!(
            "strict: expected an error, got a model with {} joints",
            m.dof()
        ),
        Err(e) => e,
    }
}

fn robot(body: &str) -> String {
    format!(r#"<?xml version="1.0"?><robot name="r"><link name="base"/>{body}</robot>"#)
}

fn point_mass(link: &str, xyz: &str) -> String {
    format!(
        r#"<link name="{link}"><inertial><origin xyz="{xyz}"/><mass value="1"/>
        <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>"#
    )
}

fn joint(name: &str, ty: &str, parent: &str, child: &str, axis: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{ty}"><parent link="{parent}"/><child link="{child}"/>
        <axis xyz="{axis}"/><limit effort="1" lower="-1" upper="1" velocity="1"/></joint>"#
    )
}

#[test]
fn a_point_mass_on_the_axis_of_its_leaf_joint_is_singular() {
    let e = singular_err(&robot(
        &(joint("spin", "revolute", "base", "bob", "0 0 1") + &point_mass("bob", "0 0 0.4")),
    ));
    assert!(matches!(e, ModelError::SingularMass { .. }), "{e:?}");
    assert_eq!(
        e.to_string(),
        "test.urdf: joint 'spin' turns no inertia about its axis (the mass it moves lies on \
         the axis) (body 'bob'): M(q) would be singular"
    );
    // Off the axis it loads: M = m r^2.
    let m = Model::from_urdf_str(&robot(
        &(joint("spin", "revolute", "base", "bob", "0 0 1") + &point_mass("bob", "0.3 0 0.4")),
    ))
    .unwrap();
    let mm = crba(&m, &mut Data::new(&m), &[0.2]).clone();
    assert!((mm[(0, 0)] - 0.09).abs() < 1e-16, "{}", mm[(0, 0)]);
}

#[test]
fn a_subtree_lying_on_the_axis_at_every_configuration_is_singular() {
    // The revolute joint turns a massless link carrying a slider along its own axis with a
    // point mass on it: M_11 = 0 whatever q, found at the test configuration.
    let e = singular_err(&robot(
        &(joint("turn", "revolute", "base", "carrier", "0 0 1")
            + r#"<link name="carrier"/>"#
            + &joint("lift", "prismatic", "carrier", "bob", "0 0 1")
            + &point_mass("bob", "0 0 0.1")),
    ));
    assert!(matches!(e, ModelError::SingularMass { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.contains("joint 'turn' turns no inertia about its axis")
            && msg.contains("the bodies it moves lie on its axis at a test configuration"),
        "{msg}"
    );
}

#[test]
fn a_slider_whose_subtree_has_no_mass_is_singular() {
    let e = singular_err(&robot(
        &(joint("slide", "prismatic", "base", "disc", "1 0 0")
            + r#"<link name="disc"><inertial><mass value="0"/>
                 <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>"#),
    ));
    assert!(matches!(e, ModelError::SingularMass { .. }), "{e:?}");
    assert!(e.to_string().contains("joint 'slide' moves no mass"), "{e}");
}

#[test]
fn negative_moments_beyond_rounding_are_refused_in_strict_mode() {
    // -1e-6 with no offset of the centre of mass is no rounding of anything: refused in
    // strict mode, loaded as written with a warning otherwise (the joint turns the body
    // about x, where its moment is 1, so M(q) stays positive definite).
    let xml = robot(
        &(joint("spin", "revolute", "base", "b", "1 0 0")
            + r#"<link name="b"><inertial><mass value="1"/>
                 <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="-1e-6"/></inertial></link>"#),
    );
    let m = Model::from_urdf_str_named(&xml, "test.urdf").unwrap();
    match m.warnings() {
        [ModelWarning::NotPositiveSemidefinite { link, moments, .. }] => {
            assert_eq!(link, "b");
            assert_eq!(*moments, [-1e-6, 1.0, 1.0]);
        }
        w => panic!("{w:?}"),
    }
    let e = Model::from_urdf_str_with(&xml, "test.urdf", &UrdfOptions::default().strict(true))
        .unwrap_err();
    assert!(matches!(e, ModelError::BadInertia { .. }), "{e:?}");
    assert!(e.to_string().contains("not positive semidefinite"), "{e}");
    // with_params refuses the same body.
    let m = Model::from_urdf_str(&planar_arm()).unwrap();
    let mut theta = m.params();
    theta[10 + 9] = -1.0; // rod Izz
    let e = m.with_params(&theta).unwrap_err();
    assert!(e.to_string().contains("not positive semidefinite"), "{e}");
}

fn tolerant() -> std::path::PathBuf {
    root().join("fixtures/urdf-extra/tolerant_loading.urdf")
}

#[test]
fn the_warnings_name_the_file_the_element_and_the_reason() {
    let model = Model::from_urdf_file(tolerant()).unwrap();
    assert_eq!(
        model.joint_names(),
        ["j1_yaw", "j2_pitch", "j3_finger", "j4_pad"]
    );
    let file = tolerant().display().to_string();
    let got: Vec<String> = model.warnings().iter().map(|w| w.to_string()).collect();
    let repeated = |owner: &str, element: &str, line: usize| {
        format!(
            "{file}: {owner}: a second <{element}> (line {line}) is ignored; the first one is \
             used, as urdfdom does"
        )
    };
    let want = [
        repeated("joint 'j1_yaw'", "origin", 30),
        repeated("joint 'j1_yaw'", "axis", 32),
        repeated("joint 'j1_yaw'", "limit", 34),
        repeated("link 'link1' <inertial>", "mass", 39),
        repeated("link 'link1'", "inertial", 43),
        format!(
            "{file}: joint 'tool_joint': <mimic> (of 'j2_pitch') in a fixed joint is ignored: \
             a fixed joint has no motion to couple"
        ),
        format!(
            "{file}: link 'finger': principal moments 2.3006e-6, 3.4853e-6, 7.2659e-6 violate \
             the triangle inequality (I1 + I2 >= I3); loaded as written (strict mode refuses it)"
        ),
        // The all-equal tensor: two moments zero to rounding, reported as zero.
        format!(
            "{file}: link 'foot': principal moments 0.0000e0, 0.0000e0, 3.0000e-6 violate the \
             triangle inequality (I1 + I2 >= I3); loaded as written (strict mode refuses it)"
        ),
    ];
    assert_eq!(got, want);
}

#[test]
fn strict_mode_refuses_the_first_triangle_violation() {
    let strict = UrdfOptions::default().strict(true);
    let e = Model::from_urdf_file_with(tolerant(), &strict).unwrap_err();
    assert!(matches!(e, ModelError::BadInertia { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.contains("link 'finger'") && msg.contains("violate the triangle inequality"),
        "{msg}"
    );
}
