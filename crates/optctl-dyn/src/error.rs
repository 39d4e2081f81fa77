//! Why a model could not be built. Every message names the source (file path, or the label
//! given for an in-memory string), the element (link or joint name) and the reason.

use thiserror::Error;

/// A URDF that cannot become a rigid-body model, or parameters that do not describe one.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// The file could not be read.
    #[error("{file}: cannot read the file: {reason}")]
    Io {
        /// Source file.
        file: String,
        /// Operating-system message.
        reason: String,
    },
    /// Not well-formed XML, or not a `<robot>` document.
    #[error("{file}: not a URDF robot: {reason}")]
    NotUrdf {
        /// Source file.
        file: String,
        /// What is wrong.
        reason: String,
    },
    /// A numeric attribute that does not parse as a number (e.g. `1.0abc`) or has the wrong
    /// number of components.
    #[error("{file}: {element}: attribute {attribute}=\"{value}\" is not {expected}")]
    BadNumber {
        /// Source file.
        file: String,
        /// The owning link or joint and the XML element, e.g. `link 'arm' <inertia>`.
        element: String,
        /// Attribute name.
        attribute: String,
        /// The raw attribute text.
        value: String,
        /// What was expected, e.g. `3 numbers`.
        expected: String,
    },
    /// A number that parses but is NaN or infinite where a finite value is required.
    #[error("{file}: {element}: attribute {attribute}=\"{value}\" is not finite")]
    NonFinite {
        /// Source file.
        file: String,
        /// The owning link or joint and the XML element.
        element: String,
        /// Attribute name.
        attribute: String,
        /// The raw attribute text.
        value: String,
    },
    /// Two links or two joints share a name.
    #[error("{file}: duplicate {kind} name '{name}'")]
    DuplicateName {
        /// Source file.
        file: String,
        /// `link` or `joint`.
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A joint's `<parent>` or `<child>` names a link that does not exist.
    #[error("{file}: joint '{joint}': {role} link '{link}' does not exist")]
    MissingLink {
        /// Source file.
        file: String,
        /// Joint name.
        joint: String,
        /// `parent` or `child`.
        role: &'static str,
        /// The missing link name.
        link: String,
    },
    /// A link is the child of more than one joint (the links do not form a tree).
    #[error("{file}: link '{link}' is the child of several joints ('{first}' and '{second}')")]
    SeveralParents {
        /// Source file.
        file: String,
        /// Link name.
        link: String,
        /// First joint naming it as child.
        first: String,
        /// Second joint naming it as child.
        second: String,
    },
    /// The joints form a cycle.
    #[error("{file}: the joints form a cycle through link '{link}' (joint '{joint}')")]
    Cycle {
        /// Source file.
        file: String,
        /// A link on the cycle.
        link: String,
        /// A joint on the cycle.
        joint: String,
    },
    /// No link is without a parent joint.
    #[error("{file}: no root link: every link is the child of a joint")]
    NoRoot {
        /// Source file.
        file: String,
    },
    /// More than one link is without a parent joint.
    #[error("{file}: several root links ({roots}): the links must form one tree")]
    SeveralRoots {
        /// Source file.
        file: String,
        /// The root link names, comma separated.
        roots: String,
    },
    /// A floating, planar or spherical joint (or an unknown type).
    #[error(
        "{file}: joint '{joint}': joint type '{kind}' is not supported (supported: revolute, continuous, prismatic, fixed)"
    )]
    UnsupportedJoint {
        /// Source file.
        file: String,
        /// Joint name.
        joint: String,
        /// The URDF type.
        kind: String,
    },
    /// A `<mimic>` that cannot be resolved: a cycle, a joint that mimics itself, or a
    /// followed joint that is not a moving joint of the model.
    #[error("{file}: mimic joint '{joint}': {reason}")]
    MimicJoint {
        /// Source file.
        file: String,
        /// The mimic joint.
        joint: String,
        /// Why.
        reason: String,
    },
    /// A moving joint with a zero `<axis>`.
    #[error("{file}: joint '{joint}': the <axis> is zero")]
    ZeroAxis {
        /// Source file.
        file: String,
        /// Joint name.
        joint: String,
    },
    /// Physically impossible inertial data on one link: negative mass, an inertia tensor
    /// that is not positive semidefinite, or (strict mode) principal moments that violate
    /// the triangle inequality.
    #[error("{file}: link '{link}': {reason}")]
    BadInertia {
        /// Source file.
        file: String,
        /// Link name.
        link: String,
        /// What is wrong.
        reason: String,
    },
    /// Inertial data that make `M(q)` singular: a moving joint that moves no mass, or
    /// turns bodies with no moment of inertia about its axis.
    #[error("{file}: joint '{joint}' {reason} (body '{link}'{detail}): M(q) would be singular")]
    SingularMass {
        /// Source file.
        file: String,
        /// Joint name.
        joint: String,
        /// What the joint lacks, as a predicate: `moves no mass`, `turns no inertia about
        /// its axis (...)`.
        reason: &'static str,
        /// The body (child link) name.
        link: String,
        /// Extra information, e.g. a missing `<inertial>`.
        detail: String,
    },
    /// `M(q)` is singular although every joint moves mass: the motion of a joint repeats
    /// that of joints nearer the root (e.g. two coaxial joints with only massless links
    /// between them).
    #[error(
        "{file}: joint '{joint}' adds no motion of its own to the joints nearer the root{detail}: M(q) would be singular"
    )]
    DependentJoint {
        /// Source file.
        file: String,
        /// The joint whose motion is not independent.
        joint: String,
        /// Extra information, e.g. the massless links in between.
        detail: String,
    },
    /// Numbers so large that the rigid-body terms overflow (are not finite).
    #[error("{file}: {element}: {reason}")]
    Overflow {
        /// Source file.
        file: String,
        /// The link or joint concerned.
        element: String,
        /// What overflows.
        reason: String,
    },
    /// The tree has no revolute, continuous or prismatic joint.
    #[error("{file}: the robot has no moving (revolute, continuous or prismatic) joint")]
    NoMovingJoint {
        /// Source file.
        file: String,
    },
    /// A parameter vector of the wrong length.
    #[error("parameter vector has {got} values, the model needs {expected} (10 per body)")]
    ParamLength {
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// Parameters of one body that do not describe a physical rigid body.
    #[error("parameters of body '{body}' (theta[{offset}..{end}]): {reason}", end = offset + 10)]
    BadParams {
        /// Body (link) name.
        body: String,
        /// Offset of the body's ten parameters.
        offset: usize,
        /// What is wrong.
        reason: String,
    },
    /// A body handed to [`crate::ModelBuilder`] that does not fit the tree.
    #[error("model '{model}' (built in code): {reason}")]
    Builder {
        /// The model's name.
        model: String,
        /// What is wrong, naming the body or joint.
        reason: String,
    },
    /// A parameter override lists a different number of indices and values.
    #[error("parameter override has {indices} indices but {values} values")]
    OverrideLength {
        /// Number of indices.
        indices: usize,
        /// Number of values.
        values: usize,
    },
    /// A rotor armature vector that does not fit the model: wrong length, or a value that
    /// is negative or not finite (naming the joint).
    #[error("{file}: armature: {reason}")]
    Armature {
        /// Source file.
        file: String,
        /// What is wrong, naming the joint.
        reason: String,
    },
    /// A parameter index beyond the model's parameter vector.
    #[error("parameter index {index} is out of range (the model has {count} parameters)")]
    ParamIndex {
        /// The index.
        index: usize,
        /// Number of parameters.
        count: usize,
    },
}

/// Why a dynamics evaluation ([`crate::Dynamics`], [`crate::LinearInParameters`]) failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DynError {
    /// `M(q)` is numerically not positive definite (forward dynamics).
    #[error(transparent)]
    NotPositiveDefinite(#[from] crate::algorithms::NotPositiveDefinite),
    /// A slice or matrix argument has the wrong size.
    #[error("{name} has length {got}, expected {expected}")]
    Length {
        /// The argument.
        name: &'static str,
        /// Expected length.
        expected: usize,
        /// Given length.
        got: usize,
    },
    /// A parameter override or column selection that does not fit the model.
    #[error(transparent)]
    Params(#[from] ModelError),
    /// World kinematics given to a model of another kinematic tree, or computed at
    /// another state ([`crate::algorithms::WorldKinematics::matches`]).
    #[error("the world kinematics are of another kinematic tree or state")]
    Kinematics,
}

/// `Ok` if `s` has length `n`, else [`DynError::Length`] naming the argument.
#[inline]
pub fn check_length<T>(name: &'static str, s: &[T], n: usize) -> Result<(), DynError> {
    if s.len() == n {
        Ok(())
    } else {
        Err(DynError::Length {
            name,
            expected: n,
            got: s.len(),
        })
    }
}
