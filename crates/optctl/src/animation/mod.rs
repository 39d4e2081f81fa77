//! animation.html: a self-contained 3D animation of a run (no server, no network).
//!
//! The robot is drawn from its URDF geometry ([`scene`]) at link poses computed here by
//! forward kinematics ([`optctl_dyn::forward_kinematics`]) at [`FPS`] frames per second
//! from the logged trajectory ([`trajectory`], linear interpolation between log rows); the
//! reference pose `q_r` is drawn as a translucent ghost. The page ([`page`]) only places
//! links and draws the time series (q against q_r, tracking error, tau with effort limits,
//! V and V_X, thetahat with the true values when summary.json has them) with a cursor at
//! the shown time. Everything numeric is stored as little-endian `f32` in one base64 block
//! with a JSON layout.
//!
//! [`animate_run`] builds the page from a run folder ([`run_files`]: run.json,
//! scenario.resolved.toml, trajectory.csv, summary.json).

pub mod page;
pub mod paper_arm;
pub mod run_files;
pub mod scene;
pub mod trajectory;

use std::path::{Path, PathBuf};

use base64::Engine as _;
use optctl_dyn::forward_kinematics::LinkFrames;
use optctl_dyn::urdf_geometry::read_geometry_file;
use optctl_dyn::{MimicMode, Model, UrdfOptions};
use serde_json::{Value, json};

use crate::error::CliError;

/// Frames per second of the animation.
pub const FPS: f64 = 60.0;

/// Builds `out` (animation.html) from the run folder `run_dir`; `mesh_path` directories
/// are searched for `package://` meshes before those stored in run.json. Returns the
/// warnings (meshes not found) for the caller to print.
pub fn animate_run(
    run_dir: &Path,
    mesh_path: &[PathBuf],
    out: &Path,
) -> Result<Vec<String>, CliError> {
    let info = run_files::read_run_info(run_dir)?;
    let scenario_path = run_dir.join(&info.scenario);
    let scenario: toml::Table = std::fs::read_to_string(&scenario_path)
        .map_err(|e| CliError::input(format!("{}: cannot read: {e}", scenario_path.display())))?
        .parse()
        .map_err(|e| CliError::input(format!("{}: {e}", scenario_path.display())))?;
    let Some(urdf) = info.urdf.clone() else {
        return Err(CliError::input(format!(
            "{}: no URDF to draw the plant from",
            run_dir.join("run.json").display()
        )));
    };
    let mimic = match scenario
        .get("plant")
        .and_then(|p| p.get("mimic"))
        .and_then(toml::Value::as_str)
    {
        Some("independent") => MimicMode::Independent,
        _ => MimicMode::Coupled,
    };
    let input = |e: optctl_dyn::ModelError| CliError::input(e.to_string());
    let model =
        Model::from_urdf_file_with(&urdf, &UrdfOptions::default().mimic(mimic)).map_err(input)?;
    let frames = LinkFrames::from_urdf_file(&model, &urdf).map_err(input)?;
    let geometry = read_geometry_file(&urdf).map_err(input)?;
    let mut dirs: Vec<PathBuf> = mesh_path.iter().map(|p| run_files::absolute(p)).collect();
    dirs.extend(info.mesh_path.iter().cloned());
    let scene = scene::scene_geometry(&model, &frames, &geometry, &urdf, &dirs);
    let n = model.dof();
    let f = trajectory::read_frames(&run_dir.join("trajectory.csv"), n, FPS)?;

    // The binary block: robot poses, ghost poses, q, q_r, tau, V, V_X, thetahat.
    let mut bin: Vec<f32> = Vec::new();
    let pose = bin.len();
    // The paper's arm logs absolute angles; its URDF turns joint 2 relative to link 1.
    let (q_urdf, q_r_urdf) = if info.paper_arm {
        (
            paper_arm::relative_angles(&f.q),
            paper_arm::relative_angles(&f.q_r),
        )
    } else {
        (f.q.clone(), f.q_r.clone())
    };
    scene::append_poses(&model, &frames, &q_urdf, &mut bin);
    let ghost = bin.len();
    scene::append_poses(&model, &frames, &q_r_urdf, &mut bin);
    let block = |bin: &mut Vec<f32>, v: &[f64]| {
        let at = bin.len();
        bin.extend(v.iter().map(|x| *x as f32));
        at
    };
    let q = block(&mut bin, &f.q);
    let q_r = block(&mut bin, &f.q_r);
    let tau = block(&mut bin, &f.tau);
    let v = block(&mut bin, &f.v);
    let v_x = (!f.v_x.is_empty()).then(|| block(&mut bin, &f.v_x));
    let theta = (!f.theta_names.is_empty()).then(|| block(&mut bin, &f.theta));
    let bytes: Vec<u8> = bin.iter().flat_map(|x| x.to_le_bytes()).collect();

    let name = scenario
        .get("name")
        .and_then(toml::Value::as_str)
        .unwrap_or("scenario")
        .to_string();
    let effort: Vec<Value> = model
        .all_limits()
        .iter()
        .map(|l| {
            if l.effort.is_finite() && l.effort > 0.0 {
                json!(l.effort)
            } else {
                Value::Null
            }
        })
        .collect();
    let last_body = model.body_names()[model.nbodies() - 1].as_str();
    let data = json!({
        "name": name,
        "fps": FPS,
        "t0": f.t0,
        "frames": f.count,
        "joints": model.joint_names(),
        "prismatic": (0..n).map(|c| model.is_prismatic(c)).collect::<Vec<_>>(),
        "effort": effort,
        "links": scene.links,
        "meshes": scene.meshes,
        "path_link": frames.index(last_body).unwrap_or(frames.len() - 1),
        "theta_names": f.theta_names,
        "theta_true": true_values(run_dir, &f.theta_names),
        "layout": { "pose": pose, "ghost": ghost, "q": q, "qr": q_r, "tau": tau, "V": v,
                    "VX": v_x, "theta": theta },
        "bin": base64::engine::general_purpose::STANDARD.encode(bytes),
    });
    let html = page::page(&name, &data);
    std::fs::write(out, html)
        .map_err(|e| CliError::run(format!("{}: cannot write: {e}", out.display())))?;
    Ok(scene.warnings)
}

/// The true values of the estimates from summary.json's `thetahat` entries (`[{name,
/// true, ...}]`), in the order of `names`; `null` unless every estimate has one.
fn true_values(run_dir: &Path, names: &[String]) -> Value {
    let Ok(text) = std::fs::read_to_string(run_dir.join("summary.json")) else {
        return Value::Null;
    };
    let Ok(summary) = serde_json::from_str::<Value>(&text) else {
        return Value::Null;
    };
    let Some(entries) = summary.get("thetahat").and_then(Value::as_array) else {
        return Value::Null;
    };
    let found: Option<Vec<f64>> = names
        .iter()
        .map(|n| {
            entries
                .iter()
                .find(|e| e.get("name").and_then(Value::as_str) == Some(n))
                .and_then(|e| e.get("true"))
                .and_then(Value::as_f64)
        })
        .collect();
    match found {
        Some(v) if !v.is_empty() => json!(v),
        _ => Value::Null,
    }
}

/// After a simulation: writes run.json and scenario.resolved.toml into `out` for the
/// scenario file `scenario` (the embedded paper example `embedded` when `None`), then
/// animation.html (the paper's analytic arm from a URDF written for it,
/// [`paper_arm`]). Returns the path of the page and the warnings.
pub fn write_for_simulate(
    out: &Path,
    scenario: Option<&Path>,
    embedded: &str,
    mesh_path: &[PathBuf],
) -> Result<(Option<PathBuf>, Vec<String>), CliError> {
    let (text, base) = match scenario {
        Some(path) => (
            std::fs::read_to_string(path)
                .map_err(|e| CliError::input(format!("{}: cannot read: {e}", path.display())))?,
            path.parent().map(Path::to_path_buf).unwrap_or_default(),
        ),
        None => (embedded.to_string(), PathBuf::from(".")),
    };
    run_files::write_run_files(out, &text, &base, mesh_path)?;
    let page = out.join("animation.html");
    let warnings = animate_run(out, &[], &page)?;
    Ok((Some(page), warnings))
}
