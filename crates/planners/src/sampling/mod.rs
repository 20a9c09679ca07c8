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
//! let mut problem = Problem::new(&grid, Point::new(0.0, 0.0), Point::new(49.0, 99.0));
//! problem.checker = Some(&checker);
//! let params = RrtParams { seed: 3, ..RrtParams::default() };
//! let plan = Rrt::new(params.clone())?.plan(&problem)?;
//! assert_eq!(plan.waypoints.first(), Some(&problem.start));
//! assert_eq!(plan.waypoints.last(), Some(&problem.goal));
//! assert!(plan.waypoints.windows(2).all(|w| checker.segment_free(w[0], w[1])));
//! // Same seed, same path, bit for bit.
//! assert_eq!(Rrt::new(params)?.plan(&problem)?.waypoints, plan.waypoints);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub(crate) mod index;
mod prm;
mod rrt;
mod rrt_connect;
mod rrt_star;

pub use prm::{Prm, PrmParams, PrmStar, PrmStarParams, Roadmap, RoadmapStats};
pub use rrt::{Rrt, RrtParams};
pub use rrt_connect::{RrtConnect, RrtConnectParams};
pub use rrt_star::{RrtStar, RrtStarParams, RrtStarSolution};

use crate::{PlanError, Problem};
use grid::{CollisionChecker, Point, Real};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

/// The checker a sampling planner uses for `problem`: its exact checker, else its grid.
pub(crate) fn checker_of<'a>(problem: &Problem<'a>) -> &'a dyn CollisionChecker {
    match problem.checker {
        Some(c) => c,
        None => problem.grid,
    }
}

/// Validates the problem and that start and goal are free.
pub(crate) fn check_endpoints(
    problem: &Problem<'_>,
    checker: &dyn CollisionChecker,
) -> Result<(), PlanError> {
    problem.validate()?;
    if !checker.point_free(problem.start) {
        return Err(PlanError::StartBlocked {
            start: problem.start,
        });
    }
    if !checker.point_free(problem.goal) {
        return Err(PlanError::GoalBlocked { goal: problem.goal });
    }
    Ok(())
}

/// Uniform samples in an axis-aligned box.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BoxSampler {
    lo: Point,
    size: grid::Vector,
}

impl BoxSampler {
    pub(crate) fn new((lo, hi): (Point, Point)) -> Self {
        Self { lo, size: hi - lo }
    }

    /// Area of the box, square metres.
    pub(crate) fn area(&self) -> Real {
        self.size.x * self.size.y
    }

    #[inline]
    pub(crate) fn sample(&self, rng: &mut ChaCha8Rng) -> Point {
        let u: Real = rng.random();
        let v: Real = rng.random();
        Point::new(self.lo.x + u * self.size.x, self.lo.y + v * self.size.y)
    }
}

pub(crate) fn rng_from_seed(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// The point `step` metres from `from` towards `to`, or `to` itself when closer.
#[inline]
pub(crate) fn steer(from: Point, to: Point, distance: Real, step: Real) -> Point {
    if distance <= step {
        to
    } else {
        from + (to - from) * (step / distance)
    }
}

/// Waypoints from the root to `leaf` by following `parent` links (the root is its own
/// parent).
pub(crate) fn trace_to_root(nodes: &[Point], parent: &[u32], leaf: u32) -> Vec<Point> {
    let mut path = vec![nodes[leaf as usize]];
    let mut i = leaf;
    while parent[i as usize] != i {
        i = parent[i as usize];
        path.push(nodes[i as usize]);
    }
    path.reverse();
    path
}

pub(crate) fn check_positive(name: &'static str, value: Real) -> Result<(), PlanError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(PlanError::InvalidParameter {
            name,
            value: value.to_string(),
            reason: "must be a finite number > 0",
        })
    }
}

pub(crate) fn check_probability(name: &'static str, value: Real) -> Result<(), PlanError> {
    if (0.0..=1.0).contains(&value) {
        Ok(())
    } else {
        Err(PlanError::InvalidParameter {
            name,
            value: value.to_string(),
            reason: "must be a probability in [0, 1]",
        })
    }
}

pub(crate) fn check_count(name: &'static str, value: u64, max: u64) -> Result<(), PlanError> {
    if (1..=max).contains(&value) {
        Ok(())
    } else {
        Err(PlanError::InvalidParameter {
            name,
            value: value.to_string(),
            reason: "must be at least 1 and at most 4000000000",
        })
    }
}

/// Largest node count the `u32` node indices allow (with room for start and goal).
pub(crate) const MAX_NODES: u64 = 4_000_000_000;

macro_rules! register {
    ($planner:ty, $params:ty, $name:literal, $summary:literal) => {
        impl crate::registry::RegisteredPlanner for $planner {
            const NAME: &'static str = $name;
            const SUMMARY: &'static str = $summary;
            type Params = $params;
            fn from_params(params: $params) -> Result<Self, PlanError> {
                Self::new(params)
            }
        }
    };
}

register!(
    Rrt,
    RrtParams,
    "rrt",
    "RRT with goal bias: step (connection distance), iteration budget, seed"
);
register!(
    RrtStar,
    RrtStarParams,
    "rrt-star",
    "RRT*: rewiring radius shrinking as (log n / n)^(1/2), optional anytime improvement"
);
register!(
    RrtConnect,
    RrtConnectParams,
    "rrt-connect",
    "RRT-Connect: two trees grown towards each other"
);
register!(
    Prm,
    PrmParams,
    "prm",
    "PRM: nodes, maximum neighbour distance and count (Tables 2.1, 7.2)"
);
register!(
    PrmStar,
    PrmStarParams,
    "prm-star",
    "PRM*: Karaman-Frazzoli connection radius"
);
