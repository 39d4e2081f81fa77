//! One module per `optctl` subcommand.
