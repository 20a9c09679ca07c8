//! A static a-priori layer and a dynamic detection layer, combined into the grid planners
//! search, with a revision counter and a change log for incremental replanning (the
//! dissertation's static and dynamic cost-map layers, section 3.4.3, figures 3.17-3.18).
//!
//! - The **static layer** is a planning grid known before the mission (typically
//!   [`crate::Map::grid`], already inflated).
//! - The **dynamic layer** holds, per cell, a detection ([`LayeredGrid::mark`]), an
//!   observation of free water ([`LayeredGrid::clear`]) or nothing.
//! - The **combined grid** is occupied where the static layer is, and wherever a detected
//!   cell's square lies within the inflation radius of the cell centre (the same closed
//!   Minkowski rule as [`crate::raster`]); a static unknown cell observed free becomes free;
//!   otherwise it is the static state. Observations never remove a-priori obstacles.
//!
//! Every call that changes the combined grid advances [`LayeredGrid::revision`] by one and
//! logs the cells that changed, so a planner holding revision `r` can ask
//! [`LayeredGrid::changes_since`] what to repair (D* Lite style) instead of replanning from
//! scratch.
//!
//! ```
//! use grid::{Cell, CellState, ChangeSet, LayeredGrid, OccupancyGrid, Point};
//! let static_layer = OccupancyGrid::from_ascii(".....\n.....\n.....", Point::origin(), 1.0)?;
//! let mut layers = LayeredGrid::new(static_layer, 1.0)?;
//! let seen = layers.revision();
//! layers.mark(Cell::new(2, 1));
//! // The detection and its 1 m inflation (the 3 x 3 block) are now blocked.
//! assert_eq!(layers.combined().count(CellState::Occupied), 9);
//! let ChangeSet::Cells { cells, .. } = layers.changes_since(seen) else { unreachable!() };
//! assert_eq!(cells.len(), 9);
//! layers.clear(Cell::new(2, 1));
//! assert_eq!(layers.combined().count(CellState::Occupied), 0);
//! assert_eq!(layers.revision(), seen + 2);
//! # Ok::<(), grid::GridError>(())
//! ```

use crate::checker::check_radius;
use crate::{Cell, CellState, GridError, Obstacle, OccupancyGrid, Point, Real};

/// What changed in the combined grid since a revision.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ChangeSet {
    /// These cells (sorted, each once) may have changed state; `region` is their bounding
    /// box `(south-west, north-east)` cell, `None` when nothing changed.
    Cells {
        /// The changed cells.
        cells: Vec<Cell>,
        /// Their bounding box.
        region: Option<(Cell, Cell)>,
    },
    /// The history does not reach back that far (or the static layer was replaced):
    /// replan from scratch.
    Everything,
}

/// Default bound on the change log; older entries are dropped and
/// [`ChangeSet::Everything`] is reported for revisions before them.
pub const DEFAULT_MAX_LOG: usize = 1 << 20;

/// Static and dynamic layers and their combination; see the [module docs](crate::layers).
#[derive(Clone, Debug)]
pub struct LayeredGrid {
    static_layer: OccupancyGrid,
    dynamic: Vec<Option<CellState>>,
    /// How many detected cells' inflation covers each cell.
    cover: Vec<u32>,
    combined: OccupancyGrid,
    footprint: Vec<(i32, i32)>,
    inflation: Real,
    revision: u64,
    /// `(revision, cell index)` for every combined-state change.
    log: Vec<(u64, u32)>,
    /// Changes at or before this revision are no longer logged.
    log_floor: u64,
    max_log: usize,
}

impl LayeredGrid {
    /// Layers over `static_layer` with detections inflated by `inflation` metres (usually
    /// the map's buffer plus vehicle radius).
    ///
    /// # Errors
    /// [`GridError::InvalidInflation`].
    pub fn new(static_layer: OccupancyGrid, inflation: Real) -> Result<Self, GridError> {
        check_radius("inflation radius", inflation)?;
        let g = *static_layer.geometry();
        let res = g.resolution();
        // No offset beyond the grid's extent can matter: cap the reach there.
        let extent = (g.width() + g.height()) as Real;
        let reach = (inflation / res).ceil().min(extent) as i32 + 1;
        let mut footprint = Vec::new();
        for dy in -reach..=reach {
            for dx in -reach..=reach {
                let ex = ((dx.abs() as Real - 0.5) * res).max(0.0);
                let ey = ((dy.abs() as Real - 0.5) * res).max(0.0);
                if ex * ex + ey * ey <= inflation * inflation {
                    footprint.push((dx, dy));
                }
            }
        }
        let n = g.len();
        Ok(Self {
            combined: static_layer.clone(),
            static_layer,
            dynamic: vec![None; n],
            cover: vec![0; n],
            footprint,
            inflation,
            revision: 0,
            log: Vec::new(),
            log_floor: 0,
            max_log: DEFAULT_MAX_LOG,
        })
    }

    /// Layers over a map's planning grid, inflating detections by its inflation radius.
    ///
    /// # Errors
    /// Never for a valid map; as [`LayeredGrid::new`].
    pub fn from_map(map: &crate::Map) -> Result<Self, GridError> {
        Self::new(map.grid().clone(), map.inflation_radius())
    }

    /// Sets the bound on the change log (default [`DEFAULT_MAX_LOG`] entries).
    pub fn set_max_log(&mut self, max_log: usize) {
        self.max_log = max_log.max(1);
        self.trim_log();
    }

    /// The combined grid planners search.
    pub fn combined(&self) -> &OccupancyGrid {
        &self.combined
    }

    /// The a-priori layer.
    pub fn static_layer(&self) -> &OccupancyGrid {
        &self.static_layer
    }

    /// The dynamic layer at `cell`: `Some(Occupied)` detected, `Some(Free)` observed free,
    /// `None` no observation or outside the grid.
    pub fn dynamic_state(&self, cell: Cell) -> Option<CellState> {
        self.static_layer
            .geometry()
            .index(cell)
            .and_then(|i| self.dynamic[i])
    }

    /// Inflation radius applied to detections, m.
    pub fn inflation(&self) -> Real {
        self.inflation
    }

    /// The revision: advanced by one by every call that changed the combined grid.
    pub fn revision(&self) -> u64 {
        self.revision
    }

    fn combined_state(&self, i: usize) -> CellState {
        match self.static_layer.states()[i] {
            CellState::Occupied => CellState::Occupied,
            _ if self.cover[i] > 0 => CellState::Occupied,
            CellState::Unknown if self.dynamic[i] == Some(CellState::Free) => CellState::Free,
            s => s,
        }
    }

    /// Recomputes the combined state of `i`, logging a change under `rev`.
    fn refresh(&mut self, i: usize, rev: u64) -> bool {
        let s = self.combined_state(i);
        if self.combined.states()[i] != s {
            self.combined.states_mut()[i] = s;
            self.log.push((rev, i as u32));
            true
        } else {
            false
        }
    }

    fn footprint_of(&self, c: Cell) -> impl Iterator<Item = usize> + '_ {
        let g = *self.static_layer.geometry();
        self.footprint
            .iter()
            .filter_map(move |&(dx, dy)| g.index(c.offset(dx, dy)))
    }

    /// Sets the dynamic state of each cell under one new revision, kept only if the combined
    /// grid changed.
    fn batch(&mut self, cells: &mut dyn Iterator<Item = (Cell, Option<CellState>)>) -> bool {
        let rev = self.revision + 1;
        let mut changed = false;
        for (cell, new) in cells {
            let Some(i) = self.static_layer.geometry().index(cell) else {
                continue;
            };
            let old = self.dynamic[i];
            if old == new {
                continue;
            }
            self.dynamic[i] = new;
            let was_mark = old == Some(CellState::Occupied);
            let is_mark = new == Some(CellState::Occupied);
            if was_mark != is_mark {
                let touched: Vec<usize> = self.footprint_of(cell).collect();
                for &j in &touched {
                    if is_mark {
                        self.cover[j] += 1;
                    } else {
                        self.cover[j] -= 1;
                    }
                    changed |= self.refresh(j, rev);
                }
            }
            changed |= self.refresh(i, rev);
        }
        if changed {
            self.revision = rev;
            self.trim_log();
        }
        changed
    }

    fn trim_log(&mut self) {
        if self.log.len() > self.max_log {
            let drop = self.log.len() - self.max_log / 2;
            self.log_floor = self.log[drop - 1].0;
            self.log.drain(..drop);
        }
    }

    /// Marks a detection at `cell`. Returns whether the combined grid changed.
    pub fn mark(&mut self, cell: Cell) -> bool {
        self.batch(&mut std::iter::once((cell, Some(CellState::Occupied))))
    }

    /// Marks detections at all `cells` under one revision.
    pub fn mark_cells(&mut self, cells: impl IntoIterator<Item = Cell>) -> bool {
        self.batch(&mut cells.into_iter().map(|c| (c, Some(CellState::Occupied))))
    }

    /// Marks a detection at the cell holding world point `p` (a lidar return, say); points
    /// off the grid are ignored.
    pub fn mark_point(&mut self, p: Point) -> bool {
        match self.static_layer.geometry().world_to_cell(p) {
            Some(c) => self.mark(c),
            None => false,
        }
    }

    /// Marks every cell whose centre lies in `obstacle` (a detected shape); each is then
    /// inflated like any detection. Returns whether the combined grid changed.
    ///
    /// # Errors
    /// Shape validation errors.
    pub fn mark_obstacle(&mut self, obstacle: &Obstacle) -> Result<bool, GridError> {
        let cells = crate::raster::inflated_cells(self.static_layer.geometry(), obstacle, 0.0)?;
        Ok(self.mark_cells(cells))
    }

    /// Records that `cell` was observed free: removes a detection there and lets a static
    /// unknown cell become free. A-priori obstacles stay.
    pub fn clear(&mut self, cell: Cell) -> bool {
        self.batch(&mut std::iter::once((cell, Some(CellState::Free))))
    }

    /// Records all `cells` as observed free under one revision.
    pub fn clear_cells(&mut self, cells: impl IntoIterator<Item = Cell>) -> bool {
        self.batch(&mut cells.into_iter().map(|c| (c, Some(CellState::Free))))
    }

    /// Records the cells whose centres lie in `region` as observed free.
    ///
    /// # Errors
    /// Shape validation errors.
    pub fn clear_region(&mut self, region: &Obstacle) -> Result<bool, GridError> {
        let cells = crate::raster::inflated_cells(self.static_layer.geometry(), region, 0.0)?;
        Ok(self.clear_cells(cells))
    }

    /// Forgets every dynamic observation, returning to the static layer.
    pub fn reset_dynamic(&mut self) -> bool {
        let g = *self.static_layer.geometry();
        let cells: Vec<Cell> = (0..g.len())
            .filter(|&i| self.dynamic[i].is_some())
            .map(|i| g.cell(i))
            .collect();
        self.batch(&mut cells.into_iter().map(|c| (c, None)))
    }

    /// Replaces the static layer (same geometry); the combined grid is rebuilt and
    /// [`LayeredGrid::changes_since`] answers [`ChangeSet::Everything`] for older
    /// revisions.
    ///
    /// # Errors
    /// [`GridError::GeometryMismatch`] when the geometry differs.
    pub fn set_static(&mut self, static_layer: OccupancyGrid) -> Result<(), GridError> {
        if static_layer.geometry() != self.static_layer.geometry() {
            return Err(GridError::GeometryMismatch {
                reason: format!(
                    "new static layer is {:?}, layers are {:?}",
                    static_layer.geometry(),
                    self.static_layer.geometry()
                ),
            });
        }
        self.static_layer = static_layer;
        self.revision += 1;
        for i in 0..self.cover.len() {
            let s = self.combined_state(i);
            self.combined.states_mut()[i] = s;
        }
        let costs = self.static_layer.costs().to_vec();
        self.combined.costs_mut().copy_from_slice(&costs);
        self.log.clear();
        self.log_floor = self.revision;
        Ok(())
    }

    /// The cells whose combined state may differ from what it was at `revision`.
    pub fn changes_since(&self, revision: u64) -> ChangeSet {
        if revision < self.log_floor || revision > self.revision {
            return ChangeSet::Everything;
        }
        let start = self.log.partition_point(|&(r, _)| r <= revision);
        let mut idx: Vec<u32> = self.log[start..].iter().map(|&(_, i)| i).collect();
        idx.sort_unstable();
        idx.dedup();
        let g = self.static_layer.geometry();
        let cells: Vec<Cell> = idx.into_iter().map(|i| g.cell(i as usize)).collect();
        let region = cells.iter().fold(None, |acc: Option<(Cell, Cell)>, &c| {
            Some(match acc {
                None => (c, c),
                Some((lo, hi)) => (
                    Cell::new(lo.x.min(c.x), lo.y.min(c.y)),
                    Cell::new(hi.x.max(c.x), hi.y.max(c.y)),
                ),
            })
        });
        ChangeSet::Cells { cells, region }
    }
}
