//! Planning problems, plans and the planner trait.

use crate::PlanError;
use grid::{CollisionChecker, Limits, OccupancyGrid, Point, Real};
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
    /// The obstacles grown by the vehicle's footprint radius alone, without the safety
    /// buffer ([`grid::Map::footprint_grid`]), on `grid`'s geometry: where the hull itself
    /// may not go. Planners that measure clearance use it: the hybrid PFM/A*
    /// ([`crate::hybrid::Hybrid`]) repels from it (eq 3.6's `d_o`) and checks its descent
    /// against it, in preference to `checker`, while its A* plans on `grid`. `None` (the
    /// default) means the planning grid; other planners ignore it.
    pub footprint: Option<&'a OccupancyGrid>,
    /// Bounds on what planning may place and loop over: the sampling planners refuse a
    /// node count, neighbour count or iteration budget over them, and cap the budgets they
    /// derive from the map at them ([`Limits::DEFAULT`] unless set).
    pub limits: Limits,
}

impl std::fmt::Debug for Problem<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Problem")
            .field("grid", self.grid.geometry())
            .field("exact_checker", &self.checker.is_some())
            .field("start", &self.start)
            .field("goal", &self.goal)
            .field("goal_tolerance", &self.goal_tolerance)
            .field("footprint", &self.footprint.map(|f| f.geometry()))
            .field("limits", &self.limits)
            .finish()
    }
}

impl<'a> Problem<'a> {
    /// A problem on `grid` with no exact checker, no footprint grid and zero goal
    /// tolerance; the `with_…` methods set those.
    ///
    /// ```
    /// use grid::{Obstacle, OccupancyGrid, Point, ShapeChecker};
    /// use planners::Problem;
    /// let grid = OccupancyGrid::from_ascii("....\n.#..\n....", Point::origin(), 1.0)?;
    /// let wall = Obstacle::Rectangle { min: [1.0, 1.0], max: [2.0, 2.0] };
    /// let shapes = ShapeChecker::new(&[wall], 0.0, grid.geometry().bounds())?;
    /// let problem = Problem::new(&grid, Point::new(0.5, 0.5), Point::new(3.5, 2.5))
    ///     .with_checker(&shapes)
    ///     .with_footprint(&grid)
    ///     .with_goal_tolerance(0.25);
    /// assert!(problem.checker.is_some() && problem.footprint.is_some());
    /// assert_eq!(problem.goal_tolerance, 0.25);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(grid: &'a OccupancyGrid, start: Point, goal: Point) -> Self {
        Self {
            grid,
            checker: None,
            start,
            goal,
            goal_tolerance: 0.0,
            footprint: None,
            limits: Limits::DEFAULT,
        }
    }

    /// The problem planned within `limits` ([`Problem::limits`]).
    pub fn with_limits(self, limits: Limits) -> Self {
        Self { limits, ..self }
    }

    /// The problem with `checker` as its exact free-space test ([`Problem::checker`]).
    pub fn with_checker(self, checker: &'a dyn CollisionChecker) -> Self {
        Self {
            checker: Some(checker),
            ..self
        }
    }

    /// The problem with `footprint` as its footprint grid ([`Problem::footprint`]).
    pub fn with_footprint(self, footprint: &'a OccupancyGrid) -> Self {
        Self {
            footprint: Some(footprint),
            ..self
        }
    }

    /// The problem with goal tolerance `tolerance`, metres ([`Problem::goal_tolerance`]).
    pub fn with_goal_tolerance(self, tolerance: Real) -> Self {
        Self {
            goal_tolerance: tolerance,
            ..self
        }
    }

    /// The free-space test of continuous-space planners: the exact checker if there is
    /// one, else the grid.
    pub(crate) fn collision_checker(&self) -> &'a dyn CollisionChecker {
        match self.checker {
            Some(c) => c,
            None => self.grid,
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
    /// Traps the planner escaped on the way (the potential fields: basins filled by
    /// [`crate::pfm::Pfm`], hand-overs to the A* path by [`crate::hybrid::Hybrid`]); 0
    /// for the other planners.
    pub escapes: u64,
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
    /// What the planner explored, for drawing: recorded by [`Planner::plan_traced`], or by
    /// [`Planner::plan`] when the planner's `record_explored` parameter asks.
    pub trace: Option<Trace>,
}

/// What a planner explored on the way to its plan, in world coordinates, for drawing.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Trace {
    /// Edges `[parent, child]` of a search tree: a graph search's expansions, an RRT's
    /// tree (RRT-Connect: both trees).
    Tree(Vec<[Point; 2]>),
    /// Edges of a probabilistic roadmap, each once.
    Roadmap(Vec<[Point; 2]>),
    /// A sampled vector field: per cell with a non-zero force, a segment from the cell
    /// centre 0.8 cell long along the force direction (draw as arrows).
    Field(Vec<[Point; 2]>),
}

impl Trace {
    /// The segments, whatever they stand for.
    pub fn segments(&self) -> &[[Point; 2]] {
        match self {
            Self::Tree(s) | Self::Roadmap(s) | Self::Field(s) => s,
        }
    }
}

impl Plan {
    /// A plan through `waypoints`, its length computed, with `stats`.
    pub fn from_waypoints(waypoints: Vec<Point>, stats: PlanStats) -> Self {
        let length = path_length(&waypoints);
        Self {
            waypoints,
            length,
            stats,
            trace: None,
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
    grid::polyline_length(points)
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

    /// Plans as [`Planner::plan`] does (the same path) and records in [`Plan::trace`] what
    /// there is to draw: the sampling planners' trees and roadmaps, the potential field
    /// planners' vector fields, whatever their `record_explored` parameter says. By
    /// default (the graph searches, whose expansions are recorded only when their
    /// `record_explored` asks) the same as [`Planner::plan`].
    ///
    /// ```
    /// use grid::{OccupancyGrid, Point};
    /// use planners::{Problem, Trace, registry};
    /// let grid = OccupancyGrid::from_ascii("......\n..##..\n......", Point::origin(), 1.0)?;
    /// let problem = Problem::new(&grid, Point::new(0.5, 1.5), Point::new(5.5, 1.5));
    /// let rrt = registry::build("rrt", &[("seed", "4")])?;
    /// let traced = rrt.plan_traced(&problem)?;
    /// assert!(matches!(traced.trace, Some(Trace::Tree(_))));
    /// assert_eq!(traced.waypoints, rrt.plan(&problem)?.waypoints);
    /// assert!(registry::build("astar", &[])?.plan_traced(&problem)?.trace.is_none());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// As [`Planner::plan`].
    fn plan_traced(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        self.plan(problem)
    }

    /// The parameters whose value depends on the problem, as this planner resolves them
    /// for `problem`: the budgets left at 0 ("derive from the map", see
    /// [`crate::budget`]). Empty by default, and for parameters given explicitly.
    ///
    /// ```
    /// use grid::{OccupancyGrid, Point};
    /// use planners::{Problem, registry};
    /// let grid = OccupancyGrid::from_ascii("........\n........", Point::origin(), 1.0)?;
    /// let problem = Problem::new(&grid, Point::new(0.5, 0.5), Point::new(7.5, 1.5));
    /// let derived = registry::build("rrt", &[])?.derived(&problem);
    /// assert_eq!(derived[0].name, "iterations");
    /// assert_eq!(derived[0].value.as_integer(), Some(3000)); // 16 cells: the minimum
    /// assert!(registry::build("rrt", &[("iterations", "50")])?.derived(&problem).is_empty());
    /// assert!(registry::build("astar", &[])?.derived(&problem).is_empty());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    fn derived(&self, _problem: &Problem<'_>) -> Vec<crate::budget::Derived> {
        Vec::new()
    }

    /// Checks the counts and budgets the parameters set (nodes, neighbours, iterations)
    /// against `limits`, as [`Planner::plan`] does before allocating, so that a scenario
    /// or command line can refuse them when it is read. By default (planners whose
    /// memory follows the grid, already bounded by [`grid::Limits::max_cells`]) `Ok`.
    ///
    /// ```
    /// use grid::{Limit, Limits};
    /// use planners::{PlanError, registry};
    /// let prm = registry::build("prm", &[("nodes", "2147483648")])?;
    /// let Err(PlanError::Limit(e)) = prm.check_limits(&Limits::DEFAULT) else { panic!() };
    /// assert_eq!(e.limit, Limit::Nodes);
    /// assert!(registry::build("astar", &[])?.check_limits(&Limits::DEFAULT).is_ok());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// [`PlanError::Limit`] naming the limit and the flag that raises it.
    fn check_limits(&self, _limits: &grid::Limits) -> Result<(), PlanError> {
        Ok(())
    }
}
