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

/// Where a tree has a node within one step: a bitmap over the sampling box in square cells
/// of side `step / 3`, where a cell is marked once a node lies in it or in one of its eight
/// neighbours. Every point of a marked cell is then within `2·√2/3·step ≈ 0.94·step` of
/// that node, so the tree's nearest node is within one step of it.
///
/// RRT and RRT-Connect use it to skip a blocked sample without a nearest query: when the
/// nearest node is within one step the extension would end at the sample itself, and a
/// segment ending in a blocked point is never free. The outcome is the one the full
/// extension would have (a trapped step), so plans do not change; only the k-d tree query
/// and the segment check are saved (a quarter of the samples on Moving AI arena2). A finer
/// disc-shaped stencil covered more but cost more to mark than it saved there.
#[derive(Clone, Debug)]
pub(crate) struct Reach {
    lo: Point,
    inv_cell: Real,
    width: usize,
    height: usize,
    marked: Vec<bool>,
}

impl Reach {
    /// Largest bitmap kept; a finer one (a tiny step on a big map) is not worth its memory,
    /// and [`Reach::new`] returns `None`.
    const MAX_CELLS: usize = 1 << 20;

    pub(crate) fn new((lo, hi): (Point, Point), step: Real) -> Option<Self> {
        let inv_cell = 3.0 / step;
        let cells = |extent: Real| ((extent * inv_cell).ceil() as usize).max(1);
        let (width, height) = (cells(hi.x - lo.x), cells(hi.y - lo.y));
        let len = width.checked_mul(height)?;
        (len <= Self::MAX_CELLS).then(|| Self {
            lo,
            inv_cell,
            width,
            height,
            marked: vec![false; len],
        })
    }

    #[inline]
    fn cell(&self, p: Point) -> (usize, usize) {
        // Clamped: points on the far edge of the box belong to the last cell.
        let ix = ((p.x - self.lo.x) * self.inv_cell).floor().max(0.0) as usize;
        let iy = ((p.y - self.lo.y) * self.inv_cell).floor().max(0.0) as usize;
        (ix.min(self.width - 1), iy.min(self.height - 1))
    }

    /// Records a node at `p`.
    pub(crate) fn mark(&mut self, p: Point) {
        let (ix, iy) = self.cell(p);
        for y in iy.saturating_sub(1)..=(iy + 1).min(self.height - 1) {
            let row = y * self.width;
            for x in ix.saturating_sub(1)..=(ix + 1).min(self.width - 1) {
                self.marked[row + x] = true;
            }
        }
    }

    /// Whether some recorded node is certainly within one step of `p`.
    #[inline]
    pub(crate) fn within_step(&self, p: Point) -> bool {
        let (ix, iy) = self.cell(p);
        self.marked[iy * self.width + ix]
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reach_marks_only_points_within_one_step_of_a_node() {
        let bounds = (Point::new(-3.0, 2.0), Point::new(97.0, 62.0));
        let step = 7.5;
        let mut reach = Reach::new(bounds, step).expect("small bitmap");
        let sampler = BoxSampler::new(bounds);
        let mut rng = rng_from_seed(11);
        let mut nodes = Vec::new();
        let mut covered = 0;
        for round in 0..40 {
            let p = sampler.sample(&mut rng);
            reach.mark(p);
            nodes.push(p);
            for _ in 0..500 {
                let q = sampler.sample(&mut rng);
                let d = nodes
                    .iter()
                    .map(|n| (n - q).norm())
                    .fold(Real::INFINITY, Real::min);
                if reach.within_step(q) {
                    assert!(
                        d <= step,
                        "round {round}: marked {q} is {d} m from the tree"
                    );
                    covered += 1;
                } else {
                    // No node in the 3 x 3 cells around q: each is a whole cell away.
                    assert!(
                        d >= step / 3.0 - 1e-9,
                        "unmarked {q} is {d} m from the tree"
                    );
                }
            }
        }
        assert!(covered > 2000, "the test exercises marked cells: {covered}");
        // Points on the far edges of the box map into the last cells.
        reach.mark(bounds.1);
        assert!(reach.within_step(bounds.1));
        // A bitmap past the size limit is not built.
        assert!(Reach::new((Point::origin(), Point::new(1e4, 1e4)), 0.01).is_none());
    }
}
