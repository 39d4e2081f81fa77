//! `optctl simulate [SCENARIO.toml] --out DIR`: runs a closed-loop scenario (the paper's
//! Fig. 3 example when no file is given) and writes trajectory.csv, summary.json and
//! plots.svg into DIR. Ctrl-C (SIGINT) stops the run at the next step: what was simulated
//! so far is written into DIR with summary.json `"interrupted": true` and `t_end` the time
//! reached, and the exit code is 130 (128 + SIGINT); a second Ctrl-C exits at once.

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use clap::Args;
use optctl_sim::diagnosis::{Stability, simulate_diagnosed};
use optctl_sim::output::write_run;
use optctl_sim::{PAPER_FIG3, Scenario, SimError};

use crate::error::CliError;
use crate::output::{write_stderr, write_stdout, write_warnings};

/// Arguments of `optctl simulate`.
#[derive(Args, Debug)]
#[command(
    after_help = "Example:\n  optctl simulate fixtures/panda-sine-payload.toml --out out/panda --deny-warnings\n  (a starter scenario for any robot: optctl scenario --template ROBOT.urdf)"
)]
pub struct SimulateArgs {
    /// Scenario file (TOML, keys: `optctl docs scenario`); the paper's Fig. 3 when absent.
    pub scenario: Option<PathBuf>,
    /// Output folder (created).
    #[arg(long)]
    pub out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Exit 1 when the run gives any warning (stability diagnosis or limit checks; they
    /// are printed on stderr and listed in summary.json `warnings`).
    #[arg(long)]
    pub deny_warnings: bool,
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

/// `--out DIR` must be a folder or not exist yet: an existing regular file there is
/// misuse (exit 2), found before any work is done.
pub fn check_out_dir(out: &Path) -> Result<(), CliError> {
    if out.is_file() {
        return Err(CliError::input(format!(
            "--out {}: is an existing file; give a folder (created if missing)",
            out.display()
        )));
    }
    Ok(())
}

/// Runs `optctl simulate`.
pub fn run(args: &SimulateArgs) -> Result<(), CliError> {
    check_out_dir(&args.out)?;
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
    let models = scenario
        .build_models(&base)
        .map_err(|e| classify(e.in_file(&file)))?;
    let mut prep = scenario
        .prepare_with(&models, &base, &file)
        .map_err(classify)?;
    write_warnings(&prep.warnings);
    let t_end = prep.options.t_end;
    let show = !args.quiet && std::io::stderr().is_terminal();
    let bar = if show {
        let b = indicatif::ProgressBar::new(1000);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{msg} [{bar:40}] {percent}% ({elapsed}, ETA {eta})",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.set_message(format!("simulating {}", prep.name));
        Some(b)
    } else {
        None
    };
    let stop = interrupt_flag();
    let mut tick = |t: f64| {
        if let Some(b) = &bar {
            b.set_position((1000.0 * t / t_end) as u64);
        }
        if stop.load(Ordering::Relaxed) {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    };
    // The diagnosis before the run prints its warnings at once (they explain a
    // divergence), those after the run follow it.
    let print = |st: &Stability| {
        let text: String = st
            .warnings
            .iter()
            .map(|w| format!("warning: {w}\n"))
            .collect();
        match &bar {
            Some(b) => b.suspend(|| write_stderr(&text)),
            None => write_stderr(&text),
        }
    };
    let result = simulate_diagnosed(&scenario, &models, &mut prep, Some(&mut tick), print);
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    // Run failures (divergence, step size) name the scenario they come from.
    let (result, stability) = result.map_err(|e| {
        let mut err = classify(e);
        err.message = format!("{file}: {}", err.message);
        err
    })?;
    for w in &result.summary.warnings[stability.warnings.len()..] {
        write_stderr(&format!("warning: {w}\n"));
    }
    write_run(&args.out, &prep.name, &result, &prep.run_info())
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
        "J(t_end)       {:.9e}  (eq 16 convention; {})",
        s.j_final,
        j_over_v0(s.j_final, s.v0)
    );
    let _ = writeln!(out, "max dV/dt      {:.3e}", s.max_dv_dt);
    if let Some(th) = &s.thetahat_final {
        let _ = writeln!(out, "max dV_X/dt    {:.3e}", s.max_dvx_dt);
        out.push_str(&thetahat_text(th, &prep.theta_names, &prep.theta_true));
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
    let _ = writeln!(out, "{}", stability_line(&stability));
    if !s.warnings.is_empty() {
        let _ = writeln!(
            out,
            "warnings       {} (on stderr and in summary.json)",
            s.warnings.len()
        );
    }
    let _ = writeln!(
        out,
        "wrote          {}/{{trajectory.csv, summary.json, plots.svg, plots.png}}",
        args.out.display()
    );
    if let Some(page) = page {
        let _ = writeln!(out, "animation      {}", page.display());
    }
    write_stdout(&out)?;
    if s.interrupted {
        return Err(CliError::interrupted(format!(
            "{file}: interrupted at t = {:.6} s of {t_end} s; {} holds the run up to there \
             (summary.json \"interrupted\": true)",
            s.t_end,
            args.out.display()
        )));
    }
    if args.deny_warnings && !s.warnings.is_empty() {
        return Err(CliError::run(format!(
            "{file}: {} warning(s) and --deny-warnings",
            s.warnings.len()
        )));
    }
    Ok(())
}

/// A flag that Ctrl-C (SIGINT) sets; the progress callback of the run reads it and stops
/// the integration. A second Ctrl-C exits at once with code 130. Without a handler (one is
/// installed already) the flag stays false and Ctrl-C keeps its default action.
fn interrupt_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let f = Arc::clone(&flag);
    let _ = ctrlc::set_handler(move || {
        if f.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    flag
}

/// One line on the linearized loop: slowest and fastest time constant at q(0), and in
/// sampled-data mode the spectral radius and the largest stable control period.
fn stability_line(st: &Stability) -> String {
    let tc = st.initial.time_constants();
    let e3 = |v: Option<&f64>| match v {
        Some(v) if v.is_finite() => format!("{v:.3e}"),
        _ => "n/a".into(),
    };
    let mut line = format!(
        "stability      time constants at q(0) {} .. {} s",
        e3(tc.first()),
        e3(tc.last())
    );
    if let Some(r) = st.worst.radius {
        let h = [st.initial.max_period, st.worst.max_period]
            .into_iter()
            .flatten()
            .fold(f64::INFINITY, f64::min);
        let _ = write!(
            line,
            "; ZOH spectral radius {r:.6} (worst pose), largest stable period {h:.4e} s"
        );
    }
    line
}

/// `J/V0 = <ratio>`, or `J/V0 = n/a (V0 = 0)` when the run starts on its reference (the
/// ratio of eq (46)'s bound is undefined there), `n/a` for any other non-finite ratio.
pub fn j_over_v0(j: f64, v0: f64) -> String {
    let r = j / v0;
    if v0 == 0.0 {
        "J/V0 = n/a (V0 = 0)".into()
    } else if r.is_finite() {
        format!("J/V0 = {r:.9}")
    } else {
        format!("J/V0 = n/a (J = {}, V0 = {})", finite(j), finite(v0))
    }
}

/// One line per adapted parameter: `thetahat(end)  <name> = <final>  (true <value>)`
/// (`true` omitted when the plant has no value).
fn thetahat_text(th: &[f64], names: &[String], truth: &[f64]) -> String {
    let width = names.iter().map(String::len).max().unwrap_or(1);
    let mut out = String::new();
    for (k, v) in th.iter().enumerate() {
        let name = names.get(k).map_or("?", String::as_str);
        let head = if k == 0 { "thetahat(end)" } else { "" };
        let _ = write!(out, "{head:<15}{name:<width$} = {}", sci(*v));
        if let Some(t) = truth.get(k) {
            let _ = write!(out, "  (true {})", sci(*t));
        }
        out.push('\n');
    }
    out
}

/// `v` as `{:.9e}`, `n/a` when not finite.
fn sci(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.9e}")
    } else {
        "n/a".into()
    }
}

/// `v` in Rust's shortest round-trip form, `n/a` when not finite.
fn finite(v: f64) -> String {
    if v.is_finite() {
        format!("{v}")
    } else {
        "n/a".into()
    }
}
