//! Sampling planners: RRT, RRT*, RRT-Connect, PRM, PRM* and the multi-query roadmap.

use grid::{
    Cell, CellState, CollisionChecker, GridGeometry, Limit, Limits, Map, OccupancyGrid, Point, Real,
};
use planners::sampling::{
    Prm, PrmParams, PrmStar, PrmStarParams, Roadmap, Rrt, RrtConnect, RrtConnectParams, RrtParams,
    RrtStar, RrtStarParams,
};
use planners::{Plan, PlanError, Planner, Problem, registry};
use proptest::prelude::*;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use std::collections::VecDeque;
use std::path::PathBuf;

fn fixture(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(rel)
}

fn ch2_maps() -> Vec<Map> {
    ["ch2-two-obstacles", "ch2-u-shape", "ch2-three-obstacles"]
        .iter()
        .map(|m| Map::load(fixture(&format!("maps/{m}.toml"))).expect("fixture map loads"))
        .collect()
}

/// The ASV benchmark grid (Moving AI format): cell centres on integer metres.
fn asv_grid() -> OccupancyGrid {
    grid::movingai::load_map_placed(
        fixture("data/synthetic/asv_rect_50x100.map"),
        Point::new(-0.5, -0.5),
        1.0,
    )
    .expect("fixture grid loads")
}

/// Every planner of this module with `seed`, generous budgets.
fn all_planners(seed: u64) -> Vec<Box<dyn Planner>> {
    vec![
        Box::new(
            Rrt::new(RrtParams {
                seed,
                iterations: 20_000,
                ..RrtParams::default()
            })
            .unwrap(),
        ),
        Box::new(
            RrtStar::new(RrtStarParams {
                seed,
                iterations: 20_000,
                ..RrtStarParams::default()
            })
            .unwrap(),
        ),
        Box::new(
            RrtConnect::new(RrtConnectParams {
                seed,
                iterations: 20_000,
                ..RrtConnectParams::default()
            })
            .unwrap(),
        ),
        Box::new(
            Prm::new(PrmParams {
                seed,
                nodes: 600,
                ..PrmParams::default()
            })
            .unwrap(),
        ),
        Box::new(
            Prm::new(PrmParams {
                seed,
                nodes: 3000,
                stop_at_first_solution: true,
                ..PrmParams::default()
            })
            .unwrap(),
        ),
        Box::new(
            PrmStar::new(PrmStarParams {
                seed,
                nodes: 1000,
                ..PrmStarParams::default()
            })
            .unwrap(),
        ),
    ]
}

/// The invariants every returned plan must satisfy (the planner tester).
fn check_plan(plan: &Plan, problem: &Problem<'_>, checker: &dyn CollisionChecker, who: &str) {
    let w = &plan.waypoints;
    assert!(w.len() >= 2, "{who}: at least start and end");
    assert_eq!(w[0], problem.start, "{who}: starts at the start");
    let end = *w.last().unwrap();
    assert!(
        (end - problem.goal).norm() <= problem.goal_tolerance,
        "{who}: ends {} m from the goal",
        (end - problem.goal).norm()
    );
    for s in w.windows(2) {
        assert!(
            checker.segment_free(s[0], s[1]),
            "{who}: segment {:?} -> {:?} collides",
            s[0],
            s[1]
        );
    }
    let length: Real = w.windows(2).map(|s| (s[1] - s[0]).norm()).sum();
    assert!(
        (plan.length - length).abs() <= 1e-9 * length.max(1.0),
        "{who}: reported length"
    );
    assert!(
        plan.length >= (problem.goal - problem.start).norm() - 1e-9,
        "{who}: no shorter than straight"
    );
}

#[test]
fn every_planner_solves_the_chapter_2_maps_exactly_collision_free() {
    for map in ch2_maps() {
        let checker = map.shape_checker().expect("shape map");
        let mut problem = Problem::new(map.grid(), map.start().unwrap(), map.goal().unwrap());
        problem.checker = Some(&checker);
        for planner in all_planners(1) {
            let who = format!("{} on {:?}", planner.name(), map.name());
            let plan = planner
                .plan(&problem)
                .unwrap_or_else(|e| panic!("{who}: {e}"));
            check_plan(&plan, &problem, &checker, &who);
        }
    }
}

#[test]
fn grid_checker_is_used_without_shapes_and_respects_the_known_optimum() {
    let grid = asv_grid();
    let problem = Problem::new(&grid, Point::new(0.0, 0.0), Point::new(49.0, 99.0));
    for planner in all_planners(2) {
        let plan = planner.plan(&problem).unwrap();
        check_plan(&plan, &problem, &grid, planner.name());
        // The continuous optimum around the inflated rectangles is 134.2781 m (SOURCE.md);
        // the grid's closed squares are a superset of them, so nothing is shorter.
        assert!(
            plan.length >= 134.278,
            "{}: {}",
            planner.name(),
            plan.length
        );
    }
}

#[test]
fn same_seed_same_path_other_seed_other_path() {
    let grid = asv_grid();
    let problem = Problem::new(&grid, Point::new(0.0, 0.0), Point::new(49.0, 99.0));
    for (a, (b, c)) in all_planners(5)
        .iter()
        .zip(all_planners(5).iter().zip(all_planners(6).iter()))
    {
        let pa = a.plan(&problem).unwrap();
        let pb = b.plan(&problem).unwrap();
        assert_eq!(pa.waypoints, pb.waypoints, "{}", a.name());
        assert_eq!(pa.length.to_bits(), pb.length.to_bits());
        let pc = c.plan(&problem).unwrap();
        assert_ne!(
            pa.waypoints,
            pc.waypoints,
            "{}: seeds 5 and 6 agree",
            a.name()
        );
    }
}

#[test]
fn goal_tolerance_lets_rrt_stop_near_the_goal() {
    let grid = asv_grid();
    let mut problem = Problem::new(&grid, Point::new(0.0, 0.0), Point::new(49.0, 99.0));
    problem.goal_tolerance = 3.0;
    let rrt = Rrt::new(RrtParams {
        seed: 4,
        connection_distance: 2.0,
        ..RrtParams::default()
    })
    .unwrap();
    let plan = rrt.plan(&problem).unwrap();
    check_plan(&plan, &problem, &grid, "rrt");
}

#[test]
fn typed_errors_for_blocked_ends_bad_parameters_and_budgets() {
    let grid = asv_grid();
    // (20, 22) lies inside the first inflated rectangle [8, 42] x [18, 27].
    let blocked = Point::new(20.0, 22.0);
    let free = Point::new(0.0, 0.0);
    let rrt = Rrt::default();
    assert!(matches!(
        rrt.plan(&Problem::new(&grid, blocked, free)),
        Err(PlanError::StartBlocked { .. })
    ));
    assert!(matches!(
        Prm::default().plan(&Problem::new(&grid, free, blocked)),
        Err(PlanError::GoalBlocked { .. })
    ));
    assert!(matches!(
        RrtConnect::default().plan(&Problem::new(&grid, Point::new(Real::NAN, 0.0), free)),
        Err(PlanError::NonFinite { .. })
    ));
    for bad in [
        Rrt::new(RrtParams {
            connection_distance: 0.0,
            ..RrtParams::default()
        })
        .err(),
        Rrt::new(RrtParams {
            goal_bias: 1.5,
            ..RrtParams::default()
        })
        .err(),
        Rrt::new(RrtParams {
            iterations: 4_000_000_001,
            ..RrtParams::default()
        })
        .err(),
        RrtStar::new(RrtStarParams {
            gamma_factor: -1.0,
            ..RrtStarParams::default()
        })
        .err(),
        RrtConnect::new(RrtConnectParams {
            connection_distance: Real::NAN,
            ..RrtConnectParams::default()
        })
        .err(),
        Prm::new(PrmParams {
            nodes: 0,
            ..PrmParams::default()
        })
        .err(),
        PrmStar::new(PrmStarParams {
            gamma_factor: 0.0,
            ..PrmStarParams::default()
        })
        .err(),
    ] {
        assert!(
            matches!(bad, Some(PlanError::InvalidParameter { .. })),
            "{bad:?}"
        );
    }
    let problem = Problem::new(&grid, free, Point::new(49.0, 99.0));
    let tiny = Rrt::new(RrtParams {
        iterations: 10,
        ..RrtParams::default()
    })
    .unwrap();
    assert_eq!(
        tiny.plan(&problem),
        Err(PlanError::BudgetExhausted {
            budget: 10,
            unit: "iterations",
            parameter: "iterations"
        })
    );
    // Five nodes do not connect this map, and a budget of five leaves no room to grow.
    let sparse = Prm::new(PrmParams {
        nodes: 5,
        max_nodes: 5,
        ..PrmParams::default()
    })
    .unwrap();
    assert!(matches!(
        sparse.plan(&problem),
        Err(PlanError::BudgetExhausted { .. })
    ));
}

/// Issue 4: the first-solution PRM with `min_nodes` keeps sampling to that size, and its
/// roadmap then contains the first connected roadmap (the same samples, each joined to the
/// nearest earlier nodes), so its shortest path is never longer.
#[test]
fn prm_min_nodes_grows_the_roadmap_and_never_lengthens_the_path() {
    let grid = asv_grid();
    let problem = Problem::new(&grid, Point::new(0.0, 0.0), Point::new(49.0, 99.0));
    let first = |seed, min_nodes| {
        Prm::new(PrmParams {
            seed,
            nodes: 100_000,
            connection_distance: 1e9,
            max_neighbors: 10,
            nearest_only: true,
            stop_at_first_solution: true,
            min_nodes,
            ..PrmParams::default()
        })
        .unwrap()
        .plan(&problem)
        .unwrap()
    };
    let mut strictly_shorter = 0;
    for seed in 0..10 {
        let plain = first(seed, 0);
        let dense = first(seed, 150);
        check_plan(&dense, &problem, &grid, "prm min_nodes");
        assert!(
            plain.stats.expansions < 150,
            "first connection needs few nodes here"
        );
        assert_eq!(dense.stats.expansions, 150);
        assert!(dense.length <= plain.length + 1e-9, "seed {seed}");
        strictly_shorter += usize::from(dense.length < plain.length - 1e-9);
        assert_eq!(first(seed, 150).waypoints, dense.waypoints);
    }
    assert!(strictly_shorter >= 5, "{strictly_shorter} of 10 shorter");
}

#[test]
fn roadmap_answers_many_queries_without_changing() {
    let map = &ch2_maps()[0];
    let checker = map.shape_checker().unwrap();
    let params = PrmParams {
        nodes: 500,
        seed: 9,
        ..PrmParams::default()
    };
    let roadmap = Roadmap::build(&checker, &params).unwrap();
    let edges = roadmap.edge_count();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut answered = 0;
    for _ in 0..50 {
        let pick = |rng: &mut ChaCha8Rng| loop {
            let p = Point::new(rng.random::<Real>() * 49.0, rng.random::<Real>() * 99.0);
            if checker.point_free(p) {
                return p;
            }
        };
        let (s, g) = (pick(&mut rng), pick(&mut rng));
        if let Ok(plan) = roadmap.query(&checker, s, g) {
            let problem = Problem::new(map.grid(), s, g);
            check_plan(&plan, &problem, &checker, "roadmap query");
            answered += 1;
        }
    }
    assert!(answered >= 48, "only {answered} of 50 queries answered");
    assert_eq!(roadmap.edge_count(), edges);
    // Planner::plan builds the same roadmap from the same seed and gives the same answer.
    let mut problem = Problem::new(map.grid(), map.start().unwrap(), map.goal().unwrap());
    problem.checker = Some(&checker);
    let direct = Prm::new(params).unwrap().plan(&problem).unwrap();
    let reused = roadmap
        .query(&checker, problem.start, problem.goal)
        .unwrap();
    assert_eq!(direct.waypoints, reused.waypoints);
}

#[test]
fn algorithm_3_builds_a_forest() {
    let map = &ch2_maps()[1];
    let checker = map.shape_checker().unwrap();
    let params = PrmParams {
        nodes: 400,
        skip_connected: true,
        seed: 3,
        ..PrmParams::default()
    };
    let forest = Roadmap::build(&checker, &params).unwrap();
    // A forest on n nodes with c components has exactly n - c edges.
    assert_eq!(
        forest.edge_count(),
        forest.nodes().len() as u64 - forest.component_count() as u64
    );
    let full = Roadmap::build(
        &checker,
        &PrmParams {
            skip_connected: false,
            ..params
        },
    )
    .unwrap();
    assert!(full.edge_count() > forest.edge_count());
    assert_eq!(
        full.nodes(),
        forest.nodes(),
        "same samples for the same seed"
    );
    // Maximum neighbours: each node opens at most k edges to earlier nodes.
    let capped = Roadmap::build(
        &checker,
        &PrmParams {
            max_neighbors: 3,
            seed: 3,
            nodes: 400,
            ..PrmParams::default()
        },
    )
    .unwrap();
    assert!(capped.edge_count() <= 3 * 400);
    assert!(capped.edge_count() < full.edge_count());
    // OMPL's k-nearest strategy: only the k nearest are tried, so never more edge checks
    // than k per node, and never more edges than the try-until-k rule makes.
    let nearest = Roadmap::build(
        &checker,
        &PrmParams {
            max_neighbors: 3,
            nearest_only: true,
            seed: 3,
            nodes: 400,
            ..PrmParams::default()
        },
    )
    .unwrap();
    assert!(nearest.stats().edge_checks <= 3 * 400);
    assert!(nearest.edge_count() <= capped.edge_count());
    assert_eq!(nearest.nodes(), capped.nodes());
}

#[test]
fn prm_star_radius_follows_karaman_frazzoli() {
    // An empty 40 x 25 m box: every sample is free, so mu(X_free) = 1000 m^2 exactly.
    let geometry = GridGeometry::new(Point::origin(), 1.0, 40, 25).unwrap();
    let grid = OccupancyGrid::new(geometry, CellState::Free).unwrap();
    let roadmap = Roadmap::build_star(
        &grid,
        &PrmStarParams {
            nodes: 500,
            ..PrmStarParams::default()
        },
    )
    .unwrap();
    let n: Real = 500.0;
    let expected = 1.1
        * 2.0
        * (1.5 as Real).sqrt()
        * (1000.0 / std::f64::consts::PI).sqrt()
        * (n.ln() / n).sqrt();
    assert!(
        (roadmap.connection_radius() - expected).abs() < 1e-9,
        "{}",
        roadmap.connection_radius()
    );
    assert_eq!(roadmap.stats().samples, 500);
    // In open space every pair closer than r is an edge.
    let nodes = roadmap.nodes();
    let mut pairs = 0;
    for i in 0..nodes.len() {
        for j in i + 1..nodes.len() {
            if (nodes[i] - nodes[j]).norm() <= expected && grid.segment_free(nodes[i], nodes[j]) {
                pairs += 1;
            }
        }
    }
    assert_eq!(roadmap.edge_count(), pairs);
}

#[test]
fn rrt_star_cost_never_increases_with_iterations() {
    let map = &ch2_maps()[0];
    let checker = map.shape_checker().unwrap();
    let mut problem = Problem::new(map.grid(), map.start().unwrap(), map.goal().unwrap());
    problem.checker = Some(&checker);
    for seed in 0..3 {
        let mut last = Real::INFINITY;
        for iterations in [1500, 3000, 6000, 12000] {
            let planner = RrtStar::new(RrtStarParams {
                seed,
                iterations,
                continue_after_goal: true,
                ..RrtStarParams::default()
            })
            .unwrap();
            let solution = planner.solve(&problem).unwrap();
            assert!(
                solution.plan.length <= last,
                "seed {seed}: {} after {last}",
                solution.plan.length
            );
            assert!(
                solution
                    .cost_history
                    .windows(2)
                    .all(|w| w[1].1 < w[0].1 && w[1].0 > w[0].0)
            );
            let recorded = solution.cost_history.last().unwrap().1;
            assert!(solution.plan.length <= recorded);
            last = solution.plan.length;
        }
    }
}

#[test]
fn rrt_star_improves_on_its_first_solution() {
    let grid = asv_grid();
    let problem = Problem::new(&grid, Point::new(0.0, 0.0), Point::new(49.0, 99.0));
    let first = RrtStar::new(RrtStarParams {
        seed: 1,
        iterations: 20_000,
        ..RrtStarParams::default()
    })
    .unwrap()
    .plan(&problem)
    .unwrap();
    let anytime = RrtStar::new(RrtStarParams {
        seed: 1,
        iterations: 20_000,
        continue_after_goal: true,
        ..RrtStarParams::default()
    })
    .unwrap()
    .plan(&problem)
    .unwrap();
    assert!(anytime.length < first.length);
    // Within 10% of the continuous optimum of SOURCE.md (134.278 m).
    assert!(anytime.length < 1.10 * 134.278, "{}", anytime.length);
}

/// 4-connected reachability between free cells: on closed-square cells with the corner
/// rule, exactly the condition for a free continuous path between cell centres.
fn reachable(grid: &OccupancyGrid, a: Cell, b: Cell) -> bool {
    let geo = grid.geometry();
    let mut seen = vec![false; geo.len()];
    let mut queue = VecDeque::from([a]);
    seen[geo.index(a).unwrap()] = true;
    while let Some(c) = queue.pop_front() {
        if c == b {
            return true;
        }
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let n = Cell::new(c.x + dx, c.y + dy);
            if let Some(i) = geo.index(n)
                && !seen[i]
                && grid.is_free(n)
            {
                seen[i] = true;
                queue.push_back(n);
            }
        }
    }
    false
}

/// A random `w x h` grid of 1 m cells with `blocks` random rectangles and a random free start
/// and goal (cell centres).
fn random_map(
    rng: &mut ChaCha8Rng,
    w: u32,
    h: u32,
    blocks: usize,
    max_side: i32,
) -> (OccupancyGrid, Cell, Cell) {
    let geometry = GridGeometry::new(Point::origin(), 1.0, w, h).unwrap();
    let mut grid = OccupancyGrid::new(geometry, CellState::Free).unwrap();
    for _ in 0..blocks {
        let (x0, y0) = (rng.random_range(0..w as i32), rng.random_range(0..h as i32));
        let (sx, sy) = (
            rng.random_range(1..=max_side),
            rng.random_range(1..=max_side),
        );
        for y in y0..(y0 + sy).min(h as i32) {
            for x in x0..(x0 + sx).min(w as i32) {
                grid.set_state(Cell::new(x, y), CellState::Occupied);
            }
        }
    }
    let pick = |rng: &mut ChaCha8Rng| loop {
        let c = Cell::new(rng.random_range(0..w as i32), rng.random_range(0..h as i32));
        if grid.is_free(c) {
            return c;
        }
    };
    let (a, b) = (pick(rng), pick(rng));
    (grid, a, b)
}

#[test]
fn rrt_rrt_connect_and_prm_solve_at_least_99_percent_of_random_solvable_maps() {
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut solvable = 0;
    let mut solved = [0usize; 3];
    while solvable < 200 {
        let (grid, a, b) = random_map(&mut rng, 30, 30, 12, 8);
        if a == b || !reachable(&grid, a, b) {
            continue;
        }
        solvable += 1;
        let g = grid.geometry();
        let problem = Problem::new(&grid, g.cell_center(a), g.cell_center(b));
        let seed = solvable as u64;
        let planners: [Box<dyn Planner>; 3] = [
            Box::new(
                Rrt::new(RrtParams {
                    seed,
                    iterations: 30_000,
                    connection_distance: 3.0,
                    ..RrtParams::default()
                })
                .unwrap(),
            ),
            Box::new(
                RrtConnect::new(RrtConnectParams {
                    seed,
                    iterations: 30_000,
                    connection_distance: 3.0,
                    ..RrtConnectParams::default()
                })
                .unwrap(),
            ),
            Box::new(
                Prm::new(PrmParams {
                    seed,
                    nodes: 3000,
                    connection_distance: 5.0,
                    stop_at_first_solution: true,
                    ..PrmParams::default()
                })
                .unwrap(),
            ),
        ];
        for (k, planner) in planners.iter().enumerate() {
            if let Ok(plan) = planner.plan(&problem) {
                check_plan(&plan, &problem, &grid, planner.name());
                solved[k] += 1;
            }
        }
    }
    for (k, name) in ["rrt", "rrt-connect", "prm"].iter().enumerate() {
        assert!(solved[k] >= 198, "{name} solved {} of 200", solved[k]);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// PRM* finds a path whenever A* does on open maps with enough samples; every plan is
    /// free and seeded runs repeat.
    #[test]
    fn prm_star_finds_a_path_whenever_a_star_does_on_open_maps(map_seed in 0u64..1_000_000, seed in 0u64..1000) {
        let mut rng = ChaCha8Rng::seed_from_u64(map_seed);
        let (grid, a, b) = random_map(&mut rng, 25, 25, 4, 5);
        prop_assume!(a != b);
        let g = grid.geometry();
        let problem = Problem::new(&grid, g.cell_center(a), g.cell_center(b));
        prop_assume!(planners::graph::AStar::default().plan(&problem).is_ok());
        let planner = PrmStar::new(PrmStarParams { seed, nodes: 1500, ..PrmStarParams::default() }).unwrap();
        let plan = planner.plan(&problem);
        prop_assert!(plan.is_ok(), "{:?}", plan);
        let plan = plan.unwrap();
        check_plan(&plan, &problem, &grid, "prm-star");
        prop_assert_eq!(planner.plan(&problem).unwrap().waypoints, plan.waypoints);
    }

    /// Every planner's plan on a random map is collision-free, starts at the start and ends
    /// at the goal, and seeded runs repeat bit for bit.
    #[test]
    fn plans_on_random_maps_are_free_and_reproducible(map_seed in 0u64..1_000_000, seed in 0u64..1000) {
        let mut rng = ChaCha8Rng::seed_from_u64(map_seed);
        let (grid, a, b) = random_map(&mut rng, 20, 20, 8, 6);
        prop_assume!(a != b);
        let g = grid.geometry();
        let problem = Problem::new(&grid, g.cell_center(a), g.cell_center(b));
        for (p, q) in all_planners(seed).iter().zip(all_planners(seed).iter()) {
            match p.plan(&problem) {
                Ok(plan) => {
                    check_plan(&plan, &problem, &grid, p.name());
                    prop_assert_eq!(q.plan(&problem).unwrap().waypoints, plan.waypoints);
                }
                Err(PlanError::BudgetExhausted { .. }) => {}
                Err(e) => prop_assert!(false, "{}: {e}", p.name()),
            }
        }
    }
}

#[test]
fn registry_builds_sampling_planners_from_map_parameters() {
    for name in ["rrt", "rrt-star", "rrt-connect", "prm", "prm-star"] {
        assert!(registry::names().contains(&name), "{name} registered");
        let planner = registry::build(name, &[("seed", "4")]).unwrap();
        assert_eq!(planner.name(), name);
        assert!(
            registry::entry(name)
                .unwrap()
                .defaults()
                .contains_key("record_explored")
        );
    }
    // Table 2.1 as the Chapter 2 fixture states it: [planners.rrt] and [planners.prm].
    let map = &ch2_maps()[2];
    let checker = map.shape_checker().unwrap();
    let mut problem = Problem::new(map.grid(), map.start().unwrap(), map.goal().unwrap());
    problem.checker = Some(&checker);
    for name in ["rrt", "prm"] {
        let table = map
            .planner_params(name)
            .expect("fixture has Table 2.1 values");
        let mut params: Vec<(&str, &str)> = table
            .iter()
            .map(|(k, v)| (k.as_str(), v.as_str()))
            .collect();
        params.push(("seed", "1"));
        let planner = registry::build(name, &params).unwrap();
        let plan = planner.plan(&problem).unwrap();
        check_plan(&plan, &problem, &checker, name);
    }
    let err = registry::build("prm", &[("nodes", "0")]).unwrap_err();
    assert!(
        matches!(err, registry::RegistryError::Rejected { .. }),
        "{err}"
    );
    let err = registry::build("rrt", &[("step", "5")]).unwrap_err();
    assert!(err.to_string().contains("connection_distance"), "{err}");
}

/// Issue 15: `max_neighbors = 1000000000` (an out-of-memory abort before: the k-d tree
/// reserved room for that many results) is refused under the default limits, naming the
/// flag; with the limit raised it plans within memory, and a neighbour count above the
/// node count is no limit: the same path as one equal to the node count.
#[test]
fn prm_with_a_huge_neighbour_limit_is_bounded_by_the_roadmap() {
    let grid = asv_grid();
    let problem = Problem::new(&grid, Point::new(0.0, 0.0), Point::new(49.0, 99.0));
    let prm = |max_neighbors| {
        Prm::new(PrmParams {
            seed: 3,
            nodes: 300,
            max_neighbors,
            ..PrmParams::default()
        })
        .unwrap()
    };
    let Err(PlanError::Limit(e)) = prm(1_000_000_000).plan(&problem) else {
        panic!("max_neighbors 1e9 accepted under the default limits")
    };
    assert_eq!(
        (e.limit, e.value, e.max),
        (Limit::Neighbors, 1_000_000_000, 1_000)
    );
    assert!(e.to_string().contains("--max-neighbors"), "{e}");
    let raised = problem.with_limits(Limits {
        max_neighbors: u64::MAX,
        ..Limits::DEFAULT
    });
    let huge = prm(1_000_000_000).plan(&raised).unwrap();
    check_plan(&huge, &problem, &grid, "prm max_neighbors 1e9");
    assert_eq!(huge.waypoints, prm(300).plan(&raised).unwrap().waypoints);
}

/// Issue 15: PRM with 2^31 nodes ran for minutes; node counts and iteration budgets over
/// the limits are refused before anything is sampled, by `plan` and by `check_limits`
/// alike, while the same planners within the limits plan.
#[test]
fn node_and_iteration_budgets_over_the_limits_are_refused() {
    let grid = asv_grid();
    let problem = Problem::new(&grid, Point::new(0.0, 0.0), Point::new(49.0, 99.0));
    let cases = [
        ("prm", "nodes", "2147483648", Limit::Nodes, 1_000_000),
        ("prm", "max_nodes", "1000001", Limit::Nodes, 1_000_000),
        ("prm-star", "nodes", "2147483648", Limit::Nodes, 1_000_000),
        (
            "rrt",
            "iterations",
            "30000001",
            Limit::Iterations,
            30_000_000,
        ),
        (
            "rrt-star",
            "iterations",
            "4000000000",
            Limit::Iterations,
            30_000_000,
        ),
        (
            "rrt-connect",
            "iterations",
            "4000000000",
            Limit::Iterations,
            30_000_000,
        ),
    ];
    for (name, param, value, limit, max) in cases {
        let planner = registry::build(name, &[(param, value), ("seed", "1")]).unwrap();
        let Err(PlanError::Limit(e)) = planner.plan(&problem) else {
            panic!("{name} {param}={value} accepted")
        };
        assert_eq!(
            (e.limit, e.value.to_string(), e.max),
            (limit, value.into(), max)
        );
        assert_eq!(
            planner.check_limits(&Limits::DEFAULT),
            Err(PlanError::Limit(e))
        );
    }
    // A memory limit refuses a node count its estimate (64 bytes a node) does not fit.
    let small = Limits {
        max_memory: 64 * 999,
        ..Limits::DEFAULT
    };
    let prm = registry::build("prm", &[("nodes", "1000")]).unwrap();
    let Err(PlanError::Limit(e)) = prm.plan(&problem.with_limits(small)) else {
        panic!("1000 nodes accepted in 63,936 bytes")
    };
    assert_eq!((e.limit, e.value), (Limit::Memory, 64_000));
    // Within the limits (the exact boundary included), they plan.
    for (name, param, value) in [("prm", "nodes", "300"), ("rrt", "iterations", "30000000")] {
        let planner = registry::build(name, &[(param, value), ("seed", "1")]).unwrap();
        assert!(planner.check_limits(&Limits::DEFAULT).is_ok(), "{name}");
        check_plan(&planner.plan(&problem).unwrap(), &problem, &grid, name);
    }
}
