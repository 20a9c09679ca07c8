//! Mapping outcomes to exit codes and printing error chains.

use std::process::ExitCode;

/// Why a command did not succeed; decides the exit code.
#[derive(Debug)]
pub enum Failure {
    /// The input was fine but the evaluation failed (no path found, say): exit code 1.
    Evaluation(anyhow::Error),
    /// The input was malformed or unreadable: exit code 2.
    BadInput(anyhow::Error),
}

/// Result type of every subcommand.
pub type Outcome = Result<(), Failure>;

/// Shorthand: wrap any error as bad input.
pub fn bad_input(e: impl Into<anyhow::Error>) -> Failure {
    Failure::BadInput(e.into())
}

/// Shorthand: wrap any error as a failed evaluation.
#[allow(dead_code)]
pub fn evaluation(e: impl Into<anyhow::Error>) -> Failure {
    Failure::Evaluation(e.into())
}

/// Prints the error chain to stderr and returns the exit code.
pub fn finish(outcome: Outcome) -> ExitCode {
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Evaluation(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
        Err(Failure::BadInput(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
