//! What the URDF loader accepted but had to decide or would refuse in strict mode: returned
//! as data by [`crate::Model::warnings`], never printed by the library. Each warning's
//! `Display` is one line naming the file, the link or joint, and the reason.

use std::fmt;

/// A warning about a loaded URDF.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ModelWarning {
    /// A link's principal moments of inertia (about its centre of mass) violate the
    /// triangle inequality `I1 + I2 >= I3` (typical of CAD exports): no mass distribution
    /// has them, but `M(q)` stays positive definite. Loaded as written (as urdfdom and
    /// Pinocchio do); [`crate::UrdfOptions::strict`] refuses them instead.
    TriangleInequality {
        /// Source file.
        file: String,
        /// Link name.
        link: String,
        /// The principal moments, ascending \[kg m^2\].
        moments: [f64; 3],
    },
    /// A link's rotational inertia about its centre of mass has a negative principal moment
    /// beyond rounding: no body has it, and `M(q)` may be indefinite. Loaded as written
    /// (as urdfdom and Pinocchio do); [`crate::UrdfOptions::strict`] refuses it instead.
    NotPositiveSemidefinite {
        /// Source file.
        file: String,
        /// Link name.
        link: String,
        /// The principal moments, ascending \[kg m^2\].
        moments: [f64; 3],
    },
    /// `M(q)` is singular: a moving joint moves no mass, turns no inertia about its axis, or
    /// repeats the motion of joints nearer the root (e.g. a hand of massless finger links).
    /// Loaded as written, as Pinocchio does: inverse dynamics, `M(q)`, the regressors and the
    /// control laws are defined; forward dynamics and simulating the model as a plant are
    /// not (they fail with an error). [`crate::UrdfOptions::strict`] refuses the file.
    SingularMassMatrix {
        /// Source file.
        file: String,
        /// The joint that makes `M(q)` singular.
        joint: String,
        /// Why, as the strict loader's error states it.
        cause: String,
    },
    /// An element that may appear once in its parent appears again (a second `<origin>`,
    /// `<axis>`, `<limit>`, `<inertial>`, ...): the first one is used and the later one is
    /// not read, as urdfdom does.
    RepeatedElement {
        /// Source file.
        file: String,
        /// The owner, e.g. `joint 'j1'` or `link 'arm' <inertial>`.
        owner: String,
        /// Element name, e.g. `origin`.
        element: String,
        /// Line of the ignored element.
        line: usize,
    },
    /// A `<mimic>` inside a fixed joint: a fixed joint has no coordinate to couple, so the
    /// element is ignored (its attributes are still checked, as urdfdom does).
    MimicOnFixedJoint {
        /// Source file.
        file: String,
        /// The fixed joint.
        joint: String,
        /// The joint its `<mimic>` names.
        mimicked: String,
    },
}

impl fmt::Display for ModelWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelWarning::TriangleInequality {
                file,
                link,
                moments,
            } => write!(
                f,
                "{file}: link '{link}': {}; loaded as written (strict mode refuses it)",
                crate::model::triangle_message(moments)
            ),
            ModelWarning::NotPositiveSemidefinite {
                file,
                link,
                moments,
            } => write!(
                f,
                "{file}: link '{link}': inertia tensor is not positive semidefinite (principal \
                 moments {:.4e}, {:.4e}, {:.4e}): no body has it and M(q) may be indefinite; \
                 loaded as written (strict mode refuses it)",
                moments[0], moments[1], moments[2]
            ),
            ModelWarning::SingularMassMatrix { cause, .. } => write!(
                f,
                "{cause}; loaded as written: inverse dynamics, M(q), the regressors and the \
                 control laws work, forward dynamics and simulation do not (strict mode \
                 refuses it)"
            ),
            ModelWarning::RepeatedElement {
                file,
                owner,
                element,
                line,
            } => write!(
                f,
                "{file}: {owner}: a second <{element}> (line {line}) is ignored; the first one \
                 is used, as urdfdom does"
            ),
            ModelWarning::MimicOnFixedJoint {
                file,
                joint,
                mimicked,
            } => write!(
                f,
                "{file}: joint '{joint}': <mimic> (of '{mimicked}') in a fixed joint is \
                 ignored: a fixed joint has no motion to couple"
            ),
        }
    }
}
