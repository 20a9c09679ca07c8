//! Supercover line of sight against exact brute-force references.

use grid::na::Isometry2;
use grid::parry::query;
use grid::parry::shape::{Cuboid, Segment};
use grid::{
    Cell, CellState, CollisionChecker, GridGeometry, OccupancyGrid, Point, Vector, los, movingai,
};
use proptest::prelude::*;
use std::collections::BTreeSet;

/// Exact separating-axis test of a closed segment against the closed unit square of `cell`
/// (origin 0, resolution 1). Exact when all coordinates are small dyadic rationals.
fn sat_touches(a: Point, b: Point, cell: Cell) -> bool {
    let (x0, y0) = (cell.x as f64, cell.y as f64);
    let (x1, y1) = (x0 + 1.0, y0 + 1.0);
    if a.x.max(b.x) < x0 || a.x.min(b.x) > x1 || a.y.max(b.y) < y0 || a.y.min(b.y) > y1 {
        return false;
    }
    let d = b - a;
    let side = |x: f64, y: f64| d.x * (y - a.y) - d.y * (x - a.x);
    let s = [side(x0, y0), side(x1, y0), side(x1, y1), side(x0, y1)];
    !(s.iter().all(|&v| v > 0.0) || s.iter().all(|&v| v < 0.0))
}

/// parry's intersection test of the segment with the closed square of `cell`.
fn parry_touches(a: Point, b: Point, cell: Cell) -> bool {
    let square = Cuboid::new(Vector::new(0.5, 0.5));
    let at = Isometry2::translation(cell.x as f64 + 0.5, cell.y as f64 + 0.5);
    query::intersection_test(&Isometry2::identity(), &Segment::new(a, b), &at, &square).unwrap()
}

fn brute_cells(
    a: Point,
    b: Point,
    w: i32,
    h: i32,
    touches: fn(Point, Point, Cell) -> bool,
) -> BTreeSet<Cell> {
    let mut out = BTreeSet::new();
    for x in -1..=w {
        for y in -1..=h {
            if touches(a, b, Cell::new(x, y)) {
                out.insert(Cell::new(x, y));
            }
        }
    }
    out
}

fn visited_between(a: Cell, b: Cell) -> Vec<Cell> {
    let mut v = Vec::new();
    los::for_each_cell_between(a, b, |c| {
        v.push(c);
        true
    });
    v
}

fn visited_world(g: &GridGeometry, a: Point, b: Point) -> Vec<Cell> {
    let mut v = Vec::new();
    los::for_each_cell_on_segment(g, a, b, |c| {
        v.push(c);
        true
    });
    v
}

fn random_grid(w: u32, h: u32, bits: &[bool]) -> OccupancyGrid {
    let g = GridGeometry::new(Point::origin(), 1.0, w, h).unwrap();
    let states = bits
        .iter()
        .map(|&b| {
            if b {
                CellState::Occupied
            } else {
                CellState::Free
            }
        })
        .collect();
    OccupancyGrid::from_states(g, states, None).unwrap()
}

const W: u32 = 12;
const H: u32 = 9;

proptest! {
    #[test]
    fn cell_traversal_equals_exact_brute_force(ax in 0..W as i32, ay in 0..H as i32, bx in 0..W as i32, by in 0..H as i32) {
        let (a, b) = (Cell::new(ax, ay), Cell::new(bx, by));
        let pa = Point::new(ax as f64 + 0.5, ay as f64 + 0.5);
        let pb = Point::new(bx as f64 + 0.5, by as f64 + 0.5);
        let visited = visited_between(a, b);
        let set: BTreeSet<Cell> = visited.iter().copied().collect();
        prop_assert_eq!(set.len(), visited.len(), "a cell visited twice");
        prop_assert_eq!(&set, &brute_cells(pa, pb, W as i32, H as i32, sat_touches));
        prop_assert_eq!(&set, &brute_cells(pa, pb, W as i32, H as i32, parry_touches));
        // The world-point traversal of the same centres agrees.
        let g = GridGeometry::new(Point::origin(), 1.0, W, H).unwrap();
        let world: BTreeSet<Cell> = visited_world(&g, pa, pb).into_iter().collect();
        prop_assert_eq!(set, world);
    }

    #[test]
    fn line_of_sight_equals_brute_force(bits in proptest::collection::vec(proptest::bool::weighted(0.25), (W * H) as usize),
                                        ax in 0..W as i32, ay in 0..H as i32, bx in 0..W as i32, by in 0..H as i32) {
        let grid = random_grid(W, H, &bits);
        let (a, b) = (Cell::new(ax, ay), Cell::new(bx, by));
        let pa = grid.geometry().cell_center(a);
        let pb = grid.geometry().cell_center(b);
        let reference = brute_cells(pa, pb, W as i32, H as i32, sat_touches).iter().all(|&c| grid.is_free(c));
        prop_assert_eq!(grid.line_of_sight(a, b), reference);
        prop_assert_eq!(grid.segment_free(pa, pb), reference);
        prop_assert_eq!(grid.line_of_sight(b, a), reference);
    }

    /// Quarter-cell coordinates hit every degenerate case: ends on edges and corners,
    /// segments along edges and through lattice points. The SAT reference is exact here.
    #[test]
    fn world_traversal_on_quarter_lattice(ax in 0..=4 * W, ay in 0..=4 * H, bx in 0..=4 * W, by in 0..=4 * H) {
        let g = GridGeometry::new(Point::origin(), 1.0, W, H).unwrap();
        let a = Point::new(ax as f64 / 4.0, ay as f64 / 4.0);
        let b = Point::new(bx as f64 / 4.0, by as f64 / 4.0);
        let visited = visited_world(&g, a, b);
        let set: BTreeSet<Cell> = visited.iter().copied().collect();
        prop_assert_eq!(set.len(), visited.len(), "a cell visited twice");
        prop_assert_eq!(set, brute_cells(a, b, W as i32, H as i32, sat_touches));
    }

    #[test]
    fn world_traversal_random_points(ax in 0.0..W as f64, ay in 0.0..H as f64, bx in 0.0..W as f64, by in 0.0..H as f64) {
        let g = GridGeometry::new(Point::origin(), 1.0, W, H).unwrap();
        let (a, b) = (Point::new(ax, ay), Point::new(bx, by));
        let set: BTreeSet<Cell> = visited_world(&g, a, b).into_iter().collect();
        prop_assert_eq!(set, brute_cells(a, b, W as i32, H as i32, parry_touches));
    }

    #[test]
    fn traversal_is_resolution_and_origin_independent(ax in 0..=4 * W, ay in 0..=4 * H, bx in 0..=4 * W, by in 0..=4 * H) {
        // Same segment in cell units on a grid with 0.25 m cells at origin (-3, 5): both
        // are exact in binary, so the same cells must come out.
        let unit = GridGeometry::new(Point::origin(), 1.0, W, H).unwrap();
        let scaled = GridGeometry::new(Point::new(-3.0, 5.0), 0.25, W, H).unwrap();
        let q = |x: u32, y: u32| Point::new(x as f64 / 4.0, y as f64 / 4.0);
        let s = |x: u32, y: u32| Point::new(-3.0 + x as f64 / 16.0, 5.0 + y as f64 / 16.0);
        prop_assert_eq!(visited_world(&unit, q(ax, ay), q(bx, by)), visited_world(&scaled, s(ax, ay), s(bx, by)));
    }
}

#[test]
fn corner_pinch_is_blocked_everywhere() {
    let g = OccupancyGrid::from_ascii(
        "
...#
..#.
....",
        Point::origin(),
        1.0,
    )
    .unwrap();
    // (2,1) and (3,2) touch at the corner (3,2).
    assert!(!g.line_of_sight(Cell::new(2, 2), Cell::new(3, 1)));
    assert!(!g.segment_free(Point::new(2.5, 2.5), Point::new(3.5, 1.5)));
    assert!(!g.segment_free(Point::new(2.0, 3.0), Point::new(4.0, 1.0)));
    // Grazing the corner of one blocked cell is touching it.
    assert!(!g.segment_free(Point::new(1.0, 1.0), Point::new(3.0, 3.0)));
    // Just off the corner, through free cells only.
    assert!(g.segment_free(Point::new(0.5, 0.5), Point::new(3.5, 0.9)));
    // Along an edge next to a blocked cell: blocked; along an edge between free cells: free.
    assert!(!g.segment_free(Point::new(2.0, 0.5), Point::new(2.0, 1.5)));
    assert!(g.segment_free(Point::new(1.0, 0.5), Point::new(1.0, 2.5)));
    // The outer boundary belongs to the blocked outside.
    assert!(!g.point_free(Point::new(0.0, 1.5)));
    assert!(g.point_free(Point::new(0.01, 1.5)));
    assert!(!g.segment_free(Point::new(0.5, 0.5), Point::new(9.0, 0.5)));
    assert!(!g.segment_free(Point::new(f64::NAN, 0.5), Point::new(1.0, 0.5)));
    assert_eq!(
        CollisionChecker::bounds(&g),
        (Point::new(0.0, 0.0), Point::new(4.0, 3.0))
    );
}

#[test]
fn diagonal_steps_follow_the_moving_ai_rule() {
    // Exhaustively on a benchmark map: a diagonal step has line of sight exactly when the
    // Moving AI no-corner-cutting rule allows it.
    let g = movingai::load_map(crate::common::data("movingai/arena2.map")).unwrap();
    let (w, h) = (g.geometry().width() as i32, g.geometry().height() as i32);
    let mut checked = 0;
    for x in 0..w {
        for y in 0..h {
            let c = Cell::new(x, y);
            for (dx, dy) in [(1, 1), (1, -1), (-1, 1), (-1, -1), (1, 0), (0, 1)] {
                let n = c.offset(dx, dy);
                let rule = g.is_free(c)
                    && g.is_free(n)
                    && g.is_free(c.offset(dx, 0))
                    && g.is_free(c.offset(0, dy));
                assert_eq!(g.line_of_sight(c, n), rule, "{c:?} -> {n:?}");
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 281 * 209 * 6);
}
