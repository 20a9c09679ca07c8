//! One run as an MCAP file that Foxglove opens: Foxglove's own message types (protobuf,
//! with their schemas in the file) for what its 3D, Map and Log panels draw, and
//! JSON-schema channels with numeric fields for its Plot panel.
//!
//! # Channels
//!
//! | topic | schema (encoding) | messages |
//! | --- | --- | --- |
//! | `/vehicle/pose` | `foxglove.PoseInFrame` (protobuf) | one per trajectory sample: position, heading as a rotation about z |
//! | `/vehicle/state` | `perform.VehicleState` (JSON) | one per sample: `t`, `x`, `y`, `heading_rad`, `heading_compass_deg`, `speed`, `battery`, `energy_wh` |
//! | `/scene/trajectory` | `foxglove.SceneUpdate` (protobuf) | one, at the start: the whole trajectory as a line strip |
//! | `/scene/planned_paths` | `foxglove.SceneUpdate` | one, at the start: each task's first planned path (line strip), the start and the task goals (spheres) |
//! | `/scene/obstacles/known` | `foxglove.SceneUpdate` | one, at the start: the map's and the scenario's known obstacles (outlines) |
//! | `/scene/obstacles/unknown` | `foxglove.SceneUpdate` | one, at the start: the obstacles the vehicle had to detect |
//! | `/scene/detections` | `foxglove.SceneUpdate` | one per detection (an unknown obstacle seen, a search task's reported candidate), at its time |
//! | `/map/grid` | `foxglove.Grid` (protobuf) | one, at the start: fields `obstacle` (the true obstacles) and `inflated` (what planners avoid), `int8`, 0 free, 100 occupied, -1 unknown; row 0 south |
//! | `/events` | `foxglove.Log` (protobuf) | one per simulation event (JSON text; collisions and an empty battery at level ERROR, warnings, faults and the time limit at WARNING) and per task start and end |
//! | `/scores/task/<task>`, `/scores/task/<task>/<subtask>`, `/scores/objective/<name>`, `/scores/mission` | `perform.Score` (JSON) | one per scored item when it is known (a task's at its end, objectives' and the mission's at the run's end): `item`, `method`, `lower`, `upper`, `crisp` |
//!
//! Topic names after `/scores/task/` and `/scores/objective/` are slugs of the names
//! ([`crate::figures::slug`]); the messages carry the names as written.
//!
//! # Times
//!
//! Log and publish times are the simulation's seconds since launch in nanoseconds (so
//! Foxglove shows the run starting on 1970-01-01; its "elapsed" time display reads as the
//! run's clock). The file's time range is exactly the trajectory's first to last sample;
//! everything else is placed inside it, and messages are written in non-decreasing log
//! time. Every entity is in frame `world` (x east, y north, metres: the frame of the
//! [`grid`] crate).

use super::error::ExportError;
use super::scene::{RunScene, closed_ring};
use crate::evaluate::ItemScore;
use crate::figures::slug;
use crate::result::RunResult;
use crate::{PerformError, Scenario};
use ::mcap::records::MessageHeader;
use foxglove::Encode;
use foxglove::messages::{
    Color, Grid, LinePrimitive, Log, PackedElementField, Point3, Pose, PoseInFrame, Quaternion,
    SceneEntity, SceneUpdate, SpherePrimitive, Timestamp, Vector2, Vector3, line_primitive, log,
    packed_element_field,
};
use grid::{CellState, Point, Real};
use serde_json::json;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;
use vehicle_sim::{EventKind, LogRecord};

/// The frame every message is in.
pub const FRAME: &str = "world";
/// Log times at most this many seconds (`u32::MAX`, the range of a Foxglove timestamp's
/// seconds).
pub const MAX_TIME: Real = 4_294_967_295.0;

/// The JSON Schema of `/vehicle/state`.
const STATE_SCHEMA: &str = r#"{"title":"perform.VehicleState","type":"object","properties":{"t":{"type":"number","description":"time since launch, s"},"x":{"type":"number","description":"east, m"},"y":{"type":"number","description":"north, m"},"heading_rad":{"type":"number","description":"heading, rad counter-clockwise from east"},"heading_compass_deg":{"type":"number","description":"heading, degrees clockwise from north"},"speed":{"type":"number","description":"speed over ground, m/s"},"battery":{"type":["number","null"],"description":"remaining charge, fraction of capacity"},"energy_wh":{"type":["number","null"],"description":"energy drawn since launch, Wh"}},"required":["t","x","y","heading_rad","heading_compass_deg","speed"]}"#;

/// The JSON Schema of the `/scores/...` channels.
const SCORE_SCHEMA: &str = r#"{"title":"perform.Score","type":"object","properties":{"item":{"type":"string","description":"task, subtask (task/subtask), objective or mission name"},"method":{"type":"string","description":"how it was scored"},"lower":{"type":"number","description":"lower end of the score interval"},"upper":{"type":"number","description":"upper end of the score interval"},"crisp":{"type":"number","description":"crisp score"}},"required":["item","method","lower","upper","crisp"]}"#;

const GREY: [f64; 4] = [0.35, 0.35, 0.35, 1.0];
const ORANGE: [f64; 4] = [1.0, 0.5, 0.05, 1.0];
const BLUE: [f64; 4] = [0.12, 0.47, 0.71, 1.0];
const GREEN: [f64; 4] = [0.17, 0.63, 0.17, 1.0];
const RED: [f64; 4] = [0.84, 0.15, 0.16, 1.0];

/// A channel to be written.
struct Channel {
    topic: String,
    schema: foxglove::Schema,
    message_encoding: String,
}

/// A message to be written, on channel `channel` (an index into the channels).
struct Pending {
    log_time: u64,
    channel: usize,
    data: Vec<u8>,
}

/// The channels and messages of one file, gathered before writing so that messages go out
/// in log-time order.
struct Recording {
    channels: Vec<Channel>,
    messages: Vec<Pending>,
    /// The trajectory's first and last sample times, s.
    span: (Real, Real),
    what: String,
}

impl Recording {
    /// A protobuf channel of Foxglove message type `T`.
    fn channel<T: Encode>(&mut self, topic: &str) -> usize {
        let schema = T::get_schema().unwrap_or_else(|| foxglove::Schema::new("", "", Vec::new()));
        self.channels.push(Channel {
            topic: topic.into(),
            schema,
            message_encoding: T::get_message_encoding(),
        });
        self.channels.len() - 1
    }

    /// A JSON channel with JSON Schema `schema` named `name`.
    fn json_channel(&mut self, topic: &str, name: &str, schema: &str) -> usize {
        self.channels.push(Channel {
            topic: topic.into(),
            schema: foxglove::Schema::new(name, "jsonschema", schema.as_bytes().to_vec()),
            message_encoding: "json".into(),
        });
        self.channels.len() - 1
    }

    /// `t` clamped into the trajectory's span, in nanoseconds.
    fn time(&self, t: Real) -> Result<u64, ExportError> {
        let ok = t.is_finite() && (0.0..=MAX_TIME).contains(&t);
        if !ok {
            return Err(ExportError::InvalidTime {
                t,
                what: self.what.clone(),
            });
        }
        Ok((t.clamp(self.span.0, self.span.1) * 1e9).round() as u64)
    }

    fn push<T: Encode>(&mut self, channel: usize, t: Real, message: &T) -> Result<(), ExportError>
    where
        T::Error: Send + Sync + 'static,
    {
        let log_time = self.time(t)?;
        let mut data = Vec::with_capacity(message.encoded_len().unwrap_or(64));
        message.encode(&mut data).map_err(|e| ExportError::Encode {
            topic: self.channels[channel].topic.clone(),
            source: Box::new(e),
        })?;
        self.messages.push(Pending {
            log_time,
            channel,
            data,
        });
        Ok(())
    }

    fn push_json(
        &mut self,
        channel: usize,
        t: Real,
        value: &serde_json::Value,
    ) -> Result<(), ExportError> {
        let log_time = self.time(t)?;
        let data = serde_json::to_vec(value).map_err(|e| ExportError::Encode {
            topic: self.channels[channel].topic.clone(),
            source: Box::new(e),
        })?;
        self.messages.push(Pending {
            log_time,
            channel,
            data,
        });
        Ok(())
    }

    /// Writes the file: schemas and channels, then the messages in log-time order (stable,
    /// so messages of one time keep the order they were made in).
    fn write(mut self, path: &Path) -> Result<(), ExportError> {
        let err = |source| ExportError::Mcap {
            path: path.to_path_buf(),
            source,
        };
        let file = std::fs::File::create(path).map_err(|e| err(e.into()))?;
        let mut writer = ::mcap::WriteOptions::new()
            .compression(None)
            .profile("")
            .library(format!("perform {}", env!("CARGO_PKG_VERSION")))
            .create(std::io::BufWriter::new(file))
            .map_err(err)?;
        let mut ids = Vec::with_capacity(self.channels.len());
        for c in &self.channels {
            let schema_id = if c.schema.encoding.is_empty() {
                0
            } else {
                writer
                    .add_schema(&c.schema.name, &c.schema.encoding, &c.schema.data)
                    .map_err(err)?
            };
            let id = writer
                .add_channel(schema_id, &c.topic, &c.message_encoding, &BTreeMap::new())
                .map_err(err)?;
            ids.push(id);
        }
        self.messages.sort_by_key(|m| m.log_time);
        let mut sequence = vec![0u32; ids.len()];
        for m in &self.messages {
            sequence[m.channel] = sequence[m.channel].wrapping_add(1);
            let header = MessageHeader {
                channel_id: ids[m.channel],
                sequence: sequence[m.channel],
                log_time: m.log_time,
                publish_time: m.log_time,
            };
            writer
                .write_to_known_channel(&header, &m.data)
                .map_err(err)?;
        }
        writer.finish().map_err(err)?;
        writer.into_inner().flush().map_err(|e| err(e.into()))
    }
}

fn stamp(t: Real) -> Timestamp {
    let ns = (t.max(0.0) * 1e9).round() as u64;
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

fn colour(c: [f64; 4]) -> Option<Color> {
    Some(Color {
        r: c[0],
        g: c[1],
        b: c[2],
        a: c[3],
    })
}

fn pose(p: Point, yaw: Real) -> Option<Pose> {
    let (s, c) = (yaw / 2.0).sin_cos();
    Some(Pose {
        position: Some(Vector3 {
            x: p.x,
            y: p.y,
            z: 0.0,
        }),
        orientation: Some(Quaternion {
            x: 0.0,
            y: 0.0,
            z: s,
            w: c,
        }),
    })
}

fn line(kind: line_primitive::Type, points: &[Point], rgba: [f64; 4]) -> LinePrimitive {
    LinePrimitive {
        r#type: kind as i32,
        pose: pose(Point::origin(), 0.0),
        thickness: 2.0,
        scale_invariant: true,
        points: points
            .iter()
            .map(|p| Point3 {
                x: p.x,
                y: p.y,
                z: 0.0,
            })
            .collect(),
        color: colour(rgba),
        ..LinePrimitive::default()
    }
}

fn sphere(p: Point, size: Real, rgba: [f64; 4]) -> SpherePrimitive {
    SpherePrimitive {
        pose: pose(p, 0.0),
        size: Some(Vector3 {
            x: size,
            y: size,
            z: size,
        }),
        color: colour(rgba),
    }
}

fn entity(t: Real, id: String) -> SceneEntity {
    SceneEntity {
        timestamp: Some(stamp(t)),
        frame_id: FRAME.into(),
        id,
        ..SceneEntity::default()
    }
}

/// The file name of a run's MCAP file beside its trajectory CSV:
/// `runs/<instance>-<autonomy slug>.mcap`.
pub fn mcap_name(run: &RunResult) -> String {
    format!("runs/{}-{}.mcap", run.instance, slug(&run.autonomy))
}

/// Writes `run` of `scenario` as the MCAP file `path` (see the [module docs](self)) and
/// returns true; returns false and writes nothing for a run without a trajectory (one that
/// failed before it flew, or a scenario scored from given values).
///
/// # Errors
/// [`PerformError::Export`] when the file cannot be written or a time is out of range;
/// as [`RunScene::new`].
pub fn write_mcap(path: &Path, scenario: &Scenario, run: &RunResult) -> Result<bool, PerformError> {
    let Some(log) = run.log.as_ref() else {
        return Ok(false);
    };
    let (Some(first), Some(last)) = (log.records.first(), log.records.last()) else {
        return Ok(false);
    };
    let scene = RunScene::new(scenario, run)?;
    let mut rec = Recording {
        channels: Vec::new(),
        messages: Vec::new(),
        span: (first.t, last.t),
        what: format!("run {:?} (instance {})", run.autonomy, run.instance),
    };
    trajectory(&mut rec, &log.records)?;
    world(&mut rec, scenario, run, &scene)?;
    events(&mut rec, run, &scene, marker_size(scenario))?;
    scores(&mut rec, scenario, run)?;
    rec.write(path)?;
    Ok(true)
}

/// `/vehicle/pose`, `/vehicle/state` and `/scene/trajectory`.
fn trajectory(rec: &mut Recording, records: &[LogRecord]) -> Result<(), ExportError> {
    let pose_ch = rec.channel::<PoseInFrame>("/vehicle/pose");
    let state_ch = rec.json_channel("/vehicle/state", "perform.VehicleState", STATE_SCHEMA);
    for r in records {
        let msg = PoseInFrame {
            timestamp: Some(stamp(r.t)),
            frame_id: FRAME.into(),
            pose: pose(r.position(), r.heading),
        };
        rec.push(pose_ch, r.t, &msg)?;
        let state = json!({
            "t": r.t, "x": r.x, "y": r.y, "heading_rad": r.heading,
            "heading_compass_deg": r.heading_compass_deg(), "speed": r.speed,
            "battery": r.battery, "energy_wh": r.energy_wh,
        });
        rec.push_json(state_ch, r.t, &state)?;
    }
    let t0 = rec.span.0;
    let points: Vec<Point> = records.iter().map(LogRecord::position).collect();
    let mut e = entity(t0, "trajectory".into());
    e.lines
        .push(line(line_primitive::Type::LineStrip, &points, BLUE));
    let ch = rec.channel::<SceneUpdate>("/scene/trajectory");
    rec.push(
        ch,
        t0,
        &SceneUpdate {
            deletions: Vec::new(),
            entities: vec![e],
        },
    )
}

/// The diameter of start, goal and detection markers: 1/60 of the map's larger side (0.3 m
/// in the 18 m tank), 1 m without a map.
fn marker_size(scenario: &Scenario) -> Real {
    scenario.map.as_ref().map_or(1.0, |m| {
        let g = m.geometry();
        Real::from(g.width().max(g.height())) * g.resolution() / 60.0
    })
}

/// `/scene/planned_paths`, `/scene/obstacles/*` and `/map/grid`.
fn world(
    rec: &mut Recording,
    scenario: &Scenario,
    run: &RunResult,
    scene: &RunScene,
) -> Result<(), ExportError> {
    let t0 = rec.span.0;
    let size = marker_size(scenario);
    let mut entities = Vec::new();
    for t in run.tasks.iter().filter(|t| t.planned_path.len() >= 2) {
        let pts: Vec<Point> = t
            .planned_path
            .iter()
            .map(|p| Point::new(p[0], p[1]))
            .collect();
        let mut e = entity(t0, format!("plan/{}", t.name));
        e.lines
            .push(line(line_primitive::Type::LineStrip, &pts, ORANGE));
        entities.push(e);
    }
    let mut start = entity(t0, "start".into());
    start.spheres.push(sphere(scene.start, size, GREEN));
    entities.push(start);
    for g in &scene.goals {
        let mut e = entity(t0, format!("goal/{}", g.task));
        e.spheres.push(sphere(g.point, size, RED));
        entities.push(e);
    }
    let ch = rec.channel::<SceneUpdate>("/scene/planned_paths");
    rec.push(
        ch,
        t0,
        &SceneUpdate {
            deletions: Vec::new(),
            entities,
        },
    )?;
    for (topic, obstacles, rgba, prefix) in [
        ("/scene/obstacles/known", &scene.known, GREY, "known"),
        (
            "/scene/obstacles/unknown",
            &scene.unknown,
            ORANGE,
            "unknown",
        ),
    ] {
        let entities = obstacles
            .iter()
            .enumerate()
            .map(|(k, o)| {
                let mut e = entity(t0, format!("{prefix}/{k}"));
                e.lines
                    .push(line(line_primitive::Type::LineStrip, &closed_ring(o), rgba));
                e
            })
            .collect();
        let ch = rec.channel::<SceneUpdate>(topic);
        rec.push(
            ch,
            t0,
            &SceneUpdate {
                deletions: Vec::new(),
                entities,
            },
        )?;
    }
    if let Some(map) = scenario.map.as_ref() {
        let ch = rec.channel::<Grid>("/map/grid");
        let msg = grid_message(t0, map).map_err(|reason| ExportError::Encode {
            topic: "/map/grid".into(),
            source: reason.into(),
        })?;
        rec.push(ch, t0, &msg)?;
    }
    Ok(())
}

/// The map as a Foxglove grid: two `int8` fields per cell (see the module docs).
fn grid_message(t0: Real, map: &grid::Map) -> Result<Grid, String> {
    let g = map.geometry();
    let value = |s: CellState| match s {
        CellState::Free => 0u8,
        CellState::Occupied => 100,
        CellState::Unknown => (-1i8) as u8,
    };
    let (base, inflated) = (map.base_grid().states(), map.grid().states());
    if base.len() != inflated.len() {
        return Err(format!(
            "the map's layers differ in size ({} and {} cells)",
            base.len(),
            inflated.len()
        ));
    }
    let row_stride = g
        .width()
        .checked_mul(2)
        .ok_or_else(|| format!("the map is too wide ({} cells)", g.width()))?;
    let data: Vec<u8> = base
        .iter()
        .zip(inflated)
        .flat_map(|(b, i)| [value(*b), value(*i)])
        .collect();
    let field = |name: &str, offset| PackedElementField {
        name: name.into(),
        offset,
        r#type: packed_element_field::NumericType::Int8 as i32,
    };
    Ok(Grid {
        timestamp: Some(stamp(t0)),
        frame_id: FRAME.into(),
        pose: pose(g.origin(), 0.0),
        column_count: g.width(),
        cell_size: Some(Vector2 {
            x: g.resolution(),
            y: g.resolution(),
        }),
        row_stride,
        cell_stride: 2,
        fields: vec![field("obstacle", 0), field("inflated", 1)],
        data: foxglove::bytes::Bytes::from(data),
    })
}

fn log_message(t: Real, level: log::Level, name: &str, message: String) -> Log {
    Log {
        timestamp: Some(stamp(t)),
        level: level as i32,
        message,
        name: name.into(),
        file: String::new(),
        line: 0,
    }
}

/// `/events` and `/scene/detections`.
fn events(
    rec: &mut Recording,
    run: &RunResult,
    scene: &RunScene,
    size: Real,
) -> Result<(), ExportError> {
    let log_ch = rec.channel::<Log>("/events");
    let det_ch = rec.channel::<SceneUpdate>("/scene/detections");
    let events = run.log.as_ref().map_or(&[][..], |l| &l.events[..]);
    for (k, e) in events.iter().enumerate() {
        let level = match e.kind {
            EventKind::Collision { .. } | EventKind::BatteryEmpty => log::Level::Error,
            EventKind::BatteryWarning { .. }
            | EventKind::FaultStarted { .. }
            | EventKind::FaultEnded { .. }
            | EventKind::TimeLimit => log::Level::Warning,
            _ => log::Level::Info,
        };
        let text = serde_json::to_string(e).map_err(|source| ExportError::Encode {
            topic: "/events".into(),
            source: Box::new(source),
        })?;
        rec.push(log_ch, e.t, &log_message(e.t, level, "vehicle", text))?;
        if let EventKind::ObstacleDetected { x, y, .. } = e.kind {
            let mut ent = entity(e.t, format!("detection/{k}"));
            ent.spheres.push(sphere(Point::new(x, y), size, ORANGE));
            rec.push(
                det_ch,
                e.t,
                &SceneUpdate {
                    deletions: Vec::new(),
                    entities: vec![ent],
                },
            )?;
        }
    }
    for s in &scene.searches {
        for (k, d) in s.detections.iter().enumerate() {
            let mut ent = entity(d.t, format!("search/{}/{k}", s.task));
            let p = Point::new(d.position[0], d.position[1]);
            ent.spheres.push(sphere(p, size, BLUE));
            rec.push(
                det_ch,
                d.t,
                &SceneUpdate {
                    deletions: Vec::new(),
                    entities: vec![ent],
                },
            )?;
        }
    }
    for t in &run.tasks {
        if let Some(start) = t.start_time {
            let text = format!("task {:?} ({}) started", t.name, t.kind);
            rec.push(
                log_ch,
                start,
                &log_message(start, log::Level::Info, "mission", text),
            )?;
        }
        if let Some(end) = t.end_time {
            let why = t.end.map_or("-".to_string(), |e| {
                serde_json::to_value(e).map_or(String::new(), |v| v.as_str().unwrap_or("").into())
            });
            let next = t.next_event.as_deref().unwrap_or("none");
            let text = format!("task {:?} ended: {why}; next event: {next}", t.name);
            rec.push(
                log_ch,
                end,
                &log_message(end, log::Level::Info, "mission", text),
            )?;
        }
    }
    if let Some(e) = run.error() {
        let t = rec.span.1;
        rec.push(
            log_ch,
            t,
            &log_message(t, log::Level::Error, "perform", format!("run failed: {e}")),
        )?;
    }
    Ok(())
}

/// `/scores/...`: one channel per scored item.
fn scores(rec: &mut Recording, scenario: &Scenario, run: &RunResult) -> Result<(), ExportError> {
    fn item(
        rec: &mut Recording,
        topic: String,
        name: String,
        s: &ItemScore,
        t: Real,
    ) -> Result<(), ExportError> {
        let ch = rec.json_channel(&topic, "perform.Score", SCORE_SCHEMA);
        let msg = json!({
            "item": name, "method": s.method, "lower": s.score.lower,
            "upper": s.score.upper, "crisp": s.score.crisp,
        });
        rec.push_json(ch, t, &msg)?;
        for sub in &s.subtasks {
            let topic = format!("{topic}/{}", slug(&sub.name));
            item(rec, topic, format!("{name}/{}", sub.name), sub, t)?;
        }
        Ok(())
    }
    let end = rec.span.1;
    for t in &run.tasks {
        if let Some(s) = t.scored.scoring() {
            let at = t.end_time.unwrap_or(end);
            item(
                rec,
                format!("/scores/task/{}", slug(&t.name)),
                t.name.clone(),
                s,
                at,
            )?;
        }
    }
    for o in &run.objectives {
        if let Some(s) = o.scored.scoring() {
            item(
                rec,
                format!("/scores/objective/{}", slug(&o.name)),
                o.name.clone(),
                s,
                end,
            )?;
        }
    }
    if let Some(m) = run.mission {
        let ch = rec.json_channel("/scores/mission", "perform.Score", SCORE_SCHEMA);
        let msg = json!({
            "item": scenario.mission.name(), "method": "mission", "lower": m.lower,
            "upper": m.upper, "crisp": m.crisp,
        });
        rec.push_json(ch, end, &msg)?;
    }
    Ok(())
}
