//! The outputs of a run: `report.json`, per-run trajectory CSVs, score and metric CSVs and
//! figures.
//!
//! # `report.json`
//!
//! The report is [`RunSet`] serialised: it and the types under it are its schema, and
//! [`schema()`] generates the JSON Schema from them (committed as
//! `crates/perform/report.schema.json`). Schema version [`crate::REPORT_SCHEMA_VERSION`]:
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
//!                    "score": { ... },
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
//! of the [`crate::Metric`] catalogue.
//!
//! # CSV files
//!
//! - `runs/<instance>-<autonomy>.csv`: the trajectory, in vehicle-sim's `TrajectoryLog`
//!   format (columns `t, x, y, heading_rad, heading_compass_deg, speed, surge, sway, yaw_rate,
//!   battery, energy_wh, meas_x, meas_y, meas_heading_rad, meas_speed, meas_valid, cmd_port,
//!   cmd_starboard, thrust_port, thrust_starboard, des_heading_rad, des_speed, events`; see
//!   [`vehicle_sim::TrajectoryLog`]). `perform-cli score` reads it back.
//! - `scores.csv`: one row per scored item and run: `instance, autonomy, item, method, lower,
//!   upper, crisp`; items are tasks, objectives, subtasks (`task/subtask`) and the mission
//!   (`item` = the mission name, `method` = `mission`).
//! - `metrics.csv`: one row per metric and task: `instance, autonomy, task, metric, value,
//!   given` (`given` is 1 for a value the test engineer gave).
//!
//! The directory is written whole ([`write_outputs`], [`StagedDir`]): it holds the old
//! complete output or the new complete one, never a mix. Single files elsewhere (studies,
//! sweeps) go through [`write_atomically`]: a temporary name in their directory, renamed
//! into place, so each appears complete or not at all.

mod checks;
mod extras;
pub mod html;
mod png;
mod schema;
mod staged;

pub use checks::check_run_set;
pub use png::{MAX_PNG_SIDE, PngError, svg_to_png};
pub use schema::schema;
pub use staged::{OUTPUT_ENTRIES, StagedDir};

use crate::evaluate::ItemScore;
use crate::figures::{Figure, all_figures, slug};
use crate::result::{RunResult, RunSet};
use crate::{MetricValue, PerformError, Scenario};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// The relative path of a run's trajectory CSV: `runs/<instance>-<autonomy slug>.csv`.
pub fn trajectory_name(run: &RunResult) -> String {
    format!("runs/{}-{}.csv", run.instance, slug(&run.autonomy))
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
            .filter_map(|t| t.scored.scoring())
            .chain(r.objectives.iter().filter_map(|o| o.scored.scoring()))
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

/// `report.json`'s text: the run set, pretty-printed.
///
/// # Errors
/// [`PerformError::Io`] if serialisation fails (it does not for finite values).
pub fn report_json(set: &RunSet) -> Result<String, PerformError> {
    serde_json::to_string_pretty(set).map_err(|e| PerformError::Io {
        path: PathBuf::from("report.json"),
        source: std::io::Error::other(e),
    })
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
    /// PNG figures (one beside each SVG) and `report.html`, when asked for.
    pub extras: Vec<PathBuf>,
    /// MCAP files and `runs.geojson`, when asked for.
    pub exports: Vec<PathBuf>,
}

/// Writes `path` through `write` on a temporary file beside it, renamed into place once
/// complete.
///
/// # Errors
/// [`PerformError::Io`] naming `path`.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&Path) -> std::io::Result<()>,
) -> Result<(), PerformError> {
    let io = |source| PerformError::Io {
        path: path.to_path_buf(),
        source,
    };
    let name = path
        .file_name()
        .ok_or_else(|| io(std::io::Error::other("not a file path")))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".{}.tmp", std::process::id()));
    let tmp = path.with_file_name(tmp_name);
    if let Err(e) = write(&tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}

/// How [`write_outputs`] writes.
#[derive(Clone, Copy, Debug, Default)]
pub struct WriteOptions<'a> {
    /// Write the SVG figures too.
    pub figures: bool,
    /// Checked before each file: once set (by a SIGINT handler, say), the staged files are
    /// removed, the directory is left as it was and [`PerformError::Interrupted`] returned.
    pub interrupt: Option<&'a AtomicBool>,
    /// Write `report.html` too ([`html`]): tables and every figure inline.
    pub html: bool,
    /// Write a PNG beside every SVG figure ([`svg_to_png`]).
    pub png: bool,
    /// Write an MCAP file per run for Foxglove, `runs/<instance>-<autonomy>.mcap`
    /// ([`crate::export::mcap`]).
    pub mcap: bool,
    /// Write the run set as GeoJSON, `runs.geojson` ([`crate::export::geojson()`]); needs
    /// the scenario's `[origin]`.
    pub geojson: bool,
}

/// Writes `report.json`, the CSVs and (if asked) the SVG figures as the directory `dir`,
/// whole: into a fresh directory beside it that replaces `dir` once everything is written
/// (see [`StagedDir`]), so `dir` holds the old complete output or the new one, never a mix
/// and never a stale file. The paths returned are under `dir`.
///
/// # Errors
/// [`PerformError::ForeignOutputDir`] if `dir` holds files other than an output's;
/// [`PerformError::NotADirectory`] if `dir` or a parent is a file; [`PerformError::Io`] if
/// a file cannot be written; [`PerformError::Fuzzy`] from a figure;
/// [`PerformError::Interrupted`] when `options.interrupt` is set. In every case `dir` is
/// left as it was.
pub fn write_outputs(
    scenario: &Scenario,
    set: &RunSet,
    dir: &Path,
    options: &WriteOptions<'_>,
) -> Result<OutputFiles, PerformError> {
    let staged = StagedDir::new(dir)?;
    let stage = staged.path().to_path_buf();
    let interrupted = || {
        if options.interrupt.is_some_and(|i| i.load(Ordering::Relaxed)) {
            Err(PerformError::Interrupted {
                path: dir.to_path_buf(),
            })
        } else {
            Ok(())
        }
    };
    let mkdir =
        |d: PathBuf| std::fs::create_dir(&d).map_err(|source| PerformError::Io { path: d, source });
    let write = |rel: &str, text: &str| -> Result<PathBuf, PerformError> {
        interrupted()?;
        let path = stage.join(rel);
        std::fs::write(&path, text).map_err(|source| PerformError::Io { path, source })?;
        Ok(dir.join(rel))
    };
    mkdir(stage.join("runs"))?;
    let mut files = OutputFiles::default();
    for r in &set.runs {
        if let (Some(log), Some(name)) = (&r.log, &r.trajectory_csv) {
            interrupted()?;
            let path = stage.join(name);
            log.write_csv_file(&path).map_err(|e| PerformError::Io {
                path,
                source: std::io::Error::other(e),
            })?;
            files.trajectories.push(dir.join(name));
        }
    }
    for (name, text) in [
        ("scores.csv", scores_csv(scenario, set)),
        ("metrics.csv", metrics_csv(set)),
    ] {
        files.tables.push(write(name, &text)?);
    }
    let mut figs: Vec<Figure> = Vec::new();
    if options.figures || options.html || options.png {
        figs = all_figures(scenario, set, 41)?;
    }
    if options.figures || options.png {
        mkdir(stage.join("figures"))?;
        for f in &figs {
            let name = format!("figures/{}", f.name);
            files.figures.push(write(&name, &f.svg)?);
        }
    }
    interrupted()?;
    files.extras = extras::write(scenario, set, &figs, &stage, dir, options)?;
    if options.mcap {
        for r in &set.runs {
            interrupted()?;
            let name = crate::export::mcap_name(r);
            if crate::export::write_mcap(&stage.join(&name), scenario, r)? {
                files.exports.push(dir.join(name));
            }
        }
    }
    if options.geojson {
        let text = crate::export::geojson(scenario, set)?;
        files
            .exports
            .push(write(crate::export::GEOJSON_NAME, &text)?);
    }
    files.report = write("report.json", &report_json(set)?)?;
    interrupted()?;
    staged.commit()?;
    Ok(files)
}
