//! Exact geometric predicates on `f64` inputs (Shewchuk 1997, "Adaptive Precision
//! Floating-Point Arithmetic and Fast Robust Geometric Predicates").
//!
//! [`orient`] returns the exact sign of the orientation determinant: a fast floating-point
//! evaluation with an error bound, and exact expansion arithmetic when the bound cannot
//! decide. Segment and point-in-polygon tests built on it are exact for their `f64` inputs.

use crate::{Point, Real, Vector};
use std::cmp::Ordering;

/// Shewchuk's `ccwerrboundA`: (3 + 16 eps) eps with eps = 2^-53.
const CCW_ERR_BOUND_A: Real = (3.0 + 16.0 * (Real::EPSILON / 2.0)) * (Real::EPSILON / 2.0);

#[inline]
fn two_sum(a: Real, b: Real) -> (Real, Real) {
    let x = a + b;
    let bv = x - a;
    let av = x - bv;
    (x, (a - av) + (b - bv))
}

#[inline]
fn two_diff(a: Real, b: Real) -> (Real, Real) {
    let x = a - b;
    let bv = a - x;
    let av = x + bv;
    (x, (a - av) + (bv - b))
}

#[inline]
fn two_product(a: Real, b: Real) -> (Real, Real) {
    let x = a * b;
    // The rounding error of a product is exactly representable; FMA computes it.
    (x, a.mul_add(b, -x))
}

/// Adds `b` to the nonoverlapping expansion `e` (increasing magnitude) in place.
fn grow(e: &mut Vec<Real>, b: Real) {
    let mut q = b;
    for c in e.iter_mut() {
        let (s, h) = two_sum(q, *c);
        *c = h;
        q = s;
    }
    e.push(q);
}

/// Exact sign of `(a - c) x (b - c)`, i.e. twice the signed area of triangle `abc`:
/// `Greater` when `a, b, c` turn counter-clockwise, `Less` clockwise, `Equal` collinear.
pub(crate) fn orient(a: Point, b: Point, c: Point) -> Ordering {
    let det_left = (a.x - c.x) * (b.y - c.y);
    let det_right = (a.y - c.y) * (b.x - c.x);
    let det = det_left - det_right;
    let bound = CCW_ERR_BOUND_A * (det_left.abs() + det_right.abs());
    if det > bound {
        return Ordering::Greater;
    }
    if -det > bound {
        return Ordering::Less;
    }
    if det_left == 0.0 && det_right == 0.0 {
        // Both products are exactly zero only if a factor is; the sign is exact.
        return Ordering::Equal;
    }
    orient_exact(a, b, c)
}

fn orient_exact(a: Point, b: Point, c: Point) -> Ordering {
    let (acx, acx0) = two_diff(a.x, c.x);
    let (bcy, bcy0) = two_diff(b.y, c.y);
    let (acy, acy0) = two_diff(a.y, c.y);
    let (bcx, bcx0) = two_diff(b.x, c.x);
    let mut e: Vec<Real> = Vec::with_capacity(17);
    let mut add_product = |x: [Real; 2], y: [Real; 2], sign: Real| {
        for &xi in &x {
            for &yi in &y {
                let (p, q) = two_product(xi, yi);
                grow(&mut e, sign * q);
                grow(&mut e, sign * p);
            }
        }
    };
    add_product([acx, acx0], [bcy, bcy0], 1.0);
    add_product([acy, acy0], [bcx, bcx0], -1.0);
    // The most significant nonzero component carries the sign.
    match e.iter().rev().find(|&&v| v != 0.0) {
        Some(v) if *v > 0.0 => Ordering::Greater,
        Some(_) => Ordering::Less,
        None => Ordering::Equal,
    }
}

/// Whether `p` lies within the closed axis-aligned box spanned by `a` and `b`.
#[inline]
fn in_box(a: Point, b: Point, p: Point) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

/// Whether the closed segments `ab` and `cd` share a point (exact).
pub(crate) fn segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool {
    use Ordering::Equal;
    let o1 = orient(a, b, c);
    let o2 = orient(a, b, d);
    let o3 = orient(c, d, a);
    let o4 = orient(c, d, b);
    // A proper crossing: each segment's ends lie strictly on opposite sides of the other.
    let proper = o1 != Equal && o2 != Equal && o1 != o2 && o3 != Equal && o4 != Equal && o3 != o4;
    proper
        || (o1 == Equal && in_box(a, b, c))
        || (o2 == Equal && in_box(a, b, d))
        || (o3 == Equal && in_box(c, d, a))
        || (o4 == Equal && in_box(c, d, b))
}

/// Whether `p` lies in the closed convex polygon with counter-clockwise `vertices` (exact).
pub(crate) fn convex_contains(vertices: &[Point], p: Point) -> bool {
    let n = vertices.len();
    (0..n).all(|i| orient(vertices[i], vertices[(i + 1) % n], p) != Ordering::Less)
}

/// Whether the closed segment `ab` meets the closed convex polygon with counter-clockwise
/// `vertices` (exact).
pub(crate) fn segment_meets_convex(vertices: &[Point], a: Point, b: Point) -> bool {
    if convex_contains(vertices, a) || convex_contains(vertices, b) {
        return true;
    }
    // Neither end inside: the segment meets the polygon iff it meets its boundary.
    let n = vertices.len();
    (0..n).any(|i| segments_intersect(a, b, vertices[i], vertices[(i + 1) % n]))
}

/// The offset from the point of the closed segment `ab` closest to `p` to `p`, rounded as
/// `(p - a) - t (b - a)` with `t` from [`crate::segment_parameter`].
///
/// Not `p - c` for the closest point `c` (as [`crate::point_segment_distance`] rounds): the
/// rasteriser's and the checker's closed `<=` decisions were fixed with this rounding, and
/// the two differ by an ulp now and then.
#[inline]
fn segment_offset(p: Point, a: Point, b: Point) -> Vector {
    (p - a) - (b - a) * crate::segment_parameter(p, a, b)
}

/// Euclidean distance from `p` to the closed segment `ab` (see [`segment_offset`]).
#[inline]
pub(crate) fn point_segment_distance(p: Point, a: Point, b: Point) -> Real {
    segment_offset(p, a, b).norm()
}

/// Squared Euclidean distance from `p` to the closed segment `ab` (see [`segment_offset`]).
#[inline]
pub(crate) fn point_segment_distance_squared(p: Point, a: Point, b: Point) -> Real {
    segment_offset(p, a, b).norm_squared()
}

/// Whether `p` lies inside the closed ring (a simple polygon) or on it, by the winding
/// number with exact orientation tests.
pub(crate) fn ring_contains(ring: &[Point], p: Point) -> bool {
    let n = ring.len();
    let mut winding = 0i32;
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let o = orient(a, b, p);
        if o == Ordering::Equal && in_box(a, b, p) {
            return true;
        }
        if a.y <= p.y {
            if b.y > p.y && o == Ordering::Greater {
                winding += 1;
            }
        } else if b.y <= p.y && o == Ordering::Less {
            winding -= 1;
        }
    }
    winding != 0
}

/// Distance between the closed segments `ab` and `cd` (0 when they meet, exactly).
pub(crate) fn segment_segment_distance(a: Point, b: Point, c: Point, d: Point) -> Real {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_is_exact_near_degeneracy() {
        let a = Point::new(0.5, 0.5);
        let b = Point::new(12.0, 12.0);
        // Points one ulp off the diagonal y = x: a naive determinant often gets these wrong.
        for i in 0..200 {
            let x = 0.5 + i as Real * 0.1;
            let up = Point::new(x, f64::from_bits(x.to_bits() + 1));
            let down = Point::new(x, f64::from_bits(x.to_bits() - 1));
            assert_eq!(orient(a, b, Point::new(x, x)), Ordering::Equal);
            assert_eq!(orient(a, b, up), Ordering::Greater, "{x}");
            assert_eq!(orient(a, b, down), Ordering::Less, "{x}");
        }
    }

    #[test]
    fn segment_tests() {
        let p = |x, y| Point::new(x, y);
        assert!(segments_intersect(
            p(0.0, 0.0),
            p(2.0, 2.0),
            p(0.0, 2.0),
            p(2.0, 0.0)
        ));
        // Touching at an end point counts.
        assert!(segments_intersect(
            p(0.0, 0.0),
            p(1.0, 1.0),
            p(1.0, 1.0),
            p(2.0, 0.0)
        ));
        // Collinear, overlapping and disjoint.
        assert!(segments_intersect(
            p(0.0, 0.0),
            p(2.0, 0.0),
            p(1.0, 0.0),
            p(3.0, 0.0)
        ));
        assert!(!segments_intersect(
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(1.5, 0.0),
            p(3.0, 0.0)
        ));
        assert!(!segments_intersect(
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(0.0, 1.0),
            p(1.0, 1.0)
        ));
        let sq = [p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0)];
        assert!(segment_meets_convex(&sq, p(-1.0, 2.0), p(2.0, -1.0)));
        assert!(segment_meets_convex(&sq, p(0.0, 2.0), p(2.0, 0.0))); // through the corner
        assert!(!segment_meets_convex(&sq, p(0.0, 2.1), p(2.1, 0.0)));
        assert!(
            (segment_segment_distance(p(0.0, 0.0), p(1.0, 0.0), p(0.0, 2.0), p(1.0, 3.0)) - 2.0)
                .abs()
                < 1e-15
        );
    }
}
