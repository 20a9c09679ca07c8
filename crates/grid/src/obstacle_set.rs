//! Obstacles prepared once for exact queries, shared by the shape checker, the simulator's
//! world and the closest-point-of-approach metric.

use crate::parry::bounding_volume::{Aabb, BoundingSphere};
use crate::parry::query::{self, ClosestPoints, Ray};
use crate::parry::shape::{Segment, SharedShape};
use crate::shape::Solid;
use crate::{GridError, Obstacle, Point, Real, na};
use std::sync::Arc;

/// One obstacle as a parry shape at its placement, with its bounding box and bounding
/// circle, computed once by [`ObstacleSet`].
#[derive(Clone)]
pub struct PreparedShape {
    isometry: na::Isometry2<Real>,
    shape: SharedShape,
    aabb: Aabb,
    bounding_sphere: BoundingSphere,
}

impl std::fmt::Debug for PreparedShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PreparedShape")
            .field("shape_type", &self.shape.shape_type())
            .field("aabb", &self.aabb)
            .finish_non_exhaustive()
    }
}

impl PreparedShape {
    fn new(obstacle: &Obstacle) -> Result<Self, GridError> {
        let (isometry, shape) = obstacle.to_parry()?;
        let bounding_sphere = shape.compute_bounding_sphere(&isometry);
        let aabb = shape.compute_aabb(&isometry);
        Ok(Self {
            isometry,
            shape,
            aabb,
            bounding_sphere,
        })
    }

    /// The shape's placement in the world frame.
    pub fn isometry(&self) -> &na::Isometry2<Real> {
        &self.isometry
    }

    /// The parry shape, in its own frame (place it with [`PreparedShape::isometry`]).
    pub fn shape(&self) -> &SharedShape {
        &self.shape
    }

    /// The placed shape's axis-aligned bounding box, world frame.
    pub fn aabb(&self) -> &Aabb {
        &self.aabb
    }

    /// The placed shape's bounding circle, world frame.
    pub fn bounding_sphere(&self) -> &BoundingSphere {
        &self.bounding_sphere
    }

    /// Euclidean distance from `p` to the solid shape, 0 inside (parry's point projection).
    pub fn distance_to_point(&self, p: Point) -> Real {
        self.shape.distance_to_point(&self.isometry, &p, true)
    }

    /// Distance along `ray` to the solid shape within `max_time_of_impact` (in units of the
    /// ray's direction), 0 when the ray starts inside; `None` for a miss.
    pub fn cast_ray(&self, ray: &Ray, max_time_of_impact: Real) -> Option<Real> {
        self.shape
            .cast_ray(&self.isometry, ray, max_time_of_impact, true)
    }
}

#[derive(Clone, Default)]
struct Parts {
    obstacles: Vec<Obstacle>,
    shapes: Vec<PreparedShape>,
    /// The closed-form solids of the same obstacles, for [`crate::ShapeChecker::from_set`].
    solids: Arc<[Solid]>,
}

/// Validated obstacles with their parry shapes and bounding volumes, built once and shared:
/// cloning is cheap (the parts sit behind an [`Arc`]).
///
/// One set serves the exact collision checker ([`ShapeChecker::from_set`]), the
/// simulator's world (ray casts, contact) and the closest point of approach
/// ([`ObstacleSet::segment_distance`]), so each obstacle is converted and validated once.
///
/// [`ShapeChecker::from_set`]: crate::ShapeChecker::from_set
///
/// ```
/// use grid::{Obstacle, ObstacleSet, Point};
/// let set = ObstacleSet::new(vec![
///     Obstacle::Rectangle { min: [4.0, 1.0], max: [6.0, 3.0] },
///     Obstacle::Circle { center: [0.0, 10.0], radius: 1.0 },
/// ])?;
/// assert_eq!(set.len(), 2);
/// // Passing below the box from (0, 0) to (10, 0): 1 m away anywhere from x = 4 to 6.
/// let (d, t) = set.segment_distance(0, Point::new(0.0, 0.0), Point::new(10.0, 0.0));
/// assert!((d - 1.0).abs() < 1e-12 && (0.4..=0.6).contains(&t));
/// // (0, 8) is 1 m from the circle's rim, 3 m from the box.
/// let (i, d) = set.nearest(Point::new(0.0, 8.0)).unwrap();
/// assert!(i == 1 && (d - 1.0).abs() < 1e-12);
/// # Ok::<(), grid::GridError>(())
/// ```
#[derive(Clone, Default)]
pub struct ObstacleSet {
    parts: Arc<Parts>,
}

impl std::fmt::Debug for ObstacleSet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObstacleSet")
            .field("obstacles", &self.parts.obstacles)
            .finish_non_exhaustive()
    }
}

/// Two sets are equal when they hold equal obstacles in the same order (the prepared
/// shapes follow from the obstacles).
impl PartialEq for ObstacleSet {
    fn eq(&self, other: &Self) -> bool {
        self.parts.obstacles == other.parts.obstacles
    }
}

impl ObstacleSet {
    /// Validates `obstacles` and prepares their shapes.
    ///
    /// # Errors
    /// [`GridError::InvalidSetObstacle`] naming the first obstacle that fails
    /// [`Obstacle::to_parry`], with that error as its source.
    pub fn new(obstacles: Vec<Obstacle>) -> Result<Self, GridError> {
        Self::prepare(obstacles).map_err(|(index, source)| GridError::InvalidSetObstacle {
            index,
            source: Box::new(source),
        })
    }

    /// As [`ObstacleSet::new`], with the failing index and its bare error.
    pub(crate) fn prepare(obstacles: Vec<Obstacle>) -> Result<Self, (usize, GridError)> {
        let mut shapes = Vec::with_capacity(obstacles.len());
        let mut solids = Vec::with_capacity(obstacles.len());
        for (i, o) in obstacles.iter().enumerate() {
            shapes.push(PreparedShape::new(o).map_err(|e| (i, e))?);
            solids.push(Solid::from_obstacle(o).map_err(|e| (i, e))?);
        }
        Ok(Self {
            parts: Arc::new(Parts {
                obstacles,
                shapes,
                solids: solids.into(),
            }),
        })
    }

    /// Appends `obstacle` and returns its index. The parts are copied first if another
    /// clone shares them (clones never see each other's additions).
    ///
    /// # Errors
    /// The obstacle's own error from [`Obstacle::to_parry`]; the set is unchanged.
    pub fn push(&mut self, obstacle: Obstacle) -> Result<usize, GridError> {
        let shape = PreparedShape::new(&obstacle)?;
        let solid = Solid::from_obstacle(&obstacle)?;
        let parts = Arc::make_mut(&mut self.parts);
        let mut solids = parts.solids.to_vec();
        solids.push(solid);
        parts.solids = solids.into();
        parts.obstacles.push(obstacle);
        parts.shapes.push(shape);
        Ok(parts.obstacles.len() - 1)
    }

    /// The obstacles, in index order.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.parts.obstacles
    }

    /// The prepared shapes, one per obstacle in index order.
    pub fn shapes(&self) -> &[PreparedShape] {
        &self.parts.shapes
    }

    pub(crate) fn solids(&self) -> &Arc<[Solid]> {
        &self.parts.solids
    }

    /// Number of obstacles.
    pub fn len(&self) -> usize {
        self.parts.obstacles.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.parts.obstacles.is_empty()
    }

    /// Exact distance from the closed segment `a`-`b` to obstacle `i`, and the parameter
    /// `t` in `[0, 1]` along the segment where it is attained (the closest point is
    /// `a + t (b - a)`). When the segment meets the obstacle the distance is 0 and `t` is
    /// the first contact; a segment of zero length gives the point distance and `t = 0`.
    ///
    /// Uses parry's segment-shape distance and closest points (exact for every shape grid
    /// builds), and a ray cast for the first contact.
    ///
    /// # Panics
    /// If `i >= self.len()`.
    ///
    /// ```
    /// use grid::{Obstacle, ObstacleSet, Point};
    /// let set = ObstacleSet::new(vec![Obstacle::Circle { center: [5.0, 0.0], radius: 1.0 }])?;
    /// // Straight through the disc: it enters at x = 4, 40% of the way.
    /// let (d, t) = set.segment_distance(0, Point::new(0.0, 0.0), Point::new(10.0, 0.0));
    /// assert_eq!(d, 0.0);
    /// assert!((t - 0.4).abs() < 1e-12);
    /// # Ok::<(), grid::GridError>(())
    /// ```
    pub fn segment_distance(&self, i: usize, a: Point, b: Point) -> (Real, Real) {
        let PreparedShape {
            isometry: iso,
            shape,
            ..
        } = &self.parts.shapes[i];
        let id = na::Isometry2::identity();
        let ab = b - a;
        let len2 = ab.norm_squared();
        if len2 == 0.0 {
            return (shape.distance_to_point(iso, &a, true), 0.0);
        }
        let seg = Segment::new(a, b);
        // The distance query is exact for parry's shapes; the dispatcher supports every kind
        // grid builds (cuboid, ball, convex polygon, compound of triangles).
        let d = query::distance(&id, &seg, iso, shape.as_ref()).unwrap_or_else(|_| {
            // Unreachable for grid's shapes; fall back to the endpoints rather than panic.
            shape
                .distance_to_point(iso, &a, true)
                .min(shape.distance_to_point(iso, &b, true))
        });
        if d <= 0.0 {
            // Entered: the time of first contact along the segment.
            let toi = shape
                .cast_ray(iso, &Ray::new(a, ab), 1.0, true)
                .unwrap_or(0.0);
            return (0.0, toi.clamp(0.0, 1.0));
        }
        let s = match query::closest_points(&id, &seg, iso, shape.as_ref(), d * 2.0 + 1.0) {
            Ok(ClosestPoints::WithinMargin(p1, _)) => ((p1 - a).dot(&ab) / len2).clamp(0.0, 1.0),
            _ => 0.0,
        };
        (d, s)
    }

    /// The first obstacle (lowest index) within `radius` of `p`, touching included: the
    /// contact of a circular footprint of that radius centred at `p`.
    ///
    /// ```
    /// use grid::{Obstacle, ObstacleSet, Point};
    /// let set = ObstacleSet::new(vec![Obstacle::Rectangle { min: [5.0, -1.0], max: [6.0, 1.0] }])?;
    /// assert_eq!(set.contact(Point::new(4.5, 0.0), 0.6), Some(0)); // 0.5 m from the box
    /// assert_eq!(set.contact(Point::new(4.5, 0.0), 0.4), None);
    /// # Ok::<(), grid::GridError>(())
    /// ```
    pub fn contact(&self, p: Point, radius: Real) -> Option<usize> {
        self.parts.shapes.iter().position(|o| {
            let (lo, hi) = (o.aabb.mins, o.aabb.maxs);
            p.x >= lo.x - radius
                && p.x <= hi.x + radius
                && p.y >= lo.y - radius
                && p.y <= hi.y + radius
                && (o.bounding_sphere.center() - p).norm() <= o.bounding_sphere.radius() + radius
                && o.distance_to_point(p) <= radius
        })
    }

    /// The nearest obstacle to `p` and its distance (0 inside); the lowest index wins a
    /// tie. `None` for an empty set.
    pub fn nearest(&self, p: Point) -> Option<(usize, Real)> {
        let mut best: Option<(usize, Real)> = None;
        for (j, o) in self.parts.shapes.iter().enumerate() {
            let lower = (o.bounding_sphere.center() - p).norm() - o.bounding_sphere.radius();
            if best.is_some_and(|(_, d)| lower >= d) {
                continue;
            }
            let d = o.distance_to_point(p);
            if best.is_none_or(|(_, b)| d < b) {
                best = Some((j, d));
            }
        }
        best
    }
}
