//! Line of sight by exact supercover grid traversal.
//!
//! # The rule
//!
//! Cells are **closed** squares and obstacles are closed sets (the dissertation assumes "all
//! obstacles are closed and untraversable"). A segment is free on a grid exactly when every
//! cell whose closed square it touches is free. Consequences, one rule for every query:
//!
//! - **Corner rule.** A segment through the shared corner of two diagonally touching blocked
//!   cells touches both, so it is blocked: a point vehicle cannot slip through a diagonal
//!   pinch. A diagonal step between adjacent cell centres is free exactly when both cells it
//!   passes at the corner are free, which is the no-corner-cutting rule of the Moving AI
//!   benchmarks and of the A* neighbours, so any-angle planners using this line of sight can
//!   always fall back on the grid moves.
//! - **Edges.** A segment running exactly along a cell edge touches the cells on both sides,
//!   so it is blocked if either side is not free. (Nash et al.'s Theta* lets a segment graze
//!   along a wall; we do not, because the wall is a closed set.) Segments between cell
//!   centres never run along an edge, so this only concerns world-point queries.
//! - **Grazing a corner** of a single blocked cell counts as touching it.
//! - Non-free means [`CellState::Occupied`] or [`CellState::Unknown`]; cells outside the grid
//!   are not free, so a segment touching the outer boundary of the grid is blocked.
//!
//! [`for_each_cell_between`] (cell centres, integer arithmetic) and
//! [`for_each_cell_on_segment`] (world points, exact orientation predicates after the one
//! rounding of converting metres to cell units) enumerate exactly those cells, each once, in
//! increasing column then row order; [`OccupancyGrid::line_of_sight`] and
//! [`OccupancyGrid::segment_free`] are the boolean queries. Cost is proportional to the
//! number of cells touched.

use crate::predicates::orient;
use crate::{Cell, CellState, CollisionChecker, GridGeometry, OccupancyGrid, Point, Real};
use std::cmp::Ordering;

/// Calls `visit` for every cell whose closed square touches the segment between the centres
/// of `a` and `b`, stopping early and returning `false` as soon as `visit` returns `false`.
/// Returns `true` when every call returned `true`. Cells outside any grid are visited too;
/// the visitor decides what they mean.
///
/// Exact: integer arithmetic on doubled coordinates, no floating point.
///
/// ```
/// use grid::{Cell, los};
/// let mut cells = Vec::new();
/// los::for_each_cell_between(Cell::new(0, 0), Cell::new(1, 1), |c| {
///     cells.push(c);
///     true
/// });
/// // The diagonal passes through the shared corner, so it touches all four cells.
/// assert_eq!(cells, [Cell::new(0, 0), Cell::new(0, 1), Cell::new(1, 0), Cell::new(1, 1)]);
/// ```
pub fn for_each_cell_between(a: Cell, b: Cell, mut visit: impl FnMut(Cell) -> bool) -> bool {
    let (a, b) = if (a.x, a.y) <= (b.x, b.y) {
        (a, b)
    } else {
        (b, a)
    };
    // Doubled coordinates: centre of cell x is 2x + 1, its edges 2x and 2x + 2.
    let du = 2 * (b.x as i64 - a.x as i64);
    let dv = 2 * (b.y as i64 - a.y as i64);
    if du == 0 {
        let (lo, hi) = (a.y.min(b.y), a.y.max(b.y));
        return (lo..=hi).all(|y| visit(Cell::new(a.x, y)));
    }
    // v (doubled) along the segment is q + r / du with 0 <= r < du.
    let mut q = 2 * a.y as i64 + 1;
    let mut r = 0i64;
    // Half a column (one doubled unit) from the centre to the first edge, then whole
    // columns (two units): v grows by dv / du, then by 2 dv / du.
    let step_q = (2 * dv).div_euclid(du);
    let step_r = (2 * dv).rem_euclid(du);
    let first_q = dv.div_euclid(du);
    let first_r = dv.rem_euclid(du);
    for x in a.x..=b.x {
        let (q0, r0) = (q, r);
        let (q1, r1) = if x == b.x {
            (2 * b.y as i64 + 1, 0)
        } else {
            let (sq, sr) = if x == a.x {
                (first_q, first_r)
            } else {
                (step_q, step_r)
            };
            let mut nq = q + sq;
            let mut nr = r + sr;
            if nr >= du {
                nr -= du;
                nq += 1;
            }
            (nq, nr)
        };
        let ((lq, lr), (hq, _)) = if (q0, r0) <= (q1, r1) {
            ((q0, r0), (q1, r1))
        } else {
            ((q1, r1), (q0, r0))
        };
        // Rows y with [2y, 2y + 2] meeting [lo, hi]: ceil(lo / 2) - 1 <= y <= floor(hi / 2).
        let ceil_half_lo = if lr == 0 {
            (lq + 1).div_euclid(2)
        } else {
            lq.div_euclid(2) + 1
        };
        let y_lo = ceil_half_lo - 1;
        let y_hi = hq.div_euclid(2);
        for y in y_lo..=y_hi {
            if !visit(Cell::new(x, y as i32)) {
                return false;
            }
        }
        q = q1;
        r = r1;
    }
    true
}

/// Whether the world point `u` (cell units) lies at an exact integer.
#[inline]
fn is_integer(v: Real) -> bool {
    v == v.floor()
}

/// `floor(v)` and whether `v` is an integer, for `v` the height of the segment `p0 p1`
/// (`p0.x < p1.x`) at the integer abscissa `x` strictly between its ends. Exact.
fn height_at(p0: Point, p1: Point, x: Real) -> (i64, bool) {
    let t = (x - p0.x) / (p1.x - p0.x);
    let approx = p0.y + t * (p1.y - p0.y);
    let mut k = approx.floor();
    // orient(p0, p1, (x, k)) has the sign of k - v(x) because p1.x > p0.x.
    while orient(p0, p1, Point::new(x, k)) == Ordering::Greater {
        k -= 1.0;
    }
    while orient(p0, p1, Point::new(x, k + 1.0)) != Ordering::Greater {
        k += 1.0;
    }
    let exact = orient(p0, p1, Point::new(x, k)) == Ordering::Equal;
    (k as i64, exact)
}

/// Calls `visit` for every cell whose closed square touches the closed segment from `p` to
/// `q` (world metres), in increasing column then row order, stopping early and returning
/// `false` as soon as `visit` does. Returns `false` without visiting anything when an end is
/// not finite or lies outside the grid's closed bounds (such a segment is never free).
/// Cells just outside the grid (one ring) can be visited when the segment touches the outer
/// boundary.
///
/// Exact for the segment in cell units: the only rounding is the conversion
/// `(p - origin) / resolution`; every decision after it uses exact orientation predicates.
///
/// ```
/// use grid::{Cell, GridGeometry, Point, los};
/// let g = GridGeometry::new(Point::origin(), 1.0, 4, 4)?;
/// let mut cells = Vec::new();
/// // Along the edge x = 1: both neighbouring columns are touched.
/// los::for_each_cell_on_segment(&g, Point::new(1.0, 0.5), Point::new(1.0, 1.5), |c| {
///     cells.push(c);
///     true
/// });
/// assert_eq!(cells, [Cell::new(0, 0), Cell::new(0, 1), Cell::new(1, 0), Cell::new(1, 1)]);
/// # Ok::<(), grid::GridError>(())
/// ```
pub fn for_each_cell_on_segment(
    geometry: &GridGeometry,
    p: Point,
    q: Point,
    mut visit: impl FnMut(Cell) -> bool,
) -> bool {
    let to_units = |w: Point| {
        let o = geometry.origin();
        let r = geometry.resolution();
        Point::new((w.x - o.x) / r, (w.y - o.y) / r)
    };
    let (w, h) = (geometry.width() as Real, geometry.height() as Real);
    let (mut p0, mut p1) = (to_units(p), to_units(q));
    let inside = |u: Point| u.x >= 0.0 && u.x <= w && u.y >= 0.0 && u.y <= h;
    if !inside(p0) || !inside(p1) {
        return false;
    }
    if (p1.x, p1.y) < (p0.x, p0.y) {
        std::mem::swap(&mut p0, &mut p1);
    }
    // Rows touched by a height range [lo, hi] given as (floor, is_integer) pairs.
    let rows = |lo: (i64, bool), hi: (i64, bool)| {
        let ceil_lo = if lo.1 { lo.0 } else { lo.0 + 1 };
        (ceil_lo - 1, hi.0)
    };
    let exact_floor = |v: Real| (v.floor() as i64, is_integer(v));
    let mut visit_column =
        |x: i64, y_lo: i64, y_hi: i64| (y_lo..=y_hi).all(|y| visit(Cell::new(x as i32, y as i32)));
    let x_first = exact_floor(p0.x);
    let x_first = if x_first.1 { x_first.0 - 1 } else { x_first.0 };
    let x_last = p1.x.floor() as i64;
    if p0.x == p1.x {
        let lo = exact_floor(p0.y.min(p1.y));
        let hi = exact_floor(p0.y.max(p1.y));
        let (y_lo, y_hi) = rows(lo, hi);
        return (x_first..=x_last).all(|x| visit_column(x, y_lo, y_hi));
    }
    let rising = p1.y >= p0.y;
    let mut left = exact_floor(p0.y);
    for x in x_first..=x_last {
        let right_edge = (x + 1) as Real;
        if right_edge <= p0.x {
            // The column left of p0 when p0 sits on its edge: it sees only p0.
            if !visit_column(x, rows(left, left).0, rows(left, left).1) {
                return false;
            }
            continue;
        }
        let right = if right_edge >= p1.x {
            exact_floor(p1.y)
        } else {
            height_at(p0, p1, right_edge)
        };
        let (y_lo, y_hi) = if rising {
            rows(left, right)
        } else {
            rows(right, left)
        };
        if !visit_column(x, y_lo, y_hi) {
            return false;
        }
        left = right;
    }
    true
}

impl OccupancyGrid {
    /// Whether the segment between the centres of cells `a` and `b` touches only free cells
    /// (see the [module docs](crate::los) for the closed-cell and corner rules). Cells outside
    /// the grid are not free. Exact.
    ///
    /// ```
    /// use grid::{Cell, OccupancyGrid, Point};
    /// let g = OccupancyGrid::from_ascii(".#\n#.", Point::origin(), 1.0)?;
    /// // The diagonal pinch between the two blocked cells is closed.
    /// assert!(!g.line_of_sight(Cell::new(0, 0), Cell::new(1, 1)));
    /// # Ok::<(), grid::GridError>(())
    /// ```
    pub fn line_of_sight(&self, a: Cell, b: Cell) -> bool {
        if !self.is_free(a) || !self.is_free(b) {
            return false;
        }
        let geometry = *self.geometry();
        let states = self.states();
        let w = geometry.width() as usize;
        for_each_cell_between(a, b, |c| {
            geometry.contains(c) && states[c.y as usize * w + c.x as usize] == CellState::Free
        })
    }

    /// Whether a point vehicle at world point `p` is free: every cell whose closed square
    /// contains `p` (up to four on a corner) is free. Points on the grid's outer boundary
    /// or outside it are not free.
    pub fn point_free(&self, p: Point) -> bool {
        self.segment_free(p, p)
    }

    /// Whether the closed segment from `p` to `q` (world metres) touches only free cells;
    /// see the [module docs](crate::los) for the rule.
    pub fn segment_free(&self, p: Point, q: Point) -> bool {
        let geometry = *self.geometry();
        let states = self.states();
        let w = geometry.width() as usize;
        for_each_cell_on_segment(&geometry, p, q, |c| {
            geometry.contains(c) && states[c.y as usize * w + c.x as usize] == CellState::Free
        })
    }
}

/// The grid as a collision checker: non-free cells are closed solid squares and the outside
/// of the grid is blocked. Exact (see the [module docs](crate::los)).
impl CollisionChecker for OccupancyGrid {
    fn point_free(&self, p: Point) -> bool {
        OccupancyGrid::point_free(self, p)
    }

    fn segment_free(&self, a: Point, b: Point) -> bool {
        OccupancyGrid::segment_free(self, a, b)
    }

    fn bounds(&self) -> (Point, Point) {
        self.geometry().bounds()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn collect_between(a: Cell, b: Cell) -> Vec<Cell> {
        let mut v = Vec::new();
        for_each_cell_between(a, b, |c| {
            v.push(c);
            true
        });
        v
    }

    #[test]
    fn straight_and_shallow_lines() {
        assert_eq!(
            collect_between(Cell::new(3, 1), Cell::new(0, 1)),
            (0..=3).map(|x| Cell::new(x, 1)).collect::<Vec<_>>()
        );
        assert_eq!(
            collect_between(Cell::new(2, 4), Cell::new(2, 1)),
            (1..=4).map(|y| Cell::new(2, y)).collect::<Vec<_>>()
        );
        // (0,0) -> (2,1): the centre line from (0.5,0.5) to (2.5,1.5) crosses x = 1 at
        // y = 0.75 and x = 2 at y = 1.25.
        assert_eq!(
            collect_between(Cell::new(0, 0), Cell::new(2, 1)),
            [
                Cell::new(0, 0),
                Cell::new(1, 0),
                Cell::new(1, 1),
                Cell::new(2, 1)
            ]
        );
        // (0,0) -> (2,2) passes the lattice points (1,1) and (2,2).
        // Seven cells: the four around each lattice point, (1, 1) counted once.
        let c = |x, y| Cell::new(x, y);
        assert_eq!(
            collect_between(c(0, 0), c(2, 2)),
            [
                c(0, 0),
                c(0, 1),
                c(1, 0),
                c(1, 1),
                c(1, 2),
                c(2, 1),
                c(2, 2)
            ]
        );
        assert_eq!(
            collect_between(Cell::new(5, 5), Cell::new(5, 5)),
            [Cell::new(5, 5)]
        );
    }
}
