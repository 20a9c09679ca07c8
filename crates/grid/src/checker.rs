//! The collision-checking interface planners query.

use crate::{Point, Real};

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
