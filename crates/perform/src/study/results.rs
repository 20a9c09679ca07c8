//! What a study run returns: one record per run, grouped into cases, with the summaries
//! behind the tables and charts.

use grid::{Point, Real};
use planners::PlanError;

/// A planner parameter set by a sweep: `connection_distance = 5.0`.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    /// The parameter.
    pub name: String,
    /// Its value as the study file gives it.
    pub value: toml::Value,
}

impl Setting {
    /// The value as text: a string without quotes, anything else as TOML writes it.
    ///
    /// ```
    /// use perform::study::Setting;
    /// let s = |v: toml::Value| Setting { name: "p".into(), value: v }.value_text();
    /// assert_eq!((s(5.0.into()), s(100.into()), s("octile".into())), ("5.0".into(), "100".into(), "octile".into()));
    /// ```
    pub fn value_text(&self) -> String {
        value_text(&self.value)
    }

    /// The value as a number (an integer or a float), for a chart's axis.
    pub fn as_real(&self) -> Option<Real> {
        self.value
            .as_float()
            .or_else(|| self.value.as_integer().map(|i| i as Real))
    }
}

/// A TOML value as text: a string without quotes, anything else as TOML writes it.
pub(crate) fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// One planner run: which case and seed, and what came of it. A run that finds no path is
/// a record with `error`, not an error of the study.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRecord {
    /// The map's name.
    pub map: String,
    /// The planner's registry name.
    pub planner: String,
    /// The planner's label in tables and figures.
    pub label: String,
    /// The sweep's series parameter, if any.
    pub series: Option<Setting>,
    /// The sweep's swept parameter, if any.
    pub x: Option<Setting>,
    /// The seed (given to planners with a `seed` parameter).
    pub seed: u64,
    /// Path length (metres) when the planner found a path.
    pub length: Option<Real>,
    /// Planning wall-clock time (milliseconds) when the planner found a path.
    pub time_ms: Option<Real>,
    /// Nodes expanded (0 for a failed run).
    pub expansions: u64,
    /// Why the planner found no path.
    pub error: Option<PlanError>,
    /// The path's waypoints (empty for a failed run).
    pub waypoints: Vec<Point>,
}

impl RunRecord {
    /// Whether the planner found a path.
    pub fn success(&self) -> bool {
        self.length.is_some()
    }
}

/// Every seed of one planner with one set of parameters on one map.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseResult {
    /// Index of the map in [`super::Study::maps`].
    pub map: usize,
    /// The planner's registry name.
    pub planner: String,
    /// The planner's label in tables and figures.
    pub label: String,
    /// The sweep's series parameter, if any.
    pub series: Option<Setting>,
    /// The sweep's swept parameter, if any.
    pub x: Option<Setting>,
    /// Every parameter of the planner at the value its runs were built with (the
    /// registry's default, overridden by the map's `[planners.NAME]` and the study's),
    /// by name; without the per-run `seed`.
    pub params: Vec<Setting>,
    /// One record per seed, in seed order.
    pub runs: Vec<RunRecord>,
}

/// Mean, sample standard deviation, minimum and maximum of some values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spread {
    /// Arithmetic mean.
    pub mean: Real,
    /// Sample standard deviation (`n - 1` in the denominator; 0 for one value).
    pub sd: Real,
    /// Smallest value.
    pub min: Real,
    /// Largest value.
    pub max: Real,
}

impl Spread {
    /// The spread of `values`; `None` when there are none.
    ///
    /// ```
    /// use perform::study::Spread;
    /// let s = Spread::of(&[1.0, 2.0, 3.0]).unwrap();
    /// assert_eq!((s.mean, s.sd, s.min, s.max), (2.0, 1.0, 1.0, 3.0));
    /// assert!(Spread::of(&[]).is_none());
    /// ```
    pub fn of(values: &[Real]) -> Option<Spread> {
        if values.is_empty() {
            return None;
        }
        let n = values.len() as Real;
        let mean = values.iter().sum::<Real>() / n;
        let var = if values.len() > 1 {
            values.iter().map(|v| (v - mean) * (v - mean)).sum::<Real>() / (n - 1.0)
        } else {
            0.0
        };
        Some(Spread {
            mean,
            sd: var.sqrt(),
            min: values.iter().copied().fold(Real::INFINITY, Real::min),
            max: values.iter().copied().fold(Real::NEG_INFINITY, Real::max),
        })
    }
}

/// A case's success count and the spread of its successful runs' lengths and times.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CaseSummary {
    /// Runs that found a path.
    pub successes: usize,
    /// All runs.
    pub runs: usize,
    /// Path lengths of the successful runs (metres).
    pub length: Option<Spread>,
    /// Planning times of the successful runs (milliseconds).
    pub time_ms: Option<Spread>,
}

impl CaseSummary {
    /// `successes / runs`; NaN for a case without runs.
    pub fn success_rate(&self) -> Real {
        self.successes as Real / self.runs as Real
    }
}

impl CaseResult {
    /// The case's success count and spreads.
    pub fn summary(&self) -> CaseSummary {
        let lengths: Vec<Real> = self.runs.iter().filter_map(|r| r.length).collect();
        let times: Vec<Real> = self.runs.iter().filter_map(|r| r.time_ms).collect();
        CaseSummary {
            successes: lengths.len(),
            runs: self.runs.len(),
            length: Spread::of(&lengths),
            time_ms: Spread::of(&times),
        }
    }

    /// The first run (in seed order) that found a path: the one the path figures draw.
    pub fn first_success(&self) -> Option<&RunRecord> {
        self.runs.iter().find(|r| r.success())
    }

    /// The distinct reasons of the failed runs, sorted.
    pub fn failure_reasons(&self) -> Vec<String> {
        let mut reasons: Vec<String> = self
            .runs
            .iter()
            .filter_map(|r| r.error.as_ref().map(ToString::to_string))
            .collect();
        reasons.sort_unstable();
        reasons.dedup();
        reasons
    }
}

/// One line of a sweep's charts: every value of the swept parameter, with the series
/// parameter at one value.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepLine {
    /// The line's legend: `"connection_distance 5.0"`, or the sweep's label without a
    /// series.
    pub label: String,
    /// One case per value of the swept parameter, in order.
    pub cases: Vec<CaseResult>,
}

/// A sweep on one map.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepMap {
    /// Index of the map in [`super::Study::maps`].
    pub map: usize,
    /// One line per value of the series parameter (one line without a series).
    pub lines: Vec<SweepLine>,
}

/// The results of one `[[sweeps]]` entry.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepResult {
    /// The planner's registry name.
    pub planner: String,
    /// The sweep's label.
    pub label: String,
    /// The swept parameter.
    pub x: String,
    /// The series parameter, if any.
    pub series: Option<String>,
    /// One entry per map, in study order.
    pub maps: Vec<SweepMap>,
}

/// Everything a study run gives, in the order of the study file.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyResults {
    /// Seeds per case.
    pub seeds: u64,
    /// The planner table: for each map, one case per `[[planners]]` row.
    pub table: Vec<CaseResult>,
    /// One result per `[[sweeps]]` entry.
    pub sweeps: Vec<SweepResult>,
}

impl StudyResults {
    /// Every run: the table's, map by map, then each sweep's, map by map, line by line.
    pub fn records(&self) -> impl Iterator<Item = &RunRecord> {
        let sweeps = self
            .sweeps
            .iter()
            .flat_map(|s| &s.maps)
            .flat_map(|m| &m.lines)
            .flat_map(|l| &l.cases);
        self.table.iter().chain(sweeps).flat_map(|c| &c.runs)
    }
}
