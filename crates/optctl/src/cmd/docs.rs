//! `optctl docs scenario`: prints a reference embedded in the binary, so an installed
//! `optctl` carries its own documentation. The embedded text is
//! `crates/optctl/docs/scenario.md`, a copy of `docs/scenario.md` inside the crate (a
//! packaged crate cannot include files outside its folder); the test
//! `docs_cli::embedded_scenario_reference_matches_docs` keeps the two identical.

use crate::error::CliError;
use crate::output::write_stdout;

/// The scenario file reference (`docs/scenario.md`), embedded at compile time.
pub const SCENARIO_MD: &str = include_str!("../../docs/scenario.md");

/// The references `optctl docs` can print.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum Topic {
    /// The keys of a scenario file (`optctl simulate SCENARIO.toml`).
    Scenario,
}

/// Arguments of `optctl docs`.
#[derive(clap::Args, Debug)]
#[command(after_help = "Example:\n  optctl docs scenario | less")]
pub struct DocsArgs {
    /// Which reference to print.
    pub topic: Topic,
}

/// Runs `optctl docs`: the reference as Markdown on stdout.
pub fn run(args: &DocsArgs) -> Result<(), CliError> {
    match args.topic {
        Topic::Scenario => write_stdout(SCENARIO_MD),
    }
}
