//! Independent brute-force references the planners are checked against.

use grid::{Cell, CellState, GridGeometry, OccupancyGrid, Point};
use std::collections::VecDeque;

/// Exact test of the closed segment between the centres of cells `a` and `b` against the
/// closed square of cell `c`, in doubled integer coordinates (centres odd, corners even).
pub fn segment_touches_cell(a: Cell, b: Cell, c: Cell) -> bool {
    let (p0, p1) = (
        (2 * a.x as i64 + 1, 2 * a.y as i64 + 1),
        (2 * b.x as i64 + 1, 2 * b.y as i64 + 1),
    );
    let (lo_x, lo_y, hi_x, hi_y) = (
        2 * c.x as i64,
        2 * c.y as i64,
        2 * c.x as i64 + 2,
        2 * c.y as i64 + 2,
    );
    // Bounding boxes must overlap (closed).
    if p0.0.max(p1.0) < lo_x || p0.0.min(p1.0) > hi_x {
        return false;
    }
    if p0.1.max(p1.1) < lo_y || p0.1.min(p1.1) > hi_y {
        return false;
    }
    // The square's corners must not all lie strictly on one side of the line.
    let side = |x: i64, y: i64| (p1.0 - p0.0) * (y - p0.1) - (p1.1 - p0.1) * (x - p0.0);
    let s = [
        side(lo_x, lo_y),
        side(hi_x, lo_y),
        side(lo_x, hi_y),
        side(hi_x, hi_y),
    ];
    !(s.iter().all(|&v| v > 0) || s.iter().all(|&v| v < 0))
}

/// Whether the segment between two cell centres touches no blocked cell (blocked cells are
/// closed squares; outside the grid is blocked). Brute force over every cell in the box.
pub fn segment_free_exact(grid: &OccupancyGrid, a: Cell, b: Cell) -> bool {
    let geo = grid.geometry();
    if !geo.contains(a) || !geo.contains(b) {
        return false;
    }
    for y in a.y.min(b.y) - 1..=a.y.max(b.y) + 1 {
        for x in a.x.min(b.x) - 1..=a.x.max(b.x) + 1 {
            let c = Cell::new(x, y);
            if !grid.is_free(c) && segment_touches_cell(a, b, c) {
                return false;
            }
        }
    }
    true
}

/// Whether every segment of a world polyline whose interior points are cell centres is
/// free; the first and last segments (start point to its cell centre, goal cell centre to
/// the goal) must stay in one free cell.
pub fn polyline_free(grid: &OccupancyGrid, points: &[Point]) -> bool {
    let geo = grid.geometry();
    points.windows(2).all(|w| {
        let (ca, cb) = (geo.world_to_cell(w[0]), geo.world_to_cell(w[1]));
        match (ca, cb) {
            (Some(a), Some(b)) => segment_free_exact(grid, a, b),
            _ => false,
        }
    })
}

/// The 8 moves, orthogonal first.
pub const MOVES8: [(i32, i32); 8] = [
    (1, 0),
    (0, 1),
    (-1, 0),
    (0, -1),
    (1, 1),
    (-1, 1),
    (-1, -1),
    (1, -1),
];

/// Whether the one-cell move is legal with no corner cutting.
pub fn move_ok(grid: &OccupancyGrid, c: Cell, (dx, dy): (i32, i32)) -> bool {
    let n = c.offset(dx, dy);
    grid.is_free(n)
        && (dx == 0 || dy == 0 || (grid.is_free(c.offset(dx, 0)) && grid.is_free(c.offset(0, dy))))
}

/// Breadth-first reachability with 8-connected no-corner-cutting moves.
pub fn reachable(grid: &OccupancyGrid, start: Cell, goal: Cell) -> bool {
    let geo = grid.geometry();
    if !grid.is_free(start) || !grid.is_free(goal) {
        return false;
    }
    let mut seen = vec![false; geo.len()];
    let mut queue = VecDeque::from([start]);
    seen[geo.index(start).unwrap()] = true;
    while let Some(c) = queue.pop_front() {
        if c == goal {
            return true;
        }
        for m in MOVES8 {
            if move_ok(grid, c, m) {
                let n = c.offset(m.0, m.1);
                let i = geo.index(n).unwrap();
                if !seen[i] {
                    seen[i] = true;
                    queue.push_back(n);
                }
            }
        }
    }
    false
}

/// Bellman-Ford style shortest distances from `start` over `moves` (each `(dx, dy)` with
/// the segment checked by `segment_free_exact`), with the cost-layer factor
/// `1 + (a + b) / (2 scale)` when `cost_scale > 0`. Returns the distance to `goal` in cells.
pub fn shortest(
    grid: &OccupancyGrid,
    start: Cell,
    goal: Cell,
    moves: &[(i32, i32)],
    cost_scale: f64,
) -> Option<f64> {
    let geo = grid.geometry();
    let mut dist = vec![f64::INFINITY; geo.len()];
    dist[geo.index(start)?] = 0.0;
    let edges: Vec<(usize, usize, f64)> = (0..geo.len())
        .flat_map(|i| {
            let c = geo.cell(i);
            moves.iter().filter_map(move |&(dx, dy)| {
                let n = c.offset(dx, dy);
                let j = geo.index(n)?;
                if !grid.is_free(c) || !segment_free_exact(grid, c, n) {
                    return None;
                }
                let mut w = (dx as f64).hypot(dy as f64);
                if cost_scale > 0.0 {
                    let (a, b) = (grid.cost(c).unwrap() as f64, grid.cost(n).unwrap() as f64);
                    w *= 1.0 + (a + b) / (2.0 * cost_scale);
                }
                Some((i, j, w))
            })
        })
        .collect();
    loop {
        let mut changed = false;
        for &(i, j, w) in &edges {
            if dist[i] + w < dist[j] - 1e-12 {
                dist[j] = dist[i] + w;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let d = dist[geo.index(goal)?];
    d.is_finite().then_some(d)
}

/// A grid of `width x height` 1 m cells, origin (0, 0), with `blocked[y * width + x]`.
pub fn grid_from(width: u32, height: u32, blocked: &[bool]) -> OccupancyGrid {
    let geometry = GridGeometry::new(Point::origin(), 1.0, width, height).unwrap();
    let states = blocked
        .iter()
        .map(|&b| {
            if b {
                CellState::Occupied
            } else {
                CellState::Free
            }
        })
        .collect();
    OccupancyGrid::from_states(geometry, states, None).unwrap()
}

/// Centre of cell `c` on a 1 m grid at the origin.
pub fn centre(c: Cell) -> Point {
    Point::new(c.x as f64 + 0.5, c.y as f64 + 0.5)
}
