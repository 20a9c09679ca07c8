//! What a scenario run produced. These types are the report: [`RunSet`] serialises as
//! `report.json` (see [`crate::report`] for the files and [`crate::report::schema`] for the
//! JSON Schema generated from these types).

use crate::evaluate::{ItemScore, Metrics};
use crate::{PerformError, RolledNode, RunEvent, Score, WeightPolicy};
use grid::Real;
use schemars::JsonSchema;
use serde::{Serialize, Serializer};
use std::collections::BTreeMap;
use std::fmt;
use std::sync::Arc;
use vehicle_sim::TrajectoryLog;

/// Version of the `report.json` layout: [`RunSet`] and the types under it.
pub const REPORT_SCHEMA_VERSION: u32 = 3;

/// Everything a scenario run produced; serialised, it is `report.json`.
#[derive(Clone, Debug, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct RunSet {
    /// The report layout's version, [`REPORT_SCHEMA_VERSION`].
    pub schema_version: u32,
    /// The tool that wrote the report.
    pub tool: ToolInfo,
    /// The scenario that was run.
    pub scenario: ScenarioInfo,
    /// The seed used (the scenario's, or `--seed`).
    pub seed: u64,
    /// Whether fast mode was on.
    pub fast: bool,
    /// How weights not summing to 1 were treated.
    pub weight_policy: WeightPolicy,
    /// One run per (instance, autonomy), instance-major.
    pub runs: Vec<RunResult>,
}

impl RunSet {
    /// Whether every run completed its evaluation.
    pub fn all_ok(&self) -> bool {
        self.runs.iter().all(|r| r.error().is_none())
    }
}

/// The tool's name and version.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ToolInfo {
    /// `perform`.
    pub name: String,
    /// The crate version that wrote the report.
    pub version: String,
}

impl ToolInfo {
    /// This build of perform.
    pub fn this() -> ToolInfo {
        ToolInfo {
            name: "perform".into(),
            version: env!("CARGO_PKG_VERSION").into(),
        }
    }
}

/// Which scenario was run.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ScenarioInfo {
    /// Scenario name.
    pub name: String,
    /// Mission name.
    pub mission: String,
    /// The file it was read from, as given.
    pub path: String,
    /// `sha256:<hex>` of the scenario file and every file it references.
    pub hash: String,
    /// The scenario's description.
    pub description: Option<String>,
}

/// Whether a run was evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum RunStatus {
    /// Every step of the evaluation completed (the mission may still have failed).
    Ok,
    /// The evaluation stopped; `error` says why and `mission` is null.
    Failed,
}

/// Why a run's evaluation failed: the typed error, shared so that results stay `Clone`.
///
/// It displays (and serialises) as the error and its sources, joined by `": "`.
#[derive(Clone, Debug)]
pub struct RunError(pub Arc<PerformError>);

impl RunError {
    /// The error.
    pub fn error(&self) -> &PerformError {
        &self.0
    }
}

impl From<PerformError> for RunError {
    fn from(e: PerformError) -> Self {
        RunError(Arc::new(e))
    }
}

impl fmt::Display for RunError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&crate::error::chain(self.error()))
    }
}

impl Serialize for RunError {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl JsonSchema for RunError {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "RunError".into()
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let mut schema = String::json_schema(generator);
        schema.insert(
            "description".into(),
            "The error and its causes, joined by \": \"".into(),
        );
        schema
    }
}

/// One (instance, autonomy) run.
#[derive(Clone, Debug, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct RunResult {
    /// Instance index.
    pub instance: u32,
    /// The instance's seed.
    pub instance_seed: u64,
    /// Scenario parameters drawn from ranges for this instance.
    pub parameters: BTreeMap<String, f64>,
    /// Autonomy name (`given` for a scenario scored from given values only).
    pub autonomy: String,
    /// Registry planner, if any.
    pub planner: Option<String>,
    /// Planner parameters in force (after fast-mode overrides).
    pub planner_params: BTreeMap<String, serde_json::Value>,
    /// Whether the evaluation completed, and why not: `status` and `error` in the report
    /// ([`RunResult::error`], [`RunResult::fail`]).
    #[serde(flatten)]
    pub outcome: Outcome,
    /// Whether the mission flow reached its end (a return on the battery warning counts; a
    /// collision, a depleted battery or an event with no transition does not).
    pub mission_completed: bool,
    /// The trajectory CSV, relative to the report, when the run produced a trajectory.
    pub trajectory_csv: Option<String>,
    /// The tasks, in mission order of definition.
    pub tasks: Vec<TaskResult>,
    /// The objectives.
    pub objectives: Vec<ObjectiveResult>,
    /// The mission score.
    pub mission: Option<Score>,
    /// The rolled-up scoring tree.
    pub score_tree: Option<RolledNode>,
    /// Roll-up and run warnings.
    pub warnings: Vec<String>,
    /// What an external autonomy's run did: the command, its exit, the log scored and its
    /// hash (`null` for the other autonomies).
    pub external: Option<crate::external::ExternalRecord>,
    /// The whole trajectory.
    #[serde(skip)]
    pub log: Option<TrajectoryLog>,
}

impl RunResult {
    /// Every scored item (tasks, then objectives) with its path name (`task/subtask`),
    /// depth first, in scenario order.
    pub fn scored_items(&self) -> Vec<(String, &crate::evaluate::ItemScore)> {
        fn walk<'a>(
            prefix: &str,
            s: &'a crate::evaluate::ItemScore,
            out: &mut Vec<(String, &'a crate::evaluate::ItemScore)>,
        ) {
            let name = if prefix.is_empty() {
                s.name.clone()
            } else {
                format!("{prefix}/{}", s.name)
            };
            out.push((name.clone(), s));
            for c in &s.subtasks {
                walk(&name, c, out);
            }
        }
        let mut out = Vec::new();
        for s in self
            .tasks
            .iter()
            .filter_map(|t| t.scored.scoring())
            .chain(self.objectives.iter().filter_map(|o| o.scored.scoring()))
        {
            walk("", s, &mut out);
        }
        out
    }

    /// Records `error` as why the run failed, unless an earlier failure is recorded.
    pub fn fail(&mut self, error: PerformError) {
        if self.outcome.0.is_none() {
            self.outcome.0 = Some(error.into());
        }
    }

    /// Why the evaluation failed, if it did.
    pub fn error(&self) -> Option<&RunError> {
        self.outcome.0.as_ref()
    }
}

/// A run's outcome: `None` when the evaluation completed, else why it failed. In the report
/// it is two fields, `status` (derived from it) and `error`.
#[derive(Clone, Debug, Default)]
pub struct Outcome(pub Option<RunError>);

impl Outcome {
    /// `ok`, or `failed` with an error.
    pub fn status(&self) -> RunStatus {
        match self.0 {
            None => RunStatus::Ok,
            Some(_) => RunStatus::Failed,
        }
    }
}

impl Serialize for Outcome {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        OutcomeFields {
            status: self.status(),
            error: self.0.as_ref(),
        }
        .serialize(s)
    }
}

impl JsonSchema for Outcome {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        OutcomeFields::schema_name()
    }

    fn inline_schema() -> bool {
        true
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        OutcomeFields::json_schema(generator)
    }
}

/// [`Outcome`] as the report writes it.
#[derive(Serialize, JsonSchema)]
#[schemars(rename = "Outcome")]
struct OutcomeFields<'a> {
    /// Whether the evaluation completed.
    status: RunStatus,
    /// Why the evaluation failed, if it did.
    error: Option<&'a RunError>,
}

/// A scored item's result: `None` when it is not scored. In the report it is two fields,
/// `score` (the interval, derived from it) and `scoring` (how it was reached).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scored(pub Option<ItemScore>);

impl Scored {
    /// The score, if scored.
    pub fn score(&self) -> Option<Score> {
        self.0.as_ref().map(|s| s.score)
    }

    /// How the score was reached, if scored.
    pub fn scoring(&self) -> Option<&ItemScore> {
        self.0.as_ref()
    }
}

impl Serialize for Scored {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        ScoredFields {
            score: self.score(),
            scoring: self.scoring(),
        }
        .serialize(s)
    }
}

impl JsonSchema for Scored {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        ScoredFields::schema_name()
    }

    fn inline_schema() -> bool {
        true
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        ScoredFields::json_schema(generator)
    }
}

/// [`Scored`] as the report writes it.
#[derive(Serialize, JsonSchema)]
#[schemars(rename = "Scored")]
struct ScoredFields<'a> {
    /// The score, if scored (the same as `scoring.score`).
    score: Option<Score>,
    /// How the score was reached, if scored.
    scoring: Option<&'a ItemScore>,
}

/// Why a task's segment ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum SegmentEnd {
    /// The task's guidance finished.
    TaskComplete,
    /// The task's or the mission's time limit.
    Timeout,
    /// A battery warning with a transition.
    BatteryWarning,
    /// A fault with a transition.
    Fault,
    /// An obstacle detection with a transition.
    ObstacleDetected,
    /// The battery ran out.
    BatteryDepleted,
    /// A collision ended the run.
    Collision,
    /// The task is not flown (scored from given values).
    NotFlown,
}

impl SegmentEnd {
    /// The run event that transitions react to, if any.
    pub fn run_event(self) -> Option<RunEvent> {
        match self {
            SegmentEnd::TaskComplete | SegmentEnd::NotFlown => Some(RunEvent::TaskComplete),
            SegmentEnd::Timeout => Some(RunEvent::Timeout),
            SegmentEnd::BatteryWarning => Some(RunEvent::BatteryWarning),
            SegmentEnd::Fault => Some(RunEvent::Fault),
            SegmentEnd::ObstacleDetected => Some(RunEvent::ObstacleDetected),
            SegmentEnd::BatteryDepleted | SegmentEnd::Collision => None,
        }
    }
}

/// What happened in one task of one run.
#[derive(Clone, Debug, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct TaskResult {
    /// Task name.
    pub name: String,
    /// Task kind.
    pub kind: String,
    /// Whether the task was reached in the mission flow.
    pub reached: bool,
    /// Whether it was flown by the simulation.
    pub flown: bool,
    /// Start time, s.
    pub start_time: Option<Real>,
    /// End time, s.
    pub end_time: Option<Real>,
    /// Why it ended.
    pub end: Option<SegmentEnd>,
    /// The mission event that followed it, if any.
    pub next_event: Option<String>,
    /// Replans during the task.
    pub replans: usize,
    /// Metric values (measured, then given values on top).
    pub metrics: Metrics,
    /// Names of the metrics the test engineer gave.
    pub given: Vec<String>,
    /// The task's score, if scored: `score` and `scoring` in the report.
    #[serde(flatten)]
    pub scored: Scored,
    /// The first path planned for the task (for figures and path percent error), m.
    pub planned_path: Vec<[Real; 2]>,
    /// The survey lines of a survey task, m (for figures; not in the report).
    #[serde(skip)]
    pub survey_lines: Vec<[[Real; 2]; 2]>,
}

/// One objective's result.
#[derive(Clone, Debug, Serialize, JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct ObjectiveResult {
    /// Name.
    pub name: String,
    /// Metric values over the whole run.
    pub metrics: Metrics,
    /// Names of given metrics.
    pub given: Vec<String>,
    /// The score: `score` and `scoring` in the report.
    #[serde(flatten)]
    pub scored: Scored,
}

/// Planner parameters as report values.
pub(crate) fn json_params(params: &toml::Table) -> BTreeMap<String, serde_json::Value> {
    params
        .iter()
        .map(|(k, v)| {
            let json = serde_json::to_value(v).unwrap_or(serde_json::Value::Null);
            (k.clone(), json)
        })
        .collect()
}
