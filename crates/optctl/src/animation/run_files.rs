//! The files that make a run folder self-describing: `scenario.resolved.toml` (the
//! scenario as run, every file path made absolute) and `run.json` (`{"urdf": <absolute
//! path or null>, "scenario": "scenario.resolved.toml", "mesh_path": [...]}`), from which
//! `optctl animate RUN_DIR` rebuilds the page.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use toml::{Table, Value};

use crate::error::CliError;

/// File name of the resolved scenario in a run folder.
pub const RESOLVED: &str = "scenario.resolved.toml";

/// run.json.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunInfo {
    /// The URDF the page draws the plant from, absolute (`None` in run folders of other
    /// tools: nothing to draw).
    pub urdf: Option<PathBuf>,
    /// The resolved scenario, relative to the run folder.
    pub scenario: String,
    /// Mesh directories given with `--mesh-path`, absolute.
    pub mesh_path: Vec<PathBuf>,
    /// The plant is the paper's analytic arm: `urdf` is the file written for the page
    /// ([`super::paper_arm`]) and the logged q are the paper's absolute angles.
    #[serde(default)]
    pub paper_arm: bool,
}

/// `path` made absolute (against the working directory) and, when it exists, canonical.
pub fn absolute(path: &Path) -> PathBuf {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    abs.canonicalize().unwrap_or(abs)
}

/// Keys whose string values are files relative to the scenario (`plant.urdf`,
/// `controller.model.urdf`, `reference.file`): made absolute against `base`.
fn resolve_paths(table: &mut Table, base: &Path) {
    for (key, value) in table.iter_mut() {
        match value {
            Value::String(s) if key == "urdf" || key == "file" => {
                *s = absolute(&base.join(&*s)).display().to_string();
            }
            Value::Table(t) => resolve_paths(t, base),
            Value::Array(items) => {
                for item in items {
                    if let Value::Table(t) = item {
                        resolve_paths(t, base);
                    }
                }
            }
            _ => {}
        }
    }
}

/// Writes `scenario.resolved.toml` and `run.json` into `out` for the scenario `text`
/// (whose relative paths resolve against `base`); returns the plant's URDF, if any.
pub fn write_run_files(
    out: &Path,
    text: &str,
    base: &Path,
    mesh_path: &[PathBuf],
) -> Result<Option<PathBuf>, CliError> {
    let mut table: Table = text
        .parse()
        .map_err(|e| CliError::input(format!("scenario: {e}")))?;
    resolve_paths(&mut table, base);
    let plant = table.get("plant");
    let mut urdf = plant
        .and_then(|p| p.get("urdf"))
        .and_then(Value::as_str)
        .map(PathBuf::from);
    let paper_arm =
        plant.and_then(|p| p.get("model")).and_then(Value::as_str) == Some("paper-two-link");
    if paper_arm {
        let scenario = optctl_sim::Scenario::parse(text, "scenario")
            .map_err(|e| CliError::input(e.to_string()))?;
        let optctl_sim::ModelSpec::PaperTwoLink(spec) = &scenario.plant else {
            return Err(CliError::input(
                "scenario: plant.model is not the paper's arm",
            ));
        };
        let p = spec
            .params()
            .map_err(|e| CliError::input(format!("plant.{e}")))?;
        let path = out.join(super::paper_arm::URDF);
        std::fs::write(&path, super::paper_arm::urdf(&p))
            .map_err(|e| CliError::run(format!("{}: cannot write: {e}", path.display())))?;
        urdf = Some(absolute(&path));
    }
    let resolved = format!(
        "# The scenario as run by optctl simulate, file paths made absolute.\n{}",
        toml::to_string(&table).map_err(|e| CliError::run(format!("{RESOLVED}: {e}")))?
    );
    let info = RunInfo {
        urdf: urdf.clone(),
        scenario: RESOLVED.into(),
        mesh_path: mesh_path.iter().map(|p| absolute(p)).collect(),
        paper_arm,
    };
    let json = serde_json::to_string_pretty(&info).map_err(|e| CliError::run(e.to_string()))?;
    for (name, body) in [(RESOLVED, resolved), ("run.json", json + "\n")] {
        let path = out.join(name);
        std::fs::write(&path, body)
            .map_err(|e| CliError::run(format!("{}: cannot write: {e}", path.display())))?;
    }
    Ok(urdf)
}

/// Reads `run.json` of a run folder.
pub fn read_run_info(run_dir: &Path) -> Result<RunInfo, CliError> {
    let path = run_dir.join("run.json");
    let text = std::fs::read_to_string(&path).map_err(|e| {
        CliError::input(format!(
            "{}: cannot read ({e}); is {} a folder written by optctl simulate?",
            path.display(),
            run_dir.display()
        ))
    })?;
    serde_json::from_str(&text).map_err(|e| CliError::input(format!("{}: {e}", path.display())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_become_absolute_and_run_json_names_them() {
        let dir = std::env::temp_dir().join(format!("optctl-runfiles-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let text = "name = \"x\"\n[plant]\nmodel = \"urdf\"\nurdf = \"robot.urdf\"\n\
                    [controller.model]\nurdf = \"../c.urdf\"\n[reference]\nfile = \"w.csv\"\n";
        let urdf = write_run_files(&dir, text, Path::new("/data/s"), &[PathBuf::from("m")])
            .unwrap()
            .unwrap();
        assert_eq!(urdf, PathBuf::from("/data/s/robot.urdf"));
        let resolved: Table = std::fs::read_to_string(dir.join(RESOLVED))
            .unwrap()
            .parse()
            .unwrap();
        assert_eq!(
            resolved["controller"]["model"]["urdf"].as_str(),
            Some("/data/s/../c.urdf")
        );
        assert_eq!(
            resolved["reference"]["file"].as_str(),
            Some("/data/s/w.csv")
        );
        assert_eq!(resolved["name"].as_str(), Some("x"));
        let info = read_run_info(&dir).unwrap();
        assert_eq!(info.urdf, Some(urdf));
        assert_eq!(info.scenario, RESOLVED);
        assert!(info.mesh_path[0].is_absolute() && info.mesh_path[0].ends_with("m"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
