//! The `optctl` command line.

mod animation;
mod cmd;
mod error;
mod output;
mod states;

use clap::{Parser, Subcommand};
use error::CliError;

/// URDF manipulator to the optimal and self-optimizing adaptive motion controller of
/// R. Johansson, "Quadratic Optimization of Motion Coordination and Control" (IEEE TAC 1990).
#[derive(Parser)]
#[command(
    name = "optctl",
    version,
    about,
    after_help = "Example:\n  optctl scenario --template ROBOT.urdf > robot.toml\n  optctl simulate robot.toml --out out/robot\n(`optctl <command> --help` shows an example per command)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The rigid-body terms tau, M, C, G and Mdot of eq (1) of a URDF robot at the states
    /// of a JSON file.
    Dynamics(cmd::dynamics::DynamicsArgs),
    /// Synthesize T0 and K (Theorem 1 generalized, eqs 22-26, or 29-32 with S) from the
    /// weights Q, R (and S) in a TOML or JSON file.
    Synth(cmd::synth::SynthArgs),
    /// Weights Q, R from two rates (lambda_q of q~, lambda_z of the surface z1) for a URDF
    /// robot, with T11, T12, K and the time constants per joint.
    Design(cmd::design::DesignArgs),
    /// Simulate a closed-loop scenario (the paper's Fig. 3 when no file is given) and write
    /// trajectory.csv, summary.json and plots into --out.
    Simulate(cmd::simulate::SimulateArgs),
    /// Time the dynamics, regressors and control laws on a URDF robot (median ns per
    /// call) and, with --scenario, the paper's Fig. 3 closed loop.
    Bench(cmd::bench::BenchArgs),
    /// The regressor Y (standard, Slotine-Li or the paper's eq 47, with psi/psi0 for
    /// --unknown) of a URDF robot or the paper's arm, at the states of a JSON file
    /// (--states) or as closed-form expressions (--symbolic).
    Regressor(cmd::regressor::RegressorArgs),
    /// Write the regressor of a URDF robot or the paper's arm as a dependency-free Rust
    /// function of straight-line code.
    Codegen(cmd::codegen::CodegenArgs),
    /// Redraw plots.svg and plots.png of a run folder from its trajectory.csv and
    /// summary.json.
    Plot(cmd::plot::PlotArgs),
    /// Run a robustness sweep (perturbed scenarios under several laws, in parallel, or the
    /// I-th of N shards) and write runs.csv, summary.json and figures into --out; `sweep
    /// merge SHARD_DIR... --out DIR` combines shards.
    Sweep(cmd::sweep::SweepArgs),
    /// Rebuild animation.html (the robot in 3D with the reference ghost, a timeline and the
    /// key time series) from a run folder written by `optctl simulate`.
    Animate(cmd::animate::AnimateArgs),
    /// Print a reference embedded in the binary (`docs scenario`: the scenario file keys).
    Docs(cmd::docs::DocsArgs),
    /// What the loader made of a URDF: joints (type, axis, limits, effort, velocity,
    /// damping, friction, mimic), bodies (mass, com, inertia), parameter names, warnings.
    Info(cmd::info::InfoArgs),
    /// Print a commented starter scenario for a URDF robot (`--template URDF`): its joints,
    /// a limits-aware sine reference and designed weights; it runs as is.
    Scenario(cmd::scenario::ScenarioArgs),
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Dynamics(args) => cmd::dynamics::run(&args),
        Command::Synth(args) => cmd::synth::run(&args),
        Command::Design(args) => cmd::design::run(&args),
        Command::Simulate(args) => cmd::simulate::run(&args),
        Command::Bench(args) => cmd::bench::run(&args),
        Command::Regressor(args) => cmd::regressor::run(&args),
        Command::Codegen(args) => cmd::codegen::run(&args),
        Command::Plot(args) => cmd::plot::run(&args),
        Command::Sweep(args) => cmd::sweep::run(&args),
        Command::Animate(args) => cmd::animate::run(&args),
        Command::Docs(args) => cmd::docs::run(&args),
        Command::Info(args) => cmd::info::run(&args),
        Command::Scenario(args) => cmd::scenario::run(&args),
    }
}

fn main() {
    let cli = Cli::parse();
    if let Err(e) = run(cli) {
        output::write_stderr(&format!("error: {e}\n"));
        std::process::exit(e.exit_code());
    }
}
