//! A* (Hart, Nilsson and Raphael 1968) and Dijkstra (1959) over grid cells, and the
//! Dijkstra cost-to-go field.

use super::query::{
    CellPath, Found, GridSearch, Output, budget_error, endpoints, finish, plan_world, reconstruct,
};
use super::space::{
    CornerRule, DIAGONAL_UNIT, DIRS, NONE, Node, ORTHOGONAL_MASK, PackedNode, SearchContext,
    SearchGrid, UNIT, UNIT_F, cost_factor, move_cost,
};
use crate::check::check_non_negative;
use crate::{Plan, PlanError, Planner, Problem};
use grid::{Cell, GridGeometry, Point, Real, Vector};
use serde::{Deserialize, Serialize};
use std::f64::consts::SQRT_2;

fn octile(dx: u32, dy: u32) -> u64 {
    let (lo, hi) = if dx < dy { (dx, dy) } else { (dy, dx) };
    DIAGONAL_UNIT * lo as u64 + UNIT * (hi - lo) as u64
}

fn euclidean(dx: u32, dy: u32) -> u64 {
    let (x, y) = (dx as Real, dy as Real);
    ((x * x + y * y).sqrt() * UNIT_F).floor() as u64
}

fn manhattan(dx: u32, dy: u32) -> u64 {
    UNIT * (dx as u64 + dy as u64)
}

fn chebyshev(dx: u32, dy: u32) -> u64 {
    UNIT * dx.max(dy) as u64
}

fn zero(_: u32, _: u32) -> u64 {
    0
}

/// Evaluates `$body` with `$h` bound to the heuristic function for `$heuristic` and
/// `$weight`; each arm is compiled separately, so the search loop inlines the heuristic.
macro_rules! with_heuristic {
    ($heuristic:expr, $weight:expr, |$h:ident| $body:expr) => {{
        let weight: Real = $weight;
        macro_rules! arm {
            ($f:path) => {
                if weight == 1.0 {
                    let $h = $f;
                    $body
                } else {
                    let $h = move |dx: u32, dy: u32| ($f(dx, dy) as Real * weight) as u64;
                    $body
                }
            };
        }
        match $heuristic {
            Heuristic::Octile | Heuristic::Auto => arm!(octile),
            Heuristic::Euclidean => arm!(euclidean),
            Heuristic::Manhattan => arm!(manhattan),
            Heuristic::Chebyshev => arm!(chebyshev),
            Heuristic::Zero => {
                let $h = zero;
                $body
            }
        }
    }};
}

/// The one-cell moves of a grid search.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(try_from = "u8", into = "u8")]
pub enum Connectivity {
    /// North, south, east, west.
    Four,
    /// The four orthogonal moves and the four diagonals (subject to the [`CornerRule`]).
    #[default]
    Eight,
}

impl TryFrom<u8> for Connectivity {
    type Error = String;
    fn try_from(value: u8) -> Result<Self, Self::Error> {
        match value {
            4 => Ok(Self::Four),
            8 => Ok(Self::Eight),
            other => Err(format!("connectivity must be 4 or 8, got {other}")),
        }
    }
}

impl From<Connectivity> for u8 {
    fn from(c: Connectivity) -> Self {
        match c {
            Connectivity::Four => 4,
            Connectivity::Eight => 8,
        }
    }
}

/// The estimate of the remaining cost A* adds to the cost so far.
///
/// With one-cell moves, [`Heuristic::Octile`] is the exact obstacle-free distance on an
/// 8-connected grid and [`Heuristic::Manhattan`] on a 4-connected one; [`Heuristic::Euclidean`]
/// is admissible for every move set, including the long moves of a connection distance.
/// Manhattan on an 8-connected grid and octile with long moves overestimate, so A* may then
/// return a longer path (faster).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Heuristic {
    /// The tightest admissible choice for the move set: octile for 8-connected,
    /// Manhattan for 4-connected, Euclidean when a connection distance adds longer moves.
    #[default]
    Auto,
    /// Straight-line distance.
    Euclidean,
    /// `max(dx, dy) + (sqrt 2 - 1) min(dx, dy)`.
    Octile,
    /// `dx + dy`.
    Manhattan,
    /// `max(dx, dy)`.
    Chebyshev,
    /// No estimate (A* becomes Dijkstra).
    Zero,
}

/// Parameters of [`AStar`]. Every field has a default; TOML and `name=value` use the field
/// names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AStarParams {
    /// One-cell moves, 4 or 8. Default 8.
    pub connectivity: Connectivity,
    /// The dissertation's "connection distance" (Table 2.1 uses 10 m), in metres: besides
    /// the one-cell moves, A* may move from a cell to any cell whose centre is within this
    /// distance, along the straight segment between the centres, if that segment is free
    /// (line of sight under the corner rule). Only moves in lowest terms are generated
    /// (a move of (2, 2) cells is two moves of (1, 1) with the same cost). 0 (the default)
    /// or anything below one cell adds nothing.
    pub connection_distance: Real,
    /// Remaining-cost estimate. Default [`Heuristic::Auto`].
    pub heuristic: Heuristic,
    /// Multiplier on the heuristic (weighted A*): above 1 A* expands fewer nodes and may
    /// return a path up to this factor longer than optimal. Default 1.
    pub heuristic_weight: Real,
    /// Whether a diagonal move may clip the corner of one blocked cell
    /// ([`CornerRule::AllowCornerCutting`]); never between two. Default false
    /// ([`CornerRule::Strict`], the Moving AI rule).
    pub corner_cutting: bool,
    /// Cost-layer weighting: a move between cells with costs `a` and `b` (0 to 255) costs
    /// its length times `1 + (a + b) / (2 cost_scale)`. 0 (the default) ignores the cost
    /// layer.
    pub cost_scale: Real,
    /// Whether unknown cells are traversable. Default false.
    pub unknown_is_free: bool,
    /// Give up with [`PlanError::BudgetExhausted`] after this many expansions; 0 (the
    /// default) means no limit.
    pub max_expansions: u64,
    /// Keep a waypoint at every cell centre instead of only where the path turns. Default
    /// false.
    pub every_cell: bool,
    /// Shortcut the path by line of sight after the search (the result is free and no
    /// longer, but no longer optimal for the cost layer). Default false.
    pub smooth: bool,
    /// Record the explored edges in [`Plan::trace`] ([`Trace::Tree`](crate::Trace::Tree))
    /// for drawing. Default false.
    pub record_explored: bool,
}

impl Default for AStarParams {
    fn default() -> Self {
        Self {
            connectivity: Connectivity::Eight,
            connection_distance: 0.0,
            heuristic: Heuristic::Auto,
            heuristic_weight: 1.0,
            corner_cutting: false,
            cost_scale: 0.0,
            unknown_is_free: false,
            max_expansions: 0,
            every_cell: false,
            smooth: false,
            record_explored: false,
        }
    }
}

impl AStarParams {
    /// Checks every field's range.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), PlanError> {
        check_non_negative("connection_distance", self.connection_distance)?;
        check_non_negative("heuristic_weight", self.heuristic_weight)?;
        check_non_negative("cost_scale", self.cost_scale)?;
        Ok(())
    }
}

/// A* search on the grid's cells (Hart, Nilsson and Raphael 1968).
///
/// Optimal for an admissible heuristic (the default [`Heuristic::Auto`] is). Ties on
/// `f = g + h` go to the smaller `h`, then to the cell earlier in row-major order from
/// the south-west corner, so results are reproducible. Costs are fixed-point (see [`UNIT`]), so the returned path is optimal to
/// within `2^-20` cell per move; its reported length is exact.
///
/// ```
/// use grid::{OccupancyGrid, Point};
/// use planners::{Planner, Problem, graph::AStar};
/// let grid = OccupancyGrid::from_ascii("...\n.#.\n...", Point::origin(), 1.0)?;
/// let problem = Problem::new(&grid, Point::new(0.5, 0.5), Point::new(2.5, 2.5));
/// let plan = AStar::default().plan(&problem)?;
/// // Around the blocked centre without clipping its corners: 4 orthogonal steps.
/// assert_eq!(plan.length, 4.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AStar {
    params: AStarParams,
}

impl AStar {
    /// An A* planner with `params`.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an out-of-range parameter.
    pub fn new(params: AStarParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &AStarParams {
        &self.params
    }

    fn moves(&self, grid: &SearchGrid) -> MoveSet {
        MoveSet::new(
            grid,
            self.params.connectivity,
            self.params.connection_distance,
        )
    }
}

impl GridSearch for AStar {
    fn search(
        &self,
        grid: &SearchGrid,
        ctx: &mut SearchContext,
        start: Cell,
        goal: Cell,
    ) -> Result<CellPath, PlanError> {
        let (s, g) = endpoints(grid, start, goal)?;
        let p = &self.params;
        let moves = self.moves(grid);
        let heuristic = match p.heuristic {
            Heuristic::Auto if moves.general.is_some() => Heuristic::Euclidean,
            Heuristic::Auto => match p.connectivity {
                Connectivity::Eight => Heuristic::Octile,
                Connectivity::Four => Heuristic::Manhattan,
            },
            h => h,
        };
        let config = CoreConfig {
            rule: CornerRule::from_corner_cutting(p.corner_cutting),
            cost_scale: if grid.has_costs() { p.cost_scale } else { 0.0 },
            budget: p.max_expansions,
            record: p.record_explored,
        };
        let found = with_heuristic!(heuristic, p.heuristic_weight, |h| run(
            grid, ctx, s, g, &moves, &config, h
        ))?;
        Ok(finish(grid, found, config.cost_scale))
    }
}

impl Planner for AStar {
    fn name(&self) -> &str {
        "astar"
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        let p = &self.params;
        plan_world(
            problem,
            Output::new(
                p.unknown_is_free,
                p.every_cell,
                p.smooth,
                CornerRule::from_corner_cutting(p.corner_cutting),
            ),
            |grid, ctx, start, goal| self.search(grid, ctx, start, goal),
        )
    }
}

/// Parameters of [`Dijkstra`] and [`CostToGo`]: [`AStarParams`] without the heuristic.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DijkstraParams {
    /// One-cell moves, 4 or 8. Default 8.
    pub connectivity: Connectivity,
    /// Connection distance in metres, as in [`AStarParams::connection_distance`]. Default 0.
    pub connection_distance: Real,
    /// Whether a diagonal move may clip the corner of one blocked cell. Default false.
    pub corner_cutting: bool,
    /// Cost-layer weighting as in [`AStarParams::cost_scale`]; 0 (the default) ignores the
    /// cost layer.
    pub cost_scale: Real,
    /// Whether unknown cells are traversable. Default false.
    pub unknown_is_free: bool,
    /// Expansion budget; 0 (the default) means no limit.
    pub max_expansions: u64,
    /// Keep a waypoint at every cell centre. Default false.
    pub every_cell: bool,
    /// Shortcut the path by line of sight after the search. Default false.
    pub smooth: bool,
    /// Record the explored edges in [`Plan::trace`] ([`Trace::Tree`](crate::Trace::Tree)).
    /// Default false.
    pub record_explored: bool,
}

impl Default for DijkstraParams {
    fn default() -> Self {
        let a = AStarParams::default();
        Self {
            connectivity: a.connectivity,
            connection_distance: a.connection_distance,
            corner_cutting: a.corner_cutting,
            cost_scale: a.cost_scale,
            unknown_is_free: a.unknown_is_free,
            max_expansions: a.max_expansions,
            every_cell: a.every_cell,
            smooth: a.smooth,
            record_explored: a.record_explored,
        }
    }
}

impl DijkstraParams {
    /// Checks every field's range.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), PlanError> {
        check_non_negative("connection_distance", self.connection_distance)?;
        check_non_negative("cost_scale", self.cost_scale)?;
        Ok(())
    }

    fn as_astar(&self) -> AStarParams {
        AStarParams {
            connectivity: self.connectivity,
            connection_distance: self.connection_distance,
            heuristic: Heuristic::Zero,
            heuristic_weight: 1.0,
            corner_cutting: self.corner_cutting,
            cost_scale: self.cost_scale,
            unknown_is_free: self.unknown_is_free,
            max_expansions: self.max_expansions,
            every_cell: self.every_cell,
            smooth: self.smooth,
            record_explored: self.record_explored,
        }
    }
}

/// Dijkstra's uniform-cost search from the start until the goal is expanded (A* with a zero
/// heuristic): optimal, and expands every cell cheaper than the goal.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Dijkstra {
    params: DijkstraParams,
    inner: AStar,
}

impl Dijkstra {
    /// A Dijkstra planner with `params`.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an out-of-range parameter.
    pub fn new(params: DijkstraParams) -> Result<Self, PlanError> {
        params.validate()?;
        let inner = AStar::new(params.as_astar())?;
        Ok(Self { params, inner })
    }

    /// The parameters.
    pub fn params(&self) -> &DijkstraParams {
        &self.params
    }
}

impl GridSearch for Dijkstra {
    fn search(
        &self,
        grid: &SearchGrid,
        ctx: &mut SearchContext,
        start: Cell,
        goal: Cell,
    ) -> Result<CellPath, PlanError> {
        self.inner.search(grid, ctx, start, goal)
    }
}

impl Planner for Dijkstra {
    fn name(&self) -> &str {
        "dijkstra"
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        self.inner.plan(problem)
    }
}

/// The cost of the cheapest path from every cell to one goal cell, with the next cell
/// along it: a full Dijkstra search outward from the goal.
///
/// Moves are symmetric (a move costs the same both ways), so the cost from the goal to a
/// cell is the cost from the cell to the goal. Costs are metres times cost-layer factors,
/// summed exactly along the optimal tree.
///
/// ```
/// use grid::{Cell, OccupancyGrid, Point};
/// use planners::graph::{CostToGo, DijkstraParams};
/// let grid = OccupancyGrid::from_ascii("....\n.##.\n....", Point::origin(), 1.0)?;
/// let field = CostToGo::from_grid(&grid, Cell::new(3, 1), &DijkstraParams::default())?;
/// assert_eq!(field.cost(Cell::new(3, 1)), Some(0.0));
/// assert_eq!(field.cost(Cell::new(1, 1)), None); // blocked
/// assert_eq!(field.cost(Cell::new(0, 1)), Some(5.0));
/// let path = field.path_from(Cell::new(0, 1)).unwrap();
/// assert_eq!(path.len(), 6);
/// assert_eq!(path.last(), Some(&Cell::new(3, 1)));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct CostToGo {
    geometry: GridGeometry,
    goal: Cell,
    cost: Vec<Real>,
    next: Vec<u32>,
    expansions: u64,
}

impl CostToGo {
    /// The field of `goal` on a prepared grid, reusing `ctx`.
    ///
    /// # Errors
    /// [`PlanError::GoalBlocked`] when the goal cell is blocked or outside,
    /// [`PlanError::BudgetExhausted`] when `params.max_expansions` runs out first, and
    /// [`PlanError::InvalidParameter`] for bad parameters.
    pub fn compute(
        grid: &SearchGrid,
        ctx: &mut SearchContext,
        goal: Cell,
        params: &DijkstraParams,
    ) -> Result<Self, PlanError> {
        params.validate()?;
        let g = grid
            .index(goal)
            .filter(|_| grid.is_free(goal))
            .ok_or(PlanError::GoalBlocked {
                goal: grid.geometry().cell_center(goal),
            })?;
        let cost_scale = if grid.has_costs() {
            params.cost_scale
        } else {
            0.0
        };
        let config = CoreConfig {
            rule: CornerRule::from_corner_cutting(params.corner_cutting),
            cost_scale,
            budget: params.max_expansions,
            record: false,
        };
        let moves = MoveSet::new(grid, params.connectivity, params.connection_distance);
        let found = run(grid, ctx, g, NONE, &moves, &config, |_, _| 0)?;
        let geometry = *grid.geometry();
        let width = geometry.width() as usize;
        let mut cost = vec![Real::INFINITY; geometry.len()];
        let mut next = vec![NONE; geometry.len()];
        let res = geometry.resolution();
        let flat = |i: u32| {
            let c = grid.cell(i);
            c.y as usize * width + c.x as usize
        };
        // `found.path` holds the nodes in the order they were closed: parents first.
        for &i in &found.path {
            let parent = ctx.nodes[i as usize].parent;
            let k = flat(i);
            if parent == NONE {
                cost[k] = 0.0;
                continue;
            }
            let (a, b) = (grid.cell(parent), grid.cell(i));
            let len = ((b.x - a.x) as Real).hypot((b.y - a.y) as Real) * res;
            let factor = if cost_scale > 0.0 {
                let c = grid.costs();
                cost_factor(c[parent as usize], c[i as usize], cost_scale)
            } else {
                1.0
            };
            cost[k] = cost[flat(parent)] + len * factor;
            next[k] = flat(parent) as u32;
        }
        Ok(Self {
            geometry,
            goal,
            cost,
            next,
            expansions: found.expansions,
        })
    }

    /// The field of `goal` on `grid` (prepares the grid; use [`CostToGo::compute`] to
    /// reuse a prepared one).
    ///
    /// # Errors
    /// As [`CostToGo::compute`], and [`PlanError::GridTooLarge`].
    pub fn from_grid(
        grid: &grid::OccupancyGrid,
        goal: Cell,
        params: &DijkstraParams,
    ) -> Result<Self, PlanError> {
        let search = SearchGrid::new(grid, params.unknown_is_free)?;
        Self::compute(&search, &mut SearchContext::new(), goal, params)
    }

    /// The grid geometry the field covers.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// The goal cell.
    pub fn goal(&self) -> Cell {
        self.goal
    }

    /// Cells expanded to build the field (the reachable cells).
    pub fn expansions(&self) -> u64 {
        self.expansions
    }

    /// Cost from `cell` to the goal, or `None` if `cell` is outside, blocked or cannot
    /// reach the goal.
    pub fn cost(&self, cell: Cell) -> Option<Real> {
        self.geometry
            .index(cell)
            .map(|i| self.cost[i])
            .filter(|c| c.is_finite())
    }

    /// Cost to the goal from the cell containing world point `p`.
    pub fn cost_at(&self, p: Point) -> Option<Real> {
        self.cost(self.geometry.world_to_cell(p)?)
    }

    /// All costs, row-major from cell (0, 0); infinite where the goal is unreachable.
    pub fn costs(&self) -> &[Real] {
        &self.cost
    }

    /// The next cell on a cheapest path from `cell` to the goal; `None` at the goal and at
    /// cells that cannot reach it.
    pub fn next(&self, cell: Cell) -> Option<Cell> {
        let n = self.next[self.geometry.index(cell)?];
        (n != NONE).then(|| self.geometry.cell(n as usize))
    }

    /// Unit vector from the centre of `cell` towards the centre of [`CostToGo::next`]
    /// (the descent direction of the field); `None` where `next` is `None`.
    pub fn direction(&self, cell: Cell) -> Option<Vector> {
        let n = self.next(cell)?;
        let v = Vector::new((n.x - cell.x) as Real, (n.y - cell.y) as Real);
        Some(v / v.norm())
    }

    /// The cheapest path from `cell` to the goal, both included; `None` if unreachable.
    pub fn path_from(&self, cell: Cell) -> Option<Vec<Cell>> {
        self.cost(cell)?;
        let mut path = vec![cell];
        let mut c = cell;
        while let Some(n) = self.next(c) {
            path.push(n);
            c = n;
        }
        Some(path)
    }
}

// ---------------------------------------------------------------------------------------
// The search core.

/// A move of the general (connection distance) move set.
#[derive(Clone, Copy, Debug)]
struct GeneralMove {
    dx: i32,
    dy: i32,
    offset: isize,
    length: Real,
    cost: u64,
}

/// The moves of one search: the one-cell moves as a direction mask, plus the longer moves
/// of a connection distance when there are any.
#[derive(Debug)]
struct MoveSet {
    dir_mask: u8,
    general: Option<Vec<GeneralMove>>,
}

impl MoveSet {
    fn new(grid: &SearchGrid, connectivity: Connectivity, connection_distance: Real) -> Self {
        let dir_mask = match connectivity {
            Connectivity::Four => ORTHOGONAL_MASK,
            Connectivity::Eight => 0xFF,
        };
        let radius = connection_distance / grid.geometry().resolution();
        let unit = |dx: i32, dy: i32| {
            dx.abs() <= 1
                && dy.abs() <= 1
                && (connectivity == Connectivity::Eight || dx == 0 || dy == 0)
        };
        // Cap the radius by the grid size: no move can be longer than the grid.
        let reach = radius
            .min(grid.width().max(grid.height()) as Real)
            .floor()
            .max(0.0) as i32;
        let mut moves = Vec::new();
        let mut beyond_unit = false;
        for dy in -reach.max(1)..=reach.max(1) {
            for dx in -reach.max(1)..=reach.max(1) {
                if (dx, dy) == (0, 0) || gcd(dx.unsigned_abs(), dy.unsigned_abs()) != 1 {
                    continue;
                }
                let d2 = (dx * dx + dy * dy) as Real;
                let within = d2 <= radius * radius * (1.0 + 1e-12);
                if unit(dx, dy) || within {
                    beyond_unit |= !unit(dx, dy);
                    let length = d2.sqrt();
                    moves.push(GeneralMove {
                        dx,
                        dy,
                        offset: dx as isize + dy as isize * grid.stride() as isize,
                        length,
                        cost: move_cost(length, 1.0),
                    });
                }
            }
        }
        moves.sort_by_key(|m| (m.dx * m.dx + m.dy * m.dy, m.dy, m.dx));
        Self {
            dir_mask,
            general: beyond_unit.then_some(moves),
        }
    }
}

fn gcd(mut a: u32, mut b: u32) -> u32 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

#[derive(Clone, Copy, Debug)]
struct CoreConfig {
    rule: CornerRule,
    cost_scale: Real,
    budget: u64,
    record: bool,
}

/// Dispatches to the monomorphised loop for the move set and cost layer.
fn run(
    grid: &SearchGrid,
    ctx: &mut SearchContext,
    start: u32,
    goal: u32,
    moves: &MoveSet,
    config: &CoreConfig,
    h: impl Fn(u32, u32) -> u64,
) -> Result<Found, PlanError> {
    match (&moves.general, config.cost_scale > 0.0) {
        (None, false) if goal != NONE => {
            packed_loop(grid, ctx, start, goal, moves.dir_mask, config, h)
        }
        (None, false) => unit_loop::<_, false>(grid, ctx, start, goal, moves.dir_mask, config, h),
        (None, true) => unit_loop::<_, true>(grid, ctx, start, goal, moves.dir_mask, config, h),
        (Some(general), _) => general_loop(grid, ctx, start, goal, general, config, h),
    }
}

/// Fixed-point cost of a one-cell move in direction `d` of [`DIRS`].
const STEP: [u64; 8] = [
    UNIT,
    UNIT,
    UNIT,
    UNIT,
    DIAGONAL_UNIT,
    DIAGONAL_UNIT,
    DIAGONAL_UNIT,
    DIAGONAL_UNIT,
];

/// Starts a search: stamps the start node and queues it.
#[inline]
fn seed(ctx: &mut SearchContext, start: u32, generation: u32, h0: u64) {
    ctx.nodes[start as usize] = Node {
        g: 0,
        parent: NONE,
        stamp: generation,
    };
    ctx.push(h0, h0, start);
}

/// The A* loop for one-cell moves: a precomputed mask of legal moves per cell, fixed
/// costs unless a cost layer is active. `goal == NONE` searches the whole component and
/// returns the closing order in `Found::path`.
fn unit_loop<H: Fn(u32, u32) -> u64, const COSTS: bool>(
    grid: &SearchGrid,
    ctx: &mut SearchContext,
    start: u32,
    goal: u32,
    dir_mask: u8,
    config: &CoreConfig,
    h: H,
) -> Result<Found, PlanError> {
    let masks = grid.masks(config.rule);
    let offsets = grid.offsets();
    let costs = grid.costs();
    let generation = ctx.begin(grid.padded_len());
    let closed = generation + 1;
    let field = goal == NONE;
    let (gx, gy) = if field { (0, 0) } else { grid.coords(goal) };
    let (sx, sy) = grid.coords(start);
    let h0 = if field {
        0
    } else {
        h(sx.abs_diff(gx), sy.abs_diff(gy))
    };
    seed(ctx, start, generation, h0);
    let mut order = Vec::new();
    let mut explored = config.record.then(Vec::new);
    let (mut expansions, mut iterations) = (0u64, 0u64);
    while let Some(n) = ctx.pop() {
        iterations += 1;
        let node = ctx.nodes[n as usize];
        if node.stamp == closed {
            continue;
        }
        ctx.nodes[n as usize].stamp = closed;
        expansions += 1;
        if let Some(e) = explored.as_mut()
            && node.parent != NONE
        {
            e.push((node.parent, n));
        }
        if field {
            order.push(n);
        } else if n == goal {
            return Ok(Found {
                path: reconstruct(ctx, goal),
                expansions,
                iterations,
                explored,
            });
        }
        if config.budget > 0 && expansions >= config.budget {
            return Err(budget_error(config.budget));
        }
        let (x, y) = grid.coords(n);
        let mut bits = masks[n as usize] & dir_mask;
        while bits != 0 {
            let d = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let m = (n as isize + offsets[d]) as u32;
            let next = ctx.nodes[m as usize];
            let step = if COSTS {
                let length = if d < 4 { 1.0 } else { SQRT_2 };
                move_cost(
                    length,
                    cost_factor(costs[n as usize], costs[m as usize], config.cost_scale),
                )
            } else {
                STEP[d]
            };
            // Without a cost layer a step is at most one diagonal, so g stays below
            // 2^32 cells x 2^21 units and cannot overflow; cost-layer factors are unbounded.
            let g = if COSTS {
                node.g.saturating_add(step)
            } else {
                node.g + step
            };
            // One branch: unseen (an older stamp), or cheaper than the best known. A closed
            // node is never cheaper under a consistent heuristic; under an inconsistent one
            // (weighted, Manhattan on 8 moves) it is reopened, as A* must to stay optimal.
            if (next.stamp < generation) | (g < next.g) {
                ctx.nodes[m as usize] = Node {
                    g,
                    parent: n,
                    stamp: generation,
                };
                let hm = if field {
                    0
                } else {
                    let (dx, dy) = DIRS[d];
                    h((x + dx).abs_diff(gx), (y + dy).abs_diff(gy))
                };
                ctx.push(g.saturating_add(hm), hm, m);
            }
        }
    }
    if field {
        Ok(Found {
            path: order,
            expansions,
            iterations,
            explored,
        })
    } else {
        Err(PlanError::NoPath {
            explored: expansions,
        })
    }
}

/// [`unit_loop`] without a cost layer and with a goal, on [`PackedNode`]s: the same
/// pops in the same order (so the same path and counts), with half the node memory
/// (the searches the Moving AI benchmarks time).
fn packed_loop<H: Fn(u32, u32) -> u64>(
    grid: &SearchGrid,
    ctx: &mut SearchContext,
    start: u32,
    goal: u32,
    dir_mask: u8,
    config: &CoreConfig,
    h: H,
) -> Result<Found, PlanError> {
    let masks = grid.masks(config.rule);
    let offsets = grid.offsets();
    let generation = ctx.begin_packed(grid.padded_len());
    let closed = generation + 1;
    let (gx, gy) = grid.coords(goal);
    let (sx, sy) = grid.coords(start);
    let h0 = h(sx.abs_diff(gx), sy.abs_diff(gy));
    ctx.packed[start as usize] = PackedNode::pack(0, 0, generation);
    ctx.push(h0, h0, start);
    let parent = |n: u32, word: u64| (n as isize - offsets[PackedNode::direction(word)]) as u32;
    let mut explored = config.record.then(Vec::new);
    let (mut expansions, mut iterations) = (0u64, 0u64);
    while let Some(n) = ctx.pop() {
        iterations += 1;
        let word = ctx.packed[n as usize];
        if PackedNode::stamp(word) == closed {
            continue;
        }
        ctx.packed[n as usize] = PackedNode::with_stamp(word, closed);
        expansions += 1;
        if let Some(e) = explored.as_mut()
            && n != start
        {
            e.push((parent(n, word), n));
        }
        if n == goal {
            let mut path = vec![goal];
            let mut c = goal;
            while c != start {
                c = parent(c, ctx.packed[c as usize]);
                path.push(c);
            }
            path.reverse();
            return Ok(Found {
                path,
                expansions,
                iterations,
                explored,
            });
        }
        if config.budget > 0 && expansions >= config.budget {
            return Err(budget_error(config.budget));
        }
        let g0 = PackedNode::g(word);
        let (x, y) = grid.coords(n);
        let mut bits = masks[n as usize] & dir_mask;
        while bits != 0 {
            let d = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            let m = (n as isize + offsets[d]) as u32;
            let next = ctx.packed[m as usize];
            // g stays below 2^53 (see `PackedNode`): neither the sum nor the packing
            // overflows.
            let g = g0 + STEP[d];
            // As in `unit_loop`: unseen, or cheaper than the best known (reopening a
            // closed node only under an inconsistent heuristic).
            if (PackedNode::stamp(next) < generation) | (g < PackedNode::g(next)) {
                ctx.packed[m as usize] = PackedNode::pack(g, d, generation);
                let (dx, dy) = DIRS[d];
                let hm = h((x + dx).abs_diff(gx), (y + dy).abs_diff(gy));
                // A large heuristic weight can push h to u64::MAX.
                ctx.push(g.saturating_add(hm), hm, m);
            }
        }
    }
    Err(PlanError::NoPath {
        explored: expansions,
    })
}

/// The A* loop for a connection distance: every move of `moves` whose segment is free.
fn general_loop<H: Fn(u32, u32) -> u64>(
    grid: &SearchGrid,
    ctx: &mut SearchContext,
    start: u32,
    goal: u32,
    moves: &[GeneralMove],
    config: &CoreConfig,
    h: H,
) -> Result<Found, PlanError> {
    let costs = grid.costs();
    let generation = ctx.begin(grid.padded_len());
    let closed = generation + 1;
    let field = goal == NONE;
    let (gx, gy) = if field { (0, 0) } else { grid.coords(goal) };
    let (sx, sy) = grid.coords(start);
    let h0 = if field {
        0
    } else {
        h(sx.abs_diff(gx), sy.abs_diff(gy))
    };
    let (w, ht) = (grid.width() as i32, grid.height() as i32);
    seed(ctx, start, generation, h0);
    let mut order = Vec::new();
    let mut explored = config.record.then(Vec::new);
    let (mut expansions, mut iterations) = (0u64, 0u64);
    while let Some(n) = ctx.pop() {
        iterations += 1;
        let node = ctx.nodes[n as usize];
        if node.stamp == closed {
            continue;
        }
        ctx.nodes[n as usize].stamp = closed;
        expansions += 1;
        if let Some(e) = explored.as_mut()
            && node.parent != NONE
        {
            e.push((node.parent, n));
        }
        if field {
            order.push(n);
        } else if n == goal {
            return Ok(Found {
                path: reconstruct(ctx, goal),
                expansions,
                iterations,
                explored,
            });
        }
        if config.budget > 0 && expansions >= config.budget {
            return Err(budget_error(config.budget));
        }
        let (x, y) = grid.coords(n);
        for mv in moves {
            let (mx, my) = (x + mv.dx, y + mv.dy);
            if mx < 1 || my < 1 || mx > w || my > ht {
                continue;
            }
            let m = (n as isize + mv.offset) as u32;
            let next = ctx.nodes[m as usize];
            if next.stamp == closed || !grid.los_from(n, mv.dx, mv.dy, config.rule) {
                // A closed node is never improved with the Euclidean heuristic these moves
                // use by default; checking first saves the line-of-sight test.
                continue;
            }
            let step = if config.cost_scale > 0.0 {
                move_cost(
                    mv.length,
                    cost_factor(costs[n as usize], costs[m as usize], config.cost_scale),
                )
            } else {
                mv.cost
            };
            let g = node.g.saturating_add(step);
            if next.stamp != generation || g < next.g {
                ctx.nodes[m as usize] = Node {
                    g,
                    parent: n,
                    stamp: generation,
                };
                let hm = if field {
                    0
                } else {
                    h(mx.abs_diff(gx), my.abs_diff(gy))
                };
                ctx.push(g.saturating_add(hm), hm, m);
            }
        }
    }
    if field {
        Ok(Found {
            path: order,
            expansions,
            iterations,
            explored,
        })
    } else {
        Err(PlanError::NoPath {
            explored: expansions,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use grid::OccupancyGrid;

    fn search_grid(art: &str) -> SearchGrid {
        SearchGrid::new(
            &OccupancyGrid::from_ascii(art, Point::origin(), 1.0).unwrap(),
            false,
        )
        .unwrap()
    }

    #[test]
    fn connection_distance_moves_are_primitive_and_within_radius() {
        let g = search_grid(&".".repeat(30));
        let m = MoveSet::new(&g, Connectivity::Eight, 2.3);
        let general = m.general.unwrap();
        // Radius 2.3 cells: the 8 unit moves and the 8 knight moves (length sqrt 5).
        assert_eq!(general.len(), 16);
        assert!(general.iter().all(|m| m.length <= 2.3));
        assert!(general.iter().all(|m| (m.dx, m.dy) != (2, 0)));
        // Below one diagonal: nothing beyond the unit moves.
        assert!(MoveSet::new(&g, Connectivity::Eight, 1.2).general.is_none());
        // 4-connected with sqrt 2 radius: the diagonals are long moves.
        let four = MoveSet::new(&g, Connectivity::Four, 1.5).general.unwrap();
        assert_eq!(four.len(), 8);
    }

    #[test]
    fn heuristics_in_fixed_point() {
        let check = |h: Heuristic, dx, dy| with_heuristic!(h, 1.0, |f| f(dx, dy));
        assert_eq!(check(Heuristic::Octile, 3, 1), 2 * UNIT + DIAGONAL_UNIT);
        assert_eq!(check(Heuristic::Manhattan, 3, 1), 4 * UNIT);
        assert_eq!(check(Heuristic::Chebyshev, 3, 1), 3 * UNIT);
        assert_eq!(check(Heuristic::Euclidean, 3, 4), 5 * UNIT);
        assert_eq!(check(Heuristic::Zero, 3, 4), 0);
        assert_eq!(
            with_heuristic!(Heuristic::Manhattan, 2.0, |f| f(1, 1)),
            4 * UNIT
        );
    }

    /// Runs the packed and the general-node loop on the same query.
    fn both_loops(
        grid: &SearchGrid,
        start: u32,
        goal: u32,
        connectivity: Connectivity,
        heuristic: Heuristic,
        weight: Real,
        rule: CornerRule,
    ) -> [Result<Found, PlanError>; 2] {
        let dir_mask = MoveSet::new(grid, connectivity, 0.0).dir_mask;
        let config = CoreConfig {
            rule,
            cost_scale: 0.0,
            budget: 0,
            record: true,
        };
        let mut ctx = SearchContext::new();
        let packed = with_heuristic!(heuristic, weight, |h| packed_loop(
            grid, &mut ctx, start, goal, dir_mask, &config, h
        ));
        let general = with_heuristic!(heuristic, weight, |h| unit_loop::<_, false>(
            grid, &mut ctx, start, goal, dir_mask, &config, h
        ));
        [packed, general]
    }

    /// Path, expansions, iterations and explored edges of a search, or its error.
    type Summary = Result<(Vec<u32>, u64, u64, Vec<(u32, u32)>), String>;

    fn summary(r: &Result<Found, PlanError>) -> Summary {
        r.as_ref()
            .map(|f| {
                (
                    f.path.clone(),
                    f.expansions,
                    f.iterations,
                    f.explored.clone().unwrap_or_default(),
                )
            })
            .map_err(|e| e.to_string())
    }

    #[test]
    fn a_huge_heuristic_weight_saturates_instead_of_overflowing() {
        let grid = search_grid("....\n.##.\n....");
        let (s, g) = endpoints(&grid, Cell::new(0, 0), Cell::new(3, 2)).unwrap();
        for weight in [1e300, Real::INFINITY] {
            let [packed, general] = both_loops(
                &grid,
                s,
                g,
                Connectivity::Eight,
                Heuristic::Octile,
                weight,
                CornerRule::Strict,
            );
            assert_eq!(summary(&packed), summary(&general));
            assert_eq!(packed.unwrap().path.last(), Some(&g));
        }
    }

    proptest::proptest! {
        /// The packed loop is the general-node loop with another node layout: the same
        /// pops, path, counts and explored edges, for every heuristic and weight
        /// (inconsistent ones reopen closed nodes), move set and corner rule.
        #[test]
        fn packed_loop_matches_the_general_node_loop(
            cells in proptest::collection::vec(proptest::bool::weighted(0.3), 12 * 9),
            ends in (0usize..12 * 9, 0usize..12 * 9),
            four in proptest::bool::ANY,
            cutting in proptest::bool::ANY,
            heuristic in proptest::sample::select(vec![
                Heuristic::Octile,
                Heuristic::Euclidean,
                Heuristic::Manhattan,
                Heuristic::Chebyshev,
                Heuristic::Zero,
            ]),
            weight in proptest::sample::select(vec![1.0, 0.5, 1.7, 4.0]),
        ) {
            let art: String = cells
                .chunks(12)
                .map(|row| row.iter().map(|&b| if b { '#' } else { '.' }).collect::<String>())
                .collect::<Vec<_>>()
                .join("\n");
            let grid = search_grid(&art);
            let cell = |i: usize| Cell::new((i % 12) as i32, (i / 12) as i32);
            let Ok((s, g)) = endpoints(&grid, cell(ends.0), cell(ends.1)) else {
                return Ok(());
            };
            let connectivity = if four { Connectivity::Four } else { Connectivity::Eight };
            let rule = CornerRule::from_corner_cutting(cutting);
            let [packed, general] =
                both_loops(&grid, s, g, connectivity, heuristic, weight, rule);
            proptest::prop_assert_eq!(summary(&packed), summary(&general));
        }
    }
}
