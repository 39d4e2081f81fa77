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
//!   (default zero), `<axis xyz>` (default `1 0 0`), `<limit lower upper effort velocity>`,
//!   `<dynamics damping friction>` (default 0) and `<mimic joint multiplier offset>`.
//!
//! Numbers are parsed with Rust's `f64` `FromStr` on whitespace-separated tokens; a token
//! that does not parse (`1.0abc`), a wrong component count, NaN, or an infinity where a
//! finite value is needed (all but `<limit>` and `<mimic>`) is an error naming the link or
//! joint, the element, its line and the attribute. Every element read may appear once in
//! its parent; a second one is an error.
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

use crate::error::ModelError;
use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};

/// Position and orientation of a URDF `<origin>`: translation `xyz` and roll-pitch-yaw.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Pose {
    /// Translation.
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw (fixed axes x, y, z).
    pub rpy: [f64; 3],
}

/// `<inertial>`: centre-of-mass frame, mass and inertia about the centre of mass in it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Inertial {
    /// Pose of the centre-of-mass frame in the link frame.
    pub origin: Pose,
    /// Mass.
    pub mass: f64,
    /// `ixx, ixy, ixz, iyy, iyz, izz`.
    pub inertia: [f64; 6],
}

/// A top-level `<link>`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Link {
    /// Link name.
    pub name: String,
    /// Its `<inertial>`, if any.
    pub inertial: Option<Inertial>,
}

/// URDF joint types.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum JointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
    Spherical,
}

impl JointType {
    fn parse(s: &str) -> Option<JointType> {
        Some(match s {
            "revolute" => JointType::Revolute,
            "continuous" => JointType::Continuous,
            "prismatic" => JointType::Prismatic,
            "fixed" => JointType::Fixed,
            "floating" => JointType::Floating,
            "planar" => JointType::Planar,
            "spherical" => JointType::Spherical,
            _ => return None,
        })
    }
}

/// `<limit>`, defaults applied (see the module documentation).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Limit {
    pub lower: f64,
    pub upper: f64,
    pub effort: f64,
    pub velocity: f64,
}

/// `<dynamics>`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct JointDynamics {
    pub damping: f64,
    pub friction: f64,
}

/// `<mimic>`: this joint follows `multiplier * q(joint) + offset`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Mimic {
    pub joint: String,
    pub multiplier: Option<f64>,
    pub offset: Option<f64>,
}

/// A top-level `<joint>`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Joint {
    pub name: String,
    pub joint_type: JointType,
    pub origin: Pose,
    pub parent: String,
    pub child: String,
    pub axis: [f64; 3],
    pub limit: Limit,
    pub dynamics: Option<JointDynamics>,
    pub mimic: Option<Mimic>,
}

/// A URDF document as read.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Robot {
    /// `<robot name>` (empty if absent).
    pub name: String,
    /// Links in document order.
    pub links: Vec<Link>,
    /// Joints in document order.
    pub joints: Vec<Joint>,
}

/// Deepest element nesting accepted: URDFs nest a few levels, and the reader keeps one
/// entry per open element.
pub(crate) const MAX_DEPTH: usize = 128;

/// URDF `version` as (major, minor); missing or malformed reads as 1.0 (as urdfdom).
fn parse_version(v: Option<&str>) -> (u32, u32) {
    v.and_then(|v| {
        let (major, minor) = v.trim().split_once('.')?;
        Some((major.parse().ok()?, minor.parse().ok()?))
    })
    .unwrap_or((1, 0))
}

/// Converts a quaternion (x, y, z, w) to roll, pitch, yaw as urdfdom_headers'
/// `Rotation::getRPY` (and urdf-rs) do.
fn quaternion_to_rpy([x, y, z, w]: [f64; 4]) -> [f64; 3] {
    let norm = (x * x + y * y + z * z + w * w).sqrt();
    let [x, y, z, w] = if norm > 0.0 {
        [x / norm, y / norm, z / norm, w / norm]
    } else {
        [0.0, 0.0, 0.0, 1.0]
    };
    let sin_pitch = -2.0 * (x * z - w * y);
    if sin_pitch <= -0.99999 {
        [0.0, -std::f64::consts::FRAC_PI_2, 2.0 * x.atan2(-y)]
    } else if sin_pitch >= 0.99999 {
        [0.0, std::f64::consts::FRAC_PI_2, 2.0 * (-x).atan2(y)]
    } else {
        let (sqx, sqy, sqz, sqw) = (x * x, y * y, z * z, w * w);
        [
            (2.0 * (y * z + w * x)).atan2(sqw - sqx - sqy + sqz),
            sin_pitch.asin(),
            (2.0 * (x * y + w * z)).atan2(sqw + sqx - sqy - sqz),
        ]
    }
}

fn line_of(text: &str, pos: u64) -> usize {
    let pos = (pos as usize).min(text.len());
    text.as_bytes()[..pos]
        .iter()
        .filter(|b| **b == b'\n')
        .count()
        + 1
}

/// One element's attributes, decoded and unescaped, with what names it in errors.
struct Element<'a> {
    text: &'a str,
    file: &'a str,
    /// `link 'arm'` or `joint 'j'` (the owner).
    owner: String,
    /// Element name.
    name: String,
    /// Byte offset of the element.
    pos: u64,
    attrs: Vec<(String, String)>,
}

impl Element<'_> {
    fn label(&self) -> String {
        format!(
            "{} <{}> (line {})",
            self.owner,
            self.name,
            line_of(self.text, self.pos)
        )
    }

    fn not_urdf(&self, what: &str) -> ModelError {
        ModelError::NotUrdf {
            file: self.file.to_string(),
            reason: format!("{}: {what}", self.label()),
        }
    }

    fn get(&self, name: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }

    fn required(&self, name: &str) -> Result<&str, ModelError> {
        self.get(name)
            .ok_or_else(|| self.not_urdf(&format!("the attribute {name} is missing")))
    }

    /// Parses `N` whitespace-separated numbers of attribute `name`, if present.
    fn numbers<const N: usize>(
        &self,
        name: &str,
        finite: bool,
    ) -> Result<Option<[f64; N]>, ModelError> {
        let Some(value) = self.get(name) else {
            return Ok(None);
        };
        let bad = || ModelError::BadNumber {
            file: self.file.to_string(),
            element: self.label(),
            attribute: name.to_string(),
            value: value.to_string(),
            expected: if N == 1 {
                "a number".to_string()
            } else {
                format!("{N} numbers")
            },
        };
        let mut out = [0.0; N];
        let mut k = 0;
        for tok in value.split_whitespace() {
            let x: f64 = tok.parse().map_err(|_| bad())?;
            if x.is_nan() || (finite && !x.is_finite()) {
                return Err(ModelError::NonFinite {
                    file: self.file.to_string(),
                    element: self.label(),
                    attribute: name.to_string(),
                    value: value.to_string(),
                });
            }
            if k < N {
                out[k] = x;
            }
            k += 1;
        }
        if k != N {
            return Err(bad());
        }
        Ok(Some(out))
    }

    fn number(&self, name: &str, finite: bool) -> Result<Option<f64>, ModelError> {
        Ok(self.numbers::<1>(name, finite)?.map(|[x]| x))
    }

    fn required_number(&self, name: &str) -> Result<f64, ModelError> {
        self.required(name)?;
        Ok(self.number(name, true)?.unwrap_or_default())
    }

    /// Reads `<origin xyz rpy quat_xyzw>` for URDF version `version`.
    fn pose(&self, version: (u32, u32)) -> Result<Pose, ModelError> {
        let xyz = self.numbers::<3>("xyz", true)?.unwrap_or_default();
        let rpy = self.numbers::<3>("rpy", true)?;
        let quat = self.numbers::<4>("quat_xyzw", true)?;
        let rpy = match (quat, version >= (1, 1)) {
            (Some(_), true) if rpy.is_some() => {
                return Err(self.not_urdf("both rpy and quat_xyzw are given; use one"));
            }
            (Some(q), true) => quaternion_to_rpy(q),
            _ => rpy.unwrap_or_default(),
        };
        Ok(Pose { xyz, rpy })
    }

    /// Reads `<limit>` for URDF version `version`.
    fn limit(&self, version: (u32, u32)) -> Result<Limit, ModelError> {
        let lower = self.number("lower", false)?;
        let upper = self.number("upper", false)?;
        let effort = self.number("effort", false)?;
        let velocity = self.number("velocity", false)?;
        let mut later = [0.0; 3];
        for (k, name) in ["acceleration", "deceleration", "jerk"].iter().enumerate() {
            later[k] = self.number(name, false)?.unwrap_or_default();
        }
        if version < (1, 2) {
            return Ok(Limit {
                lower: lower.unwrap_or_default(),
                upper: upper.unwrap_or_default(),
                effort: effort.unwrap_or_default(),
                velocity: velocity
                    .ok_or_else(|| self.not_urdf("the attribute velocity is missing"))?,
            });
        }
        if let (Some(lower), Some(upper)) = (lower, upper)
            && upper < lower
        {
            return Err(self.not_urdf(&format!(
                "upper position limit {upper} is below the lower position limit {lower}"
            )));
        }
        let named = [
            ("effort", effort.unwrap_or_default()),
            ("velocity", velocity.unwrap_or_default()),
        ];
        let later_named = ["acceleration", "deceleration", "jerk"]
            .into_iter()
            .zip(later);
        for (name, value) in named.into_iter().chain(later_named) {
            if value < 0.0 {
                return Err(self.not_urdf(&format!("{name} {value} is negative")));
            }
        }
        Ok(Limit {
            lower: lower.unwrap_or(f64::NEG_INFINITY),
            upper: upper.unwrap_or(f64::INFINITY),
            effort: effort.unwrap_or(f64::INFINITY),
            velocity: velocity.unwrap_or(f64::INFINITY),
        })
    }
}

/// Stores `value` in `slot` unless an element already filled it.
fn once<T>(slot: &mut Option<T>, value: T, e: &Element<'_>) -> Result<(), ModelError> {
    if slot.is_some() {
        return Err(e.not_urdf(&format!(
            "a second <{}> element; each may appear once here",
            e.name
        )));
    }
    *slot = Some(value);
    Ok(())
}

/// A link or joint being read, and the `<inertial>` of a link.
#[derive(Default)]
struct LinkParts {
    inertial: Option<Inertial>,
    open_inertial: Option<InertialParts>,
}

#[derive(Default)]
struct InertialParts {
    origin: Option<Pose>,
    mass: Option<f64>,
    inertia: Option<[f64; 6]>,
}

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
        let ev = reader.read_event().map_err(|err| {
            not_urdf(format!(
                "XML error near line {}: {err}",
                line_of(text, reader.error_position())
            ))
        })?;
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
        } else {
            read_part(&mut open, &mut e, depth, version)?;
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

/// Decodes one start tag (all its attributes, so malformed ones are errors anywhere).
fn element<'a>(
    e: &BytesStart<'_>,
    text: &'a str,
    file: &'a str,
    pos: u64,
    decoder: quick_xml::encoding::Decoder,
) -> Result<Element<'a>, ModelError> {
    let name = String::from_utf8_lossy(e.name().as_ref()).into_owned();
    let mut attrs = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| ModelError::NotUrdf {
            file: file.to_string(),
            reason: format!("malformed attribute: {err}"),
        })?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let v = a
            .decode_and_unescape_value(decoder)
            .map_err(|err| ModelError::NotUrdf {
                file: file.to_string(),
                reason: format!("attribute {key}: {err}"),
            })?;
        attrs.push((key, v.into_owned()));
    }
    Ok(Element {
        text,
        file,
        owner: String::new(),
        name,
        pos,
        attrs,
    })
}

/// Reads an element below a top-level link or joint (`depth` of its parent chain: 2 for
/// children of the link or joint, 3 for children of a link's `<inertial>`).
fn read_part(
    open: &mut Open,
    e: &mut Element<'_>,
    depth: usize,
    version: (u32, u32),
) -> Result<(), ModelError> {
    match open {
        Open::Link(name, parts) => {
            e.owner = format!("link '{name}'");
            match (depth, e.name.as_str(), &mut parts.open_inertial) {
                (2, "inertial", _) => {
                    if parts.inertial.is_some() {
                        return once(&mut parts.inertial, Inertial::default(), e);
                    }
                    parts.open_inertial = Some(InertialParts::default());
                }
                (3, "origin", Some(inl)) => once(&mut inl.origin, e.pose(version)?, e)?,
                (3, "mass", Some(inl)) => once(&mut inl.mass, e.required_number("value")?, e)?,
                (3, "inertia", Some(inl)) => {
                    let mut t = [0.0; 6];
                    for (k, a) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
                        .iter()
                        .enumerate()
                    {
                        t[k] = e.required_number(a)?;
                    }
                    once(&mut inl.inertia, t, e)?
                }
                _ => {}
            }
        }
        Open::Joint(name, _, parts) if depth == 2 => {
            e.owner = format!("joint '{name}'");
            match e.name.as_str() {
                "origin" => once(&mut parts.origin, e.pose(version)?, e)?,
                "parent" => once(&mut parts.parent, e.required("link")?.to_string(), e)?,
                "child" => once(&mut parts.child, e.required("link")?.to_string(), e)?,
                "axis" => {
                    e.required("xyz")?;
                    let xyz = e.numbers::<3>("xyz", true)?.unwrap_or_default();
                    once(&mut parts.axis, xyz, e)?
                }
                "limit" => once(&mut parts.limit, e.limit(version)?, e)?,
                "dynamics" => {
                    let d = JointDynamics {
                        damping: e.number("damping", true)?.unwrap_or_default(),
                        friction: e.number("friction", true)?.unwrap_or_default(),
                    };
                    once(&mut parts.dynamics, d, e)?
                }
                "mimic" => {
                    let m = Mimic {
                        joint: e.required("joint")?.to_string(),
                        multiplier: e.number("multiplier", false)?,
                        offset: e.number("offset", false)?,
                    };
                    once(&mut parts.mimic, m, e)?
                }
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
                    robot.joints.push(Joint {
                        joint_type,
                        origin: parts.origin.unwrap_or_default(),
                        parent,
                        child,
                        axis: parts.axis.unwrap_or([1.0, 0.0, 0.0]),
                        limit: parts.limit.unwrap_or_default(),
                        dynamics: parts.dynamics,
                        mimic: parts.mimic,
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
