//! `optctl codegen ROBOT --out FILE.rs [--kind standard|slotine-li|paper] [--name NAME]
//! [--coriolis exact|half-mdot|paper]`: the regressor as a dependency-free Rust function of
//! straight-line code (common subexpressions computed once), from the symbolic regressor.
//!
//! The function is `pub fn NAME(q: &[f64; n], qd: &[f64; n], <kind inputs>, y: &mut [[f64;
//! p]; n])` with the kind's inputs `qdd` (standard), `v, a` (slotine-li) or `a, z, t_11:
//! &[f64; 1]` (paper); `y[i][j]` is joint i, parameter j (layout of the model's parameter
//! vector). Its doc comment ends with the index map: one line per joint index (its joint's
//! name, variables and row) and per parameter index (its name).

use std::path::PathBuf;

use crate::cmd::model_args::ModelArgs;
use crate::cmd::regressor::{CoriolisArg, KindArg, Robot};
use crate::error::CliError;
use crate::output::write_stdout;

/// Arguments of `optctl codegen`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  optctl codegen fixtures/panda_arm.urdf --kind slotine-li --out regressor.rs"
)]
pub struct CodegenArgs {
    /// URDF file of the robot, or `paper-two-link` for the paper's analytic arm (eqs 53-58).
    pub robot: String,
    /// The Rust file to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Regressor kind.
    #[arg(long, value_enum, default_value = "standard")]
    pub kind: KindArg,
    /// Name of the generated function (default `regressor_<kind>`, e.g.
    /// `regressor_slotine_li`).
    #[arg(long)]
    pub name: Option<String>,
    /// Coriolis matrix of the velocity terms (default: exact for URDF files, half-mdot for
    /// paper-two-link).
    #[arg(long, value_enum)]
    pub coriolis: Option<CoriolisArg>,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Run `optctl codegen`.
pub fn run(args: &CodegenArgs) -> Result<(), CliError> {
    let robot = Robot::load(&args.robot, &args.model)?;
    let kind = args.kind.kind();
    let coriolis = robot.coriolis(args.coriolis);
    let name = args
        .name
        .clone()
        .unwrap_or_else(|| format!("regressor_{}", kind.as_str().replace('-', "_")));
    // A fresh symbolic arena, so that the file depends only on the robot, kind and name.
    let (code, ops, inputs, rows, cols) = optctl_dyn::symbolic::with_fresh_arena(|| {
        let s = robot.symbolic(kind, coriolis)?;
        let f = s.rust_function(&name);
        let code = f
            .generate()
            .map_err(|e| CliError::input(format!("--name {name}: {e}")))?;
        let ops = f
            .program()
            .map_err(|e| CliError::run(format!("code generation: {e}")))?
            .ops();
        let inputs: Vec<String> = s
            .inputs
            .iter()
            .map(|(n, v)| format!("{n}: &[f64; {}]", v.len()))
            .collect();
        Ok::<_, CliError>((code, ops, inputs, s.nrows(), s.ncols()))
    })?;
    std::fs::write(&args.out, &code)
        .map_err(|e| CliError::input(format!("{}: cannot write: {e}", args.out.display())))?;
    write_stdout(&format!(
        "wrote {}: pub fn {name}({}, y: &mut [[f64; {}]; {}]), {} lines; {} temporaries, \
         {} additions, {} multiplications, {} divisions, {} powers, {} sin/cos\n",
        args.out.display(),
        inputs.join(", "),
        cols,
        rows,
        code.lines().count(),
        ops.temporaries,
        ops.add,
        ops.mul,
        ops.div,
        ops.powi,
        ops.trig
    ))
}
