//! `optctl dynamics URDF --states FILE [--json]`: the rigid-body terms of eq (1),
//! `tau = M(q) qdd + C(q, qd) qd + G(q)`, and `Mdot(q, qd)` of a URDF robot at given states.

use std::fmt::Write as _;
use std::path::PathBuf;

use optctl_dyn::Data;
use optctl_dyn::algorithms::{coriolis_matrix, crba, gravity, mass_matrix_derivative, rnea};
use serde::Serialize;

use crate::cmd::model_args::{MimicJson, ModelArgs, mimic_json};
use crate::error::CliError;
use crate::output::{json_text, rows, sci_row, write_stdout};
use crate::states;

/// Arguments of `optctl dynamics`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example (states.json: {\"samples\": [{\"q\": [0, 0.5, 0, -1.5, 0, 1.8, 0]}]}):\n  optctl dynamics fixtures/panda_arm.urdf --states states.json --json"
)]
pub struct DynamicsArgs {
    /// URDF file of the robot (fixed base; revolute, continuous, prismatic and fixed joints).
    pub urdf: PathBuf,
    /// States file (JSON): `{"joints": [..], "samples": [{"q": [..], "qd": [..], "qdd":
    /// [..]}]}`, one value per joint in the order of `joints` (the robot's joint names, each
    /// once, mapped by name) or, without `joints`, in the model's joint order (depth-first,
    /// children in document order; `--json` prints it); a missing `qd` or `qdd` means zeros.
    #[arg(long)]
    pub states: PathBuf,
    /// Print `{"robot", "joints", "mimic", "gravity", "samples": [{"tau", "M", "C", "G",
    /// "Mdot"}]}` as JSON (matrices as arrays of rows; `joints` are the model's coordinates
    /// in order, `mimic` the coupled mimic joints `{"joint", "follows", "multiplier",
    /// "offset"}`).
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub model: ModelArgs,
}

#[derive(Serialize)]
struct Output<'a> {
    robot: &'a str,
    joints: &'a [String],
    mimic: Vec<MimicJson>,
    gravity: [f64; 3],
    samples: Vec<Terms>,
}

#[derive(Serialize)]
struct Terms {
    tau: Vec<f64>,
    #[serde(rename = "M")]
    m: Vec<Vec<f64>>,
    #[serde(rename = "C")]
    c: Vec<Vec<f64>>,
    #[serde(rename = "G")]
    g: Vec<f64>,
    #[serde(rename = "Mdot")]
    mdot: Vec<Vec<f64>>,
}

/// The fields of a sample: `q`, and `qd`, `qdd` (zeros when absent).
const FIELDS: [&str; 3] = ["q", "qd", "qdd"];

/// Run `optctl dynamics`.
pub fn run(args: &DynamicsArgs) -> Result<(), CliError> {
    let model = args.model.load(&args.urdf)?;
    let fields = states::Fields {
        names: &FIELDS,
        of: None,
    };
    let states = states::read(
        &args.states,
        &fields,
        model.joint_names(),
        model.mimic_joints(),
    )?;
    let mut data = Data::new(&model);
    let mut samples = Vec::with_capacity(states.len());
    for (k, s) in states.iter().enumerate() {
        let [q, qd, qdd] = [0, 1, 2].map(|i| s[i].as_slice());
        let tau = rnea(&model, &mut data, q, qd, qdd).to_vec();
        let g = gravity(&model, &mut data, q).to_vec();
        let m = rows(crba(&model, &mut data, q));
        let c = rows(coriolis_matrix(&model, &mut data, q, qd));
        let mdot = rows(mass_matrix_derivative(&model, &mut data, q, qd));
        if tau
            .iter()
            .chain(&g)
            .chain(m.iter().flatten())
            .chain(c.iter().flatten())
            .any(|x| !x.is_finite())
        {
            return Err(CliError::run(format!(
                "{}: sample {k}: the dynamics are not finite at this state",
                args.states.display()
            )));
        }
        samples.push(Terms { tau, m, c, g, mdot });
    }
    let gv = model.gravity();
    let out = Output {
        robot: model.name(),
        joints: model.joint_names(),
        mimic: mimic_json(&model),
        gravity: [gv.x, gv.y, gv.z],
        samples,
    };
    let text = if args.json {
        json_text(&out)?
    } else {
        text_report(&out)
    };
    write_stdout(&text)
}

fn text_report(out: &Output<'_>) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "robot {} ({} joints), gravity [{}, {}, {}]",
        out.robot,
        out.joints.len(),
        out.gravity[0],
        out.gravity[1],
        out.gravity[2]
    );
    let _ = writeln!(s, "joints: {}", out.joints.join(", "));
    for m in &out.mimic {
        let _ = writeln!(
            s,
            "mimic: {} = {} * {} + {}",
            m.joint, m.multiplier, m.follows, m.offset
        );
    }
    for (k, t) in out.samples.iter().enumerate() {
        let _ = writeln!(s, "\nsample {k}");
        let _ = writeln!(s, "  tau  {}", sci_row(&t.tau));
        let _ = writeln!(s, "  G    {}", sci_row(&t.g));
        for (name, m) in [("M", &t.m), ("C", &t.c), ("Mdot", &t.mdot)] {
            for (r, row) in m.iter().enumerate() {
                let label = if r == 0 { name } else { "" };
                let _ = writeln!(s, "  {label:<4} {}", sci_row(row));
            }
        }
    }
    s
}
