//! Our graph planners against `rust_robotics_planning` 0.1.0 (rsasaki0109/rust_robotics) on
//! the Moving AI queries of `crates/planners/benches/grid_search.rs`: time per query, path
//! length, exactness against the benchmark optimum, validity of every returned path under
//! our exact line of sight, and what each library does with bad queries.
//!
//! Run through `bench/rust_robotics_compare.sh`, which builds this crate outside the
//! workspace. Arguments: `--data DIR` (the checkout's `fixtures/data`, set by the script),
//! `--maps a,b`, `--repeats N` (timing runs per query; the median is kept), `--queries N`
//! (per map, spread over the scenario file as the criterion bench does).
//!
//! Cell conventions, checked at run time for every query: Moving AI `(x, y)` has `y` counting
//! down from the top row. Ours is `Cell(x, height - 1 - y)` (row 0 south, what
//! `grid::movingai` loads). Theirs is the planner point `(x + 1, y + 1)`:
//! `MovingAiMap::to_obstacles` puts a one-cell obstacle border at 0 and `width + 1`, keeps
//! `y` pointing down, and `planning_point` adds the 1. Their frame is a mirror image of ours,
//! which changes no length and no line of sight.
#![allow(clippy::print_stdout, clippy::print_stderr)]

use grid::{Cell, OccupancyGrid, movingai};
use planners::PlanError;
use planners::graph::{
    AStar, CellPath, CornerRule, GridSearch, Jps, LazyThetaStar, SearchContext, SearchGrid,
    ThetaStar,
};
use rust_robotics_core::{Obstacles, Path2D, Point2D, RoboticsError};
use rust_robotics_planning::a_star::{AStarConfig, AStarPlanner};
use rust_robotics_planning::jps::{JPSConfig, JPSPlanner};
use rust_robotics_planning::lazy_theta_star::{LazyThetaStarConfig, LazyThetaStarPlanner};
use rust_robotics_planning::moving_ai::{MovingAiMap, MovingAiScenario};
use rust_robotics_planning::theta_star::{ThetaStarConfig, ThetaStarPlanner};
use std::fmt::Write as _;
use std::hint::black_box;
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The maps of `grid_search.rs`'s `load()`, in its order: (name, folder under the data dir).
const MAPS: [(&str, &str); 6] = [
    ("arena2", "movingai"),
    ("maze512-1-0", "movingai"),
    ("random512-10-0", "movingai"),
    ("8room_000", "movingai"),
    ("Berlin_0_512", "movingai"),
    ("random1000_20", "synthetic"),
];

/// Relative tolerance for "same length as the Moving AI optimum" (the files print 8
/// decimals); a length differing by more counts as shorter or longer.
const REL_TOL: f64 = 1e-4;

/// Their configuration: 1 cell per metre, no inflation (`robot_radius` 0, what their own
/// Moving AI tests use), heuristic weight 1 (optimal). None of the four planners has a
/// corner-cutting or connectivity option: all are 8-connected and reject a diagonal step
/// unless both side cells are free (`GridMap::is_valid_step`), which is Moving AI's rule.
const THEIR_CONFIG: &str = "resolution 1.0, robot_radius 0.0, heuristic_weight 1.0; \
    8-connected, no corner cutting (fixed in their GridMap::is_valid_step, no option)";
const OUR_CONFIG: &str = "Default params: 8-connected, CornerRule::Strict (no corner \
    cutting), heuristic weight 1, no smoothing; one SearchGrid per map, one SearchContext reused";

struct Options {
    data: PathBuf,
    maps: Vec<String>,
    repeats: usize,
    queries: usize,
}

fn parse_args() -> Result<Options, String> {
    let mut opts = Options {
        data: PathBuf::from("fixtures/data"),
        maps: MAPS.iter().map(|(m, _)| m.to_string()).collect(),
        repeats: 5,
        queries: 50,
    };
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let mut value = || args.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--data" => opts.data = PathBuf::from(value()?),
            "--maps" => {
                opts.maps = value()?.split(',').map(str::to_string).collect();
                for m in &opts.maps {
                    if !MAPS.iter().any(|(name, _)| name == m) {
                        let known: Vec<_> = MAPS.iter().map(|(n, _)| *n).collect();
                        return Err(format!("unknown map {m:?}; known: {}", known.join(",")));
                    }
                }
            }
            "--repeats" | "--queries" => {
                let v = value()?;
                let n: usize = v
                    .parse()
                    .ok()
                    .filter(|&n| n > 0)
                    .ok_or(format!("{flag} must be a positive integer, got {v:?}"))?;
                if flag == "--repeats" {
                    opts.repeats = n;
                } else {
                    opts.queries = n;
                }
            }
            _ => return Err(format!("unknown argument {flag:?}")),
        }
    }
    Ok(opts)
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Algo {
    AStar,
    Jps,
    ThetaStar,
    LazyThetaStar,
}

const ALGOS: [Algo; 4] = [Algo::AStar, Algo::Jps, Algo::ThetaStar, Algo::LazyThetaStar];

impl Algo {
    fn name(self) -> &'static str {
        match self {
            Algo::AStar => "A*",
            Algo::Jps => "JPS",
            Algo::ThetaStar => "Theta*",
            Algo::LazyThetaStar => "Lazy Theta*",
        }
    }

    /// Whether the algorithm promises the 8-connected optimum (A*, JPS); the any-angle
    /// ones should come in at or under it.
    fn optimal(self) -> bool {
        matches!(self, Algo::AStar | Algo::Jps)
    }

    fn ours(self) -> Box<dyn GridSearch> {
        match self {
            Algo::AStar => Box::new(AStar::default()),
            Algo::Jps => Box::new(Jps::default()),
            Algo::ThetaStar => Box::new(ThetaStar::default()),
            Algo::LazyThetaStar => Box::new(LazyThetaStar::default()),
        }
    }
}

/// One of their planners, built from obstacle points (their only grid construction).
enum Theirs {
    AStar(AStarPlanner),
    Jps(JPSPlanner),
    ThetaStar(ThetaStarPlanner),
    LazyThetaStar(LazyThetaStarPlanner),
}

impl Theirs {
    fn build(algo: Algo, obstacles: &Obstacles) -> Result<Self, RoboticsError> {
        // Their validated constructors (`new` panics on bad input by design; see errors).
        Ok(match algo {
            Algo::AStar => Theirs::AStar(AStarPlanner::from_obstacle_points(
                obstacles,
                AStarConfig {
                    resolution: 1.0,
                    robot_radius: 0.0,
                    heuristic_weight: 1.0,
                },
            )?),
            Algo::Jps => Theirs::Jps(JPSPlanner::from_obstacle_points(
                obstacles,
                JPSConfig {
                    resolution: 1.0,
                    robot_radius: 0.0,
                    heuristic_weight: 1.0,
                },
            )?),
            Algo::ThetaStar => Theirs::ThetaStar(ThetaStarPlanner::from_obstacle_points(
                obstacles,
                ThetaStarConfig {
                    resolution: 1.0,
                    robot_radius: 0.0,
                    heuristic_weight: 1.0,
                },
            )?),
            Algo::LazyThetaStar => {
                Theirs::LazyThetaStar(LazyThetaStarPlanner::from_obstacle_points(
                    obstacles,
                    LazyThetaStarConfig {
                        resolution: 1.0,
                        robot_radius: 0.0,
                        heuristic_weight: 1.0,
                    },
                )?)
            }
        })
    }

    /// Plans; the flag is their JPS's "fell back to grid A*" diagnostic (false otherwise).
    fn plan(&self, start: Point2D, goal: Point2D) -> Result<(Path2D, bool), RoboticsError> {
        match self {
            Theirs::AStar(p) => p.plan(start, goal).map(|path| (path, false)),
            Theirs::Jps(p) => p
                .plan_with_diagnostics(start, goal)
                .map(|r| (r.path, r.diagnostics.used_fallback)),
            Theirs::ThetaStar(p) => p.plan(start, goal).map(|path| (path, false)),
            Theirs::LazyThetaStar(p) => p.plan(start, goal).map(|path| (path, false)),
        }
    }
}

/// One benchmark query in both libraries' coordinates.
struct Query {
    /// Moving AI coordinates `(start_x, start_y, goal_x, goal_y)`, y down, for messages.
    movingai: (usize, usize, usize, usize),
    start: Cell,
    goal: Cell,
    their_start: Point2D,
    their_goal: Point2D,
    optimum: f64,
}

struct MapData {
    name: &'static str,
    grid: OccupancyGrid,
    their_map: MovingAiMap,
    queries: Vec<Query>,
}

fn load_map(data: &Path, name: &'static str, dir: &str, per_map: usize) -> MapData {
    let map_path = data.join(dir).join(format!("{name}.map"));
    let scen_path = data.join(dir).join(format!("{name}.map.scen"));
    let grid = movingai::load_map(&map_path).expect("our loader reads the map");
    let ours = movingai::load_scenarios(&scen_path).expect("our loader reads the scenarios");
    let their_map = MovingAiMap::from_file(&map_path).expect("their loader reads the map");
    let theirs = MovingAiScenario::from_file(&scen_path).expect("their loader reads the scen");
    assert_eq!(ours.len(), theirs.len(), "{name}: scenario counts differ");
    let (w, h) = (grid.geometry().width(), grid.geometry().height());
    assert_eq!(
        (their_map.width, their_map.height),
        (w as usize, h as usize)
    );
    // The same passability on every cell, through each library's own loader.
    for y in 0..h {
        for x in 0..w {
            let theirs_free = their_map.is_passable(x as usize, y as usize).unwrap();
            let ours_free = grid.is_free(movingai::to_cell(x, y, h));
            assert_eq!(theirs_free, ours_free, "{name}: cell ({x}, {y}) differs");
        }
    }
    // Evenly spread over the file, which is sorted by bucket: grid_search.rs's selection.
    let n = per_map.min(ours.len());
    let queries = (0..n)
        .map(|i| {
            let (o, t) = (&ours[i * ours.len() / n], &theirs[i * ours.len() / n]);
            let to_cell = |x: usize, y: usize| movingai::to_cell(x as u32, y as u32, h);
            assert_eq!(
                o.start,
                to_cell(t.start_x, t.start_y),
                "{name}: start differs"
            );
            assert_eq!(o.goal, to_cell(t.goal_x, t.goal_y), "{name}: goal differs");
            assert_eq!(
                o.optimal_length, t.optimal_length,
                "{name}: optimum differs"
            );
            let point = |x, y| {
                their_map
                    .planning_point(x, y)
                    .expect("scenario cells are free")
            };
            Query {
                movingai: (t.start_x, t.start_y, t.goal_x, t.goal_y),
                start: o.start,
                goal: o.goal,
                their_start: point(t.start_x, t.start_y),
                their_goal: point(t.goal_x, t.goal_y),
                optimum: o.optimal_length,
            }
        })
        .collect();
    MapData {
        name,
        grid,
        their_map,
        queries,
    }
}

/// Their planner point back to our cell: `(x + 1, y + 1)` with `y` down, see the crate docs.
/// `None` unless both coordinates are whole numbers (their paths join cell centres).
fn their_point_to_cell(p: &Point2D, height: u32) -> Option<Cell> {
    let whole = |v: f64| (v.fract() == 0.0 && v.abs() < 1e9).then_some(v as i64);
    let (x, y_down) = (whole(p.x)? - 1, whole(p.y)? - 1);
    Some(Cell::new(x as i32, height as i32 - 1 - y_down as i32))
}

/// How a path fails to answer the query.
enum Flaw {
    /// Wrong endpoints, a waypoint off a free cell centre, or a segment through a blocked
    /// cell or between two blocked cells touching at a corner.
    Invalid(String),
    /// Every segment is free except that one grazes the corner of a single blocked cell:
    /// allowed under corner cutting, forbidden by Moving AI's rule.
    CornerClip(String),
}

/// Moving AI coordinates of a cell (y down), for messages a reader can check in the file.
fn mai(c: Cell, height: u32) -> String {
    format!("({}, {})", c.x, height as i32 - 1 - c.y)
}

/// Why a path is not a valid answer to the query, or `None` if it is: it must run from the
/// start cell to the goal cell through free cell centres, and every segment must be free
/// under our exact line of sight (`grid`'s closed-cell traversal, no corner cutting, the
/// same as `CornerRule::Strict`). A failing segment is re-checked with
/// `CornerRule::AllowCornerCutting` to tell a corner clip from a crossing.
fn path_flaw(map: &MapData, search: &SearchGrid, cells: &[Cell], q: &Query) -> Option<Flaw> {
    let h = map.grid.geometry().height();
    let (Some(first), Some(last)) = (cells.first(), cells.last()) else {
        return Some(Flaw::Invalid("empty path".into()));
    };
    if *first != q.start || *last != q.goal {
        return Some(Flaw::Invalid(format!(
            "runs {} .. {}, not {} .. {}",
            mai(*first, h),
            mai(*last, h),
            mai(q.start, h),
            mai(q.goal, h)
        )));
    }
    if let Some(&c) = cells.iter().find(|&&c| !map.grid.is_free(c)) {
        return Some(Flaw::Invalid(format!("waypoint {} is blocked", mai(c, h))));
    }
    let mut clip = None;
    for s in cells.windows(2) {
        if map.grid.line_of_sight(s[0], s[1]) {
            continue;
        }
        let what = format!("segment {} -> {}", mai(s[0], h), mai(s[1], h));
        if search.line_of_sight(s[0], s[1], CornerRule::AllowCornerCutting) {
            clip.get_or_insert(Flaw::CornerClip(format!(
                "{what} grazes a blocked cell's corner"
            )));
        } else {
            return Some(Flaw::Invalid(format!(
                "{what} crosses a blocked cell or a diagonal pinch"
            )));
        }
    }
    clip
}

fn euclidean_length(cells: &[Cell]) -> f64 {
    cells
        .windows(2)
        .map(|s| f64::from(s[1].x - s[0].x).hypot(f64::from(s[1].y - s[0].y)))
        // fold, not sum: an empty f64 sum is -0.0.
        .fold(0.0, |a, b| a + b)
}

/// What one query returned, first of its timing runs.
enum Answer {
    Path(Vec<Option<Cell>>, bool),
    Error(String),
    Panic(String),
}

/// Aggregates for one (map, planner, library).
#[derive(Default)]
struct Row {
    n: usize,
    median: Duration,
    mean: Duration,
    solved: usize,
    length_sum: f64,
    equal: usize,
    shorter: usize,
    longer: usize,
    /// Paths with a [`Flaw::Invalid`].
    invalid: usize,
    /// Paths whose only flaw is a [`Flaw::CornerClip`].
    corner_clips: usize,
    failed: usize,
    fallbacks: usize,
    /// A few invalid or failed queries, for the reader to check by hand.
    examples: Vec<String>,
}

fn median(v: &mut [Duration]) -> Duration {
    v.sort();
    v[v.len() / 2]
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(non-string payload)".into())
}

/// Runs every query `repeats` times (median time per query) and scores the first run's
/// path. `solve` returns the time of the planner call alone (not of converting its path).
fn run_queries(
    map: &MapData,
    search: &SearchGrid,
    algo: Algo,
    repeats: usize,
    mut solve: impl FnMut(&Query) -> (Duration, Answer),
) -> Row {
    let mut row = Row {
        n: map.queries.len(),
        ..Row::default()
    };
    let mut per_query = Vec::new();
    for q in &map.queries {
        let mut times = Vec::with_capacity(repeats);
        let mut first = None;
        for _ in 0..repeats {
            let (took, answer) = solve(black_box(q));
            times.push(took);
            first.get_or_insert(answer);
        }
        per_query.push(median(&mut times));
        let (sx, sy, gx, gy) = q.movingai;
        let tag = format!("({sx}, {sy}) -> ({gx}, {gy}) opt {:.4}", q.optimum);
        let cells = match first.expect("repeats >= 1") {
            Answer::Path(cells, fallback) => {
                row.fallbacks += usize::from(fallback);
                cells
            }
            Answer::Error(e) => {
                row.failed += 1;
                row.examples.push(format!("{tag}: error {e}"));
                continue;
            }
            Answer::Panic(e) => {
                row.failed += 1;
                row.examples.push(format!("{tag}: panic {e}"));
                continue;
            }
        };
        row.solved += 1;
        let Some(cells) = cells.into_iter().collect::<Option<Vec<Cell>>>() else {
            row.invalid += 1;
            row.examples
                .push(format!("{tag}: a waypoint is not a cell centre"));
            continue;
        };
        let length = euclidean_length(&cells);
        row.length_sum += length;
        let tol = REL_TOL * q.optimum.max(1.0);
        if length < q.optimum - tol {
            row.shorter += 1;
        } else if length > q.optimum + tol {
            row.longer += 1;
        } else {
            row.equal += 1;
        }
        match path_flaw(map, search, &cells, q) {
            Some(Flaw::Invalid(why)) => {
                row.invalid += 1;
                row.examples
                    .push(format!("{tag}: length {length:.4}, invalid: {why}"));
            }
            Some(Flaw::CornerClip(why)) => {
                row.corner_clips += 1;
                row.examples
                    .push(format!("{tag}: length {length:.4}, {why}"));
            }
            None if algo.optimal() && (length - q.optimum).abs() > tol => {
                row.examples
                    .push(format!("{tag}: valid but length {length:.4}"));
            }
            None => {}
        }
    }
    row.mean = per_query.iter().sum::<Duration>() / per_query.len().max(1) as u32;
    row.median = median(&mut per_query);
    row
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

struct Summary {
    map: &'static str,
    algo: Algo,
    ours: Row,
    theirs: Row,
}

/// Threads for building their planners: their `GridMap` construction scans every obstacle
/// point for every free cell (O(cells x obstacles), minutes on the 1000 x 1000 map), and the
/// four planners each build their own, so they are built side by side.
fn build_threads() -> usize {
    std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(ALGOS.len())
}

/// Builds their four planners (in [`ALGOS`] order) with each build's own time, and the wall
/// time of the lot.
#[allow(clippy::type_complexity)]
fn build_theirs(
    obstacles: &Obstacles,
) -> (Vec<(Result<Theirs, RoboticsError>, Duration)>, Duration) {
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicUsize, Ordering};
    let t = Instant::now();
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<(Result<Theirs, RoboticsError>, Duration)>>> =
        ALGOS.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..build_threads() {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(&algo) = ALGOS.get(i) else { break };
                    let t = Instant::now();
                    let built = Theirs::build(algo, obstacles);
                    *slots[i].lock().unwrap() = Some((built, t.elapsed()));
                }
            });
        }
    });
    let built = slots
        .into_iter()
        .map(|m| m.into_inner().unwrap().expect("every slot is filled"))
        .collect();
    (built, t.elapsed())
}

fn bench_map(map: &MapData, repeats: usize, out: &mut Vec<Summary>) {
    let (w, h) = (map.grid.geometry().width(), map.grid.geometry().height());
    println!(
        "\n## {} ({w} x {h}, {} queries, {repeats} timing runs each)",
        map.name,
        map.queries.len()
    );
    // Preparation, untimed in the rows below: ours converts the grid once for all planners
    // (the bitmap and move masks are built lazily by the first search, forced here).
    let t = Instant::now();
    let search = SearchGrid::new(&map.grid, false).expect("grid fits");
    let mut ctx = SearchContext::new();
    let q0 = &map.queries[0];
    let _ = black_box(AStar::default().search(&search, &mut ctx, q0.start, q0.start));
    let our_prep = t.elapsed();
    let t = Instant::now();
    let obstacles = map.their_map.to_obstacles();
    let their_points = t.elapsed();
    println!(
        "preparation: ours SearchGrid {:.3} ms (shared by all four planners); theirs \
         MovingAiMap::to_obstacles {:.3} ms ({} obstacle points incl. border), then one \
         GridMap per planner,",
        ms(our_prep),
        ms(their_points),
        obstacles.points.len()
    );
    let (theirs_built, build_wall) = build_theirs(&obstacles);
    println!(
        "  built in {:.1} s wall on {} threads (before any timing):",
        build_wall.as_secs_f64(),
        build_threads()
    );
    for (algo, (built, took)) in ALGOS.iter().zip(&theirs_built) {
        match built {
            Ok(_) => println!("  {:<12} {:.1} ms", algo.name(), ms(*took)),
            Err(e) => println!("  {:<12} cannot be built: {e}", algo.name()),
        }
    }
    for (algo, (built, _)) in ALGOS.into_iter().zip(theirs_built) {
        let Ok(theirs_planner) = built else { continue };
        let ours_planner = algo.ours();
        let ours = run_queries(map, &search, algo, repeats, |q| {
            let t = Instant::now();
            let result = panic::catch_unwind(AssertUnwindSafe(|| {
                ours_planner.search(&search, &mut ctx, q.start, q.goal)
            }));
            let took = t.elapsed();
            let answer = match result {
                Ok(Ok(p)) => Answer::Path(p.cells.into_iter().map(Some).collect(), false),
                Ok(Err(e)) => Answer::Error(e.to_string()),
                Err(e) => Answer::Panic(panic_text(&*e)),
            };
            (took, answer)
        });
        let theirs = run_queries(map, &search, algo, repeats, |q| {
            let t = Instant::now();
            let result = panic::catch_unwind(AssertUnwindSafe(|| {
                theirs_planner.plan(q.their_start, q.their_goal)
            }));
            let took = t.elapsed();
            let answer = match result {
                Ok(Ok((p, fallback))) => Answer::Path(
                    p.points
                        .iter()
                        .map(|pt| their_point_to_cell(pt, h))
                        .collect(),
                    fallback,
                ),
                Ok(Err(e)) => Answer::Error(e.to_string()),
                Err(e) => Answer::Panic(panic_text(&*e)),
            };
            (took, answer)
        });
        out.push(Summary {
            map: map.name,
            algo,
            ours,
            theirs,
        });
    }
    let opt_mean = map.queries.iter().map(|q| q.optimum).sum::<f64>() / map.queries.len() as f64;
    println!(
        "\n{:<12} {:<6} {:>12} {:>11} {:>11} {:>10} {:>10} {:>5} {:>5} {:>5} {:>7} {:>5} {:>6}",
        "planner",
        "lib",
        "median ms/q",
        "mean ms/q",
        "speed o/t",
        "mean len",
        "optimum",
        "=opt",
        "<opt",
        ">opt",
        "invalid",
        "clips",
        "failed"
    );
    for s in out.iter().filter(|s| s.map == map.name) {
        for (lib, r) in [("ours", &s.ours), ("theirs", &s.theirs)] {
            let faster = if lib == "ours" {
                format!(
                    "{:.1}x",
                    s.theirs.median.as_secs_f64() / s.ours.median.as_secs_f64()
                )
            } else {
                String::new()
            };
            println!(
                "{:<12} {:<6} {:>12.3} {:>11.3} {:>11} {:>10.3} {:>10.3} {:>5} {:>5} {:>5} {:>7} {:>5} {:>6}",
                s.algo.name(),
                lib,
                ms(r.median),
                ms(r.mean),
                faster,
                r.length_sum / r.solved.max(1) as f64,
                opt_mean,
                r.equal,
                r.shorter,
                r.longer,
                r.invalid,
                r.corner_clips,
                r.failed
            );
            if s.algo == Algo::Jps && lib == "theirs" {
                println!(
                    "{:<12} {:<6} (their JPS always reruns a full grid A* to verify a \
                     valid jump path; it returned the A* path instead on {} of {} queries)",
                    "", "", r.fallbacks, r.n
                );
            }
            for e in r.examples.iter().take(3) {
                println!("{:<12} {:<6}   e.g. {e}", "", "");
            }
            if r.examples.len() > 3 {
                println!("{:<12} {:<6}   ... {} more", "", "", r.examples.len() - 3);
            }
        }
    }
}

/// A bad-input case, run through both libraries' Moving AI loaders and all four planners.
struct Case {
    name: &'static str,
    map: &'static str,
    /// Moving AI `(x, y)`, y down; may lie outside the map.
    start: (i64, i64),
    goal: (i64, i64),
}

const WALLED: &str = "type octile\nheight 5\nwidth 5\nmap\n.....\n.@@@.\n.@.@.\n.@@@.\n.....\n";

const CASES: [Case; 5] = [
    Case {
        name: "start on a blocked cell",
        map: WALLED,
        start: (1, 1),
        goal: (4, 4),
    },
    Case {
        name: "goal outside the map (x = width + 3)",
        map: WALLED,
        start: (0, 0),
        goal: (8, 1),
    },
    Case {
        name: "unreachable goal (walled off)",
        map: WALLED,
        start: (0, 0),
        goal: (2, 2),
    },
    Case {
        name: "empty 0 x 0 map",
        map: "type octile\nheight 0\nwidth 0\nmap\n",
        start: (0, 0),
        goal: (0, 0),
    },
    Case {
        name: "1 x 1 map, start = goal",
        map: "type octile\nheight 1\nwidth 1\nmap\n.\n",
        start: (0, 0),
        goal: (0, 0),
    },
];

fn describe_path(waypoints: usize, length: f64) -> String {
    format!("returned a path ({waypoints} waypoints, length {length:.3})")
}

/// Variant name of an error's `Debug` text: what a caller can `match` on.
fn variant(debug: &str) -> &str {
    debug
        .split(|c: char| !c.is_alphanumeric() && c != '_')
        .next()
        .unwrap_or(debug)
}

fn ours_case(case: &Case, algo: Algo) -> String {
    let run = || -> Result<CellPath, String> {
        let grid = movingai::parse_map(case.map).map_err(|e| {
            format!(
                "typed error at load [GridError::{}] {e}",
                variant(&format!("{e:?}"))
            )
        })?;
        let h = grid.geometry().height() as i64;
        let cell = |(x, y): (i64, i64)| Cell::new(x as i32, (h - 1 - y) as i32);
        let search = SearchGrid::new(&grid, false).map_err(|e| plan_error("at prepare", &e))?;
        let mut ctx = SearchContext::new();
        algo.ours()
            .search(&search, &mut ctx, cell(case.start), cell(case.goal))
            .map_err(|e| plan_error("", &e))
    };
    match panic::catch_unwind(AssertUnwindSafe(run)) {
        Ok(Ok(p)) => describe_path(p.cells.len(), p.cost),
        Ok(Err(e)) => e,
        Err(e) => format!("panic: {}", panic_text(&*e)),
    }
}

fn plan_error(stage: &str, e: &PlanError) -> String {
    let stage = if stage.is_empty() {
        String::new()
    } else {
        format!(" {stage}")
    };
    format!(
        "typed error{stage} [PlanError::{}] {e}",
        variant(&format!("{e:?}"))
    )
}

fn robotics_error(stage: &str, e: &RoboticsError) -> String {
    format!(
        "typed error {stage} [RoboticsError::{}] {e}",
        variant(&format!("{e:?}"))
    )
}

fn theirs_case(case: &Case, algo: Algo) -> String {
    let run = || -> Result<Path2D, String> {
        let map = MovingAiMap::parse_str(case.map).map_err(|e| robotics_error("at load", &e))?;
        let planner =
            Theirs::build(algo, &map.to_obstacles()).map_err(|e| robotics_error("at build", &e))?;
        // Raw planner points, not `planning_point` (which refuses blocked or outside cells
        // itself): the planner's own handling is what is being tested.
        let point = |(x, y): (i64, i64)| Point2D::new((x + 1) as f64, (y + 1) as f64);
        planner
            .plan(point(case.start), point(case.goal))
            .map(|(p, _)| p)
            .map_err(|e| robotics_error("at plan", &e))
    };
    match panic::catch_unwind(AssertUnwindSafe(run)) {
        Ok(Ok(p)) => describe_path(p.points.len(), p.total_length()),
        Ok(Err(e)) => e,
        Err(e) => format!("panic: {}", panic_text(&*e)),
    }
}

/// One line per case when all four planners agree, else one per planner.
fn errors_section() -> Vec<(String, String, String)> {
    println!("\n## Errors (each case under catch_unwind, all four planners of each library)");
    let mut rows = Vec::new();
    for case in &CASES {
        let results: Vec<(Algo, String, String)> = ALGOS
            .iter()
            .map(|&a| (a, ours_case(case, a), theirs_case(case, a)))
            .collect();
        let same = results
            .iter()
            .all(|(_, o, t)| *o == results[0].1 && *t == results[0].2);
        for (algo, ours, theirs) in &results {
            let label = if same {
                format!("{} (all four)", case.name)
            } else {
                format!("{} ({})", case.name, algo.name())
            };
            println!("{label}\n  ours:   {ours}\n  theirs: {theirs}");
            rows.push((label, ours.clone(), theirs.clone()));
            if same {
                break;
            }
        }
    }
    // Their direct constructor on an empty obstacle list (an open area with no obstacle
    // points): a map with nothing in it cannot be built.
    let direct = match panic::catch_unwind(|| {
        AStarPlanner::try_new(&[], &[], AStarConfig::default()).map(|_| ())
    }) {
        Ok(Ok(())) => "built".to_string(),
        Ok(Err(e)) => robotics_error("at build", &e),
        Err(e) => format!("panic: {}", panic_text(&*e)),
    };
    let direct_panicky =
        match panic::catch_unwind(|| AStarPlanner::new(&[], &[], AStarConfig::default())) {
            Ok(_) => "built".to_string(),
            Err(e) => format!("panic: {}", panic_text(&*e)),
        };
    println!(
        "theirs only: AStarPlanner::try_new with no obstacle points: {direct}\n\
         theirs only: AStarPlanner::new with no obstacle points: {direct_panicky}"
    );
    rows
}

fn markdown(summaries: &[Summary], errors: &[(String, String, String)], opts: &Options) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| map | planner | ours ms/query | theirs ms/query | speed ours/theirs | ours mean len | theirs mean len | ours =/</> opt | theirs =/</> opt | ours invalid / clips | theirs invalid / clips |"
    );
    let _ = writeln!(s, "|---|---|---:|---:|---:|---:|---:|---|---|---:|---:|");
    for x in summaries {
        let (o, t) = (&x.ours, &x.theirs);
        let fail = |r: &Row| {
            if r.failed > 0 {
                format!(" ({} failed)", r.failed)
            } else {
                String::new()
            }
        };
        let _ = writeln!(
            s,
            "| {} ({}) | {} | {:.3} | {:.3} | {:.1}x | {:.3} | {:.3} | {}/{}/{}{} | {}/{}/{}{} | {} / {} | {} / {} |",
            x.map,
            o.n,
            x.algo.name(),
            ms(o.median),
            ms(t.median),
            t.median.as_secs_f64() / o.median.as_secs_f64(),
            o.length_sum / o.solved.max(1) as f64,
            t.length_sum / t.solved.max(1) as f64,
            o.equal,
            o.shorter,
            o.longer,
            fail(o),
            t.equal,
            t.shorter,
            t.longer,
            fail(t),
            o.invalid,
            o.corner_clips,
            t.invalid,
            t.corner_clips
        );
    }
    let _ = writeln!(
        s,
        "\nms/query: median over queries of the per-query median of {} runs; speed ours/theirs = \
         their median time / our median time (above 1: ours is faster). =/</> opt: queries whose path length equals / is below / \
         is above the Moving AI 8-connected optimum (relative tolerance {REL_TOL:e}); below is \
         expected for Theta* and Lazy Theta* (any angle) and impossible for a valid A*/JPS path. \
         invalid: wrong endpoints, a waypoint off a free cell centre, or a segment through a \
         blocked cell or a diagonal pinch; clips: paths valid except that a segment grazes one \
         blocked cell's corner (fine with corner cutting, not under Moving AI's rule). Checked \
         with our exact line of sight.",
        opts.repeats
    );
    let _ = writeln!(s, "\n| bad input | ours | theirs |\n|---|---|---|");
    for (case, ours, theirs) in errors {
        let _ = writeln!(s, "| {case} | {ours} | {theirs} |");
    }
    s
}

fn main() {
    let opts = match parse_args() {
        Ok(o) => o,
        Err(e) => {
            eprintln!("rust-robotics-compare: {e}");
            std::process::exit(2);
        }
    };
    // Panics are caught and reported as results; keep the default hook's stderr noise out.
    panic::set_hook(Box::new(|_| {}));
    println!("# PERFORM graph planners vs rust_robotics_planning 0.1.0");
    println!("ours:   planners::graph::{{AStar, Jps, ThetaStar, LazyThetaStar}}; {OUR_CONFIG}");
    println!(
        "theirs: rust_robotics_planning::{{AStarPlanner, JPSPlanner, ThetaStarPlanner, LazyThetaStarPlanner}}; {THEIR_CONFIG}"
    );
    println!(
        "queries: grid_search.rs's selection, {} per map spread over each .scen file; \
         start/goal/optimum and every cell's passability checked equal in both loaders",
        opts.queries
    );
    let mut summaries = Vec::new();
    for &(name, dir) in MAPS
        .iter()
        .filter(|(n, _)| opts.maps.iter().any(|m| m == n))
    {
        let map = load_map(&opts.data, name, dir, opts.queries);
        bench_map(&map, opts.repeats, &mut summaries);
    }
    let errors = errors_section();
    println!("\n## Table (markdown)\n");
    print!("{}", markdown(&summaries, &errors, &opts));
}
