//! The fuzz targets' bodies: one function per parser and per evaluator, each taking
//! arbitrary bytes and returning normally whatever they hold. The libFuzzer binaries in
//! `fuzz/` call them, and `tests/corpus.rs` replays the committed corpus
//! (`fuzz/corpus/<target>/`) through them on every `cargo test`, so an input that once
//! crashed stays a regression case.
//!
//! Each function returns whether the input was accepted (useful for seeds, which must be),
//! and panics only on a defect: an error is a normal answer for bad input. The inputs
//! are read under [`FUZZ_LIMITS`], tighter than the defaults so that a run stays within a
//! 2 GiB memory cap and well under a second an input.

use grid::{Limits, Point};
use std::path::Path;

/// The limits every target reads under: the defaults with the grids, nodes and samples cut
/// so that any accepted input is fast and small.
pub const FUZZ_LIMITS: Limits = Limits {
    max_cells: 1 << 20,
    max_memory: 256 << 20,
    max_nodes: 10_000,
    max_neighbors: 100,
    max_iterations: 100_000,
    max_steps: 256,
    max_samples: 100_000,
    max_file_bytes: 1 << 20,
    max_tasks: 1_000,
    max_obstacles: 1_000,
};

/// A target: arbitrary bytes in, whether they were accepted out.
pub type Target = fn(&[u8]) -> bool;

/// The targets, by name: the folder of each one's corpus under `fuzz/corpus/`.
pub const TARGETS: [(&str, Target); 8] = [
    ("fis", fis),
    ("scenario", scenario),
    ("map_toml", map_toml),
    ("movingai", movingai),
    ("ros_map", ros_map),
    ("csv_log", csv_log),
    ("alog", alog),
    ("ros2_bag", ros2_bag),
];

fn text(data: &[u8]) -> std::borrow::Cow<'_, str> {
    String::from_utf8_lossy(data)
}

/// A FIS file (TOML) parsed, then evaluated at each input's domain ends, middle and
/// outside its domain, and at non-finite values.
pub fn fis(data: &[u8]) -> bool {
    let Ok(system) = it2fuzzy::System::from_toml_str(&text(data), "fuzz.toml") else {
        return false;
    };
    let domains: Vec<[f64; 2]> = system.inputs().iter().map(|v| v.domain()).collect();
    let probes = |pick: &dyn Fn([f64; 2]) -> f64| domains.iter().map(|&d| pick(d)).collect();
    let cases: [Vec<f64>; 6] = [
        probes(&|d| d[0]),
        probes(&|d| d[1]),
        probes(&|d| 0.5 * d[0] + 0.5 * d[1]),
        probes(&|d| d[1] + (d[1] - d[0]) + 1.0),
        probes(&|_| f64::NAN),
        probes(&|_| f64::INFINITY),
    ];
    for inputs in &cases {
        if let Ok(e) = system.evaluate(inputs) {
            for c in e.outputs().iter().flatten() {
                assert!(
                    c.crisp.is_finite() && c.lower.is_finite() && c.upper.is_finite(),
                    "non-finite output {c:?} at {inputs:?}"
                );
            }
        }
    }
    true
}

/// A scenario (TOML) parsed and built, then its nominal instance drawn. It is read as if
/// it were in `fixtures/`, so a seed's relative paths (FIS files, maps) resolve.
pub fn scenario(data: &[u8]) -> bool {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/fuzz.toml"
    ));
    let Ok(s) = perform::Scenario::from_toml_str(&text(data), path) else {
        return false;
    };
    perform::instance::Instance::nominal(&s).is_ok()
}

/// A map file (TOML) parsed and built.
pub fn map_toml(data: &[u8]) -> bool {
    grid::Map::from_toml_str_with(&text(data), "fuzz.toml", &FUZZ_LIMITS).is_ok()
}

/// A Moving AI `.map` parsed, and a `.scen` file from the same bytes.
pub fn movingai(data: &[u8]) -> bool {
    let t = text(data);
    let _ = grid::movingai::parse_scenarios(&t);
    grid::movingai::parse_map_limited(&t, "fuzz.map", Point::new(0.0, 0.0), 1.0, &FUZZ_LIMITS)
        .is_ok()
}

/// A ROS `map.yaml` and its image: the bytes before the first NUL are the yaml, the rest
/// the PGM or PNG image.
pub fn ros_map(data: &[u8]) -> bool {
    let split = data.iter().position(|&b| b == 0).unwrap_or(data.len());
    let (yaml, image) = (&data[..split], data.get(split + 1..).unwrap_or(&[]));
    let Ok(meta) = grid::ros::parse_yaml(&text(yaml), "fuzz.yaml", Path::new(".")) else {
        return false;
    };
    grid::ros::from_image_bytes_with(image, &meta, &FUZZ_LIMITS).is_ok()
}

/// A vehicle-sim CSV log read, then made a track.
pub fn csv_log(data: &[u8]) -> bool {
    let Ok(log) = vehicle_sim::TrajectoryLog::read_csv_with(data, &FUZZ_LIMITS) else {
        return false;
    };
    log.records.is_empty() || perform::track_from_log(&log).is_ok()
}

/// A MOOS-IvP `.alog` parsed, then made a track.
pub fn alog(data: &[u8]) -> bool {
    let Ok(log) = perform::alog::Alog::parse(&text(data), "fuzz.alog") else {
        return false;
    };
    log.track(&perform::alog::AlogTrackOptions::default())
        .is_ok()
}

/// An MCAP file (a ROS 2 bag) read as a track: the default topic, or where the bag has
/// several candidates, the first one the error lists.
pub fn ros2_bag(data: &[u8]) -> bool {
    use perform::formats::FormatError;
    use perform::formats::ros2::{BagOptions, read_mcap};
    let path = Path::new("fuzz.mcap");
    match read_mcap(data, path, &BagOptions::default(), &FUZZ_LIMITS) {
        Ok(read) => !read.track.is_empty(),
        Err(FormatError::AmbiguousTopic { topics, .. }) => {
            let Some(first) = topics.0.first() else {
                return false;
            };
            let options = BagOptions {
                topic: Some(first.name.clone()),
                log_time: false,
            };
            read_mcap(data, path, &options, &FUZZ_LIMITS).is_ok()
        }
        Err(_) => false,
    }
}
