//! Closed-form geometry on obstacles: the exact core behind inflation, the shape checker and
//! the clearance queries.
//!
//! Every obstacle becomes a [`Solid`]: an axis-aligned box, a disc, a convex polygon
//! (counter-clockwise) or a simple polygon (its vertex ring, either winding).
//! Containment and segment-intersection tests use exact orientation predicates (discs
//! excepted: their boundary is not representable); distances are closed-form (no iterative
//! GJK tolerance), accurate to a few ulps.

use crate::obstacle::rotated_rectangle_corners;
use crate::predicates::{
    convex_contains, point_segment_distance, point_segment_distance_squared, ring_contains,
    segment_meets_convex, segment_segment_distance, segments_intersect,
};
use crate::{GridError, Obstacle, Point, Real, Vector, na, parry};

/// An obstacle ready for closed-form queries.
#[derive(Clone, Debug)]
pub(crate) enum Solid {
    Aabb { min: Point, max: Point },
    Disc { center: Point, radius: Real },
    Convex { vertices: Vec<Point> },
    Polygon { ring: Vec<Point> },
}

fn ccw(mut v: Vec<Point>) -> Vec<Point> {
    let n = v.len();
    let area2: Real = (0..n)
        .map(|i| {
            let (a, b) = (v[i], v[(i + 1) % n]);
            a.x * b.y - b.x * a.y
        })
        .sum();
    if area2 < 0.0 {
        v.reverse();
    }
    v
}

impl Solid {
    /// The solid for a validated obstacle.
    pub(crate) fn from_obstacle(o: &Obstacle) -> Result<Self, GridError> {
        o.validate()?;
        let pt = |p: &[Real; 2]| Point::new(p[0], p[1]);
        Ok(match o {
            Obstacle::Rectangle { min, max } => Solid::Aabb {
                min: pt(min),
                max: pt(max),
            },
            Obstacle::RotatedRectangle {
                center,
                size,
                angle,
            } => Solid::Convex {
                vertices: rotated_rectangle_corners(*center, *size, *angle).to_vec(),
            },
            Obstacle::Circle { center, radius } => Solid::Disc {
                center: pt(center),
                radius: *radius,
            },
            Obstacle::ConvexPolygon { points } => Solid::Convex {
                vertices: ccw(points.iter().map(pt).collect()),
            },
            // Validation proved the ring simple; every query works on the ring itself.
            Obstacle::Polygon { points } => Solid::Polygon {
                ring: points.iter().map(pt).collect(),
            },
        })
    }

    /// Solids for a parry shape placed at `iso`: balls, cuboids, convex polygons, triangles
    /// and compounds of those.
    pub(crate) fn from_parry(
        iso: &na::Isometry2<Real>,
        shape: &dyn parry::shape::Shape,
        out: &mut Vec<Solid>,
    ) -> Result<(), GridError> {
        let finite = |p: Point| p.x.is_finite() && p.y.is_finite();
        let convex = |pts: Vec<Point>, out: &mut Vec<Solid>| -> Result<(), GridError> {
            if !pts.iter().all(|&p| finite(p)) {
                return Err(GridError::NonFinite {
                    what: "parry shape vertex".into(),
                });
            }
            out.push(Solid::Convex { vertices: ccw(pts) });
            Ok(())
        };
        if let Some(ball) = shape.as_ball() {
            let c = iso * Point::origin();
            if !finite(c) || !ball.radius.is_finite() || ball.radius <= 0.0 {
                return Err(GridError::InvalidShape {
                    shape: "parry ball",
                    reason: format!("radius {} must be positive and finite", ball.radius),
                });
            }
            out.push(Solid::Disc {
                center: c,
                radius: ball.radius,
            });
        } else if let Some(cuboid) = shape.as_cuboid() {
            let h = cuboid.half_extents;
            let pts = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .iter()
                .map(|&(sx, sy)| iso * Point::new(sx * h.x, sy * h.y))
                .collect();
            convex(pts, out)?;
        } else if let Some(poly) = shape.as_convex_polygon() {
            convex(poly.points().iter().map(|p| iso * p).collect(), out)?;
        } else if let Some(t) = shape.as_triangle() {
            convex(vec![iso * t.a, iso * t.b, iso * t.c], out)?;
        } else if let Some(compound) = shape.as_compound() {
            for (part_iso, part) in compound.shapes() {
                Solid::from_parry(&(iso * part_iso), part.0.as_ref(), out)?;
            }
        } else {
            return Err(GridError::UnsupportedShape {
                shape_type: format!("{:?}", shape.shape_type()),
            });
        }
        Ok(())
    }

    /// Axis-aligned bounding box `(min, max)`.
    pub(crate) fn aabb(&self) -> (Point, Point) {
        let of = |pts: &mut dyn Iterator<Item = Point>| {
            let mut lo = Point::new(Real::INFINITY, Real::INFINITY);
            let mut hi = Point::new(Real::NEG_INFINITY, Real::NEG_INFINITY);
            for p in pts {
                lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
                hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
            }
            (lo, hi)
        };
        match self {
            Solid::Aabb { min, max } => (*min, *max),
            Solid::Disc { center, radius } => (
                center - Vector::new(*radius, *radius),
                center + Vector::new(*radius, *radius),
            ),
            Solid::Convex { vertices } => of(&mut vertices.iter().copied()),
            Solid::Polygon { ring, .. } => of(&mut ring.iter().copied()),
        }
    }

    /// Whether `p` lies in the closed solid (exact except for discs).
    pub(crate) fn contains(&self, p: Point) -> bool {
        match self {
            Solid::Aabb { min, max } => {
                p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y
            }
            Solid::Disc { center, radius } => (p - center).norm_squared() <= radius * radius,
            Solid::Convex { vertices } => convex_contains(vertices, p),
            Solid::Polygon { ring, .. } => ring_contains(ring, p),
        }
    }

    /// Euclidean distance from `p` to the solid, 0 inside.
    pub(crate) fn distance_to_point(&self, p: Point) -> Real {
        match self {
            Solid::Aabb { min, max } => {
                let dx = (min.x - p.x).max(p.x - max.x).max(0.0);
                let dy = (min.y - p.y).max(p.y - max.y).max(0.0);
                (dx * dx + dy * dy).sqrt()
            }
            Solid::Disc { center, radius } => ((p - center).norm() - radius).max(0.0),
            Solid::Convex { vertices } => {
                if convex_contains(vertices, p) {
                    0.0
                } else {
                    ring_distance(vertices, p)
                }
            }
            Solid::Polygon { ring, .. } => {
                if ring_contains(ring, p) {
                    0.0
                } else {
                    ring_distance(ring, p)
                }
            }
        }
    }

    /// Whether the closed segment `ab` meets the closed solid (exact except for discs).
    pub(crate) fn meets_segment(&self, a: Point, b: Point) -> bool {
        match self {
            Solid::Aabb { min, max } => {
                let v = [
                    *min,
                    Point::new(max.x, min.y),
                    *max,
                    Point::new(min.x, max.y),
                ];
                segment_meets_convex(&v, a, b)
            }
            Solid::Disc { center, radius } => point_segment_distance(*center, a, b) <= *radius,
            Solid::Convex { vertices } => segment_meets_convex(vertices, a, b),
            Solid::Polygon { ring } => {
                // Either end inside, or the segment crosses the boundary.
                let n = ring.len();
                ring_contains(ring, a)
                    || ring_contains(ring, b)
                    || (0..n).any(|i| segments_intersect(a, b, ring[i], ring[(i + 1) % n]))
            }
        }
    }

    /// Distance between the closed segment `ab` and the solid, 0 when they meet.
    pub(crate) fn distance_to_segment(&self, a: Point, b: Point) -> Real {
        if let Solid::Disc { center, radius } = self {
            return (point_segment_distance(*center, a, b) - radius).max(0.0);
        }
        if self.meets_segment(a, b) {
            return 0.0;
        }
        let ring_dist = |ring: &[Point]| {
            let n = ring.len();
            (0..n)
                .map(|i| segment_segment_distance(a, b, ring[i], ring[(i + 1) % n]))
                .fold(Real::INFINITY, Real::min)
        };
        match self {
            Solid::Aabb { min, max } => ring_dist(&[
                *min,
                Point::new(max.x, min.y),
                *max,
                Point::new(min.x, max.y),
            ]),
            Solid::Convex { vertices } => ring_dist(vertices),
            Solid::Polygon { ring, .. } => ring_dist(ring),
            Solid::Disc { .. } => unreachable!("handled above"),
        }
    }

    /// Whether `p` is within `radius` of the closed solid (closed: distance <= radius).
    /// Exact containment decides when `radius` is 0.
    pub(crate) fn point_within(&self, p: Point, radius: Real) -> bool {
        if radius == 0.0 {
            return self.contains(p);
        }
        let r2 = radius * radius;
        let near_ring = |ring: &[Point]| {
            let n = ring.len();
            (0..n).any(|i| point_segment_distance_squared(p, ring[i], ring[(i + 1) % n]) <= r2)
        };
        match self {
            Solid::Aabb { min, max } => {
                let dx = (min.x - p.x).max(p.x - max.x).max(0.0);
                let dy = (min.y - p.y).max(p.y - max.y).max(0.0);
                dx * dx + dy * dy <= r2
            }
            Solid::Disc { .. } => self.distance_to_point(p) <= radius,
            Solid::Convex { vertices } => near_ring(vertices) || convex_contains(vertices, p),
            // Near the boundary or inside it: the winding number needs no triangles.
            Solid::Polygon { ring, .. } => near_ring(ring) || ring_contains(ring, p),
        }
    }

    /// Whether the closed segment `ab` comes within `radius` of the solid.
    #[inline]
    pub(crate) fn segment_within(&self, a: Point, b: Point, radius: Real) -> bool {
        if radius == 0.0 {
            self.meets_segment(a, b)
        } else {
            self.distance_to_segment(a, b) <= radius
        }
    }
}

fn ring_distance(ring: &[Point], p: Point) -> Real {
    let n = ring.len();
    (0..n)
        .map(|i| point_segment_distance(p, ring[i], ring[(i + 1) % n]))
        .fold(Real::INFINITY, Real::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn winding_containment_equals_the_triangulation() {
        // A U with a notch, on a quarter lattice: vertices, edges and interior all hit.
        let u = Obstacle::Polygon {
            points: vec![
                [0.0, 0.0],
                [6.0, 0.0],
                [6.0, 5.0],
                [4.0, 5.0],
                [4.0, 2.0],
                [2.0, 2.0],
                [2.0, 5.0],
                [0.0, 5.0],
            ],
        };
        let Solid::Polygon { ring } = Solid::from_obstacle(&u).unwrap() else {
            panic!("a polygon")
        };
        let Obstacle::Polygon { points } = &u else {
            unreachable!()
        };
        let triangles: Vec<Vec<Point>> = crate::obstacle::ear_clip(points)
            .unwrap()
            .iter()
            .map(|t| ccw(t.iter().map(|p| Point::new(p[0], p[1])).collect()))
            .collect();
        let mut inside = 0;
        for i in -4..=28 {
            for j in -4..=24 {
                let p = Point::new(i as Real / 4.0, j as Real / 4.0);
                let by_triangles = triangles.iter().any(|t| convex_contains(t, p));
                assert_eq!(ring_contains(&ring, p), by_triangles, "{p:?}");
                inside += by_triangles as usize;
            }
        }
        // 25 x 21 lattice points in the bounding box [0, 6] x [0, 5], less the open notch
        // (2, 4) x (2, 5]: 7 columns x 12 rows.
        assert_eq!(inside, 25 * 21 - 7 * 12);
    }
}
