//! Mapping outcomes to exit codes and printing error chains.
//!
//! The codes every command shares:
//!
//! - **0**: done; for `run` and `verify`, every requirement met; for `report diff` of two
//!   runs, nothing differs beyond the tolerance.
//! - **1** ([`Failure::Evaluation`]): the input was good but the outcome is a failure - a run
//!   failed ("N of M runs failed"), a requirement was not met ("requirements not met: N of M
//!   requirement checks failed" from `run`, "N of M requirement checks not met" from
//!   `verify`), two reports differ ("the reports differ: ...").
//! - **2** ([`Failure::BadInput`]): a file that does not parse, an unknown name, a bad value.
//! - **128 + signal** ([`Failure::Interrupted`]): 130 for SIGINT, 143 for SIGTERM.

use std::process::ExitCode;

/// Why a command did not succeed; decides the exit code.
#[derive(Debug)]
pub enum Failure {
    /// The input was fine but the evaluation failed (no path found, say): exit code 1.
    Evaluation(anyhow::Error),
    /// The input was malformed or unreadable: exit code 2.
    BadInput(anyhow::Error),
    /// Stopped by a signal (its number), having left the output as it was: exit code 128 +
    /// the signal (130 for SIGINT, 143 for SIGTERM), as a shell reports a killed process.
    Interrupted(anyhow::Error, i32),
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
            eprintln!("error: {}", render(&e));
            ExitCode::from(1)
        }
        Err(Failure::BadInput(e)) => {
            eprintln!("error: {}", render(&e));
            ExitCode::from(2)
        }
        Err(Failure::Interrupted(e, signal)) => {
            eprintln!("error: {}", render(&e));
            ExitCode::from(u8::try_from(128 + signal).unwrap_or(u8::MAX))
        }
    }
}

/// The error and its causes joined by ": ", each cause said once: an error whose message
/// already quotes its source (`cannot read x: out of memory`) is not followed by the
/// source again ("out of memory: out of memory" before).
pub fn render(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1) {
        let c = cause.to_string();
        if !c.is_empty() && !text.contains(&c) {
            text.push_str(": ");
            text.push_str(&c);
        }
    }
    text
}

/// Ends the process quietly with exit code 0 when standard output is a pipe its reader
/// closed (`perform-cli run SCENARIO --json | head -1`): a reader that has read enough is
/// not an error. std's print macros panic on that write ("failed printing to stdout:
/// Broken pipe"); this hook turns exactly that panic into the exit, so every subcommand,
/// present and future, gets it without writing through a fallible writer. Any other panic
/// keeps the default report.
pub fn quiet_on_closed_stdout() {
    let default = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let payload = info.payload();
        let message = payload
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| payload.downcast_ref::<&str>().copied())
            .unwrap_or("");
        if is_closed_stdout(message) {
            std::process::exit(0);
        }
        default(info);
    }));
}

/// Whether a panic message is std's report of a write to a closed stdout pipe.
fn is_closed_stdout(message: &str) -> bool {
    message.starts_with("failed printing to stdout")
        && message.to_ascii_lowercase().contains("broken pipe")
}

#[cfg(test)]
mod tests {
    /// An error that quotes its source in its message, as `#[error("...: {source}")]` does.
    #[derive(Debug)]
    struct Quoting {
        path: String,
        source: std::io::Error,
    }

    impl std::fmt::Display for Quoting {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "cannot read {}: {}", self.path, self.source)
        }
    }

    impl std::error::Error for Quoting {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            Some(&self.source)
        }
    }

    #[test]
    fn a_cause_already_quoted_is_not_repeated() {
        let io = std::io::Error::new(std::io::ErrorKind::OutOfMemory, "out of memory");
        let e = anyhow::Error::new(Quoting {
            path: "map.pgm".into(),
            source: io,
        });
        // anyhow's own chain says the source twice.
        assert_eq!(
            format!("{e:#}"),
            "cannot read map.pgm: out of memory: out of memory"
        );
        assert_eq!(super::render(&e), "cannot read map.pgm: out of memory");
        // Causes not yet said are kept, in order.
        let e = anyhow::anyhow!("inner").context("middle").context("outer");
        assert_eq!(super::render(&e), "outer: middle: inner");
    }

    use super::is_closed_stdout;

    #[test]
    fn only_a_closed_stdout_pipe_is_quiet() {
        assert!(is_closed_stdout(
            "failed printing to stdout: Broken pipe (os error 32)"
        ));
        assert!(!is_closed_stdout(
            "failed printing to stderr: Broken pipe (os error 32)"
        ));
        assert!(!is_closed_stdout(
            "failed printing to stdout: No space left on device"
        ));
        assert!(!is_closed_stdout("index out of bounds"));
    }
}
