//! Models in code: [`ModelBuilder`] assembles a fixed-base kinematic tree from
//! [`BodySpec`]s, the same path the URDF loader takes, without writing URDF XML.
//!
//! ```
//! use optctl_dyn::builder::{BodySpec, ModelBuilder};
//! use optctl_dyn::joint::{Axis, Joint, JointKind};
//! use optctl_dyn::nalgebra::{Matrix3, Vector3};
//! use optctl_dyn::spatial::{Inertia, Transform};
//!
//! // A 1 kg link with its centre of mass 0.5 m out on +x and 0.01 kg m^2 about each
//! // axis through it, turning about +z (inertia about the joint origin: + m c^2 off x).
//! let link = Inertia::from_params(&[1.0, 0.5, 0.0, 0.0, 0.01, 0.0, 0.26, 0.0, 0.0, 0.26]);
//! let joint = Joint {
//!     kind: JointKind::Revolute,
//!     axis: Axis::Z,
//!     placement: Transform::identity(),
//! };
//! let mut b = ModelBuilder::new("pendulum");
//! let root = b.add_body(BodySpec::new("shoulder", "upper_arm", None, joint, link))?;
//! let elbow = Joint { placement: Transform::new(Matrix3::identity(), Vector3::new(1.0, 0.0, 0.0)), ..joint };
//! b.add_body(BodySpec::new("elbow", "forearm", Some(root), elbow, link))?;
//! let model = b.build()?;
//! assert_eq!(model.dof(), 2);
//! assert_eq!(model.param_names()[10], "forearm.m");
//! # Ok::<(), optctl_dyn::ModelError>(())
//! ```

use crate::error::ModelError;
use crate::joint::Joint;
use crate::mimic::MimicSpec;
use crate::model::{JointFriction, JointLimits, Model};
use crate::spatial::Inertia;
use nalgebra::Vector3;

/// One moving body: its joint (to the parent body, or to the fixed base for `parent =
/// None`), its spatial inertia about the joint frame origin, and the joint's limits and
/// friction.
#[derive(Clone, Debug)]
pub struct BodySpec {
    /// Name of the joint moving this body.
    pub joint_name: String,
    /// Name of the body (its link).
    pub body_name: String,
    /// Links lumped into the body (its own link first).
    pub merged_links: Vec<String>,
    /// Index of the parent body (`None`: the fixed base).
    pub parent: Option<usize>,
    /// The joint: kind, axis and the placement of its frame in the parent's frame.
    pub joint: Joint<f64>,
    /// Spatial inertia of the body in the joint frame (ten-parameter form).
    pub inertia: Inertia<f64>,
    /// Joint limits (default: unlimited).
    pub limits: JointLimits,
    /// Joint friction (default: none).
    pub friction: JointFriction,
    /// The joint this one mimics (default: none; see [`crate::mimic`]).
    pub mimic: Option<MimicSpec>,
}

impl BodySpec {
    /// A body without limits or friction, lumping only its own link.
    pub fn new(
        joint_name: impl Into<String>,
        body_name: impl Into<String>,
        parent: Option<usize>,
        joint: Joint<f64>,
        inertia: Inertia<f64>,
    ) -> Self {
        let body_name = body_name.into();
        BodySpec {
            joint_name: joint_name.into(),
            merged_links: vec![body_name.clone()],
            body_name,
            parent,
            joint,
            inertia,
            limits: JointLimits {
                effort: f64::INFINITY,
                lower: f64::NEG_INFINITY,
                upper: f64::INFINITY,
                velocity: f64::INFINITY,
            },
            friction: JointFriction::default(),
            mimic: None,
        }
    }
}

/// Builds a [`Model`] body by body. Bodies are numbered in the order they are added (a
/// parent before its children); [`ModelBuilder::build`] renumbers them depth-first (the
/// model's order, children in the order added) and checks them as the URDF loader does.
#[derive(Clone, Debug)]
pub struct ModelBuilder {
    name: String,
    base_name: String,
    gravity: Vector3<f64>,
    bodies: Vec<BodySpec>,
}

impl ModelBuilder {
    /// An empty model named `name`, base `"base"`, gravity `(0, 0, -9.81)`.
    pub fn new(name: impl Into<String>) -> Self {
        ModelBuilder {
            name: name.into(),
            base_name: "base".into(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
            bodies: Vec::new(),
        }
    }
    /// The name of the fixed base.
    pub fn base_name(mut self, name: impl Into<String>) -> Self {
        self.base_name = name.into();
        self
    }
    /// Gravity in the root frame.
    pub fn gravity(mut self, g: [f64; 3]) -> Self {
        self.gravity = Vector3::from(g);
        self
    }
    /// Adds a body and returns its index (for the `parent` of later bodies). Fails if the
    /// parent is not an earlier body, a name is taken, or a number is not finite.
    pub fn add_body(&mut self, body: BodySpec) -> Result<usize, ModelError> {
        let file = || format!("model '{}' (built in code)", self.name);
        let index = self.bodies.len();
        if let Some(p) = body.parent.filter(|&p| p >= index) {
            return Err(ModelError::Builder {
                model: self.name.clone(),
                reason: format!(
                    "body '{}' names parent {p}, but only bodies 0..{index} exist",
                    body.body_name
                ),
            });
        }
        for (kind, name, taken) in [
            (
                "joint",
                &body.joint_name,
                self.bodies.iter().any(|b| b.joint_name == body.joint_name),
            ),
            (
                "link",
                &body.body_name,
                self.bodies.iter().any(|b| b.body_name == body.body_name),
            ),
        ] {
            if taken || (kind == "link" && *name == self.base_name) {
                return Err(ModelError::DuplicateName {
                    file: file(),
                    kind,
                    name: name.clone(),
                });
            }
        }
        let x = &body.joint.placement;
        let finite = x.rot.iter().chain(x.trans.iter()).all(|v| v.is_finite())
            && body.joint.axis.vector().iter().all(|v| v.is_finite());
        if !finite {
            return Err(ModelError::Builder {
                model: self.name.clone(),
                reason: format!(
                    "joint '{}' has a non-finite placement or axis",
                    body.joint_name
                ),
            });
        }
        self.bodies.push(body);
        Ok(index)
    }
    /// The model: bodies in depth-first order, inertias checked as by
    /// [`Model::with_params`] (physical bodies, no joint moving zero mass). The returned
    /// model's body `i` is the `order()[i]`-th body added; with bodies added depth-first
    /// (every chain) the order is unchanged.
    pub fn build(self) -> Result<Model<f64>, ModelError> {
        if self.bodies.is_empty() {
            return Err(ModelError::NoMovingJoint {
                file: format!("model '{}' (built in code)", self.name),
            });
        }
        let order = self.order();
        let mut new_index = vec![0; order.len()];
        for (i, &old) in order.iter().enumerate() {
            new_index[old] = i;
        }
        let bodies: Vec<BodySpec> = order
            .iter()
            .map(|&old| {
                let mut b = self.bodies[old].clone();
                b.parent = b.parent.map(|p| new_index[p]);
                b
            })
            .collect();
        let source = format!("{} (built in code)", self.name);
        let mut model = Model::from_bodies(self.name, source, self.base_name, bodies)?;
        model.gravity = self.gravity;
        model.with_params(&model.params())
    }
    /// Depth-first order of the bodies added (children in the order added).
    pub fn order(&self) -> Vec<usize> {
        let n = self.bodies.len();
        let mut out = Vec::with_capacity(n);
        let mut stack: Vec<usize> = (0..n)
            .rev()
            .filter(|&i| self.bodies[i].parent.is_none())
            .collect();
        while let Some(i) = stack.pop() {
            out.push(i);
            stack.extend((0..n).rev().filter(|&k| self.bodies[k].parent == Some(i)));
        }
        out
    }
}
