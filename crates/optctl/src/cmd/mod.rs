//! One module per `optctl` subcommand.
pub mod bench;
pub mod dynamics;
pub mod simulate;
pub mod synth;
