//! The built scenario: every name resolved, every value checked, every default applied.

use super::scoring::ScoredItem;
use crate::event::RunEvent;
use crate::metrics::{Detection, MetricValue};
use crate::mission::Mission;
use crate::param::Param;
use crate::score::WeightPolicy;
use grid::{Map, Obstacle};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The scenario format version this crate reads.
pub const SCHEMA_VERSION: u32 = 1;

/// vehicle-sim's preset vehicles by scenario name.
pub const VEHICLE_MODELS: [&str; 4] = ["tupps", "tupps-v2", "survey-asv", "remus100"];

/// A lawnmower survey box, in the terms of vehicle-sim's lawnmower generator.
#[derive(Clone, Debug, PartialEq)]
pub struct SurveySpec {
    /// Centre of the box, m (parameters).
    pub center: [Param; 2],
    /// Extent along the lines, m (parameter).
    pub length: Param,
    /// Extent across the lines, m (parameter).
    pub width: Param,
    /// Direction of the first line, rad counter-clockwise from east. Default: 0.
    pub heading: f64,
    /// Line spacing, m.
    pub spacing: f64,
    /// Turn style between lines (vehicle-sim's `TurnStyle`). Default: direct.
    pub turn: vehicle_sim::TurnStyle,
    /// Start on the left-hand side of the box. Default: false.
    pub start_left: bool,
    /// A line is flown when the track stays within this many metres of it. Default: a
    /// quarter of the spacing.
    pub tolerance: f64,
    /// Share of a line's length that must be flown within tolerance. Default: 0.9.
    pub min_coverage: f64,
    /// Plan each leg between survey waypoints with the autonomy's planner; false follows the
    /// lines with vehicle-sim's line-of-sight guidance. Default: true.
    pub planned: bool,
}

/// A task's geometry and limits, by kind.
#[derive(Clone, Debug, PartialEq)]
pub struct TaskGeometry {
    /// Transit goal (parameters).
    pub goal: Option<[Param; 2]>,
    /// Transit waypoints (parameters).
    pub waypoints: Vec<[Param; 2]>,
    /// Arrival tolerance, m. Default: 0.5.
    pub goal_tolerance: f64,
    /// Survey box.
    pub survey: Option<SurveySpec>,
    /// Station to keep (parameters).
    pub station: Option<[Param; 2]>,
    /// Station-keeping zone radius, m: the measurement starts on entering it. Default: five
    /// times `goal_tolerance`.
    pub zone_radius: f64,
    /// Seconds to hold station after entering the zone. Default: 60.
    pub hold: f64,
    /// Dock position (parameters).
    pub dock: Option<[Param; 2]>,
    /// Docking capture radius, m: docked within it. Default: `goal_tolerance`.
    pub capture_radius: f64,
    /// Docking approach radius, m: the docking time starts within it. Default: ten times
    /// `capture_radius`, at least 1 m.
    pub approach_radius: f64,
    /// The true object of a search (parameters).
    pub object: Option<[Param; 2]>,
    /// Detections within this distance of the object match it, m. Default: 5.
    pub match_radius: f64,
    /// The vehicle's detection list, if given.
    pub detections: Vec<Detection>,
    /// Time limit for the task, s; `None`: the run's.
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
    /// Whether it is in the a-priori map (false: detected at run time). Default: true.
    pub known: bool,
    /// Shift, m (parameters). Default: `[0, 0]`.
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
    /// A program run once per instance and scored from the log it leaves
    /// ([`crate::external`]).
    External(Box<crate::external::ExternalSpec>),
}

/// One autonomy under test.
#[derive(Clone, Debug, PartialEq)]
pub struct AutonomySpec {
    /// Name in tables and reports.
    pub name: String,
    /// What it plans with.
    pub guidance: Guidance,
    /// Cruise speed this autonomy commands, m/s. Default: the vehicle's
    /// ([`VehicleSpec::speed`]).
    pub speed: f64,
    /// Whether to replan around detected obstacles. Default: true.
    pub replan: bool,
    /// Metric values the test engineer gives for this autonomy's runs, by task (or
    /// objective) name; they override measured ones (section 8.2: "the average speed input
    /// is arbitrarily given the same values for each algorithm").
    pub given: BTreeMap<String, BTreeMap<String, MetricValue>>,
}

/// The vehicle and its starting state.
#[derive(Clone, Debug, PartialEq)]
pub struct VehicleSpec {
    /// vehicle-sim preset name (one of [`VEHICLE_MODELS`]). Default: `tupps`.
    pub model: String,
    /// The preset with the scenario's `[vehicle.config]` overrides applied.
    pub config: vehicle_sim::VehicleConfig,
    /// Start position (parameters); `None` = the map's start.
    pub start: Option<[Param; 2]>,
    /// Start heading, rad (parameter). Default: 0.
    pub heading: Param,
    /// Starting state of charge (parameter). Default: 1.
    pub battery: Param,
    /// Cruise speed commanded by guidance, m/s; an autonomy's own speed overrides it.
    /// Default: 0.5.
    pub speed: f64,
    /// Line-of-sight lookahead distance of the path follower, m. Slow-turning vehicles need
    /// more. Default: twice the hull length (`config.length`).
    pub lookahead: f64,
    /// Position uncertainty per sample, m (eq 7.2). Default: 0.
    pub position_uncertainty: f64,
}

/// Simulation settings.
#[derive(Clone, Debug, PartialEq)]
pub struct SimSpec {
    /// Integration step, s. Default: 0.05.
    pub dt: f64,
    /// Log period, s. Default: 0.1.
    pub log_interval: f64,
    /// Whole-run time limit, s. Default: 3600.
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
    /// The run event that fires it: the transition's `on` (one of [`RunEvent::TRIGGERS`]).
    /// Default: [`RunEvent::Launch`] out of the start; else the transition's `event` when
    /// that names a run event, else task-complete.
    pub on: RunEvent,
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
    /// Where the world frame sits on the Earth (`[origin]`), for logs in latitude and
    /// longitude; `None` if the scenario gives none.
    pub origin: Option<grid::geo::GeoFrame>,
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
    /// The `[[requirements]]`: minimum scores checked after a run (empty: none).
    pub requirements: Vec<crate::requirements::Requirement>,
    /// Files referenced (FIS and map files), in reference order, for hashing and messages.
    pub referenced_files: Vec<PathBuf>,
    /// The limits the scenario was loaded within; its planners plan within them too.
    pub limits: grid::Limits,
}

impl Scenario {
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
