//! OMPL benchmark logs of a study (issue 17): the structure OMPL's
//! `ompl_benchmark_statistics.py` reads (its parser's line order and counts), checked
//! against the study's own results and the hand-worked lengths of `tests/study.rs`'s maps.
//! `scripts/ompl-log-check.sh` runs OMPL's script itself on such a log.

use perform::study::{OmplLogInfo, RUN_PROPERTIES, STATUS, Study, StudySpec, write_ompl_logs};
use std::path::{Path, PathBuf};

/// 1 m cells centred on the integer metres, (0, 0) to (3, 4): 8-connected A* takes 3
/// diagonals and 1 straight move.
const OCTILE: f64 = 1.0 + 3.0 * std::f64::consts::SQRT_2;

const OPEN: &str = "name = \"open\"\norigin = [-0.5, -0.5]\nwidth = 10\nheight = 10\n\
                    start = [0.0, 0.0]\ngoal = [3.0, 4.0]\n";
/// A wall across x = 5 with the goal beyond: no path.
const WALLED: &str = "name = \"walled\"\norigin = [-0.5, -0.5]\nwidth = 10\nheight = 10\n\
                      start = [0.0, 0.0]\ngoal = [8.0, 4.0]\n[[obstacles]]\nkind = \"rectangle\"\n\
                      min = [4.6, -0.5]\nmax = [5.4, 9.5]\n";

const STUDY: &str = r#"
name = "OMPL check"
seeds = 3
base_seed = 5
maps = ["open.toml", "walled.toml"]
[[planners]]
name = "astar"
label = "A* 8"
[[planners]]
name = "astar"
label = "A* 4"
params = { connectivity = 4 }
[[sweeps]]
planner = "astar"
label = "A* sweep"
x = { name = "connection_distance", values = [1.5, 10.0] }
"#;

fn setup(tag: &str) -> (PathBuf, Study) {
    let dir = std::env::temp_dir().join(format!("perform-ompl-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("open.toml"), OPEN).unwrap();
    std::fs::write(dir.join("walled.toml"), WALLED).unwrap();
    let path = dir.join("study.toml");
    let spec = StudySpec::from_toml_str(STUDY, &path).unwrap();
    (dir, Study::new(spec, &path).unwrap())
}

/// One planner entry of a log, read as OMPL's parser reads it.
struct Planner {
    name: String,
    common: Vec<String>,
    properties: Vec<String>,
    runs: Vec<Vec<String>>,
}

/// The header's numbers and the planners, read line by line in the parser's order.
fn parse(text: &str) -> (Vec<String>, Vec<Planner>) {
    let mut lines = text.lines();
    let mut next = || lines.next().expect("log ended early").to_string();
    let mut header = Vec::new();
    for _ in 0..4 {
        header.push(next());
    }
    assert_eq!(next(), "<<<|");
    loop {
        let l = next();
        if l.starts_with("|>>>") {
            break;
        }
    }
    for _ in 0..7 {
        header.push(next());
    }
    let count = |l: &str, suffix: &str| -> usize {
        assert!(l.ends_with(suffix), "{l:?} should end with {suffix:?}");
        l.split_whitespace().next().unwrap().parse().unwrap()
    };
    let planners = count(&next(), " planners");
    let mut out = Vec::new();
    for _ in 0..planners {
        let name = next();
        let n = count(&next(), " common properties");
        let common = (0..n).map(|_| next()).collect();
        let n = count(&next(), " properties for each run");
        let properties = (0..n).map(|_| next()).collect();
        let n = count(&next(), " runs");
        let runs = (0..n)
            .map(|_| {
                let l = next();
                assert!(l.ends_with("; "), "{l:?}");
                let mut v: Vec<String> = l.split("; ").map(str::to_string).collect();
                assert_eq!(v.pop().as_deref(), Some(""));
                v
            })
            .collect();
        assert_eq!(next(), ".");
        out.push(Planner {
            name,
            common,
            properties,
            runs,
        });
    }
    assert!(lines.next().is_none());
    (header, out)
}

fn info() -> OmplLogInfo {
    OmplLogInfo {
        host: "test host".into(),
        date: "2026-12-17T02:00:00.000000".into(),
        total_seconds: 1.25,
        memory_mb: 2048.0,
    }
}

#[test]
fn ompl_logs_have_one_experiment_per_map_and_the_study_runs() {
    let (dir, study) = setup("structure");
    let results = study.run().unwrap();
    let paths = write_ompl_logs(&dir.join("bench.log"), &study, &results, &info()).unwrap();
    assert_eq!(
        paths,
        [dir.join("bench-1-open.log"), dir.join("bench-2-walled.log")]
    );
    let astar_params = planners::registry::entry("astar")
        .unwrap()
        .defaults()
        .keys()
        .filter(|k| *k != "seed")
        .count();
    for (map, path) in paths.iter().enumerate() {
        let (header, planners) = parse(&std::fs::read_to_string(path).unwrap());
        let map_name = ["open", "walled"][map];
        assert_eq!(header[0], "PERFORM version 0.1.0");
        assert_eq!(header[1], format!("Experiment OMPL_check_{map_name}"));
        assert_eq!(header[2], "Running on test_host");
        assert_eq!(
            header[4..].join("\n"),
            format!(
                "5 is the random seed\n0 seconds per run\n2048 MB per run\n3 runs per planner\n\
             1.25 seconds spent to collect the data\n1 enum type\nstatus|{}",
                STATUS.join("|")
            )
        );
        // Two table rows and the sweep's two points.
        let names: Vec<&str> = planners.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "geometric_A*_8",
                "geometric_A*_4",
                "geometric_A*_sweep",
                "geometric_A*_sweep"
            ]
        );
        let cases: Vec<_> = results
            .table
            .iter()
            .filter(|c| c.map == map)
            .chain(results.sweeps[0].maps[map].lines[0].cases.iter())
            .collect();
        for (p, case) in planners.iter().zip(&cases) {
            assert_eq!(p.common.len(), astar_params, "{}", p.name);
            assert_eq!(p.properties, RUN_PROPERTIES);
            assert_eq!(p.runs.len(), 3);
            for (values, r) in p.runs.iter().zip(&case.runs) {
                assert_eq!(values.len(), RUN_PROPERTIES.len());
                assert_eq!(values[1], r.seed.to_string());
                assert_eq!(values[0], r.expansions.to_string());
                if map == 0 {
                    let length: f64 = values[2].parse().unwrap();
                    assert_eq!(length, r.length.unwrap());
                    assert_eq!(values[3], (r.waypoints.len() - 1).to_string());
                    assert_eq!((values[4].as_str(), values[5].as_str()), ("1", "6"));
                    let time: f64 = values[6].parse().unwrap();
                    assert!((time * 1e3 - r.time_ms.unwrap()).abs() < 1e-9);
                } else {
                    // The wall: A* proves there is no path - OMPL's "Infeasible".
                    assert_eq!(&values[2..], ["", "", "0", "9", ""]);
                    assert_eq!(STATUS[9], "Infeasible");
                }
            }
        }
        let seeds: Vec<&str> = planners[0].runs.iter().map(|v| v[1].as_str()).collect();
        assert_eq!(seeds, ["5", "6", "7"]);
        assert!(
            planners[1]
                .common
                .contains(&"connectivity INTEGER = 4".to_string())
        );
        assert!(
            planners[0]
                .common
                .contains(&"connectivity INTEGER = 8".to_string())
        );
        assert!(
            planners[2]
                .common
                .contains(&"connection_distance REAL = 1.5".to_string())
        );
        assert!(
            planners[3]
                .common
                .contains(&"connection_distance REAL = 10".to_string())
        );
    }
    // The hand-worked lengths on the open map: the 8- and 4-connected optima, and the
    // straight 5 m segment with a 10 m connection distance.
    let (_, open) = parse(&std::fs::read_to_string(&paths[0]).unwrap());
    let length = |p: &Planner| p.runs[0][2].parse::<f64>().unwrap();
    assert!((length(&open[0]) - OCTILE).abs() < 1e-9);
    assert!((length(&open[1]) - 7.0).abs() < 1e-9);
    assert!((length(&open[3]) - 5.0).abs() < 1e-9);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_one_map_study_writes_the_file_named() {
    let (dir, _) = setup("one");
    let path = dir.join("one.toml");
    let text = STUDY.replace("\"open.toml\", \"walled.toml\"", "\"open.toml\"");
    let study = Study::new(StudySpec::from_toml_str(&text, &path).unwrap(), &path).unwrap();
    let results = study.run().unwrap();
    let out = dir.join("one.log");
    let paths = write_ompl_logs(&out, &study, &results, &info()).unwrap();
    assert_eq!(paths, std::slice::from_ref(&out));
    let (_, planners) = parse(&std::fs::read_to_string(&out).unwrap());
    assert_eq!(planners.len(), 4);
    assert!(!Path::new(&dir.join("one-1-open.log")).exists());
    let _ = std::fs::remove_dir_all(dir);
}
