//! A run set as one GeoJSON FeatureCollection (RFC 7946) for GIS tools: positions in
//! WGS 84 longitude and latitude (in that order), placed on the Earth by the scenario's
//! `[origin]` ([`grid::geo::GeoFrame::to_geodetic`]).
//!
//! # Features
//!
//! | geometry | `kind` | other properties |
//! | --- | --- | --- |
//! | LineString | `trajectory` | `instance`, `autonomy`, `status` (`ok`/`failed`), `mission_completed`, `score_crisp`, `score_lower`, `score_upper` (the mission's; null when not scored) |
//! | LineString | `planned_path` | `instance`, `autonomy`, `task`, `task_kind`, `score_crisp`, `score_lower`, `score_upper` (the task's) |
//! | Polygon | `obstacle` | `instance`, `known` (true: known a priori; false: to be detected), `shape` (`rectangle`, `circle`, ...) |
//! | Point | `start` | `instance` |
//! | Point | `goal` | `instance`, `task` |
//!
//! One trajectory per run, one planned path per task that planned one (its first plan);
//! obstacles, start and goals once per instance (offsets move obstacles between instances).
//! Polygons are closed rings, counter-clockwise (RFC 7946's right-hand rule); circles have
//! [`CIRCLE_POINTS`](super::scene::CIRCLE_POINTS) vertices. Coordinates keep every digit
//! (RFC 7946 suggests 6 decimals, 0.1 m; full precision maps back to the world frame to a
//! micrometre). The collection carries a foreign member `perform` with the scenario's
//! name, hash, seed and origin.

use super::error::ExportError;
use super::scene::{RunScene, closed_ring};
use crate::result::{RunResult, RunSet, RunStatus};
use crate::{PerformError, Scenario, Score};
use grid::Point;
use grid::geo::{GeoFrame, Projection};
use serde_json::{Value, json};

/// The file name of the run set's GeoJSON in the output directory.
pub const GEOJSON_NAME: &str = "runs.geojson";

/// `[lon, lat]` of each point.
fn coordinates(frame: &GeoFrame, points: &[Point], what: &str) -> Result<Value, ExportError> {
    points
        .iter()
        .map(|p| {
            frame
                .to_geodetic(*p)
                .map(|(lat, lon)| json!([lon, lat]))
                .map_err(|source| ExportError::Geo {
                    what: what.to_string(),
                    source,
                })
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Value::Array)
}

fn feature(geometry: Value, properties: Value) -> Value {
    json!({ "type": "Feature", "geometry": geometry, "properties": properties })
}

fn score_props(props: &mut Value, score: Option<Score>) {
    props["score_crisp"] = json!(score.map(|s| s.crisp));
    props["score_lower"] = json!(score.map(|s| s.lower));
    props["score_upper"] = json!(score.map(|s| s.upper));
}

/// The features of one run: its trajectory and planned paths.
fn run_features(
    frame: &GeoFrame,
    run: &RunResult,
    out: &mut Vec<Value>,
) -> Result<(), ExportError> {
    let who = format!("{:?} (instance {})", run.autonomy, run.instance);
    if let Some(log) = run.log.as_ref().filter(|l| l.records.len() >= 2) {
        let pts: Vec<Point> = log.records.iter().map(|r| r.position()).collect();
        let coords = coordinates(frame, &pts, &format!("the trajectory of {who}"))?;
        let mut props = json!({
            "kind": "trajectory", "instance": run.instance, "autonomy": run.autonomy,
            "status": match run.outcome.status() { RunStatus::Ok => "ok", RunStatus::Failed => "failed" },
            "mission_completed": run.mission_completed,
        });
        score_props(&mut props, run.mission);
        out.push(feature(
            json!({ "type": "LineString", "coordinates": coords }),
            props,
        ));
    }
    for t in run.tasks.iter().filter(|t| t.planned_path.len() >= 2) {
        let pts: Vec<Point> = t
            .planned_path
            .iter()
            .map(|p| Point::new(p[0], p[1]))
            .collect();
        let what = format!("the planned path of task {:?} of {who}", t.name);
        let coords = coordinates(frame, &pts, &what)?;
        let mut props = json!({
            "kind": "planned_path", "instance": run.instance, "autonomy": run.autonomy,
            "task": t.name, "task_kind": t.kind,
        });
        score_props(&mut props, t.scored.score());
        out.push(feature(
            json!({ "type": "LineString", "coordinates": coords }),
            props,
        ));
    }
    Ok(())
}

/// The features of one instance's world: obstacles, start and goals.
fn scene_features(
    frame: &GeoFrame,
    instance: u32,
    scene: &RunScene,
    out: &mut Vec<Value>,
) -> Result<(), ExportError> {
    for (known, obstacles) in [(true, &scene.known), (false, &scene.unknown)] {
        for (k, o) in obstacles.iter().enumerate() {
            let what = format!("obstacle {k} of instance {instance}");
            let ring = coordinates(frame, &closed_ring(o), &what)?;
            out.push(feature(
                json!({ "type": "Polygon", "coordinates": [ring] }),
                json!({ "kind": "obstacle", "instance": instance, "known": known, "shape": o.kind() }),
            ));
        }
    }
    let start = coordinates(frame, &[scene.start], "the start")?;
    out.push(feature(
        json!({ "type": "Point", "coordinates": start[0] }),
        json!({ "kind": "start", "instance": instance }),
    ));
    for g in &scene.goals {
        let what = format!("the goal of task {:?}", g.task);
        let c = coordinates(frame, &[g.point], &what)?;
        out.push(feature(
            json!({ "type": "Point", "coordinates": c[0] }),
            json!({ "kind": "goal", "instance": instance, "task": g.task }),
        ));
    }
    Ok(())
}

/// The run set as a GeoJSON FeatureCollection (see the [module docs](self)).
///
/// # Errors
/// [`ExportError::NoOrigin`] (as [`PerformError::Export`]) when the scenario has no
/// `[origin]`; [`ExportError::Geo`] for a position beyond the origin's reach; as
/// [`RunScene::new`].
pub fn geojson(scenario: &Scenario, set: &RunSet) -> Result<String, PerformError> {
    let frame = scenario.origin.ok_or_else(|| ExportError::NoOrigin {
        scenario: scenario.path.clone(),
    })?;
    let mut features = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    for run in &set.runs {
        // The instance's world, once, from its first simulated run.
        if scenario.is_simulated() && seen.insert(run.instance) {
            let scene = RunScene::new(scenario, run)?;
            scene_features(&frame, run.instance, &scene, &mut features)?;
        }
        run_features(&frame, run, &mut features)?;
    }
    let (lat, lon) = frame.origin();
    let projection = match frame.projection() {
        Projection::Tangent => "tangent",
        Projection::Utm => "utm",
    };
    let doc = json!({
        "type": "FeatureCollection",
        "perform": {
            "scenario": set.scenario.name, "hash": set.scenario.hash, "seed": set.seed,
            "origin": { "lat": lat, "lon": lon, "projection": projection },
        },
        "features": features,
    });
    serde_json::to_string(&doc).map_err(|e| {
        PerformError::Export(ExportError::Encode {
            topic: GEOJSON_NAME.into(),
            source: Box::new(e),
        })
    })
}
