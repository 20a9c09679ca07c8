//! Our side of the OMPL comparison (`bench/ompl_compare.py` runs it): RRT, RRT-Connect and
//! PRM time to first solution on the benchmark grids, 20 seeds each, with the path length
//! before and after greedy shortcutting; writes the problems (occupancy, start, goal, range)
//! and our results (times, lengths, shortcut paths) as JSON for the OMPL side.
//!
//! `cargo run --release -p planners --example sampling_compare -- OUT.json [SEEDS]`
//!
//! With `--shortcut PATHS.json OUT.json` it instead shortcuts other planners' paths (OMPL's,
//! as `{"case name": {"planner": [[[x, y], ...], ...]}}`) with exactly our shortcut and our
//! exact grid checker, and writes their lengths in the same shape: the same shortcutting
//! for both sides.
#![allow(clippy::print_stdout, clippy::print_stderr)]

use grid::{Map, OccupancyGrid, Point, Real};
use planners::sampling::{Prm, PrmParams, Rrt, RrtConnect, RrtConnectParams, RrtParams};
use planners::{Planner, Problem, path};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

struct Case {
    name: &'static str,
    grid: OccupancyGrid,
    start: Point,
    goal: Point,
}

fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

fn cases() -> Vec<Case> {
    let root = fixtures();
    let mut cases = Vec::new();
    let asv = grid::movingai::load_map_placed(
        root.join("data/synthetic/asv_rect_50x100.map"),
        Point::new(-0.5, -0.5),
        1.0,
    )
    .expect("asv map");
    cases.push(Case {
        name: "asv_rect_50x100",
        grid: asv,
        start: Point::new(0.0, 0.0),
        goal: Point::new(49.0, 99.0),
    });
    let arena = grid::movingai::load_map(root.join("data/movingai/arena2.map")).expect("arena2");
    let scen =
        grid::movingai::load_scenarios(root.join("data/movingai/arena2.map.scen")).expect("scen");
    // The longest scenario of the file.
    let longest = scen
        .iter()
        .max_by(|a, b| a.optimal_length.total_cmp(&b.optimal_length))
        .expect("scenarios");
    let g = *arena.geometry();
    cases.push(Case {
        name: "arena2",
        start: g.cell_center(longest.start),
        goal: g.cell_center(longest.goal),
        grid: arena,
    });
    for (name, file) in [
        ("ch2-two-obstacles", "maps/ch2-two-obstacles.toml"),
        ("ch2-u-shape", "maps/ch2-u-shape.toml"),
        ("ch2-three-obstacles", "maps/ch2-three-obstacles.toml"),
    ] {
        let map = Map::load(root.join(file)).expect("ch2 map");
        cases.push(Case {
            name,
            start: map.start().unwrap(),
            goal: map.goal().unwrap(),
            grid: map.grid().clone(),
        });
    }
    cases
}

/// OMPL's default range for RRT and RRT-Connect: a fifth of the space's diagonal.
fn default_range(grid: &OccupancyGrid) -> Real {
    let (lo, hi) = grid.geometry().bounds();
    0.2 * (hi - lo).norm()
}

fn planner(name: &str, seed: u64, range: Real) -> Box<dyn Planner> {
    match name {
        "rrt" => Box::new(
            Rrt::new(RrtParams {
                seed,
                connection_distance: range,
                iterations: 1_000_000,
                goal_bias: 0.05,
                record_explored: false,
            })
            .unwrap(),
        ),
        "rrt-connect" => Box::new(
            RrtConnect::new(RrtConnectParams {
                seed,
                connection_distance: range,
                iterations: 1_000_000,
                record_explored: false,
            })
            .unwrap(),
        ),
        // OMPL's PRM: try the 10 nearest neighbours, no distance limit, stop at the first
        // solution - but from a roadmap of at least PRM_MIN_NODES nodes, as OMPL's first
        // solutions come from roadmaps well past the first connection (its solution check
        // polls every millisecond while the roadmap grows; see bench/ompl_compare.py).
        _ => Box::new(
            Prm::new(PrmParams {
                seed,
                nodes: 1_000_000,
                connection_distance: 1e9,
                max_neighbors: 10,
                nearest_only: true,
                stop_at_first_solution: true,
                min_nodes: PRM_MIN_NODES,
                ..PrmParams::default()
            })
            .unwrap(),
        ),
    }
}

/// The least PRM roadmap size before a solution is returned (`PrmParams::min_nodes`).
const PRM_MIN_NODES: u64 = 100;

fn median(mut v: Vec<Real>) -> Real {
    v.sort_by(Real::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Shortcuts the paths of `paths_json` on the cases' grids; see the module docs.
fn shortcut_others(paths_json: &str, out: &str) {
    let text = std::fs::read_to_string(paths_json).expect("read the paths");
    let value: serde_json::Value = serde_json::from_str(&text).expect("paths JSON");
    let cases = cases();
    let mut result = serde_json::Map::new();
    for (case_name, planners) in value.as_object().expect("object of cases") {
        let case = cases
            .iter()
            .find(|c| c.name == case_name)
            .expect("known case");
        let mut per = serde_json::Map::new();
        for (planner, runs) in planners.as_object().expect("object of planners") {
            let lengths: Vec<serde_json::Value> = runs
                .as_array()
                .expect("list of paths")
                .iter()
                .map(|run| {
                    let w: Vec<Point> = run
                        .as_array()
                        .expect("path")
                        .iter()
                        .map(|p| Point::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap()))
                        .collect();
                    serde_json::Value::from(planners::path_length(&path::shortcut_path(
                        &w, &case.grid,
                    )))
                })
                .collect();
            per.insert(planner.clone(), serde_json::Value::Array(lengths));
        }
        result.insert(case_name.clone(), serde_json::Value::Object(per));
    }
    std::fs::write(out, serde_json::Value::Object(result).to_string()).expect("write the lengths");
}

fn main() {
    let mut args = std::env::args().skip(1);
    if std::env::args().nth(1).as_deref() == Some("--shortcut") {
        let paths = std::env::args().nth(2).expect("PATHS.json");
        let out = std::env::args().nth(3).expect("OUT.json");
        shortcut_others(&paths, &out);
        return;
    }
    let out = args
        .next()
        .unwrap_or_else(|| "target/sampling_compare.json".into());
    let seeds: u64 = args.next().map_or(20, |s| s.parse().expect("seed count"));
    let mut json = String::from("{\"cases\": [\n");
    let cases = cases();
    println!(
        "{:<20} {:<12} {:>10} {:>10} {:>10}  reproducible",
        "map", "planner", "ms (med)", "length", "shortcut"
    );
    for (ci, case) in cases.iter().enumerate() {
        let g = case.grid.geometry();
        let range = default_range(&case.grid);
        let problem = Problem::new(&case.grid, case.start, case.goal);
        let rows: Vec<String> = (0..g.height())
            .map(|y| {
                (0..g.width())
                    .map(|x| {
                        if case.grid.is_free(grid::Cell::new(x as i32, y as i32)) {
                            '1'
                        } else {
                            '0'
                        }
                    })
                    .collect()
            })
            .collect();
        write!(
            json,
            "{{\"name\": \"{}\", \"width\": {}, \"height\": {}, \"origin\": [{}, {}], \"resolution\": {}, \"start\": [{}, {}], \"goal\": [{}, {}], \"range\": {}, \"rows\": [{}], \"ours\": {{",
            case.name, g.width(), g.height(), g.origin().x, g.origin().y, g.resolution(),
            case.start.x, case.start.y, case.goal.x, case.goal.y, range,
            rows.iter().map(|r| format!("\"{r}\"")).collect::<Vec<_>>().join(", ")
        )
        .unwrap();
        for (pi, name) in ["rrt", "rrt-connect", "prm"].iter().enumerate() {
            let (mut times, mut lengths, mut shortcut) = (Vec::new(), Vec::new(), Vec::new());
            let mut nodes = Vec::new();
            let mut short_paths = Vec::new();
            let mut reproducible = true;
            for seed in 0..seeds {
                let p = planner(name, seed, range);
                // Best of three runs: the machine is shared.
                let mut best = Real::INFINITY;
                let mut plan = None;
                for _ in 0..3 {
                    let t = Instant::now();
                    let result = p.plan(&problem).expect("solves");
                    best = best.min(t.elapsed().as_secs_f64() * 1e3);
                    if let Some(prev) = &plan {
                        reproducible &= *prev == result.waypoints;
                    }
                    if plan.is_none() {
                        // Roadmap nodes for PRM (tree nodes less the roots for the RRTs).
                        nodes.push(result.stats.expansions as Real);
                    }
                    plan = Some(result.waypoints);
                }
                let w = plan.unwrap();
                assert!(
                    w.windows(2).all(|s| case.grid.segment_free(s[0], s[1])),
                    "free path"
                );
                let short = path::shortcut_path(&w, &case.grid);
                times.push(best);
                lengths.push(planners::path_length(&w));
                shortcut.push(planners::path_length(&short));
                short_paths.push(format!(
                    "[{}]",
                    short
                        .iter()
                        .map(|q| format!("[{}, {}]", q.x, q.y))
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
            }
            println!(
                "{:<20} {:<12} {:>10.3} {:>10.2} {:>10.2}  {}",
                case.name,
                name,
                median(times.clone()),
                median(lengths.clone()),
                median(shortcut.clone()),
                reproducible
            );
            let list = |v: &[Real]| {
                v.iter()
                    .map(|x| format!("{x}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            write!(
                json,
                "{}\"{}\": {{\"ms\": [{}], \"length\": [{}], \"shortcut\": [{}], \"nodes\": [{}], \"paths\": [{}], \"reproducible\": {}}}",
                if pi > 0 { ", " } else { "" }, name, list(&times), list(&lengths), list(&shortcut), list(&nodes), short_paths.join(", "), reproducible
            )
            .unwrap();
        }
        json.push_str(if ci + 1 < cases.len() {
            "}},\n"
        } else {
            "}}\n"
        });
    }
    json.push_str("]}\n");
    std::fs::write(&out, json).expect("write the JSON");
    eprintln!("wrote {out}");
}
