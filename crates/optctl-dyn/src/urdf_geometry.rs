//! The drawable geometry of a URDF: per link its `<visual>` and `<collision>` elements
//! (origin, box, cylinder, sphere or mesh with filename and scale, and the visual's
//! material color), and the resolution of mesh file names as ROS does. Read in its own pass
//! over the document; the dynamics model ignores all of it.
//!
//! - `<material>` of a visual: its own `<color rgba>`, else the robot-level `<material
//!   name>` of that name; none is `None`.
//! - Mesh names: `package://NAME/rest` is looked up in each mesh directory `DIR` in turn
//!   as `DIR/NAME/rest`, then `DIR/rest` (ROS resolves `NAME` to its package directory);
//!   `file:///abs` is the absolute path; any other name is relative to the URDF's
//!   directory. See [`resolve_mesh`].

use crate::error::ModelError;
use crate::spatial::{Transform, rpy_to_matrix};
use nalgebra::Vector3;
use std::path::{Path, PathBuf};

/// A URDF geometry primitive or mesh, in the frame of its element's `<origin>`.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// `<box size>`: edge lengths along x, y, z \[m\], centred at the origin.
    Box {
        /// Edge lengths.
        size: [f64; 3],
    },
    /// `<cylinder radius length>` about z, centred at the origin.
    Cylinder {
        /// Radius \[m\].
        radius: f64,
        /// Length along z \[m\].
        length: f64,
    },
    /// `<sphere radius>`.
    Sphere {
        /// Radius \[m\].
        radius: f64,
    },
    /// `<mesh filename scale>`: a mesh file (STL, OBJ, DAE), scaled per axis.
    Mesh {
        /// The file name as written (`package://...`, `file://...` or a relative path).
        filename: String,
        /// Scale factors (default 1 1 1).
        scale: [f64; 3],
    },
}

/// One `<visual>` or `<collision>`: placement in the link frame, shape and RGBA color.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    /// The element's `<origin>` in the link frame.
    pub origin: Transform<f64>,
    /// What to draw.
    pub shape: Shape,
    /// `<material>` color, red green blue alpha in `[0, 1]` (visuals only).
    pub color: Option<[f64; 4]>,
}

/// The geometry of one link.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct LinkGeometry {
    /// Link name.
    pub link: String,
    /// `<visual>` elements in document order.
    pub visuals: Vec<Geometry>,
    /// `<collision>` elements in document order.
    pub collisions: Vec<Geometry>,
}

/// Reads the geometry of every link of the URDF file `path`, in document order.
pub fn read_geometry_file(path: impl AsRef<Path>) -> Result<Vec<LinkGeometry>, ModelError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ModelError::Io {
        file: file.clone(),
        reason: e.to_string(),
    })?;
    read_geometry(&text, &file)
}

/// Reads the geometry of every link of the URDF document `xml` (`source` names it in
/// errors), in document order. Numbers are checked as by the dynamics reader; a
/// `<geometry>` without a known shape, or a shape without its required attribute, is an
/// error naming the link.
pub fn read_geometry(xml: &str, source: &str) -> Result<Vec<LinkGeometry>, ModelError> {
    crate::urdf_xml::read_geometry(xml, source)
}

/// Builds a placement from URDF `xyz` and `rpy`.
pub(crate) fn pose_transform(xyz: [f64; 3], rpy: [f64; 3]) -> Transform<f64> {
    Transform::new(rpy_to_matrix(rpy), Vector3::from(xyz))
}

/// The file a mesh name denotes (module docs), if it exists: `urdf_dir` is the directory
/// of the URDF file and `mesh_path` the directories searched for `package://` names.
pub fn resolve_mesh(filename: &str, urdf_dir: &Path, mesh_path: &[PathBuf]) -> Option<PathBuf> {
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, inner) = rest.split_once('/').unwrap_or((rest, ""));
        return mesh_path.iter().find_map(|dir| {
            [dir.join(package).join(inner), dir.join(inner)]
                .into_iter()
                .find(|p| !inner.is_empty() && p.is_file())
        });
    }
    let path = match filename.strip_prefix("file://") {
        Some(abs) => PathBuf::from(abs),
        None => urdf_dir.join(filename),
    };
    path.is_file().then_some(path)
}
