//! Forward kinematics of every URDF link: the placement (rotation and translation) of each
//! link frame in the root link's frame at a coordinate vector `q`, links attached by fixed
//! joints (tool flanges, end-effector frames, sensors) included. This is Pinocchio's
//! `framesForwardKinematics` for the BODY frames.
//!
//! Algorithm. The bodies' poses come from the recursion `0X_i = 0X_p(i) pX_i(q_i)`,
//! `pX_i(q_i) = placement_i XJ_i(q_i)` ([`crate::algorithms::forward_kinematics`]; in a
//! coupled model a mimic joint's angle is `multiplier * q[source] + offset`, see
//! [`crate::mimic`]). A link merged into body `b` through fixed joints sits at the
//! constant offset `bX_l`, the product of the fixed joints' `<origin>`s from the body's
//! link down to `l`, so `0X_l = 0X_b bX_l`; a link fixed to the root has `0X_l = bX_l`.
//!
//! [`LinkFrames`] is built once from the model and its URDF (the offsets), a
//! [`LinkPoses`] workspace holds the result, and [`link_poses`] allocates nothing.
//!
//! ```
//! use optctl_dyn::forward_kinematics::{LinkFrames, LinkPoses, link_poses};
//! use optctl_dyn::{Data, Model};
//!
//! let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/panda_arm.urdf");
//! let model = Model::from_urdf_file(urdf)?;
//! let frames = LinkFrames::from_urdf_file(&model, urdf)?;
//! let (mut data, mut poses) = (Data::new(&model), LinkPoses::new(&frames));
//! let q = [0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.8];
//! let flange = frames.index("panda_link8").unwrap();
//! let x = &link_poses(&model, &frames, &mut data, &mut poses, &q)[flange];
//! assert!(x.trans.z > 0.3 && (x.rot.determinant() - 1.0).abs() < 1e-12);
//! # Ok::<(), optctl_dyn::ModelError>(())
//! ```

use crate::algorithms::forward_kinematics;
use crate::data::Data;
use crate::error::ModelError;
use crate::model::Model;
use crate::spatial::{Transform, rpy_to_matrix};
use crate::urdf_xml::{JointType, read_urdf};
use nalgebra::Vector3;
use std::collections::HashMap;
use std::path::Path;

/// Where every URDF link sits on a [`Model`]: its owning body (`None`: the fixed base) and
/// the constant placement of the link frame in that body's frame. Links are in depth-first
/// order from the root (children in document order), so a link's parent link comes first.
#[derive(Clone, Debug)]
pub struct LinkFrames {
    names: Vec<String>,
    body: Vec<Option<usize>>,
    offset: Vec<Transform<f64>>,
    parent: Vec<Option<usize>>,
}

impl LinkFrames {
    /// Reads the links of the URDF file `path` that `model` was loaded from.
    pub fn from_urdf_file(model: &Model, path: impl AsRef<Path>) -> Result<Self, ModelError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ModelError::Io {
            file: file.clone(),
            reason: e.to_string(),
        })?;
        Self::from_urdf_str(model, &text, &file)
    }

    /// Reads the links of the URDF document `xml` (`source` names it in errors) that
    /// `model` was loaded from; a link of a moving joint that is not a body of `model` is
    /// an error.
    pub fn from_urdf_str(model: &Model, xml: &str, source: &str) -> Result<Self, ModelError> {
        let robot = read_urdf(xml, source)?;
        let mismatch = |reason: String| ModelError::NotUrdf {
            file: source.to_string(),
            reason,
        };
        let index: HashMap<&str, usize> = robot
            .links
            .iter()
            .enumerate()
            .map(|(k, l)| (l.name.as_str(), k))
            .collect();
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
        for (k, j) in robot.joints.iter().enumerate() {
            let p = *index.get(j.parent.as_str()).ok_or_else(|| {
                mismatch(format!("joint '{}': no parent link '{}'", j.name, j.parent))
            })?;
            children[p].push(k);
        }
        let root = *index
            .get(model.base_name())
            .ok_or_else(|| mismatch(format!("no root link '{}'", model.base_name())))?;
        let mut out = LinkFrames {
            names: Vec::new(),
            body: Vec::new(),
            offset: Vec::new(),
            parent: Vec::new(),
        };
        // (link, parent link index in `out`, owning body, offset in the body frame).
        let mut stack = vec![(root, None, None, Transform::identity())];
        while let Some((link, parent, body, offset)) = stack.pop() {
            if out.names.len() > robot.links.len() {
                return Err(mismatch("the links form a cycle".into()));
            }
            let me = out.names.len();
            out.names.push(robot.links[link].name.clone());
            out.body.push(body);
            out.offset.push(offset);
            out.parent.push(parent);
            for &k in children[link].iter().rev() {
                let j = &robot.joints[k];
                let c = *index.get(j.child.as_str()).ok_or_else(|| {
                    mismatch(format!("joint '{}': no child link '{}'", j.name, j.child))
                })?;
                let origin =
                    Transform::new(rpy_to_matrix(j.origin.rpy), Vector3::from(j.origin.xyz));
                if j.joint_type == JointType::Fixed {
                    stack.push((c, Some(me), body, offset.compose(&origin)));
                } else {
                    let b = model
                        .body_names()
                        .iter()
                        .position(|n| n == &j.child)
                        .ok_or_else(|| {
                            mismatch(format!(
                                "link '{}' of joint '{}' is not a body of the model '{}'",
                                j.child,
                                j.name,
                                model.name()
                            ))
                        })?;
                    stack.push((c, Some(me), Some(b), Transform::identity()));
                }
            }
        }
        Ok(out)
    }

    /// Number of links.
    pub fn len(&self) -> usize {
        self.names.len()
    }
    /// Whether there is no link (never, for a loaded model).
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }
    /// Link names, depth-first from the root.
    pub fn names(&self) -> &[String] {
        &self.names
    }
    /// Index of a link by name.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
    /// The body link `k` is rigidly attached to (`None`: the fixed base).
    pub fn body(&self, k: usize) -> Option<usize> {
        self.body[k]
    }
    /// The constant placement `bX_l` of link `k` in its body's frame.
    pub fn offset(&self, k: usize) -> &Transform<f64> {
        &self.offset[k]
    }
    /// The parent link of link `k` (`None`: the root).
    pub fn parent(&self, k: usize) -> Option<usize> {
        self.parent[k]
    }
}

/// The workspace of [`link_poses`]: one placement per link.
#[derive(Clone, Debug)]
pub struct LinkPoses {
    poses: Vec<Transform<f64>>,
}

impl LinkPoses {
    /// A workspace for the links of `frames`.
    pub fn new(frames: &LinkFrames) -> Self {
        LinkPoses {
            poses: vec![Transform::identity(); frames.len()],
        }
    }
    /// The placements of the last [`link_poses`] call.
    pub fn poses(&self) -> &[Transform<f64>] {
        &self.poses
    }
}

/// The placement `0X_l(q)` of every link frame in the root link's frame (module docs for
/// the algorithm), in the order of [`LinkFrames::names`]; `q` has [`Model::dof`] entries
/// (the coordinates, mimic joints following them in a coupled model). Uses `data`'s
/// body-pose buffers and allocates nothing.
///
/// # Panics
/// If `q.len() != model.dof()` or `poses` was made for other frames.
pub fn link_poses<'a>(
    model: &Model,
    frames: &LinkFrames,
    data: &mut Data<f64>,
    poses: &'a mut LinkPoses,
    q: &[f64],
) -> &'a [Transform<f64>] {
    assert!(
        q.len() == model.dof(),
        "q has length {}, the model has {} joints",
        q.len(),
        model.dof()
    );
    assert_eq!(
        poses.poses.len(),
        frames.len(),
        "a workspace of other frames"
    );
    forward_kinematics(model, data, q);
    for (k, x) in poses.poses.iter_mut().enumerate() {
        *x = match frames.body[k] {
            Some(b) => data.o_x[b].compose(&frames.offset[k]),
            None => frames.offset[k],
        };
    }
    &poses.poses
}
