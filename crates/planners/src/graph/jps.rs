//! Jump point search (Harabor and Grastien 2011) for uniform-cost 8-connected grids
//! without corner cutting, with block-based straight jumps (Harabor and Grastien 2014).
//!
//! Without corner cutting a diagonal step needs both side cells free, and the pruning rules
//! differ from the original paper's:
//! - a node reached by a **diagonal** move has no forced neighbours; its natural
//!   successors are the two orthogonal components and the diagonal itself;
//! - a node reached by a **straight** move, say east, has the natural successor east, and
//!   for each side (north, south) where the side cell is free but the cell beside the
//!   *previous* cell on that side is blocked, the side cell and the diagonal towards it are
//!   forced successors (the only optimal way to them is through this node);
//! - a straight jump stops at a node with a forced successor, a diagonal jump stops where a
//!   straight jump along either component finds a jump point, and every jump stops at the
//!   goal.

use super::query::{
    CellPath, Found, GridSearch, Output, budget_error, endpoints, finish, plan_world, reconstruct,
};
use super::space::{
    BitRows, CornerRule, DIAGONAL_UNIT, DIRS, NONE, Node, SearchContext, SearchGrid, UNIT,
};
use crate::{Plan, PlanError, Planner, Problem};
use grid::Cell;
use serde::{Deserialize, Serialize};

/// Parameters of [`Jps`]. Jump point search is always 8-connected, uniform-cost (the cost
/// layer is ignored) and without corner cutting, with the octile heuristic.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JpsParams {
    /// Whether unknown cells are traversable. Default false.
    pub unknown_is_free: bool,
    /// Give up after this many expansions (jump points); 0 (the default) means no limit.
    pub max_expansions: u64,
    /// Keep a waypoint at every cell centre instead of only where the path turns. Default
    /// false.
    pub every_cell: bool,
    /// Shortcut the path by line of sight after the search. Default false.
    pub smooth: bool,
    /// Record the explored edges (jump point to jump point) in [`Plan::trace`]
    /// ([`Trace::Tree`](crate::Trace::Tree)). Default false.
    pub record_explored: bool,
}

impl JpsParams {
    /// Checks every field's range (every value of today's fields is valid).
    ///
    /// # Errors
    /// None yet; returns `Result` like the other planners' `validate`.
    pub fn validate(&self) -> Result<(), PlanError> {
        Ok(())
    }
}

/// Jump point search: the optimal path lengths of A* on an 8-connected grid without corner
/// cutting, expanding only jump points.
///
/// ```
/// use grid::{OccupancyGrid, Point};
/// use planners::{Planner, Problem, graph::{AStar, Jps}};
/// let grid = OccupancyGrid::from_ascii(
///     "......\n\
///      ..##..\n\
///      ......",
///     Point::origin(),
///     1.0,
/// )?;
/// let problem = Problem::new(&grid, Point::new(0.5, 1.5), Point::new(5.5, 1.5));
/// let jps = Jps::default().plan(&problem)?;
/// let astar = AStar::default().plan(&problem)?;
/// assert!((jps.length - astar.length).abs() < 1e-9);
/// assert!(jps.stats.expansions <= astar.stats.expansions);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Jps {
    params: JpsParams,
}

impl Jps {
    /// A jump point search planner with `params`.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an out-of-range parameter.
    pub fn new(params: JpsParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &JpsParams {
        &self.params
    }
}

impl GridSearch for Jps {
    fn search(
        &self,
        grid: &SearchGrid,
        ctx: &mut SearchContext,
        start: Cell,
        goal: Cell,
    ) -> Result<CellPath, PlanError> {
        let (s, g) = endpoints(grid, start, goal)?;
        let found = jps_loop(
            grid,
            ctx,
            s,
            g,
            self.params.max_expansions,
            self.params.record_explored,
        )?;
        Ok(finish(grid, found, 0.0))
    }
}

impl Planner for Jps {
    fn name(&self) -> &str {
        "jps"
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        let p = &self.params;
        plan_world(
            problem,
            Output::new(
                p.unknown_is_free,
                p.every_cell,
                p.smooth,
                CornerRule::Strict,
            ),
            |grid, ctx, start, goal| self.search(grid, ctx, start, goal),
        )
    }
}

/// Index in [`DIRS`] of direction `(dx, dy)`, each in -1..=1, not both 0.
#[inline]
fn dir_index(dx: i32, dy: i32) -> usize {
    match (dx, dy) {
        (1, 0) => 0,
        (0, 1) => 1,
        (-1, 0) => 2,
        (0, -1) => 3,
        (1, 1) => 4,
        (-1, 1) => 5,
        (-1, -1) => 6,
        _ => 7,
    }
}

/// The jump machinery for one query.
struct Jumper<'a> {
    bits: &'a BitRows,
    masks: &'a [u8],
    blocked: &'a [bool],
    stride: usize,
    offsets: [isize; 8],
    goal: u32,
    goal_x: usize,
    goal_y: usize,
}

/// First position after `from` along a bit line where a forward (increasing) straight jump
/// stops: `(position, free)`. It stops at a blocked cell (`free == false`), or at a free
/// cell with a forced neighbour: a free cell beside it on line `lo` or `hi` whose
/// predecessor on that line is blocked.
#[inline]
fn scan_forward(mid: &[u64], lo: &[u64], hi: &[u64], from: usize) -> (usize, bool) {
    let start = from + 1;
    let mut w = start / 64;
    let mut keep = !0u64 << (start % 64);
    loop {
        let carry = |line: &[u64]| if w > 0 { line[w - 1] >> 63 } else { 0 };
        let (l, h) = (lo[w], hi[w]);
        let l_prev = (l << 1) | carry(lo);
        let h_prev = (h << 1) | carry(hi);
        let forced = (l & !l_prev) | (h & !h_prev);
        let stops = (!mid[w] | forced) & keep;
        if stops != 0 {
            let p = w * 64 + stops.trailing_zeros() as usize;
            return (p, mid[w] >> (p % 64) & 1 == 1);
        }
        w += 1;
        keep = !0;
    }
}

/// As [`scan_forward`] for a backward (decreasing) jump: the predecessor of a cell on
/// the side lines is the cell after it.
#[inline]
fn scan_backward(mid: &[u64], lo: &[u64], hi: &[u64], from: usize) -> (usize, bool) {
    // The bit lines have a spare word at the end, so `w + 1` is always in range.
    let mut w = from / 64;
    let bit = from % 64;
    let mut keep = if bit == 0 { 0 } else { !0u64 >> (64 - bit) };
    loop {
        let (l, h) = (lo[w], hi[w]);
        let l_next = (l >> 1) | (lo[w + 1] << 63);
        let h_next = (h >> 1) | (hi[w + 1] << 63);
        let forced = (l & !l_next) | (h & !h_next);
        let stops = (!mid[w] | forced) & keep;
        if stops != 0 {
            let p = w * 64 + 63 - stops.leading_zeros() as usize;
            return (p, mid[w] >> (p % 64) & 1 == 1);
        }
        // Position 0 of every line is the blocked border, so this terminates at w == 0.
        w -= 1;
        keep = !0;
    }
}

impl Jumper<'_> {
    /// Straight jump from padded `(x, y)` in orthogonal direction `d`: the jump point and
    /// the number of steps, or `None` when the jump runs into a wall first.
    #[inline]
    fn straight(&self, x: usize, y: usize, d: usize) -> Option<(u32, u32)> {
        let b = self.bits;
        let (line, pos, goal_on_line, goal_pos) = match d {
            0 | 2 => (y, x, self.goal_y == y, self.goal_x),
            _ => (x, y, self.goal_x == x, self.goal_y),
        };
        let (words, data) = if d == 0 || d == 2 {
            (b.row_words, &b.rows)
        } else {
            (b.col_words, &b.cols)
        };
        let get = |k: usize| &data[k * words..(k + 1) * words];
        let (mid, lo, hi) = (get(line), get(line - 1), get(line + 1));
        let forward = d == 0 || d == 1;
        let (stop, free) = if forward {
            scan_forward(mid, lo, hi, pos)
        } else {
            scan_backward(mid, lo, hi, pos)
        };
        let reached = if goal_on_line
            && ((forward && goal_pos > pos && goal_pos <= stop)
                || (!forward && goal_pos < pos && goal_pos >= stop))
        {
            goal_pos
        } else if free {
            stop
        } else {
            return None;
        };
        let index = if d == 0 || d == 2 {
            line * self.stride + reached
        } else {
            reached * self.stride + line
        };
        Some((index as u32, reached.abs_diff(pos) as u32))
    }

    /// Diagonal jump from padded index `n` in diagonal direction `d`.
    #[inline]
    fn diagonal(&self, n: u32, d: usize) -> Option<(u32, u32)> {
        let (dx, dy) = DIRS[d];
        let (hd, vd) = (dir_index(dx, 0), dir_index(0, dy));
        let mut i = n as usize;
        let mut steps = 0;
        loop {
            if self.masks[i] >> d & 1 == 0 {
                return None;
            }
            i = (i as isize + self.offsets[d]) as usize;
            steps += 1;
            if i == self.goal as usize {
                return Some((i as u32, steps));
            }
            let (x, y) = (i % self.stride, i / self.stride);
            if self.straight(x, y, hd).is_some() || self.straight(x, y, vd).is_some() {
                return Some((i as u32, steps));
            }
        }
    }

    /// Directions to search from `n`, given the direction it was reached in (`None` at
    /// the start).
    #[inline]
    fn successors(&self, n: u32, arrived: Option<(i32, i32)>) -> u8 {
        let legal = self.masks[n as usize];
        let Some((dx, dy)) = arrived else {
            return legal;
        };
        if dx != 0 && dy != 0 {
            let natural = 1 << dir_index(dx, 0) | 1 << dir_index(0, dy) | 1 << dir_index(dx, dy);
            return legal & natural;
        }
        let mut dirs = 1u8 << dir_index(dx, dy);
        let n = n as isize;
        let back = self.offsets[dir_index(-dx, -dy)];
        // The two sides of a straight move.
        let sides = if dx != 0 {
            [(0, 1), (0, -1)]
        } else {
            [(1, 0), (-1, 0)]
        };
        for (sx, sy) in sides {
            let side = self.offsets[dir_index(sx, sy)];
            let side_free = !self.blocked[(n + side) as usize];
            let behind_blocked = self.blocked[(n + side + back) as usize];
            if side_free && behind_blocked {
                dirs |= 1 << dir_index(sx, sy) | 1 << dir_index(dx + sx, dy + sy);
            }
        }
        legal & dirs
    }
}

fn jps_loop(
    grid: &SearchGrid,
    ctx: &mut SearchContext,
    start: u32,
    goal: u32,
    budget: u64,
    record: bool,
) -> Result<Found, PlanError> {
    let stride = grid.stride();
    let (gx, gy) = grid.coords(goal);
    let jumper = Jumper {
        bits: grid.bits(),
        masks: grid.masks(CornerRule::Strict),
        blocked: grid.blocked(),
        stride,
        offsets: grid.offsets(),
        goal,
        goal_x: gx as usize,
        goal_y: gy as usize,
    };
    let h = |i: u32| {
        let (x, y) = grid.coords(i);
        let (ax, ay) = (x.abs_diff(gx) as u64, y.abs_diff(gy) as u64);
        let (lo, hi) = if ax < ay { (ax, ay) } else { (ay, ax) };
        DIAGONAL_UNIT * lo + UNIT * (hi - lo)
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
    let mut explored = record.then(Vec::new);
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
        let (x, y) = grid.coords(n);
        let arrived = (node.parent != NONE).then(|| {
            let (px, py) = grid.coords(node.parent);
            ((x - px).signum(), (y - py).signum())
        });
        let mut dirs = jumper.successors(n, arrived);
        while dirs != 0 {
            let d = dirs.trailing_zeros() as usize;
            dirs &= dirs - 1;
            let jump = if d < 4 {
                jumper.straight(x as usize, y as usize, d)
            } else {
                jumper.diagonal(n, d)
            };
            let Some((m, steps)) = jump else { continue };
            let next = ctx.nodes[m as usize];
            let step = if d < 4 { UNIT } else { DIAGONAL_UNIT };
            let g = node.g + step * steps as u64;
            // Unseen, or cheaper; a closed node is never cheaper (consistent octile
            // heuristic), so no separate closed test.
            if (next.stamp < generation) | (g < next.g) {
                ctx.nodes[m as usize] = Node {
                    g,
                    parent: n,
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
