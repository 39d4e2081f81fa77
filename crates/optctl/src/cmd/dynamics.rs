//! `optctl dynamics URDF --states FILE [--json]`: the rigid-body terms of eq (1),
//! `tau = M(q) qdd + C(q, qd) qd + G(q)`, and `Mdot(q, qd)` of a URDF robot at given states.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use optctl_dyn::algorithms::{coriolis_matrix, crba, gravity, mass_matrix_derivative, rnea};
use optctl_dyn::{Data, Model};
use serde::Serialize;

use crate::error::CliError;

/// Arguments of `optctl dynamics`.
#[derive(clap::Args, Debug)]
pub struct DynamicsArgs {
    /// URDF file of the robot (fixed base; revolute, continuous, prismatic and fixed joints).
    pub urdf: PathBuf,
    /// States file (JSON): `{"samples": [{"q": [..], "qd": [..], "qdd": [..]}]}`, one value
    /// per joint in the model's joint order (depth-first, children in document order);
    /// a missing `qd` or `qdd` means zeros.
    #[arg(long)]
    pub states: PathBuf,
    /// Print `{"robot", "joints", "gravity", "samples": [{"tau", "M", "C", "G", "Mdot"}]}`
    /// as JSON (matrices as arrays of rows).
    #[arg(long)]
    pub json: bool,
}

/// One state: `q` and, when present, `qd` and `qdd` (raw JSON values, checked later).
struct Sample {
    q: Option<Vec<serde_json::Value>>,
    qd: Option<Vec<serde_json::Value>>,
    qdd: Option<Vec<serde_json::Value>>,
}

#[derive(Serialize)]
struct Output<'a> {
    robot: &'a str,
    joints: &'a [String],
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

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter().map(|r| r.iter().copied().collect()).collect()
}

/// One state vector, checked: `n` finite numbers (absent `qd`, `qdd`: zeros).
fn field(
    path: &Path,
    k: usize,
    name: &str,
    v: Option<&Vec<serde_json::Value>>,
    n: usize,
) -> Result<Vec<f64>, CliError> {
    let bad = |msg: String| CliError::input(format!("{}: sample {k}: {msg}", path.display()));
    let Some(v) = v else {
        return if name == "q" {
            Err(bad("q is missing".into()))
        } else {
            Ok(vec![0.0; n])
        };
    };
    if v.len() != n {
        return Err(bad(format!(
            "{name} has {} values, the robot has {n} joints",
            v.len()
        )));
    }
    v.iter()
        .enumerate()
        .map(|(j, x)| match x.as_f64() {
            Some(x) if x.is_finite() => Ok(x),
            _ => Err(bad(format!("{name}[{j}] = {x} is not a finite number"))),
        })
        .collect()
}

fn read_states(path: &Path) -> Result<Vec<Sample>, CliError> {
    const SHAPE: &str = r#"{"samples": [{"q": [..], "qd": [..], "qdd": [..]}]}"#;
    let text = std::fs::read_to_string(path).map_err(|e| {
        CliError::input(format!(
            "{}: cannot read the states file: {e}",
            path.display()
        ))
    })?;
    let doc: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        CliError::input(format!(
            "{}: not valid JSON ({e}); states are finite JSON numbers in {SHAPE}",
            path.display()
        ))
    })?;
    let not_states = |why: String| {
        CliError::input(format!(
            "{}: not a states file {SHAPE}: {why}",
            path.display()
        ))
    };
    let obj = doc
        .as_object()
        .ok_or_else(|| not_states("not a JSON object".into()))?;
    if let Some(key) = obj.keys().find(|k| *k != "samples") {
        return Err(not_states(format!("unknown key \"{key}\"")));
    }
    let samples = obj
        .get("samples")
        .and_then(|s| s.as_array())
        .ok_or_else(|| not_states("no \"samples\" array".into()))?;
    samples
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let o = s
                .as_object()
                .ok_or_else(|| not_states(format!("sample {k} is not an object")))?;
            if let Some(key) = o.keys().find(|x| !["q", "qd", "qdd"].contains(&x.as_str())) {
                return Err(not_states(format!("sample {k}: unknown key \"{key}\"")));
            }
            let get = |name: &str| -> Result<Option<Vec<serde_json::Value>>, CliError> {
                match o.get(name) {
                    None => Ok(None),
                    Some(serde_json::Value::Array(a)) => Ok(Some(a.clone())),
                    Some(_) => Err(not_states(format!("sample {k}: {name} is not an array"))),
                }
            };
            Ok(Sample {
                q: get("q")?,
                qd: get("qd")?,
                qdd: get("qdd")?,
            })
        })
        .collect()
}

/// Run `optctl dynamics`.
pub fn run(args: &DynamicsArgs) -> Result<(), CliError> {
    let model = Model::from_urdf_file(&args.urdf).map_err(|e| CliError::input(e.to_string()))?;
    let states = read_states(&args.states)?;
    let n = model.dof();
    let mut data = Data::new(&model);
    let mut samples = Vec::with_capacity(states.len());
    for (k, s) in states.iter().enumerate() {
        let q = field(&args.states, k, "q", s.q.as_ref(), n)?;
        let qd = field(&args.states, k, "qd", s.qd.as_ref(), n)?;
        let qdd = field(&args.states, k, "qdd", s.qdd.as_ref(), n)?;
        let tau = rnea(&model, &mut data, &q, &qd, &qdd).to_vec();
        let g = gravity(&model, &mut data, &q).to_vec();
        let m = rows(crba(&model, &mut data, &q));
        let c = rows(coriolis_matrix(&model, &mut data, &q, &qd));
        let mdot = rows(mass_matrix_derivative(&model, &mut data, &q, &qd));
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
        gravity: [gv.x, gv.y, gv.z],
        samples,
    };
    let text = if args.json {
        let mut t = serde_json::to_string_pretty(&out)
            .map_err(|e| CliError::run(format!("cannot write JSON: {e}")))?;
        t.push('\n');
        t
    } else {
        text_report(&out)
    };
    let mut stdout = std::io::stdout().lock();
    match stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        // A closed pipe (e.g. `| head`) is the reader's choice, not a failure.
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(CliError::run(format!("cannot write the output: {e}")))
        }
        _ => Ok(()),
    }
}

/// `x` as `%.6e` does: `-1.234560e-05`.
fn sci(x: f64) -> String {
    let s = format!("{x:.6e}");
    match s.split_once('e') {
        Some((mantissa, exp)) => {
            let (sign, digits) = exp.strip_prefix('-').map_or(("+", exp), |d| ("-", d));
            format!("{mantissa}e{sign}{digits:0>2}")
        }
        None => s,
    }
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
    let vec = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{:>14}", sci(*x)))
            .collect::<String>()
    };
    for (k, t) in out.samples.iter().enumerate() {
        let _ = writeln!(s, "\nsample {k}");
        let _ = writeln!(s, "  tau  {}", vec(&t.tau));
        let _ = writeln!(s, "  G    {}", vec(&t.g));
        for (name, m) in [("M", &t.m), ("C", &t.c), ("Mdot", &t.mdot)] {
            for (r, row) in m.iter().enumerate() {
                let label = if r == 0 { name } else { "" };
                let _ = writeln!(s, "  {label:<4} {}", vec(row));
            }
        }
    }
    s
}
