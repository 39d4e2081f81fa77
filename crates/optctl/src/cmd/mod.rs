//! One module per `optctl` subcommand.
pub mod synth;
