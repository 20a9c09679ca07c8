//! A study as OMPL benchmark logs: the text format OMPL's `Benchmark::saveResultsToStream`
//! writes and its `ompl_benchmark_statistics.py` reads into the SQLite database that Planner
//! Arena opens (tables `experiments`, `plannerConfigs`, `runs`, `enums`).
//!
//! One log is one OMPL *experiment*: one map of the study, its start and goal. Each case on
//! the map (a `[[planners]]` row, and each point of each sweep) is one *planner* entry,
//! named `geometric_` and its label (characters other than letters, digits and `_+-.*`
//! become `_`), whose *common properties* are the planner's parameters (`name TYPE =
//! value`, TYPE `BOOLEAN`, `INTEGER`, `REAL` or `VARCHAR(256)`); a sweep's points share
//! the name and differ in their settings, so the database has one planner config each.
//! Every run has these properties:
//!
//! | property | type | value |
//! | --- | --- | --- |
//! | `expansions` | INTEGER | nodes the planner expanded (0 for a failed run) |
//! | `seed` | INTEGER | the run's seed |
//! | `solution length` | REAL | path length, metres; empty for a failed run |
//! | `solution segments` | INTEGER | waypoints less one; empty for a failed run |
//! | `solved` | BOOLEAN | 1 if the planner found a path |
//! | `status` | ENUM | OMPL's `PlannerStatus` order (below) |
//! | `time` | REAL | planning wall-clock time, seconds; empty for a failed run (PERFORM times successful runs only) |
//!
//! `status` is `Exact solution` for a path, and for a failed run its [`PlanError`]:
//! `Invalid start` / `Invalid goal` for a blocked start or goal, `Infeasible` for a
//! complete planner's proof that no path exists, `Timeout` for an exhausted budget, `Abort`
//! for a budget over the limits in force, `Unknown status` otherwise.
//!
//! The header: `PERFORM version` (the parser keeps it as the version), the experiment
//! name (study and map, spaces as `_`: the parser keeps the line's last word), the host,
//! the start time, the setup (study, map size, start, goal, tolerance), the base seed as
//! the random seed, `0 seconds per run` (a study has no time limit: planners stop at their
//! budgets), the memory limit in force as `MB per run`, the seeds as `runs per planner`,
//! and the study's wall-clock time as `seconds spent to collect the data`. No progress
//! properties are written.

use super::results::{CaseResult, RunRecord, Setting, StudyResults};
use super::runner::Study;
use crate::PerformError;
use crate::report::write_atomically;
use grid::Real;
use planners::PlanError;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// OMPL's `PlannerStatus` names, in its order: a run's `status` is an index into this.
pub const STATUS: [&str; 10] = [
    "Unknown status",
    "Invalid start",
    "Invalid goal",
    "Unrecognized goal type",
    "Timeout",
    "Approximate solution",
    "Exact solution",
    "Crash",
    "Abort",
    "Infeasible",
];

/// The run properties, with their types, in the order of each run's values.
pub const RUN_PROPERTIES: [&str; 7] = [
    "expansions INTEGER",
    "seed INTEGER",
    "solution length REAL",
    "solution segments INTEGER",
    "solved BOOLEAN",
    "status ENUM",
    "time REAL",
];

/// What a log says about where and when the study ran.
#[derive(Clone, Debug, PartialEq)]
pub struct OmplLogInfo {
    /// `Running on`: the host name (spaces become `_`).
    pub host: String,
    /// `Starting at`: when the study started, ISO 8601 UTC (`2026-12-17T02:00:00.000000`).
    pub date: String,
    /// `seconds spent to collect the data`: the study's wall-clock time, seconds.
    pub total_seconds: Real,
    /// `MB per run`: the memory limit in force, MiB.
    pub memory_mb: Real,
}

impl OmplLogInfo {
    /// This machine's host name (`/proc/sys/kernel/hostname`, else `$HOSTNAME`, else
    /// `UNKNOWN`) and `started` as UTC.
    pub fn here(started: std::time::SystemTime, total_seconds: Real, memory_mb: Real) -> Self {
        let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
            .ok()
            .or_else(|| std::env::var("HOSTNAME").ok())
            .map(|h| h.trim().to_string())
            .filter(|h| !h.is_empty())
            .unwrap_or_else(|| "UNKNOWN".into());
        let since = started
            .duration_since(std::time::UNIX_EPOCH)
            .unwrap_or_default();
        let date = i64::try_from(since.as_secs())
            .ok()
            .and_then(|s| chrono::DateTime::from_timestamp(s, since.subsec_nanos()))
            .map_or_else(
                || "1970-01-01T00:00:00.000000".into(),
                |d| d.format("%Y-%m-%dT%H:%M:%S%.6f").to_string(),
            );
        OmplLogInfo {
            host,
            date,
            total_seconds,
            memory_mb,
        }
    }
}

/// The index in [`STATUS`] of a run's outcome.
pub fn status(r: &RunRecord) -> usize {
    let name = match &r.error {
        None => "Exact solution",
        Some(PlanError::StartBlocked { .. }) => "Invalid start",
        Some(PlanError::GoalBlocked { .. }) => "Invalid goal",
        Some(PlanError::NoPath { .. }) => "Infeasible",
        Some(PlanError::BudgetExhausted { .. }) => "Timeout",
        Some(PlanError::Limit(_)) => "Abort",
        Some(_) => "Unknown status",
    };
    STATUS.iter().position(|s| *s == name).unwrap_or(0)
}

/// `text` as one word: whitespace and line breaks become `_`.
fn word(text: &str) -> String {
    let w: String = text
        .chars()
        .map(|c| if c.is_whitespace() { '_' } else { c })
        .collect();
    if w.is_empty() { "_".into() } else { w }
}

/// The OMPL planner name of a case: `geometric_` and its label.
pub fn planner_name(label: &str) -> String {
    let name: String = label
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "_+-.*".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect();
    format!("geometric_{name}")
}

fn property_line(s: &Setting) -> String {
    let (ty, value) = match &s.value {
        toml::Value::Boolean(b) => ("BOOLEAN", u8::from(*b).to_string()),
        toml::Value::Integer(i) => ("INTEGER", i.to_string()),
        toml::Value::Float(f) => ("REAL", f.to_string()),
        other => ("VARCHAR(256)", super::results::value_text(other)),
    };
    format!(
        "{} {ty} = {}",
        word(&s.name),
        value.replace(['\n', '\r'], " ")
    )
}

fn run_line(r: &RunRecord) -> String {
    let real = |v: Option<Real>| {
        v.filter(|v| v.is_finite())
            .map_or(String::new(), |v| v.to_string())
    };
    let values = [
        r.expansions.to_string(),
        r.seed.to_string(),
        real(r.length),
        if r.success() {
            r.waypoints.len().saturating_sub(1).to_string()
        } else {
            String::new()
        },
        u8::from(r.success()).to_string(),
        status(r).to_string(),
        real(r.time_ms.map(|t| t / 1e3)),
    ];
    let mut line = String::new();
    for v in values {
        line.push_str(&v);
        line.push_str("; ");
    }
    line
}

/// The cases on map `map`: the table's, then each sweep's.
fn cases_on(results: &StudyResults, map: usize) -> Vec<&CaseResult> {
    let sweeps = results
        .sweeps
        .iter()
        .flat_map(|s| &s.maps)
        .filter(|m| m.map == map)
        .flat_map(|m| &m.lines)
        .flat_map(|l| &l.cases);
    results
        .table
        .iter()
        .filter(|c| c.map == map)
        .chain(sweeps)
        .collect()
}

/// The OMPL benchmark log of map `map` of `study`.
pub fn ompl_log_text(
    study: &Study,
    results: &StudyResults,
    map: usize,
    info: &OmplLogInfo,
) -> String {
    let m = &study.maps()[map];
    let spec = study.spec();
    let title = spec.name.as_deref().unwrap_or("study");
    let g = m.map().grid().geometry();
    let mut t = String::new();
    // Writing to a String cannot fail.
    let _ = writeln!(t, "PERFORM version {}", env!("CARGO_PKG_VERSION"));
    let _ = writeln!(t, "Experiment {}", word(&format!("{title} {}", m.name())));
    let _ = writeln!(t, "Running on {}", word(&info.host));
    let _ = writeln!(t, "Starting at {}", word(&info.date));
    let _ = writeln!(t, "<<<|");
    let setup = [
        format!("PERFORM study {title} ({})", study.path().display()),
        format!(
            "map {}: {} x {} cells of {} m",
            m.name(),
            g.width(),
            g.height(),
            g.resolution()
        ),
        format!(
            "start ({}, {}), goal ({}, {}), goal tolerance {} m",
            m.start().x,
            m.start().y,
            m.goal().x,
            m.goal().y,
            spec.goal_tolerance
        ),
    ];
    for line in setup {
        let _ = writeln!(t, "{}", line.replace(['\n', '\r'], " "));
    }
    let _ = writeln!(t, "|>>>");
    let _ = writeln!(t, "{} is the random seed", spec.base_seed);
    let _ = writeln!(t, "0 seconds per run");
    let _ = writeln!(t, "{} MB per run", info.memory_mb);
    let _ = writeln!(t, "{} runs per planner", results.seeds);
    let _ = writeln!(
        t,
        "{} seconds spent to collect the data",
        info.total_seconds
    );
    let _ = writeln!(t, "1 enum type");
    let _ = writeln!(t, "status|{}", STATUS.join("|"));
    let cases = cases_on(results, map);
    let _ = writeln!(t, "{} planners", cases.len());
    for c in cases {
        let _ = writeln!(t, "{}", planner_name(&c.label));
        let _ = writeln!(t, "{} common properties", c.params.len());
        for s in &c.params {
            let _ = writeln!(t, "{}", property_line(s));
        }
        let _ = writeln!(t, "{} properties for each run", RUN_PROPERTIES.len());
        for p in RUN_PROPERTIES {
            let _ = writeln!(t, "{p}");
        }
        let _ = writeln!(t, "{} runs", c.runs.len());
        for r in &c.runs {
            let _ = writeln!(t, "{}", run_line(r));
        }
        let _ = writeln!(t, ".");
    }
    t
}

/// The files [`write_ompl_logs`] writes for `study` at `path`: `path` itself for a study
/// of one map; else one per map, `STEM-N-MAP.EXT` beside it (N from 1, the map's name as
/// a word).
pub fn ompl_log_paths(path: &Path, study: &Study) -> Vec<PathBuf> {
    let maps = study.maps();
    if maps.len() == 1 {
        return vec![path.to_path_buf()];
    }
    let stem = path
        .file_stem()
        .map_or("ompl".into(), |s| s.to_string_lossy().into_owned());
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    maps.iter()
        .enumerate()
        .map(|(i, m)| {
            let slug = planner_name(&word(m.name()))
                .trim_start_matches("geometric_")
                .replace('*', "_");
            path.with_file_name(format!("{stem}-{}-{slug}{ext}", i + 1))
        })
        .collect()
}

/// Writes the study's OMPL benchmark logs ([`ompl_log_paths`]), each atomically (a
/// temporary file in the same directory, then a rename), and returns their paths.
///
/// # Errors
/// [`PerformError::Io`] if a file cannot be written.
pub fn write_ompl_logs(
    path: &Path,
    study: &Study,
    results: &StudyResults,
    info: &OmplLogInfo,
) -> Result<Vec<PathBuf>, PerformError> {
    let paths = ompl_log_paths(path, study);
    for (map, p) in paths.iter().enumerate() {
        let text = ompl_log_text(study, results, map, info);
        write_atomically(p, |tmp| std::fs::write(tmp, text))?;
    }
    Ok(paths)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_one_word() {
        assert_eq!(word("Chapter 2 u\nshape"), "Chapter_2_u_shape");
        assert_eq!(planner_name("A* (octile)"), "geometric_A*__octile_");
        assert_eq!(
            property_line(&Setting {
                name: "heuristic".into(),
                value: "octile".into()
            }),
            "heuristic VARCHAR(256) = octile"
        );
        assert_eq!(
            property_line(&Setting {
                name: "smooth".into(),
                value: true.into()
            }),
            "smooth BOOLEAN = 1"
        );
    }
}
