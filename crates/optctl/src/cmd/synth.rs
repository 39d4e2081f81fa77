//! `optctl synth FILE [--json]`: synthesize T0 and K (Theorem 1 generalized, eqs 22-26,
//! or eqs 29-32 with a cross weight S) from weights read from a TOML or JSON file.

use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use optctl_core::{
    Design, Method, R1Choice, SynthError, loop_rates, synthesize, synthesize_literal,
};
use optctl_sim::scenario::MatrixSpec;
use serde::{Deserialize, Serialize};

use super::design::{inertia, pose, time_constants_text};
use super::model_args::ModelArgs;
use crate::error::CliError;
use crate::output::{json_text, write_stdout};

/// Arguments of `optctl synth`.
#[derive(clap::Args, Debug)]
#[command(after_help = "Example:\n  optctl synth fixtures/synth/paper.toml --json")]
pub struct SynthArgs {
    /// Weights file, TOML (.toml) or JSON (.json): keys `Q` (2n x 2n), `R` (n x n) and
    /// optionally `S` (n x 2n, rows). `Q` and `R` are written as in scenarios: a number
    /// (times I), a list (the diagonal) or rows.
    pub file: PathBuf,
    /// Print T11, T12, K, residual, scalar_t11 and method as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Use Theorem 1 / eq (25) exactly as printed (plain Cholesky factors of Q11, Q22, R)
    /// instead of the general construction; its residual of eq (22) shows whether it
    /// solves the problem (only in special cases such as diagonal Q). Not with `S`.
    #[arg(long)]
    pub literal: bool,
    /// A URDF robot: also print the loop's time constants per joint at --q0 (slow: q~ on
    /// z1 = 0, eig Q11^-1 K; fast: z1, eig M^-1 R^-1). Gives n for scalar Q and R.
    #[arg(long)]
    pub urdf: Option<PathBuf>,
    /// The pose of the time constants, comma separated, one value per joint or one for
    /// all (zeros when absent; with --urdf).
    #[arg(
        long,
        value_delimiter = ',',
        allow_hyphen_values = true,
        requires = "urdf"
    )]
    pub q0: Option<Vec<f64>>,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// The weights file: Q, R of eq (16) and the optional cross weight S of eq (29).
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct WeightsFile {
    #[serde(rename = "Q")]
    q: MatrixSpec,
    #[serde(rename = "R")]
    r: MatrixSpec,
    #[serde(rename = "S", default)]
    s: Option<Vec<Vec<f64>>>,
}

/// The `--json` output.
#[derive(Serialize)]
struct JsonDesign {
    #[serde(rename = "T11")]
    t11: Vec<Vec<f64>>,
    #[serde(rename = "T12")]
    t12: Vec<Vec<f64>>,
    #[serde(rename = "K")]
    k: Vec<Vec<f64>>,
    residual: f64,
    scalar_t11: Option<f64>,
    method: &'static str,
    /// With --urdf: per joint the slow and fast time constants \[s\].
    #[serde(skip_serializing_if = "Option::is_none")]
    time_constants: Option<Vec<JsonRates>>,
}

/// One joint's time constants in the `--json` output.
#[derive(Serialize)]
struct JsonRates {
    joint: String,
    slow: f64,
    fast: f64,
}

/// The joint count a matrix written as a list or rows implies (`per` = 2 for Q).
fn side(m: &MatrixSpec, per: usize) -> Option<usize> {
    match m {
        MatrixSpec::Scalar(_) => None,
        MatrixSpec::Diagonal(d) => Some(d.len() / per),
        MatrixSpec::Rows(r) => Some(r.len() / per),
    }
}

/// A weight as scenarios write it: rows as given (checked for equal lengths), a number
/// or a diagonal for `n` joints (`per` n rows).
fn spec_matrix(
    m: &MatrixSpec,
    name: &str,
    per: usize,
    n: Option<usize>,
    path: &Path,
) -> Result<DMatrix<f64>, CliError> {
    if let MatrixSpec::Rows(rows) = m {
        return to_matrix(rows, name, path);
    }
    let Some(n) = n else {
        return Err(CliError::input(format!(
            "{}: Q and R are both numbers: the joint count is unknown; write one as a list \
             or rows, or give --urdf",
            path.display()
        )));
    };
    m.to_matrix(per * n, name)
        .map_err(|e| CliError::input(format!("{}: {e}", path.display())))
}

/// Run `optctl synth`.
pub fn run(args: &SynthArgs) -> Result<(), CliError> {
    let path = &args.file;
    let weights = read_weights(path)?;
    let robot = match &args.urdf {
        Some(u) => Some(args.model.load(u)?),
        None => None,
    };
    let n = robot
        .as_ref()
        .map(|m| m.dof())
        .or_else(|| side(&weights.r, 1))
        .or_else(|| side(&weights.q, 2));
    let q = spec_matrix(&weights.q, "Q", 2, n, path)?;
    let r = spec_matrix(&weights.r, "R", 1, n, path)?;
    let s = match &weights.s {
        Some(rows) => Some(to_matrix(rows, "S", path)?),
        None => None,
    };
    let design = if args.literal {
        if s.is_some() {
            return Err(CliError::input(format!(
                "{}: --literal (eq 25) has no cross weight; remove S or drop --literal",
                path.display()
            )));
        }
        synthesize_literal(&q, &r)
    } else {
        synthesize(&q, &r, s.as_ref())
    }
    .map_err(|e| synth_error(path, &e))?;
    let rates = match &robot {
        None => None,
        Some(model) => {
            if design.s.is_some() {
                return Err(CliError::input(format!(
                    "{}: --urdf time constants are for S = 0 (the two rates of docs/math.md \
                     section 8); remove S",
                    path.display()
                )));
            }
            let names = model.joint_names().to_vec();
            let q0 = pose(args.q0.as_deref(), model.dof(), &names)?;
            let m = inertia(model, &q0);
            let rates = loop_rates(&design.q, &design.k, &design.r, &m).ok_or_else(|| {
                CliError::input(format!(
                    "{}: Q11, R or M(q0) is not positive definite",
                    path.display()
                ))
            })?;
            Some((names, rates))
        }
    };
    if let Some((names, rates)) = &rates
        && !args.json
    {
        let mut text = human(&design, path);
        text.push_str(&time_constants_text(names, rates));
        return write_stdout(&text);
    }
    if args.json {
        let out = JsonDesign {
            t11: rows(&design.t11),
            t12: rows(&design.t12),
            k: rows(&design.k),
            residual: design.residual,
            scalar_t11: design.scalar_t11,
            method: design.method.as_str(),
            time_constants: rates.as_ref().map(|(names, r)| {
                names
                    .iter()
                    .enumerate()
                    .map(|(i, j)| JsonRates {
                        joint: j.clone(),
                        slow: 1.0 / r.slow[i],
                        fast: 1.0 / r.fast[i],
                    })
                    .collect()
            }),
        };
        write_stdout(&json_text(&out)?)
    } else {
        write_stdout(&human(&design, path))
    }
}

fn read_weights(path: &Path) -> Result<WeightsFile, CliError> {
    let name = path.display();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::input(format!("{name}: cannot read the weights file: {e}")))?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("toml") => toml::from_str(&text)
            .map_err(|e| CliError::input(format!("{name}: invalid TOML weights: {e}"))),
        Some("json") => serde_json::from_str(&text)
            .map_err(|e| CliError::input(format!("{name}: invalid JSON weights: {e}"))),
        _ => match serde_json::from_str(&text) {
            Ok(w) => Ok(w),
            Err(json_err) => toml::from_str(&text).map_err(|toml_err| {
                CliError::input(format!(
                    "{name}: not valid JSON weights ({json_err}) nor TOML weights ({toml_err})"
                ))
            }),
        },
    }
}

/// Rows -> matrix, checking that the rows are non-empty and of equal length.
fn to_matrix(rows: &[Vec<f64>], name: &str, path: &Path) -> Result<DMatrix<f64>, CliError> {
    let file = path.display();
    let Some(first) = rows.first() else {
        return Err(CliError::input(format!("{file}: {name} has no rows")));
    };
    let cols = first.len();
    if cols == 0 {
        return Err(CliError::input(format!("{file}: {name} row 1 is empty")));
    }
    for (i, row) in rows.iter().enumerate() {
        if row.len() != cols {
            return Err(CliError::input(format!(
                "{file}: {name} row {} has {} entries, row 1 has {cols} (a matrix is an array of equal-length rows)",
                i + 1,
                row.len()
            )));
        }
    }
    Ok(DMatrix::from_fn(rows.len(), cols, |i, j| rows[i][j]))
}

fn synth_error(path: &Path, e: &SynthError) -> CliError {
    let msg = format!("{}: {e}", path.display());
    match e {
        SynthError::CareNotConverged { .. } => CliError::run(msg),
        _ => CliError::input(msg),
    }
}

/// The matrix as an array of rows, with -0.0 written as 0.0.
fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().map(|&x| x + 0.0).collect())
        .collect()
}

fn number(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 {
        "0".to_string()
    } else if (1e-3..1e6).contains(&a) {
        format!("{x:.6}")
    } else {
        format!("{x:.6e}")
    }
}

fn matrix_text(name: &str, m: &DMatrix<f64>) -> String {
    let cells: Vec<Vec<String>> = (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| number(m[(i, j)])).collect())
        .collect();
    let width = cells.iter().flatten().map(String::len).max().unwrap_or(1);
    let mut out = format!("{name} =\n");
    for row in cells {
        let line: Vec<String> = row.iter().map(|c| format!("{c:>width$}")).collect();
        out.push_str(&format!("  [ {} ]\n", line.join("  ")));
    }
    out
}

fn human(d: &Design, path: &Path) -> String {
    let eq = if d.s.is_some() { "(32)" } else { "(22)" };
    let factor = match (d.method, d.r1_choice) {
        (Method::LiteralTheorem1, _) => "eq (25) as printed: Q1, Q2, R1 plain Cholesky factors",
        (_, R1Choice::Cholesky) => "R1 = chol(R)",
        (_, R1Choice::ScaledInverseQ1) => "R1 = t11 Q1^-T (R = t11^2 Q11^-1)",
    };
    let mut out = format!("weights: {} (n = {})\n", path.display(), d.n);
    out.push_str(&format!("method: {} ({factor})\n", d.method));
    out.push_str(&format!("residual of eq {eq}: {:.3e}\n", d.residual));
    match d.scalar_t11 {
        Some(t) => out.push_str(&format!("scalar_t11: {t} (T11 = t11 I)\n")),
        None => out.push_str("scalar_t11: none (T11 is not a multiple of I)\n"),
    }
    out.push_str(&matrix_text("T11", &d.t11));
    out.push_str(&matrix_text("T12", &d.t12));
    out.push_str(&matrix_text("K", &d.k));
    out
}
