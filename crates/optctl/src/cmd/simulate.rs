//! `optctl simulate [SCENARIO.toml] --out DIR`: runs a closed-loop scenario (the paper's
//! Fig. 3 example when no file is given) and writes trajectory.csv, summary.json and
//! plots.svg into DIR.

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use clap::Args;
use optctl_sim::output::write_run;
use optctl_sim::{PAPER_FIG3, Scenario, SimError, simulate};

use crate::error::CliError;
use crate::output::{write_stdout, write_warnings};

/// Arguments of `optctl simulate`.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    /// Scenario file (TOML, keys in docs/scenario.md); the paper's Fig. 3 when absent.
    pub scenario: Option<PathBuf>,
    /// Output folder (created).
    #[arg(long)]
    pub out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Directory searched for `package://NAME/rest` meshes of animation.html, as
    /// DIR/NAME/rest or DIR/rest (repeatable).
    #[arg(long = "mesh-path", value_name = "DIR")]
    pub mesh_path: Vec<PathBuf>,
}

/// Maps a simulation error to the CLI's exit codes: bad input 2, failed run 1.
pub fn classify(e: SimError) -> CliError {
    match e {
        SimError::Scenario { .. }
        | SimError::Config(_)
        | SimError::Ctrl(_)
        | SimError::Synth(_) => CliError::input(e.to_string()),
        SimError::Io { .. } => CliError::input(e.to_string()),
        _ => CliError::run(e.to_string()),
    }
}

/// Runs `optctl simulate`.
pub fn run(args: &SimulateArgs) -> Result<(), CliError> {
    let (scenario, base, file) = match &args.scenario {
        Some(path) => {
            let s = Scenario::from_file(path).map_err(classify)?;
            let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
            (s, base, path.display().to_string())
        }
        None => (
            Scenario::parse(PAPER_FIG3, "<embedded paper-fig3.toml>").map_err(classify)?,
            PathBuf::from("."),
            "<embedded paper-fig3.toml>".to_string(),
        ),
    };
    let mut prep = scenario.prepare(&base, &file).map_err(classify)?;
    write_warnings(&prep.warnings);
    let t_end = prep.options.t_end;
    let show = !args.quiet && std::io::stderr().is_terminal();
    let bar = if show {
        let b = indicatif::ProgressBar::new(1000);
        b.set_style(
            indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {percent}% ({elapsed})")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.set_message(format!("simulating {}", prep.name));
        Some(b)
    } else {
        None
    };
    let mut tick = |t: f64| {
        if let Some(b) = &bar {
            b.set_position((1000.0 * t / t_end) as u64);
        }
    };
    let result = simulate(
        &mut prep.closed_loop,
        &prep.x0,
        &prep.options,
        Some(&mut tick),
    );
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    // Run failures (divergence, step size) name the scenario they come from.
    let result = result.map_err(|e| {
        let mut err = classify(e);
        err.message = format!("{file}: {}", err.message);
        err
    })?;
    write_run(
        &args.out,
        &prep.name,
        &result,
        &prep.joint_names,
        &prep.theta_names,
        &prep.prismatic,
    )
    .map_err(|e| CliError::run(e.to_string()))?;
    let (page, notes) = crate::animation::write_for_simulate(
        &args.out,
        args.scenario.as_deref(),
        PAPER_FIG3,
        &args.mesh_path,
    )?;
    crate::cmd::animate::print_warnings(&notes);
    let s = &result.summary;
    let mut out = String::new();
    let _ = writeln!(out, "scenario       {}", prep.name);
    let _ = writeln!(
        out,
        "design         method {}, residual of (22) {:.3e}",
        prep.design.method, prep.design.residual
    );
    let _ = writeln!(out, "V0             {:.9e}", s.v0);
    let _ = writeln!(
        out,
        "J(t_end)       {:.9e}  (eq 16 convention; J/V0 = {:.9})",
        s.j_final,
        s.j_final / s.v0
    );
    let _ = writeln!(out, "max dV/dt      {:.3e}", s.max_dv_dt);
    if let Some(th) = &s.thetahat_final {
        let _ = writeln!(out, "max dV_X/dt    {:.3e}", s.max_dvx_dt);
        let _ = writeln!(
            out,
            "thetahat(end)  {th:?} ({})",
            prep.theta_names.join(", ")
        );
    }
    let _ = writeln!(out, "max |tau|      {:.6}", s.max_abs_tau);
    let _ = writeln!(out, "rms |q - q_r|  {:.6e}", s.rms_tracking_error);
    let _ = writeln!(
        out,
        "steps          {} accepted, {} rejected",
        s.steps_accepted, s.steps_rejected
    );
    let (hits, _) = prep.closed_loop.torque_limit_report();
    if hits > 0 {
        let _ = writeln!(out, "torque limits  clipped {hits} times");
    }
    let _ = writeln!(
        out,
        "wrote          {}/{{trajectory.csv, summary.json, plots.svg, plots.png}}",
        args.out.display()
    );
    if let Some(page) = page {
        let _ = writeln!(out, "animation      {}", page.display());
    }
    write_stdout(&out)
}
