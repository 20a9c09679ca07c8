//! Property tests on random grids against brute-force references: completeness,
//! optimality, freeness, and the orderings between planners.

use crate::support::{
    MOVES8, centre, grid_from, polyline_free, reachable, segment_free_exact, shortest,
};
use grid::{Cell, OccupancyGrid};
use planners::graph::{
    AStar, AStarParams, Connectivity, CornerRule, CostToGo, Dijkstra, DijkstraParams, GridSearch,
    Heuristic, Jps, LazyThetaStar, SearchContext, SearchGrid, ThetaStar,
};
use planners::{PlanError, Planner, Problem};
use proptest::prelude::*;

/// A random grid with start and goal cells (possibly blocked).
#[derive(Debug, Clone)]
struct Case {
    grid: OccupancyGrid,
    start: Cell,
    goal: Cell,
}

fn case(max_side: u32) -> impl Strategy<Value = Case> {
    (1..=max_side, 1..=max_side, 0.0..0.45f64)
        .prop_flat_map(|(w, h, density)| {
            let n = (w * h) as usize;
            (
                Just(w),
                Just(h),
                proptest::collection::vec(proptest::bool::weighted(density), n),
                0..w,
                0..h,
                0..w,
                0..h,
            )
        })
        .prop_map(|(w, h, blocked, sx, sy, gx, gy)| {
            let mut blocked = blocked;
            // Keep start and goal free: blocked endpoints are tested separately.
            blocked[(sy * w + sx) as usize] = false;
            blocked[(gy * w + gx) as usize] = false;
            Case {
                grid: grid_from(w, h, &blocked),
                start: Cell::new(sx as i32, sy as i32),
                goal: Cell::new(gx as i32, gy as i32),
            }
        })
}

fn problem(c: &Case) -> Problem<'_> {
    Problem::new(&c.grid, centre(c.start), centre(c.goal))
}

/// Runs `planner`; `Some(length)` or `None` on `NoPath` (any other error fails the test).
fn length(planner: &dyn Planner, c: &Case) -> Result<Option<f64>, TestCaseError> {
    match planner.plan(&problem(c)) {
        Ok(plan) => {
            prop_assert_eq!(plan.waypoints.first(), Some(&centre(c.start)));
            prop_assert_eq!(plan.waypoints.last(), Some(&centre(c.goal)));
            prop_assert!(
                polyline_free(&c.grid, &plan.waypoints),
                "{} returned a blocked segment: {:?}",
                planner.name(),
                plan.waypoints
            );
            // And by the grid crate's exact checker (closed cells, same corner rule).
            for w in plan.waypoints.windows(2) {
                prop_assert!(
                    grid::CollisionChecker::segment_free(&c.grid, w[0], w[1]),
                    "{}: grid checker rejects {:?}",
                    planner.name(),
                    w
                );
            }
            prop_assert!((plan.length - planners::path_length(&plan.waypoints)).abs() < 1e-9);
            Ok(Some(plan.length))
        }
        Err(PlanError::NoPath { .. }) => Ok(None),
        Err(e) => Err(TestCaseError::fail(format!("{}: {e}", planner.name()))),
    }
}

const TOL: f64 = 1e-6;

proptest! {
    #[test]
    fn line_of_sight_matches_the_grid_crate_and_brute_force(
        c in case(20),
        pairs in proptest::collection::vec((0..20i32, 0..20i32, 0..20i32, 0..20i32), 16),
    ) {
        let search = SearchGrid::new(&c.grid, false).unwrap();
        for (ax, ay, bx, by) in pairs {
            let (a, b) = (Cell::new(ax, ay), Cell::new(bx, by));
            let ours = search.line_of_sight(a, b, CornerRule::Strict);
            prop_assert_eq!(ours, c.grid.line_of_sight(a, b), "{:?} -> {:?}", a, b);
            prop_assert_eq!(ours, segment_free_exact(&c.grid, a, b), "{:?} -> {:?}", a, b);
            prop_assert_eq!(ours, search.line_of_sight(b, a, CornerRule::Strict));
            // Corner cutting only ever opens more segments.
            prop_assert!(!ours || search.line_of_sight(a, b, CornerRule::AllowCornerCutting));
        }
    }

    #[test]
    fn astar_is_complete_and_optimal(c in case(20)) {
        let found = length(&AStar::default(), &c)?;
        prop_assert_eq!(found.is_some(), reachable(&c.grid, c.start, c.goal));
        let reference = shortest(&c.grid, c.start, c.goal, &MOVES8, 0.0);
        match (found, reference) {
            (Some(a), Some(r)) => prop_assert!((a - r).abs() < TOL, "A* {a} vs brute force {r}"),
            (None, None) => {}
            other => prop_assert!(false, "A* and brute force disagree: {other:?}"),
        }
    }

    #[test]
    fn dijkstra_and_jps_match_astar(c in case(24)) {
        let astar = length(&AStar::default(), &c)?;
        let dijkstra = length(&Dijkstra::default(), &c)?;
        let jps = length(&Jps::default(), &c)?;
        match (astar, dijkstra, jps) {
            (Some(a), Some(d), Some(j)) => {
                prop_assert!((a - d).abs() < 1e-9, "A* {a} vs Dijkstra {d}");
                prop_assert!((a - j).abs() < 1e-9, "A* {a} vs JPS {j}");
            }
            (None, None, None) => {}
            other => prop_assert!(false, "disagree on reachability: {other:?}"),
        }
    }

    #[test]
    fn theta_stars_are_free_and_never_longer_than_astar(c in case(24)) {
        let astar = length(&AStar::default(), &c)?;
        for planner in [&ThetaStar::default() as &dyn Planner, &LazyThetaStar::default()] {
            let any_angle = length(planner, &c)?;
            match (astar, any_angle) {
                // Fixed-point costs: A*'s integer cost overestimates its length by at most
                // 2^-20 cell per diagonal move.
                (Some(a), Some(t)) => prop_assert!(
                    t <= a * (1.0 + 1e-6),
                    "{} {t} longer than A* {a}", planner.name()
                ),
                (None, None) => {}
                other => prop_assert!(false, "{} disagrees on reachability: {other:?}", planner.name()),
            }
        }
    }

    #[test]
    fn four_connected_astar_is_optimal(c in case(16)) {
        let params = AStarParams { connectivity: Connectivity::Four, ..AStarParams::default() };
        let found = length(&AStar::new(params).unwrap(), &c)?;
        let reference = shortest(&c.grid, c.start, c.goal, &MOVES8[..4], 0.0);
        prop_assert_eq!(found.is_some(), reference.is_some());
        if let (Some(a), Some(r)) = (found, reference) {
            prop_assert!((a - r).abs() < TOL, "A* {a} vs brute force {r}");
        }
    }

    #[test]
    fn connection_distance_astar_is_optimal_over_its_moves(c in case(14), radius in 1.0..3.2f64) {
        let params = AStarParams { connection_distance: radius, ..AStarParams::default() };
        let found = length(&AStar::new(params).unwrap(), &c)?;
        // All primitive and non-primitive offsets within the radius; non-primitive ones
        // change nothing (they are sums of primitive ones along the same line).
        let r = radius.floor() as i32;
        let mut moves: Vec<(i32, i32)> = MOVES8.to_vec();
        for dy in -r..=r {
            for dx in -r..=r {
                if (dx, dy) != (0, 0) && ((dx * dx + dy * dy) as f64) <= radius * radius && !moves.contains(&(dx, dy)) {
                    moves.push((dx, dy));
                }
            }
        }
        let reference = shortest(&c.grid, c.start, c.goal, &moves, 0.0);
        prop_assert_eq!(found.is_some(), reference.is_some());
        if let (Some(a), Some(r)) = (found, reference) {
            prop_assert!((a - r).abs() < TOL, "A* {a} vs brute force {r}");
        }
    }

    #[test]
    fn cost_layer_astar_minimises_weighted_cost(
        c in case(14),
        costs in proptest::collection::vec(0u8..=255, 14 * 14),
        scale in 10.0..300.0f64,
    ) {
        let mut grid = c.grid.clone();
        let n = grid.costs().len();
        grid.costs_mut().copy_from_slice(&costs[..n]);
        let search = SearchGrid::new(&grid, false).unwrap();
        let mut ctx = SearchContext::new();
        let params = AStarParams { cost_scale: scale, ..AStarParams::default() };
        let found = AStar::new(params).unwrap().search(&search, &mut ctx, c.start, c.goal);
        let reference = shortest(&grid, c.start, c.goal, &MOVES8, scale);
        match (found, reference) {
            (Ok(p), Some(r)) => prop_assert!((p.cost - r).abs() < 1e-5 * r.max(1.0), "A* {} vs {r}", p.cost),
            (Err(PlanError::NoPath { .. }), None) => {}
            (found, reference) => prop_assert!(false, "disagree: {found:?} vs {reference:?}"),
        }
    }

    #[test]
    fn cost_to_go_field_matches_searches(c in case(14)) {
        let field = CostToGo::from_grid(&c.grid, c.goal, &DijkstraParams::default()).unwrap();
        let reference = shortest(&c.grid, c.goal, c.start, &MOVES8, 0.0);
        prop_assert_eq!(field.cost(c.start).is_some(), reference.is_some());
        if let (Some(f), Some(r)) = (field.cost(c.start), reference) {
            prop_assert!((f - r).abs() < TOL);
            let path = field.path_from(c.start).unwrap();
            prop_assert_eq!(path.last(), Some(&c.goal));
            let mut len = 0.0;
            for w in path.windows(2) {
                prop_assert!(segment_free_exact(&c.grid, w[0], w[1]));
                len += ((w[1].x - w[0].x) as f64).hypot((w[1].y - w[0].y) as f64);
            }
            prop_assert!((len - f).abs() < 1e-9);
        }
    }

    #[test]
    fn admissible_heuristics_agree_and_weighted_is_bounded(c in case(16), w in 1.0..3.0f64) {
        let base = length(&AStar::default(), &c)?;
        for heuristic in [Heuristic::Euclidean, Heuristic::Chebyshev, Heuristic::Zero] {
            let p = AStarParams { heuristic, ..AStarParams::default() };
            let l = length(&AStar::new(p).unwrap(), &c)?;
            prop_assert_eq!(l.is_some(), base.is_some());
            if let (Some(a), Some(b)) = (l, base) {
                prop_assert!((a - b).abs() < 1e-9, "{heuristic:?}: {a} vs {b}");
            }
        }
        let p = AStarParams { heuristic_weight: w, ..AStarParams::default() };
        if let (Some(weighted), Some(b)) = (length(&AStar::new(p).unwrap(), &c)?, base) {
            prop_assert!(weighted >= b - 1e-9 && weighted <= w * b + 1e-9);
        }
    }

    #[test]
    fn smoothing_keeps_paths_free_and_no_longer(c in case(20)) {
        let plain = AStar::default().plan(&problem(&c));
        let smooth = AStar::new(AStarParams { smooth: true, ..AStarParams::default() })
            .unwrap()
            .plan(&problem(&c));
        match (plain, smooth) {
            (Ok(a), Ok(s)) => {
                prop_assert!(polyline_free(&c.grid, &s.waypoints));
                prop_assert!(s.length <= a.length + 1e-9);
            }
            (Err(_), Err(_)) => {}
            other => prop_assert!(false, "{other:?}"),
        }
    }
}

/// Jump point search without corner cutting has its own forced-neighbour rules; check them
/// beyond the proptest budget: 400 seeded random grids (12 x 12, 5-45 % blocked) with 15
/// queries each, JPS against A* (and A* against brute force on a quarter of them).
#[test]
fn jps_matches_astar_on_thousands_of_seeded_queries() {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let (w, h) = (12u32, 12u32);
    let search_ctx = &mut SearchContext::new();
    let (mut compared, mut reachable_pairs) = (0, 0);
    for grid_index in 0..400 {
        let density = 0.05 + 0.4 * (grid_index % 9) as f64 / 8.0;
        let blocked: Vec<bool> = (0..w * h)
            .map(|_| (next() % 10_000) as f64 / 10_000.0 < density)
            .collect();
        let grid = grid_from(w, h, &blocked);
        let search = SearchGrid::new(&grid, false).unwrap();
        for _ in 0..15 {
            let cell =
                |v: u64| Cell::new((v % w as u64) as i32, ((v / w as u64) % h as u64) as i32);
            let (s, g) = (cell(next()), cell(next()));
            if !grid.is_free(s) || !grid.is_free(g) {
                continue;
            }
            let a = AStar::default().search(&search, search_ctx, s, g);
            let j = Jps::default().search(&search, search_ctx, s, g);
            compared += 1;
            match (a, j) {
                (Ok(a), Ok(j)) => {
                    reachable_pairs += 1;
                    assert!(
                        (a.cost - j.cost).abs() < 1e-9,
                        "grid {grid_index} {s:?} -> {g:?}: A* {} JPS {}\n{}",
                        a.cost,
                        j.cost,
                        grid.to_ascii()
                    );
                    for w in j.cells.windows(2) {
                        assert!(segment_free_exact(&grid, w[0], w[1]));
                    }
                    if grid_index % 4 == 0 {
                        let r = shortest(&grid, s, g, &MOVES8, 0.0).unwrap();
                        assert!((a.cost - r).abs() < 1e-6);
                    }
                }
                (Err(PlanError::NoPath { .. }), Err(PlanError::NoPath { .. })) => {
                    assert!(!reachable(&grid, s, g));
                }
                other => panic!("grid {grid_index} {s:?} -> {g:?}: {other:?}"),
            }
        }
    }
    assert!(
        compared > 3000 && reachable_pairs > 1500,
        "{compared} {reachable_pairs}"
    );
}
