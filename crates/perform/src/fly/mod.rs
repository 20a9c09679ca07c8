//! Flying a mission: the walker that follows the mission graph task by task.
//!
//! The mission starts at the task the start's transition leads to. Each task is flown as
//! its own vehicle-sim segment ([`segment`]), starting from the state the previous one
//! ended in (position, heading, surge speed, battery):
//!
//! - a task with `goal` or `waypoints` (or `dock`) follows a route: the autonomy's planner
//!   plans each leg on the a-priori grid ([`route`]) and line-of-sight guidance tracks the
//!   path;
//! - a `survey` flies vehicle-sim's lawnmower; with `planned = true` (the default) each leg
//!   between survey waypoints is planned by the autonomy, so its path quality shows in the
//!   path percent error (Case Study III), otherwise the lines are tracked directly;
//! - a `station` is reached by a planned route, then held for `hold` seconds;
//! - any other task is not flown (it is scored from given values).
//!
//! Obstacles with `known = false` are in the world but not in the a-priori grid; detections
//! are marked into the planning grids and the route is replanned when they block it
//! ([`replan`]).
//!
//! A segment ends when its guidance finishes (run event `task-complete`), at its time limit
//! (`timeout`), or at the first battery warning, fault or obstacle detection for which the
//! task has a transition (`battery-warning`, `fault`, `obstacle-detected`); the log is cut
//! at that event's time and the mission graph says which task comes next. A task with no
//! transition for what happened ends the mission there: the tasks not reached are reported
//! as not flown.

mod flow;
mod replan;
mod route;
mod segment;
mod setup;

use crate::result::{RunResult, SegmentEnd};
use crate::scenario::AutonomySpec;
use crate::{MetricValue, MissionNode, PerformError};
pub(crate) use flow::next_for;
use segment::Carry;
use setup::Flyer;
pub(crate) use setup::Trial;
use vehicle_sim::{StartState, TrajectoryLog};

/// A task may be visited this many times (times the number of tasks) before the walker
/// decides the mission graph loops.
const MAX_VISITS_PER_TASK: usize = 4;

/// What the walker leaves for metric extraction: the whole log, and whether the mission
/// flow reached its end.
pub(crate) struct Flown {
    pub log: TrajectoryLog,
    pub mission_completed: bool,
}

/// Flies the mission of `instance` with `autonomy`, filling the tasks of `result` (reached,
/// flown, times, ends, events, plans, replans and `completed`) and its warnings.
///
/// # Errors
/// The setup's errors (grids, world, planner); a task's failure is recorded in `result`
/// and ends the walk.
pub(crate) fn fly(
    trial: &Trial<'_>,
    index: usize,
    autonomy: &AutonomySpec,
    result: &mut RunResult,
) -> Result<Flown, PerformError> {
    let (scenario, instance) = (trial.scenario, trial.instance);
    let mut flyer = Flyer::new(trial, index, autonomy)?;
    if let Some(p) = &flyer.planner {
        result.planner_params = crate::result::json_params(&p.params);
    }
    let mut carry = Carry {
        t: 0.0,
        start: StartState {
            x: instance.start.x,
            y: instance.start.y,
            heading: instance.heading,
            speed: 0.0,
        },
        battery: instance.battery,
        log: TrajectoryLog::new(),
    };
    let mut node = scenario
        .mission
        .first_task()
        .map_or(MissionNode::End, MissionNode::Task);
    let mut visits = 0usize;
    let max_visits = MAX_VISITS_PER_TASK * scenario.tasks.len().max(1);
    let mut stopped = false;
    while let MissionNode::Task(i) = node {
        visits += 1;
        if visits > max_visits {
            result.warnings.push(
                "the mission graph looped; stopped after visiting every task four times".into(),
            );
            break;
        }
        let name = &scenario.mission.tasks()[i].name;
        let task_start = carry.t;
        let outcome = flyer.fly_task(scenario, i, &instance.tasks[i], &mut carry);
        let tr = &mut result.tasks[i];
        tr.reached = true;
        tr.start_time = Some(task_start);
        tr.end_time = Some(carry.t);
        let seg = match outcome {
            Ok(seg) => seg,
            Err(e) => {
                result.fail(PerformError::Task {
                    task: name.clone(),
                    source: Box::new(e),
                });
                break;
            }
        };
        tr.flown = seg.flown;
        tr.replans += seg.replans;
        if tr.planned_path.is_empty() {
            tr.planned_path = seg.planned.iter().map(|p| [p.x, p.y]).collect();
        }
        if let crate::instance::Flight::Survey(s) = &instance.tasks[i].flight {
            tr.survey_lines = s
                .survey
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
        tr.end = Some(seg.end);
        for w in seg.warnings {
            result.warnings.push(format!("task {name:?}: {w}"));
        }
        let tr = &mut result.tasks[i];
        match seg.end.run_event().and_then(|ev| next_for(scenario, i, ev)) {
            Some((event, n)) => {
                tr.next_event = Some(event);
                node = n;
            }
            None => {
                if seg.end != SegmentEnd::TaskComplete {
                    result.warnings.push(format!(
                        "task {name:?} ended by {:?} with no transition for it; the mission stopped",
                        seg.end
                    ));
                    stopped = true;
                }
                node = MissionNode::End;
            }
        }
    }
    let mission_completed =
        result.error().is_none() && !stopped && node == MissionNode::End && visits <= max_visits;
    Ok(Flown {
        log: carry.log,
        mission_completed,
    })
}
