//! The outputs of a run: `report.json`, per-run trajectory CSVs, sweep CSVs and figures.
//!
//! # `report.json` (schema version 1)
//!
//! ```json
//! {
//!   "schema_version": 1,
//!   "tool": { "name": "perform", "version": "0.1.0" },
//!   "scenario": { "name": "...", "mission": "...", "path": "...", "hash": "sha256:<hex>",
//!                 "description": "..." },
//!   "seed": 1, "fast": false, "weight_policy": "normalise",
//!   "runs": [{
//!     "instance": 0, "instance_seed": 123, "parameters": { "vehicle.battery": 0.8 },
//!     "autonomy": "PFM/A*", "planner": "hybrid", "planner_params": { "alpha": 100 },
//!     "status": "ok",                  // or "failed", with "error": "why"
//!     "error": null,
//!     "trajectory_csv": "runs/0-pfm-a.csv",
//!     "tasks": [{
//!       "name": "transit", "kind": "transit", "reached": true, "flown": true,
//!       "start_time": 0.0, "end_time": 41.2, "end": "task-complete",
//!       "next_event": "task-complete", "replans": 3,
//!       "metrics": { "total_distance": 19.3, "cpa": 1.5, "completed": true, ... },
//!       "given": [],                   // metrics the test engineer gave
//!       "score": { "lower": 7.9, "upper": 8.6, "crisp": 8.25 },   // null if not scored
//!       "scoring": { "method": "fis:case-study-1-5set",
//!                    "inputs": [{ "input": "distance", "metric": "total_distance",
//!                                 "value": 19.3, "crisp": 19.3 }],
//!                    "subtasks": [] },
//!       "planned_path": [[x, y], ...]
//!     }],
//!     "objectives": [{ "name": "...", "metrics": {...}, "given": [], "score": {...},
//!                      "scoring": {...} }],
//!     "mission": { "lower": 7.0, "upper": 7.9, "crisp": 7.45 },   // null if not scored
//!     "score_tree": { "name": "...", "weight": 1, "applied_weight": 1,
//!                     "score": {...}, "children": [...] },
//!     "warnings": ["weights of \"m\" sum to 0.99, not 1: normalised by their sum"]
//!   }]
//! }
//! ```
//!
//! Metric values are numbers, booleans or linguistic terms (strings); their units are those
//! of [`crate::metrics::Metric`].
//!
//! # CSV files
//!
//! - `runs/<instance>-<autonomy>.csv`: the trajectory, in vehicle-sim's `TrajectoryLog`
//!   format (columns `t, x, y, heading_rad, heading_compass_deg, speed, surge, sway, yaw_rate,
//!   battery, energy_wh, meas_x, meas_y, meas_heading_rad, meas_speed, meas_valid, cmd_port,
//!   cmd_starboard, thrust_port, thrust_starboard, des_heading_rad, des_speed, events`; see
//!   `vehicle_sim::log`). `perform-cli score` reads it back.
//! - `scores.csv`: one row per scored item and run: `instance, autonomy, item, method, lower,
//!   upper, crisp`; items are tasks, objectives, subtasks (`task/subtask`) and the mission
//!   (`item` = the mission name, `method` = `mission`).
//! - `metrics.csv`: one row per metric and task: `instance, autonomy, task, metric, value,
//!   given` (`given` is 1 for a value the test engineer gave).

use crate::evaluate::ItemScore;
use crate::figures::{Figure, all_figures, slug};
use crate::run::{RunResult, RunSet};
use crate::{MetricValue, PerformError, Scenario};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// Version of the `report.json` layout above.
pub const REPORT_SCHEMA_VERSION: u32 = 1;

fn scoring_json(s: &ItemScore) -> Value {
    json!({
        "method": s.method,
        "score": s.score,
        "inputs": s.inputs,
        "subtasks": s.subtasks.iter().map(|c| {
            let mut v = scoring_json(c);
            v["name"] = json!(c.name);
            v
        }).collect::<Vec<_>>(),
    })
}

/// The relative path of run `index`'s trajectory CSV.
pub fn trajectory_name(run: &RunResult) -> String {
    format!("runs/{}-{}.csv", run.instance, slug(&run.autonomy))
}

/// The report as JSON (see the module docs); `with_csv` says whether trajectory CSVs are
/// (or will be) written next to it.
pub fn report_json(scenario: &Scenario, set: &RunSet, with_csv: bool) -> Value {
    let runs: Vec<Value> = set
        .runs
        .iter()
        .map(|r| {
            let tasks: Vec<Value> = r
                .tasks
                .iter()
                .map(|t| {
                    json!({
                        "name": t.name,
                        "kind": t.kind,
                        "reached": t.reached,
                        "flown": t.flown,
                        "start_time": t.start_time,
                        "end_time": t.end_time,
                        "end": t.end,
                        "next_event": t.next_event,
                        "replans": t.replans,
                        "metrics": t.metrics,
                        "given": t.given,
                        "score": t.score.as_ref().map(|s| s.score),
                        "scoring": t.score.as_ref().map(scoring_json),
                        "planned_path": t.planned,
                    })
                })
                .collect();
            let objectives: Vec<Value> = r
                .objectives
                .iter()
                .map(|o| {
                    json!({
                        "name": o.name,
                        "metrics": o.metrics,
                        "given": o.given,
                        "score": o.score.as_ref().map(|s| s.score),
                        "scoring": o.score.as_ref().map(scoring_json),
                    })
                })
                .collect();
            json!({
                "instance": r.instance,
                "instance_seed": r.instance_seed,
                "parameters": r.parameters,
                "autonomy": r.autonomy,
                "planner": r.planner,
                "planner_params": r.planner_params,
                "status": if r.error.is_none() { "ok" } else { "failed" },
                "error": r.error,
                "trajectory_csv": (with_csv && r.log.is_some()).then(|| trajectory_name(r)),
                "tasks": tasks,
                "objectives": objectives,
                "mission": r.mission,
                "score_tree": r.score_tree,
                "warnings": r.warnings,
            })
        })
        .collect();
    json!({
        "schema_version": REPORT_SCHEMA_VERSION,
        "tool": { "name": "perform", "version": env!("CARGO_PKG_VERSION") },
        "scenario": {
            "name": scenario.name,
            "mission": scenario.mission.name(),
            "path": scenario.path.display().to_string(),
            "hash": format!("sha256:{}", scenario.hash),
            "description": scenario.description,
        },
        "seed": set.seed,
        "fast": set.fast,
        "weight_policy": scenario.weight_policy,
        "runs": runs,
    })
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// `scores.csv` (see the module docs).
pub fn scores_csv(scenario: &Scenario, set: &RunSet) -> String {
    fn rows(prefix: &str, s: &ItemScore, inst: u32, aut: &str, out: &mut String) {
        let name = if prefix.is_empty() {
            s.name.clone()
        } else {
            format!("{prefix}/{}", s.name)
        };
        out.push_str(&format!(
            "{inst},{},{},{},{},{},{}\n",
            csv_field(aut),
            csv_field(&name),
            csv_field(&s.method),
            s.score.lower,
            s.score.upper,
            s.score.crisp
        ));
        for c in &s.subtasks {
            rows(&name, c, inst, aut, out);
        }
    }
    let mut out = String::from("instance,autonomy,item,method,lower,upper,crisp\n");
    for r in &set.runs {
        for s in r
            .tasks
            .iter()
            .filter_map(|t| t.score.as_ref())
            .chain(r.objectives.iter().filter_map(|o| o.score.as_ref()))
        {
            rows("", s, r.instance, &r.autonomy, &mut out);
        }
        if let Some(m) = r.mission {
            out.push_str(&format!(
                "{},{},{},mission,{},{},{}\n",
                r.instance,
                csv_field(&r.autonomy),
                csv_field(scenario.mission.name()),
                m.lower,
                m.upper,
                m.crisp
            ));
        }
    }
    out
}

/// `metrics.csv` (see the module docs).
pub fn metrics_csv(set: &RunSet) -> String {
    let mut out = String::from("instance,autonomy,task,metric,value,given\n");
    for r in &set.runs {
        let items = r
            .tasks
            .iter()
            .map(|t| (&t.name, &t.metrics, &t.given))
            .chain(r.objectives.iter().map(|o| (&o.name, &o.metrics, &o.given)));
        for (name, metrics, given) in items {
            for (k, v) in metrics {
                let value = match v {
                    MetricValue::Number(x) => x.to_string(),
                    MetricValue::Bool(b) => b.to_string(),
                    MetricValue::Term(t) => csv_field(t),
                };
                out.push_str(&format!(
                    "{},{},{},{},{},{}\n",
                    r.instance,
                    csv_field(&r.autonomy),
                    csv_field(name),
                    k,
                    value,
                    u8::from(given.contains(k))
                ));
            }
        }
    }
    out
}

/// What [`write_outputs`] wrote.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OutputFiles {
    /// `report.json`.
    pub report: PathBuf,
    /// Trajectory CSVs.
    pub trajectories: Vec<PathBuf>,
    /// `scores.csv` and `metrics.csv`.
    pub tables: Vec<PathBuf>,
    /// SVG figures.
    pub figures: Vec<PathBuf>,
}

fn write(path: &Path, text: &str) -> Result<(), PerformError> {
    std::fs::write(path, text).map_err(|source| PerformError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes `report.json`, the CSVs and (if `figures`) the SVG figures into `dir` (created if
/// needed); returns the report and the files.
///
/// # Errors
/// [`PerformError::Io`] if a file cannot be written; [`PerformError::Fuzzy`] from a figure.
pub fn write_outputs(
    scenario: &Scenario,
    set: &RunSet,
    dir: &Path,
    figures: bool,
) -> Result<(Value, OutputFiles), PerformError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| PerformError::Io { path, source }
    };
    std::fs::create_dir_all(dir.join("runs")).map_err(io(dir))?;
    let mut files = OutputFiles::default();
    for r in &set.runs {
        if let Some(log) = &r.log {
            let path = dir.join(trajectory_name(r));
            log.write_csv_file(&path).map_err(|e| PerformError::Io {
                path: path.clone(),
                source: std::io::Error::other(e.to_string()),
            })?;
            files.trajectories.push(path);
        }
    }
    for (name, text) in [
        ("scores.csv", scores_csv(scenario, set)),
        ("metrics.csv", metrics_csv(set)),
    ] {
        let path = dir.join(name);
        write(&path, &text)?;
        files.tables.push(path);
    }
    if figures {
        std::fs::create_dir_all(dir.join("figures")).map_err(io(dir))?;
        let figs: Vec<Figure> = all_figures(scenario, set, 41)?;
        for f in figs {
            let path = dir.join("figures").join(&f.name);
            write(&path, &f.svg)?;
            files.figures.push(path);
        }
    }
    let report = report_json(scenario, set, true);
    let path = dir.join("report.json");
    let text = serde_json::to_string_pretty(&report).map_err(|e| PerformError::Io {
        path: path.clone(),
        source: std::io::Error::other(e),
    })?;
    write(&path, &text)?;
    files.report = path;
    Ok((report, files))
}
