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

/// Loader options: `UrdfOptions::default()` and one setter per option, so that options
/// added later keep their defaults in existing code.
#[derive(Debug, Clone, Default, PartialEq)]
#[non_exhaustive]
pub struct UrdfOptions {
    /// Refuse what the default mode loads with a [`crate::ModelWarning`]: inertias whose
    /// principal moments violate the triangle inequality become
    /// [`crate::ModelError::BadInertia`]. Default `false`.
    pub strict: bool,
}

impl UrdfOptions {
    /// Sets [`UrdfOptions::strict`].
    pub fn strict(mut self, strict: bool) -> Self {
        self.strict = strict;
        self
    }
}
