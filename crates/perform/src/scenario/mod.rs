//! Scenario files: the TOML a test engineer writes to describe a test.
//!
//! A scenario is an instance of a mission (section 4.5.1): the world (a `grid` map plus
//! obstacles, some unknown to the vehicle), the vehicle and its starting state, the
//! autonomies under test (planners and their parameters), the tasks with their geometry, the
//! order of the tasks as event-labelled transitions, and how each task is scored. Values that
//! are scenario parameters may be ranges ([`Param`]), sampled per instance from the seed.
//!
//! # Schema (version 1)
//!
//! ```toml
//! schema = 1                      # optional: the format version
//! name = "case-study-1"           # required
//! description = "..."             # optional
//! mission = "waypoint navigation" # optional mission name (default: the scenario name)
//! seed = 1                        # default 0; `perform-cli run --seed N` overrides it
//! instances = 1                   # scenario instances drawn from the parameter ranges (default 1)
//! weight_policy = "normalise"     # normalise (default) | as-given: weights not summing to 1
//!
//! map = "maps/tank.toml"          # a grid map file (TOML, Moving AI .map, ROS map.yaml),
//!                                 # relative to this file; or an inline [map] table in the
//!                                 # grid crate's map TOML schema. Omit it for a scenario
//!                                 # that is scored from given values only.
//!
//! [[obstacles]]                   # obstacles added to the map's true obstacles
//! shape = { kind = "rectangle", min = [8.0, 5.0], max = [10.0, 7.0] }   # a grid Obstacle
//! known = false                   # default true; false: not in the a-priori map, the
//!                                 # vehicle must detect it and replan
//! offset = [0.0, { range = [-1.0, 1.0] }]  # scenario parameter: shift in metres (default 0)
//!
//! [vehicle]
//! model = "tupps"                 # vehicle-sim preset (see vehicle-sim); default "tupps"
//! start = [1.0, 6.0]              # m, parameters
//! heading = 0.0                   # rad, counter-clockwise from east, parameter (default 0)
//! battery = 1.0                   # starting state of charge in [0, 1], parameter (default 1)
//! speed = 0.5                     # cruise speed commanded by guidance, m/s (default 0.5)
//! lookahead = 1.8                 # line-of-sight lookahead, m (default: twice the hull length)
//! config = { battery = { warning_fraction = 0.25 } }  # overrides of the vehicle-sim preset
//! position_uncertainty = 0.02     # m per position sample (eq 7.2; default 0)
//!
//! [current]                       # optional uniform current
//! velocity = [0.0, 0.05]          # m/s east, north; parameters
//!
//! [sim]
//! dt = 0.05                       # integration step, s (default 0.05)
//! log_interval = 0.1              # log period, s (default 0.1)
//! time_limit = 600.0              # s; the run stops and the current task fails (default 3600)
//!
//! [fast]                          # what `--fast` (CI) changes
//! dt = 0.1
//! log_interval = 0.5
//! params = { PRM = { nodes = 300 } }   # per-autonomy planner parameter overrides
//!
//! [[autonomy]]                    # each autonomy under test
//! name = "PFM/A*"                 # as shown in tables
//! planner = "hybrid"              # a planner registry name
//! params = { alpha = 100, beta = 10000, k_a = 300 }
//! speed = 0.5                     # cruise speed this autonomy commands (default: the vehicle's)
//! replan = true                   # replan around detected obstacles (default true)
//! given = { survey = { average_speed = 1.5 } }   # values given for this autonomy's runs,
//!                                 # by task or objective name (override measured ones)
//! # or, instead of planner/params, scripted paths per task (the "generic planner", figure
//! # 7.10): paths = { transit = [[x, y], ...] }; tasks without one fly straight.
//!
//! [[groups]]                      # optional scoring groups (platforms, task groups)
//! name = "asv"
//! weight = 0.5
//! parent = "..."                  # optional enclosing group
//!
//! [[tasks]]                       # the mission's tasks, in nominal order
//! name = "transit"
//! kind = "transit"                # transit | survey | search | deploy | station-keep | image
//!                                 # | dock | recover | endurance | any other name
//! platform = "asv"                # optional
//! group = "asv"                   # optional scoring group (default: the platform's group)
//! weight = 1.0                    # among its siblings; all or none of the siblings weighted
//! behaviours = ["avoid-new-obstacle"]
//! goal = [17.0, 6.0]              # transit: goal (parameters) ...
//! waypoints = [[x, y], ...]       # ... or a waypoint list (parameters)
//! goal_tolerance = 0.3            # m (default 0.5)
//! survey = { center = [8.0, 6.0], length = 10.0, width = 8.0, heading = 0.0, spacing = 1.0,
//!            turn = { kind = "direct" }, start_left = false, tolerance = 0.25,
//!            min_coverage = 0.9, planned = true }    # survey: a vehicle-sim lawnmower box;
//!                                 # legs planned by the autonomy unless planned = false
//! station = [x, y]                # station-keep: station, and
//! zone_radius = 5.0               #   zone that starts the measurement (m)
//! hold = 60.0                     #   seconds to hold after entering
//! dock = [x, y]                   # dock: dock position, approach_radius, capture_radius
//! object = [x, y]                 # search: the true object, and match_radius
//! detections = [{ t = 10.0, position = [x, y], probability = 0.8 }]  # search: the list
//! time_limit = 300.0              # s for this task
//! given = { image_clarity = "clear", deployed = true }   # values from the test engineer
//! score = { fis = "fis/case-study-1-5set.toml", inputs = { distance = "total_distance", cpa = "cpa" } }
//! #   fis: a FIS file (it2fuzzy schema) relative to this file, or an inline table
//! #   ([tasks.score.fis]); inputs: every fuzzy input bound to a metric (see METRICS, or a
//! #   given value's name); output = "score" picks an output (default: the first);
//! #   rescale = { distance = [98.0, 196.0] } maps that metric range onto the input's domain
//! #   (the re-scaled sets of Case Study IV). A linguistic term enters as the centre of its
//! #   set's core.
//! # score = { binary = "deployed" }          0 or 10 from a boolean metric
//! # score = { prior = 8.5 }                  a score from earlier tests (lower/upper optional)
//! [[tasks.subtasks]]              # or: score subtasks, rolled up into this task (eq 8.9)
//! name = "detection-accuracy"
//! weight = 0.5
//! score = { ... }                 # subtasks nest the same way
//!
//! [[objectives]]                  # scored items spanning the whole run (Case Study V)
//! name = "endurance"
//! score = { fis = "...", inputs = { battery = "battery_remaining", completion = "survey_completion" } }
//!
//! [[transitions]]                 # task order as a graph; default: the tasks in order
//! from = "survey-1"               # a task or "start"
//! event = "detect-battery-charge-warning"
//! to = "transit-home"             # a task or "end"
//! on = "battery-warning"          # the run event that fires it: task-complete (default),
//!                                 # battery-warning, obstacle-detected, fault, timeout
//! ```
//!
//! Every key is checked: an unknown key, a wrong type, a metric bound to no fuzzy input, a
//! negative weight, an unknown task in a transition - each is a [`PerformError::Scenario`]
//! naming the file, line and column.

use crate::metrics::Detection;
use crate::mission::{END, Mission, START, Task, TaskKind, Transition};
use crate::score::{Score, WeightPolicy};
use crate::{Param, PerformError};
use grid::{Map, Obstacle};
use it2fuzzy::System;
use serde::Deserialize;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use toml::Spanned;

/// The scenario format version this crate reads.
pub const SCHEMA_VERSION: u32 = 1;

/// The events a run raises, which transitions react to (`on = ...`).
pub const RUN_EVENTS: [&str; 5] = [
    "task-complete",
    "battery-warning",
    "obstacle-detected",
    "fault",
    "timeout",
];

/// Every metric a run or a log can provide, with its unit, for binding to fuzzy inputs.
pub const METRICS: [(&str, &str); 24] = [
    ("total_distance", "m, eq 7.1"),
    ("total_distance_uncertainty", "m, eq 7.2"),
    ("duration", "s"),
    ("average_speed", "m/s, distance over time"),
    ("mean_speed", "m/s, mean of logged speed"),
    ("cpa", "m, closest point of approach to any obstacle"),
    ("cpa_time", "s since the task started"),
    ("path_percent_error", "%, flown vs planned length"),
    ("cross_track_mean", "m"),
    ("cross_track_max", "m"),
    ("cross_track_rms", "m"),
    ("survey_completion", "%, track lines flown"),
    ("battery_remaining", "%, state of charge at the end"),
    ("battery_used", "%, state of charge used"),
    (
        "station_keeping_radius",
        "m, furthest after entering the zone",
    ),
    ("station_keeping_mean", "m"),
    ("station_keeping_rms", "m"),
    ("docking_time", "s"),
    ("detection_location_error", "m"),
    ("detection_time", "s since the task started"),
    ("detection_rank", "1 = the true object is first in the list"),
    ("final_distance_to_goal", "m"),
    ("replans", "count of replans after detections"),
    (
        "completed",
        "true if the task reached its end condition (boolean)",
    ),
];

pub use crate::metrics::MetricValue;

/// Where a fuzzy system comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum FisSource {
    /// A FIS file, resolved against the scenario's directory.
    File(PathBuf),
    /// A FIS written inline in the scenario (the it2fuzzy TOML schema).
    Inline(toml::Table),
}

/// A fuzzy input bound to a metric.
#[derive(Clone, Debug, PartialEq)]
pub struct InputBinding {
    /// The fuzzy system's input.
    pub input: String,
    /// Its index in the system's inputs.
    pub index: usize,
    /// The metric feeding it.
    pub metric: String,
    /// `[lo, hi]`: the metric's range that maps linearly onto the input's domain (the
    /// dissertation's re-scaled distance sets of Case Study IV, figures 8.2-8.3). Mapping the
    /// value is the same as stretching every set of the input onto `[lo, hi]`.
    pub rescale: Option<[f64; 2]>,
}

impl InputBinding {
    /// The crisp value the fuzzy input receives for metric value `v` (rescaled if asked).
    pub fn input_value(&self, v: f64, domain: [f64; 2]) -> f64 {
        match self.rescale {
            None => v,
            Some([lo, hi]) => domain[0] + (v - lo) * (domain[1] - domain[0]) / (hi - lo),
        }
    }
}

/// How a scored item gets its score.
#[derive(Clone, Debug)]
pub enum ScoreSpec {
    /// An interval type-2 fuzzy system whose inputs are bound to metrics.
    Fuzzy {
        /// The loaded system.
        system: Arc<System>,
        /// Where it came from.
        source: FisSource,
        /// One binding per input of the system, in input order.
        inputs: Vec<InputBinding>,
        /// Index of the output used.
        output: usize,
    },
    /// 10 if the boolean metric is true, 0 if false.
    Binary {
        /// The metric holding the outcome.
        metric: String,
    },
    /// A score from earlier tests.
    Prior(Score),
}

/// A scored (sub)task or objective: its weight, score and the values the test engineer gives.
#[derive(Clone, Debug)]
pub struct ScoredItem {
    /// Name in tables and reports.
    pub name: String,
    /// Weight among its siblings; `None` when no sibling has one (equal weights).
    pub weight: Option<f64>,
    /// How it is scored; `None` for a task scored by its subtasks or not scored at all.
    pub score: Option<ScoreSpec>,
    /// Metric values given by the test engineer (override computed ones).
    pub given: BTreeMap<String, MetricValue>,
    /// Subtasks rolled up into this item.
    pub subtasks: Vec<ScoredItem>,
}

impl ScoredItem {
    /// Whether the item contributes a score (its own or its subtasks').
    pub fn is_scored(&self) -> bool {
        self.score.is_some() || !self.subtasks.is_empty()
    }
}

/// A lawnmower survey box, in the terms of vehicle-sim's lawnmower generator.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurveySpec {
    /// Centre of the box, m (parameters).
    pub center: [Param; 2],
    /// Extent along the lines, m (parameter).
    pub length: Param,
    /// Extent across the lines, m (parameter).
    pub width: Param,
    /// Direction of the first line, rad counter-clockwise from east (default 0).
    #[serde(default)]
    pub heading: f64,
    /// Line spacing, m.
    pub spacing: f64,
    /// Turn style between lines (vehicle-sim's `TurnStyle`; default direct).
    #[serde(default)]
    pub turn: vehicle_sim::TurnStyle,
    /// Start on the left-hand side of the box (default false).
    #[serde(default)]
    pub start_left: bool,
    /// A line is flown when the track stays within this many metres of it (default: a
    /// quarter of the spacing).
    pub tolerance: Option<f64>,
    /// Share of a line's length that must be flown within tolerance (default 0.9).
    pub min_coverage: Option<f64>,
    /// Plan each leg between survey waypoints with the autonomy's planner (default true);
    /// false follows the lines with vehicle-sim's line-of-sight guidance.
    #[serde(default = "yes")]
    pub planned: bool,
}

impl SurveySpec {
    /// The line tolerance in force.
    pub fn tolerance(&self) -> f64 {
        self.tolerance.unwrap_or(0.25 * self.spacing)
    }

    /// The minimum coverage in force.
    pub fn min_coverage(&self) -> f64 {
        self.min_coverage.unwrap_or(0.9)
    }
}

/// A task's geometry and limits, by kind.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TaskGeometry {
    /// Transit goal (parameters).
    pub goal: Option<[Param; 2]>,
    /// Transit waypoints (parameters).
    pub waypoints: Vec<[Param; 2]>,
    /// Arrival tolerance, m (default 0.5).
    pub goal_tolerance: f64,
    /// Survey box.
    pub survey: Option<SurveySpec>,
    /// Station to keep (parameters).
    pub station: Option<[Param; 2]>,
    /// Station-keeping zone radius, m.
    pub zone_radius: Option<f64>,
    /// Seconds to hold station.
    pub hold: Option<f64>,
    /// Dock position (parameters).
    pub dock: Option<[Param; 2]>,
    /// Docking approach radius, m.
    pub approach_radius: Option<f64>,
    /// Docking capture radius, m.
    pub capture_radius: Option<f64>,
    /// The true object of a search (parameters).
    pub object: Option<[Param; 2]>,
    /// Detections within this distance of the object match it, m.
    pub match_radius: Option<f64>,
    /// The vehicle's detection list, if given.
    pub detections: Vec<Detection>,
    /// Time limit for the task, s.
    pub time_limit: Option<f64>,
}

/// One mission task as the scenario describes it.
#[derive(Clone, Debug)]
pub struct TaskSpec {
    /// Scoring group, if any.
    pub group: Option<String>,
    /// Weight, score, given values and subtasks.
    pub item: ScoredItem,
    /// Geometry and limits.
    pub geometry: TaskGeometry,
}

/// An objective spanning the whole run.
#[derive(Clone, Debug)]
pub struct ObjectiveSpec {
    /// Scoring group, if any.
    pub group: Option<String>,
    /// Weight, score, given values and subtasks.
    pub item: ScoredItem,
}

/// A scoring group.
#[derive(Clone, Debug, PartialEq)]
pub struct GroupSpec {
    /// Name.
    pub name: String,
    /// Weight among its siblings.
    pub weight: Option<f64>,
    /// Enclosing group.
    pub parent: Option<String>,
}

/// An obstacle added by the scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct ObstacleSpec {
    /// The shape.
    pub shape: Obstacle,
    /// Whether it is in the a-priori map (false: detected at run time).
    pub known: bool,
    /// Shift, m (parameters).
    pub offset: [Param; 2],
}

/// How an autonomy under test plans.
#[derive(Clone, Debug, PartialEq)]
pub enum Guidance {
    /// A planner from the registry, with `name=value` parameters.
    Planner {
        /// Registry name.
        planner: String,
        /// Parameters, as the registry's `build_from_table` takes them.
        params: toml::Table,
    },
    /// Scripted paths by task name (the dissertation's "generic planner"); tasks without
    /// one are flown straight between their points.
    Scripted {
        /// Path per task, m.
        paths: BTreeMap<String, Vec<[f64; 2]>>,
    },
}

/// One autonomy under test.
#[derive(Clone, Debug, PartialEq)]
pub struct AutonomySpec {
    /// Name in tables and reports.
    pub name: String,
    /// What it plans with.
    pub guidance: Guidance,
    /// Cruise speed this autonomy commands, m/s (`None`: the vehicle's).
    pub speed: Option<f64>,
    /// Whether to replan around detected obstacles.
    pub replan: bool,
    /// Metric values the test engineer gives for this autonomy's runs, by task (or
    /// objective) name; they override measured ones (section 8.2: "the average speed input
    /// is arbitrarily given the same values for each algorithm").
    pub given: BTreeMap<String, BTreeMap<String, MetricValue>>,
}

/// vehicle-sim's preset vehicles by scenario name.
pub const VEHICLE_MODELS: [&str; 4] = ["tupps", "tupps-v2", "survey-asv", "remus100"];

/// The vehicle and its starting state.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleSpec {
    /// vehicle-sim preset name (one of [`VEHICLE_MODELS`]).
    pub model: String,
    /// The preset with the scenario's `[vehicle.config]` overrides applied.
    pub config: vehicle_sim::VehicleConfig,
    /// Start position (parameters); `None` = the map's start.
    pub start: Option<[Param; 2]>,
    /// Start heading, rad (parameter).
    pub heading: Param,
    /// Starting state of charge (parameter).
    pub battery: Param,
    /// Cruise speed, m/s; `None` = 0.5 m/s.
    pub speed: Option<f64>,
    /// Line-of-sight lookahead distance of the path follower, m; `None` = twice the hull
    /// length. Slow-turning vehicles need more.
    pub lookahead: Option<f64>,
    /// Position uncertainty per sample, m (eq 7.2).
    pub position_uncertainty: f64,
}

/// Simulation settings.
#[derive(Clone, Debug, PartialEq)]
pub struct SimSpec {
    /// Integration step, s.
    pub dt: f64,
    /// Log period, s.
    pub log_interval: f64,
    /// Whole-run time limit, s.
    pub time_limit: f64,
}

/// What fast mode changes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FastSpec {
    /// Integration step, s.
    pub dt: Option<f64>,
    /// Log period, s.
    pub log_interval: Option<f64>,
    /// Time limit, s.
    pub time_limit: Option<f64>,
    /// Planner parameter overrides per autonomy name.
    pub params: BTreeMap<String, toml::Table>,
}

/// A transition's run-time trigger.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Trigger {
    /// The task it leaves, or `"start"`.
    pub from: String,
    /// The run event that fires it (one of [`RUN_EVENTS`]).
    pub on: String,
    /// The mission event name.
    pub event: String,
}

/// A loaded, validated scenario.
#[derive(Clone, Debug)]
pub struct Scenario {
    /// Scenario name.
    pub name: String,
    /// Description.
    pub description: Option<String>,
    /// The file it was read from.
    pub path: PathBuf,
    /// SHA-256 of the scenario text and every file it references, hex.
    pub hash: String,
    /// Seed (before `--seed` overrides).
    pub seed: u64,
    /// Number of instances drawn from the parameter ranges.
    pub instances: u32,
    /// Treatment of weights not summing to 1.
    pub weight_policy: WeightPolicy,
    /// The world, if the scenario is simulated.
    pub map: Option<Map>,
    /// Extra obstacles.
    pub obstacles: Vec<ObstacleSpec>,
    /// Vehicle.
    pub vehicle: VehicleSpec,
    /// Uniform current (parameters).
    pub current: Option<[Param; 2]>,
    /// Simulation settings.
    pub sim: SimSpec,
    /// Fast-mode overrides.
    pub fast: FastSpec,
    /// The autonomies under test.
    pub autonomies: Vec<AutonomySpec>,
    /// The mission graph.
    pub mission: Mission,
    /// Per-task scenario data, parallel to `mission.tasks()`.
    pub tasks: Vec<TaskSpec>,
    /// Whole-run objectives.
    pub objectives: Vec<ObjectiveSpec>,
    /// Scoring groups.
    pub groups: Vec<GroupSpec>,
    /// Run-time triggers of the transitions.
    pub triggers: Vec<Trigger>,
    /// Files referenced (FIS and map files), for hashing and messages.
    pub referenced_files: Vec<PathBuf>,
}

impl Scenario {
    /// Reads and validates the scenario at `path`.
    ///
    /// # Errors
    /// [`PerformError::Io`] if it cannot be read, [`PerformError::Scenario`] otherwise.
    pub fn load(path: impl AsRef<Path>) -> Result<Scenario, PerformError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| PerformError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Scenario::from_toml_str(&text, path)
    }

    /// Parses and validates scenario `text`; `path` names it in errors and relative file
    /// references are resolved against its directory.
    ///
    /// # Errors
    /// [`PerformError::Scenario`] with line and column for every problem found.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Scenario, PerformError> {
        let loc = Locator { text, path };
        let raw: RawScenario = toml::from_str(text).map_err(|e| loc.toml_error(&e))?;
        loc.build(raw)
    }

    /// The directory relative references are resolved against.
    pub fn base_dir(&self) -> &Path {
        self.path.parent().unwrap_or_else(|| Path::new("."))
    }

    /// Whether the scenario flies the vehicle (it has a map and autonomies).
    pub fn is_simulated(&self) -> bool {
        self.map.is_some() && !self.autonomies.is_empty()
    }

    /// The scoring group a task or objective belongs to, if any.
    pub fn group(&self, name: &str) -> Option<&GroupSpec> {
        self.groups.iter().find(|g| g.name == name)
    }
}

// ---------------------------------------------------------------------------------------
// The TOML form.

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    schema: Option<Spanned<u32>>,
    name: Spanned<String>,
    description: Option<String>,
    mission: Option<String>,
    #[serde(default)]
    seed: u64,
    instances: Option<Spanned<u32>>,
    #[serde(default)]
    weight_policy: WeightPolicy,
    map: Option<Spanned<toml::Value>>,
    #[serde(default)]
    obstacles: Vec<Spanned<RawObstacle>>,
    vehicle: Option<Spanned<RawVehicle>>,
    current: Option<RawCurrent>,
    sim: Option<Spanned<RawSim>>,
    fast: Option<Spanned<RawFast>>,
    #[serde(default)]
    autonomy: Vec<Spanned<RawAutonomy>>,
    #[serde(default)]
    groups: Vec<Spanned<RawGroup>>,
    #[serde(default)]
    tasks: Vec<Spanned<RawTask>>,
    #[serde(default)]
    objectives: Vec<Spanned<RawItem>>,
    #[serde(default)]
    transitions: Vec<Spanned<RawTransition>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawObstacle {
    shape: Spanned<toml::Table>,
    #[serde(default = "yes")]
    known: bool,
    offset: Option<[Param; 2]>,
}

fn yes() -> bool {
    true
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVehicle {
    model: Option<Spanned<String>>,
    config: Option<Spanned<toml::Table>>,
    start: Option<[Param; 2]>,
    heading: Option<Param>,
    battery: Option<Spanned<Param>>,
    speed: Option<Spanned<f64>>,
    lookahead: Option<Spanned<f64>>,
    position_uncertainty: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCurrent {
    velocity: [Param; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSim {
    dt: Option<f64>,
    log_interval: Option<f64>,
    time_limit: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFast {
    dt: Option<f64>,
    log_interval: Option<f64>,
    time_limit: Option<f64>,
    #[serde(default)]
    params: BTreeMap<String, toml::Table>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawAutonomy {
    name: Spanned<String>,
    planner: Option<Spanned<String>>,
    #[serde(default)]
    params: toml::Table,
    paths: Option<BTreeMap<String, Vec<[f64; 2]>>>,
    speed: Option<Spanned<f64>>,
    #[serde(default = "yes")]
    replan: bool,
    #[serde(default)]
    given: BTreeMap<String, BTreeMap<String, Spanned<toml::Value>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGroup {
    name: Spanned<String>,
    weight: Option<Spanned<f64>>,
    parent: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTask {
    name: Spanned<String>,
    kind: TaskKind,
    platform: Option<String>,
    group: Option<Spanned<String>>,
    weight: Option<Spanned<f64>>,
    #[serde(default)]
    behaviours: BTreeSet<String>,
    goal: Option<[Param; 2]>,
    #[serde(default)]
    waypoints: Vec<[Param; 2]>,
    goal_tolerance: Option<Spanned<f64>>,
    survey: Option<Spanned<SurveySpec>>,
    station: Option<[Param; 2]>,
    zone_radius: Option<Spanned<f64>>,
    hold: Option<Spanned<f64>>,
    dock: Option<[Param; 2]>,
    approach_radius: Option<Spanned<f64>>,
    capture_radius: Option<Spanned<f64>>,
    object: Option<[Param; 2]>,
    match_radius: Option<Spanned<f64>>,
    #[serde(default)]
    detections: Vec<Detection>,
    time_limit: Option<Spanned<f64>>,
    score: Option<Spanned<RawScore>>,
    #[serde(default)]
    given: BTreeMap<String, Spanned<toml::Value>>,
    #[serde(default)]
    subtasks: Vec<Spanned<RawItem>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawItem {
    name: Spanned<String>,
    group: Option<Spanned<String>>,
    weight: Option<Spanned<f64>>,
    score: Option<Spanned<RawScore>>,
    #[serde(default)]
    given: BTreeMap<String, Spanned<toml::Value>>,
    #[serde(default)]
    subtasks: Vec<Spanned<RawItem>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScore {
    fis: Option<Spanned<toml::Value>>,
    inputs: Option<Spanned<BTreeMap<String, Spanned<String>>>>,
    output: Option<Spanned<String>>,
    #[serde(default)]
    rescale: BTreeMap<String, Spanned<[f64; 2]>>,
    binary: Option<Spanned<String>>,
    prior: Option<Spanned<f64>>,
    lower: Option<f64>,
    upper: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTransition {
    from: String,
    event: String,
    to: String,
    on: Option<Spanned<String>>,
}

// ---------------------------------------------------------------------------------------
// Validation with locations.

struct Locator<'a> {
    text: &'a str,
    path: &'a Path,
}

impl Locator<'_> {
    fn line_column(&self, offset: usize) -> (usize, usize) {
        let offset = offset.min(self.text.len());
        let before = &self.text[..offset];
        let line = before.matches('\n').count() + 1;
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        (line, before[line_start..].chars().count() + 1)
    }

    fn error_at(&self, offset: Option<usize>, message: impl Into<String>) -> PerformError {
        let (line, column) = offset.map_or((0, 0), |o| self.line_column(o));
        PerformError::Scenario {
            path: self.path.to_path_buf(),
            line,
            column,
            message: message.into(),
        }
    }

    fn at<T>(&self, s: &Spanned<T>, message: impl Into<String>) -> PerformError {
        self.error_at(Some(s.span().start), message)
    }

    fn toml_error(&self, e: &toml::de::Error) -> PerformError {
        self.error_at(
            Some(e.span().map_or(0, |s| s.start)),
            e.message().trim_end().to_string(),
        )
    }

    fn resolve(&self, rel: &str) -> PathBuf {
        let p = Path::new(rel);
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            self.path.parent().unwrap_or_else(|| Path::new(".")).join(p)
        }
    }

    fn non_negative(
        &self,
        s: &Option<Spanned<f64>>,
        what: &str,
    ) -> Result<Option<f64>, PerformError> {
        match s {
            None => Ok(None),
            Some(v) if v.get_ref().is_finite() && *v.get_ref() >= 0.0 => Ok(Some(*v.get_ref())),
            Some(v) => Err(self.at(
                v,
                format!("{what} must be a finite number >= 0, got {}", v.get_ref()),
            )),
        }
    }

    fn build(&self, raw: RawScenario) -> Result<Scenario, PerformError> {
        if let Some(v) = &raw.schema
            && *v.get_ref() != SCHEMA_VERSION
        {
            return Err(self.at(
                v,
                format!(
                    "schema version {} is not supported; this perform reads version {SCHEMA_VERSION}",
                    v.get_ref()
                ),
            ));
        }
        let name = raw.name.get_ref().trim().to_string();
        if name.is_empty() {
            return Err(self.at(&raw.name, "the scenario name must not be empty"));
        }
        let instances = match &raw.instances {
            None => 1,
            Some(n) if *n.get_ref() >= 1 => *n.get_ref(),
            Some(n) => return Err(self.at(n, "instances must be at least 1")),
        };
        let mut referenced_files = Vec::new();

        let map = match &raw.map {
            None => None,
            Some(spanned) => Some(self.map(spanned, &mut referenced_files)?),
        };

        let mut obstacles = Vec::with_capacity(raw.obstacles.len());
        for (i, o) in raw.obstacles.iter().enumerate() {
            let o_ref = o.get_ref();
            let shape: Obstacle = toml::Value::Table(o_ref.shape.get_ref().clone())
                .try_into()
                .map_err(|e: toml::de::Error| {
                    self.at(
                        &o_ref.shape,
                        format!("obstacle {i}: {}", e.message().trim_end()),
                    )
                })?;
            shape
                .validate()
                .map_err(|e| self.at(&o_ref.shape, format!("obstacle {i}: {e}")))?;
            let offset = o_ref
                .offset
                .unwrap_or([Param::Value(0.0), Param::Value(0.0)]);
            for (k, p) in offset.iter().enumerate() {
                p.validate(&format!("obstacles[{i}].offset[{k}]"))
                    .map_err(|e| self.at(o, e.to_string()))?;
            }
            obstacles.push(ObstacleSpec {
                shape,
                known: o_ref.known,
                offset,
            });
        }

        let vehicle = self.vehicle(raw.vehicle.as_ref())?;
        let current = raw.current.as_ref().map(|c| c.velocity);
        let sim = self.sim(raw.sim.as_ref())?;
        let fast = self.fast(raw.fast.as_ref())?;
        let item_names: Vec<String> = raw
            .tasks
            .iter()
            .map(|t| t.get_ref().name.get_ref().clone())
            .chain(
                raw.objectives
                    .iter()
                    .map(|o| o.get_ref().name.get_ref().clone()),
            )
            .collect();
        let autonomies = self.autonomies(&raw.autonomy, &item_names)?;
        for (name, over) in &fast.params {
            if let Some(Guidance::Planner { planner, params }) = autonomies
                .iter()
                .find(|a| &a.name == name)
                .map(|a| &a.guidance)
            {
                let mut merged = params.clone();
                merged.extend(over.iter().map(|(k, v)| (k.clone(), v.clone())));
                if let Err(e) = planners::registry::build_from_table(planner, &merged) {
                    let at = raw.fast.as_ref().map(|f| f.span().start);
                    return Err(
                        self.error_at(at, format!("fast.params.{name}: {}", error_chain(&e)))
                    );
                }
            }
            if !autonomies.iter().any(|a| &a.name == name) {
                let at = raw.fast.as_ref().map(|f| f.span().start);
                return Err(self.error_at(
                    at,
                    format!(
                        "fast.params names autonomy {name:?}, which is not under test; known: {}",
                        autonomies
                            .iter()
                            .map(|a| a.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
        }

        // Groups.
        let mut groups: Vec<GroupSpec> = Vec::new();
        for g in &raw.groups {
            let gr = g.get_ref();
            let gname = gr.name.get_ref().clone();
            if groups.iter().any(|x| x.name == gname) {
                return Err(self.at(&gr.name, format!("duplicate group name {gname:?}")));
            }
            groups.push(GroupSpec {
                name: gname,
                weight: self.weight(&gr.weight)?,
                parent: gr.parent.as_ref().map(|p| p.get_ref().clone()),
            });
        }
        let group_names: Vec<String> = groups.iter().map(|g| g.name.clone()).collect();
        for (g, raw_g) in groups.iter().zip(&raw.groups) {
            if let (Some(parent), Some(span)) = (&g.parent, &raw_g.get_ref().parent) {
                if !group_names.contains(parent) {
                    return Err(self.at(span, unknown("group", parent, &group_names)));
                }
                // Walk up: a group must not be its own ancestor.
                let mut at = Some(parent.clone());
                let mut steps = 0;
                while let Some(p) = at {
                    if p == g.name || steps > groups.len() {
                        return Err(
                            self.at(span, format!("group {:?} is its own ancestor", g.name))
                        );
                    }
                    at = groups
                        .iter()
                        .find(|x| x.name == p)
                        .and_then(|x| x.parent.clone());
                    steps += 1;
                }
            }
        }

        // Tasks.
        let mut tasks = Vec::with_capacity(raw.tasks.len());
        let mut specs = Vec::with_capacity(raw.tasks.len());
        for t in &raw.tasks {
            let tr = t.get_ref();
            let task = Task {
                name: tr.name.get_ref().clone(),
                kind: tr.kind.clone(),
                platform: tr.platform.clone(),
                behaviours: tr.behaviours.clone(),
            };
            let group = self.item_group(&tr.group, tr.platform.as_deref(), &group_names)?;
            let item = self.item(
                &tr.name,
                &tr.weight,
                tr.score.as_ref(),
                &tr.given,
                &tr.subtasks,
                &BTreeMap::new(),
                &mut referenced_files,
            )?;
            let geometry = self.geometry(t)?;
            tasks.push(task);
            specs.push(TaskSpec {
                group,
                item,
                geometry,
            });
        }
        if tasks.is_empty() {
            return Err(self.error_at(
                Some(raw.name.span().start),
                "a scenario needs at least one [[tasks]] entry",
            ));
        }
        for (i, t) in raw.tasks.iter().enumerate() {
            let n = t.get_ref().name.get_ref();
            if raw.tasks[..i]
                .iter()
                .any(|u| u.get_ref().name.get_ref() == n)
            {
                return Err(self.at(&t.get_ref().name, format!("duplicate task name {n:?}")));
            }
        }
        let mut objectives = Vec::with_capacity(raw.objectives.len());
        for o in &raw.objectives {
            let or = o.get_ref();
            let n = or.name.get_ref();
            if raw.tasks.iter().any(|t| t.get_ref().name.get_ref() == n)
                || objectives.iter().any(|x: &ObjectiveSpec| &x.item.name == n)
            {
                return Err(self.at(
                    &or.name,
                    format!("objective name {n:?} is already used by a task or objective"),
                ));
            }
            let group = self.item_group(&or.group, None, &group_names)?;
            let item = self.item(
                &or.name,
                &or.weight,
                or.score.as_ref(),
                &or.given,
                &or.subtasks,
                &BTreeMap::new(),
                &mut referenced_files,
            )?;
            if !item.is_scored() {
                return Err(self.at(
                    &or.name,
                    format!("objective {n:?} needs a score or subtasks"),
                ));
            }
            objectives.push(ObjectiveSpec { group, item });
        }

        // Transitions and their triggers; names checked here so errors point at the entry.
        let task_names: Vec<String> = raw
            .tasks
            .iter()
            .map(|t| t.get_ref().name.get_ref().clone())
            .collect();
        for t in &raw.transitions {
            let tr = t.get_ref();
            let mut known = task_names.clone();
            known.push(START.into());
            known.push(END.into());
            if tr.from != START && !task_names.contains(&tr.from) {
                return Err(self.at(t, unknown("task in transition `from`", &tr.from, &known)));
            }
            if tr.to != END && !task_names.contains(&tr.to) {
                return Err(self.at(t, unknown("task in transition `to`", &tr.to, &known)));
            }
        }
        let mut transitions = Vec::with_capacity(raw.transitions.len());
        let mut triggers = Vec::with_capacity(raw.transitions.len());
        for t in &raw.transitions {
            let tr = t.get_ref();
            let on = match &tr.on {
                Some(on) => {
                    if !RUN_EVENTS.contains(&on.get_ref().as_str()) {
                        return Err(self.at(
                            on,
                            format!(
                                "unknown run event {:?}; expected one of {}",
                                on.get_ref(),
                                RUN_EVENTS.join(", ")
                            ),
                        ));
                    }
                    on.get_ref().clone()
                }
                None if RUN_EVENTS.contains(&tr.event.as_str()) => tr.event.clone(),
                None => "task-complete".to_string(),
            };
            transitions.push(Transition::new(&tr.from, &tr.event, &tr.to));
            triggers.push(Trigger {
                from: tr.from.clone(),
                on,
                event: tr.event.clone(),
            });
        }
        // Two transitions out of one task on the same run event would be ambiguous.
        for (i, a) in triggers.iter().enumerate() {
            if triggers[..i]
                .iter()
                .any(|b| b.from == a.from && b.on == a.on)
            {
                return Err(self.at(
                    &raw.transitions[i],
                    format!(
                        "task {:?} already has a transition on run event {:?}; add `on = ...` to tell them apart",
                        a.from, a.on
                    ),
                ));
            }
        }
        let mission_name = raw.mission.clone().unwrap_or_else(|| name.clone());
        let mission = Mission::new(mission_name, tasks, transitions).map_err(|e| {
            let at = raw
                .transitions
                .first()
                .map(|t| t.span().start)
                .or(raw.tasks.first().map(|t| t.span().start));
            self.error_at(at, e.to_string())
        })?;
        let triggers = if triggers.is_empty() {
            mission
                .transitions()
                .iter()
                .map(|t| Trigger {
                    from: t.from.clone(),
                    on: if t.from == START {
                        "launch".into()
                    } else {
                        "task-complete".into()
                    },
                    event: t.event.clone(),
                })
                .collect()
        } else {
            triggers
        };

        // Weights: among siblings, all or none.
        self.check_sibling_weights(&raw, &groups, &specs, &objectives)?;

        // Simulated scenarios need geometry for the kinds they fly.
        let simulated = map.is_some() && !autonomies.is_empty();
        if simulated {
            for (t, raw_t) in mission.tasks().iter().zip(&raw.tasks) {
                let g = &specs[mission.task(&t.name).map_or(0, |(i, _)| i)].geometry;
                let missing = match t.kind {
                    TaskKind::Transit if g.goal.is_none() && g.waypoints.is_empty() => {
                        Some("a transit needs `goal` or `waypoints`")
                    }
                    TaskKind::Survey if g.survey.is_none() => Some("a survey needs `survey`"),
                    TaskKind::StationKeep if g.station.is_none() => {
                        Some("station keeping needs `station`")
                    }
                    _ => None,
                };
                if let Some(m) = missing {
                    return Err(self.at(&raw_t.get_ref().name, format!("task {:?}: {m}", t.name)));
                }
            }
            if vehicle.start.is_none() && map.as_ref().and_then(|m| m.start()).is_none() {
                let at = raw.vehicle.as_ref().map(|v| v.span().start);
                return Err(self.error_at(
                    at,
                    "the vehicle needs a start: give vehicle.start or a start in the map",
                ));
            }
        }

        let mut hasher = crate::sha256::Sha256::new();
        hasher.update(self.text.as_bytes());
        for f in &referenced_files {
            // Unreadable files were reported when they were loaded; hash what is there.
            if let Ok(bytes) = std::fs::read(f) {
                hasher.update(&bytes);
            }
        }
        Ok(Scenario {
            name,
            description: raw.description.clone(),
            path: self.path.to_path_buf(),
            hash: hasher.hex(),
            seed: raw.seed,
            instances,
            weight_policy: raw.weight_policy,
            map,
            obstacles,
            vehicle,
            current,
            sim,
            fast,
            autonomies,
            mission,
            tasks: specs,
            objectives,
            groups,
            triggers,
            referenced_files,
        })
    }

    fn map(
        &self,
        spanned: &Spanned<toml::Value>,
        referenced: &mut Vec<PathBuf>,
    ) -> Result<Map, PerformError> {
        match spanned.get_ref() {
            toml::Value::String(rel) => {
                let path = self.resolve(rel);
                if !path.exists() {
                    return Err(self.at(spanned, format!("map file {} not found", path.display())));
                }
                referenced.push(path.clone());
                Map::load(&path).map_err(|e| self.at(spanned, format!("cannot load the map: {e}")))
            }
            toml::Value::Table(t) => {
                let text = toml::to_string(t)
                    .map_err(|e| self.at(spanned, format!("the [map] table: {e}")))?;
                Map::from_toml_str(&text, "[map]").map_err(|e| {
                    let detail = match &e {
                        grid::GridError::Toml { message, .. } => message.clone(),
                        grid::GridError::InvalidMapField { field, reason, .. } => {
                            format!("{field}: {reason}")
                        }
                        other => other.to_string(),
                    };
                    self.at(spanned, format!("in [map]: {detail}"))
                })
            }
            other => Err(self.at(
                spanned,
                format!(
                    "map must be a file path or a [map] table, got a {}",
                    other.type_str()
                ),
            )),
        }
    }

    fn vehicle(&self, raw: Option<&Spanned<RawVehicle>>) -> Result<VehicleSpec, PerformError> {
        let Some(v) = raw else {
            return Ok(VehicleSpec {
                model: "tupps".into(),
                config: vehicle_sim::VehicleConfig::tupps(),
                start: None,
                heading: Param::Value(0.0),
                battery: Param::Value(1.0),
                speed: None,
                lookahead: None,
                position_uncertainty: 0.0,
            });
        };
        let vr = v.get_ref();
        let check = |p: &Param, name: &str| p.validate(name).map_err(|e| self.at(v, e.to_string()));
        if let Some(s) = &vr.start {
            check(&s[0], "vehicle.start[0]")?;
            check(&s[1], "vehicle.start[1]")?;
        }
        let heading = vr.heading.unwrap_or(Param::Value(0.0));
        check(&heading, "vehicle.heading")?;
        let battery = match &vr.battery {
            None => Param::Value(1.0),
            Some(b) => {
                let p = *b.get_ref();
                p.validate("vehicle.battery")
                    .map_err(|e| self.at(b, e.to_string()))?;
                let (lo, hi) = match p {
                    Param::Value(x) => (x, x),
                    Param::Range { min, max } => (min, max),
                };
                if lo < 0.0 || hi > 1.0 {
                    return Err(self.at(
                        b,
                        "vehicle.battery is a state of charge: a fraction in [0, 1]",
                    ));
                }
                p
            }
        };
        let speed = match &vr.speed {
            None => None,
            Some(s) if s.get_ref().is_finite() && *s.get_ref() > 0.0 => Some(*s.get_ref()),
            Some(s) => {
                return Err(self.at(
                    s,
                    format!("vehicle.speed must be > 0 m/s, got {}", s.get_ref()),
                ));
            }
        };
        let position_uncertainty = self
            .non_negative(&vr.position_uncertainty, "vehicle.position_uncertainty")?
            .unwrap_or(0.0);
        let lookahead = match &vr.lookahead {
            None => None,
            Some(s) if s.get_ref().is_finite() && *s.get_ref() > 0.0 => Some(*s.get_ref()),
            Some(s) => {
                return Err(self.at(
                    s,
                    format!("vehicle.lookahead must be > 0 m, got {}", s.get_ref()),
                ));
            }
        };
        let model = vr
            .model
            .as_ref()
            .map_or_else(|| "tupps".to_string(), |m| m.get_ref().clone());
        let preset = match model.as_str() {
            "tupps" => vehicle_sim::VehicleConfig::tupps(),
            "tupps-v2" => vehicle_sim::VehicleConfig::tupps_v2(),
            "survey-asv" => vehicle_sim::VehicleConfig::survey_asv(),
            "remus100" => vehicle_sim::VehicleConfig::remus100(),
            other => {
                let at = vr.model.as_ref().map(|m| m.span().start);
                return Err(self.error_at(
                    at,
                    format!(
                        "unknown vehicle model {other:?}; known: {}",
                        VEHICLE_MODELS.join(", ")
                    ),
                ));
            }
        };
        let config = match &vr.config {
            None => preset,
            Some(over) => {
                let mut base = toml::Table::try_from(&preset)
                    .map_err(|e| self.at(over, format!("vehicle.config: {e}")))?;
                merge_tables(&mut base, over.get_ref());
                let c: vehicle_sim::VehicleConfig =
                    toml::Value::Table(base)
                        .try_into()
                        .map_err(|e: toml::de::Error| {
                            self.at(over, format!("vehicle.config: {}", e.message().trim_end()))
                        })?;
                c.validate()
                    .map_err(|e| self.at(over, format!("vehicle.config: {e}")))?;
                c
            }
        };
        Ok(VehicleSpec {
            model,
            config,
            start: vr.start,
            heading,
            battery,
            speed,
            lookahead,
            position_uncertainty,
        })
    }

    fn sim(&self, raw: Option<&Spanned<RawSim>>) -> Result<SimSpec, PerformError> {
        let mut s = SimSpec {
            dt: 0.05,
            log_interval: 0.1,
            time_limit: 3600.0,
        };
        if let Some(r) = raw {
            let rr = r.get_ref();
            for (name, v, slot) in [
                ("sim.dt", rr.dt, &mut s.dt),
                ("sim.log_interval", rr.log_interval, &mut s.log_interval),
                ("sim.time_limit", rr.time_limit, &mut s.time_limit),
            ] {
                if let Some(v) = v {
                    if !(v.is_finite() && v > 0.0) {
                        return Err(self.at(r, format!("{name} must be > 0 s, got {v}")));
                    }
                    *slot = v;
                }
            }
        }
        Ok(s)
    }

    fn fast(&self, raw: Option<&Spanned<RawFast>>) -> Result<FastSpec, PerformError> {
        let Some(r) = raw else {
            return Ok(FastSpec::default());
        };
        let rr = r.get_ref();
        for (name, v) in [
            ("fast.dt", rr.dt),
            ("fast.log_interval", rr.log_interval),
            ("fast.time_limit", rr.time_limit),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                return Err(self.at(r, format!("{name} must be > 0 s, got {v}")));
            }
        }
        Ok(FastSpec {
            dt: rr.dt,
            log_interval: rr.log_interval,
            time_limit: rr.time_limit,
            params: rr.params.clone(),
        })
    }

    fn metric_value(&self, k: &str, v: &Spanned<toml::Value>) -> Result<MetricValue, PerformError> {
        match v.get_ref() {
            toml::Value::Float(f) if f.is_finite() => Ok(MetricValue::Number(*f)),
            toml::Value::Integer(i) => Ok(MetricValue::Number(*i as f64)),
            toml::Value::Boolean(b) => Ok(MetricValue::Bool(*b)),
            toml::Value::String(s) => Ok(MetricValue::Term(s.clone())),
            other => Err(self.at(
                v,
                format!(
                    "given {k:?} must be a finite number, a boolean or a linguistic term, got {other}"
                ),
            )),
        }
    }

    fn autonomies(
        &self,
        raw: &[Spanned<RawAutonomy>],
        task_names: &[String],
    ) -> Result<Vec<AutonomySpec>, PerformError> {
        let mut out: Vec<AutonomySpec> = Vec::with_capacity(raw.len());
        for a in raw {
            let ar = a.get_ref();
            let name = ar.name.get_ref().clone();
            if out.iter().any(|x| x.name == name) {
                return Err(self.at(&ar.name, format!("duplicate autonomy name {name:?}")));
            }
            let guidance = match (&ar.planner, &ar.paths) {
                (Some(p), None) => {
                    let entry = planners::registry::entry(p.get_ref())
                        .map_err(|e| self.at(p, format!("autonomy {name:?}: {e}")))?;
                    entry.build_from_table(&ar.params).map_err(|e| {
                        self.at(a, format!("autonomy {name:?}: {}", error_chain(&e)))
                    })?;
                    Guidance::Planner {
                        planner: p.get_ref().clone(),
                        params: ar.params.clone(),
                    }
                }
                (None, Some(paths)) => {
                    for (task, w) in paths {
                        if task_names.iter().all(|t| t != task) {
                            return Err(self.at(
                                a,
                                format!(
                                    "autonomy {name:?}: paths names task {task:?}; {}",
                                    unknown("task", task, task_names)
                                        .trim_start_matches("unknown task ")
                                ),
                            ));
                        }
                        if w.is_empty() || w.iter().flatten().any(|v| !v.is_finite()) {
                            return Err(self.at(
                                a,
                                format!("autonomy {name:?}: the path of {task:?} must be finite and non-empty"),
                            ));
                        }
                    }
                    if !ar.params.is_empty() {
                        return Err(self.at(
                            a,
                            format!(
                                "autonomy {name:?}: a scripted autonomy takes no planner params"
                            ),
                        ));
                    }
                    Guidance::Scripted {
                        paths: paths.clone(),
                    }
                }
                (Some(_), Some(_)) => {
                    return Err(self.at(
                        a,
                        format!(
                            "autonomy {name:?}: give either `planner` or scripted `paths`, not both"
                        ),
                    ));
                }
                (None, None) => {
                    return Err(self.at(
                        a,
                        format!("autonomy {name:?}: needs a `planner` (with `params`) or scripted `paths`"),
                    ));
                }
            };
            let speed = match &ar.speed {
                None => None,
                Some(v) if v.get_ref().is_finite() && *v.get_ref() > 0.0 => Some(*v.get_ref()),
                Some(v) => {
                    return Err(self.at(
                        v,
                        format!("autonomy speed must be > 0 m/s, got {}", v.get_ref()),
                    ));
                }
            };
            let mut given = BTreeMap::new();
            for (task, values) in &ar.given {
                if task_names.iter().all(|t| t != task) {
                    return Err(self.at(
                        a,
                        format!(
                            "autonomy {name:?}: given names {task:?}, which is not a task or objective; known: {}",
                            task_names.join(", ")
                        ),
                    ));
                }
                let mut m = BTreeMap::new();
                for (k, v) in values {
                    m.insert(k.clone(), self.metric_value(k, v)?);
                }
                given.insert(task.clone(), m);
            }
            out.push(AutonomySpec {
                name,
                guidance,
                speed,
                replan: ar.replan,
                given,
            });
        }
        Ok(out)
    }

    fn weight(&self, w: &Option<Spanned<f64>>) -> Result<Option<f64>, PerformError> {
        match w {
            None => Ok(None),
            Some(s) if s.get_ref().is_finite() && *s.get_ref() >= 0.0 => Ok(Some(*s.get_ref())),
            Some(s) => Err(self.at(
                s,
                format!(
                    "weight must be a finite number >= 0, got {}; weights express relative importance",
                    s.get_ref()
                ),
            )),
        }
    }

    fn item_group(
        &self,
        group: &Option<Spanned<String>>,
        platform: Option<&str>,
        groups: &[String],
    ) -> Result<Option<String>, PerformError> {
        match group {
            Some(g) => {
                if groups.contains(g.get_ref()) {
                    Ok(Some(g.get_ref().clone()))
                } else {
                    Err(self.at(g, unknown("group", g.get_ref(), groups)))
                }
            }
            None => Ok(platform
                .filter(|p| groups.iter().any(|g| g == p))
                .map(String::from)),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn item(
        &self,
        name: &Spanned<String>,
        weight: &Option<Spanned<f64>>,
        score: Option<&Spanned<RawScore>>,
        given: &BTreeMap<String, Spanned<toml::Value>>,
        subtasks: &[Spanned<RawItem>],
        inherited: &BTreeMap<String, MetricValue>,
        referenced: &mut Vec<PathBuf>,
    ) -> Result<ScoredItem, PerformError> {
        let mut given_values = BTreeMap::new();
        for (k, v) in given {
            given_values.insert(k.clone(), self.metric_value(k, v)?);
        }
        let mut visible = inherited.clone();
        visible.extend(given_values.iter().map(|(k, v)| (k.clone(), v.clone())));
        let score = match score {
            None => None,
            Some(s) => Some(self.score(s, &visible, referenced)?),
        };
        if score.is_some() && !subtasks.is_empty() {
            return Err(self.at(
                name,
                format!(
                    "{:?} has both a score and subtasks; its score is the roll-up of its subtasks",
                    name.get_ref()
                ),
            ));
        }
        let mut subs = Vec::with_capacity(subtasks.len());
        for s in subtasks {
            let sr = s.get_ref();
            if let Some(g) = &sr.group {
                return Err(self.at(g, "a subtask belongs to its task; it takes no `group`"));
            }
            if subs
                .iter()
                .any(|x: &ScoredItem| &x.name == sr.name.get_ref())
            {
                return Err(self.at(
                    &sr.name,
                    format!("duplicate subtask name {:?}", sr.name.get_ref()),
                ));
            }
            let sub = self.item(
                &sr.name,
                &sr.weight,
                sr.score.as_ref(),
                &sr.given,
                &sr.subtasks,
                &visible,
                referenced,
            )?;
            if !sub.is_scored() {
                return Err(self.at(
                    &sr.name,
                    format!("subtask {:?} needs a score or subtasks", sr.name.get_ref()),
                ));
            }
            subs.push(sub);
        }
        // Subtask weights: all or none.
        let weighted = subtasks
            .iter()
            .filter(|s| s.get_ref().weight.is_some())
            .count();
        if weighted != 0 && weighted != subtasks.len() {
            let missing = subtasks
                .iter()
                .find(|s| s.get_ref().weight.is_none())
                .expect("cannot fail: some subtask has no weight");
            return Err(self.at(
                &missing.get_ref().name,
                format!(
                    "subtask {:?} has no weight but its siblings do; weight all of them or none (equal weights)",
                    missing.get_ref().name.get_ref()
                ),
            ));
        }
        Ok(ScoredItem {
            name: name.get_ref().clone(),
            weight: self.weight(weight)?,
            score,
            given: given_values,
            subtasks: subs,
        })
    }

    fn score(
        &self,
        s: &Spanned<RawScore>,
        visible: &BTreeMap<String, MetricValue>,
        referenced: &mut Vec<PathBuf>,
    ) -> Result<ScoreSpec, PerformError> {
        let r = s.get_ref();
        let kinds = [r.fis.is_some(), r.binary.is_some(), r.prior.is_some()]
            .iter()
            .filter(|&&b| b)
            .count();
        if kinds != 1 {
            return Err(self.at(
                s,
                "a score is exactly one of `fis` (with `inputs`), `binary` or `prior`",
            ));
        }
        let known_metric =
            |m: &str| METRICS.iter().any(|(k, _)| *k == m) || visible.contains_key(m);
        let metric_list = || {
            let mut names: Vec<String> = METRICS.iter().map(|(k, _)| k.to_string()).collect();
            names.extend(visible.keys().cloned());
            names
        };
        if let Some(fis) = &r.fis {
            let (source, system) = match fis.get_ref() {
                toml::Value::String(rel) => {
                    let path = self.resolve(rel);
                    if !path.exists() {
                        return Err(self.at(
                            fis,
                            format!("fuzzy system file {} not found", path.display()),
                        ));
                    }
                    referenced.push(path.clone());
                    let system = System::from_path(&path)
                        .map_err(|e| self.at(fis, format!("cannot load the fuzzy system: {e}")))?;
                    (FisSource::File(path), system)
                }
                toml::Value::Table(t) => {
                    let system: System = toml::Value::Table(t.clone()).try_into().map_err(
                        |e: toml::de::Error| {
                            self.at(
                                fis,
                                format!("inline fuzzy system: {}", e.message().trim_end()),
                            )
                        },
                    )?;
                    (FisSource::Inline(t.clone()), system)
                }
                other => {
                    return Err(self.at(
                        fis,
                        format!(
                            "fis must be a file path or an inline table, got a {}",
                            other.type_str()
                        ),
                    ));
                }
            };
            let input_names: Vec<String> = system
                .inputs()
                .iter()
                .map(|v| v.name().to_string())
                .collect();
            let Some(inputs) = &r.inputs else {
                return Err(self.at(
                    s,
                    format!(
                        "a fuzzy score needs `inputs = {{ fis_input = \"metric\", ... }}` for the inputs {}",
                        input_names.join(", ")
                    ),
                ));
            };
            let mut bindings: Vec<Option<InputBinding>> = vec![None; input_names.len()];
            for (input, metric) in inputs.get_ref() {
                let Some(index) = system.input_index(input) else {
                    return Err(self.at(
                        metric,
                        format!(
                            "metric {:?} is bound to {input:?}, which is not an input of fuzzy system {:?}; its inputs are {}",
                            metric.get_ref(),
                            system.name(),
                            input_names.join(", ")
                        ),
                    ));
                };
                if !known_metric(metric.get_ref()) {
                    return Err(
                        self.at(metric, unknown("metric", metric.get_ref(), &metric_list()))
                    );
                }
                bindings[index] = Some(InputBinding {
                    input: input.clone(),
                    index,
                    metric: metric.get_ref().clone(),
                    rescale: None,
                });
            }
            for (k, range) in &r.rescale {
                let Some(index) = system.input_index(k) else {
                    return Err(self.at(
                        range,
                        format!(
                            "rescale names {k:?}, which is not an input of fuzzy system {:?}; its inputs are {}",
                            system.name(),
                            input_names.join(", ")
                        ),
                    ));
                };
                let [lo, hi] = *range.get_ref();
                if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                    return Err(self.at(
                        range,
                        format!("rescale [{lo}, {hi}] must be finite with lo < hi"),
                    ));
                }
                if let Some(b) = bindings[index].as_mut() {
                    b.rescale = Some([lo, hi]);
                }
            }
            let mut resolved = Vec::with_capacity(bindings.len());
            for (i, b) in bindings.into_iter().enumerate() {
                match b {
                    Some(b) => resolved.push(b),
                    None => {
                        return Err(self.at(
                            inputs,
                            format!(
                                "fuzzy input {:?} of system {:?} is bound to no metric; add {} = \"<metric>\" to inputs",
                                input_names[i],
                                system.name(),
                                input_names[i]
                            ),
                        ));
                    }
                }
            }
            let output = match &r.output {
                None => 0,
                Some(o) => system.output_index(o.get_ref()).ok_or_else(|| {
                    self.at(
                        o,
                        format!(
                            "fuzzy system {:?} has no output {:?}; its outputs are {}",
                            system.name(),
                            o.get_ref(),
                            system
                                .outputs()
                                .iter()
                                .map(|v| v.name().to_string())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    )
                })?,
            };
            return Ok(ScoreSpec::Fuzzy {
                system: Arc::new(system),
                source,
                inputs: resolved,
                output,
            });
        }
        if r.inputs.is_some() || r.output.is_some() || !r.rescale.is_empty() {
            return Err(self.at(
                s,
                "`inputs`, `output` and `rescale` belong to a `fis` score",
            ));
        }
        if let Some(b) = &r.binary {
            let m = b.get_ref();
            let ok = m == "completed" || matches!(visible.get(m), Some(MetricValue::Bool(_)));
            if !ok {
                return Err(self.at(
                    b,
                    format!(
                        "binary score metric {m:?} must be \"completed\" or a boolean given value (given = {{ {m} = true }})"
                    ),
                ));
            }
            if r.lower.is_some() || r.upper.is_some() {
                return Err(self.at(s, "`lower` and `upper` belong to a `prior` score"));
            }
            return Ok(ScoreSpec::Binary { metric: m.clone() });
        }
        let prior = r
            .prior
            .as_ref()
            .expect("cannot fail: exactly one kind is set");
        let crisp = *prior.get_ref();
        let score = Score::new(r.lower.unwrap_or(crisp), r.upper.unwrap_or(crisp), crisp)
            .map_err(|e| self.at(prior, format!("prior score: {e}")))?;
        Ok(ScoreSpec::Prior(score))
    }

    fn geometry(&self, t: &Spanned<RawTask>) -> Result<TaskGeometry, PerformError> {
        let tr = t.get_ref();
        let tname = tr.name.get_ref();
        let check_point = |p: &Option<[Param; 2]>, what: &str| -> Result<(), PerformError> {
            if let Some(p) = p {
                for (k, c) in p.iter().enumerate() {
                    c.validate(&format!("tasks.{tname}.{what}[{k}]"))
                        .map_err(|e| self.at(t, e.to_string()))?;
                }
            }
            Ok(())
        };
        check_point(&tr.goal, "goal")?;
        check_point(&tr.station, "station")?;
        check_point(&tr.dock, "dock")?;
        check_point(&tr.object, "object")?;
        for w in &tr.waypoints {
            check_point(&Some(*w), "waypoints")?;
        }
        if tr.goal.is_some() && !tr.waypoints.is_empty() {
            return Err(self.at(
                t,
                format!("task {tname:?}: give `goal` or `waypoints`, not both"),
            ));
        }
        if let Some(s) = &tr.survey {
            let sr = s.get_ref();
            if !(sr.spacing.is_finite() && sr.spacing > 0.0) {
                return Err(self.at(
                    s,
                    format!("survey spacing must be > 0 m, got {}", sr.spacing),
                ));
            }
            if !sr.heading.is_finite() {
                return Err(self.at(s, "survey heading must be finite"));
            }
            for (k, p) in sr.center.iter().enumerate() {
                p.validate(&format!("tasks.{tname}.survey.center[{k}]"))
                    .map_err(|e| self.at(s, e.to_string()))?;
            }
            for (what, p) in [("length", &sr.length), ("width", &sr.width)] {
                p.validate(&format!("tasks.{tname}.survey.{what}"))
                    .map_err(|e| self.at(s, e.to_string()))?;
                let lo = match *p {
                    Param::Value(v) => v,
                    Param::Range { min, .. } => min,
                };
                if lo <= 0.0 {
                    return Err(self.at(s, format!("survey {what} must be positive")));
                }
            }
            if let Some(tol) = sr.tolerance
                && !(tol.is_finite() && tol >= 0.0)
            {
                return Err(self.at(s, format!("survey tolerance must be >= 0 m, got {tol}")));
            }
            if let Some(c) = sr.min_coverage
                && !(c > 0.0 && c <= 1.0)
            {
                return Err(self.at(s, format!("survey min_coverage must be in (0, 1], got {c}")));
            }
        }
        for d in &tr.detections {
            if !(d.t.is_finite()
                && d.position.iter().all(|v| v.is_finite())
                && (0.0..=1.0).contains(&d.probability))
            {
                return Err(self.at(
                    t,
                    format!("task {tname:?}: detections need finite t and position and a probability in [0, 1]"),
                ));
            }
        }
        let positive = |v: &Option<Spanned<f64>>,
                        what: &str|
         -> Result<Option<f64>, PerformError> {
            match v {
                None => Ok(None),
                Some(s) if s.get_ref().is_finite() && *s.get_ref() > 0.0 => Ok(Some(*s.get_ref())),
                Some(s) => Err(self.at(s, format!("{what} must be > 0, got {}", s.get_ref()))),
            }
        };
        Ok(TaskGeometry {
            goal: tr.goal,
            waypoints: tr.waypoints.clone(),
            goal_tolerance: positive(&tr.goal_tolerance, "goal_tolerance")?.unwrap_or(0.5),
            survey: tr.survey.as_ref().map(|s| s.get_ref().clone()),
            station: tr.station,
            zone_radius: positive(&tr.zone_radius, "zone_radius")?,
            hold: positive(&tr.hold, "hold")?,
            dock: tr.dock,
            approach_radius: positive(&tr.approach_radius, "approach_radius")?,
            capture_radius: self.non_negative(&tr.capture_radius, "capture_radius")?,
            object: tr.object,
            match_radius: positive(&tr.match_radius, "match_radius")?,
            detections: tr.detections.clone(),
            time_limit: positive(&tr.time_limit, "time_limit")?,
        })
    }

    fn check_sibling_weights(
        &self,
        raw: &RawScenario,
        groups: &[GroupSpec],
        tasks: &[TaskSpec],
        objectives: &[ObjectiveSpec],
    ) -> Result<(), PerformError> {
        // Siblings share a parent group (None = the mission root).
        let mut parents: BTreeSet<Option<String>> = BTreeSet::new();
        parents.insert(None);
        parents.extend(groups.iter().map(|g| Some(g.name.clone())));
        for parent in parents {
            let mut entries: Vec<(bool, usize, String)> = Vec::new();
            for (g, rg) in groups.iter().zip(&raw.groups) {
                if g.parent == parent {
                    entries.push((
                        g.weight.is_some(),
                        rg.get_ref().name.span().start,
                        g.name.clone(),
                    ));
                }
            }
            for (t, rt) in tasks.iter().zip(&raw.tasks) {
                if t.group == parent && t.item.is_scored() {
                    entries.push((
                        t.item.weight.is_some(),
                        rt.get_ref().name.span().start,
                        t.item.name.clone(),
                    ));
                }
            }
            for (o, ro) in objectives.iter().zip(&raw.objectives) {
                if o.group == parent {
                    entries.push((
                        o.item.weight.is_some(),
                        ro.get_ref().name.span().start,
                        o.item.name.clone(),
                    ));
                }
            }
            let weighted = entries.iter().filter(|e| e.0).count();
            if weighted != 0 && weighted != entries.len() {
                let (_, at, n) = entries
                    .iter()
                    .find(|e| !e.0)
                    .expect("cannot fail: some entry has no weight");
                let level = parent
                    .as_deref()
                    .map_or("the mission".to_string(), |p| format!("group {p:?}"));
                return Err(self.error_at(
                    Some(*at),
                    format!(
                        "{n:?} has no weight but its siblings in {level} do; weight all of them or none (equal weights)"
                    ),
                ));
            }
        }
        Ok(())
    }
}

fn unknown(what: &str, name: &str, known: &[String]) -> String {
    format!("unknown {what} {name:?}; known: {}", known.join(", "))
}

/// Overwrites `base` with `over`, recursing into tables present in both.
fn merge_tables(base: &mut toml::Table, over: &toml::Table) {
    for (k, v) in over {
        match (base.get_mut(k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge_tables(b, o),
            _ => {
                base.insert(k.clone(), v.clone());
            }
        }
    }
}

/// An error and its sources, joined with ": ".
pub(crate) fn error_chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cur = e.source();
    while let Some(c) = cur {
        s.push_str(": ");
        s.push_str(&c.to_string());
        cur = c.source();
    }
    s
}
