//! How the commands that take a URDF read it: `--mimic coupled|independent`, `--strict`.

use std::path::Path;

use optctl_dyn::{MimicMode, Model, UrdfOptions};
use serde::Serialize;

use crate::error::CliError;
use crate::output::write_warnings;

/// `--mimic` on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MimicArg {
    /// The model's coordinates are the independent joints; a `<mimic>` joint follows its
    /// joint (`q = multiplier * q_joint + offset`) and every term is in those coordinates.
    #[default]
    Coupled,
    /// Every mimic joint is a coordinate of its own (`<mimic>` is ignored).
    Independent,
}

/// The URDF reading options shared by `dynamics`, `regressor`, `codegen` and `bench`.
#[derive(clap::Args, Clone, Debug, Default)]
pub struct ModelArgs {
    /// Mimic joints: `coupled` (the model's coordinates are the independent joints) or
    /// `independent` (every mimic joint its own coordinate).
    #[arg(long, value_enum, default_value = "coupled")]
    pub mimic: MimicArg,
    /// Refuse what otherwise loads with a warning (inertias violating the triangle
    /// inequality).
    #[arg(long)]
    pub strict: bool,
}

impl ModelArgs {
    /// The library's options.
    pub fn options(&self) -> UrdfOptions {
        UrdfOptions::default()
            .mimic(match self.mimic {
                MimicArg::Coupled => MimicMode::Coupled,
                MimicArg::Independent => MimicMode::Independent,
            })
            .strict(self.strict)
    }

    /// Loads `path` with these options, showing what the loader accepted with a remark as
    /// `warning: ...` lines on stderr. A refused file is bad input (exit 2).
    pub fn load(&self, path: &Path) -> Result<Model, CliError> {
        let model = Model::from_urdf_file_with(path, &self.options())
            .map_err(|e| CliError::input(e.to_string()))?;
        write_warnings(model.warnings());
        Ok(model)
    }
}

/// One coupled mimic joint as printed in JSON: `{"joint", "follows", "multiplier", "offset"}`
/// (flattened onto the coordinate it follows).
#[derive(Serialize, Debug)]
pub struct MimicJson {
    /// The mimic joint.
    pub joint: String,
    /// The coordinate's joint it follows.
    pub follows: String,
    /// `q_joint = multiplier * q_follows + offset`.
    pub multiplier: f64,
    /// See `multiplier`.
    pub offset: f64,
}

/// The mimic joints of `model` for JSON output (empty when none).
pub fn mimic_json(model: &Model) -> Vec<MimicJson> {
    model
        .mimic_joints()
        .iter()
        .map(|m| MimicJson {
            joint: m.joint.clone(),
            follows: m.follows.clone(),
            multiplier: m.multiplier,
            offset: m.offset,
        })
        .collect()
}
