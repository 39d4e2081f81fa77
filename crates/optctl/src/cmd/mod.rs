//! One module per `optctl` subcommand (the URDF options they share: [`model_args`]).
pub mod animate;
pub mod bench;
pub mod codegen;
pub mod design;
pub mod docs;
pub mod dynamics;
pub mod info;
pub mod model_args;
pub mod plot;
pub mod regressor;
pub mod scenario;
pub mod simulate;
pub mod sweep;
pub mod sweep_out;
pub mod synth;
