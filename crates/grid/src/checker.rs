//! The collision-checking interface planners query.

use crate::shape::Solid;
use crate::{GridError, Obstacle, ObstacleSet, Point, Real, Vector, na, parry};
use std::sync::Arc;

/// Free-space queries for a point vehicle (inflation already applied to the obstacles).
///
/// One corner rule holds for every implementation: a segment that passes exactly through a
/// point where two blocked regions touch (two blocked cells meeting at a corner, say) is
/// blocked. A point robot must not slip through a diagonal pinch.
pub trait CollisionChecker {
    /// Whether a point vehicle at `p` is in free space (inside the map and clear of every
    /// inflated obstacle).
    fn point_free(&self, p: Point) -> bool;

    /// Whether every point of the closed segment from `a` to `b` is free.
    fn segment_free(&self, a: Point, b: Point) -> bool;

    /// The sampling bounds `(south-west, north-east)` of the free space, in metres.
    fn bounds(&self) -> (Point, Point);

    /// Distance from `p` to the nearest blocked point, if the checker can tell cheaply.
    fn clearance(&self, _p: Point) -> Option<Real> {
        None
    }
}

/// An exact collision checker over obstacle shapes inflated by a radius, inside map bounds.
///
/// A point `p` is free when it lies strictly inside the bounds and its distance to every
/// obstacle is greater than the inflation radius; a segment is free when both ends are
/// strictly inside the bounds (the bounds are convex) and its distance to every obstacle is
/// greater than the radius. The inflated obstacles are therefore closed (touching is
/// collision), so where two inflated obstacles touch at a single point a segment through
/// that point is blocked: the same corner rule as the grid's line of sight. The bounds are
/// not inflated: they limit where the vehicle's reference point may go.
///
/// Queries are closed-form (no sampling, no iterative tolerance) and independent of any grid
/// resolution. With radius 0 containment and intersection use exact orientation
/// predicates, so a segment through the touching corners of two obstacles is blocked
/// exactly; with a positive radius the distance comparison is accurate to a few ulps.
///
/// ```
/// use grid::{CollisionChecker, Obstacle, Point, ShapeChecker};
/// let box_ = Obstacle::Rectangle { min: [4.0, 4.0], max: [6.0, 6.0] };
/// let checker = ShapeChecker::new(&[box_], 1.0, (Point::new(0.0, 0.0), Point::new(10.0, 10.0)))?;
/// assert!(!checker.point_free(Point::new(3.0, 5.0))); // exactly 1 m from the box: blocked
/// assert!(checker.point_free(Point::new(2.9, 5.0)));
/// assert!(!checker.segment_free(Point::new(1.0, 1.0), Point::new(9.0, 9.0)));
/// assert!(checker.segment_free(Point::new(1.0, 1.0), Point::new(9.0, 1.0)));
/// # Ok::<(), grid::GridError>(())
/// ```
#[derive(Clone, Debug)]
pub struct ShapeChecker {
    solids: Arc<[Solid]>,
    /// Each solid's bounding box grown by the inflation radius: a cheap reject test.
    boxes: Vec<(Point, Point)>,
    inflation: Real,
    bounds: (Point, Point),
    /// The set the solids came from, when built by [`ShapeChecker::from_set`].
    set: Option<ObstacleSet>,
}

fn check_bounds(bounds: (Point, Point)) -> Result<(), GridError> {
    let (min, max) = bounds;
    let ok = [min.x, min.y, max.x, max.y].iter().all(|v| v.is_finite())
        && min.x < max.x
        && min.y < max.y;
    if ok {
        Ok(())
    } else {
        Err(GridError::InvalidBounds {
            min: [min.x, min.y],
            max: [max.x, max.y],
        })
    }
}

pub(crate) fn check_radius(what: &'static str, value: Real) -> Result<(), GridError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(GridError::InvalidInflation { what, value })
    }
}

impl ShapeChecker {
    /// A checker over `obstacles` inflated by `inflation` metres (buffer plus vehicle radius)
    /// inside the rectangle `bounds = (south-west, north-east)`.
    ///
    /// # Errors
    /// Shape validation errors ([`GridError::NonFinite`], [`GridError::InvalidShape`]),
    /// [`GridError::InvalidInflation`], [`GridError::InvalidBounds`].
    pub fn new(
        obstacles: &[Obstacle],
        inflation: Real,
        bounds: (Point, Point),
    ) -> Result<Self, GridError> {
        let solids = obstacles
            .iter()
            .map(Solid::from_obstacle)
            .collect::<Result<Vec<_>, _>>()?;
        Self::from_solids(solids.into(), inflation, bounds)
    }

    /// A checker over the obstacles of `set` inflated by `inflation` metres inside `bounds`,
    /// sharing the set's prepared shapes (nothing is converted or validated again). It
    /// answers every query exactly as [`ShapeChecker::new`] over `set.obstacles()` does.
    ///
    /// ```
    /// use grid::{CollisionChecker, Obstacle, ObstacleSet, Point, ShapeChecker};
    /// let set = ObstacleSet::new(vec![Obstacle::Rectangle { min: [4.0, 4.0], max: [6.0, 6.0] }])?;
    /// let bounds = (Point::new(0.0, 0.0), Point::new(10.0, 10.0));
    /// let checker = ShapeChecker::from_set(set.clone(), 1.0, bounds)?;
    /// assert!(!checker.point_free(Point::new(3.0, 5.0)));
    /// assert_eq!(checker.distance_to_obstacles(Point::new(1.0, 5.0)), 3.0);
    /// assert_eq!(checker.obstacle_set(), Some(&set));
    /// # Ok::<(), grid::GridError>(())
    /// ```
    ///
    /// # Errors
    /// [`GridError::InvalidInflation`], [`GridError::InvalidBounds`].
    pub fn from_set(
        set: ObstacleSet,
        inflation: Real,
        bounds: (Point, Point),
    ) -> Result<Self, GridError> {
        let mut checker = Self::from_solids(set.solids().clone(), inflation, bounds)?;
        checker.set = Some(set);
        Ok(checker)
    }

    /// A checker over parry shapes at their placements: balls, cuboids, convex polygons,
    /// triangles, and compounds of those.
    ///
    /// # Errors
    /// [`GridError::UnsupportedShape`] for other shape types, and as [`ShapeChecker::new`].
    pub fn from_parry(
        shapes: &[(na::Isometry2<Real>, parry::shape::SharedShape)],
        inflation: Real,
        bounds: (Point, Point),
    ) -> Result<Self, GridError> {
        let mut solids = Vec::new();
        for (iso, shape) in shapes {
            Solid::from_parry(iso, shape.0.as_ref(), &mut solids)?;
        }
        Self::from_solids(solids.into(), inflation, bounds)
    }

    pub(crate) fn from_solids(
        solids: Arc<[Solid]>,
        inflation: Real,
        bounds: (Point, Point),
    ) -> Result<Self, GridError> {
        check_radius("inflation radius", inflation)?;
        check_bounds(bounds)?;
        let grow = Vector::new(inflation, inflation);
        let boxes = solids
            .iter()
            .map(|s| {
                let (lo, hi) = s.aabb();
                (lo - grow, hi + grow)
            })
            .collect();
        Ok(Self {
            solids,
            boxes,
            inflation,
            bounds,
            set: None,
        })
    }

    /// The obstacle set this checker shares, if it was built by [`ShapeChecker::from_set`].
    pub fn obstacle_set(&self) -> Option<&ObstacleSet> {
        self.set.as_ref()
    }

    /// The inflation radius in metres.
    pub fn inflation(&self) -> Real {
        self.inflation
    }

    /// Number of convex or polygonal parts checked.
    pub fn len(&self) -> usize {
        self.solids.len()
    }

    /// Whether there are no obstacles.
    pub fn is_empty(&self) -> bool {
        self.solids.is_empty()
    }

    fn strictly_inside(&self, p: Point) -> bool {
        let (lo, hi) = self.bounds;
        p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y
    }

    /// Distance from `p` to the nearest (uninflated) obstacle, `INFINITY` without obstacles;
    /// 0 inside one. This is the closest point of approach to the true shapes.
    pub fn distance_to_obstacles(&self, p: Point) -> Real {
        self.solids
            .iter()
            .map(|s| s.distance_to_point(p))
            .fold(Real::INFINITY, Real::min)
    }

    /// Distance from the closed segment `ab` to the nearest (uninflated) obstacle.
    pub fn segment_distance_to_obstacles(&self, a: Point, b: Point) -> Real {
        self.solids
            .iter()
            .map(|s| s.distance_to_segment(a, b))
            .fold(Real::INFINITY, Real::min)
    }

    /// Distance from a polyline to the nearest (uninflated) obstacle: its minimum clearance,
    /// exact in closed form. `INFINITY` for an empty path or no obstacles.
    pub fn path_distance_to_obstacles(&self, path: &[Point]) -> Real {
        match path {
            [] => Real::INFINITY,
            [p] => self.distance_to_obstacles(*p),
            _ => path
                .windows(2)
                .map(|w| self.segment_distance_to_obstacles(w[0], w[1]))
                .fold(Real::INFINITY, Real::min),
        }
    }
}

#[inline]
fn boxes_overlap(a: (Point, Point), b: (Point, Point)) -> bool {
    a.0.x <= b.1.x && b.0.x <= a.1.x && a.0.y <= b.1.y && b.0.y <= a.1.y
}

impl CollisionChecker for ShapeChecker {
    fn point_free(&self, p: Point) -> bool {
        if !self.strictly_inside(p) {
            return false;
        }
        let r = self.inflation;
        self.solids
            .iter()
            .zip(&self.boxes)
            .all(|(s, &b)| !boxes_overlap((p, p), b) || !s.point_within(p, r))
    }

    fn segment_free(&self, a: Point, b: Point) -> bool {
        if !self.strictly_inside(a) || !self.strictly_inside(b) {
            return false;
        }
        let r = self.inflation;
        let seg_box = (
            Point::new(a.x.min(b.x), a.y.min(b.y)),
            Point::new(a.x.max(b.x), a.y.max(b.y)),
        );
        self.solids
            .iter()
            .zip(&self.boxes)
            .all(|(s, &bx)| !boxes_overlap(seg_box, bx) || !s.segment_within(a, b, r))
    }

    fn bounds(&self) -> (Point, Point) {
        self.bounds
    }

    /// Distance from `p` to the nearest blocked point: an inflated obstacle or the outside
    /// of the bounds; 0 when `p` is not free.
    fn clearance(&self, p: Point) -> Option<Real> {
        if !self.point_free(p) {
            return Some(0.0);
        }
        let (lo, hi) = self.bounds;
        let to_edge = (p.x - lo.x).min(hi.x - p.x).min(p.y - lo.y).min(hi.y - p.y);
        let to_obstacle = self.distance_to_obstacles(p) - self.inflation;
        Some(to_edge.min(to_obstacle).max(0.0))
    }
}
