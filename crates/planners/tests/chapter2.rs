//! Every graph planner on the three Chapter 2 configurations (fixtures/maps/ch2-*.toml: 50 x
//! 100 m, 1 m cells, 2 m buffer, start (0, 0), goal (49, 99)), checked for the same
//! invariants: endpoints, free segments, clearance, and the orderings between planners.

use grid::{CollisionChecker, Map, Point};
use planners::graph::{
    AStar, AStarParams, Dijkstra, Jps, LazyThetaStar, LineOfSight, ThetaStar, ThetaStarParams,
};
use planners::path::PathMetrics;
use planners::{Plan, Planner, Problem, registry};
use std::path::PathBuf;

const MAPS: [&str; 3] = ["ch2-two-obstacles", "ch2-u-shape", "ch2-three-obstacles"];

fn load(name: &str) -> Map {
    Map::load(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("../../fixtures/maps/{name}.toml")),
    )
    .unwrap()
}

/// Endpoints, freeness and clearance of one plan.
fn check(name: &str, planner: &str, map: &Map, plan: &Plan, exact: bool) {
    let start = Point::new(0.0, 0.0);
    let goal = Point::new(49.0, 99.0);
    assert_eq!(plan.waypoints.first(), Some(&start), "{name} {planner}");
    assert_eq!(plan.waypoints.last(), Some(&goal), "{name} {planner}");
    assert!(plan.length >= (goal - start).norm() - 1e-9);
    let checker = map.shape_checker().unwrap();
    for w in plan.waypoints.windows(2) {
        assert!(checker.segment_free(w[0], w[1]), "{name} {planner}: {w:?}");
        if !exact {
            assert!(
                map.grid().segment_free(w[0], w[1]),
                "{name} {planner}: {w:?}"
            );
        }
    }
    let metrics = PathMetrics::new(&plan.waypoints).with_shape_clearance(&plan.waypoints, &checker);
    let clearance = metrics.min_clearance.unwrap();
    // Free cells have their centres more than the 2 m buffer from every obstacle, and a grid
    // segment stays inside free cells, so within half a cell diagonal of a free centre.
    let bound = if exact {
        2.0
    } else {
        2.0 - 0.5 * std::f64::consts::SQRT_2
    };
    assert!(clearance > bound, "{name} {planner}: clearance {clearance}");
    assert!(metrics.max_turning <= std::f64::consts::PI);
}

#[test]
fn every_graph_planner_on_the_chapter_2_maps() {
    for name in MAPS {
        let map = load(name);
        let mut problem = Problem::new(map.grid(), map.start().unwrap(), map.goal().unwrap());
        let checker = map.shape_checker().unwrap();
        let run = |planner: &dyn Planner, problem: &Problem<'_>, exact: bool| {
            let plan = planner
                .plan(problem)
                .unwrap_or_else(|e| panic!("{name} {}: {e}", planner.name()));
            check(name, planner.name(), &map, &plan, exact);
            plan.length
        };
        let octile = run(&AStar::default(), &problem, false);
        assert!((run(&Jps::default(), &problem, false) - octile).abs() < 1e-9);
        assert!((run(&Dijkstra::default(), &problem, false) - octile).abs() < 1e-9);
        // Table 2.1: A* with a 10 m connection distance, built the way the CLI builds it
        // from the map file's [planners.astar] table. More moves, never longer.
        let params: Vec<(&str, &str)> = map
            .planner_params("astar")
            .unwrap()
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_str()))
            .collect();
        assert_eq!(params, [("connection_distance", "10")]);
        let long_moves = run(
            registry::build("astar", &params).unwrap().as_ref(),
            &problem,
            false,
        );
        assert!(
            long_moves <= octile + 1e-9,
            "{name}: {long_moves} vs {octile}"
        );
        let long = AStar::new(AStarParams {
            connection_distance: 10.0,
            ..AStarParams::default()
        })
        .unwrap();
        assert_eq!(long.plan(&problem).unwrap().length, long_moves);
        let theta = run(&ThetaStar::default(), &problem, false);
        let lazy = run(&LazyThetaStar::default(), &problem, false);
        assert!(theta <= octile * (1.0 + 1e-6) && lazy <= octile * (1.0 + 1e-6));
        // Exact line of sight against the inflated shapes: still free, and with more
        // segments allowed, no longer than grid line of sight here.
        problem.checker = Some(&checker);
        let exact = ThetaStarParams {
            line_of_sight: LineOfSight::Exact,
            ..ThetaStarParams::default()
        };
        let theta_exact = run(&ThetaStar::new(exact).unwrap(), &problem, true);
        assert!(
            theta_exact <= theta + 1e-9,
            "{name}: {theta_exact} vs {theta}"
        );
    }
}
