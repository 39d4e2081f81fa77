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
enum Command {}

fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {}
}

fn main() {
    let cli = Cli::parse();
    if let Err(e) = run(cli) {
        eprintln!("error: {e}");
        std::process::exit(e.exit_code());
    }
}
