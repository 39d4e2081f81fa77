//! How [`crate::Model::from_urdf_file_with`] reads a URDF.
//!
//! ```
//! use optctl_dyn::{Model, UrdfOptions};
//!
//! let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/panda_arm.urdf");
//! let model = Model::from_urdf_file_with(urdf, &UrdfOptions::default().strict(true))?;
//! assert!(model.warnings().is_empty());
//! # Ok::<(), optctl_dyn::ModelError>(())
//! ```

use crate::mimic::MimicMode;

/// Loader options: `UrdfOptions::default()` and one setter per option, so that options
/// added later keep their defaults in existing code.
#[derive(Debug, Clone, Default, PartialEq)]
#[non_exhaustive]
pub struct UrdfOptions {
    /// Refuse what the default mode loads with a [`crate::ModelWarning`]: inertias whose
    /// principal moments violate the triangle inequality become
    /// [`crate::ModelError::BadInertia`]. Default `false`.
    pub strict: bool,
    /// `<mimic>` joints coupled (default: the model's coordinates are the independent
    /// joints) or independent coordinates (see [`crate::mimic`]).
    pub mimic: MimicMode,
}

impl UrdfOptions {
    /// Sets [`UrdfOptions::mimic`].
    pub fn mimic(mut self, mode: MimicMode) -> Self {
        self.mimic = mode;
        self
    }
    /// Sets [`UrdfOptions::strict`].
    pub fn strict(mut self, strict: bool) -> Self {
        self.strict = strict;
        self
    }
}
