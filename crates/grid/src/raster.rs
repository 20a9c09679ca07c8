//! Rasterising obstacles into cells, with true Minkowski inflation.
//!
//! **Rule.** With inflation radius `R` (buffer plus vehicle radius), a cell is blocked when
//! the Euclidean distance from its *centre* to the obstacle is at most `R` (a closed test:
//! a centre exactly `R` away is blocked). The blocked cells are thus the cells whose centres
//! lie in the Minkowski sum of the shape and a closed disc of radius `R`: rectangles grow
//! rounded corners, not square ones. This is not a square dilation of the rasterised shape:
//! the corner cell diagonally `(2, 2)` cells from a rectangle's corner is free under a 2 m
//! inflation on 1 m cells (it is `2 sqrt 2` m away).
//!
//! For axis-aligned rectangles, "centre in the closed box grown by `R` on every side" (a
//! square inflation, as the synthetic `asv_rect_50x100` benchmark uses) differs from this
//! rule only at the corners: on 1 m cells with `R` = 2 m and integer corners, the three
//! cells at offsets (1, 2), (2, 1) and (2, 2) outward of each corner are blocked by the
//! square and free here. On that map that is 36 cells (16 corners, less those off the
//! grid); rasterising its square-inflated rectangles with `R` = 0 reproduces its `.map`
//! file exactly (both checked in the tests).
//!
//! Each shape is rasterised over the cells of its inflated bounding box only, so the cost is
//! proportional to the inflated area, not to the grid; polygons are filled by scanline and
//! their edges' capsules stamped over each capsule's own box.

use crate::checker::check_radius;
use crate::predicates::point_segment_distance_squared;
use crate::shape::Solid;
use crate::{Cell, CellState, GridError, GridGeometry, Obstacle, OccupancyGrid, Point, Real};

/// Column and row ranges (inclusive, clamped to the grid) of the cells whose centres could
/// lie in the box `[lo, hi]`; one extra cell each side absorbs rounding, the exact test
/// decides.
pub(crate) fn centre_range(
    g: &GridGeometry,
    lo: Point,
    hi: Point,
) -> Option<((i64, i64), (i64, i64))> {
    let o = g.origin();
    let r = g.resolution();
    let to = |v: Real, o: Real| (v - o) / r - 0.5;
    let x0 = (to(lo.x, o.x).ceil() - 1.0).max(0.0);
    let y0 = (to(lo.y, o.y).ceil() - 1.0).max(0.0);
    let x1 = (to(hi.x, o.x).floor() + 1.0).min(g.width() as Real - 1.0);
    let y1 = (to(hi.y, o.y).floor() + 1.0).min(g.height() as Real - 1.0);
    (x0 <= x1 && y0 <= y1).then_some(((x0 as i64, x1 as i64), (y0 as i64, y1 as i64)))
}

pub(crate) fn for_each_inflated_cell(
    g: &GridGeometry,
    solid: &Solid,
    inflation: Real,
    mut f: impl FnMut(usize),
) {
    let (lo, hi) = solid.aabb();
    let grow = crate::Vector::new(inflation, inflation);
    let Some(((x0, x1), (y0, y1))) = centre_range(g, lo - grow, hi + grow) else {
        return;
    };
    let w = g.width() as usize;
    let ring = match solid {
        Solid::Convex { vertices } => Some(vertices.as_slice()),
        Solid::Polygon { ring, .. } => Some(ring.as_slice()),
        _ => None,
    };
    // Polygons with a real inflation: the Minkowski sum is the polygon plus one capsule per
    // edge, so stamp the capsules and fill the interior by scanline. A centre the float
    // scanline could misjudge lies on the boundary to rounding, hence inside a capsule.
    if let Some(ring) = ring
        && inflation > 1e-9 * g.resolution().max(1.0)
        && ring.len() >= 3
    {
        let (bw, bh) = ((x1 - x0 + 1) as usize, (y1 - y0 + 1) as usize);
        let mut mask = vec![false; bw * bh];
        stamp_capsules(g, ring, inflation, (x0, y0), (bw, bh), &mut mask);
        fill_interior(g, ring, (x0, y0), (bw, bh), &mut mask);
        for by in 0..bh {
            for bx in 0..bw {
                if mask[by * bw + bx] {
                    f((y0 as usize + by) * w + x0 as usize + bx);
                }
            }
        }
        return;
    }
    // Boxes and discs are symmetric about a vertical line, and their inflated distance is
    // monotone (in floating point too) in the distance from it: each row's blocked cells
    // are a run containing the column nearest that line, found by two binary searches.
    let axis = match solid {
        Solid::Aabb { min, max } => Some((min.x + max.x) / 2.0),
        Solid::Disc { center, .. } => Some(center.x),
        _ => None,
    };
    if let Some(axis) = axis {
        let pc = ((axis - g.origin().x) / g.resolution() - 0.5)
            .round()
            .clamp(x0 as Real, x1 as Real) as i64;
        for y in y0..=y1 {
            let inside = |x: i64| {
                solid.point_within(g.cell_center(Cell::new(x as i32, y as i32)), inflation)
            };
            if !inside(pc) {
                continue;
            }
            // Smallest inside column in [x0, pc] and largest in [pc, x1].
            let (mut lo, mut hi) = (x0, pc);
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if inside(mid) { hi = mid } else { lo = mid + 1 }
            }
            let first = lo;
            let (mut lo, mut hi) = (pc, x1);
            while lo < hi {
                let mid = lo + (hi - lo + 1) / 2;
                if inside(mid) { lo = mid } else { hi = mid - 1 }
            }
            for x in first..=lo {
                f(y as usize * w + x as usize);
            }
        }
        return;
    }
    for y in y0..=y1 {
        for x in x0..=x1 {
            let c = g.cell_center(Cell::new(x as i32, y as i32));
            if solid.point_within(c, inflation) {
                f(y as usize * w + x as usize);
            }
        }
    }
}

/// Marks in `mask` (the box of cells from `origin`, `size` cells) every centre within
/// `radius` (closed) of an edge of `ring`, each edge over its own capsule's box only.
fn stamp_capsules(
    g: &GridGeometry,
    ring: &[Point],
    radius: Real,
    origin: (i64, i64),
    size: (usize, usize),
    mask: &mut [bool],
) {
    let r2 = radius * radius;
    let n = ring.len();
    let grow = crate::Vector::new(radius, radius);
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let lo = Point::new(a.x.min(b.x), a.y.min(b.y)) - grow;
        let hi = Point::new(a.x.max(b.x), a.y.max(b.y)) + grow;
        let Some(((cx0, cx1), (cy0, cy1))) = centre_range(g, lo, hi) else {
            continue;
        };
        for y in cy0.max(origin.1)..=cy1.min(origin.1 + size.1 as i64 - 1) {
            for x in cx0.max(origin.0)..=cx1.min(origin.0 + size.0 as i64 - 1) {
                let k = (y - origin.1) as usize * size.0 + (x - origin.0) as usize;
                if !mask[k] {
                    let c = g.cell_center(Cell::new(x as i32, y as i32));
                    mask[k] = point_segment_distance_squared(c, a, b) <= r2;
                }
            }
        }
    }
}

/// Marks in `mask` every centre strictly inside `ring` by an even-odd scanline per row.
fn fill_interior(
    g: &GridGeometry,
    ring: &[Point],
    origin: (i64, i64),
    size: (usize, usize),
    mask: &mut [bool],
) {
    let n = ring.len();
    let mut xs: Vec<Real> = Vec::with_capacity(n);
    let (ox, res) = (g.origin().x, g.resolution());
    for by in 0..size.1 {
        let yc = g.cell_center(Cell::new(0, (origin.1 + by as i64) as i32)).y;
        xs.clear();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            // Half-open in y so a vertex on the scanline is counted once.
            if (a.y <= yc) != (b.y <= yc) {
                xs.push(a.x + (yc - a.y) * (b.x - a.x) / (b.y - a.y));
            }
        }
        xs.sort_by(Real::total_cmp);
        for pair in xs.chunks_exact(2) {
            // Centres x with pair[0] <= x <= pair[1]: columns from ceil to floor of
            // (x - ox) / res - 0.5, clamped to the box.
            let c0 = ((pair[0] - ox) / res - 0.5).ceil().max(origin.0 as Real);
            let c1 = ((pair[1] - ox) / res - 0.5)
                .floor()
                .min((origin.0 + size.0 as i64 - 1) as Real);
            if c0 > c1 {
                continue;
            }
            let row = by * size.0;
            for x in c0 as i64..=c1 as i64 {
                mask[row + (x - origin.0) as usize] = true;
            }
        }
    }
}

/// The cells of `geometry` blocked by `obstacle` inflated by `inflation` metres (see the
/// [module rule](crate::raster)), in row-major order.
///
/// ```
/// use grid::{Cell, GridGeometry, Obstacle, Point, raster};
/// let g = GridGeometry::new(Point::new(-0.5, -0.5), 1.0, 10, 10)?;
/// let square = Obstacle::Rectangle { min: [4.0, 4.0], max: [5.0, 5.0] };
/// let cells = raster::inflated_cells(&g, &square, 1.0)?;
/// // Distance <= 1 m from the unit square: a 4 x 4 block less its four corners.
/// assert_eq!(cells.len(), 12);
/// assert!(!cells.contains(&Cell::new(3, 3)));
/// assert!(cells.contains(&Cell::new(3, 4)));
/// # Ok::<(), grid::GridError>(())
/// ```
///
/// # Errors
/// Shape validation errors and [`GridError::InvalidInflation`].
pub fn inflated_cells(
    geometry: &GridGeometry,
    obstacle: &Obstacle,
    inflation: Real,
) -> Result<Vec<Cell>, GridError> {
    check_radius("inflation radius", inflation)?;
    let solid = Solid::from_obstacle(obstacle)?;
    let mut out = Vec::new();
    for_each_inflated_cell(geometry, &solid, inflation, |i| out.push(geometry.cell(i)));
    Ok(out)
}

impl OccupancyGrid {
    /// Marks [`CellState::Occupied`] every cell whose centre is within `inflation` metres
    /// (closed) of one of `obstacles`: a true Minkowski inflation, see [`crate::raster`].
    /// Returns the number of cells that changed state.
    ///
    /// # Errors
    /// Shape validation errors ([`GridError::NonFinite`], [`GridError::InvalidShape`]) and
    /// [`GridError::InvalidInflation`]; the grid is unchanged on error.
    pub fn rasterise(
        &mut self,
        obstacles: &[Obstacle],
        inflation: Real,
    ) -> Result<usize, GridError> {
        check_radius("inflation radius", inflation)?;
        let solids = obstacles
            .iter()
            .map(Solid::from_obstacle)
            .collect::<Result<Vec<_>, _>>()?;
        let g = *self.geometry();
        let states = self.states_mut();
        let mut changed = 0;
        for s in &solids {
            for_each_inflated_cell(&g, s, inflation, |i| {
                if states[i] != CellState::Occupied {
                    states[i] = CellState::Occupied;
                    changed += 1;
                }
            });
        }
        Ok(changed)
    }

    /// A copy with every free cell whose centre lies within `radius` metres (closed) of an
    /// occupied cell's square turned occupied: the Minkowski inflation of the occupied
    /// region, as [`OccupancyGrid::rasterise`] does for shapes. Unknown cells stay unknown
    /// and do not inflate. Only occupied cells on the region's boundary (with a non-occupied
    /// 4-neighbour) are stamped, which is enough: a free centre's nearest occupied point
    /// lies on such a cell.
    ///
    /// # Errors
    /// [`GridError::InvalidInflation`] for a negative or non-finite radius.
    pub fn inflated(&self, radius: Real) -> Result<OccupancyGrid, GridError> {
        check_radius("inflation radius", radius)?;
        let mut out = self.clone();
        if radius == 0.0 {
            return Ok(out);
        }
        let g = *self.geometry();
        let res = g.resolution();
        // Offsets whose centre is within `radius` of the unit cell square around (0, 0).
        // No offset beyond the grid's extent can matter: cap the reach there.
        let extent = (g.width() + g.height()) as Real;
        let reach = (radius / res).ceil().min(extent) as i32 + 1;
        let mut stencil = Vec::new();
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let ex = ((dx.abs() as Real - 0.5) * res).max(0.0);
                let ey = ((dy.abs() as Real - 0.5) * res).max(0.0);
                if (dx, dy) != (0, 0) && ex * ex + ey * ey <= radius * radius {
                    stencil.push((dx, dy));
                }
            }
        }
        let (w, h) = (g.width() as i32, g.height() as i32);
        let src = self.states();
        let occupied = |x: i32, y: i32| {
            x >= 0 && y >= 0 && x < w && y < h && src[(y * w + x) as usize] == CellState::Occupied
        };
        let dst = out.states_mut();
        for y in 0..h {
            for x in 0..w {
                if !occupied(x, y)
                    || (occupied(x - 1, y)
                        && occupied(x + 1, y)
                        && occupied(x, y - 1)
                        && occupied(x, y + 1))
                {
                    continue;
                }
                for &(dx, dy) in &stencil {
                    let (nx, ny) = (x + dx, y + dy);
                    if nx >= 0 && ny >= 0 && nx < w && ny < h {
                        let i = (ny * w + nx) as usize;
                        if dst[i] == CellState::Free {
                            dst[i] = CellState::Occupied;
                        }
                    }
                }
            }
        }
        Ok(out)
    }
}
