//! Building a [`Model`] from a URDF. The document is read in one checked pass over its XML
//! (quick-xml) into the links and joints the dynamics use: robot name; per link the
//! `<inertial>` origin, mass and inertia; per joint name, type, parent, child, origin,
//! axis, limits, `<dynamics>` damping and friction and `<mimic>`. Visuals, collisions,
//! materials, Gazebo and transmission elements and anything unknown are skipped (see the
//! reader module, `urdf_xml/`, for the defaults, the URDF 1.1/1.2 rules and the number
//! checks).
//!
//! - Exactly one root link; revolute, continuous, prismatic and fixed joints; serial chains
//!   and branched trees. Floating, planar and spherical joints and a `<mimic>` on a moving
//!   joint are rejected (the reader drops a fixed joint's `<mimic>` with a warning).
//! - Joint order: depth-first from the root, the children of a link in document order of
//!   their joints.
//! - Links attached by fixed joints are merged into the moving body they hang from (their
//!   inertias lumped with the parallel-axis theorem, rotated `<inertial>` frames included);
//!   fixed joints at the root merge into the fixed base, whose inertia plays no role.
//! - Joint axes are normalized (a zero axis is an error); joint and inertial origins take
//!   `xyz` and `rpy`.
//! - Inertial data are checked per link ([`crate::model::check_rigid_body`]: mass `>= 0`,
//!   the tensor as written positive semidefinite, so point masses and rods load). What
//!   Pinocchio and urdfdom load as written loads as written with a warning, and
//!   [`UrdfOptions::strict`] refuses it: principal moments violating the triangle
//!   inequality ([`ModelWarning::TriangleInequality`]), a negative principal moment
//!   ([`ModelWarning::NotPositiveSemidefinite`]), and a joint that makes `M(q)` singular
//!   ([`ModelWarning::SingularMassMatrix`]: it moves no mass, e.g. a leaf link without
//!   `<inertial>`, turns no inertia about its axis, or repeats the motion of joints nearer
//!   the root, e.g. coaxial joints with only massless links between them, found by
//!   evaluating the rigid-body terms at a generic state). A negative mass is an error.
//! - Numbers so large that the rigid-body terms overflow at that state are errors.

use crate::error::ModelError;
use crate::joint::{Axis, Joint, JointKind};
use crate::mimic::{MimicMode, MimicSpec};
use crate::model::{
    BodySpec, JointFriction, JointLimits, Model, check_rigid_body, principal_moments,
    triangle_message, violates_triangle_inequality,
};
use crate::spatial::{Inertia, Transform, rpy_to_matrix, skew};
use crate::urdf_checks::{check_test_configuration, massless_joint};
use crate::urdf_options::UrdfOptions;
use crate::urdf_xml::{self, JointType, Robot, read_urdf};
use crate::warning::ModelWarning;
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;
use std::path::Path;

impl Model<f64> {
    /// Loads a URDF file with the default [`UrdfOptions`] (what it accepts with a remark is
    /// in [`Model::warnings`]).
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Model<f64>, ModelError> {
        Self::from_urdf_file_with(path, &UrdfOptions::default())
    }

    /// Loads a URDF file with `options` (e.g. strict mode).
    pub fn from_urdf_file_with(
        path: impl AsRef<Path>,
        options: &UrdfOptions,
    ) -> Result<Model<f64>, ModelError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ModelError::Io {
            file: file.clone(),
            reason: e.to_string(),
        })?;
        Self::from_urdf_str_with(&text, &file, options)
    }

    /// Loads a URDF document held in memory (errors name it `<string>`).
    pub fn from_urdf_str(xml: &str) -> Result<Model<f64>, ModelError> {
        Self::from_urdf_str_named(xml, "<string>")
    }

    /// Loads a URDF document held in memory; errors name it `source`.
    pub fn from_urdf_str_named(xml: &str, source: &str) -> Result<Model<f64>, ModelError> {
        Self::from_urdf_str_with(xml, source, &UrdfOptions::default())
    }

    /// Loads a URDF document held in memory with `options`; errors and warnings name it
    /// `source`.
    pub fn from_urdf_str_with(
        xml: &str,
        source: &str,
        options: &UrdfOptions,
    ) -> Result<Model<f64>, ModelError> {
        let robot = read_urdf(xml, source)?;
        build(&robot, source, options)
    }
}

/// The inertia of one URDF link about its own frame origin, in its frame (a link without
/// `<inertial>` has mass and inertia zero at the origin), and its `<inertia>` tensor as
/// written (about the centre of mass, in the `<inertial>` frame).
fn link_inertia(link: &urdf_xml::Link) -> (Inertia<f64>, Matrix3<f64>) {
    let inl = link.inertial.unwrap_or_default();
    let m = inl.mass;
    let [ixx, ixy, ixz, iyy, iyz, izz] = inl.inertia;
    let i_frame = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
    let r = rpy_to_matrix(inl.origin.rpy);
    let ic = r * i_frame * r.transpose();
    let ic = (ic + ic.transpose()) * 0.5;
    let c = Vector3::from(inl.origin.xyz);
    let s = skew(&c);
    let inertia = Inertia {
        mass: m,
        h: c * m,
        i: ic - s * s * m,
    };
    (inertia, i_frame)
}

fn origin(pose: &urdf_xml::Pose) -> Transform<f64> {
    Transform::new(rpy_to_matrix(pose.rpy), Vector3::from(pose.xyz))
}

fn build(robot: &Robot, file: &str, options: &UrdfOptions) -> Result<Model<f64>, ModelError> {
    let f = || file.to_string();
    let mut warnings = robot.warnings.clone();
    if robot.links.is_empty() {
        return Err(ModelError::NotUrdf {
            file: f(),
            reason: "no <link> element".into(),
        });
    }
    // Names.
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    for (k, l) in robot.links.iter().enumerate() {
        if link_index.insert(l.name.as_str(), k).is_some() {
            return Err(ModelError::DuplicateName {
                file: f(),
                kind: "link",
                name: l.name.clone(),
            });
        }
    }
    let mut joint_names: HashMap<&str, usize> = HashMap::new();
    for (k, j) in robot.joints.iter().enumerate() {
        if joint_names.insert(j.name.as_str(), k).is_some() {
            return Err(ModelError::DuplicateName {
                file: f(),
                kind: "joint",
                name: j.name.clone(),
            });
        }
    }
    // Joint types and references.
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for (k, j) in robot.joints.iter().enumerate() {
        use JointType as J;
        let kind = match j.joint_type {
            J::Floating => Some("floating"),
            J::Planar => Some("planar"),
            J::Spherical => Some("spherical"),
            _ => None,
        };
        if let Some(kind) = kind {
            return Err(ModelError::UnsupportedJoint {
                file: f(),
                joint: j.name.clone(),
                kind: kind.into(),
            });
        }
        let lookup = |name: &str, role: &'static str| {
            link_index
                .get(name)
                .copied()
                .ok_or_else(|| ModelError::MissingLink {
                    file: f(),
                    joint: j.name.clone(),
                    role,
                    link: name.to_string(),
                })
        };
        let p = lookup(&j.parent, "parent")?;
        let c = lookup(&j.child, "child")?;
        if let Some(other) = parent_joint[c] {
            return Err(ModelError::SeveralParents {
                file: f(),
                link: robot.links[c].name.clone(),
                first: robot.joints[other].name.clone(),
                second: j.name.clone(),
            });
        }
        parent_joint[c] = Some(k);
        children[p].push(k);
    }
    // Root.
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|k| parent_joint[*k].is_none())
        .collect();
    let root = match roots.as_slice() {
        [] => return Err(ModelError::NoRoot { file: f() }),
        [r] => *r,
        many => {
            let names: Vec<&str> = many.iter().map(|k| robot.links[*k].name.as_str()).collect();
            return Err(ModelError::SeveralRoots {
                file: f(),
                roots: names.join(", "),
            });
        }
    };

    // Depth-first traversal with an explicit stack. Each entry is a link still to visit
    // with its owning body (None: the base) and the pose of the link frame in that body's
    // frame; a link reached through a moving joint carries the new body, which gets its
    // index when the link is visited (pre-order).
    struct Visit {
        link: usize,
        owner: Owner,
    }
    enum Owner {
        Existing(Option<usize>, Transform<f64>),
        New(Box<BodySpec>),
    }
    let mut visited = vec![false; robot.links.len()];
    let mut bodies: Vec<BodySpec> = Vec::new();
    let mut stack = vec![Visit {
        link: root,
        owner: Owner::Existing(None, Transform::identity()),
    }];
    while let Some(visit) = stack.pop() {
        let link = &robot.links[visit.link];
        if visited[visit.link] {
            // Unreachable for a tree whose links have one parent each; kept for safety.
            return Err(ModelError::Cycle {
                file: f(),
                link: link.name.clone(),
                joint: parent_joint[visit.link]
                    .map(|k| robot.joints[k].name.clone())
                    .unwrap_or_default(),
            });
        }
        visited[visit.link] = true;
        let (body, pose) = match visit.owner {
            Owner::Existing(b, pose) => (b, pose),
            Owner::New(spec) => {
                bodies.push(*spec);
                (Some(bodies.len() - 1), Transform::identity())
            }
        };
        // This link's own inertia joins its owning body (the base's is irrelevant).
        if let Some(b) = body {
            let (inertia, i_written) = link_inertia(link);
            let m = inertia.mass;
            if !(m.is_finite()
                && inertia
                    .h
                    .iter()
                    .chain(inertia.i.iter())
                    .all(|x| x.is_finite()))
            {
                return Err(ModelError::Overflow {
                    file: f(),
                    element: format!("link '{}' <inertial>", link.name),
                    reason: "the inertial data overflow (mass times the squared centre-of-mass \
                             offset is not finite)"
                        .into(),
                });
            }
            let bad = |reason: String| ModelError::BadInertia {
                file: f(),
                link: link.name.clone(),
                reason,
            };
            if m == 0.0 && inertia.h != Vector3::zeros() {
                return Err(bad("zero mass with an offset centre of mass".into()));
            }
            // The tensor as written: its principal moments are those about the centre of
            // mass in any frame, without the rounding of a parallel-axis round trip.
            let offset = inertia.h.norm() / if m > 0.0 { m } else { 1.0 };
            let moments = match check_rigid_body(m, &i_written, offset) {
                Ok(moments) => Some(moments),
                // Not positive semidefinite (the mass is not negative): Pinocchio and
                // urdfdom load it as written.
                Err(_) if !options.strict && m >= 0.0 => {
                    warnings.push(ModelWarning::NotPositiveSemidefinite {
                        file: f(),
                        link: link.name.clone(),
                        moments: principal_moments(&i_written),
                    });
                    None
                }
                Err(reason) => return Err(bad(reason)),
            };
            if let Some(moments) = moments.filter(violates_triangle_inequality) {
                if options.strict {
                    return Err(bad(triangle_message(&moments)));
                }
                warnings.push(ModelWarning::TriangleInequality {
                    file: f(),
                    link: link.name.clone(),
                    moments,
                });
            }
            bodies[b].inertia += pose.act_inertia(&inertia);
            if bodies[b].body_name != link.name {
                bodies[b].merged_links.push(link.name.clone());
            }
        }
        // Children in document order: pushed in reverse so that the first pops first.
        for &k in children[visit.link].iter().rev() {
            let j = &robot.joints[k];
            let c = link_index[j.child.as_str()];
            let placement = pose.compose(&origin(&j.origin));
            use JointType as J;
            let kind = match j.joint_type {
                J::Revolute | J::Continuous => JointKind::Revolute,
                J::Prismatic => JointKind::Prismatic,
                _ => {
                    stack.push(Visit {
                        link: c,
                        owner: Owner::Existing(body, placement),
                    });
                    continue;
                }
            };
            let a = Vector3::from(j.axis);
            // Scaled first: the squared norm of a huge axis overflows, of a tiny one
            // underflows.
            let scale = a.amax();
            if scale == 0.0 {
                return Err(ModelError::ZeroAxis {
                    file: f(),
                    joint: j.name.clone(),
                });
            }
            let a = a / scale;
            let a = a / a.norm();
            let axis = if a == Vector3::x() {
                Axis::X
            } else if a == Vector3::y() {
                Axis::Y
            } else if a == Vector3::z() {
                Axis::Z
            } else {
                Axis::Dir(a)
            };
            let continuous = j.joint_type == J::Continuous;
            let spec = BodySpec {
                joint_name: j.name.clone(),
                body_name: robot.links[c].name.clone(),
                merged_links: vec![robot.links[c].name.clone()],
                parent: body,
                joint: Joint {
                    kind,
                    axis,
                    placement,
                },
                inertia: Inertia::zero(),
                limits: JointLimits {
                    effort: j.limit.effort,
                    lower: if continuous {
                        f64::NEG_INFINITY
                    } else {
                        j.limit.lower
                    },
                    upper: if continuous {
                        f64::INFINITY
                    } else {
                        j.limit.upper
                    },
                    velocity: j.limit.velocity,
                },
                friction: j
                    .dynamics
                    .as_ref()
                    .map(|d| JointFriction {
                        damping: d.damping,
                        friction: d.friction,
                    })
                    .unwrap_or_default(),
                mimic: match options.mimic {
                    MimicMode::Coupled => j.mimic.as_ref().map(|m| MimicSpec {
                        joint: m.joint.clone(),
                        multiplier: m.multiplier.unwrap_or(1.0),
                        offset: m.offset.unwrap_or(0.0),
                    }),
                    MimicMode::Independent => None,
                },
            };
            stack.push(Visit {
                link: c,
                owner: Owner::New(Box::new(spec)),
            });
        }
    }
    // Links never reached hang on a cycle detached from the root.
    if let Some(k) = visited.iter().position(|v| !v) {
        return Err(ModelError::Cycle {
            file: f(),
            link: robot.links[k].name.clone(),
            joint: parent_joint[k]
                .map(|j| robot.joints[j].name.clone())
                .unwrap_or_default(),
        });
    }
    if bodies.is_empty() {
        return Err(ModelError::NoMovingJoint { file: f() });
    }
    let mut model = Model::from_bodies(
        robot.name.clone(),
        file.to_string(),
        robot.links[root].name.clone(),
        bodies,
    )?;
    model.warnings = warnings;
    let singular = match massless_joint(&model, robot, file) {
        Some(e) => {
            check_test_configuration(&model, file)?;
            Some(e)
        }
        None => check_test_configuration(&model, file)?,
    };
    if let Some(e) = singular {
        let joint = match &e {
            ModelError::SingularMass { joint, .. } | ModelError::DependentJoint { joint, .. } => {
                joint.clone()
            }
            _ => String::new(),
        };
        if options.strict {
            return Err(e);
        }
        model.warnings.push(ModelWarning::SingularMassMatrix {
            file: f(),
            joint,
            cause: e.to_string(),
        });
    }
    Ok(model)
}
