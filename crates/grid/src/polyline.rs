//! Distances to segments and polylines, and polyline lengths: the one implementation the
//! metrics, the figures and the planners share.

use crate::{Point, Real};

/// The parameter `t` in `[0, 1]` of the point of the closed segment `a`-`b` closest to `p`
/// (the projection of `p` onto the line, clamped to the segment); 0 when the segment has
/// zero length.
///
/// ```
/// use grid::{Point, segment_parameter};
/// let (a, b) = (Point::new(-1.0, 0.0), Point::new(1.0, 0.0));
/// assert_eq!(segment_parameter(Point::new(0.0, 1.0), a, b), 0.5);
/// assert_eq!(segment_parameter(Point::new(5.0, 1.0), a, b), 1.0); // clamped to b
/// ```
#[inline]
pub fn segment_parameter(p: Point, a: Point, b: Point) -> Real {
    let ab = b - a;
    let len2 = ab.norm_squared();
    if len2 == 0.0 {
        return 0.0;
    }
    ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
}

/// The point of the closed segment `a`-`b` closest to `p`: `a + t (b - a)` with `t` from
/// [`segment_parameter`]; `a` when the segment has zero length.
///
/// ```
/// use grid::{Point, closest_point_on_segment};
/// let (a, b) = (Point::new(-1.0, 0.0), Point::new(1.0, 0.0));
/// assert_eq!(closest_point_on_segment(Point::new(0.0, 1.0), a, b), Point::new(0.0, 0.0));
/// assert_eq!(closest_point_on_segment(Point::new(-3.0, 2.0), a, b), a);
/// ```
#[inline]
pub fn closest_point_on_segment(p: Point, a: Point, b: Point) -> Point {
    let ab = b - a;
    if ab.norm_squared() == 0.0 {
        return a;
    }
    a + ab * segment_parameter(p, a, b)
}

/// Euclidean distance from `p` to the closed segment `a`-`b`: `|p - c|` for the closest
/// point `c` ([`closest_point_on_segment`]).
///
/// ```
/// use grid::{Point, point_segment_distance};
/// let (a, b) = (Point::new(-1.0, 0.0), Point::new(1.0, 0.0));
/// assert_eq!(point_segment_distance(Point::new(0.0, 1.0), a, b), 1.0);
/// assert_eq!(point_segment_distance(Point::new(4.0, 4.0), a, b), 5.0); // from b
/// ```
#[inline]
pub fn point_segment_distance(p: Point, a: Point, b: Point) -> Real {
    (p - closest_point_on_segment(p, a, b)).norm()
}

/// Distance from `p` to the nearest point of the polyline `route`: the distance to its
/// point when it has one, `INFINITY` when it is empty.
///
/// ```
/// use grid::{Point, point_polyline_distance};
/// let route = [Point::new(0.0, 0.0), Point::new(10.0, 0.0), Point::new(10.0, 10.0)];
/// assert_eq!(point_polyline_distance(Point::new(7.0, 2.0), &route), 2.0);
/// assert_eq!(point_polyline_distance(Point::new(13.0, 5.0), &route), 3.0);
/// assert_eq!(point_polyline_distance(Point::new(0.0, 0.0), &[]), f64::INFINITY);
/// ```
pub fn point_polyline_distance(p: Point, route: &[Point]) -> Real {
    match route {
        [] => Real::INFINITY,
        [only] => (p - only).norm(),
        _ => route
            .windows(2)
            .map(|w| point_segment_distance(p, w[0], w[1]))
            .fold(Real::INFINITY, Real::min),
    }
}

/// Length of a polyline, metres: the sum of its segments' lengths, `+0` for fewer than two
/// points.
///
/// ```
/// use grid::{Point, polyline_length};
/// let l = polyline_length(&[Point::new(0.0, 0.0), Point::new(3.0, 4.0), Point::new(3.0, 6.0)]);
/// assert_eq!(l, 7.0);
/// ```
pub fn polyline_length(points: &[Point]) -> Real {
    points
        .windows(2)
        .map(|w| (w[1] - w[0]).norm())
        // Not `sum()`: an empty f64 sum is -0.0.
        .fold(0.0, |total, l| total + l)
}
