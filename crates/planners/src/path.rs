//! Path tools: shortcut smoothing and path metrics.

use grid::{CollisionChecker, DistanceField, Point, Real, ShapeChecker, wrap_angle};

/// Shortcut smoothing ("string pulling"): keeps the first point, then from each kept point
/// jumps to the last point of the longest run of following points that are all `visible`
/// from it, and keeps that one.
///
/// The result is a subsequence of `points` with the same ends. Every segment of it was
/// checked by `visible`, so if `visible` is exact the result is free; by the triangle
/// inequality it is never longer than the input.
///
/// ```
/// let path = [0, 1, 2, 3, 4];
/// // Points 0..=2 see each other, and 2 sees 4.
/// let out = planners::path::shortcut(&path, |a: i32, b: i32| b - a <= 2);
/// assert_eq!(out, vec![0, 2, 4]);
/// ```
pub fn shortcut<T: Copy>(points: &[T], mut visible: impl FnMut(T, T) -> bool) -> Vec<T> {
    let Some(&first) = points.first() else {
        return Vec::new();
    };
    let mut out = vec![first];
    let mut anchor = 0;
    while anchor + 1 < points.len() {
        let mut reach = anchor + 1;
        while reach + 1 < points.len() && visible(points[anchor], points[reach + 1]) {
            reach += 1;
        }
        out.push(points[reach]);
        anchor = reach;
    }
    out
}

/// [`shortcut`] for world-frame paths with an exact collision checker's
/// [`CollisionChecker::segment_free`].
pub fn shortcut_path(points: &[Point], checker: &dyn CollisionChecker) -> Vec<Point> {
    shortcut(points, |a, b| checker.segment_free(a, b))
}

/// Shape metrics of a polyline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathMetrics {
    /// Length, metres.
    pub length: Real,
    /// Number of waypoints.
    pub waypoints: usize,
    /// Sum of the absolute heading changes at the waypoints, radians.
    pub total_turning: Real,
    /// Largest absolute heading change at one waypoint, radians (0 for a straight path).
    pub max_turning: Real,
    /// Smallest distance from the path to an obstacle, metres, when measured with
    /// [`PathMetrics::with_shape_clearance`] (exact, to the true shapes),
    /// [`PathMetrics::with_field_clearance`] (to the occupied cells) or
    /// [`PathMetrics::with_clearance`] (sampled). `None` until measured, and when there is
    /// no obstacle.
    pub min_clearance: Option<Real>,
}

impl PathMetrics {
    /// Length and turning of `points`. Zero-length segments are skipped when measuring
    /// turns; a U-turn counts pi.
    ///
    /// ```
    /// use grid::Point;
    /// use planners::path::PathMetrics;
    /// let m = PathMetrics::new(&[Point::new(0.0, 0.0), Point::new(1.0, 0.0), Point::new(1.0, 1.0), Point::new(2.0, 2.0)]);
    /// assert_eq!(m.waypoints, 4);
    /// assert!((m.length - (2.0 + 2f64.sqrt())).abs() < 1e-12);
    /// let (quarter, eighth) = (std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_4);
    /// assert!((m.max_turning - quarter).abs() < 1e-12);
    /// assert!((m.total_turning - (quarter + eighth)).abs() < 1e-12);
    /// ```
    pub fn new(points: &[Point]) -> Self {
        let length = crate::path_length(points);
        let mut headings = points.windows(2).filter_map(|w| {
            let v = w[1] - w[0];
            (v.norm_squared() > 0.0).then(|| v.y.atan2(v.x))
        });
        let (mut total, mut max) = (0.0, 0.0);
        if let Some(mut prev) = headings.next() {
            for h in headings {
                let turn = wrap_angle(h - prev).abs();
                total += turn;
                max = Real::max(max, turn);
                prev = h;
            }
        }
        Self {
            length,
            waypoints: points.len(),
            total_turning: total,
            max_turning: max,
            min_clearance: None,
        }
    }

    /// Adds the exact minimum distance from `points` to the true (uninflated) obstacle shapes
    /// of `checker`: the closest point of approach, in closed form.
    pub fn with_shape_clearance(mut self, points: &[Point], checker: &ShapeChecker) -> Self {
        let d = checker.path_distance_to_obstacles(points);
        self.min_clearance = d.is_finite().then_some(d);
        self
    }

    /// Adds the minimum distance from `points` to the centres of the occupied cells of the
    /// grid `field` was built from (see [`DistanceField::path_clearance`] for its accuracy).
    pub fn with_field_clearance(mut self, points: &[Point], field: &DistanceField) -> Self {
        let d = field.path_clearance(points);
        self.min_clearance = d.is_finite().then_some(d);
        self
    }

    /// Adds the minimum clearance along `points`, sampling `clearance` at every waypoint
    /// and at most `spacing` metres apart along each segment. The sampled minimum
    /// overestimates the true one by at most `spacing / 2` (clearance is 1-Lipschitz).
    /// Samples where `clearance` returns `None` are skipped.
    ///
    /// # Panics
    /// If `spacing` is not positive and finite (programmer error).
    pub fn with_clearance(
        mut self,
        points: &[Point],
        spacing: Real,
        mut clearance: impl FnMut(Point) -> Option<Real>,
    ) -> Self {
        assert!(
            spacing.is_finite() && spacing > 0.0,
            "clearance sample spacing must be positive, got {spacing}"
        );
        let mut min: Option<Real> = None;
        let mut sample = |p: Point| {
            if let Some(c) = clearance(p) {
                min = Some(min.map_or(c, |m| m.min(c)));
            }
        };
        if let Some(&p) = points.first() {
            sample(p);
        }
        for w in points.windows(2) {
            let n = ((w[1] - w[0]).norm() / spacing).ceil().max(1.0) as usize;
            for k in 1..=n {
                sample(w[0] + (w[1] - w[0]) * (k as Real / n as Real));
            }
        }
        self.min_clearance = min;
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shortcut_edge_cases() {
        assert!(shortcut::<i32>(&[], |_, _| true).is_empty());
        assert_eq!(shortcut(&[7], |_, _| true), vec![7]);
        assert_eq!(shortcut(&[1, 2], |_, _| false), vec![1, 2]);
        assert_eq!(shortcut(&[1, 2, 3, 4], |_, _| true), vec![1, 4]);
        assert_eq!(shortcut(&[1, 2, 3, 4], |_, _| false), vec![1, 2, 3, 4]);
    }

    #[test]
    fn turning_of_u_turn_and_degenerate_paths() {
        let p = |x, y| Point::new(x, y);
        let m = PathMetrics::new(&[p(0.0, 0.0), p(1.0, 0.0), p(1.0, 0.0), p(0.0, 0.0)]);
        assert!((m.max_turning - std::f64::consts::PI).abs() < 1e-12);
        let m = PathMetrics::new(&[p(0.0, 0.0)]);
        assert_eq!((m.length, m.total_turning, m.max_turning), (0.0, 0.0, 0.0));
    }

    #[test]
    fn clearance_is_sampled_along_segments() {
        let p = |x, y| Point::new(x, y);
        // Obstacle: the point (5, 1). Path along the x axis passes at distance 1.
        let m = PathMetrics::new(&[p(0.0, 0.0), p(10.0, 0.0)]).with_clearance(
            &[p(0.0, 0.0), p(10.0, 0.0)],
            0.5,
            |q| Some((q - p(5.0, 1.0)).norm()),
        );
        assert!((m.min_clearance.unwrap() - 1.0).abs() < 1e-12);
    }
}
