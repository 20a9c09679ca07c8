//! `run --mcap` and `run --geojson` (issue 17): the files are read back by other
//! implementations - MCAP by the `mcap` crate's reader (and poses by a protobuf wire
//! decoder written here, not by the encoder's library), GeoJSON by the `geojson` crate -
//! and checked against the run's own trajectory CSV and report.json.

mod common;

use common::{perform, repo, stderr};
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

/// Runs `run SCENARIO --fast --no-figures EXTRA --out DIR` and returns report.json.
fn run(scenario: &str, out: &Path, extra: &[&str]) -> Value {
    let s = repo(scenario);
    let mut args = vec![
        "run",
        s.to_str().unwrap(),
        "--fast",
        "--no-figures",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = perform(&args);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap()
}

/// A trajectory CSV row: t, x, y, heading_rad and the events JSON.
struct Row {
    t: f64,
    x: f64,
    y: f64,
    heading: f64,
    events: Vec<Value>,
}

fn csv_rows(path: &Path) -> Vec<Row> {
    let mut r = csv::Reader::from_path(path).unwrap();
    let h = r.headers().unwrap().clone();
    let col = |name: &str| h.iter().position(|c| c == name).unwrap();
    let (t, x, y, hd, ev) = (
        col("t"),
        col("x"),
        col("y"),
        col("heading_rad"),
        col("events"),
    );
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            let events = if rec[ev].is_empty() {
                Vec::new()
            } else {
                serde_json::from_str::<Vec<Value>>(&rec[ev]).unwrap()
            };
            Row {
                t: rec[t].parse().unwrap(),
                x: rec[x].parse().unwrap(),
                y: rec[y].parse().unwrap(),
                heading: rec[hd].parse().unwrap(),
                events,
            }
        })
        .collect()
}

// ---------------------------------------------------------------------------------------
// A minimal protobuf wire-format reader (varints, 32- and 64-bit, length-delimited).

#[derive(Debug)]
enum Wire<'a> {
    Varint(u64),
    Fixed32(u32),
    Fixed64(u64),
    Bytes(&'a [u8]),
}

fn varint(b: &[u8], i: &mut usize) -> u64 {
    let mut v = 0u64;
    for shift in (0..64).step_by(7) {
        let byte = b[*i];
        *i += 1;
        v |= u64::from(byte & 0x7f) << shift;
        if byte & 0x80 == 0 {
            break;
        }
    }
    v
}

/// The fields of one message, by field number (the last occurrence of each).
fn fields(b: &[u8]) -> BTreeMap<u64, Wire<'_>> {
    let mut out = BTreeMap::new();
    let mut i = 0;
    while i < b.len() {
        let key = varint(b, &mut i);
        let value = match key & 7 {
            0 => Wire::Varint(varint(b, &mut i)),
            1 => {
                let v = u64::from_le_bytes(b[i..i + 8].try_into().unwrap());
                i += 8;
                Wire::Fixed64(v)
            }
            5 => {
                let v = u32::from_le_bytes(b[i..i + 4].try_into().unwrap());
                i += 4;
                Wire::Fixed32(v)
            }
            2 => {
                let n = varint(b, &mut i) as usize;
                i += n;
                Wire::Bytes(&b[i - n..i])
            }
            w => panic!("unexpected wire type {w}"),
        };
        out.insert(key >> 3, value);
    }
    out
}

fn double(m: &BTreeMap<u64, Wire<'_>>, n: u64) -> f64 {
    match m.get(&n) {
        None => 0.0, // proto3 leaves zeros out
        Some(Wire::Fixed64(v)) => f64::from_bits(*v),
        Some(w) => panic!("field {n}: {w:?}"),
    }
}

fn uint(m: &BTreeMap<u64, Wire<'_>>, n: u64) -> u64 {
    match m.get(&n) {
        None => 0,
        Some(Wire::Varint(v)) => *v,
        Some(Wire::Fixed32(v)) => u64::from(*v),
        Some(w) => panic!("field {n}: {w:?}"),
    }
}

fn sub<'a>(m: &BTreeMap<u64, Wire<'a>>, n: u64) -> BTreeMap<u64, Wire<'a>> {
    match m.get(&n) {
        None => BTreeMap::new(),
        Some(Wire::Bytes(b)) => fields(b),
        Some(w) => panic!("field {n}: {w:?}"),
    }
}

/// foxglove.PoseInFrame: (timestamp s, x, y, yaw) - field numbers from foxglove's
/// PoseInFrame.proto (timestamp 1, frame_id 2, pose 3; Pose: position 1, orientation 2).
fn decode_pose(b: &[u8]) -> (f64, String, f64, f64, f64) {
    let m = fields(b);
    let ts = sub(&m, 1);
    let t = uint(&ts, 1) as f64 + uint(&ts, 2) as f64 * 1e-9;
    let frame = match m.get(&2) {
        Some(Wire::Bytes(s)) => String::from_utf8(s.to_vec()).unwrap(),
        _ => String::new(),
    };
    let pose = sub(&m, 3);
    let (p, q) = (sub(&pose, 1), sub(&pose, 2));
    let yaw = 2.0 * double(&q, 3).atan2(double(&q, 4));
    assert_eq!(
        (double(&q, 1), double(&q, 2), double(&p, 3)),
        (0.0, 0.0, 0.0)
    );
    (t, frame, double(&p, 1), double(&p, 2), yaw)
}

// ---------------------------------------------------------------------------------------

/// What one MCAP file holds, read with the mcap crate.
struct Read {
    /// topic -> (schema name, schema encoding, message encoding, message count).
    channels: BTreeMap<String, (String, String, String, u64)>,
    start: u64,
    end: u64,
    /// Every message in file order: (topic, log time, data).
    messages: Vec<(String, u64, Vec<u8>)>,
}

fn read_mcap(path: &Path) -> Read {
    let buf = std::fs::read(path).unwrap();
    let summary = mcap::read::Summary::read(&buf).unwrap().expect("a summary");
    let stats = summary.stats.expect("statistics");
    let mut channels = BTreeMap::new();
    for (id, c) in &summary.channels {
        let s = c.schema.as_ref().expect("every channel has a schema");
        assert!(!s.data.is_empty(), "{}: empty schema", c.topic);
        let count = stats.channel_message_counts.get(id).copied().unwrap_or(0);
        let old = channels.insert(
            c.topic.clone(),
            (
                s.name.clone(),
                s.encoding.clone(),
                c.message_encoding.clone(),
                count,
            ),
        );
        assert!(old.is_none(), "topic {} twice", c.topic);
    }
    let messages: Vec<(String, u64, Vec<u8>)> = mcap::MessageStream::new(&buf)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            (m.channel.topic.clone(), m.log_time, m.data.into_owned())
        })
        .collect();
    assert_eq!(messages.len() as u64, stats.message_count);
    Read {
        channels,
        start: stats.message_start_time,
        end: stats.message_end_time,
        messages,
    }
}

/// The documented topic slug: lowercase letters and digits, every other run of
/// characters one dash, no dash at either end.
fn slug(name: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    out.trim_matches('-').to_string()
}

fn ns(t: f64) -> u64 {
    (t * 1e9).round() as u64
}

/// Checks one run's MCAP file against its CSV and report entry; returns what it read.
fn check_run(dir: &Path, run: &Value) -> Read {
    let csv = run["trajectory_csv"].as_str().unwrap();
    let rows = csv_rows(&dir.join(csv));
    let file = dir.join(csv.replace(".csv", ".mcap"));
    let read = read_mcap(&file);
    let fg = |name: &str| (format!("foxglove.{name}"), "protobuf".to_string());
    let js = |name: &str| (format!("perform.{name}"), "jsonschema".to_string());
    let mut expected: BTreeMap<String, ((String, String), String)> = [
        ("/vehicle/pose", fg("PoseInFrame"), "protobuf"),
        ("/vehicle/state", js("VehicleState"), "json"),
        ("/scene/trajectory", fg("SceneUpdate"), "protobuf"),
        ("/scene/planned_paths", fg("SceneUpdate"), "protobuf"),
        ("/scene/obstacles/known", fg("SceneUpdate"), "protobuf"),
        ("/scene/obstacles/unknown", fg("SceneUpdate"), "protobuf"),
        ("/scene/detections", fg("SceneUpdate"), "protobuf"),
        ("/map/grid", fg("Grid"), "protobuf"),
        ("/events", fg("Log"), "protobuf"),
        ("/scores/mission", js("Score"), "json"),
    ]
    .into_iter()
    .map(|(t, s, e)| (t.to_string(), (s, e.to_string())))
    .collect();
    for (list, kind) in [("tasks", "task"), ("objectives", "objective")] {
        for t in run[list].as_array().unwrap() {
            if !t["score"].is_null() {
                let topic = format!("/scores/{kind}/{}", slug(t["name"].as_str().unwrap()));
                expected.insert(topic, (js("Score"), "json".into()));
            }
        }
    }
    let got: BTreeMap<String, ((String, String), String)> = read
        .channels
        .iter()
        .map(|(t, (n, se, me, _))| (t.clone(), ((n.clone(), se.clone()), me.clone())))
        .collect();
    assert_eq!(got, expected, "{}", file.display());
    let count = |topic: &str| read.channels[topic].3;
    let n = rows.len() as u64;
    assert!(n > 10);
    assert_eq!(count("/vehicle/pose"), n);
    assert_eq!(count("/vehicle/state"), n);
    for one in [
        "/scene/trajectory",
        "/scene/planned_paths",
        "/map/grid",
        "/scores/mission",
    ] {
        assert_eq!(count(one), 1, "{one}");
    }
    // Events: the simulation's (from the CSV's events column), plus a start and an end
    // line per flown task.
    let sim_events: Vec<&Value> = rows.iter().flat_map(|r| &r.events).collect();
    let flown = run["tasks"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|t| t["end_time"].is_number())
        .count() as u64;
    assert_eq!(count("/events"), sim_events.len() as u64 + 2 * flown);
    let detections = sim_events
        .iter()
        .filter(|e| e["kind"] == "obstacle_detected")
        .count() as u64;
    assert_eq!(count("/scene/detections"), detections);
    // The time range is the trajectory's, and log times never decrease.
    assert_eq!(read.start, ns(rows[0].t));
    assert_eq!(read.end, ns(rows[rows.len() - 1].t));
    assert!(read.messages.windows(2).all(|w| w[0].1 <= w[1].1));
    // A pose in the middle against its CSV row, to the bit.
    let poses: Vec<&(String, u64, Vec<u8>)> = read
        .messages
        .iter()
        .filter(|m| m.0 == "/vehicle/pose")
        .collect();
    let k = rows.len() / 2;
    let (t, frame, x, y, yaw) = decode_pose(&poses[k].2);
    assert_eq!(frame, "world");
    assert_eq!((x, y), (rows[k].x, rows[k].y));
    assert!(
        (yaw - rows[k].heading).abs() < 1e-12,
        "{yaw} {}",
        rows[k].heading
    );
    assert!((t - rows[k].t).abs() < 1e-9);
    assert_eq!(poses[k].1, ns(rows[k].t));
    read
}

/// The foxglove.Grid message: (column count, cell size, data) - Grid.proto's fields 4
/// (column_count, fixed32), 5 (cell_size, Vector2) and 9 (data).
fn decode_grid(b: &[u8]) -> (u64, f64, Vec<u8>) {
    let m = fields(b);
    let size = sub(&m, 5);
    let data = match m.get(&9) {
        Some(Wire::Bytes(d)) => d.to_vec(),
        _ => Vec::new(),
    };
    (uint(&m, 4), double(&size, 1), data)
}

#[test]
fn mcap_per_run_reads_back_with_the_runs_samples_and_times() {
    let dir = common::temp_dir("export-mcap");
    // Case I: one known obstacle, no detections.
    let report = run("fixtures/case-study-1.toml", &dir.join("cs1"), &["--mcap"]);
    let runs = report["runs"].as_array().unwrap();
    assert!(runs.len() >= 2);
    for r in runs {
        let read = check_run(&dir.join("cs1"), r);
        assert_eq!(read.channels["/scene/detections"].3, 0);
        // The 18 m x 12 m tank at 0.1 m: 180 x 120 cells, two int8 fields each. The
        // obstacle x 8.5-9.5, y 3.31-8.69 holds the centres of 10 x 54 cells.
        let grid = read.messages.iter().find(|m| m.0 == "/map/grid").unwrap();
        let (columns, cell, data) = decode_grid(&grid.2);
        assert_eq!((columns, cell), (180, 0.1));
        assert_eq!(data.len(), 180 * 120 * 2);
        let obstacle = data.iter().step_by(2).filter(|&&v| v == 100).count();
        assert_eq!(obstacle, 540);
        let inflated = data
            .iter()
            .skip(1)
            .step_by(2)
            .filter(|&&v| v == 100)
            .count();
        assert!(inflated > obstacle);
        assert!(
            data.chunks(2)
                .all(|c| (c[0] == 0 || c[1] == 100) && [0, 100].contains(&c[0]))
        );
    }
    // Case II: two unknown obstacles, found by the lidar.
    let report = run("fixtures/case-study-2.toml", &dir.join("cs2"), &["--mcap"]);
    for r in report["runs"].as_array().unwrap() {
        let read = check_run(&dir.join("cs2"), r);
        assert!(read.channels["/scene/detections"].3 >= 2);
        let score = read
            .messages
            .iter()
            .find(|m| m.0 == "/scores/mission")
            .unwrap();
        let v: Value = serde_json::from_slice(&score.2).unwrap();
        assert_eq!(v["crisp"], r["mission"]["crisp"]);
        assert_eq!(v["lower"], r["mission"]["lower"]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Case II's `[origin]` (fixtures/case-study-2.toml).
const ORIGIN: (f64, f64) = (43.1361, -70.9395);

fn position(p: &geojson::Position) -> (f64, f64) {
    assert_eq!(p.len(), 2, "[lon, lat] without altitude");
    (p[0], p[1])
}

#[test]
fn geojson_reads_back_with_an_independent_parser_and_maps_back_to_the_frame() {
    use geojson::{GeoJson, GeometryValue};
    let dir = common::temp_dir("export-geojson");
    let out = dir.join("cs2");
    let report = run("fixtures/case-study-2.toml", &out, &["--geojson"]);
    let text = std::fs::read_to_string(out.join("runs.geojson")).unwrap();
    let GeoJson::FeatureCollection(fc) = text.parse::<GeoJson>().unwrap() else {
        panic!("not a FeatureCollection");
    };
    let runs = report["runs"].as_array().unwrap();
    let prop = |f: &geojson::Feature, k: &str| f.properties.as_ref().unwrap()[k].clone();
    let mut kinds: BTreeMap<String, usize> = BTreeMap::new();
    for f in &fc.features {
        *kinds
            .entry(prop(f, "kind").as_str().unwrap().into())
            .or_default() += 1;
    }
    // Two autonomies, one transit each (one planned path each), the two unknown obstacles,
    // one start and one goal.
    let expected: BTreeMap<String, usize> = [
        ("trajectory", 2),
        ("planned_path", 2),
        ("obstacle", 2),
        ("start", 1),
        ("goal", 1),
    ]
    .into_iter()
    .map(|(k, n)| (k.to_string(), n))
    .collect();
    assert_eq!(kinds, expected);
    assert_eq!(runs.len(), 2);
    let frame =
        grid::geo::GeoFrame::new(ORIGIN.0, ORIGIN.1, grid::geo::Projection::Tangent).unwrap();
    let e2 = 1.0 / 298.257_223_563 * (2.0 - 1.0 / 298.257_223_563);
    let w = 1.0 - e2 * ORIGIN.0.to_radians().sin().powi(2);
    // Metres per radian of latitude and of longitude at the origin (meridian and prime
    // vertical radii of curvature): the first-order map of a few metres, good to s^2 / R.
    let (rho, nu_cos) = (
        6_378_137.0 * (1.0 - e2) / w.powf(1.5),
        6_378_137.0 / w.sqrt() * ORIGIN.0.to_radians().cos(),
    );
    let first_order = |lon: f64, lat: f64| {
        (
            (lon - ORIGIN.1).to_radians() * nu_cos,
            (lat - ORIGIN.0).to_radians() * rho,
        )
    };
    for f in &fc.features {
        let geometry = &f.geometry.as_ref().unwrap().value;
        let kind = prop(f, "kind");
        match (kind.as_str().unwrap(), geometry) {
            ("trajectory", GeometryValue::LineString { coordinates }) => {
                let run = runs
                    .iter()
                    .find(|r| r["autonomy"] == prop(f, "autonomy"))
                    .unwrap();
                assert_eq!(prop(f, "instance"), 0);
                assert_eq!(prop(f, "status"), "ok");
                for (k, end) in [("score_crisp", "crisp"), ("score_lower", "lower")] {
                    assert_eq!(prop(f, k), run["mission"][end], "{k}");
                }
                let rows = csv_rows(&out.join(run["trajectory_csv"].as_str().unwrap()));
                assert_eq!(coordinates.len(), rows.len());
                for k in [0, rows.len() / 3, rows.len() - 1] {
                    let (lon, lat) = position(&coordinates[k]);
                    let p = frame.to_local(lat, lon).unwrap();
                    let err = (p.x - rows[k].x).hypot(p.y - rows[k].y);
                    assert!(err < 1e-6, "vertex {k}: {err} m");
                    let (x, y) = first_order(lon, lat);
                    assert!((x - rows[k].x).hypot(y - rows[k].y) < 1e-3);
                }
            }
            ("planned_path", GeometryValue::LineString { coordinates }) => {
                let run = runs
                    .iter()
                    .find(|r| r["autonomy"] == prop(f, "autonomy"))
                    .unwrap();
                let task = &run["tasks"][0];
                assert_eq!(prop(f, "task"), task["name"]);
                assert_eq!(prop(f, "task_kind"), "transit");
                assert_eq!(prop(f, "score_upper"), task["score"]["upper"]);
                let plan = task["planned_path"].as_array().unwrap();
                assert_eq!(coordinates.len(), plan.len());
                let (lon, lat) = position(&coordinates[1]);
                let p = frame.to_local(lat, lon).unwrap();
                let (x, y) = (plan[1][0].as_f64().unwrap(), plan[1][1].as_f64().unwrap());
                assert!((p.x - x).hypot(p.y - y) < 1e-6);
            }
            ("obstacle", GeometryValue::Polygon { coordinates }) => {
                assert_eq!(prop(f, "known"), false);
                assert_eq!(prop(f, "shape"), "rectangle");
                let ring: Vec<(f64, f64)> = coordinates[0].iter().map(position).collect();
                assert_eq!(ring.len(), 5);
                assert_eq!(ring[0], ring[4], "closed");
                // RFC 7946: exterior rings counter-clockwise (positive shoelace area in
                // longitude-latitude).
                let area: f64 = ring
                    .windows(2)
                    .map(|w| w[0].0 * w[1].1 - w[1].0 * w[0].1)
                    .sum();
                assert!(area > 0.0);
                // Obstacle A spans x 6.9-7.9, y 2.5-7.03; B x 10.1-11.1, y 4.97-9.5.
                let corners: Vec<(f64, f64)> = ring
                    .iter()
                    .map(|&(lon, lat)| first_order(lon, lat))
                    .collect();
                let near = |x: f64, y: f64| corners.iter().any(|c| (c.0 - x).hypot(c.1 - y) < 1e-3);
                assert!(
                    (near(6.9, 2.5) && near(7.9, 7.03)) || (near(10.1, 4.97) && near(11.1, 9.5)),
                    "{corners:?}"
                );
            }
            ("start", GeometryValue::Point { coordinates }) => {
                let (lon, lat) = position(coordinates);
                let (x, y) = first_order(lon, lat);
                assert!((x - 1.5).hypot(y - 6.0) < 1e-3, "start ({x}, {y})");
            }
            ("goal", GeometryValue::Point { coordinates }) => {
                assert_eq!(prop(f, "task"), "transit");
                let (lon, lat) = position(coordinates);
                let (x, y) = first_order(lon, lat);
                assert!((x - 16.5).hypot(y - 6.0) < 1e-3, "goal ({x}, {y})");
            }
            (k, g) => panic!("{k}: unexpected geometry {g:?}"),
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn geojson_without_an_origin_is_refused_before_running() {
    let dir = common::temp_dir("export-geojson-no-origin");
    let out = dir.join("out");
    let s = repo("fixtures/case-study-1.toml");
    let o = perform(&[
        "run",
        s.to_str().unwrap(),
        "--fast",
        "--geojson",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("add [origin] with lat and lon"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}
