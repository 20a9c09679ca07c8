//! Segment and polyline distances, polyline lengths and obstacle outlines, against values
//! worked out by hand (3-4-5 triangles, unit circles, 45-degree rotations).

use grid::{
    Obstacle, Point, closest_point_on_segment, point_polyline_distance, point_segment_distance,
    polyline_length, segment_parameter,
};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_4, SQRT_2};

fn p(x: f64, y: f64) -> Point {
    Point::new(x, y)
}

fn near(a: Point, b: Point) -> bool {
    (a - b).norm() < 1e-12
}

#[test]
fn point_to_segment() {
    let (a, b) = (p(-1.0, 0.0), p(1.0, 0.0));
    // Straight above the midpoint.
    assert_eq!(segment_parameter(p(0.0, 1.0), a, b), 0.5);
    assert_eq!(closest_point_on_segment(p(0.0, 1.0), a, b), p(0.0, 0.0));
    assert_eq!(point_segment_distance(p(0.0, 1.0), a, b), 1.0);
    // Beyond a: the end is closest, (-4, 3) - (-1, 0) = (-3, 3).
    assert_eq!(segment_parameter(p(-4.0, 3.0), a, b), 0.0);
    assert_eq!(closest_point_on_segment(p(-4.0, 3.0), a, b), a);
    assert_eq!(point_segment_distance(p(-4.0, 3.0), a, b), 18f64.sqrt());
    // Beyond b: (4, 4) - (1, 0) = (3, 4), length 5.
    assert_eq!(segment_parameter(p(4.0, 4.0), a, b), 1.0);
    assert_eq!(point_segment_distance(p(4.0, 4.0), a, b), 5.0);
    // A diagonal: (0, 2) projects onto (0, 0)-(2, 2) at t = (0 * 2 + 2 * 2) / 8 = 0.5.
    assert_eq!(
        segment_parameter(p(0.0, 2.0), p(0.0, 0.0), p(2.0, 2.0)),
        0.5
    );
    assert_eq!(
        closest_point_on_segment(p(0.0, 2.0), p(0.0, 0.0), p(2.0, 2.0)),
        p(1.0, 1.0)
    );
    assert_eq!(
        point_segment_distance(p(0.0, 2.0), p(0.0, 0.0), p(2.0, 2.0)),
        SQRT_2
    );
    // A segment of zero length is its point: (3, 4) is 5 from the origin.
    let o = p(0.0, 0.0);
    assert_eq!(segment_parameter(p(3.0, 4.0), o, o), 0.0);
    assert_eq!(closest_point_on_segment(p(3.0, 4.0), o, o), o);
    assert_eq!(point_segment_distance(p(3.0, 4.0), o, o), 5.0);
}

#[test]
fn point_to_polyline_and_length() {
    let route = [p(0.0, 0.0), p(10.0, 0.0), p(10.0, 10.0)];
    assert_eq!(point_polyline_distance(p(7.0, 2.0), &route), 2.0); // above the first leg
    assert_eq!(point_polyline_distance(p(13.0, 5.0), &route), 3.0); // east of the second
    assert_eq!(point_polyline_distance(p(5.0, -1.0), &route), 1.0);
    assert_eq!(point_polyline_distance(p(12.0, 12.0), &route), 8f64.sqrt()); // past the end
    assert_eq!(point_polyline_distance(p(10.0, 0.0), &route), 0.0); // the corner
    assert_eq!(point_polyline_distance(p(4.0, 5.0), &[p(1.0, 1.0)]), 5.0);
    assert_eq!(point_polyline_distance(p(4.0, 5.0), &[]), f64::INFINITY);

    assert_eq!(polyline_length(&route), 20.0);
    assert_eq!(
        polyline_length(&[p(0.0, 0.0), p(3.0, 4.0), p(3.0, 6.0)]),
        7.0
    );
    // A closed square ring of side 2: perimeter 8.
    let square = [
        p(0.0, 0.0),
        p(2.0, 0.0),
        p(2.0, 2.0),
        p(0.0, 2.0),
        p(0.0, 0.0),
    ];
    assert_eq!(polyline_length(&square), 8.0);
    // Fewer than two points: +0 (not the -0 of an empty float sum).
    assert_eq!(polyline_length(&[]).to_bits(), 0.0f64.to_bits());
    assert_eq!(polyline_length(&[p(5.0, 5.0)]).to_bits(), 0.0f64.to_bits());
}

proptest! {
    /// The distance is attained at the closest point and no sampled point of the segment is
    /// nearer (brute force over 1001 points).
    #[test]
    fn segment_distance_is_the_minimum(ax in -9.0..9.0f64, ay in -9.0..9.0f64,
                                       bx in -9.0..9.0f64, by in -9.0..9.0f64,
                                       px in -9.0..9.0f64, py in -9.0..9.0f64) {
        let (a, b, q) = (p(ax, ay), p(bx, by), p(px, py));
        let t = segment_parameter(q, a, b);
        prop_assert!((0.0..=1.0).contains(&t));
        let c = closest_point_on_segment(q, a, b);
        let d = point_segment_distance(q, a, b);
        prop_assert_eq!(d, (q - c).norm());
        let sampled = (0..=1000)
            .map(|k| (q - (a + (b - a) * (k as f64 / 1000.0))).norm())
            .fold(f64::INFINITY, f64::min);
        prop_assert!(d <= sampled + 1e-12);
        prop_assert!(sampled <= d + (b - a).norm() / 1000.0 + 1e-12);
    }
}

#[test]
fn rectangle_and_polygon_outlines_are_their_vertices() {
    let r = Obstacle::Rectangle {
        min: [1.0, 2.0],
        max: [4.0, 3.0],
    };
    assert_eq!(
        r.outline(24),
        [p(1.0, 2.0), p(4.0, 2.0), p(4.0, 3.0), p(1.0, 3.0)]
    );
    // Unrotated, a rotated rectangle is the same rectangle, exactly.
    let same = Obstacle::RotatedRectangle {
        center: [2.5, 2.5],
        size: [3.0, 1.0],
        angle: 0.0,
    };
    assert_eq!(same.outline(0), r.outline(0));
    // A 2 x 2 square turned by 45 degrees: its corners land on the axes at sqrt 2.
    let diamond = Obstacle::RotatedRectangle {
        center: [0.0, 0.0],
        size: [2.0, 2.0],
        angle: FRAC_PI_4,
    }
    .outline(0);
    let expect = [
        p(0.0, -SQRT_2),
        p(SQRT_2, 0.0),
        p(0.0, SQRT_2),
        p(-SQRT_2, 0.0),
    ];
    assert_eq!(diamond.len(), 4);
    for (got, want) in diamond.iter().zip(expect) {
        assert!(near(*got, want), "{got:?} vs {want:?}");
    }
    let points = vec![
        [0.0, 0.0],
        [2.0, 0.0],
        [2.0, 1.0],
        [1.0, 1.0],
        [1.0, 2.0],
        [0.0, 2.0],
    ];
    let l = Obstacle::Polygon {
        points: points.clone(),
    };
    let as_points: Vec<Point> = points.iter().map(|q| p(q[0], q[1])).collect();
    assert_eq!(l.outline(8), as_points);
    assert_eq!(Obstacle::ConvexPolygon { points }.outline(3), as_points);
}

#[test]
fn circle_outlines_are_evenly_sampled() {
    let unit = Obstacle::Circle {
        center: [0.0, 0.0],
        radius: 1.0,
    };
    let ring = unit.outline(4);
    let expect = [p(1.0, 0.0), p(0.0, 1.0), p(-1.0, 0.0), p(0.0, -1.0)];
    assert_eq!(ring.len(), 4);
    for (got, want) in ring.iter().zip(expect) {
        assert!(near(*got, want), "{got:?} vs {want:?}");
    }
    assert!(unit.outline(0).is_empty());
    // Radius 2 about (2, 3), 8 points: the second is 45 degrees round, at (2 + sqrt 2,
    // 3 + sqrt 2); every point is on the circle.
    let c = Obstacle::Circle {
        center: [2.0, 3.0],
        radius: 2.0,
    };
    let ring = c.outline(8);
    assert_eq!(ring.len(), 8);
    assert_eq!(ring[0], p(4.0, 3.0));
    assert!(near(ring[1], p(2.0 + SQRT_2, 3.0 + SQRT_2)));
    assert!(near(ring[4], p(0.0, 3.0)));
    for q in ring {
        assert!(((q - p(2.0, 3.0)).norm() - 2.0).abs() < 1e-12);
    }
}
