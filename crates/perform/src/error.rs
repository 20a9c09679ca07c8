//! The perform crate's error type.

use std::path::PathBuf;

/// Everything that can go wrong describing, running or scoring a mission.
///
/// Each variant names the offending value; messages are lowercase and say what to change.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PerformError {
    /// A score with a NaN or infinite value, or not ordered `lower <= crisp <= upper`.
    /// Prior scores come from the scenario: fix the numbers there.
    #[error("invalid score {{lower: {lower}, upper: {upper}, crisp: {crisp}}}: {reason}")]
    InvalidScore {
        /// Lower end.
        lower: f64,
        /// Upper end.
        upper: f64,
        /// Crisp value.
        crisp: f64,
        /// What is wrong.
        reason: String,
    },
    /// A weight that is negative, NaN or infinite. Weights express relative importance and
    /// must be finite and `>= 0`.
    #[error("weight of {node:?} must be a finite number >= 0, got {weight}")]
    InvalidWeight {
        /// Path of the node from the root, joined with `/`.
        node: String,
        /// The rejected weight.
        weight: f64,
    },
    /// A scoring group with nothing to average: no children, or all weights zero.
    #[error("group {group:?} cannot be scored: {reason}")]
    EmptyGroup {
        /// Path of the group from the root.
        group: String,
        /// Why.
        reason: String,
    },
    /// Two items of one kind share a name. Names identify tasks, events and groups in
    /// transitions, tables and reports, so they must be unique.
    #[error("duplicate {what} name {name:?}")]
    DuplicateName {
        /// What kind of item ("task", "event", ...).
        what: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A name that refers to nothing: a transition to an unknown task, a task in an unknown
    /// group, an unknown metric. The message lists the names that exist.
    #[error("unknown {what} {name:?}{}", known_list(.known))]
    UnknownName {
        /// What kind of item was looked up.
        what: &'static str,
        /// The name that was not found.
        name: String,
        /// The names that do exist.
        known: Vec<String>,
    },
    /// The mission graph is not usable: a task cannot be reached from the start, or the
    /// mission has no tasks.
    #[error("mission {mission:?}: {reason}")]
    InvalidMission {
        /// Mission name.
        mission: String,
        /// What is wrong.
        reason: String,
    },
    /// A scenario parameter range with `min > max` or a non-finite bound.
    #[error("parameter {name:?}: range [{min}, {max}] must be finite with min <= max")]
    InvalidRange {
        /// Parameter name.
        name: String,
        /// Lower bound.
        min: f64,
        /// Upper bound.
        max: f64,
    },
    /// A value outside what a parameter or metric accepts (a negative tolerance, say).
    #[error("{name} = {value}: {reason}")]
    InvalidValue {
        /// What holds the value.
        name: String,
        /// The rejected value, as text.
        value: String,
        /// What is allowed.
        reason: String,
    },
    /// A grid operation failed: an obstacle shape the grid rejects (after a scenario
    /// offset, say), rasterising obstacles, a grid too large to allocate. The cause is the
    /// source; fix the shape or the map.
    #[error("{context}")]
    Grid {
        /// What was being done, e.g. `rasterising the known obstacles`.
        context: String,
        /// The grid's error.
        #[source]
        source: grid::GridError,
    },
    /// A planner could not be built or found no path: the source says which (no path, a
    /// budget spent, a bad parameter).
    #[error("{context}")]
    Plan {
        /// The planner and query, e.g. `planner astar: (1.00, 2.00) -> (5.00, 6.00)`.
        context: String,
        /// The planner's error.
        #[source]
        source: planners::PlanError,
    },
    /// A planner could not be built from its registry name and parameters: an unknown
    /// name, an unknown parameter or a value out of range; the source lists what is known.
    #[error("{context}")]
    Registry {
        /// Which autonomy or study entry asked for it.
        context: String,
        /// The registry's error.
        #[source]
        source: planners::registry::RegistryError,
    },
    /// A task or objective could not be scored (a bound metric missing, no rule firing);
    /// the source says why.
    #[error("{item}")]
    Scoring {
        /// The item, e.g. `task "transit"`, or `the mission roll-up`.
        item: String,
        /// What went wrong.
        #[source]
        source: Box<PerformError>,
    },
    /// A vehicle-sim CSV log could not be read: the file is missing, a row has a NaN or a
    /// value that is not a number, time runs backwards. The source names the line and column.
    #[error("{}", path.display())]
    Log {
        /// The log file.
        path: PathBuf,
        /// vehicle-sim's error.
        #[source]
        source: vehicle_sim::LogError,
    },
    /// A task of a run failed; the source says how.
    #[error("task {task:?}")]
    Task {
        /// The task's name.
        task: String,
        /// What went wrong.
        #[source]
        source: Box<PerformError>,
    },
    /// The simulation rejected its configuration or failed while running (a guidance
    /// route with too few points, a vehicle configuration out of range).
    #[error("{context}")]
    Simulation {
        /// What was being simulated, e.g. `task "transit"`.
        context: String,
        /// The simulator's error.
        #[source]
        source: vehicle_sim::SimError,
    },
    /// A fuzzy system could not evaluate its inputs (a value outside every set, say).
    #[error("{context}")]
    FuzzyEvaluation {
        /// The scored item and its system.
        context: String,
        /// it2fuzzy's error.
        #[source]
        source: it2fuzzy::EvalError,
    },
    /// A trajectory that cannot be used: empty, a NaN position, time running backwards.
    #[error("trajectory sample {index}: {reason}")]
    InvalidTrack {
        /// 0-based sample index.
        index: usize,
        /// What is wrong.
        reason: String,
    },
    /// A metric could not be computed from this run, e.g. station keeping when the vehicle
    /// never entered the zone, or battery remaining from a log without a battery column.
    #[error("metric {metric:?} cannot be computed: {reason}")]
    MetricUnavailable {
        /// The metric's name.
        metric: String,
        /// Why.
        reason: String,
    },
    /// A malformed MOOS `.alog` line, or a log without the variables needed.
    #[error("{source_name}, line {line}: {reason}")]
    Alog {
        /// The file (or `<string>`).
        source_name: String,
        /// 1-based line number (0 when the problem is with the log as a whole).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A malformed trajectory CSV: a missing column, a value that is not a number.
    #[error("{source_name}, line {line}: {reason}")]
    Csv {
        /// The file (or `<string>`).
        source_name: String,
        /// 1-based line number (0 for the file as a whole).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// A scenario file with a syntax error, a wrong type, an unknown key, or values that fail
    /// validation: every problem found, in file order (never empty). Each prints on its own
    /// line as `path:line:column: message`; fix them in the file.
    #[error("{}", problem_lines(.path, .problems))]
    Scenario {
        /// The scenario file.
        path: PathBuf,
        /// What is wrong, where.
        problems: Vec<ScenarioProblem>,
    },
    /// A fuzzy system could not be loaded or evaluated.
    #[error("fuzzy system {system:?}: {reason}")]
    Fuzzy {
        /// The system's name or file.
        system: String,
        /// What went wrong.
        reason: String,
    },
    /// A planner study file (`perform::study`) with a syntax error, a wrong type, an
    /// unknown key, or a value that fails validation. `line` and `column` are 1-based; 0
    /// when the location is unknown.
    #[error("{}: {message}", worded_location(.path, *.line, *.column))]
    Study {
        /// The study file.
        path: PathBuf,
        /// 1-based line (0 if unknown).
        line: usize,
        /// 1-based column (0 if unknown).
        column: usize,
        /// What is wrong, and what was expected.
        message: String,
    },
    /// An output directory that holds files an output does not have (a scenario, notes):
    /// the directory is replaced whole, so it must hold nothing else. Give the run a
    /// directory of its own.
    #[error(
        "{} holds files a run's output does not ({}): it is replaced whole, so give a directory of its own (a new or empty one, or an earlier output)",
        path.display(),
        cut_list(.foreign)
    )]
    ForeignOutputDir {
        /// The directory.
        path: PathBuf,
        /// Its entries that are not output entries.
        foreign: Vec<String>,
    },
    /// A directory to write into whose path runs through a file. Move the file or choose
    /// another path.
    #[error("cannot write into {}: {} is a file, not a directory", path.display(), file.display())]
    NotADirectory {
        /// The directory asked for.
        path: PathBuf,
        /// The file in its way (the path itself or one of its parents).
        file: PathBuf,
    },
    /// Writing stopped at a request (SIGINT or SIGTERM): nothing was changed.
    #[error("interrupted: {} was left as it was", path.display())]
    Interrupted {
        /// The output directory.
        path: PathBuf,
    },
    /// An external autonomy's run failed: the source says how (a non-zero exit, a crash,
    /// a timeout, a missing or unreadable log) and where its stdout and stderr are.
    #[error("external autonomy {autonomy:?}")]
    External {
        /// The autonomy.
        autonomy: String,
        /// What went wrong.
        #[source]
        source: Box<crate::external::ExternalError>,
    },
    /// A file could not be read or written. Check the path and its permissions.
    #[error("cannot access {path:?}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// An MCAP or GeoJSON export could not be written ([`crate::export`]).
    #[error(transparent)]
    Export(#[from] crate::export::ExportError),
}

/// One problem in a scenario file: where, and what is wrong and what was expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScenarioProblem {
    /// 1-based line (0 if unknown).
    pub line: usize,
    /// 1-based column, in characters (0 if unknown).
    pub column: usize,
    /// What is wrong, and what was expected.
    pub message: String,
}

fn problem_lines(path: &std::path::Path, problems: &[ScenarioProblem]) -> String {
    let lines: Vec<String> = problems
        .iter()
        .map(|p| format!("{}: {}", location(path, p.line, p.column), p.message))
        .collect();
    lines.join("\n")
}

/// Up to five names, then how many more.
fn cut_list(names: &[String]) -> String {
    let shown: Vec<&str> = names.iter().take(5).map(String::as_str).collect();
    match names.len() {
        n if n > 5 => format!("{} and {} more", shown.join(", "), n - 5),
        _ => shown.join(", "),
    }
}

fn known_list(known: &[String]) -> String {
    if known.is_empty() {
        String::new()
    } else {
        format!("; known: {}", known.join(", "))
    }
}

fn location(path: &std::path::Path, line: usize, column: usize) -> String {
    match (line, column) {
        (0, _) => path.display().to_string(),
        (l, 0) => format!("{}:{l}", path.display()),
        (l, c) => format!("{}:{l}:{c}", path.display()),
    }
}

/// `e` and its sources, joined by `": "`: the one-line form a report or a table shows.
pub(crate) fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        s.push_str(": ");
        s.push_str(&c.to_string());
        cur = c.source();
    }
    s
}

fn worded_location(path: &std::path::Path, line: usize, column: usize) -> String {
    match (line, column) {
        (0, _) => path.display().to_string(),
        (l, 0) => format!("{}, line {l}", path.display()),
        (l, c) => format!("{}, line {l}, column {c}", path.display()),
    }
}
