//! Sampling-based planners: [`Rrt`], [`RrtStar`], [`RrtConnect`], [`Prm`] and [`PrmStar`],
//! plus the multi-query [`Roadmap`] behind the two PRMs.
//!
//! All of them work in continuous space against a [`grid::CollisionChecker`]: the
//! problem's exact checker when it has one (a [`grid::ShapeChecker`] over the parry shapes,
//! resolution-independent), otherwise the occupancy grid itself (cells as closed squares,
//! exact supercover traversal). Every edge they keep has passed `segment_free`, so returned
//! paths are collision-free by the checker's exact test, start at the start and end at the
//! goal (or, for [`Rrt`] and [`RrtStar`] with a positive goal tolerance, within it).
//!
//! Randomness comes from a [`rand::rngs::ChaCha8Rng`] seeded from each
//! planner's `seed` parameter, and nothing iterates a hash map, so the same problem and
//! parameters give a bit-identical plan on every platform. Nearest-neighbour and radius
//! queries use a kiddo k-d tree (never a linear scan). Kiddo over rstar: the trees here
//! grow one i.i.d. sample at a time, which keeps kiddo's unbalanced mutable tree balanced
//! in expectation, so rstar's rebalancing inserts buy nothing, and its nearest queries
//! measured 3-8x slower on 40 000 points (`benches/sampling.rs`, group `nearest_40k`).
//!
//! ```
//! use grid::{CollisionChecker, Obstacle, OccupancyGrid, CellState, GridGeometry, Point, ShapeChecker};
//! use planners::{Planner, Problem, sampling::{Rrt, RrtParams}};
//!
//! let geometry = GridGeometry::new(Point::new(-0.5, -0.5), 1.0, 50, 100)?;
//! let grid = OccupancyGrid::new(geometry, CellState::Free)?;
//! let wall = Obstacle::Rectangle { min: [0.0, 45.0], max: [40.0, 50.0] };
//! let checker = ShapeChecker::new(&[wall], 2.0, geometry.bounds())?;
//! let problem = Problem::new(&grid, Point::new(0.0, 0.0), Point::new(49.0, 99.0))
//!     .with_checker(&checker);
//! let params = RrtParams { seed: 3, ..RrtParams::default() };
//! let plan = Rrt::new(params.clone())?.plan(&problem)?;
//! assert_eq!(plan.waypoints.first(), Some(&problem.start));
//! assert_eq!(plan.waypoints.last(), Some(&problem.goal));
//! assert!(plan.waypoints.windows(2).all(|w| checker.segment_free(w[0], w[1])));
//! // Same seed, same path, bit for bit.
//! assert_eq!(Rrt::new(params)?.plan(&problem)?.waypoints, plan.waypoints);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod primitives;
mod prm;
mod roadmap;
mod rrt;
mod rrt_connect;
mod rrt_star;

pub use prm::{Prm, PrmParams, PrmStar, PrmStarParams};
pub use roadmap::{Roadmap, RoadmapStats};
pub use rrt::{Rrt, RrtParams};
pub use rrt_connect::{RrtConnect, RrtConnectParams};
pub use rrt_star::{RrtStar, RrtStarParams, RrtStarSolution};
