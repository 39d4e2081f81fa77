//! One module per `optctl` subcommand, and the URDF loading they share.
pub mod bench;
pub mod codegen;
pub mod dynamics;
pub mod regressor;
pub mod simulate;
pub mod synth;

use std::path::Path;

use optctl_dyn::{Model, UrdfOptions};

use crate::error::CliError;
use crate::output::write_warnings;

/// Loads the URDF of a command (`strict`: `--strict`), showing what the loader accepted
/// with a remark as `warning: ...` lines on stderr. A refused file is bad input.
pub fn load_urdf(path: &Path, strict: bool) -> Result<Model, CliError> {
    let options = UrdfOptions::default().strict(strict);
    let model =
        Model::from_urdf_file_with(path, &options).map_err(|e| CliError::input(e.to_string()))?;
    write_warnings(model.warnings());
    Ok(model)
}
