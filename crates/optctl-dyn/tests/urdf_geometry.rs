//! URDF visual and collision geometry: shapes, origins, material colors (inline and
//! robot-level), mesh names, their resolution (relative, `package://` through mesh
//! directories, missing), and errors naming the link.

use optctl_dyn::urdf_geometry::{Shape, read_geometry, read_geometry_file, resolve_mesh};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const DOC: &str = r#"<robot name="r">
  <material name="blue"><color rgba="0 0 0.8 1"/></material>
  <link name="base">
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/>
      <geometry><box size="0.2 0.3 0.4"/></geometry>
      <material name="blue"/>
    </visual>
    <visual>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="red"><color rgba="1 0 0 0.5"/></material>
    </visual>
  </link>
  <link name="arm">
    <collision><geometry><cylinder radius="0.04" length="0.5"/></geometry></collision>
    <visual><geometry><mesh filename="meshes/arm.stl" scale="0.001 0.001 0.001"/></geometry></visual>
  </link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/></joint>
</robot>"#;

#[test]
fn reads_shapes_origins_and_colors() {
    let links = read_geometry(DOC, "doc.urdf").unwrap();
    assert_eq!(links.len(), 2);
    let base = &links[0];
    assert_eq!(base.link, "base");
    assert_eq!(base.visuals.len(), 2);
    assert_eq!(
        base.visuals[0].shape,
        Shape::Box {
            size: [0.2, 0.3, 0.4]
        }
    );
    assert_eq!(base.visuals[0].origin.trans.z, 0.1);
    // Yaw of 90 degrees: the link's x axis maps to y.
    assert!((base.visuals[0].origin.rot[(1, 0)] - 1.0).abs() < 1e-15);
    assert_eq!(base.visuals[0].color, Some([0.0, 0.0, 0.8, 1.0]));
    assert_eq!(base.visuals[1].shape, Shape::Sphere { radius: 0.05 });
    assert_eq!(base.visuals[1].color, Some([1.0, 0.0, 0.0, 0.5]));
    let arm = &links[1];
    assert!(arm.visuals[0].color.is_none());
    assert_eq!(
        arm.collisions[0].shape,
        Shape::Cylinder {
            radius: 0.04,
            length: 0.5
        }
    );
    assert_eq!(
        arm.visuals[0].shape,
        Shape::Mesh {
            filename: "meshes/arm.stl".into(),
            scale: [0.001; 3]
        }
    );
}

#[test]
fn panda_visuals_are_package_meshes() {
    let links = read_geometry_file(root().join("fixtures/panda_arm.urdf")).unwrap();
    let meshes: Vec<&str> = links
        .iter()
        .flat_map(|l| &l.visuals)
        .filter_map(|g| match &g.shape {
            Shape::Mesh { filename, .. } => Some(filename.as_str()),
            _ => None,
        })
        .collect();
    assert_eq!(meshes.len(), 11);
    assert!(
        meshes
            .iter()
            .all(|m| m.starts_with("package://example-robot-data/") && m.ends_with(".dae"))
    );
    assert_eq!(links[0].collisions.len(), 1);
}

#[test]
fn resolves_relative_and_package_names() {
    let dir = std::env::temp_dir().join(format!("optctl-geom-{}", std::process::id()));
    let pkg = dir.join("share/my_robot/meshes");
    std::fs::create_dir_all(&pkg).unwrap();
    std::fs::write(pkg.join("a.stl"), b"solid a\nendsolid a\n").unwrap();
    let share = vec![PathBuf::from("/nonexistent"), dir.join("share")];
    // DIR/NAME/rest.
    assert_eq!(
        resolve_mesh("package://my_robot/meshes/a.stl", Path::new("/"), &share),
        Some(pkg.join("a.stl"))
    );
    // DIR/rest.
    assert_eq!(
        resolve_mesh(
            "package://other/a.stl",
            Path::new("/"),
            std::slice::from_ref(&pkg)
        ),
        Some(pkg.join("a.stl"))
    );
    // Relative to the URDF directory, and file://.
    assert_eq!(
        resolve_mesh("meshes/a.stl", &dir.join("share/my_robot"), &[]),
        Some(pkg.join("a.stl"))
    );
    let abs = format!("file://{}", pkg.join("a.stl").display());
    assert_eq!(
        resolve_mesh(&abs, Path::new("/"), &[]),
        Some(pkg.join("a.stl"))
    );
    // Missing.
    assert_eq!(
        resolve_mesh("package://my_robot/meshes/b.stl", Path::new("/"), &share),
        None
    );
    assert_eq!(
        resolve_mesh("package://my_robot/meshes/a.stl", Path::new("/"), &[]),
        None
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_geometry_names_the_link() {
    let bad = r#"<robot name="r"><link name="l"><visual><geometry><cone r="1"/></geometry></visual></link></robot>"#;
    let err = read_geometry(bad, "bad.urdf").unwrap_err().to_string();
    assert!(
        err.contains("bad.urdf") && err.contains("link 'l'") && err.contains("cone"),
        "{err}"
    );
    let bad = r#"<robot name="r"><link name="l"><visual><geometry><sphere radius="x"/></geometry></visual></link></robot>"#;
    let err = read_geometry(bad, "bad.urdf").unwrap_err().to_string();
    assert!(err.contains("link 'l'") && err.contains("radius"), "{err}");
    let bad = r#"<robot name="r"><link name="l"><collision><origin xyz="0 0 0"/></collision></link></robot>"#;
    let err = read_geometry(bad, "bad.urdf").unwrap_err().to_string();
    assert!(err.contains("link 'l' <collision>"), "{err}");
}
