//! The true world: obstacles as exact parry shapes (known a priori or not) and the current,
//! with the ray casts the range sensors use (see [`World`]).

use crate::current::Current;
use crate::error::SimError;
use grid::parry::query::Ray;
use grid::{Obstacle, ObstacleSet, Point, PreparedShape, Real, Vector, wrap_angle};
use std::f64::consts::TAU;

/// A fan of beams for [`World::scan`]: beam `i` points along world bearing `first + i *
/// step` (radians CCW from east) with unit direction `dirs[i]`.
#[derive(Clone, Copy, Debug)]
pub struct BeamFan<'a> {
    /// Bearing of beam 0, rad.
    pub first: Real,
    /// Angle between beams, rad.
    pub step: Real,
    /// Unit direction of each beam, world frame.
    pub dirs: &'a [Vector],
    /// Whether the beams wrap around a full turn (`dirs.len() * step = 2 pi`).
    pub full_circle: bool,
}

/// A ray cast result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayHit {
    /// Distance along the ray, m.
    pub range: Real,
    /// Index of the obstacle hit.
    pub obstacle: usize,
}

/// The true obstacles and the current. Obstacles not known a priori are the ones whose
/// first detection raises [`crate::EventKind::ObstacleDetected`].
///
/// The obstacles are a [`grid::ObstacleSet`]: their parry shapes are prepared once and
/// may be shared with other users of the same set (the closest point of approach, say).
///
/// Ray casts are exact (parry's `RayCast` on each shape). A scan of many beams
/// ([`World::scan`]) uses an angular broad phase: each obstacle's bounding circle subtends
/// an interval of bearings from the sensor, and only the beams inside it are cast against
/// that obstacle, nearest hit first kept, so a 360-beam scan costs about one cast per beam
/// per obstacle it can see.
#[derive(Clone, Debug, Default)]
pub struct World {
    obstacles: ObstacleSet,
    /// Whether each obstacle is known a priori, in index order.
    known: Vec<bool>,
    current: Current,
}

/// Whether the box's corner span can beat the bounding circle's cone in [`World::scan`]:
/// only when the circle is about as large as the box's own circumcircle (axis-aligned
/// boxes, walls).
fn use_corners(p: &PreparedShape) -> bool {
    let aabb = p.aabb();
    let half_diagonal = (aabb.maxs - aabb.mins).norm() / 2.0;
    p.bounding_sphere().radius() >= 0.9 * half_diagonal
}

impl World {
    /// A world with no obstacles and still water.
    pub fn new() -> Self {
        Self::default()
    }

    /// A world with `known` obstacles (indices `0..known.len()`) followed by `unknown` ones.
    ///
    /// # Errors
    /// [`SimError::Obstacle`] for an invalid shape.
    pub fn from_obstacles(known: &[Obstacle], unknown: &[Obstacle]) -> Result<Self, SimError> {
        let mut w = Self::new();
        for o in known {
            w.add_obstacle(o.clone(), true)?;
        }
        for o in unknown {
            w.add_obstacle(o.clone(), false)?;
        }
        Ok(w)
    }

    /// The world of a grid [`Map`](grid::Map): its obstacles, known a priori, followed by
    /// `unknown` ones the vehicle must discover. A raster map has no shapes; its occupied
    /// cells (of the uninflated base grid) become rectangles, one per run of occupied cells
    /// along a row.
    ///
    /// # Errors
    /// [`SimError::Obstacle`] for an invalid shape.
    pub fn from_map(map: &grid::Map, unknown: &[Obstacle]) -> Result<Self, SimError> {
        if !map.is_raster() {
            return Self::from_obstacles(map.obstacles(), unknown);
        }
        let base = map.base_grid();
        let g = base.geometry();
        let mut known = Vec::new();
        for y in 0..g.height() as i32 {
            let mut x = 0;
            while x < g.width() as i32 {
                if base.state(grid::Cell::new(x, y)) != Some(grid::CellState::Occupied) {
                    x += 1;
                    continue;
                }
                let start = x;
                while base.state(grid::Cell::new(x, y)) == Some(grid::CellState::Occupied) {
                    x += 1;
                }
                let (lo, _) = g.cell_bounds(grid::Cell::new(start, y));
                let (_, hi) = g.cell_bounds(grid::Cell::new(x - 1, y));
                known.push(Obstacle::Rectangle {
                    min: [lo.x, lo.y],
                    max: [hi.x, hi.y],
                });
            }
        }
        Self::from_obstacles(&known, unknown)
    }

    /// A world whose obstacles are `set`, sharing its prepared shapes: the first `known`
    /// of them are known a priori, the rest (if any) must be discovered. A `known` beyond
    /// the set's length means all of them.
    ///
    /// ```
    /// use grid::{Obstacle, ObstacleSet};
    /// let set = ObstacleSet::new(vec![
    ///     Obstacle::Circle { center: [5.0, 0.0], radius: 1.0 },
    ///     Obstacle::Circle { center: [0.0, 5.0], radius: 1.0 },
    /// ])?;
    /// let world = vehicle_sim::World::from_set(set.clone(), 1);
    /// assert!(world.is_known(0) && !world.is_known(1));
    /// assert_eq!(world.obstacle_set(), &set);
    /// # Ok::<(), grid::GridError>(())
    /// ```
    pub fn from_set(obstacles: ObstacleSet, known: usize) -> Self {
        let known = (0..obstacles.len()).map(|i| i < known).collect();
        Self {
            obstacles,
            known,
            current: Current::default(),
        }
    }

    /// Adds an obstacle; returns its index.
    ///
    /// # Errors
    /// [`SimError::Obstacle`] for an invalid shape.
    pub fn add_obstacle(&mut self, obstacle: Obstacle, known: bool) -> Result<usize, SimError> {
        let index = self.obstacles.len();
        self.obstacles
            .push(obstacle)
            .map_err(|source| SimError::Obstacle { index, source })?;
        self.known.push(known);
        Ok(index)
    }

    /// The same world with `current`.
    ///
    /// # Errors
    /// As [`Current::validate`].
    pub fn with_current(mut self, current: Current) -> Result<Self, SimError> {
        current.validate()?;
        self.current = current;
        Ok(self)
    }

    /// The obstacles, in index order.
    pub fn obstacles(&self) -> &[Obstacle] {
        self.obstacles.obstacles()
    }

    /// The obstacles with their prepared shapes (clone it to share them).
    pub fn obstacle_set(&self) -> &ObstacleSet {
        &self.obstacles
    }

    /// Whether obstacle `index` is known a priori (false also for a bad index).
    pub fn is_known(&self, index: usize) -> bool {
        self.known.get(index).copied().unwrap_or(false)
    }

    /// The current.
    pub fn current(&self) -> &Current {
        &self.current
    }

    /// The nearest hit of the ray from `origin` along unit `dir` within `max_range`.
    pub fn cast_ray(&self, origin: Point, dir: Vector, max_range: Real) -> Option<RayHit> {
        let ray = Ray::new(origin, dir);
        let mut best: Option<RayHit> = None;
        for (j, p) in self.obstacles.shapes().iter().enumerate() {
            let limit = best.map_or(max_range, |h| h.range);
            if !slab_hits(origin, dir, p.aabb().mins, p.aabb().maxs, limit) {
                continue;
            }
            if let Some(toi) = p.cast_ray(&ray, limit)
                && best.is_none_or(|h| toi < h.range)
            {
                best = Some(RayHit {
                    range: toi,
                    obstacle: j,
                });
            }
        }
        best
    }

    /// Casts the beams of `fan` from `origin`, writing the nearest hit within `max_range` of
    /// each beam to `out` (resized to the beam count).
    pub fn scan(
        &self,
        origin: Point,
        fan: &BeamFan<'_>,
        max_range: Real,
        out: &mut Vec<Option<RayHit>>,
    ) {
        let BeamFan {
            first,
            step,
            dirs,
            full_circle,
        } = *fan;
        let n = dirs.len();
        out.clear();
        out.resize(n, None);
        if n == 0 {
            return;
        }
        let mid = (n as Real - 1.0) / 2.0;
        let fov_centre = first + mid * step;
        for (j, shape) in self.obstacles.shapes().iter().enumerate() {
            let p = Broad {
                center: *shape.bounding_sphere().center(),
                radius: shape.bounding_sphere().radius(),
                min: shape.aabb().mins,
                max: shape.aabb().maxs,
            };
            let to_c = p.center - origin;
            let d = to_c.norm();
            if d - p.radius > max_range {
                continue;
            }
            let inside_box = origin.x >= p.min.x
                && origin.x <= p.max.x
                && origin.y >= p.min.y
                && origin.y <= p.max.y;
            // Bearing interval (relative to the field-of-view centre) the shape can occupy,
            // or None when the sensor is inside both bounds and every beam must be tried.
            let interval = if (d <= p.radius && inside_box) || step <= 0.0 {
                None
            } else {
                // The tighter of the bounding circle's cone and the box's corner span.
                let rel = wrap_angle(to_c.y.atan2(to_c.x) - fov_centre);
                let (mut a, mut b) = if d > p.radius {
                    let w = (p.radius / d).asin();
                    (rel - w, rel + w)
                } else {
                    (Real::NEG_INFINITY, Real::INFINITY)
                };
                if !inside_box && (use_corners(shape) || d <= p.radius) {
                    // Outside a convex box its corners span less than a half turn around
                    // the direction to the circle centre.
                    let (mut clo, mut chi) = (Real::INFINITY, Real::NEG_INFINITY);
                    for (cx, cy) in [
                        (p.min.x, p.min.y),
                        (p.max.x, p.min.y),
                        (p.min.x, p.max.y),
                        (p.max.x, p.max.y),
                    ] {
                        let v = Vector::new(cx - origin.x, cy - origin.y);
                        // Angle of v from to_c, exact in (-pi, pi].
                        let ang = (to_c.x * v.y - to_c.y * v.x).atan2(to_c.dot(&v));
                        clo = clo.min(ang);
                        chi = chi.max(ang);
                    }
                    a = a.max(rel + clo);
                    b = b.min(rel + chi);
                }
                if b < a {
                    continue;
                }
                Some((a, b))
            };
            // Beam index ranges to try. A full circle wraps indices; a partial fan tries
            // the interval and its copies a turn either side, clamped to the fan.
            let mut ranges = [(0_i64, -1_i64); 3];
            match interval {
                None => ranges[0] = (0, n as i64 - 1),
                Some((a, b)) if full_circle => {
                    let lo = (a / step + mid).ceil() as i64;
                    let hi = (b / step + mid).floor() as i64;
                    ranges[0] = if hi - lo + 1 >= n as i64 {
                        (0, n as i64 - 1)
                    } else {
                        (lo, hi)
                    };
                }
                Some((a, b)) => {
                    for (r, shift) in ranges.iter_mut().zip([-TAU, 0.0, TAU]) {
                        let lo = (((a + shift) / step + mid).ceil() as i64).max(0);
                        let hi = (((b + shift) / step + mid).floor() as i64).min(n as i64 - 1);
                        *r = (lo, hi);
                    }
                }
            }
            for &(lo, hi) in &ranges {
                for k in lo..=hi {
                    let i = k.rem_euclid(n as i64) as usize;
                    let limit = out[i].map_or(max_range, |h| h.range);
                    // The bounding circle is loose for long shapes such as walls: a slab
                    // test against the box is far cheaper than the exact cast.
                    if !slab_hits(origin, dirs[i], p.min, p.max, limit) {
                        continue;
                    }
                    let ray = Ray::new(origin, dirs[i]);
                    if let Some(toi) = shape.cast_ray(&ray, limit)
                        && out[i].is_none_or(|h| toi < h.range)
                    {
                        out[i] = Some(RayHit {
                            range: toi,
                            obstacle: j,
                        });
                    }
                }
            }
        }
    }

    /// The first obstacle within `radius` of `p` (contact of a circular footprint), if any.
    pub fn contact(&self, p: Point, radius: Real) -> Option<usize> {
        self.obstacles.contact(p, radius)
    }

    /// The nearest obstacle to `p` and its distance (0 inside), if there are obstacles.
    pub fn nearest(&self, p: Point) -> Option<(usize, Real)> {
        self.obstacles.nearest(p)
    }
}

/// An obstacle's bounding circle and box, as [`World::scan`]'s broad phase reads them.
struct Broad {
    center: Point,
    radius: Real,
    min: Point,
    max: Point,
}

/// Whether the segment `origin + t dir`, `0 <= t <= limit`, meets the box `[min, max]`.
#[inline]
fn slab_hits(origin: Point, dir: Vector, min: Point, max: Point, limit: Real) -> bool {
    let mut t0: Real = 0.0;
    let mut t1 = limit;
    for k in 0..2 {
        let (o, d, lo, hi) = (origin[k], dir[k], min[k], max[k]);
        if d.abs() < 1e-300 {
            if o < lo || o > hi {
                return false;
            }
        } else {
            let inv = 1.0 / d;
            let (mut a, mut b) = ((lo - o) * inv, (hi - o) * inv);
            if a > b {
                std::mem::swap(&mut a, &mut b);
            }
            t0 = t0.max(a);
            t1 = t1.min(b);
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn boxed() -> World {
        World::from_obstacles(
            &[Obstacle::Rectangle {
                min: [5.0, -1.0],
                max: [6.0, 1.0],
            }],
            &[Obstacle::Circle {
                center: [0.0, 10.0],
                radius: 1.0,
            }],
        )
        .unwrap()
    }

    #[test]
    fn raster_maps_become_row_runs() {
        let map = grid::Map::from_ascii("##.#\n....", Point::origin(), 1.0).unwrap();
        let w = World::from_map(&map, &[]).unwrap();
        assert_eq!(w.obstacles().len(), 2);
        let h = w
            .cast_ray(Point::new(2.5, 0.5), Vector::new(0.0, 1.0), 5.0)
            .is_none();
        assert!(h);
        let h = w
            .cast_ray(Point::new(0.5, 0.2), Vector::new(0.0, 1.0), 5.0)
            .unwrap();
        assert!((h.range - 0.8).abs() < 1e-12 && h.obstacle == 0);
    }

    #[test]
    fn single_rays() {
        let w = boxed();
        let h = w
            .cast_ray(Point::origin(), Vector::new(1.0, 0.0), 20.0)
            .unwrap();
        assert!((h.range - 5.0).abs() < 1e-12 && h.obstacle == 0);
        let h = w
            .cast_ray(Point::origin(), Vector::new(0.0, 1.0), 20.0)
            .unwrap();
        assert!((h.range - 9.0).abs() < 1e-12 && h.obstacle == 1);
        assert!(
            w.cast_ray(Point::origin(), Vector::new(0.0, 1.0), 8.0)
                .is_none()
        );
        assert!(!w.is_known(1) && w.is_known(0));
        assert_eq!(w.contact(Point::new(4.5, 0.0), 0.6), Some(0));
        assert_eq!(w.contact(Point::new(4.5, 0.0), 0.4), None);
        let (j, d) = w.nearest(Point::new(0.0, 8.0)).unwrap();
        assert!(j == 1 && (d - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_world_from_a_set_is_the_world_from_its_obstacles() {
        let w = boxed();
        let set = ObstacleSet::new(w.obstacles().to_vec()).unwrap();
        let shared = World::from_set(set.clone(), 1);
        assert!(shared.is_known(0) && !shared.is_known(1) && !shared.is_known(2));
        assert_eq!(shared.obstacle_set(), &set);
        for k in 0..36 {
            let a = k as Real * TAU / 36.0;
            let dir = Vector::new(a.cos(), a.sin());
            assert_eq!(
                shared.cast_ray(Point::new(0.3, 0.2), dir, 20.0),
                w.cast_ray(Point::new(0.3, 0.2), dir, 20.0)
            );
        }
        // Both obstacles known when `known` exceeds the count.
        assert!(World::from_set(set.clone(), 5).is_known(1));
        // Growing the world leaves the shared set alone.
        let mut grown = shared;
        let index = grown
            .add_obstacle(
                Obstacle::Circle {
                    center: [-5.0, 0.0],
                    radius: 1.0,
                },
                false,
            )
            .unwrap();
        assert_eq!((index, grown.obstacles().len(), set.len()), (2, 3, 2));
        // West from the origin the ray meets the new circle's rim at x = -4.
        let h = grown
            .cast_ray(Point::origin(), Vector::new(-1.0, 0.0), 20.0)
            .unwrap();
        assert!((h.range - 4.0).abs() < 1e-12 && h.obstacle == 2);
        assert!(matches!(
            grown.add_obstacle(
                Obstacle::Circle {
                    center: [0.0, 0.0],
                    radius: 0.0,
                },
                true,
            ),
            Err(SimError::Obstacle { index: 3, .. })
        ));
    }

    #[test]
    fn scan_agrees_with_single_rays() {
        let w = boxed();
        let n = 360;
        let step = TAU / n as Real;
        let first = -std::f64::consts::PI;
        let dirs: Vec<Vector> = (0..n)
            .map(|i| {
                let a = first + i as Real * step;
                Vector::new(a.cos(), a.sin())
            })
            .collect();
        let o = Point::new(0.3, 0.2);
        let mut out = Vec::new();
        let fan = BeamFan {
            first,
            step,
            dirs: &dirs,
            full_circle: true,
        };
        w.scan(o, &fan, 15.0, &mut out);
        for (i, d) in dirs.iter().enumerate() {
            assert_eq!(out[i], w.cast_ray(o, *d, 15.0), "beam {i}");
        }
        assert!(out.iter().filter(|h| h.is_some()).count() > 20);
    }
}
