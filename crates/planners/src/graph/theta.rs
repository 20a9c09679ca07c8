//! Any-angle search: Theta* (Nash, Daniel, Koenig and Felner 2007) and Lazy Theta* (Nash,
//! Koenig and Tovey 2010), with exact grid line of sight between cell centres.

use super::query::{
    CellPath, Found, GridSearch, Output, budget_error, endpoints, finish, plan_world, reconstruct,
};
use super::space::{
    CornerRule, DIAGONAL_UNIT, NONE, Node, SearchContext, SearchGrid, UNIT, UNIT_F,
};
use crate::check::check_non_negative;
use crate::{Plan, PlanError, Planner, Problem};
use grid::{Cell, CollisionChecker, Real};
use serde::{Deserialize, Serialize};

/// Where Theta*'s line of sight comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LineOfSight {
    /// Exact traversal of the grid's cells (closed squares, the corner rule). Paths are free
    /// on the grid.
    #[default]
    Grid,
    /// The problem's exact [`CollisionChecker`](grid::CollisionChecker) between cell centres
    /// (for example the true inflated shapes of a map): path vertices are still free cell
    /// centres, but segments may cross cells the rasteriser blocked if the shapes leave
    /// room. Every segment, including one-cell moves, is checked. Requires
    /// [`Problem::checker`].
    Exact,
}

/// Parameters of [`ThetaStar`] and [`LazyThetaStar`]. The search is 8-connected; the cost
/// layer is ignored (lengths only).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ThetaStarParams {
    /// Line of sight by grid traversal or by the problem's exact checker. Default
    /// [`LineOfSight::Grid`].
    pub line_of_sight: LineOfSight,
    /// Whether moves and grid lines of sight may clip the corner of one blocked cell (never
    /// pass between two). Default false ([`CornerRule::Strict`]).
    pub corner_cutting: bool,
    /// Multiplier on the Euclidean heuristic. Default 1.
    pub heuristic_weight: Real,
    /// Whether unknown cells are traversable. Default false.
    pub unknown_is_free: bool,
    /// Give up after this many expansions; 0 (the default) means no limit.
    pub max_expansions: u64,
    /// Shortcut the path by line of sight after the search. Default false.
    pub smooth: bool,
    /// Record the explored edges (parent to node) in [`Plan::trace`]
    /// ([`Trace::Tree`](crate::Trace::Tree)). Default false.
    pub record_explored: bool,
}

impl Default for ThetaStarParams {
    fn default() -> Self {
        Self {
            line_of_sight: LineOfSight::Grid,
            corner_cutting: false,
            heuristic_weight: 1.0,
            unknown_is_free: false,
            max_expansions: 0,
            smooth: false,
            record_explored: false,
        }
    }
}

impl ThetaStarParams {
    /// Checks every field's range.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), PlanError> {
        check_non_negative("heuristic_weight", self.heuristic_weight)
    }

    fn rule(&self) -> CornerRule {
        CornerRule::from_corner_cutting(self.corner_cutting)
    }

    fn plan(&self, problem: &Problem<'_>, lazy: bool) -> Result<Plan, PlanError> {
        let mut out = Output::new(self.unknown_is_free, false, self.smooth, self.rule());
        match self.line_of_sight {
            LineOfSight::Grid => plan_world(problem, out, |grid, ctx, start, goal| {
                theta_search(grid, ctx, start, goal, self, lazy, None)
            }),
            LineOfSight::Exact => {
                let checker = problem.checker.ok_or(PlanError::InvalidParameter {
                    name: "line_of_sight",
                    value: "exact".into(),
                    reason: "needs an exact collision checker in the problem",
                })?;
                out.checker = Some(checker);
                plan_world(problem, out, |grid, ctx, start, goal| {
                    theta_search(grid, ctx, start, goal, self, lazy, Some(checker))
                })
            }
        }
    }
}

/// Theta* (Nash, Daniel, Koenig and Felner 2007): A* on the 8-connected grid where a node's
/// parent may be any earlier node in line of sight, so paths are not confined to 45-degree
/// headings. Each generated node tests line of sight to its would-be grandparent.
///
/// Not guaranteed to find the shortest any-angle path, but its paths are free under the
/// corner rule and in practice never longer than the 8-connected optimum.
///
/// ```
/// use grid::{OccupancyGrid, Point};
/// use planners::{Planner, Problem, graph::ThetaStar};
/// let grid = OccupancyGrid::from_ascii(&format!("{0}\n{0}\n{0}", ".".repeat(10)), Point::origin(), 1.0)?;
/// let problem = Problem::new(&grid, Point::new(0.5, 0.5), Point::new(9.5, 2.5));
/// let plan = ThetaStar::default().plan(&problem)?;
/// // One straight segment, shorter than any 8-connected path (7 + 2 sqrt 2 = 9.83).
/// assert_eq!(plan.waypoints.len(), 2);
/// assert!((plan.length - 85f64.sqrt()).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ThetaStar {
    params: ThetaStarParams,
}

/// Lazy Theta* (Nash, Koenig and Tovey 2010): Theta* that assumes line of sight when it
/// generates a node and checks it only when the node is expanded, falling back to the best
/// expanded neighbour; far fewer line-of-sight checks for paths of the same quality.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LazyThetaStar {
    params: ThetaStarParams,
}

macro_rules! theta_common {
    ($ty:ident, $name:literal, $lazy:literal) => {
        impl $ty {
            /// A planner with `params`.
            ///
            /// # Errors
            /// [`PlanError::InvalidParameter`] for an out-of-range parameter.
            pub fn new(params: ThetaStarParams) -> Result<Self, PlanError> {
                params.validate()?;
                Ok(Self { params })
            }

            /// The parameters.
            pub fn params(&self) -> &ThetaStarParams {
                &self.params
            }

            /// As [`GridSearch::search`], with every segment checked by `checker` between
            /// cell centres ([`LineOfSight::Exact`]) instead of grid line of sight.
            ///
            /// # Errors
            /// As [`GridSearch::search`].
            pub fn search_with_checker(
                &self,
                grid: &SearchGrid,
                ctx: &mut SearchContext,
                start: Cell,
                goal: Cell,
                checker: &dyn CollisionChecker,
            ) -> Result<CellPath, PlanError> {
                theta_search(grid, ctx, start, goal, &self.params, $lazy, Some(checker))
            }
        }

        impl GridSearch for $ty {
            fn search(
                &self,
                grid: &SearchGrid,
                ctx: &mut SearchContext,
                start: Cell,
                goal: Cell,
            ) -> Result<CellPath, PlanError> {
                theta_search(grid, ctx, start, goal, &self.params, $lazy, None)
            }
        }

        impl Planner for $ty {
            fn name(&self) -> &str {
                $name
            }

            fn plan(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
                self.params.plan(problem, $lazy)
            }
        }
    };
}

theta_common!(ThetaStar, "theta-star", false);
theta_common!(LazyThetaStar, "lazy-theta-star", true);

/// Fixed-point Euclidean cost between two padded cells, rounded up.
#[inline]
fn distance_cost(grid: &SearchGrid, a: u32, b: u32) -> u64 {
    let ((ax, ay), (bx, by)) = (grid.coords(a), grid.coords(b));
    let (dx, dy) = ((bx - ax) as Real, (by - ay) as Real);
    ((dx * dx + dy * dy).sqrt() * UNIT_F).ceil() as u64
}

fn theta_search(
    grid: &SearchGrid,
    ctx: &mut SearchContext,
    start: Cell,
    goal: Cell,
    params: &ThetaStarParams,
    lazy: bool,
    checker: Option<&dyn CollisionChecker>,
) -> Result<CellPath, PlanError> {
    let (s, g) = endpoints(grid, start, goal)?;
    let rule = params.rule();
    let found = match checker {
        None => {
            let los = |a: u32, b: u32| {
                let ((ax, ay), (bx, by)) = (grid.coords(a), grid.coords(b));
                grid.los_from(a, bx - ax, by - ay, rule)
            };
            theta_loop(grid, ctx, s, g, params, lazy, los, |_, _| true)?
        }
        Some(checker) => {
            let geo = grid.geometry();
            let free = |a: u32, b: u32| {
                checker.segment_free(geo.cell_center(grid.cell(a)), geo.cell_center(grid.cell(b)))
            };
            theta_loop(grid, ctx, s, g, params, lazy, free, free)?
        }
    };
    Ok(finish(grid, found, 0.0))
}

/// Lazy Theta*'s SetVertex repair: the closed neighbour `m` of `n` (legal moves `mask`)
/// with a free step to `n` that gives `n` the smallest cost, as `(g(m) + step, m)`;
/// `(u64::MAX, NONE)` if there is none.
#[inline]
fn best_closed_neighbour(
    ctx: &SearchContext,
    mask: u8,
    offsets: &[isize; 8],
    closed: u32,
    n: u32,
    step_ok: &impl Fn(u32, u32) -> bool,
) -> (u64, u32) {
    let mut best = (u64::MAX, NONE);
    let mut bits = mask;
    while bits != 0 {
        let d = bits.trailing_zeros() as usize;
        bits &= bits - 1;
        let m = (n as isize + offsets[d]) as u32;
        let nb = ctx.nodes[m as usize];
        if nb.stamp == closed && step_ok(m, n) {
            let step = if d < 4 { UNIT } else { DIAGONAL_UNIT };
            if nb.g + step < best.0 {
                best = (nb.g + step, m);
            }
        }
    }
    best
}

/// Theta* and Lazy Theta*. `los(a, b)` decides line of sight between any two cells,
/// `step_ok(a, b)` whether a legal one-cell move is also free (always true with grid line
/// of sight, where the move masks already decide).
///
/// Lazy Theta* deviates from Nash, Koenig and Tovey in one point: a node whose assumed
/// parent turns out to be out of sight gets its cost corrected (from its best expanded
/// neighbour, as in the paper) and, if that cost now exceeds the smallest key on the open
/// list, goes back on the list instead of being expanded out of order. Both planners then
/// expand nodes in order of their true `g + h`, which bounds every expanded node's cost by
/// its 8-connected optimum (the A* argument with the consistent Euclidean heuristic): their
/// paths are never longer than A*'s.
#[allow(clippy::too_many_arguments)]
fn theta_loop(
    grid: &SearchGrid,
    ctx: &mut SearchContext,
    start: u32,
    goal: u32,
    params: &ThetaStarParams,
    lazy: bool,
    los: impl Fn(u32, u32) -> bool,
    step_ok: impl Fn(u32, u32) -> bool,
) -> Result<Found, PlanError> {
    let masks = grid.masks(params.rule());
    let offsets = grid.offsets();
    let (gx, gy) = grid.coords(goal);
    let weight = params.heuristic_weight;
    let h = |i: u32| {
        let (x, y) = grid.coords(i);
        let (dx, dy) = ((x - gx) as Real, (y - gy) as Real);
        ((dx * dx + dy * dy).sqrt() * UNIT_F * weight).floor() as u64
    };
    let generation = ctx.begin(grid.padded_len());
    let closed = generation + 1;
    ctx.nodes[start as usize] = Node {
        g: 0,
        parent: NONE,
        stamp: generation,
    };
    let h0 = h(start);
    ctx.push(h0, h0, start);
    let mut explored = params.record_explored.then(Vec::new);
    let (mut expansions, mut iterations) = (0u64, 0u64);
    let budget = params.max_expansions;
    while let Some((key_f, n)) = ctx.pop_entry() {
        iterations += 1;
        if ctx.nodes[n as usize].stamp == closed {
            continue;
        }
        if lazy {
            // SetVertex: the parent was assumed visible; if it is not, take the best
            // expanded neighbour (there is one: the node that generated n).
            let parent = ctx.nodes[n as usize].parent;
            if parent != NONE && !los(parent, n) {
                let best =
                    best_closed_neighbour(ctx, masks[n as usize], &offsets, closed, n, &step_ok);
                debug_assert!(best.1 != NONE, "cannot fail: the generating node is closed");
                let node = &mut ctx.nodes[n as usize];
                node.g = best.0;
                node.parent = best.1;
            }
            let hn = h(n);
            let f = ctx.nodes[n as usize].g + hn;
            if f > key_f && ctx.peek_f().is_some_and(|min| min < f) {
                ctx.push(f, hn, n);
                continue;
            }
        }
        let node = ctx.nodes[n as usize];
        ctx.nodes[n as usize].stamp = closed;
        expansions += 1;
        if let Some(e) = explored.as_mut()
            && node.parent != NONE
        {
            e.push((node.parent, n));
        }
        if n == goal {
            return Ok(Found {
                path: reconstruct(ctx, goal),
                expansions,
                iterations,
                explored,
            });
        }
        if budget > 0 && expansions >= budget {
            return Err(budget_error(budget));
        }
        let grand = node.parent;
        let grand_g = if grand != NONE {
            ctx.nodes[grand as usize].g
        } else {
            0
        };
        let mut bits = masks[n as usize];
        while bits != 0 {
            let d = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let m = (n as isize + offsets[d]) as u32;
            let next = ctx.nodes[m as usize];
            if next.stamp == closed || !step_ok(n, m) {
                continue;
            }
            // Path 2 (through the grandparent) when it is in sight (assumed so by Lazy
            // Theta*), else path 1 (the grid move).
            let (g, parent) = if grand != NONE && (lazy || los(grand, m)) {
                (grand_g + distance_cost(grid, grand, m), grand)
            } else {
                let step = if d < 4 { UNIT } else { DIAGONAL_UNIT };
                (node.g + step, n)
            };
            if next.stamp != generation || g < next.g {
                ctx.nodes[m as usize] = Node {
                    g,
                    parent,
                    stamp: generation,
                };
                let hm = h(m);
                ctx.push(g + hm, hm, m);
            }
        }
    }
    Err(PlanError::NoPath {
        explored: expansions,
    })
}
