//! The plain structs the URDF reader fills: only what the dynamics use.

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
    pub(super) fn parse(s: &str) -> Option<JointType> {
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
    /// What the reader accepted with a remark (repeated elements, ignored `<mimic>`).
    pub warnings: Vec<crate::warning::ModelWarning>,
}
