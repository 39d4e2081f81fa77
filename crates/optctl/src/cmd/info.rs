//! `optctl info URDF [--json] [--mimic ...] [--strict]`: what the loader made of a URDF
//! file. Joints (every moving joint in body order: type, axis, position limits, effort,
//! velocity, `<dynamics>` damping and friction, and for a coupled mimic joint the joint it
//! follows with `q = multiplier * q_follows + offset`), bodies (mass, centre of mass `c`
//! and the rotational inertia about `c`, `I_c = I_o + m [c]x^2` from the inertia `I_o`
//! about the joint frame origin, in the joint frame, and the links lumped into each body),
//! the inertial parameter names (10 per body, the order of theta) and the load warnings.

use std::fmt::Write as _;
use std::path::PathBuf;

use nalgebra::{Matrix3, Vector3};
use optctl_dyn::Model;
use optctl_dyn::joint::JointKind;
use serde::Serialize;

use super::model_args::ModelArgs;
use crate::error::CliError;
use crate::output::{json_text, write_stdout};

/// Arguments of `optctl info`.
#[derive(clap::Args, Debug)]
#[command(after_help = "Example:\n  optctl info fixtures/corpus/panda.urdf --json")]
pub struct InfoArgs {
    /// The robot (URDF).
    pub urdf: PathBuf,
    /// One JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// A coupled mimic joint's law `q = multiplier * q_follows + offset`.
#[derive(Serialize, Debug)]
struct MimicInfo {
    follows: String,
    multiplier: f64,
    offset: f64,
}

/// One moving joint (non-finite limits, as of a continuous joint, are JSON `null`).
#[derive(Serialize, Debug)]
struct JointInfo {
    name: String,
    #[serde(rename = "type")]
    kind: &'static str,
    axis: [f64; 3],
    lower: f64,
    upper: f64,
    effort: f64,
    velocity: f64,
    damping: f64,
    friction: f64,
    mimic: Option<MimicInfo>,
}

/// One body (a moving joint's child link with the links fixed to it).
#[derive(Serialize, Debug)]
struct BodyInfo {
    name: String,
    mass: f64,
    com: [f64; 3],
    inertia: [[f64; 3]; 3],
    merged_links: Vec<String>,
}

/// The whole listing.
#[derive(Serialize, Debug)]
struct Info {
    robot: String,
    dof: usize,
    coordinates: Vec<String>,
    joints: Vec<JointInfo>,
    bodies: Vec<BodyInfo>,
    parameters: Vec<String>,
    warnings: Vec<String>,
}

/// The joint type: prismatic, or revolute (`continuous` when both position limits are
/// infinite, as the loader stores a URDF continuous joint).
fn kind_name(model: &Model, i: usize) -> &'static str {
    let l = model.joint_limits(i);
    match model.joint(i).kind {
        JointKind::Prismatic => "prismatic",
        JointKind::Revolute if l.lower.is_infinite() && l.upper.is_infinite() => "continuous",
        JointKind::Revolute => "revolute",
    }
}

fn joint_info(model: &Model, i: usize) -> JointInfo {
    let lim = model.joint_limits(i);
    let fr = model.joint_friction(i);
    let (c, multiplier, offset) = model.joint_coordinate(i);
    let mimic = (model.coordinate_body(c) != i).then(|| MimicInfo {
        follows: model.joint_names()[c].clone(),
        multiplier,
        offset,
    });
    let a = model.joint(i).axis.vector();
    JointInfo {
        name: model.all_joint_names()[i].clone(),
        kind: kind_name(model, i),
        axis: [a.x, a.y, a.z],
        lower: lim.lower,
        upper: lim.upper,
        effort: lim.effort,
        velocity: lim.velocity,
        damping: fr.damping,
        friction: fr.friction,
        mimic,
    }
}

/// `m`, `c = h / m` and `I_c = I_o + m [c]x^2 = I_o - m (|c|^2 1 - c c')` (parallel
/// axis theorem; `c = 0` for a massless body).
fn body_info(model: &Model, i: usize) -> BodyInfo {
    let inertia = model.inertia(i);
    let m = inertia.mass;
    let c: Vector3<f64> = if m > 0.0 {
        inertia.h / m
    } else {
        Vector3::zeros()
    };
    let ic = inertia.i - m * (Matrix3::identity() * c.norm_squared() - c * c.transpose());
    BodyInfo {
        name: model.body_names()[i].clone(),
        mass: m,
        com: [c.x, c.y, c.z],
        inertia: [0, 1, 2].map(|r| [ic[(r, 0)], ic[(r, 1)], ic[(r, 2)]]),
        merged_links: model.merged_links(i).to_vec(),
    }
}

fn info(model: &Model) -> Info {
    let n = model.nbodies();
    Info {
        robot: model.name().to_string(),
        dof: model.dof(),
        coordinates: model.joint_names().to_vec(),
        joints: (0..n).map(|i| joint_info(model, i)).collect(),
        bodies: (0..n).map(|i| body_info(model, i)).collect(),
        parameters: model.param_names().to_vec(),
        warnings: model.warnings().iter().map(ToString::to_string).collect(),
    }
}

/// Human-readable text of the listing.
fn text(info: &Info) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "robot {} ({} coordinates: {})",
        info.robot,
        info.dof,
        info.coordinates.join(", ")
    );
    out.push_str(
        "\njoints (name, type, axis, lower, upper, effort, velocity, damping, friction)\n",
    );
    for j in &info.joints {
        let _ = write!(
            out,
            "  {}  {}  axis [{}, {}, {}]  lower {}  upper {}  effort {}  velocity {}  damping {}  friction {}",
            j.name,
            j.kind,
            j.axis[0],
            j.axis[1],
            j.axis[2],
            j.lower,
            j.upper,
            j.effort,
            j.velocity,
            j.damping,
            j.friction
        );
        if let Some(m) = &j.mimic {
            let _ = write!(
                out,
                "  mimic: follows {} (multiplier {}, offset {})",
                m.follows, m.multiplier, m.offset
            );
        }
        out.push('\n');
    }
    out.push_str("\nbodies (mass [kg], com [m] and inertia about the com [kg m^2], joint frame)\n");
    for b in &info.bodies {
        let _ = writeln!(
            out,
            "  {}  mass {}  com [{}, {}, {}]  links {}",
            b.name,
            b.mass,
            b.com[0],
            b.com[1],
            b.com[2],
            b.merged_links.join(", ")
        );
        for r in &b.inertia {
            let _ = writeln!(
                out,
                "      [{:>13.6e} {:>13.6e} {:>13.6e}]",
                r[0], r[1], r[2]
            );
        }
    }
    let _ = writeln!(out, "\nparameters ({})", info.parameters.len());
    for chunk in info.parameters.chunks(10) {
        let _ = writeln!(out, "  {}", chunk.join(" "));
    }
    let _ = writeln!(out, "\nwarnings ({})", info.warnings.len());
    for w in &info.warnings {
        let _ = writeln!(out, "  {w}");
    }
    out
}

/// Runs `optctl info`. A refused file is bad input (exit 2); load warnings are listed in
/// the output (not repeated on stderr).
pub fn run(args: &InfoArgs) -> Result<(), CliError> {
    let model = Model::from_urdf_file_with(&args.urdf, &args.model.options())
        .map_err(|e| CliError::input(e.to_string()))?;
    let info = info(&model);
    if args.json {
        write_stdout(&json_text(&info)?)
    } else {
        write_stdout(&text(&info))
    }
}
