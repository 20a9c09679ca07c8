//! Exact Euclidean distance transform of a grid (Felzenszwalb and Huttenlocher, "Distance
//! Transforms of Sampled Functions", Theory of Computing 8, 2012), in linear time.
//!
//! [`DistanceField`] holds, for every cell, the distance from its centre to the centre of the
//! nearest *obstacle cell* (non-free by default) and which cell that is. Distances are exact:
//! squared distances are whole numbers of cells, computed in integers and floats that
//! represent them exactly, then scaled by the resolution. On top of the field:
//! bilinear [`DistanceField::sample`] and [`DistanceField::gradient`] at world points (for
//! potential-field repulsion, Khatib 1986) and [`DistanceField::path_clearance`] (for the
//! closest point of approach along a trajectory).

use crate::los::for_each_cell_on_segment;
use crate::predicates::point_segment_distance;
use crate::{Cell, CellState, GridGeometry, OccupancyGrid, Point, Real, Vector};

/// Which cells count as obstacles for a [`DistanceField`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DistanceParams {
    /// Whether unknown cells are obstacles. By default, `true` (planners treat unknown as
    /// blocked).
    pub unknown_is_obstacle: bool,
    /// Whether the outside of the grid is an obstacle: a ring of obstacle cells just beyond
    /// the edge, so distances never exceed the distance to the edge cell beyond. By default,
    /// `false`.
    pub boundary_is_obstacle: bool,
}

impl Default for DistanceParams {
    fn default() -> Self {
        Self {
            unknown_is_obstacle: true,
            boundary_is_obstacle: false,
        }
    }
}

const NONE: Cell = Cell::new(i32::MIN, i32::MIN);

/// Distance from every cell centre to the nearest obstacle cell centre, with that cell.
///
/// ```
/// use grid::{Cell, DistanceField, OccupancyGrid, Point};
/// let grid = OccupancyGrid::from_ascii("....\n....\n#...", Point::origin(), 0.5)?;
/// let field = DistanceField::new(&grid);
/// // Cell (3, 2) is 3 columns and 2 rows from the obstacle (0, 0): sqrt 13 cells of 0.5 m.
/// assert!((field.distance(Cell::new(3, 2)).unwrap() - 0.5 * 13f64.sqrt()).abs() < 1e-12);
/// assert_eq!(field.nearest(Cell::new(3, 2)), Some(Cell::new(0, 0)));
/// # Ok::<(), grid::GridError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct DistanceField {
    geometry: GridGeometry,
    /// Metres; `INFINITY` when there is no obstacle at all.
    distance: Vec<Real>,
    /// Nearest obstacle cell (outside the grid for the boundary ring); `NONE` if none.
    nearest: Vec<Cell>,
}

const INF: Real = Real::INFINITY;

/// Pass 1, columns: for every cell, the row of the nearest obstacle in its column (-1:
/// none), ties to the row below; swept row by row over all columns at once so memory is
/// read in order.
fn nearest_rows(obstacle: &[bool], w: usize, h: usize) -> Vec<i32> {
    let mut row_of = vec![-1i32; w * h];
    let mut last = vec![-1i32; w];
    for y in 0..h {
        let row = &mut row_of[y * w..(y + 1) * w];
        for x in 0..w {
            if obstacle[y * w + x] {
                last[x] = y as i32;
            }
            row[x] = last[x];
        }
    }
    last.fill(-1);
    for y in (0..h).rev() {
        let yi = y as i32;
        let row = &mut row_of[y * w..(y + 1) * w];
        for x in 0..w {
            if obstacle[y * w + x] {
                last[x] = yi;
            }
            // The nearest below (already in `row`) or above (`last`), ties to below.
            if last[x] >= 0 && (row[x] < 0 || last[x] - yi < yi - row[x]) {
                row[x] = last[x];
            }
        }
    }
    row_of
}

/// Pass 2's lower envelope of the parabolas `(x - q)^2 + f(q)` over one row's finite
/// `f(q)`, the squared column distances of pass 1. The buffers are reused from row to row.
struct Envelope {
    f: Vec<Real>,
    /// Columns of the parabolas on the envelope, left to right.
    v: Vec<usize>,
    /// `z[i]..z[i + 1]` is where parabola `v[i]` is lowest.
    z: Vec<Real>,
    /// Index of the last parabola in `v`; -1 when the row has no finite `f`.
    k: isize,
}

impl Envelope {
    fn new(w: usize) -> Self {
        Self {
            f: vec![INF; w],
            v: vec![0usize; w],
            z: vec![0.0 as Real; w + 1],
            k: -1,
        }
    }

    /// Builds the envelope of row `yi`, whose columns' nearest obstacle rows are `rows`.
    fn build(&mut self, yi: i32, rows: &[i32]) {
        let Self { f, v, z, k } = self;
        for (fx, &r) in f.iter_mut().zip(rows) {
            *fx = if r >= 0 {
                let d = (yi - r) as Real;
                d * d
            } else {
                INF
            };
        }
        *k = -1;
        for q in 0..f.len() {
            if f[q] == INF {
                continue;
            }
            if *k < 0 {
                *k = 0;
                v[0] = q;
                z[0] = -INF;
                z[1] = INF;
                continue;
            }
            let qf = q as Real;
            let fq = f[q] + qf * qf;
            let meet = |p: usize| {
                let pf = p as Real;
                (fq - (f[p] + pf * pf)) / (2.0 * (qf - pf))
            };
            // z[0] is -inf, so this stops at k = 0 at the latest.
            let mut s = meet(v[*k as usize]);
            while s <= z[*k as usize] {
                *k -= 1;
                s = meet(v[*k as usize]);
            }
            *k += 1;
            v[*k as usize] = q;
            z[*k as usize] = s;
            z[*k as usize + 1] = INF;
        }
    }

    /// The squared distance (in cells) from column `x` to the envelope and the column of
    /// the parabola attaining it; `None` when the row has no obstacle. Columns must be
    /// asked left to right with the same `j`, which walks along the envelope.
    fn at(&self, x: usize, j: &mut usize) -> Option<(Real, usize)> {
        if self.k < 0 {
            return None;
        }
        let xf = x as Real;
        while self.z[*j + 1] < xf {
            *j += 1;
        }
        let p = self.v[*j];
        let dx = xf - p as Real;
        Some((dx * dx + self.f[p], p))
    }
}

impl DistanceField {
    /// The field of `grid` with non-free cells as obstacles and an open boundary.
    pub fn new(grid: &OccupancyGrid) -> Self {
        Self::with_params(grid, &DistanceParams::default())
    }

    /// The field of `grid` with the obstacle rule of `params`.
    pub fn with_params(grid: &OccupancyGrid, params: &DistanceParams) -> Self {
        let obstacle: Vec<bool> = grid
            .states()
            .iter()
            .map(|&s| match s {
                CellState::Free => false,
                CellState::Occupied => true,
                CellState::Unknown => params.unknown_is_obstacle,
            })
            .collect();
        Self::from_mask(*grid.geometry(), &obstacle, params.boundary_is_obstacle)
    }

    /// The field of an obstacle mask (row-major, `true` = obstacle) on `geometry`.
    ///
    /// # Panics
    /// If `obstacle.len() != geometry.len()` (programmer error).
    pub fn from_mask(
        geometry: GridGeometry,
        obstacle: &[bool],
        boundary_is_obstacle: bool,
    ) -> Self {
        assert_eq!(
            obstacle.len(),
            geometry.len(),
            "mask size must match the geometry"
        );
        let (w, h) = (geometry.width() as usize, geometry.height() as usize);
        let row_of = nearest_rows(obstacle, w, h);
        // Pass 2, rows: the lower envelope of each row's parabolas gives the nearest column.
        let res = geometry.resolution();
        let mut distance = vec![INF; w * h];
        let mut nearest = vec![NONE; w * h];
        let mut envelope = Envelope::new(w);
        for y in 0..h {
            let yi = y as i32;
            let rows = &row_of[y * w..(y + 1) * w];
            envelope.build(yi, rows);
            let out_d = &mut distance[y * w..(y + 1) * w];
            let out_n = &mut nearest[y * w..(y + 1) * w];
            let mut j = 0usize;
            for x in 0..w {
                let mut d2 = INF;
                if let Some((e2, p)) = envelope.at(x, &mut j) {
                    d2 = e2;
                    out_n[x] = Cell::new(p as i32, rows[p]);
                }
                if boundary_is_obstacle {
                    // The ring beyond the edge: the nearest ring cell is straight across.
                    let xi = x as i32;
                    let options = [
                        ((xi + 1) as Real, Cell::new(-1, yi)),
                        ((w as i32 - xi) as Real, Cell::new(w as i32, yi)),
                        ((yi + 1) as Real, Cell::new(xi, -1)),
                        ((h as i32 - yi) as Real, Cell::new(xi, h as i32)),
                    ];
                    for (e, c) in options {
                        if e * e < d2 {
                            d2 = e * e;
                            out_n[x] = c;
                        }
                    }
                }
                out_d[x] = d2.sqrt() * res;
            }
        }
        Self {
            geometry,
            distance,
            nearest,
        }
    }

    /// The grid geometry the field lives on.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// Distances in metres, row-major; `INFINITY` everywhere when there is no obstacle.
    pub fn distances(&self) -> &[Real] {
        &self.distance
    }

    /// Distance in metres from the centre of `cell` to the nearest obstacle cell centre
    /// (0 on an obstacle cell), or `None` outside the grid. `INFINITY` without obstacles.
    pub fn distance(&self, cell: Cell) -> Option<Real> {
        self.geometry.index(cell).map(|i| self.distance[i])
    }

    /// The nearest obstacle cell to `cell` (itself on an obstacle; a cell just outside the
    /// grid when the boundary counts and is nearest), or `None` outside the grid or without
    /// obstacles.
    pub fn nearest(&self, cell: Cell) -> Option<Cell> {
        let i = self.geometry.index(cell)?;
        (self.nearest[i] != NONE).then_some(self.nearest[i])
    }

    /// Unit vector from the centre of `cell` towards the centre of its nearest obstacle cell;
    /// `None` outside the grid, on an obstacle cell, or without obstacles. Repulsion points
    /// the other way.
    pub fn direction_to_obstacle(&self, cell: Cell) -> Option<Vector> {
        let n = self.nearest(cell)?;
        let d = Vector::new((n.x - cell.x) as Real, (n.y - cell.y) as Real);
        let len = d.norm();
        (len > 0.0).then(|| d / len)
    }

    /// Continuous cell coordinates of `p` with cell centres at integers, clamped to the
    /// centres' hull; and which axes were clamped.
    fn lattice(&self, p: Point) -> Option<(usize, usize, Real, Real, bool, bool)> {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return None;
        }
        let g = &self.geometry;
        let o = g.origin();
        let (w, h) = (g.width() as usize, g.height() as usize);
        let u = (p.x - o.x) / g.resolution() - 0.5;
        let v = (p.y - o.y) / g.resolution() - 0.5;
        let clamp = |t: Real, n: usize| -> (usize, Real, bool) {
            let max = (n - 1) as Real;
            if t <= 0.0 || n == 1 {
                (0, 0.0, true)
            } else if t >= max {
                (n.saturating_sub(2), if n == 1 { 0.0 } else { 1.0 }, true)
            } else {
                let i = (t.floor() as usize).min(n - 2);
                (i, t - i as Real, false)
            }
        };
        let (i, tu, cu) = clamp(u, w);
        let (j, tv, cv) = clamp(v, h);
        Some((i, j, tu, tv, cu, cv))
    }

    fn corner_values(&self, i: usize, j: usize) -> [Real; 4] {
        let w = self.geometry.width() as usize;
        let h = self.geometry.height() as usize;
        let i1 = (i + 1).min(w - 1);
        let j1 = (j + 1).min(h - 1);
        let at = |x: usize, y: usize| self.distance[y * w + x];
        [at(i, j), at(i1, j), at(i, j1), at(i1, j1)]
    }

    /// The field interpolated bilinearly between cell centres at world point `p` (clamped
    /// to the nearest edge value outside the centres' hull), in metres. `None` for a
    /// non-finite point; `INFINITY` without obstacles.
    pub fn sample(&self, p: Point) -> Option<Real> {
        let (i, j, tu, tv, _, _) = self.lattice(p)?;
        let [f00, f10, f01, f11] = self.corner_values(i, j);
        if !f00.is_finite() {
            return Some(Real::INFINITY);
        }
        Some(
            f00 * (1.0 - tu) * (1.0 - tv)
                + f10 * tu * (1.0 - tv)
                + f01 * (1.0 - tu) * tv
                + f11 * tu * tv,
        )
    }

    /// Gradient (metres per metre) of the bilinear interpolant [`DistanceField::sample`] at
    /// `p`: it points away from obstacles. Zero along an axis where `p` is clamped. `None`
    /// for a non-finite point or without obstacles.
    pub fn gradient(&self, p: Point) -> Option<Vector> {
        let (i, j, tu, tv, cu, cv) = self.lattice(p)?;
        let [f00, f10, f01, f11] = self.corner_values(i, j);
        if !f00.is_finite() {
            return None;
        }
        let r = self.geometry.resolution();
        let gx = if cu {
            0.0
        } else {
            ((1.0 - tv) * (f10 - f00) + tv * (f11 - f01)) / r
        };
        let gy = if cv {
            0.0
        } else {
            ((1.0 - tu) * (f01 - f00) + tu * (f11 - f10)) / r
        };
        Some(Vector::new(gx, gy))
    }

    /// Minimum distance in metres from a polyline (world points) to the obstacle cell
    /// centres, `INFINITY` for an empty path or no obstacles.
    ///
    /// Computed from the nearest obstacles of the cells the path passes (by supercover), with
    /// exact point-to-segment distances: never below the true minimum and at most
    /// `resolution * sqrt 2` above it. Parts of the path outside the grid are ignored (each
    /// segment is clipped to the grid's bounds). For
    /// the exact distance to obstacle shapes use
    /// [`crate::ShapeChecker::path_distance_to_obstacles`].
    pub fn path_clearance(&self, path: &[Point]) -> Real {
        let g = self.geometry;
        let mut best = Real::INFINITY;
        let mut visit_segment = |a: Point, b: Point| {
            let Some((a, b)) = clip_to_box(a, b, g.bounds()) else {
                return;
            };
            for_each_cell_on_segment(&g, a, b, |c| {
                if let Some(n) = self.nearest(c) {
                    let centre = g.cell_center(n);
                    best = best.min(point_segment_distance(centre, a, b));
                }
                true
            });
        };
        match path {
            [] => {}
            [p] => visit_segment(*p, *p),
            _ => {
                for w in path.windows(2) {
                    visit_segment(w[0], w[1]);
                }
            }
        }
        best
    }
}

/// The part of segment `ab` inside the closed box (Liang-Barsky), if any.
fn clip_to_box(a: Point, b: Point, (lo, hi): (Point, Point)) -> Option<(Point, Point)> {
    if ![a.x, a.y, b.x, b.y].iter().all(|v| v.is_finite()) {
        return None;
    }
    let d = b - a;
    let (mut t0, mut t1) = (0.0 as Real, 1.0 as Real);
    for (p, q) in [
        (-d.x, a.x - lo.x),
        (d.x, hi.x - a.x),
        (-d.y, a.y - lo.y),
        (d.y, hi.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    // Keep exact ends where nothing was clipped; clamp the rest onto the box.
    let at = |t: Real, end: Point| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            end
        } else {
            let p = a + d * t;
            Point::new(p.x.clamp(lo.x, hi.x), p.y.clamp(lo.y, hi.y))
        }
    };
    Some((at(t0, b), at(t1, b)))
}
