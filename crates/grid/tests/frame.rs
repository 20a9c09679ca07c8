//! World <-> cell conversions.

use grid::{Cell, GridGeometry, Point, compass_deg_to_yaw, wrap_angle, yaw_to_compass_deg};
use proptest::prelude::*;

fn geometry() -> impl Strategy<Value = GridGeometry> {
    (
        -1e4..1e4f64,
        -1e4..1e4f64,
        prop_oneof![Just(1.0), Just(0.05), Just(0.3), 0.01..10.0f64],
        1u32..2000,
        1u32..2000,
    )
        .prop_map(|(ox, oy, r, w, h)| GridGeometry::new(Point::new(ox, oy), r, w, h).unwrap())
}

proptest! {
    #[test]
    fn cell_centre_round_trips(g in geometry(), fx in 0.0..1.0f64, fy in 0.0..1.0f64) {
        let c = Cell::new((fx * g.width() as f64) as i32, (fy * g.height() as f64) as i32);
        prop_assume!(g.contains(c));
        prop_assert_eq!(g.world_to_cell(g.cell_center(c)), Some(c));
        let i = g.index(c).unwrap();
        prop_assert_eq!(g.cell(i), c);
        let (lo, hi) = g.cell_bounds(c);
        let centre = g.cell_center(c);
        prop_assert!(lo.x < centre.x && centre.x < hi.x && lo.y < centre.y && centre.y < hi.y);
    }

    /// Every point inside the grid maps to a cell whose (half-open) square contains it, up to
    /// the rounding of the division when the point sits within an ulp of an edge.
    #[test]
    fn points_land_in_their_cell(g in geometry(), fx in 0.0..1.0f64, fy in 0.0..1.0f64) {
        let (lo, hi) = g.bounds();
        let p = Point::new(lo.x + fx * (hi.x - lo.x), lo.y + fy * (hi.y - lo.y));
        let Some(c) = g.world_to_cell(p) else {
            // Only the outer north/east edges (rounded) fall outside.
            prop_assert!(p.x >= hi.x - 1e-9 * hi.x.abs().max(1.0) || p.y >= hi.y - 1e-9 * hi.y.abs().max(1.0));
            return Ok(());
        };
        let (clo, chi) = g.cell_bounds(c);
        let tol = 1e-9 * g.resolution().max(p.x.abs()).max(p.y.abs());
        prop_assert!(p.x >= clo.x - tol && p.x <= chi.x + tol, "{:?} not in {:?}", p, (clo, chi));
        prop_assert!(p.y >= clo.y - tol && p.y <= chi.y + tol, "{:?} not in {:?}", p, (clo, chi));
    }

    #[test]
    fn heading_conversions_invert(yaw in -10.0..10.0f64) {
        let back = compass_deg_to_yaw(yaw_to_compass_deg(yaw));
        prop_assert!(wrap_angle(back - yaw).abs() < 1e-9);
        let c = yaw_to_compass_deg(yaw);
        prop_assert!((0.0..360.0).contains(&c));
        let w = wrap_angle(yaw);
        prop_assert!(w > -std::f64::consts::PI && w <= std::f64::consts::PI);
    }
}

#[test]
fn outside_and_non_finite_points_have_no_cell() {
    let g = GridGeometry::new(Point::new(-0.5, -0.5), 1.0, 50, 100).unwrap();
    for p in [
        Point::new(-0.6, 0.0),
        Point::new(49.5, 0.0),
        Point::new(0.0, 99.5),
        Point::new(f64::NAN, 0.0),
        Point::new(0.0, f64::INFINITY),
        Point::new(1e300, 0.0),
    ] {
        assert_eq!(g.world_to_cell(p), None, "{p:?}");
    }
    assert_eq!(
        g.world_to_cell_unbounded(Point::new(-0.6, 0.0)),
        Some(Cell::new(-1, 0))
    );
    assert_eq!(g.world_to_cell_unbounded(Point::new(1e300, 0.0)), None);
}
