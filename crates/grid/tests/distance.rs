//! The exact Euclidean distance transform against brute force.

use grid::{
    Cell, CellState, DistanceField, DistanceParams, GridGeometry, OccupancyGrid, Point, Vector,
};
use proptest::prelude::*;

fn grid_from(w: u32, h: u32, cells: &[u8], res: f64) -> OccupancyGrid {
    let g = GridGeometry::new(Point::new(-1.0, 2.0), res, w, h).unwrap();
    let states = cells
        .iter()
        .map(|&c| match c {
            0 => CellState::Occupied,
            1 => CellState::Unknown,
            _ => CellState::Free,
        })
        .collect();
    OccupancyGrid::from_states(g, states, None).unwrap()
}

/// Squared distance in cells from `c` to the nearest obstacle, by trying them all.
fn brute(grid: &OccupancyGrid, c: Cell, params: &DistanceParams) -> Option<i64> {
    let g = grid.geometry();
    let (w, h) = (g.width() as i32, g.height() as i32);
    let mut best: Option<i64> = None;
    let mut offer = |o: Cell| {
        let d = ((o.x - c.x) as i64).pow(2) + ((o.y - c.y) as i64).pow(2);
        best = Some(best.map_or(d, |b| b.min(d)));
    };
    for i in 0..g.len() {
        let s = grid.states()[i];
        if s == CellState::Occupied || (s == CellState::Unknown && params.unknown_is_obstacle) {
            offer(g.cell(i));
        }
    }
    if params.boundary_is_obstacle {
        for x in -1..=w {
            offer(Cell::new(x, -1));
            offer(Cell::new(x, h));
        }
        for y in -1..=h {
            offer(Cell::new(-1, y));
            offer(Cell::new(w, y));
        }
    }
    best
}

fn cells_strategy() -> impl Strategy<Value = (u32, u32, Vec<u8>)> {
    (1u32..24, 1u32..24).prop_flat_map(|(w, h)| {
        // 0 occupied, 1 unknown, 2..=15 free: sparse obstacles, sometimes none at all.
        (
            Just(w),
            Just(h),
            proptest::collection::vec(0u8..16, (w * h) as usize),
        )
    })
}

proptest! {
    #[test]
    fn edt_equals_brute_force((w, h, cells) in cells_strategy(),
                              unknown in any::<bool>(), boundary in any::<bool>(),
                              res in prop_oneof![Just(1.0), Just(0.25), Just(0.7)]) {
        let grid = grid_from(w, h, &cells, res);
        let params = DistanceParams { unknown_is_obstacle: unknown, boundary_is_obstacle: boundary };
        let field = DistanceField::with_params(&grid, &params);
        let g = *grid.geometry();
        for i in 0..g.len() {
            let c = g.cell(i);
            let d = field.distance(c).unwrap();
            match brute(&grid, c, &params) {
                None => {
                    prop_assert_eq!(d, f64::INFINITY);
                    prop_assert_eq!(field.nearest(c), None);
                }
                Some(d2) => {
                    prop_assert_eq!(d, (d2 as f64).sqrt() * res, "cell {:?}", c);
                    // The nearest cell realises the distance.
                    let n = field.nearest(c).unwrap();
                    let nd2 = ((n.x - c.x) as i64).pow(2) + ((n.y - c.y) as i64).pow(2);
                    prop_assert_eq!(nd2, d2);
                    if d2 > 0 {
                        let dir = field.direction_to_obstacle(c).unwrap();
                        prop_assert!((dir.norm() - 1.0).abs() < 1e-12);
                        let to = Vector::new((n.x - c.x) as f64, (n.y - c.y) as f64).normalize();
                        prop_assert!((dir - to).norm() < 1e-12);
                    } else {
                        prop_assert_eq!(field.direction_to_obstacle(c), None);
                    }
                }
            }
            // Sampling at a cell centre returns the cell's value.
            let s = field.sample(g.cell_center(c)).unwrap();
            prop_assert!(s == d || (s - d).abs() < 1e-9, "{} vs {}", s, d);
        }
    }

    /// The clearance of a path is never below the brute-force minimum distance from the
    /// path to an obstacle centre and at most resolution * sqrt 2 above it.
    #[test]
    fn path_clearance_is_bounded((w, h, cells) in cells_strategy(),
                                 pts in proptest::collection::vec((0.0..1.0f64, 0.0..1.0f64), 1..5)) {
        let grid = grid_from(w, h, &cells, 0.5);
        let field = DistanceField::new(&grid);
        let g = *grid.geometry();
        let (lo, hi) = g.bounds();
        let path: Vec<Point> = pts.iter().map(|&(a, b)| Point::new(lo.x + a * (hi.x - lo.x), lo.y + b * (hi.y - lo.y))).collect();
        let seeds: Vec<Point> = (0..g.len()).filter(|&i| grid.states()[i] != CellState::Free).map(|i| g.cell_center(g.cell(i))).collect();
        let seg_dist = |p: Point, a: Point, b: Point| {
            let ab = b - a;
            let t = if ab.norm_squared() > 0.0 { ((p - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0) } else { 0.0 };
            (p - (a + ab * t)).norm()
        };
        let exact = seeds.iter().map(|&s| {
            if path.len() == 1 { (s - path[0]).norm() } else {
                path.windows(2).map(|w| seg_dist(s, w[0], w[1])).fold(f64::INFINITY, f64::min)
            }
        }).fold(f64::INFINITY, f64::min);
        let got = field.path_clearance(&path);
        if exact.is_infinite() {
            prop_assert!(got.is_infinite());
        } else {
            prop_assert!(got >= exact - 1e-9, "{} < {}", got, exact);
            prop_assert!(got <= exact + 0.5 * 2f64.sqrt() + 1e-9, "{} vs {}", got, exact);
        }
    }
}

#[test]
fn gradient_points_away_and_matches_finite_differences() {
    let grid = OccupancyGrid::from_ascii(
        "
..........
..........
....#.....
..........
..........",
        Point::origin(),
        1.0,
    )
    .unwrap();
    let field = DistanceField::new(&grid);
    let obstacle = Point::new(4.5, 2.5);
    for p in [
        Point::new(7.3, 1.2),
        Point::new(1.1, 3.9),
        Point::new(6.2, 2.7),
    ] {
        let g = field.gradient(p).unwrap();
        assert!(g.dot(&(p - obstacle)) > 0.0, "{p:?}: {g:?}");
        let h = 1e-6;
        let fd = Vector::new(
            (field.sample(p + Vector::new(h, 0.0)).unwrap()
                - field.sample(p - Vector::new(h, 0.0)).unwrap())
                / (2.0 * h),
            (field.sample(p + Vector::new(0.0, h)).unwrap()
                - field.sample(p - Vector::new(0.0, h)).unwrap())
                / (2.0 * h),
        );
        assert!((g - fd).norm() < 1e-6, "{g:?} vs {fd:?}");
    }
    // Halfway between centres (5.5, 2.5) [1 m] and (6.5, 2.5) [2 m]: 1.5 m.
    assert!((field.sample(Point::new(6.0, 2.5)).unwrap() - 1.5).abs() < 1e-12);
    // Outside the centres' hull the value clamps to the edge.
    assert_eq!(
        field.sample(Point::new(-3.0, 2.5)),
        field.distance(Cell::new(0, 2))
    );
    assert_eq!(field.sample(Point::new(f64::NAN, 1.0)), None);
    // No obstacles at all.
    let empty = OccupancyGrid::from_ascii("...\n...", Point::origin(), 1.0).unwrap();
    let f = DistanceField::new(&empty);
    assert_eq!(f.sample(Point::new(1.0, 1.0)), Some(f64::INFINITY));
    assert_eq!(f.gradient(Point::new(1.0, 1.0)), None);
    assert_eq!(
        f.path_clearance(&[Point::new(0.5, 0.5), Point::new(2.5, 1.5)]),
        f64::INFINITY
    );
    // With the boundary as an obstacle, the ring beyond the edge is nearest.
    let f = DistanceField::with_params(
        &empty,
        &DistanceParams {
            boundary_is_obstacle: true,
            ..Default::default()
        },
    );
    assert_eq!(f.distance(Cell::new(1, 0)), Some(1.0));
    assert_eq!(f.nearest(Cell::new(1, 0)), Some(Cell::new(1, -1)));
}

#[test]
fn large_field_matches_brute_force_on_a_sample() {
    let g = grid::movingai::load_map(crate::common::data("movingai/random512-10-0.map")).unwrap();
    let field = DistanceField::new(&g);
    let params = DistanceParams::default();
    for i in (0..g.geometry().len()).step_by(4099) {
        let c = g.geometry().cell(i);
        let d2 = brute(&g, c, &params).unwrap();
        assert_eq!(field.distance(c).unwrap(), (d2 as f64).sqrt());
    }
}
