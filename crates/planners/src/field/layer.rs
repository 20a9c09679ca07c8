//! One field layer ([`FieldLayer`]), the cell rectangles updates are measured in
//! ([`CellBox`]), and the bilinear interpolation between cell centres.

use grid::{Cell, GridGeometry, OccupancyGrid, Point, Real, Vector};

/// One layer of a [`LayeredField`](super::LayeredField): a force at every world point, and a weight.
///
/// Forces are in the layer's own units (the dissertation's gains make them "force"); the
/// field sums `weight() * force(p)` over its layers, so weights set the hierarchy between
/// layers (section 3.2.1).
pub trait FieldLayer: std::fmt::Debug + Send + Sync {
    /// Short name, e.g. `"goal"`, `"obstacles"`, `"path"`.
    fn name(&self) -> &str;

    /// The layer's (unweighted) force at world point `p`.
    fn force(&self, p: Point) -> Vector;

    /// The factor on this layer's force in the sum. Default 1.
    fn weight(&self) -> Real {
        1.0
    }

    /// The force at the centre of `cell`; layers stored per cell return the stored value.
    fn cell_force(&self, geometry: &GridGeometry, cell: Cell) -> Vector {
        self.force(geometry.cell_center(cell))
    }

    /// `cells` have just become obstacles in `grid` (already updated). Update any state and
    /// return the box of cells whose force may have changed; `None` (the default) for layers
    /// that do not depend on obstacles.
    fn obstacles_added(&mut self, _grid: &OccupancyGrid, _cells: &[Cell]) -> Option<CellBox> {
        None
    }

    /// The grid changed in some other way (cells cleared, or everything): recompute any
    /// grid-derived state from `grid`. Default: nothing to do.
    fn rebuild(&mut self, _grid: &OccupancyGrid) {}
}

/// An inclusive rectangle of cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct CellBox {
    /// South-west cell.
    pub min: Cell,
    /// North-east cell.
    pub max: Cell,
}

impl CellBox {
    /// The bounding box of `cells`; `None` when empty.
    pub fn around(cells: &[Cell]) -> Option<Self> {
        let first = *cells.first()?;
        Some(cells.iter().fold(
            Self {
                min: first,
                max: first,
            },
            |b, c| Self {
                min: Cell::new(b.min.x.min(c.x), b.min.y.min(c.y)),
                max: Cell::new(b.max.x.max(c.x), b.max.y.max(c.y)),
            },
        ))
    }

    /// Grown by `margin` cells on every side.
    pub fn expanded(self, margin: i32) -> Self {
        Self {
            min: Cell::new(self.min.x - margin, self.min.y - margin),
            max: Cell::new(self.max.x + margin, self.max.y + margin),
        }
    }

    /// The smallest box holding both.
    pub fn union(self, other: Self) -> Self {
        Self {
            min: Cell::new(self.min.x.min(other.min.x), self.min.y.min(other.min.y)),
            max: Cell::new(self.max.x.max(other.max.x), self.max.y.max(other.max.y)),
        }
    }

    /// Clipped to the cells of `geometry`; `None` if nothing is left.
    pub fn clipped(self, geometry: &GridGeometry) -> Option<Self> {
        let (w, h) = (geometry.width() as i32, geometry.height() as i32);
        let b = Self {
            min: Cell::new(self.min.x.max(0), self.min.y.max(0)),
            max: Cell::new(self.max.x.min(w - 1), self.max.y.min(h - 1)),
        };
        (b.min.x <= b.max.x && b.min.y <= b.max.y).then_some(b)
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        ((self.max.x - self.min.x + 1).max(0) as usize)
            * ((self.max.y - self.min.y + 1).max(0) as usize)
    }

    /// Whether it holds no cell.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The cells, row by row from the south-west.
    pub fn cells(&self) -> impl Iterator<Item = Cell> + '_ {
        (self.min.y..=self.max.y)
            .flat_map(move |y| (self.min.x..=self.max.x).map(move |x| Cell::new(x, y)))
    }
}

/// Bilinear interpolation of a per-cell field between cell centres, clamped to the edge
/// values outside the centres' hull. `None` for a non-finite point.
pub(crate) fn bilinear(geometry: &GridGeometry, values: &[Vector], p: Point) -> Option<Vector> {
    if !(p.x.is_finite() && p.y.is_finite()) {
        return None;
    }
    let o = geometry.origin();
    let r = geometry.resolution();
    let (w, h) = (geometry.width() as usize, geometry.height() as usize);
    let axis = |v: Real, n: usize| -> (usize, usize, Real) {
        let u = (v / r - 0.5).clamp(0.0, (n - 1) as Real);
        let i0 = (u.floor() as usize).min(n - 1);
        let i1 = (i0 + 1).min(n - 1);
        (i0, i1, u - i0 as Real)
    };
    let (x0, x1, fx) = axis(p.x - o.x, w);
    let (y0, y1, fy) = axis(p.y - o.y, h);
    let at = |x: usize, y: usize| values[y * w + x];
    let south = at(x0, y0) * (1.0 - fx) + at(x1, y0) * fx;
    let north = at(x0, y1) * (1.0 - fx) + at(x1, y1) * fx;
    Some(south * (1.0 - fy) + north * fy)
}
