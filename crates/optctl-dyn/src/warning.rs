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
