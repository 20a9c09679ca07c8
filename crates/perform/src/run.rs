//! Running a scenario: for every instance and every autonomy under test, plan, simulate,
//! log, extract metrics and score.
//!
//! # How a run flies the mission
//!
//! The mission starts at the task the start's transition leads to. Each task is flown as its
//! own vehicle-sim segment, starting from the state the previous one ended in (position,
//! heading, surge speed, battery):
//!
//! - a task with `goal` or `waypoints` (or `dock`) follows a route: the autonomy's planner
//!   plans each leg on the a-priori grid and line-of-sight guidance tracks the path;
//! - a `survey` flies vehicle-sim's lawnmower; with `planned = true` (the default) each leg
//!   between survey waypoints is planned by the autonomy, so its path quality shows in the
//!   path percent error (Case Study III), otherwise the lines are tracked directly;
//! - a `station` is reached by a planned route, then held for `hold` seconds;
//! - any other task is not flown (it is scored from given values).
//!
//! Obstacles with `known = false` are in the world but not in the a-priori grid. When the
//! vehicle's lidar or ultrasonic returns mark new cells, they are inflated by the map's
//! inflation radius into the planning grid; if the remaining path now crosses a blocked cell,
//! the autonomy replans from where the vehicle is (unless `replan = false`).
//!
//! # The hybrid PFM/A* planner
//!
//! `planner = "hybrid"` plans with [`planners::hybrid::Hybrid::plan_with_footprint`] rather
//! than the registry's single-grid `Planner::plan`, so that each of its layers sees the
//! world the dissertation describes (section 3.2.1): A* plans on the
//! configuration space (the planning grid, obstacles grown by the safety buffer and the
//! vehicle's footprint radius: "unless obstacles are inflated in the configuration space,
//! A*-generated paths typically tightly follow the obstacle perimeter"), while the repulsion
//! of eq 3.6 acts on `d_o`, "the distance between the robot and the obstacle": the obstacles
//! grown by the footprint radius alone, without the buffer. Repelling from the buffered grid
//! would count the buffer twice: the range of influence `s` would start at the buffer's edge,
//! and in the UNH tank of Case Study I that band (1 m buffer + 0.45 m footprint + 2 m) is
//! wider than the 3.3 m passage between the obstacle and the tank wall, squeezing the descent
//! against the wall (21.4 m, CPA 2.33 m, where Table 7.8 has 19.28 m, CPA 1.50 m). The
//! descent is checked against the same footprint grid, so it may enter the buffer (the
//! repulsion keeps it out where it must) but never the hull's clearance.
//!
//! A segment ends when its guidance finishes (run event `task-complete`), at its time limit
//! (`timeout`), or at the first battery warning, fault or obstacle detection for which the
//! task has a transition (`battery-warning`, `fault`, `obstacle-detected`); the log is cut at
//! that event's time and the mission graph says which task comes next. A task with no
//! transition for what happened ends the mission there: the tasks not reached are reported
//! as not flown.
//!
//! # Reproducibility
//!
//! Instance `i` draws its parameters with seed `derive_seed(seed, i)`; every autonomy flies
//! the same instance with the same sensor noise (segment `k` uses
//! `derive_seed(instance seed, 1000 + k)`), and a planner with a `seed` parameter that the
//! scenario leaves unset gets `derive_seed(instance seed, 10_000 * (autonomy + 1) + leg)`. The
//! same scenario and seed give bit-identical logs, metrics and scores.

use crate::derive_seed;
use crate::evaluate::{Entry, ItemScore, Metrics, roll_up_entries, score_item};
use crate::metrics::{self, ObstacleShapes};
use crate::scenario::{
    AutonomySpec, Guidance as AutonomyGuidance, MetricValue, ObjectiveSpec, Scenario, ScoredItem,
    TaskSpec,
};
use crate::{
    MissionNode, Param, ParamSampler, PerformError, RolledNode, RunEvent, Score, Track, TrackSample,
};
use grid::{CellState, Obstacle, OccupancyGrid, Point, Real, Vector};
use planners::{Planner, Problem};
use std::cell::Cell;
use std::collections::BTreeMap;
use std::rc::Rc;
use vehicle_sim::{
    EventKind, GuidanceInput, GuidanceSequence, LineOfSight, LosParams, ReplanContext, ReplanHook,
    Setpoint, SimConfig, Simulation, StartState, StationKeeping, StationKeepingParams,
    TrajectoryLog, World,
};

/// How to run a scenario.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunOptions {
    /// Replace the scenario's seed. Default: the scenario's.
    pub seed: Option<u64>,
    /// Fast mode: apply the scenario's `[fast]` overrides (coarser steps, smaller planner
    /// budgets) for CI. Default: false.
    pub fast: bool,
}

/// Everything a scenario run produced.
#[derive(Debug)]
pub struct RunSet {
    /// The seed used.
    pub seed: u64,
    /// Whether fast mode was on.
    pub fast: bool,
    /// One run per (instance, autonomy), instance-major.
    pub runs: Vec<RunResult>,
}

impl RunSet {
    /// Whether every run completed its evaluation.
    pub fn all_ok(&self) -> bool {
        self.runs.iter().all(|r| r.error.is_none())
    }
}

/// Why a task's segment ended.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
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
    /// The run event transitions react to, if any.
    pub fn run_event(&self) -> Option<RunEvent> {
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
#[derive(Clone, Debug, serde::Serialize)]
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
    /// The task's score, if scored.
    pub score: Option<ItemScore>,
    /// The first path planned for the task (for figures and path percent error), m.
    pub planned: Vec<[Real; 2]>,
    /// The survey lines of a survey task, m.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub survey_lines: Vec<[[Real; 2]; 2]>,
}

/// One objective's result.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ObjectiveResult {
    /// Name.
    pub name: String,
    /// Metric values over the whole run.
    pub metrics: Metrics,
    /// Names of given metrics.
    pub given: Vec<String>,
    /// The score.
    pub score: Option<ItemScore>,
}

/// One (instance, autonomy) run.
#[derive(Clone, Debug, serde::Serialize)]
pub struct RunResult {
    /// Instance index.
    pub instance: u32,
    /// The instance's seed.
    pub instance_seed: u64,
    /// Scenario parameters drawn from ranges for this instance.
    pub parameters: BTreeMap<String, f64>,
    /// Autonomy name.
    pub autonomy: String,
    /// Registry planner, if any.
    pub planner: Option<String>,
    /// Planner parameters in force (after fast-mode overrides).
    pub planner_params: BTreeMap<String, serde_json::Value>,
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
    /// Why the evaluation failed, if it did.
    pub error: Option<String>,
    /// The whole trajectory.
    #[serde(skip)]
    pub log: Option<TrajectoryLog>,
}

/// Runs every instance and autonomy of `scenario`.
///
/// Failures of one run (no path, a metric that cannot be computed) are recorded in that
/// run's `error` and the others continue.
///
/// # Errors
/// [`PerformError::InvalidValue`] for a scenario the simulation rejects before any run can
/// start (a vehicle configuration, an obstacle offset that makes a shape invalid).
pub fn run(scenario: &Scenario, options: &RunOptions) -> Result<RunSet, PerformError> {
    let seed = options.seed.unwrap_or(scenario.seed);
    let mut runs = Vec::new();
    for instance in 0..scenario.instances {
        let instance_seed = derive_seed(seed, instance as u64);
        let inst = sample_instance(scenario, instance_seed)?;
        if !scenario.is_simulated() {
            runs.push(score_only(scenario, instance, instance_seed, &inst));
            continue;
        }
        for (ai, autonomy) in scenario.autonomies.iter().enumerate() {
            let mut r = fly(scenario, options, &inst, ai, autonomy);
            r.instance = instance;
            r.instance_seed = instance_seed;
            runs.push(r);
        }
    }
    Ok(RunSet {
        seed,
        fast: options.fast,
        runs,
    })
}

// ---------------------------------------------------------------------------------------
// Instances.

/// A scenario instance: every parameter drawn.
#[derive(Clone, Debug)]
struct Instance {
    seed: u64,
    drawn: BTreeMap<String, f64>,
    start: Point,
    heading: Real,
    battery: Real,
    known: Vec<Obstacle>,
    unknown: Vec<Obstacle>,
    current: Option<Vector>,
    flights: Vec<Flight>,
}

#[derive(Clone, Debug)]
enum Flight {
    None,
    Route {
        via: Vec<Point>,
        tolerance: Real,
    },
    Survey {
        survey: vehicle_sim::Survey,
        planned: bool,
        tolerance: Real,
        line_tolerance: Real,
        min_coverage: Real,
    },
    Station {
        station: Point,
        zone_radius: Real,
        hold: Real,
        tolerance: Real,
    },
}

fn point(s: &mut ParamSampler, name: &str, p: &[Param; 2]) -> Point {
    let [x, y] = s.sample_point(name, p);
    Point::new(x, y)
}

fn translate(o: &Obstacle, d: [Real; 2]) -> Obstacle {
    let sh = |p: [Real; 2]| [p[0] + d[0], p[1] + d[1]];
    match o {
        Obstacle::Rectangle { min, max } => Obstacle::Rectangle {
            min: sh(*min),
            max: sh(*max),
        },
        Obstacle::RotatedRectangle {
            center,
            size,
            angle,
        } => Obstacle::RotatedRectangle {
            center: sh(*center),
            size: *size,
            angle: *angle,
        },
        Obstacle::Circle { center, radius } => Obstacle::Circle {
            center: sh(*center),
            radius: *radius,
        },
        Obstacle::ConvexPolygon { points } => Obstacle::ConvexPolygon {
            points: points.iter().map(|p| sh(*p)).collect(),
        },
        Obstacle::Polygon { points } => Obstacle::Polygon {
            points: points.iter().map(|p| sh(*p)).collect(),
        },
    }
}

fn sample_instance(scenario: &Scenario, seed: u64) -> Result<Instance, PerformError> {
    instance_from(scenario, seed, ParamSampler::new(seed))
}

fn instance_from(
    scenario: &Scenario,
    seed: u64,
    mut s: ParamSampler,
) -> Result<Instance, PerformError> {
    let v = &scenario.vehicle;
    let map_start = scenario.map.as_ref().and_then(|m| m.start());
    let start = match &v.start {
        Some(p) => point(&mut s, "vehicle.start", p),
        None => map_start.unwrap_or_else(Point::origin),
    };
    let heading = s.sample("vehicle.heading", &v.heading);
    let battery = s.sample("vehicle.battery", &v.battery);
    let current = scenario
        .current
        .as_ref()
        .map(|c| point(&mut s, "current.velocity", c).coords);
    let mut known = Vec::new();
    let mut unknown = Vec::new();
    for (i, o) in scenario.obstacles.iter().enumerate() {
        let d = s.sample_point(&format!("obstacles[{i}].offset"), &o.offset);
        let moved = translate(&o.shape, d);
        moved.validate().map_err(|e| PerformError::InvalidValue {
            name: format!("obstacles[{i}]"),
            value: format!("offset {d:?}"),
            reason: e.to_string(),
        })?;
        if o.known {
            known.push(moved);
        } else {
            unknown.push(moved);
        }
    }
    let mut flights = Vec::with_capacity(scenario.tasks.len());
    for (task, spec) in scenario.mission.tasks().iter().zip(&scenario.tasks) {
        let g = &spec.geometry;
        let name = &task.name;
        let flight = if let Some(goal) = &g.goal {
            Flight::Route {
                via: vec![point(&mut s, &format!("tasks.{name}.goal"), goal)],
                tolerance: g.goal_tolerance,
            }
        } else if !g.waypoints.is_empty() {
            let via = g
                .waypoints
                .iter()
                .enumerate()
                .map(|(k, w)| point(&mut s, &format!("tasks.{name}.waypoints[{k}]"), w))
                .collect();
            Flight::Route {
                via,
                tolerance: g.goal_tolerance,
            }
        } else if let Some(sv) = &g.survey {
            let c = point(&mut s, &format!("tasks.{name}.survey.center"), &sv.center);
            let length = s.sample(&format!("tasks.{name}.survey.length"), &sv.length);
            let width = s.sample(&format!("tasks.{name}.survey.width"), &sv.width);
            let survey = vehicle_sim::lawnmower(&vehicle_sim::LawnmowerParams {
                center: [c.x, c.y],
                length,
                width,
                heading: sv.heading,
                spacing: sv.spacing,
                turn: sv.turn,
                start_left: sv.start_left,
            })
            .map_err(|e| PerformError::InvalidValue {
                name: format!("tasks.{name}.survey"),
                value: format!("{length} x {width} m"),
                reason: e.to_string(),
            })?;
            Flight::Survey {
                survey,
                planned: sv.planned,
                tolerance: g.goal_tolerance,
                line_tolerance: sv.tolerance,
                min_coverage: sv.min_coverage,
            }
        } else if let Some(st) = &g.station {
            let station = point(&mut s, &format!("tasks.{name}.station"), st);
            Flight::Station {
                station,
                zone_radius: g.zone_radius,
                hold: g.hold,
                tolerance: g.goal_tolerance,
            }
        } else if let Some(dock) = &g.dock {
            Flight::Route {
                via: vec![point(&mut s, &format!("tasks.{name}.dock"), dock)],
                tolerance: g.capture_radius.max(1e-3),
            }
        } else {
            Flight::None
        };
        // The search object and dock points are drawn too, so metrics see the same values.
        flights.push(flight);
    }
    Ok(Instance {
        seed,
        drawn: s.into_drawn(),
        start,
        heading,
        battery,
        known,
        unknown,
        current,
        flights,
    })
}

// ---------------------------------------------------------------------------------------
// Scoring.

fn item_metrics(
    base: &Metrics,
    item: &ScoredItem,
    autonomy_given: Option<&BTreeMap<String, MetricValue>>,
) -> (Metrics, Vec<String>) {
    let mut m = base.clone();
    let mut given: Vec<String> = item.given.keys().cloned().collect();
    m.extend(item.given.iter().map(|(k, v)| (k.clone(), v.clone())));
    if let Some(ag) = autonomy_given {
        m.extend(ag.iter().map(|(k, v)| (k.clone(), v.clone())));
        given.extend(ag.keys().cloned());
    }
    given.sort();
    given.dedup();
    (m, given)
}

/// Scores every task and objective and rolls the mission up; fills `run.mission`.
fn score_run(scenario: &Scenario, run: &mut RunResult, autonomy: Option<&AutonomySpec>) {
    let policy = scenario.weight_policy;
    let mut first_error: Option<String> = None;
    let given_for = |name: &str| autonomy.and_then(|a| a.given.get(name));
    for (t, spec) in run.tasks.iter_mut().zip(&scenario.tasks) {
        let (m, given) = item_metrics(&t.metrics, &spec.item, given_for(&t.name));
        t.metrics = m;
        t.given = given;
        if spec.item.is_scored() {
            match score_item(&spec.item, &t.metrics, policy) {
                Ok(s) => t.score = Some(s),
                Err(e) => {
                    first_error.get_or_insert(format!("task {:?}: {e}", t.name));
                }
            }
        }
    }
    for (o, spec) in run.objectives.iter_mut().zip(&scenario.objectives) {
        let (m, given) = item_metrics(&o.metrics, &spec.item, given_for(&o.name));
        o.metrics = m;
        o.given = given;
        match score_item(&spec.item, &o.metrics, policy) {
            Ok(s) => o.score = Some(s),
            Err(e) => {
                first_error.get_or_insert(format!("objective {:?}: {e}", o.name));
            }
        }
    }
    if let Some(e) = first_error {
        run.error.get_or_insert(e);
        return;
    }
    let entries = layout(scenario, &run.tasks, &run.objectives, None);
    match roll_up_entries(scenario.mission.name(), &entries, policy) {
        Ok(r) => {
            run.mission = Some(r.root.score);
            run.warnings
                .extend(r.warnings.iter().map(|w| w.to_string()));
            run.score_tree = Some(r.root);
        }
        Err(e) => {
            run.error.get_or_insert(format!("roll-up: {e}"));
        }
    }
}

/// The scoring layout under group `parent` (`None` = the mission).
fn layout(
    scenario: &Scenario,
    tasks: &[TaskResult],
    objectives: &[ObjectiveResult],
    parent: Option<&str>,
) -> Vec<Entry> {
    let mut out = Vec::new();
    for g in scenario
        .groups
        .iter()
        .filter(|g| g.parent.as_deref() == parent)
    {
        let children = layout(scenario, tasks, objectives, Some(&g.name));
        if !children.is_empty() {
            out.push(Entry::Group {
                name: g.name.clone(),
                weight: g.weight,
                children,
            });
        }
    }
    let items = tasks
        .iter()
        .zip(&scenario.tasks)
        .map(|(t, s): (&TaskResult, &TaskSpec)| (s.group.as_deref(), s.item.weight, &t.score))
        .chain(objectives.iter().zip(&scenario.objectives).map(
            |(o, s): (&ObjectiveResult, &ObjectiveSpec)| {
                (s.group.as_deref(), s.item.weight, &o.score)
            },
        ));
    for (group, weight, score) in items {
        if group == parent
            && let Some(result) = score
        {
            out.push(Entry::Item {
                weight,
                result: result.clone(),
            });
        }
    }
    out
}

fn empty_run(scenario: &Scenario, inst: &Instance, autonomy: Option<&AutonomySpec>) -> RunResult {
    let (planner, planner_params) = match autonomy.map(|a| &a.guidance) {
        Some(AutonomyGuidance::Planner { planner, params }) => (
            Some(planner.clone()),
            params
                .iter()
                .map(|(k, v)| (k.clone(), toml_to_json(v)))
                .collect(),
        ),
        _ => (None, BTreeMap::new()),
    };
    RunResult {
        instance: 0,
        instance_seed: inst.seed,
        parameters: inst.drawn.clone(),
        autonomy: autonomy.map_or_else(|| "given".to_string(), |a| a.name.clone()),
        planner,
        planner_params,
        tasks: scenario
            .mission
            .tasks()
            .iter()
            .map(|t| TaskResult {
                name: t.name.clone(),
                kind: t.kind.to_string(),
                reached: false,
                flown: false,
                start_time: None,
                end_time: None,
                end: None,
                next_event: None,
                replans: 0,
                metrics: Metrics::new(),
                given: Vec::new(),
                score: None,
                planned: Vec::new(),
                survey_lines: Vec::new(),
            })
            .collect(),
        objectives: scenario
            .objectives
            .iter()
            .map(|o| ObjectiveResult {
                name: o.item.name.clone(),
                metrics: Metrics::new(),
                given: Vec::new(),
                score: None,
            })
            .collect(),
        mission: None,
        score_tree: None,
        warnings: Vec::new(),
        error: None,
        log: None,
    }
}

fn toml_to_json(v: &toml::Value) -> serde_json::Value {
    serde_json::to_value(v).unwrap_or(serde_json::Value::Null)
}

/// A scenario without a map or autonomies: every task scored from given values and priors.
fn score_only(scenario: &Scenario, instance: u32, seed: u64, inst: &Instance) -> RunResult {
    let mut r = empty_run(scenario, inst, None);
    r.instance = instance;
    r.instance_seed = seed;
    // Walk the graph's task-complete path so "reached" reflects the mission flow.
    let mut node = scenario
        .mission
        .first_task()
        .map_or(MissionNode::End, MissionNode::Task);
    let mut guard = 0;
    while let MissionNode::Task(i) = node {
        if r.tasks[i].reached || guard > scenario.tasks.len() {
            break;
        }
        r.tasks[i].reached = true;
        r.tasks[i].end = Some(SegmentEnd::NotFlown);
        let next = next_for(scenario, i, RunEvent::TaskComplete);
        r.tasks[i].next_event = next.as_ref().map(|(e, _)| e.clone());
        node = next.map_or(MissionNode::End, |(_, n)| n);
        guard += 1;
    }
    unflown_metrics(scenario, &mut r);
    score_run(scenario, &mut r, None);
    r
}

/// The mission event and next node for run event `on` leaving task `i`.
fn next_for(scenario: &Scenario, i: usize, on: RunEvent) -> Option<(String, MissionNode)> {
    let from = &scenario.mission.tasks()[i].name;
    let trig = scenario
        .triggers
        .iter()
        .find(|t| &t.from == from && t.on == on)?;
    scenario
        .mission
        .next(MissionNode::Task(i), &trig.event)
        .map(|n| (trig.event.clone(), n))
}

fn has_trigger(scenario: &Scenario, i: usize, on: RunEvent) -> bool {
    let from = &scenario.mission.tasks()[i].name;
    scenario
        .triggers
        .iter()
        .any(|t| &t.from == from && t.on == on)
}

// ---------------------------------------------------------------------------------------
// Flying.

/// Mutable state carried from segment to segment.
struct Carry {
    t: Real,
    start: StartState,
    battery: Real,
    log: TrajectoryLog,
}

struct FlyCtx<'a> {
    autonomy: &'a AutonomySpec,
    autonomy_index: usize,
    planner_has_seed: bool,
    planner_params: toml::Table,
    inflation: Real,
    plan_grid: OccupancyGrid,
    /// The obstacles grown by the vehicle's footprint radius only: what the hybrid
    /// planner's repulsion measures `d_o` from (see the module docs).
    footprint_grid: OccupancyGrid,
    footprint: Real,
    layer: OccupancyGrid,
    world: World,
    sim: SimConfig,
    time_limit: Real,
    speed: Real,
    los: LosParams,
    legs_planned: u64,
    inst_seed: u64,
}

fn fly(
    scenario: &Scenario,
    options: &RunOptions,
    inst: &Instance,
    ai: usize,
    autonomy: &AutonomySpec,
) -> RunResult {
    let mut result = empty_run(scenario, inst, Some(autonomy));
    let mut ctx = match setup(scenario, options, inst, ai, autonomy) {
        Ok(c) => c,
        Err(e) => {
            result.error = Some(e.to_string());
            return result;
        }
    };
    if let AutonomyGuidance::Planner { .. } = &autonomy.guidance {
        result.planner_params = ctx
            .planner_params
            .iter()
            .map(|(k, v)| (k.clone(), toml_to_json(v)))
            .collect();
    }
    let mut carry = Carry {
        t: 0.0,
        start: StartState {
            x: inst.start.x,
            y: inst.start.y,
            heading: inst.heading,
            speed: 0.0,
        },
        battery: inst.battery,
        log: TrajectoryLog::new(),
    };
    let mut node = scenario
        .mission
        .first_task()
        .map_or(MissionNode::End, MissionNode::Task);
    let mut visits = 0usize;
    let max_visits = 4 * scenario.tasks.len().max(1);
    let mut stop_reason: Option<String> = None;
    while let MissionNode::Task(i) = node {
        visits += 1;
        if visits > max_visits {
            result.warnings.push(
                "the mission graph looped; stopped after visiting every task four times".into(),
            );
            break;
        }
        let task_start = carry.t;
        let flight = inst.flights[i].clone();
        let outcome = fly_task(&mut ctx, scenario, i, &flight, &mut carry);
        let tr = &mut result.tasks[i];
        tr.reached = true;
        tr.start_time = Some(task_start);
        match outcome {
            Ok(seg) => {
                tr.flown = seg.flown;
                tr.end_time = Some(carry.t);
                tr.replans += seg.replans;
                if tr.planned.is_empty() {
                    tr.planned = seg.planned.iter().map(|p| [p.x, p.y]).collect();
                }
                if let Flight::Survey { survey, .. } = &flight {
                    tr.survey_lines = survey
                        .lines
                        .iter()
                        .map(|[a, b]| [[a.x, a.y], [b.x, b.y]])
                        .collect();
                }
                if seg.flown {
                    // Not flown: completion is the test engineer's to give.
                    tr.metrics.insert(
                        "completed".into(),
                        MetricValue::Bool(seg.end == SegmentEnd::TaskComplete),
                    );
                }
                let end = seg.end.clone();
                tr.end = Some(end.clone());
                for w in seg.warnings {
                    result
                        .warnings
                        .push(format!("task {:?}: {w}", scenario.mission.tasks()[i].name));
                }
                let next = end.run_event().and_then(|ev| next_for(scenario, i, ev));
                match next {
                    Some((event, n)) => {
                        tr.next_event = Some(event);
                        node = n;
                    }
                    None => {
                        if end != SegmentEnd::TaskComplete {
                            stop_reason = Some(format!(
                                "task {:?} ended by {:?} with no transition for it; the mission stopped",
                                scenario.mission.tasks()[i].name,
                                end
                            ));
                        }
                        node = MissionNode::End;
                    }
                }
            }
            Err(e) => {
                tr.end_time = Some(carry.t);
                result.error = Some(format!("task {:?}: {e}", scenario.mission.tasks()[i].name));
                break;
            }
        }
    }
    let mission_completed = result.error.is_none()
        && stop_reason.is_none()
        && node == MissionNode::End
        && visits <= max_visits;
    if let Some(s) = stop_reason {
        result.warnings.push(s);
    }
    // Metrics from the combined log.
    let track = track_of(&carry.log);
    match track {
        Some(track) => {
            if let Err(e) = task_metrics(scenario, inst, &track, mission_completed, &mut result) {
                result.error.get_or_insert(e.to_string());
            }
        }
        None => {
            result
                .error
                .get_or_insert("the run produced no trajectory".to_string());
        }
    }
    result.log = Some(carry.log);
    if result.error.is_none() {
        score_run(scenario, &mut result, Some(autonomy));
    }
    result
}

fn setup<'a>(
    scenario: &'a Scenario,
    options: &RunOptions,
    inst: &Instance,
    ai: usize,
    autonomy: &'a AutonomySpec,
) -> Result<FlyCtx<'a>, PerformError> {
    let map = scenario
        .map
        .as_ref()
        .expect("cannot fail: only simulated scenarios are flown");
    let inflation = map.inflation_radius();
    // The a-priori grid: the map's plus the scenario's known obstacles.
    let mut plan_grid = map.grid().clone();
    if !inst.known.is_empty() {
        plan_grid
            .rasterise(&inst.known, inflation)
            .map_err(|e| PerformError::InvalidValue {
                name: "known obstacles".into(),
                value: format!("{} shapes", inst.known.len()),
                reason: e.to_string(),
            })?;
    }
    let mut known: Vec<Obstacle> = map.obstacles().to_vec();
    known.extend(inst.known.iter().cloned());
    // A raster map has no shapes: its raster cells stand for the obstacles themselves.
    let footprint = map.vehicle_radius();
    let mut footprint_grid = if map.is_raster() {
        map.base_grid().clone()
    } else {
        OccupancyGrid::new(*map.grid().geometry(), CellState::Free).map_err(|e| {
            PerformError::InvalidValue {
                name: "footprint grid".into(),
                value: String::new(),
                reason: e.to_string(),
            }
        })?
    };
    footprint_grid
        .rasterise(&known, footprint)
        .map_err(|e| PerformError::InvalidValue {
            name: "known obstacles".into(),
            value: format!("{} shapes", known.len()),
            reason: e.to_string(),
        })?;
    let mut world =
        World::from_obstacles(&known, &inst.unknown).map_err(|e| PerformError::InvalidValue {
            name: "world".into(),
            value: format!("{} obstacles", known.len() + inst.unknown.len()),
            reason: e.to_string(),
        })?;
    if let Some(c) = inst.current {
        world = world
            .with_current(vehicle_sim::Current::Uniform {
                velocity: [c.x, c.y],
            })
            .map_err(|e| PerformError::InvalidValue {
                name: "current".into(),
                value: format!("[{}, {}]", c.x, c.y),
                reason: e.to_string(),
            })?;
    }
    let (dt, log_interval, time_limit) = if options.fast {
        let f = &scenario.fast;
        (
            f.dt.unwrap_or(scenario.sim.dt),
            f.log_interval.unwrap_or(scenario.sim.log_interval),
            f.time_limit.unwrap_or(scenario.sim.time_limit),
        )
    } else {
        (
            scenario.sim.dt,
            scenario.sim.log_interval,
            scenario.sim.time_limit,
        )
    };
    let control = dt * (0.1 / dt).ceil().max(1.0);
    let log_period = dt * (log_interval / dt).round().max(1.0);
    let sim = SimConfig {
        dt,
        control_period: control,
        log_period,
        max_time: time_limit,
        seed: 0,
        start: StartState::default(),
        end_on_collision: false,
        stop_when_finished: true,
    };
    let (planner_has_seed, planner_params) = match &autonomy.guidance {
        AutonomyGuidance::Planner { planner, params } => {
            let mut p = params.clone();
            if options.fast
                && let Some(over) = scenario.fast.params.get(&autonomy.name)
            {
                p.extend(over.iter().map(|(k, v)| (k.clone(), v.clone())));
            }
            let entry =
                planners::registry::entry(planner).map_err(|e| PerformError::InvalidValue {
                    name: format!("autonomy {:?}", autonomy.name),
                    value: planner.clone(),
                    reason: e.to_string(),
                })?;
            let has_seed = entry.defaults().contains_key("seed") && !p.contains_key("seed");
            (has_seed, p)
        }
        AutonomyGuidance::Scripted { .. } => (false, toml::Table::new()),
    };
    let speed = autonomy.speed;
    let los = LosParams {
        lookahead: scenario.vehicle.lookahead,
        acceptance_radius: 0.5,
        speed,
        integral_gain: 0.0,
        lead_to_start: true,
    };
    let layer = plan_grid.clone();
    Ok(FlyCtx {
        autonomy,
        autonomy_index: ai,
        planner_has_seed,
        planner_params,
        inflation,
        plan_grid,
        footprint_grid,
        footprint,
        layer,
        world,
        sim,
        time_limit,
        speed,
        los,
        legs_planned: 0,
        inst_seed: inst.seed,
    })
}

struct Segment {
    flown: bool,
    end: SegmentEnd,
    replans: usize,
    planned: Vec<Point>,
    warnings: Vec<String>,
}

impl FlyCtx<'_> {
    /// A planner for the next leg (a fresh seed per leg for random planners).
    fn leg_planner(&mut self) -> Result<Option<planners::registry::BoxedPlanner>, PerformError> {
        let AutonomyGuidance::Planner { planner, .. } = &self.autonomy.guidance else {
            return Ok(None);
        };
        let mut params = self.planner_params.clone();
        if self.planner_has_seed {
            let seed = derive_seed(
                self.inst_seed,
                10_000 * (self.autonomy_index as u64 + 1) + self.legs_planned,
            );
            // Seeds are TOML integers (i64); keep the value in range.
            params.insert("seed".into(), toml::Value::Integer((seed >> 1) as i64));
        }
        self.legs_planned += 1;
        planners::registry::build_from_table(planner, &params)
            .map(Some)
            .map_err(|e| PerformError::InvalidValue {
                name: format!("autonomy {:?}", self.autonomy.name),
                value: planner.clone(),
                reason: crate::scenario::error_chain(&e),
            })
    }

    /// Plans from `from` through `via` on the current planning grid.
    fn plan_route(
        &mut self,
        from: Point,
        via: &[Point],
        tolerance: Real,
    ) -> Result<Vec<Point>, PerformError> {
        let mut path = vec![from];
        let mut at = from;
        for &goal in via {
            let leg = match self.leg_planner()? {
                None => vec![at, goal],
                Some(p) if p.name() == "hybrid" => plan_hybrid_leg(
                    &self.planner_params,
                    &self.plan_grid,
                    &self.footprint_grid,
                    at,
                    goal,
                    tolerance,
                )?,
                Some(p) => plan_leg(p.as_ref(), &self.plan_grid, at, goal, tolerance)?,
            };
            path.extend(leg.into_iter().skip(1));
            at = *path.last().expect("cannot fail: the path has its start");
        }
        dedup(&mut path);
        Ok(path)
    }
}

fn dedup(path: &mut Vec<Point>) {
    path.dedup_by(|a, b| (*a - *b).norm() < 1e-9);
}

/// How far (in cells) a vehicle inside an obstacle's buffer looks for a free cell to plan from.
const NEAREST_FREE_RINGS: u32 = 50;

/// One leg, starting from the nearest free cell if the vehicle stands in a blocked one
/// (detected late, or drifted into a buffer zone).
fn plan_leg(
    planner: &dyn Planner,
    grid: &OccupancyGrid,
    from: Point,
    goal: Point,
    tolerance: Real,
) -> Result<Vec<Point>, PerformError> {
    let start = if grid.point_free(from) {
        from
    } else {
        grid.nearest_free(from, NEAREST_FREE_RINGS)
            .ok_or_else(|| PerformError::InvalidValue {
                name: "plan start".into(),
                value: format!("({:.2}, {:.2})", from.x, from.y),
                reason: "no free cell near the vehicle".into(),
            })?
    };
    let mut problem = Problem::new(grid, start, goal);
    problem.goal_tolerance = tolerance.min(0.5 * grid.geometry().resolution());
    let plan = planner
        .plan(&problem)
        .map_err(|e| PerformError::InvalidValue {
            name: format!("planner {}", planner.name()),
            value: format!(
                "({:.2}, {:.2}) -> ({:.2}, {:.2})",
                start.x, start.y, goal.x, goal.y
            ),
            reason: e.to_string(),
        })?;
    let mut path = Vec::with_capacity(plan.waypoints.len() + 2);
    path.push(from);
    path.extend(plan.waypoints);
    if (path[path.len() - 1] - goal).norm() > 1e-9 {
        path.push(goal);
    }
    dedup(&mut path);
    Ok(path)
}

/// One leg of the hybrid PFM/A* planner ([`planners::hybrid::Hybrid`], section 3.2.1):
/// A* on the configuration-space `grid`, the repulsion (eq 3.6) from `footprint` (the
/// obstacles grown by the footprint radius only), the descent followed from `from` and
/// checked against `footprint` ([`planners::hybrid::Hybrid::plan_with_footprint`]). See
/// the module docs for why the repulsion does not use `grid`.
fn plan_hybrid_leg(
    params: &toml::Table,
    grid: &OccupancyGrid,
    footprint: &OccupancyGrid,
    from: Point,
    goal: Point,
    tolerance: Real,
) -> Result<Vec<Point>, PerformError> {
    use planners::hybrid::{Hybrid, HybridParams};
    let bad = |e: &dyn std::fmt::Display| PerformError::InvalidValue {
        name: "planner hybrid".into(),
        value: format!(
            "({:.2}, {:.2}) -> ({:.2}, {:.2})",
            from.x, from.y, goal.x, goal.y
        ),
        reason: e.to_string(),
    };
    let p: HybridParams = toml::Value::Table(params.clone())
        .try_into()
        .map_err(|e: toml::de::Error| bad(&e))?;
    let mut problem = Problem::new(grid, from, goal);
    problem.goal_tolerance = tolerance.min(0.5 * grid.geometry().resolution());
    let plan = Hybrid::new(p)
        .and_then(|h| h.plan_with_footprint(&problem, footprint))
        .map_err(|e| bad(&e))?;
    let mut path = Vec::with_capacity(plan.waypoints.len() + 1);
    path.push(from);
    path.extend(plan.waypoints);
    dedup(&mut path);
    Ok(path)
}

/// Line-of-sight tracking of a path that reports how far along it the vehicle is.
struct RouteGuidance {
    los: LineOfSight,
    progress: Rc<Cell<usize>>,
}

impl vehicle_sim::Guidance for RouteGuidance {
    fn name(&self) -> &str {
        "route"
    }
    fn update(&mut self, input: &GuidanceInput, events: &mut Vec<EventKind>) -> Setpoint {
        let s = self.los.update(input, events);
        self.progress.set(self.los.target_index());
        s
    }
}

/// Replans the remaining route when detections block it.
struct Replanner<'c, 'a> {
    ctx: &'c mut FlyCtx<'a>,
    enabled: bool,
    /// Via points of the route and their index in `path`.
    via: Vec<Point>,
    via_index: Vec<usize>,
    path: Vec<Point>,
    tolerance: Real,
    progress: Rc<Cell<usize>>,
    station: Option<(Point, StationKeepingParams)>,
    replans: usize,
    warnings: Vec<String>,
    /// Failed replans, and the time before which no new attempt is made.
    failures: usize,
    retry_after: Real,
}

/// Seconds to wait after a failed replan before trying again: detections keep arriving at
/// the sensor rate, and replanning on each would only fail the same way.
const REPLAN_RETRY: Real = 2.0;

/// The index in `path` of each via point (the first vertex at or after the previous one
/// within a micrometre of it).
fn via_indices(path: &[Point], via: &[Point]) -> Vec<usize> {
    let mut out = Vec::with_capacity(via.len());
    let mut from = 0;
    for v in via {
        let i = (from..path.len())
            .find(|&i| (path[i] - v).norm() < 1e-6)
            .unwrap_or(path.len() - 1);
        out.push(i);
        from = i;
    }
    out
}

impl Replanner<'_, '_> {
    fn guidance(&self) -> Result<Box<dyn vehicle_sim::Guidance>, PerformError> {
        let los = if self.path.len() >= 2 {
            Some(
                LineOfSight::new(
                    self.path.clone(),
                    LosParams {
                        acceptance_radius: self.tolerance,
                        ..self.ctx.los
                    },
                )
                .map_err(|e| PerformError::InvalidValue {
                    name: "route".into(),
                    value: format!("{} points", self.path.len()),
                    reason: e.to_string(),
                })?,
            )
        } else {
            None
        };
        self.progress.set(0);
        let route: Option<Box<dyn vehicle_sim::Guidance>> = los.map(|los| {
            Box::new(RouteGuidance {
                los,
                progress: Rc::clone(&self.progress),
            }) as Box<dyn vehicle_sim::Guidance>
        });
        match (&self.station, route) {
            (None, Some(r)) => Ok(r),
            (None, None) => Ok(Box::new(Done)),
            (Some((st, params)), r) => {
                let hold =
                    StationKeeping::new(*st, *params).map_err(|e| PerformError::InvalidValue {
                        name: "station".into(),
                        value: format!("({}, {})", st.x, st.y),
                        reason: e.to_string(),
                    })?;
                let mut parts: Vec<Box<dyn vehicle_sim::Guidance>> = Vec::new();
                parts.extend(r);
                parts.push(Box::new(hold));
                Ok(Box::new(GuidanceSequence::new(parts)))
            }
        }
    }
}

/// Guidance that is finished at once (an empty route).
struct Done;

impl vehicle_sim::Guidance for Done {
    fn name(&self) -> &str {
        "done"
    }
    fn update(&mut self, _: &GuidanceInput, _: &mut Vec<EventKind>) -> Setpoint {
        Setpoint::Finished
    }
}

impl ReplanHook<OccupancyGrid> for Replanner<'_, '_> {
    fn replan(
        &mut self,
        rc: &ReplanContext<'_, OccupancyGrid>,
    ) -> Option<Box<dyn vehicle_sim::Guidance>> {
        let marks: Vec<Obstacle> = rc
            .new_marks
            .iter()
            .map(|p| Obstacle::Circle {
                center: [p.x, p.y],
                radius: 1e-3,
            })
            .collect();
        let inflation = self.ctx.inflation;
        let changed = self.ctx.plan_grid.rasterise(&marks, inflation).unwrap_or(0);
        let footprint = self.ctx.footprint;
        // Ignoring the count: the footprint grid only matters once the planning grid changed.
        let _ = self.ctx.footprint_grid.rasterise(&marks, footprint);
        if !self.enabled || changed == 0 || !self.has_planner() {
            return None;
        }
        let target = self.progress.get().min(self.path.len().saturating_sub(1));
        let here = rc.nav.position;
        // Is the rest of the path still free?
        let mut blocked = !self.ctx.plan_grid.segment_free(here, self.path[target]);
        for w in self.path[target..].windows(2) {
            if blocked {
                break;
            }
            blocked = !self.ctx.plan_grid.segment_free(w[0], w[1]);
        }
        if !blocked || rc.t < self.retry_after {
            return None;
        }
        let remaining: Vec<Point> = self
            .via
            .iter()
            .zip(&self.via_index)
            .filter(|(_, i)| **i >= target)
            .map(|(p, _)| *p)
            .collect();
        if remaining.is_empty() {
            return None;
        }
        match self.ctx.plan_route(here, &remaining, self.tolerance) {
            Ok(path) => {
                self.via_index = via_indices(&path, &remaining);
                self.via = remaining;
                self.path = path;
                self.replans += 1;
                match self.guidance() {
                    Ok(g) => Some(g),
                    Err(e) => {
                        self.warnings.push(format!("t = {:.1} s: {e}", rc.t));
                        None
                    }
                }
            }
            Err(e) => {
                self.failures += 1;
                self.retry_after = rc.t + REPLAN_RETRY;
                if self.failures == 1 {
                    self.warnings
                        .push(format!("t = {:.1} s: replanning failed: {e}", rc.t));
                }
                None
            }
        }
    }
}

impl Replanner<'_, '_> {
    fn has_planner(&self) -> bool {
        matches!(self.ctx.autonomy.guidance, AutonomyGuidance::Planner { .. })
    }
}

fn fly_task(
    ctx: &mut FlyCtx<'_>,
    scenario: &Scenario,
    i: usize,
    flight: &Flight,
    carry: &mut Carry,
) -> Result<Segment, PerformError> {
    let task = &scenario.mission.tasks()[i];
    let here = Point::new(carry.start.x, carry.start.y);
    let scripted = match &ctx.autonomy.guidance {
        AutonomyGuidance::Scripted { paths } => Some(paths.get(&task.name).cloned()),
        _ => None,
    };
    // The route to fly: via points, the path through them, the final tolerance, a station.
    let (via, path, tolerance, station) = match flight {
        Flight::None => {
            return Ok(Segment {
                flown: false,
                end: SegmentEnd::NotFlown,
                replans: 0,
                planned: Vec::new(),
                warnings: Vec::new(),
            });
        }
        Flight::Route { via, tolerance } => {
            let path = match &scripted {
                Some(Some(p)) => scripted_path(here, p),
                Some(None) => {
                    let mut p = vec![here];
                    p.extend(via.iter().copied());
                    p
                }
                None => ctx.plan_route(here, via, *tolerance)?,
            };
            (via.clone(), path, *tolerance, None)
        }
        Flight::Survey {
            survey,
            planned,
            tolerance,
            ..
        } => {
            let via = survey.waypoints.clone();
            let path = match &scripted {
                Some(Some(p)) => scripted_path(here, p),
                Some(None) => {
                    let mut p = vec![here];
                    p.extend(via.iter().copied());
                    p
                }
                None if *planned => ctx.plan_route(here, &via, *tolerance)?,
                None => {
                    let mut p = vec![here];
                    p.extend(via.iter().copied());
                    p
                }
            };
            (via, path, *tolerance, None)
        }
        Flight::Station {
            station,
            zone_radius,
            hold,
            tolerance,
        } => {
            let via = vec![*station];
            let path = match &scripted {
                Some(Some(p)) => scripted_path(here, p),
                Some(None) => vec![here, *station],
                None => ctx.plan_route(here, &via, *tolerance)?,
            };
            let params = StationKeepingParams {
                radius: (*zone_radius).min(2.0 * tolerance.max(0.1)),
                max_speed: ctx.speed,
                gain: 0.5,
                hold_time: Some(*hold),
            };
            (via, path, *tolerance, Some((*station, params)))
        }
    };
    let mut path = path;
    dedup(&mut path);
    let planned = path.clone();
    let spec = &scenario.tasks[i];
    let remaining = (ctx.time_limit - carry.t).max(0.0);
    let max_time = spec
        .geometry
        .time_limit
        .map_or(remaining, |l| l.min(remaining));
    let mut vehicle = scenario.vehicle.config.clone();
    vehicle.battery.initial_charge = carry.battery.clamp(0.0, 1.0);
    let seg_index = carry.log.records.len() as u64;
    let sim_config = SimConfig {
        max_time,
        seed: derive_seed(ctx.inst_seed, 1000 + i as u64 * 7919 + seg_index),
        start: carry.start,
        ..ctx.sim
    };
    let sim = Simulation::new(sim_config, vehicle, ctx.world.clone()).map_err(|e| {
        PerformError::InvalidValue {
            name: "simulation".into(),
            value: task.name.clone(),
            reason: e.to_string(),
        }
    })?;
    let progress = Rc::new(Cell::new(0));
    let enabled = ctx.autonomy.replan;
    let via_index = via_indices(&path, &via);
    let mut layer = std::mem::replace(
        &mut ctx.layer,
        OccupancyGrid::new(*ctx.plan_grid.geometry(), CellState::Free).map_err(|e| {
            PerformError::InvalidValue {
                name: "layer".into(),
                value: String::new(),
                reason: e.to_string(),
            }
        })?,
    );
    let mut hook = Replanner {
        ctx,
        enabled,
        via,
        via_index,
        path,
        tolerance,
        progress,
        station,
        replans: 0,
        warnings: Vec::new(),
        failures: 0,
        retry_after: Real::NEG_INFINITY,
    };
    let guidance = hook.guidance()?;
    let out = sim.run_with(guidance, &mut layer, &mut hook);
    let replans = hook.replans;
    let mut warnings = std::mem::take(&mut hook.warnings);
    if hook.failures > 1 {
        warnings.push(format!(
            "replanning failed {} times in all; the vehicle kept its last path",
            hook.failures
        ));
    }
    drop(hook);
    ctx.layer = layer;
    let out = out.map_err(|e| PerformError::InvalidValue {
        name: "simulation".into(),
        value: task.name.clone(),
        reason: e.to_string(),
    })?;
    // Where the segment ends: the first event with a transition, else the sim's end.
    let mut cut: Option<(Real, SegmentEnd)> = None;
    for e in &out.log.events {
        let end = match e.kind {
            EventKind::BatteryWarning { .. } => SegmentEnd::BatteryWarning,
            EventKind::FaultStarted { .. } => SegmentEnd::Fault,
            EventKind::ObstacleDetected { .. } => SegmentEnd::ObstacleDetected,
            _ => continue,
        };
        if has_trigger(
            scenario,
            i,
            end.run_event().expect("cannot fail: these have events"),
        ) {
            cut = Some((e.t, end));
            break;
        }
    }
    let (end, records, events) = match cut {
        Some((t_cut, end)) => {
            let records: Vec<_> = out
                .log
                .records
                .iter()
                .filter(|r| r.t <= t_cut + 1e-9)
                .copied()
                .collect();
            let events: Vec<_> = out
                .log
                .events
                .iter()
                .filter(|e| e.t <= t_cut + 1e-9)
                .cloned()
                .collect();
            (end, records, events)
        }
        None => {
            let end = match out.end {
                vehicle_sim::EndReason::Finished => SegmentEnd::TaskComplete,
                vehicle_sim::EndReason::TimeLimit => SegmentEnd::Timeout,
                vehicle_sim::EndReason::BatteryDepleted => SegmentEnd::BatteryDepleted,
                vehicle_sim::EndReason::Collision => SegmentEnd::Collision,
            };
            (end, out.log.records.clone(), out.log.events.clone())
        }
    };
    let Some(last) = records.last().copied() else {
        return Err(PerformError::InvalidValue {
            name: "simulation".into(),
            value: task.name.clone(),
            reason: "the segment logged nothing".into(),
        });
    };
    // Append, shifted to mission time; the first record repeats the previous segment's last.
    let skip = usize::from(!carry.log.records.is_empty());
    for r in records.iter().skip(skip) {
        let mut r = *r;
        r.t += carry.t;
        carry.log.records.push(r);
    }
    for e in events {
        let mut e = e;
        e.t += carry.t;
        carry.log.events.push(e);
    }
    carry.t += last.t;
    carry.start = StartState {
        x: last.x,
        y: last.y,
        heading: last.heading,
        speed: last.surge.unwrap_or(last.speed).max(0.0),
    };
    carry.battery = last.battery.unwrap_or(carry.battery);
    Ok(Segment {
        flown: true,
        end,
        replans,
        planned,
        warnings,
    })
}

fn scripted_path(here: Point, p: &[[Real; 2]]) -> Vec<Point> {
    let mut path = vec![here];
    path.extend(p.iter().map(|q| Point::new(q[0], q[1])));
    path
}

/// The combined log as a track (true positions; battery where logged).
fn track_of(log: &TrajectoryLog) -> Option<Track> {
    let samples: Vec<TrackSample> = log
        .records
        .iter()
        .map(|r| TrackSample {
            t: r.t,
            position: Point::new(r.x, r.y),
            yaw: Some(r.heading),
            speed: Some(r.speed),
            battery: r.battery.map(|b| b.clamp(0.0, 1.0)),
        })
        .collect();
    Track::new(samples).ok()
}

/// Every metric a track window and its task's geometry give (see [`crate::metrics`]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn window_metrics(
    track: &Track,
    obstacles: Option<&ObstacleShapes>,
    position_uncertainty: Real,
    planned: &[Point],
    survey: Option<(&[[Point; 2]], Real, Real)>,
    station: Option<(Point, Real)>,
    dock: Option<(Point, Real, Real)>,
    search: Option<(&[metrics::Detection], Point, Real)>,
    goal: Option<Point>,
) -> Result<Metrics, PerformError> {
    let mut m = Metrics::new();
    let num = |m: &mut Metrics, k: &str, v: Real| {
        m.insert(k.to_string(), MetricValue::Number(v));
    };
    let d = metrics::total_distance_with_uncertainty(track, position_uncertainty);
    num(&mut m, "total_distance", d.value);
    num(&mut m, "total_distance_uncertainty", d.uncertainty);
    num(&mut m, "duration", track.duration());
    if let Some(v) = metrics::average_speed(track) {
        num(&mut m, "average_speed", v);
    }
    if let Some(v) = metrics::mean_speed(track) {
        num(&mut m, "mean_speed", v);
    }
    if let Some(obs) = obstacles
        && let Some(c) = metrics::closest_point_of_approach(track, obs)
    {
        num(&mut m, "cpa", c.distance);
        num(&mut m, "cpa_time", c.time - track.start_time());
    }
    if planned.len() >= 2 && metrics::polyline_length(planned) > 0.0 {
        num(
            &mut m,
            "path_percent_error",
            metrics::path_percent_error(track, planned)?,
        );
        let ct = metrics::cross_track(track, planned)?;
        num(&mut m, "cross_track_mean", ct.mean);
        num(&mut m, "cross_track_max", ct.max);
        num(&mut m, "cross_track_rms", ct.rms);
    }
    if let Some((lines, tol, cov)) = survey
        && !lines.is_empty()
    {
        let c = metrics::survey_completion(track, lines, tol, cov)?;
        num(&mut m, "survey_completion", c.percent);
    }
    if let Some(b) = metrics::battery_remaining(track) {
        num(&mut m, "battery_remaining", b);
        if let Some(b0) = track.samples().iter().find_map(|s| s.battery) {
            num(&mut m, "battery_used", 100.0 * b0 - b);
        }
    }
    if let Some((st, zone)) = station
        && let Some(sk) = metrics::station_keeping(track, st, zone)
    {
        num(&mut m, "station_keeping_radius", sk.max_radius);
        num(&mut m, "station_keeping_mean", sk.mean_radius);
        num(&mut m, "station_keeping_rms", sk.rms_radius);
    }
    if let Some((dock, approach, capture)) = dock
        && let Some(t) = metrics::docking_time(track, dock, approach, capture)
    {
        num(&mut m, "docking_time", t);
    }
    if let Some((list, truth, radius)) = search
        && let Some(r) = metrics::detection_metrics(list, truth, radius, track.start_time())
    {
        num(&mut m, "detection_rank", r.rank as Real);
        num(&mut m, "detection_location_error", r.location_error);
        num(&mut m, "detection_time", r.time);
    }
    if let Some(g) = goal {
        let last = track.samples()[track.len() - 1].position;
        num(&mut m, "final_distance_to_goal", (last - g).norm());
    }
    Ok(m)
}

fn task_metrics(
    scenario: &Scenario,
    inst: &Instance,
    track: &Track,
    mission_completed: bool,
    result: &mut RunResult,
) -> Result<(), PerformError> {
    let mut truth: Vec<Obstacle> = scenario
        .map
        .as_ref()
        .map(|m| m.obstacles().to_vec())
        .unwrap_or_default();
    truth.extend(inst.known.iter().cloned());
    truth.extend(inst.unknown.iter().cloned());
    let shapes = ObstacleShapes::new(&truth)?;
    let obstacles = (!shapes.is_empty()).then_some(&shapes);
    let u = scenario.vehicle.position_uncertainty;
    let mut all_lines: Vec<[Point; 2]> = Vec::new();
    let mut survey_params: Option<(Real, Real)> = None;
    for (i, (tr, spec)) in result.tasks.iter_mut().zip(&scenario.tasks).enumerate() {
        let (Some(t0), Some(t1)) = (tr.start_time, tr.end_time) else {
            continue;
        };
        if !tr.flown {
            continue;
        }
        let Some(w) = track.window(t0, t1) else {
            continue;
        };
        // The reference for path percent error and cross-track error: the desired lawnmower
        // for a survey (from where the task began), the autonomy's own first plan otherwise.
        let planned: Vec<Point> = match &inst.flights[i] {
            Flight::Survey { survey, .. } => {
                let mut p = vec![w.samples()[0].position];
                p.extend(survey.waypoints.iter().copied());
                dedup(&mut p);
                p
            }
            _ => tr.planned.iter().map(|p| Point::new(p[0], p[1])).collect(),
        };
        let g = &spec.geometry;
        let (survey_lines, line_tol, cov, goal, station) = match &inst.flights[i] {
            Flight::Survey {
                survey,
                line_tolerance,
                min_coverage,
                ..
            } => (
                survey.lines.clone(),
                *line_tolerance,
                *min_coverage,
                survey.waypoints.last().copied(),
                None,
            ),
            Flight::Route { via, .. } => (Vec::new(), 0.0, 1.0, via.last().copied(), None),
            Flight::Station {
                station,
                zone_radius,
                ..
            } => (
                Vec::new(),
                0.0,
                1.0,
                Some(*station),
                Some((*station, *zone_radius)),
            ),
            Flight::None => (Vec::new(), 0.0, 1.0, None, None),
        };
        if !survey_lines.is_empty() {
            all_lines.extend(survey_lines.iter().copied());
            survey_params.get_or_insert((line_tol, cov));
        }
        let dock = match (&inst.flights[i], g.dock) {
            (Flight::Route { via, tolerance }, Some(_)) => {
                let d = via[0];
                Some((d, g.approach_radius, *tolerance))
            }
            _ => None,
        };
        let search = g.object.as_ref().map(|o| {
            (
                g.detections.as_slice(),
                Point::new(o[0].nominal(), o[1].nominal()),
                g.match_radius,
            )
        });
        let m = window_metrics(
            &w,
            obstacles,
            u,
            &planned,
            (!survey_lines.is_empty()).then_some((survey_lines.as_slice(), line_tol, cov)),
            station,
            dock,
            search,
            goal,
        )?;
        let completed = tr.metrics.remove("completed");
        tr.metrics.extend(m);
        if let Some(c) = completed {
            tr.metrics.insert("completed".into(), c);
        }
        tr.metrics
            .insert("replans".into(), MetricValue::Number(tr.replans as Real));
    }
    unflown_metrics(scenario, result);
    for o in &mut result.objectives {
        let lines = (!all_lines.is_empty()).then(|| {
            let (tol, cov) = survey_params.unwrap_or((0.0, 1.0));
            (all_lines.as_slice(), tol, cov)
        });
        o.metrics = window_metrics(track, obstacles, u, &[], lines, None, None, None, None)?;
        let replans: usize = result.tasks.iter().map(|t| t.replans).sum();
        o.metrics
            .insert("replans".into(), MetricValue::Number(replans as Real));
        // The objective is complete when the mission flow reached its end (a return on the
        // battery warning counts; a task with no transition for what happened does not).
        o.metrics
            .insert("completed".into(), MetricValue::Bool(mission_completed));
    }
    Ok(())
}

/// Detection metrics for tasks that are not flown but carry a search list (Case Study VI).
fn unflown_metrics(scenario: &Scenario, result: &mut RunResult) {
    for (tr, spec) in result.tasks.iter_mut().zip(&scenario.tasks) {
        if tr.flown {
            continue;
        }
        let g = &spec.geometry;
        if let Some(o) = &g.object {
            let truth = Point::new(o[0].nominal(), o[1].nominal());
            if let Some(r) = metrics::detection_metrics(&g.detections, truth, g.match_radius, 0.0) {
                let num = |v: Real| MetricValue::Number(v);
                tr.metrics
                    .insert("detection_rank".into(), num(r.rank as Real));
                tr.metrics
                    .insert("detection_location_error".into(), num(r.location_error));
                tr.metrics.insert("detection_time".into(), num(r.time));
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Scoring logged runs.

/// A logged run scored as one task or objective of a scenario.
#[derive(Clone, Debug, serde::Serialize)]
pub struct LogScore {
    /// The task or objective.
    pub item: String,
    /// Metrics from the log (and given values on top).
    pub metrics: Metrics,
    /// Names of given metrics.
    pub given: Vec<String>,
    /// The score.
    pub score: ItemScore,
}

impl LogScore {
    /// Scores `spec` (named `item`) on the metrics of its log window.
    fn new(
        item: &str,
        spec: &ScoredItem,
        window: &Metrics,
        policy: crate::WeightPolicy,
    ) -> Result<Self, PerformError> {
        let (metrics, given) = item_metrics(window, spec, None);
        let score = score_item(spec, &metrics, policy)?;
        Ok(Self {
            item: item.to_string(),
            metrics,
            given,
            score,
        })
    }
}

/// The trajectory of a vehicle-sim log.
///
/// # Errors
/// [`PerformError::InvalidTrack`] for an empty log or values a track rejects.
pub fn track_from_log(log: &TrajectoryLog) -> Result<Track, PerformError> {
    Track::new(
        log.records
            .iter()
            .map(|r| TrackSample {
                t: r.t,
                position: Point::new(r.x, r.y),
                yaw: Some(r.heading),
                speed: Some(r.speed),
                battery: r.battery,
            })
            .collect(),
    )
}

/// Reads a logged run: a MOOS-IvP `.alog` (by extension) or a vehicle-sim CSV log.
///
/// # Errors
/// [`PerformError::Io`], [`PerformError::Alog`] or [`PerformError::Csv`] naming the line and
/// column; [`PerformError::InvalidTrack`].
pub fn read_track(
    path: &std::path::Path,
    alog: &crate::alog::AlogTrackOptions,
) -> Result<Track, PerformError> {
    let is_alog = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("alog"));
    if is_alog {
        return crate::alog::Alog::read(path)?.track(alog);
    }
    let log = TrajectoryLog::read_csv_file(path).map_err(|e| {
        use vehicle_sim::LogError as L;
        let line = match &e {
            L::Csv { line, .. }
            | L::MissingValue { line, .. }
            | L::NotNumeric { line, .. }
            | L::NanValue { line, .. }
            | L::InfiniteValue { line, .. }
            | L::NonMonotonicTime { line, .. }
            | L::BadFlag { line, .. }
            | L::BadEvents { line, .. } => *line as usize,
            L::Io { .. } => {
                return PerformError::Io {
                    path: path.to_path_buf(),
                    source: std::io::Error::other(crate::scenario::error_chain(&e)),
                };
            }
            _ => 0,
        };
        PerformError::Csv {
            source_name: path.display().to_string(),
            line,
            reason: crate::scenario::error_chain(&e),
        }
    })?;
    if log.records.is_empty() {
        return Err(PerformError::Csv {
            source_name: path.display().to_string(),
            line: 0,
            reason: "the log has a header but no rows".into(),
        });
    }
    track_from_log(&log)
}

/// Scores `track` (a real or simulated run, e.g. from [`read_track`]) as the task or
/// objective `item` of `scenario`: the task's geometry (ranges at their middle), the
/// scenario's true obstacles and given values, and its fuzzy system.
///
/// The planned path of a route task is the straight route from the log's first position
/// through the task's points; of a survey, the lawnmower from its first position.
///
/// # Errors
/// [`PerformError::UnknownName`] listing the tasks and objectives if `item` is neither;
/// metric and scoring errors as for a simulated run.
pub fn score_track(
    scenario: &Scenario,
    item: &str,
    track: &Track,
) -> Result<LogScore, PerformError> {
    let inst = instance_from(scenario, 0, ParamSampler::nominal())?;
    let policy = scenario.weight_policy;
    let mut truth: Vec<Obstacle> = scenario
        .map
        .as_ref()
        .map(|m| m.obstacles().to_vec())
        .unwrap_or_default();
    truth.extend(inst.known.iter().cloned());
    truth.extend(inst.unknown.iter().cloned());
    let shapes = ObstacleShapes::new(&truth)?;
    let obstacles = (!shapes.is_empty()).then_some(&shapes);
    let u = scenario.vehicle.position_uncertainty;
    let first = track.samples()[0].position;
    if let Some((i, _)) = scenario.mission.task(item) {
        let spec = &scenario.tasks[i];
        let g = &spec.geometry;
        let mut planned = vec![first];
        let (lines, station, goal, dock) = match &inst.flights[i] {
            Flight::Route { via, tolerance } => {
                planned.extend(via.iter().copied());
                let dock = g.dock.map(|_| (via[0], g.approach_radius, *tolerance));
                (None, None, via.last().copied(), dock)
            }
            Flight::Survey {
                survey,
                line_tolerance,
                min_coverage,
                ..
            } => {
                planned.extend(survey.waypoints.iter().copied());
                (
                    Some((survey.lines.clone(), *line_tolerance, *min_coverage)),
                    None,
                    survey.waypoints.last().copied(),
                    None,
                )
            }
            Flight::Station {
                station,
                zone_radius,
                ..
            } => {
                planned.push(*station);
                (None, Some((*station, *zone_radius)), Some(*station), None)
            }
            Flight::None => (None, None, None, None),
        };
        dedup(&mut planned);
        let search = g.object.as_ref().map(|o| {
            (
                g.detections.as_slice(),
                Point::new(o[0].nominal(), o[1].nominal()),
                g.match_radius,
            )
        });
        let m = window_metrics(
            track,
            obstacles,
            u,
            &planned,
            lines.as_ref().map(|(l, t, c)| (l.as_slice(), *t, *c)),
            station,
            dock,
            search,
            goal,
        )?;
        return LogScore::new(item, &spec.item, &m, policy);
    }
    if let Some(o) = scenario.objectives.iter().find(|o| o.item.name == item) {
        let mut lines = Vec::new();
        let mut params = None;
        for f in &inst.flights {
            if let Flight::Survey {
                survey,
                line_tolerance,
                min_coverage,
                ..
            } = f
            {
                lines.extend(survey.lines.iter().copied());
                params.get_or_insert((*line_tolerance, *min_coverage));
            }
        }
        let (tol, cov) = params.unwrap_or((0.0, 1.0));
        let m = window_metrics(
            track,
            obstacles,
            u,
            &[],
            (!lines.is_empty()).then_some((lines.as_slice(), tol, cov)),
            None,
            None,
            None,
            None,
        )?;
        return LogScore::new(item, &o.item, &m, policy);
    }
    Err(PerformError::UnknownName {
        what: "task or objective",
        name: item.to_string(),
        known: scenario
            .mission
            .tasks()
            .iter()
            .map(|t| t.name.clone())
            .chain(scenario.objectives.iter().map(|o| o.item.name.clone()))
            .collect(),
    })
}
