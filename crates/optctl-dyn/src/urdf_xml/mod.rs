//! Reading a URDF document (quick-xml events, one pass) into plain structs that hold only
//! what the dynamics use, checking every value it reads.
//!
//! Read (everything else is skipped without failing: `<visual>`, `<collision>`,
//! `<geometry>`, `<material>`, `<texture>`, `<gazebo>`, `<transmission>`, sensors,
//! `<calibration>`, `<safety_controller>`, unknown elements and attributes):
//!
//! - `<robot name version>`; its `<link>` and `<joint>` children, in document order.
//! - `<link name>` and its `<inertial>` with `<origin xyz rpy>` (default zero), `<mass
//!   value>` and `<inertia ixx ixy ixz iyy iyz izz>` (both required inside `<inertial>`).
//!   A link without `<inertial>` reads as mass 0, as in urdf-rs and urdfdom.
//! - `<joint name type>` with `<parent link>`, `<child link>` (required), `<origin>`
//!   (default zero), `<axis xyz>` (default `1 0 0`; moving joints only), `<limit lower
//!   upper effort velocity>`,
//!   `<dynamics damping friction>` (default 0) and `<mimic joint multiplier offset>`.
//!
//! Numbers are parsed with Rust's `f64` `FromStr` on whitespace-separated tokens; a token
//! that does not parse (`1.0abc`), a wrong component count, NaN, or an infinity where a
//! finite value is needed (all but `<limit>` and `<mimic>`) is an error naming the link or
//! joint, the element, its line and the attribute. Of an element read that appears again in
//! its parent only the first is read (as urdfdom, which never parses the others), with a
//! [`ModelWarning::RepeatedElement`]. A fixed joint's `<axis>` is not read (urdfdom reads
//! none), and its `<mimic>` is checked and then dropped with a
//! [`ModelWarning::MimicOnFixedJoint`].
//!
//! URDF versions (the `version` attribute of `<robot>`, default and fallback 1.0):
//! - `<origin quat_xyzw>` (1.1 and later) becomes `rpy` as in urdfdom's
//!   `Rotation::getRPY`; given together with `rpy` it is an error. Before 1.1 it is
//!   ignored (but still checked as four finite numbers).
//! - `<limit>` before 1.2: `lower`, `upper`, `effort` default to 0 and `velocity` is
//!   required. From 1.2 on, omitted limits are infinite (`lower` negative), `upper <
//!   lower` and negative `effort`, `velocity`, `acceleration`, `deceleration`, `jerk` are
//!   errors. A joint without `<limit>` has all four at 0.
//!
//! The document must be well-formed XML with exactly one root element, `<robot>`, nested at
//! most [`MAX_DEPTH`] levels; joint types other than revolute, continuous, prismatic,
//! fixed, floating, planar and spherical are refused here (the last three later, by the
//! model builder).

mod element;
mod geometry;
mod types;

use crate::error::ModelError;
use crate::warning::ModelWarning;
use element::{Element, element, first, line_of, next_event, parse_version};
pub(crate) use geometry::read_geometry;
use quick_xml::Reader;
use quick_xml::events::Event;
use types::Joint;
pub(crate) use types::{Inertial, JointDynamics, JointType, Limit, Link, Mimic, Pose, Robot};

/// Deepest element nesting accepted: URDFs nest a few levels, and the reader keeps one
/// entry per open element.
pub(crate) const MAX_DEPTH: usize = 128;

/// A top-level `<link>` being read: its finished `<inertial>`, or the one still open.
#[derive(Default)]
struct LinkParts {
    inertial: Option<Inertial>,
    open_inertial: Option<InertialParts>,
}

/// The children of an open `<inertial>` read so far.
#[derive(Default)]
struct InertialParts {
    origin: Option<Pose>,
    mass: Option<f64>,
    inertia: Option<[f64; 6]>,
}

/// The children of an open top-level `<joint>` read so far.
#[derive(Default)]
struct JointParts {
    origin: Option<Pose>,
    parent: Option<String>,
    child: Option<String>,
    axis: Option<[f64; 3]>,
    limit: Option<Limit>,
    dynamics: Option<JointDynamics>,
    mimic: Option<Mimic>,
}

/// The top-level element open at depth 1 (with its name, and the joint's type).
enum Open {
    Link(String, LinkParts),
    Joint(String, JointType, JointParts),
    Other,
}

/// Reads the URDF document `text` (`file` names the source in errors).
pub(crate) fn read_urdf(text: &str, file: &str) -> Result<Robot, ModelError> {
    let mut reader = Reader::from_str(text);
    let decoder = reader.decoder();
    let not_urdf = |reason: String| ModelError::NotUrdf {
        file: file.to_string(),
        reason,
    };
    let mut robot: Option<Robot> = None;
    let mut version = (1, 0);
    let mut depth = 0usize;
    let mut open = Open::Other;
    loop {
        let pos = reader.buffer_position();
        let ev = next_event(&mut reader, text, file)?;
        let (start, empty) = match &ev {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(_) => {
                depth = depth.saturating_sub(1);
                close(&mut robot, &mut open, depth, file)?;
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let mut e = element(start, text, file, pos, decoder)?;
        if depth == 0 {
            if robot.is_some() {
                return Err(not_urdf(format!(
                    "a second root element <{}> at line {}",
                    e.name,
                    line_of(text, pos)
                )));
            }
            if e.name != "robot" {
                return Err(not_urdf(format!(
                    "the root element is <{}>, expected <robot>",
                    e.name
                )));
            }
            version = parse_version(e.get("version"));
            robot = Some(Robot {
                name: e.get("name").unwrap_or_default().to_string(),
                links: Vec::new(),
                joints: Vec::new(),
                warnings: Vec::new(),
            });
        } else if depth == 1 {
            open = match e.name.as_str() {
                "link" => {
                    e.owner = "link".into();
                    Open::Link(e.required("name")?.to_string(), LinkParts::default())
                }
                "joint" => {
                    let name = e.get("name").unwrap_or_default().to_string();
                    let ty = e.get("type").unwrap_or_default();
                    let Some(ty) = JointType::parse(ty) else {
                        return Err(ModelError::UnsupportedJoint {
                            file: file.to_string(),
                            joint: name,
                            kind: ty.to_string(),
                        });
                    };
                    e.owner = "joint".into();
                    let name = e.required("name")?.to_string();
                    Open::Joint(name, ty, JointParts::default())
                }
                _ => Open::Other,
            };
        } else if let Some(robot) = robot.as_mut() {
            read_part(&mut open, &mut e, depth, version, &mut robot.warnings)?;
        }
        if empty {
            close(&mut robot, &mut open, depth, file)?;
        } else {
            if depth >= MAX_DEPTH {
                return Err(not_urdf(format!(
                    "elements nested more than {MAX_DEPTH} levels deep (<{}> at line {})",
                    e.name,
                    line_of(text, pos)
                )));
            }
            depth += 1;
        }
    }
    robot.ok_or_else(|| not_urdf("no XML element found".to_string()))
}

/// Reads an element below a top-level link or joint (`depth` of its parent chain: 2 for
/// children of the link or joint, 3 for children of a link's `<inertial>`). Of a repeated
/// element only the first is read, with a warning (as urdfdom).
fn read_part(
    open: &mut Open,
    e: &mut Element<'_>,
    depth: usize,
    version: (u32, u32),
    warnings: &mut Vec<ModelWarning>,
) -> Result<(), ModelError> {
    match open {
        Open::Link(name, parts) => {
            e.owner = format!("link '{name}'");
            let link = e.owner.clone();
            let inertial = format!("{link} <inertial>");
            let w = warnings;
            match (depth, e.name.as_str(), &mut parts.open_inertial) {
                (2, "inertial", _) => {
                    if parts.inertial.is_some() {
                        // Not opened: its children are skipped.
                        w.push(e.repeated(&link));
                    } else {
                        parts.open_inertial = Some(InertialParts::default());
                    }
                }
                (3, "origin", Some(inl)) => {
                    first(&mut inl.origin, e, &inertial, w, || e.pose(version))?
                }
                (3, "mass", Some(inl)) => first(&mut inl.mass, e, &inertial, w, || {
                    e.required_number("value")
                })?,
                (3, "inertia", Some(inl)) => first(&mut inl.inertia, e, &inertial, w, || {
                    let mut t = [0.0; 6];
                    for (k, a) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
                        .iter()
                        .enumerate()
                    {
                        t[k] = e.required_number(a)?;
                    }
                    Ok(t)
                })?,
                _ => {}
            }
        }
        Open::Joint(name, ty, parts) if depth == 2 => {
            e.owner = format!("joint '{name}'");
            let o = e.owner.clone();
            let w = warnings;
            match e.name.as_str() {
                "origin" => first(&mut parts.origin, e, &o, w, || e.pose(version))?,
                "parent" => first(&mut parts.parent, e, &o, w, || {
                    Ok(e.required("link")?.to_string())
                })?,
                "child" => first(&mut parts.child, e, &o, w, || {
                    Ok(e.required("link")?.to_string())
                })?,
                // urdfdom reads no axis of a fixed joint.
                "axis" if *ty != JointType::Fixed => first(&mut parts.axis, e, &o, w, || {
                    e.required("xyz")?;
                    Ok(e.numbers::<3>("xyz", true)?.unwrap_or_default())
                })?,
                "limit" => first(&mut parts.limit, e, &o, w, || e.limit(version))?,
                "dynamics" => first(&mut parts.dynamics, e, &o, w, || {
                    Ok(JointDynamics {
                        damping: e.number("damping", true)?.unwrap_or_default(),
                        friction: e.number("friction", true)?.unwrap_or_default(),
                    })
                })?,
                "mimic" => first(&mut parts.mimic, e, &o, w, || {
                    Ok(Mimic {
                        joint: e.required("joint")?.to_string(),
                        multiplier: e.number("multiplier", false)?,
                        offset: e.number("offset", false)?,
                    })
                })?,
                _ => {}
            }
        }
        _ => {}
    }
    Ok(())
}

/// Closes the element at `depth` (0: the root): completes an `<inertial>` or a top-level
/// link or joint.
fn close(
    robot: &mut Option<Robot>,
    open: &mut Open,
    depth: usize,
    file: &str,
) -> Result<(), ModelError> {
    match depth {
        1 => {
            let Some(robot) = robot.as_mut() else {
                return Ok(());
            };
            match std::mem::replace(open, Open::Other) {
                Open::Link(name, parts) => robot.links.push(Link {
                    name,
                    inertial: parts.inertial,
                }),
                Open::Joint(name, joint_type, parts) => {
                    let missing = |what: &str| ModelError::NotUrdf {
                        file: file.to_string(),
                        reason: format!("joint '{name}': no <{what}> element"),
                    };
                    let parent = parts.parent.clone().ok_or_else(|| missing("parent"))?;
                    let child = parts.child.clone().ok_or_else(|| missing("child"))?;
                    let mut mimic = parts.mimic;
                    if joint_type == JointType::Fixed
                        && let Some(m) = mimic.take()
                    {
                        robot.warnings.push(ModelWarning::MimicOnFixedJoint {
                            file: file.to_string(),
                            joint: name.clone(),
                            mimicked: m.joint,
                        });
                    }
                    robot.joints.push(Joint {
                        joint_type,
                        origin: parts.origin.unwrap_or_default(),
                        parent,
                        child,
                        axis: parts.axis.unwrap_or([1.0, 0.0, 0.0]),
                        limit: parts.limit.unwrap_or_default(),
                        dynamics: parts.dynamics,
                        mimic,
                        name,
                    });
                }
                Open::Other => {}
            }
        }
        2 => {
            if let Open::Link(name, parts) = open
                && let Some(inl) = parts.open_inertial.take()
            {
                let missing = |what: &str| ModelError::NotUrdf {
                    file: file.to_string(),
                    reason: format!("link '{name}' <inertial>: no <{what}> element"),
                };
                parts.inertial = Some(Inertial {
                    origin: inl.origin.unwrap_or_default(),
                    mass: inl.mass.ok_or_else(|| missing("mass"))?,
                    inertia: inl.inertia.ok_or_else(|| missing("inertia"))?,
                });
            }
        }
        _ => {}
    }
    Ok(())
}
