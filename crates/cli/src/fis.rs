//! `perform-cli fis ...`: evaluate, sweep and check fuzzy systems.

use crate::exit::{Outcome, bad_input};
use clap::Subcommand;
use std::path::PathBuf;

/// The `fis` subcommands.
#[derive(Debug, Subcommand)]
pub enum FisCommand {
    /// Validate a FIS file and report located errors.
    Check {
        /// The FIS file (TOML or JSON).
        file: PathBuf,
    },
}

/// Runs a `fis` subcommand.
pub fn run(cmd: FisCommand) -> Outcome {
    match cmd {
        FisCommand::Check { file } => Err(bad_input(anyhow::anyhow!(
            "cannot check {}: the fis commands are not built yet",
            file.display()
        ))),
    }
}
