//! `optctl design URDF [--q0 ...] --lambda-q RATE [--lambda-z RATE] [--control-rate HZ]
//! [--json]`: the weights of the two-rate design `Q = lambda_z diag(M0, lambda_q^2 M0)`,
//! `R = (lambda_z M0)^-1`, `M0 = M(q0)` ([`optctl_core::weight_design`]), synthesized
//! (T11, T12, K of Theorem 1 generalized) and the loop's time constants per joint.
//! Numbers are printed at full precision (shortest round-trip form), so the printed Q
//! and R give T11 = I again when read back.

use std::fmt::Write as _;
use std::path::PathBuf;

use nalgebra::DMatrix;
use optctl_core::weight_design::zoh_period_bound;
use optctl_core::{LoopRates, design_from_rates, loop_rates, synthesize};
use optctl_dyn::Dynamics;
use serde::Serialize;

use super::model_args::ModelArgs;
use crate::error::CliError;
use crate::output::{json_text, rows, write_stdout};

/// Arguments of `optctl design`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  optctl design fixtures/panda_arm.urdf --lambda-q 2 --control-rate 1000"
)]
pub struct DesignArgs {
    /// The robot (URDF).
    pub urdf: PathBuf,
    /// The pose q0 of M0 = M(q0), comma separated, one value per joint or one for all
    /// (zeros when absent).
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub q0: Option<Vec<f64>>,
    /// Rate of q~ on the surface z1 = 0 [1/s].
    #[arg(long)]
    pub lambda_q: f64,
    /// Rate of z1 at q0 [1/s] (default 5 lambda_q).
    #[arg(long)]
    pub lambda_z: Option<f64>,
    /// Sampled-data controller rate [Hz]: caps lambda_z at control_rate - lambda_q (half
    /// the zero-order-hold stability bound 2 / (lambda_q + lambda_z) on the period).
    #[arg(long)]
    pub control_rate: Option<f64>,
    /// One JSON object instead of TOML text.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub model: ModelArgs,
}

#[derive(Serialize)]
struct JointRates {
    joint: String,
    slow_rate: f64,
    slow_time_constant: f64,
    fast_rate: f64,
    fast_time_constant: f64,
}

#[derive(Serialize)]
struct JsonOut {
    lambda_q: f64,
    lambda_z: f64,
    lambda_z_capped: bool,
    q0: Vec<f64>,
    #[serde(rename = "Q")]
    q: Vec<Vec<f64>>,
    #[serde(rename = "R")]
    r: Vec<Vec<f64>>,
    #[serde(rename = "T11")]
    t11: Vec<Vec<f64>>,
    #[serde(rename = "T12")]
    t12: Vec<Vec<f64>>,
    #[serde(rename = "K")]
    k: Vec<Vec<f64>>,
    residual: f64,
    zoh_period_bound: f64,
    time_constants: Vec<JointRates>,
}

/// The per-joint rates and time constants (1 / rate).
fn joint_rates(names: &[String], rates: &LoopRates) -> Vec<JointRates> {
    names
        .iter()
        .enumerate()
        .map(|(i, j)| JointRates {
            joint: j.clone(),
            slow_rate: rates.slow[i],
            slow_time_constant: 1.0 / rates.slow[i],
            fast_rate: rates.fast[i],
            fast_time_constant: 1.0 / rates.fast[i],
        })
        .collect()
}

/// A matrix as a TOML array of rows at full precision.
pub fn toml_matrix(m: &DMatrix<f64>) -> String {
    let r: Vec<String> = rows(m)
        .iter()
        .map(|row| {
            let c: Vec<String> = row.iter().map(|x| format!("{:?}", x + 0.0)).collect();
            format!("[{}]", c.join(", "))
        })
        .collect();
    format!("[\n  {},\n]", r.join(",\n  "))
}

/// The `[time_constants]` table: per joint the slow (q~ on z1 = 0) and fast (z1) rates
/// and time constants.
pub fn time_constants_text(names: &[String], rates: &LoopRates) -> String {
    let mut out = String::from(
        "\n# Time constants [s] per joint: slow = q~ on z1 = 0 (eig Q11^-1 K), fast = z1 \
         (eig M^-1 R^-1 at the pose)\n[time_constants]\n",
    );
    for j in joint_rates(names, rates) {
        let _ = writeln!(
            out,
            "{:?} = {{ slow = {:?}, fast = {:?} }}",
            j.joint, j.slow_time_constant, j.fast_time_constant
        );
    }
    out
}

/// The pose `q0`, checked against the robot: one value per joint, or one value for every
/// joint (a number broadcasts, as in scenarios' matrices); zeros when absent.
pub fn pose(q0: Option<&[f64]>, n: usize, names: &[String]) -> Result<Vec<f64>, CliError> {
    let q = match q0 {
        None => vec![0.0; n],
        Some(&[x]) => vec![x; n],
        Some(q) => q.to_vec(),
    };
    if q.len() != n {
        return Err(CliError::input(format!(
            "--q0 has {} values, the robot has {n} joints ({})",
            q.len(),
            names.join(", ")
        )));
    }
    if let Some(i) = q.iter().position(|x| !x.is_finite()) {
        return Err(CliError::input(format!(
            "--q0 value of joint {} is not finite",
            names[i]
        )));
    }
    Ok(q)
}

/// M(q) of the model.
pub fn inertia(model: &optctl_dyn::Model, q: &[f64]) -> DMatrix<f64> {
    let n = model.dof();
    let mut d = optctl_dyn::UrdfDynamics::new(model.clone());
    let mut m = DMatrix::zeros(n, n);
    d.mass_matrix(q, &mut m);
    m
}

/// Runs `optctl design`.
pub fn run(args: &DesignArgs) -> Result<(), CliError> {
    let model = args.model.load(&args.urdf)?;
    let names = model.joint_names().to_vec();
    let q0 = pose(args.q0.as_deref(), model.dof(), &names)?;
    let m0 = inertia(&model, &q0);
    let rd = design_from_rates(&m0, args.lambda_q, args.lambda_z, args.control_rate)
        .map_err(|e| CliError::input(format!("{}: {e}", args.urdf.display())))?;
    let d = synthesize(&rd.q, &rd.r, None)
        .map_err(|e| CliError::run(format!("{}: {e}", args.urdf.display())))?;
    let rates = loop_rates(&rd.q, &d.k, &rd.r, &m0)
        .ok_or_else(|| CliError::run("M(q0) or R is not positive definite"))?;
    let bound = zoh_period_bound(rd.lambda_q, rd.lambda_z);
    if args.json {
        let out = JsonOut {
            lambda_q: rd.lambda_q,
            lambda_z: rd.lambda_z,
            lambda_z_capped: rd.capped,
            q0,
            q: rows(&rd.q),
            r: rows(&rd.r),
            t11: rows(&d.t11),
            t12: rows(&d.t12),
            k: rows(&d.k),
            residual: d.residual,
            zoh_period_bound: bound,
            time_constants: joint_rates(&names, &rates),
        };
        return write_stdout(&json_text(&out)?);
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# optctl design {}: Q = lambda_z diag(M0, lambda_q^2 M0), R = (lambda_z M0)^-1, M0 = M(q0)",
        args.urdf.display()
    );
    let _ = writeln!(out, "# q0 = {q0:?}");
    let _ = writeln!(
        out,
        "# lambda_q = {:?} 1/s, lambda_z = {:?} 1/s{}",
        rd.lambda_q,
        rd.lambda_z,
        if rd.capped {
            " (capped at control_rate - lambda_q)"
        } else {
            ""
        }
    );
    let _ = writeln!(
        out,
        "# zero-order hold at q0 stable for control periods below 2 / (lambda_q + lambda_z) = {bound:?} s"
    );
    let _ = writeln!(
        out,
        "[weights]\nQ = {}\nR = {}",
        toml_matrix(&rd.q),
        toml_matrix(&rd.r)
    );
    let _ = writeln!(
        out,
        "\n# Theorem 1 generalized for these weights (residual of eq 22: {:e})\n[design]\nT11 = {}\nT12 = {}\nK = {}",
        d.residual,
        toml_matrix(&d.t11),
        toml_matrix(&d.t12),
        toml_matrix(&d.k)
    );
    out.push_str(&time_constants_text(&names, &rates));
    write_stdout(&out)
}
