//! `perform-cli verify REPORT.json --requirements REQUIREMENTS.toml [--junit FILE]`: pass or
//! fail a run against the test's requirements (issue 16): a minimum mission, task or
//! objective score, on the crisp value or the interval's lower bound, per autonomy. Prints
//! one line per requirement and run, writes a JUnit XML file for CI with `--junit`, and
//! exits 0 when every requirement is met, 1 when one is not, 2 for bad input.
//!
//! The requirements file:
//!
//! ```toml
//! [[requirements]]
//! name = "safe transit"      # optional; default "ITEM ON >= MIN"
//! item = "transit"           # "mission", or a task or objective name of the report
//! min = 7.0                  # the least score accepted, on [0, 10]
//! on = "lower"               # crisp (default) | lower: the interval's lower bound
//! autonomy = ["PFM/A*"]      # optional: the autonomies it applies to (default: every one)
//! ```
//!
//! A run that failed (no path, say) fails every requirement that applies to it; so does an
//! item the run did not score. The checks are [`perform::requirements`]', which `run` also
//! applies to a scenario's own `[[requirements]]`.

use std::path::PathBuf;

use anyhow::{Context, anyhow};
use clap::Args;
use perform::requirements::{self, Check};
use serde_json::Value;

use crate::exit::{Outcome, bad_input, evaluation};

/// Arguments of `verify`.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// The report of a run: `OUT/report.json` as `perform-cli run` writes it.
    pub report: PathBuf,
    /// The requirements (TOML): `[[requirements]]` with `item`, `min`, and optionally
    /// `name`, `on` (crisp | lower) and `autonomy`.
    #[arg(long, value_name = "REQUIREMENTS.toml")]
    pub requirements: PathBuf,
    /// Also write the results as JUnit XML: one test case per requirement and run.
    #[arg(long, value_name = "FILE.xml")]
    pub junit: Option<PathBuf>,
}

/// Runs `verify`.
pub fn run(args: VerifyArgs) -> Outcome {
    let text = std::fs::read_to_string(&args.report)
        .with_context(|| format!("cannot read {}", args.report.display()))
        .map_err(bad_input)?;
    let report: Value = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a report (JSON)", args.report.display()))
        .map_err(bad_input)?;
    let runs = report["runs"]
        .as_array()
        .filter(|r| !r.is_empty())
        .ok_or_else(|| bad_input(anyhow!("{}: no runs", args.report.display())))?;
    let text = std::fs::read_to_string(&args.requirements)
        .with_context(|| format!("cannot read {}", args.requirements.display()))
        .map_err(bad_input)?;
    let reqs = requirements::parse_requirements(&text, &args.requirements).map_err(bad_input)?;
    let checks =
        requirements::check(runs, &reqs, &requirements::report_items(runs)).map_err(bad_input)?;
    for c in &checks {
        println!("{}", c.line());
    }
    let scenario = report["scenario"]["name"].as_str().unwrap_or("scenario");
    if let Some(path) = &args.junit {
        write_junit(path, scenario, &checks).map_err(bad_input)?;
        println!("wrote {}", path.display());
    }
    verdict(&checks)
}

/// Writes the checks as JUnit XML to `path`, whole or not at all.
pub fn write_junit(path: &std::path::Path, suite: &str, checks: &[Check]) -> anyhow::Result<()> {
    perform::report::write_atomically(path, |tmp| {
        std::fs::write(tmp, requirements::junit(suite, checks))
    })
    .with_context(|| format!("cannot write {}", path.display()))
}

/// Exit 1 with "N of M requirement checks not met" when one is not met; else prints that
/// all are met.
pub fn verdict(checks: &[Check]) -> Outcome {
    let failed = checks.iter().filter(|c| !c.passed()).count();
    if failed > 0 {
        return Err(evaluation(anyhow!(
            "{failed} of {} not met",
            requirements::count_checks(checks.len())
        )));
    }
    println!("all {} met", requirements::count_checks(checks.len()));
    Ok(())
}
