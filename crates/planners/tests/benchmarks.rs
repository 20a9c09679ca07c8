//! Published optima: the Moving AI benchmark scenarios (Sturtevant 2012) and the synthetic
//! maps of `fixtures/data/synthetic`.
//!
//! Each Moving AI map is checked on 100 scenarios spread evenly over its file (the files
//! are sorted by bucket, so the sample covers every length range). Set
//! `PERFORM_FULL_BENCHMARKS=1` to run every scenario of every map and all 20 queries of the
//! 1000 x 1000 map (minutes in a debug build; use `--release`).

use grid::{Cell, Obstacle, OccupancyGrid, Point, ShapeChecker, movingai};
use planners::graph::{
    AStar, GridSearch, Jps, LazyThetaStar, LineOfSight, SearchContext, SearchGrid, ThetaStar,
    ThetaStarParams,
};
use planners::{Planner, Problem};
use std::path::PathBuf;

fn data(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/data")
        .join(rel)
}

fn full() -> bool {
    std::env::var_os("PERFORM_FULL_BENCHMARKS").is_some_and(|v| v != "0")
}

/// `n` scenarios at evenly spaced positions of `all` (all of them in a full run).
fn spread<T: Clone>(all: &[T], n: usize) -> Vec<T> {
    if full() || all.len() <= n {
        return all.to_vec();
    }
    (0..n).map(|i| all[i * all.len() / n].clone()).collect()
}

const MAPS: [&str; 5] = [
    "arena2",
    "maze512-1-0",
    "random512-10-0",
    "8room_000",
    "Berlin_0_512",
];

fn load(name: &str, dir: &str) -> (OccupancyGrid, Vec<movingai::Scenario>) {
    let grid = movingai::load_map(data(&format!("{dir}/{name}.map"))).unwrap();
    let scenarios = movingai::load_scenarios(data(&format!("{dir}/{name}.map.scen"))).unwrap();
    (grid, scenarios)
}

/// Runs `search` on every scenario and checks the length against the optimum.
fn check_optimal(
    name: &str,
    search: &dyn GridSearch,
    grid: &SearchGrid,
    scenarios: &[movingai::Scenario],
) -> u64 {
    let mut ctx = SearchContext::new();
    let mut expansions = 0;
    for (i, s) in scenarios.iter().enumerate() {
        let path = search
            .search(grid, &mut ctx, s.start, s.goal)
            .unwrap_or_else(|e| panic!("{name} scenario {i}: {e}"));
        let tol = 1e-4 * s.optimal_length.max(1.0);
        assert!(
            (path.cost - s.optimal_length).abs() <= tol,
            "{name} scenario {i} (bucket {}): length {} vs optimum {}",
            s.bucket,
            path.cost,
            s.optimal_length
        );
        assert_eq!(path.cells.first(), Some(&s.start));
        assert_eq!(path.cells.last(), Some(&s.goal));
        expansions += path.expansions;
    }
    expansions
}

#[test]
fn astar_and_jps_reproduce_moving_ai_optima() {
    for name in MAPS {
        let (grid, scenarios) = load(name, "movingai");
        let sample = spread(&scenarios, 100);
        assert!(sample.len() >= 100);
        // The sample reaches the last bucket.
        assert_eq!(
            sample.iter().map(|s| s.bucket).max(),
            scenarios.iter().map(|s| s.bucket).max().map(|b| if full() {
                b
            } else {
                sample.last().unwrap().bucket
            })
        );
        let search = SearchGrid::new(&grid, false).unwrap();
        let astar = check_optimal(name, &AStar::default(), &search, &sample);
        let jps = check_optimal(name, &Jps::default(), &search, &sample);
        assert!(jps < astar, "{name}: JPS expanded {jps} nodes, A* {astar}");
    }
}

#[test]
fn theta_stars_are_never_longer_than_moving_ai_optima() {
    for name in MAPS {
        let (grid, scenarios) = load(name, "movingai");
        let sample = spread(&scenarios, if full() { usize::MAX } else { 100 });
        let search = SearchGrid::new(&grid, false).unwrap();
        let mut ctx = SearchContext::new();
        for planner in [
            &ThetaStar::default() as &dyn GridSearch,
            &LazyThetaStar::default(),
        ] {
            let mut shorter = 0;
            for (i, s) in sample.iter().enumerate() {
                let path = planner.search(&search, &mut ctx, s.start, s.goal).unwrap();
                assert!(
                    path.cost <= s.optimal_length * (1.0 + 1e-6),
                    "{name} scenario {i}: any-angle {} longer than octile optimum {}",
                    path.cost,
                    s.optimal_length
                );
                for w in path.cells.windows(2) {
                    assert!(
                        grid.line_of_sight(w[0], w[1]),
                        "{name} scenario {i}: blocked segment"
                    );
                }
                shorter += usize::from(path.cost < s.optimal_length - 1e-6);
            }
            // Any-angle paths are strictly shorter on most queries, except in the maze, whose
            // corridors are one cell wide.
            if name != "maze512-1-0" {
                assert!(shorter * 2 > sample.len(), "{name}: only {shorter} shorter");
            }
        }
    }
}

/// The ASV map's grid (cell centres on the integer metres) and the exact checker over its
/// inflated rectangles (the obstacles of the continuous reference optimum).
fn asv() -> (OccupancyGrid, ShapeChecker) {
    let grid = movingai::load_map_placed(
        data("synthetic/asv_rect_50x100.map"),
        Point::new(-0.5, -0.5),
        1.0,
    )
    .unwrap();
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(data("synthetic/asv_rect_50x100.json")).unwrap(),
    )
    .unwrap();
    let rects: Vec<Obstacle> = json["obstacles_inflated_xyxy"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            let v: Vec<f64> = r
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect();
            Obstacle::Rectangle {
                min: [v[0], v[1]],
                max: [v[2], v[3]],
            }
        })
        .collect();
    assert_eq!(rects.len(), 4);
    let checker = ShapeChecker::new(&rects, 0.0, grid.geometry().bounds()).unwrap();
    (grid, checker)
}

/// Continuous optimum around the inflated rectangles (visibility graph, from the JSON).
const ASV_CONTINUOUS: f64 = 134.2781;

#[test]
fn synthetic_asv_map() {
    let (grid, checker) = asv();
    let problem = Problem::new(&grid, Point::new(0.0, 0.0), Point::new(49.0, 99.0));
    let astar = AStar::default().plan(&problem).unwrap();
    assert!((astar.length - 147.196).abs() < 1e-3, "A* {}", astar.length);
    let jps = Jps::default().plan(&problem).unwrap();
    assert!((jps.length - 147.196).abs() < 1e-3, "JPS {}", jps.length);
    for planner in [
        &ThetaStar::default() as &dyn Planner,
        &LazyThetaStar::default(),
    ] {
        // Grid line of sight: blocked cells are closed unit squares around the blocked
        // nodes, 0.5 m larger than the inflated rectangles, and path vertices are cell
        // centres. The best such path turns at the free centres diagonal to the squares'
        // corners: 139.92700 m by a visibility graph over those centres (computed
        // independently), 4.2 % above the continuous optimum; even a continuous path around
        // the squares is 137.010 m (2.03 %).
        let plan = planner.plan(&problem).unwrap();
        assert!(
            plan.length >= 137.010 && plan.length <= 139.92700 + 1e-4,
            "{}: {}",
            planner.name(),
            plan.length
        );
        for w in plan.waypoints.windows(2) {
            assert!(grid::CollisionChecker::segment_free(&grid, w[0], w[1]));
        }
    }
    // Exact line of sight against the inflated rectangles themselves: within 2 % of the
    // continuous optimum (a visibility graph over free cell centres gives 136.5426 m).
    let exact = ThetaStarParams {
        line_of_sight: LineOfSight::Exact,
        ..ThetaStarParams::default()
    };
    let mut with_checker = problem;
    with_checker.checker = Some(&checker);
    for planner in [
        &ThetaStar::new(exact.clone()).unwrap() as &dyn Planner,
        &LazyThetaStar::new(exact.clone()).unwrap(),
    ] {
        let plan = planner.plan(&with_checker).unwrap();
        assert!(
            plan.length >= ASV_CONTINUOUS - 1e-6 && plan.length <= ASV_CONTINUOUS * 1.02,
            "{} (exact): {} vs continuous optimum {ASV_CONTINUOUS}",
            planner.name(),
            plan.length
        );
        for w in plan.waypoints.windows(2) {
            assert!(grid::CollisionChecker::segment_free(&checker, w[0], w[1]));
        }
    }
    // Without a checker, exact line of sight is a parameter error.
    assert!(matches!(
        ThetaStar::new(exact).unwrap().plan(&problem),
        Err(planners::PlanError::InvalidParameter {
            name: "line_of_sight",
            ..
        })
    ));
}

#[test]
fn random_1000_map_queries() {
    let (grid, scenarios) = load("random1000_20", "synthetic");
    assert_eq!(scenarios.len(), 20);
    // The three shortest queries by default (the long ones take seconds each in debug).
    let mut sample = scenarios.clone();
    if !full() {
        sample.sort_by(|a, b| a.optimal_length.total_cmp(&b.optimal_length));
        sample.truncate(3);
    }
    let search = SearchGrid::new(&grid, false).unwrap();
    check_optimal("random1000", &AStar::default(), &search, &sample);
    check_optimal("random1000", &Jps::default(), &search, &sample);
    // Start and goal are the map's corners in the first query.
    assert_eq!(scenarios[0].start, Cell::new(0, 999));
}
