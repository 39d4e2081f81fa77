//! The `optctl` command line.

mod cmd;
mod error;

use clap::{Parser, Subcommand};
use error::CliError;

/// URDF manipulator to the optimal and self-optimizing adaptive motion controller of
/// R. Johansson, "Quadratic Optimization of Motion Coordination and Control" (IEEE TAC 1990).
#[derive(Parser)]
#[command(name = "optctl", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Synthesize T0 and K (Theorem 1 generalized, eqs 22-26, or 29-32 with S) from the
    /// weights Q, R (and S) in a TOML or JSON file.
    Synth(cmd::synth::SynthArgs),
}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Synth(args) => cmd::synth::run(&args),
    }
}

fn main() {
    let cli = Cli::parse();
    if let Err(e) = run(cli) {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}
