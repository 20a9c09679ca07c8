//! Planning problems, plans and the planner trait.

use crate::PlanError;
use grid::{CollisionChecker, OccupancyGrid, Point, Real};
use std::time::Duration;

/// One planning query.
#[derive(Clone, Copy)]
pub struct Problem<'a> {
    /// The (already inflated) occupancy grid. Graph planners search its cells.
    pub grid: &'a OccupancyGrid,
    /// Exact free-space queries for planners that work in continuous space (sampling
    /// planners, smoothing). `None` means: use the grid, treating every non-free cell as a
    /// solid square.
    pub checker: Option<&'a dyn CollisionChecker>,
    /// Start position, world frame, metres.
    pub start: Point,
    /// Goal position, world frame, metres.
    pub goal: Point,
    /// A plan may end anywhere within this distance of the goal (metres). Graph planners
    /// always end in the goal's cell and then at the goal itself.
    pub goal_tolerance: Real,
}

impl std::fmt::Debug for Problem<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Problem")
            .field("grid", self.grid.geometry())
            .field("exact_checker", &self.checker.is_some())
            .field("start", &self.start)
            .field("goal", &self.goal)
            .field("goal_tolerance", &self.goal_tolerance)
            .finish()
    }
}

impl<'a> Problem<'a> {
    /// A problem on `grid` with no exact checker and zero goal tolerance.
    pub fn new(grid: &'a OccupancyGrid, start: Point, goal: Point) -> Self {
        Self {
            grid,
            checker: None,
            start,
            goal,
            goal_tolerance: 0.0,
        }
    }

    /// Checks that start, goal and tolerance are finite and the tolerance non-negative.
    ///
    /// # Errors
    /// [`PlanError::NonFinite`] or [`PlanError::InvalidParameter`].
    pub fn validate(&self) -> Result<(), PlanError> {
        if !(self.start.x.is_finite() && self.start.y.is_finite()) {
            return Err(PlanError::NonFinite { what: "start" });
        }
        if !(self.goal.x.is_finite() && self.goal.y.is_finite()) {
            return Err(PlanError::NonFinite { what: "goal" });
        }
        if !self.goal_tolerance.is_finite() {
            return Err(PlanError::NonFinite {
                what: "goal tolerance",
            });
        }
        if self.goal_tolerance < 0.0 {
            return Err(PlanError::InvalidParameter {
                name: "goal_tolerance",
                value: self.goal_tolerance.to_string(),
                reason: "must be >= 0",
            });
        }
        Ok(())
    }
}

/// Counters a planner reports with its plan.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlanStats {
    /// Wall-clock planning time.
    pub wall_time: Duration,
    /// Nodes expanded (graph planners) or tree/roadmap nodes added (sampling planners).
    pub expansions: u64,
    /// Random samples drawn (sampling planners; 0 otherwise).
    pub samples: u64,
    /// Main-loop iterations (descent steps for potential fields).
    pub iterations: u64,
}

/// A planner's answer: a polyline from the start to (within tolerance of) the goal.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Plan {
    /// Waypoints in world coordinates, metres; the first is the start.
    pub waypoints: Vec<Point>,
    /// Polyline length, metres.
    pub length: Real,
    /// Counters and timing.
    pub stats: PlanStats,
    /// Edges of the explored tree or roadmap, recorded only when a planner's parameters ask
    /// for it (for drawing).
    pub explored: Option<Vec<[Point; 2]>>,
}

impl Plan {
    /// A plan through `waypoints`, its length computed, with `stats`.
    pub fn from_waypoints(waypoints: Vec<Point>, stats: PlanStats) -> Self {
        let length = path_length(&waypoints);
        Self {
            waypoints,
            length,
            stats,
            explored: None,
        }
    }
}

/// Length of a polyline, metres.
///
/// ```
/// use grid::Point;
/// let l = planners::path_length(&[Point::new(0.0, 0.0), Point::new(3.0, 4.0), Point::new(3.0, 5.0)]);
/// assert_eq!(l, 6.0);
/// ```
pub fn path_length(points: &[Point]) -> Real {
    // Not `sum()`: an empty f64 sum is -0.0.
    points
        .windows(2)
        .map(|w| (w[1] - w[0]).norm())
        .fold(0.0, |total, l| total + l)
}

/// Every planner of the workspace: graph, sampling, potential field and hybrid.
///
/// Planners are configured at construction (their `…Params`) and are immutable while
/// planning; random planners carry their seed in their parameters, so the same problem and
/// parameters give a bit-identical plan.
pub trait Planner {
    /// Short name as used on the command line, e.g. `"astar"` or `"rrt-star"`.
    fn name(&self) -> &str;

    /// Plans a path for `problem`.
    ///
    /// # Errors
    /// [`PlanError`] says why no path was returned.
    fn plan(&self, problem: &Problem<'_>) -> Result<Plan, PlanError>;
}
