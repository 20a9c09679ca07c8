//! The prepared search grid, reusable scratch space and grid line of sight shared by the
//! graph planners.
//!
//! Costs are fixed-point integers: one cell side is [`UNIT`] = 2^20 units and a move of
//! Euclidean length `l` cells costs `ceil(l * UNIT)` (times the cost-layer factor). Integer
//! sums do not depend on the order of addition, so two paths with the same moves have
//! exactly the same cost and ties are real ties, broken deterministically.

use super::open::OpenList;
use crate::PlanError;
use grid::{Cell, CellState, GridGeometry, OccupancyGrid, Real};
use std::sync::OnceLock;

/// Fixed-point cost of one orthogonal step: one cell side is `2^20` cost units.
pub const UNIT: u64 = 1 << 20;
/// Fixed-point cost of one diagonal step, `ceil(sqrt(2) * UNIT)`.
pub const DIAGONAL_UNIT: u64 = 1_482_911;
pub(crate) const UNIT_F: Real = UNIT as Real;

/// Sentinel for "no node".
pub(crate) const NONE: u32 = u32::MAX;

/// How a move or a straight segment may pass a point where cells meet.
///
/// Blocked cells are closed squares. [`CornerRule::Strict`] is the rule of the Moving AI
/// benchmarks and the default everywhere in this crate: nothing may touch a blocked cell,
/// so a diagonal step needs both side cells free. [`CornerRule::AllowCornerCutting`] lets a
/// move graze the corner of one blocked cell, but never pass between two blocked cells that
/// touch at a corner (a point robot must not slip through a diagonal pinch).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum CornerRule {
    /// A move or segment may not touch a blocked cell, not even at a corner.
    #[default]
    Strict,
    /// A move or segment may touch the corner of one blocked cell, but may not pass between
    /// two blocked cells touching at that corner.
    AllowCornerCutting,
}

impl CornerRule {
    /// The rule for a planner's `corner_cutting` flag.
    pub fn from_corner_cutting(corner_cutting: bool) -> Self {
        if corner_cutting {
            Self::AllowCornerCutting
        } else {
            Self::Strict
        }
    }
}

/// Direction `d` of the 8-neighbourhood: `(dx, dy)`. The first four are orthogonal.
pub(crate) const DIRS: [(i32, i32); 8] = [
    (1, 0),
    (0, 1),
    (-1, 0),
    (0, -1),
    (1, 1),
    (-1, 1),
    (-1, -1),
    (1, -1),
];

/// Bit mask of the orthogonal directions in a neighbour mask.
pub(crate) const ORTHOGONAL_MASK: u8 = 0x0F;

/// An occupancy grid prepared for graph search: a blocked bitmap with a one-cell blocked
/// border (so neighbour tests need no bounds checks), the cost layer, and per-cell masks of
/// the legal 8-neighbour moves under each [`CornerRule`], built on first use.
///
/// Build it once per map and share it between queries (and threads); pair it with a
/// [`SearchContext`] per thread.
///
/// ```
/// use grid::{Cell, OccupancyGrid, Point};
/// use planners::graph::{CornerRule, SearchGrid};
/// let grid = OccupancyGrid::from_ascii("...\n.#.\n...", Point::origin(), 1.0)?;
/// let search = SearchGrid::new(&grid, false)?;
/// assert!(search.is_free(Cell::new(0, 0)));
/// assert!(!search.is_free(Cell::new(1, 1)));
/// assert!(!search.is_free(Cell::new(3, 0))); // outside
/// assert!(search.line_of_sight(Cell::new(0, 0), Cell::new(2, 0), CornerRule::Strict));
/// assert!(!search.line_of_sight(Cell::new(0, 0), Cell::new(2, 2), CornerRule::Strict));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct SearchGrid {
    geometry: GridGeometry,
    width: u32,
    height: u32,
    stride: usize,
    /// `floor(2^64 / stride) + 1`: `(i * stride_magic) >> 64 == i / stride` for every
    /// 32-bit `i` (Lemire, Kaser and Kurz 2019), so index-to-coordinate needs no division.
    stride_magic: u64,
    blocked: Vec<bool>,
    costs: Vec<u8>,
    has_costs: bool,
    masks: [OnceLock<Vec<u8>>; 2],
    bits: OnceLock<BitRows>,
}

impl std::fmt::Debug for SearchGrid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SearchGrid")
            .field("geometry", &self.geometry)
            .field("has_costs", &self.has_costs)
            .finish_non_exhaustive()
    }
}

impl SearchGrid {
    /// Prepares `grid`. Free cells are traversable; occupied cells are not; unknown cells
    /// are traversable only if `unknown_is_free`.
    ///
    /// # Errors
    /// [`PlanError::GridTooLarge`] when the grid plus its border has more than
    /// `u32::MAX - 1` cells.
    pub fn new(grid: &OccupancyGrid, unknown_is_free: bool) -> Result<Self, PlanError> {
        let geometry = *grid.geometry();
        let (width, height) = (geometry.width(), geometry.height());
        let padded = (width as u64 + 2) * (height as u64 + 2);
        let max = u32::MAX as u64 - 1;
        if padded > max {
            return Err(PlanError::GridTooLarge { width, height, max });
        }
        let stride = width as usize + 2;
        let mut blocked = vec![true; padded as usize];
        let mut costs = vec![0u8; padded as usize];
        let (states, cell_costs) = (grid.states(), grid.costs());
        for y in 0..height as usize {
            let src = y * width as usize;
            let dst = (y + 1) * stride + 1;
            for x in 0..width as usize {
                blocked[dst + x] = match states[src + x] {
                    CellState::Free => false,
                    CellState::Occupied => true,
                    CellState::Unknown => !unknown_is_free,
                };
            }
            costs[dst..dst + width as usize]
                .copy_from_slice(&cell_costs[src..src + width as usize]);
        }
        let has_costs = cell_costs.iter().any(|&c| c != 0);
        Ok(Self {
            geometry,
            width,
            height,
            stride,
            stride_magic: (u64::MAX / stride as u64).wrapping_add(1),
            blocked,
            costs,
            has_costs,
            masks: [OnceLock::new(), OnceLock::new()],
            bits: OnceLock::new(),
        })
    }

    /// The grid's placement and size.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// Whether `cell` is inside the grid and traversable.
    #[inline]
    pub fn is_free(&self, cell: Cell) -> bool {
        self.index(cell).is_some_and(|i| !self.blocked[i as usize])
    }

    /// Whether the straight segment between the centres of cells `a` and `b` is free under
    /// `rule`: every cell it passes through is free, and where it crosses a cell corner
    /// exactly, the two side cells are both free ([`CornerRule::Strict`]) or not both
    /// blocked ([`CornerRule::AllowCornerCutting`]).
    ///
    /// The traversal is exact (integer arithmetic, no rounding). Cells outside the grid are
    /// blocked.
    pub fn line_of_sight(&self, a: Cell, b: Cell, rule: CornerRule) -> bool {
        match (self.index(a), self.index(b)) {
            (Some(ia), Some(_)) => self.los_from(ia, b.x - a.x, b.y - a.y, rule),
            _ => false,
        }
    }

    /// Whether the grid has a nonzero cost layer.
    pub fn has_costs(&self) -> bool {
        self.has_costs
    }

    // ---- crate-internal accessors on padded indices ----

    /// Padded index of an in-grid cell.
    #[inline]
    pub(crate) fn index(&self, cell: Cell) -> Option<u32> {
        self.geometry
            .contains(cell)
            .then(|| ((cell.y as usize + 1) * self.stride + cell.x as usize + 1) as u32)
    }

    /// The grid cell of padded index `i`.
    #[inline]
    pub(crate) fn cell(&self, i: u32) -> Cell {
        let i = i as usize;
        Cell::new((i % self.stride) as i32 - 1, (i / self.stride) as i32 - 1)
    }

    /// Padded coordinates `(x + 1, y + 1)` of padded index `i`.
    #[inline]
    pub(crate) fn coords(&self, i: u32) -> (i32, i32) {
        let y = ((i as u128 * self.stride_magic as u128) >> 64) as usize;
        let x = i as usize - y * self.stride;
        (x as i32, y as i32)
    }

    #[inline]
    pub(crate) fn stride(&self) -> usize {
        self.stride
    }

    #[inline]
    pub(crate) fn padded_len(&self) -> usize {
        self.blocked.len()
    }

    #[inline]
    pub(crate) fn blocked(&self) -> &[bool] {
        &self.blocked
    }

    #[inline]
    pub(crate) fn costs(&self) -> &[u8] {
        &self.costs
    }

    pub(crate) fn width(&self) -> u32 {
        self.width
    }

    pub(crate) fn height(&self) -> u32 {
        self.height
    }

    /// Index offsets of the eight directions of [`DIRS`].
    pub(crate) fn offsets(&self) -> [isize; 8] {
        let s = self.stride as isize;
        DIRS.map(|(dx, dy)| dx as isize + dy as isize * s)
    }

    /// Per padded cell, bit `d` is set when the move in direction `d` of [`DIRS`] is legal
    /// under `rule` (target free; for a diagonal, side cells as the rule demands). Border
    /// cells have mask 0.
    pub(crate) fn masks(&self, rule: CornerRule) -> &[u8] {
        let slot = match rule {
            CornerRule::Strict => 0,
            CornerRule::AllowCornerCutting => 1,
        };
        self.masks[slot].get_or_init(|| self.build_masks(rule))
    }

    fn build_masks(&self, rule: CornerRule) -> Vec<u8> {
        let s = self.stride;
        let free: Vec<u8> = self.blocked.iter().map(|&b| u8::from(!b)).collect();
        let mut masks = vec![0u8; free.len()];
        let strict = rule == CornerRule::Strict;
        // Diagonal side cells: both free (strict) or not both blocked.
        let side = |a: u8, c: u8| if strict { a & c } else { a | c };
        for y in 1..=self.height as usize {
            let rows = (
                &free[(y - 1) * s..y * s],
                &free[y * s..(y + 1) * s],
                &free[(y + 1) * s..(y + 2) * s],
            );
            let out = &mut masks[y * s + 1..(y + 1) * s - 1];
            let cells = rows
                .0
                .windows(3)
                .zip(rows.1.windows(3))
                .zip(rows.2.windows(3));
            for (m, ((south, row), north)) in out.iter_mut().zip(cells) {
                let (w, c, e) = (row[0], row[1], row[2]);
                let (n, so) = (north[1], south[1]);
                *m = c
                    * (e | n << 1
                        | w << 2
                        | so << 3
                        | (north[2] & side(n, e)) << 4
                        | (north[0] & side(n, w)) << 5
                        | (south[0] & side(so, w)) << 6
                        | (south[2] & side(so, e)) << 7);
            }
        }
        masks
    }

    /// Line of sight from padded index `i` by `(dx, dy)` cells; see
    /// [`SearchGrid::line_of_sight`]. The caller guarantees the target is on the padded
    /// grid.
    pub(crate) fn los_from(&self, i: u32, dx: i32, dy: i32, rule: CornerRule) -> bool {
        let b = &self.blocked;
        if b[i as usize] {
            return false;
        }
        let (ax, ay) = (dx.unsigned_abs() as i64, dy.unsigned_abs() as i64);
        let step_x: i64 = dx.signum() as i64;
        let step_y: i64 = dy.signum() as i64 * self.stride as i64;
        // Crossing k of a vertical cell edge happens at t = (k + 1/2) / ax, crossing j of a
        // horizontal edge at t = (j + 1/2) / ay; compare (2k + 1) ay with (2j + 1) ax.
        let (mut ex, mut ey) = (ay, ax);
        let (mut kx, mut ky) = (0i64, 0i64);
        let mut p = i as i64;
        while kx < ax || ky < ay {
            if ex < ey {
                p += step_x;
                kx += 1;
                ex += 2 * ay;
            } else if ex > ey {
                p += step_y;
                ky += 1;
                ey += 2 * ax;
            } else {
                // Exactly through a cell corner.
                let side_x = b[(p + step_x) as usize];
                let side_y = b[(p + step_y) as usize];
                let closed = match rule {
                    CornerRule::Strict => side_x || side_y,
                    CornerRule::AllowCornerCutting => side_x && side_y,
                };
                if closed {
                    return false;
                }
                p += step_x + step_y;
                kx += 1;
                ky += 1;
                ex += 2 * ay;
                ey += 2 * ax;
            }
            if b[p as usize] {
                return false;
            }
        }
        true
    }

    /// Row and column bitsets of free cells for jump point search.
    pub(crate) fn bits(&self) -> &BitRows {
        self.bits.get_or_init(|| BitRows::new(self))
    }
}

/// Free-cell bitsets of the padded grid, one bit per cell, by rows and by columns, for
/// scanning many cells per instruction in jump point search (Harabor and Grastien's
/// block-based jumps).
#[derive(Debug)]
pub(crate) struct BitRows {
    /// Words per padded row.
    pub row_words: usize,
    /// `rows[y * row_words + w]` bit `b` = cell `(64 w + b, y)` (padded coordinates) free.
    pub rows: Vec<u64>,
    /// Words per padded column.
    pub col_words: usize,
    /// `cols[x * col_words + w]` bit `b` = cell `(x, 64 w + b)` free.
    pub cols: Vec<u64>,
}

impl BitRows {
    fn new(g: &SearchGrid) -> Self {
        let (pw, ph) = (g.stride, g.padded_len() / g.stride);
        // One spare word so scans may read one word past the last cell.
        let row_words = pw.div_ceil(64) + 1;
        let col_words = ph.div_ceil(64) + 1;
        let mut rows = vec![0u64; row_words * ph];
        let mut cols = vec![0u64; col_words * pw];
        for (y, line) in g.blocked.chunks_exact(pw).enumerate() {
            let row = &mut rows[y * row_words..(y + 1) * row_words];
            for (x, &b) in line.iter().enumerate() {
                let free = u64::from(!b);
                row[x / 64] |= free << (x % 64);
                cols[x * col_words + y / 64] |= free << (y % 64);
            }
        }
        Self {
            row_words,
            rows,
            col_words,
            cols,
        }
    }
}

/// One node of the search arrays: best known cost, parent, and a generation stamp.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Node {
    pub g: u64,
    pub parent: u32,
    pub stamp: u32,
}

/// A search node packed into a `u64`: `g << 11 | direction << 8 | stamp`, where
/// `direction` is the index in [`DIRS`] of the move from the parent (meaningless at the
/// start) and `stamp` an 8-bit generation as in [`Node::stamp`]. Half the memory of a
/// [`Node`], and one word per neighbour test.
///
/// 53 bits of `g` hold any path of a [`SearchGrid`]: padded indices are `u32`, so a
/// simple path has fewer than 2^32 moves of at most [`DIAGONAL_UNIT`] < 2^21 units.
pub(crate) struct PackedNode;

impl PackedNode {
    const STAMP_MASK: u64 = 0xFF;
    const G_SHIFT: u32 = 11;

    #[inline]
    pub fn pack(g: u64, direction: usize, stamp: u8) -> u64 {
        (g << Self::G_SHIFT) | ((direction as u64) << 8) | stamp as u64
    }

    #[inline]
    pub fn g(word: u64) -> u64 {
        word >> Self::G_SHIFT
    }

    #[inline]
    pub fn direction(word: u64) -> usize {
        ((word >> 8) & 7) as usize
    }

    #[inline]
    pub fn stamp(word: u64) -> u8 {
        (word & Self::STAMP_MASK) as u8
    }

    #[inline]
    pub fn with_stamp(word: u64, stamp: u8) -> u64 {
        (word & !Self::STAMP_MASK) | stamp as u64
    }
}

/// Reusable scratch space for graph searches: node arrays stamped with a search generation
/// (so a new query needs no clearing) and the open list.
///
/// One context serves any number of queries on grids of any size, one query at a time.
#[derive(Debug, Default)]
pub struct SearchContext {
    pub(crate) nodes: Vec<Node>,
    /// The nodes of a uniform-cost one-cell search, one word each (see [`PackedNode`]).
    pub(crate) packed: Vec<u64>,
    open: OpenList,
    generation: u32,
    packed_generation: u8,
}

impl SearchContext {
    /// An empty context; it grows to fit the first grid it searches.
    pub fn new() -> Self {
        Self::default()
    }

    /// Starts a new search over `len` nodes and returns its generation. A node is "seen"
    /// in this search when its stamp equals the generation, and closed when it equals the
    /// generation + 1.
    pub(crate) fn begin(&mut self, len: usize) -> u32 {
        if self.nodes.len() != len {
            self.nodes.clear();
            self.nodes.resize(len, Node::default());
            self.generation = 0;
        }
        if self.generation >= u32::MAX - 3 {
            self.nodes.iter_mut().for_each(|n| n.stamp = 0);
            self.generation = 0;
        }
        self.generation += 2;
        self.open.clear();
        self.generation
    }

    /// Starts a new search over `len` packed nodes and returns its generation: a node is
    /// seen in this search when its [`PackedNode::stamp`] equals it, closed when it equals
    /// the generation + 1. Stamps have 8 bits, so every 127th search clears the array.
    pub(crate) fn begin_packed(&mut self, len: usize) -> u8 {
        if self.packed.len() != len {
            self.packed.clear();
            self.packed.resize(len, 0);
            self.packed_generation = 0;
        }
        if self.packed_generation >= u8::MAX - 2 {
            self.packed.fill(0);
            self.packed_generation = 0;
        }
        self.packed_generation += 2;
        self.open.clear();
        self.packed_generation
    }

    /// Queues `node` with priority `(f, h, node)`, smallest first.
    #[inline]
    pub(crate) fn push(&mut self, f: u64, h: u64, node: u32) {
        self.open.push(f, h, node);
    }

    /// Pops the node with the smallest key.
    #[inline]
    pub(crate) fn pop(&mut self) -> Option<u32> {
        let key = self.open.pop()?;
        Some(self.open.node(key))
    }

    /// Pops the node with the smallest key, with the key's `f`.
    #[inline]
    pub(crate) fn pop_entry(&mut self) -> Option<(u64, u32)> {
        let key = self.open.pop()?;
        Some(((key >> 64) as u64, self.open.node(key)))
    }

    /// The smallest `f` on the open list.
    #[inline]
    pub(crate) fn peek_f(&mut self) -> Option<u64> {
        self.open.peek().map(|k| (k >> 64) as u64)
    }
}

/// Fixed-point cost of a straight move of `length` cells scaled by `factor` (>= 1).
#[inline]
pub(crate) fn move_cost(length: Real, factor: Real) -> u64 {
    (length * factor * UNIT_F).ceil() as u64
}

/// Cost-layer factor of a move between cells with costs `a` and `b`:
/// `1 + (a + b) / (2 cost_scale)`.
#[inline]
pub(crate) fn cost_factor(a: u8, b: u8, cost_scale: Real) -> Real {
    1.0 + (a as Real + b as Real) / (2.0 * cost_scale)
}

#[cfg(test)]
mod tests {
    use super::*;
    use grid::Point;

    #[test]
    fn diagonal_unit_is_the_rounded_up_root_two() {
        let exact = std::f64::consts::SQRT_2 * UNIT_F;
        assert_eq!(DIAGONAL_UNIT, exact.ceil() as u64);
        assert!(DIAGONAL_UNIT as f64 > exact);
        assert_eq!(move_cost(std::f64::consts::SQRT_2, 1.0), DIAGONAL_UNIT);
        assert_eq!(move_cost(1.0, 1.0), UNIT);
    }

    fn grid(art: &str) -> SearchGrid {
        SearchGrid::new(
            &OccupancyGrid::from_ascii(art, Point::origin(), 1.0).unwrap(),
            false,
        )
        .unwrap()
    }

    #[test]
    fn line_of_sight_corner_rules() {
        // Row 0 is the bottom line. Cells (1, 0) and (0, 1) touch at the corner (1, 1).
        let g = grid("....\n#...\n.#..");
        let (a, b) = (Cell::new(0, 0), Cell::new(1, 1));
        assert!(!g.line_of_sight(a, b, CornerRule::Strict));
        assert!(!g.line_of_sight(a, b, CornerRule::AllowCornerCutting));
        // One blocked side cell: only corner cutting allows it.
        let g = grid("....\n....\n.#..");
        assert!(!g.line_of_sight(a, b, CornerRule::Strict));
        assert!(g.line_of_sight(a, b, CornerRule::AllowCornerCutting));
        // (0,0) -> (3,1) passes from cell (1,0) to cell (2,1) through the corner point
        // (2, 1) at t = 1/2; the side cells there are (2,0) and (1,1).
        let g = grid("....\n.#..\n....");
        assert!(!g.line_of_sight(Cell::new(0, 0), Cell::new(3, 1), CornerRule::Strict));
        assert!(g.line_of_sight(
            Cell::new(0, 0),
            Cell::new(3, 1),
            CornerRule::AllowCornerCutting
        ));
        assert!(g.line_of_sight(Cell::new(0, 0), Cell::new(3, 0), CornerRule::Strict));
        assert!(!g.line_of_sight(Cell::new(0, 1), Cell::new(3, 1), CornerRule::Strict));
        // Symmetric.
        assert!(!g.line_of_sight(Cell::new(3, 1), Cell::new(0, 0), CornerRule::Strict));
        assert!(!g.line_of_sight(Cell::new(0, 0), Cell::new(4, 0), CornerRule::Strict));
    }

    #[test]
    fn masks_follow_the_corner_rule() {
        let g = grid("...\n.#.\n...");
        let centre_left = g.index(Cell::new(0, 1)).unwrap() as usize;
        let strict = g.masks(CornerRule::Strict)[centre_left];
        // From (0,1): east is blocked, NE/SE clip the blocked cell's corner.
        assert_eq!(strict, 0b0000_1010); // north and south only
        let cutting = g.masks(CornerRule::AllowCornerCutting)[centre_left];
        assert_eq!(cutting, 0b1001_1010); // plus NE (bit 4) and SE (bit 7)
        let blocked = g.index(Cell::new(1, 1)).unwrap() as usize;
        assert_eq!(g.masks(CornerRule::Strict)[blocked], 0);
    }

    #[test]
    fn fast_coordinates_match_division() {
        for width in [1u32, 2, 3, 7, 62, 63, 64, 100, 511, 1000, 4093] {
            let g = SearchGrid::new(
                &OccupancyGrid::new(
                    GridGeometry::new(Point::origin(), 1.0, width, 3).unwrap(),
                    CellState::Free,
                )
                .unwrap(),
                false,
            )
            .unwrap();
            let s = g.stride();
            for i in (0..g.padded_len() as u32).chain([u32::MAX - 1, u32::MAX / 3]) {
                let (x, y) = g.coords(i);
                assert_eq!((x as usize, y as usize), (i as usize % s, i as usize / s));
            }
        }
        // The magic is exact for every 32-bit numerator, checked at the extremes of a
        // large stride too.
        let stride = 65_537u64;
        let magic = (u64::MAX / stride).wrapping_add(1);
        for i in [0u32, 1, 65_536, 65_537, u32::MAX - 1, u32::MAX] {
            assert_eq!(
                ((i as u128 * magic as u128) >> 64) as u64,
                i as u64 / stride
            );
        }
    }

    #[test]
    fn context_generations_restart_cleanly() {
        let mut ctx = SearchContext::new();
        let g1 = ctx.begin(10);
        ctx.nodes[3].stamp = g1;
        let g2 = ctx.begin(10);
        assert!(g2 > g1 + 1);
        ctx.generation = u32::MAX - 3;
        ctx.nodes[3].stamp = u32::MAX - 3;
        let g3 = ctx.begin(10);
        assert_eq!(g3, 2);
        assert_eq!(ctx.nodes[3].stamp, 0);
    }

    #[test]
    fn heap_orders_by_f_then_h_then_node() {
        let mut ctx = SearchContext::new();
        ctx.begin(1);
        ctx.push(10, 5 << 12, 1);
        ctx.push(10, 3 << 12, 4);
        ctx.push(9, 100 << 12, 3);
        ctx.push(10, 3 << 12, 2);
        assert_eq!(ctx.pop(), Some(3));
        assert_eq!(ctx.pop(), Some(2));
        assert_eq!(ctx.pop(), Some(4));
        assert_eq!(ctx.pop(), Some(1));
        assert_eq!(ctx.pop(), None);
    }
}
