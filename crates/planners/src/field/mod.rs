//! Layered vector fields: the potential field method's forces (eqs 3.1-3.6), the hybrid
//! PFM/A* planner's A*-path attraction (eq 3.7), currents and keep-out zones, summed layer by
//! layer and sampled per grid cell (section 3.2.1, figure 3.1).
//!
//! - [`FieldLayer`] is one layer: a force at any world point and a weight. The layers here
//!   are [`GoalAttraction`] (eq 3.5), [`ObstacleRepulsion`] (eq 3.6, from the grid's exact
//!   distance transform), [`PathAttraction`] (eq 3.7), [`UniformCurrent`],
//!   [`GriddedCurrent`] and [`KeepOutZone`]; implement the trait for more (COLREGs, say).
//! - [`LayeredField`] sums weighted layers at every cell centre of a grid, interpolates the
//!   sum between centres, integrates [`Streamline`]s from any start (figure 3.6's
//!   convergence study), and updates itself when obstacles appear, recomputing only the
//!   cells within the new obstacle's range of influence (the real-time replanning of
//!   section 3.5).
//! - [`HeadingMatrix`] is what the vehicle indexes by its current cell (section 3.4.1): a
//!   heading and a speed per cell, plus a point query.
//!
//! ```
//! use grid::{Cell, CellState, GridGeometry, OccupancyGrid, Point};
//! use planners::field::{FieldLayer, GoalAttraction, LayeredField, ObstacleRepulsion, StreamlineEnd, StreamlineParams};
//!
//! let geometry = GridGeometry::new(Point::new(-0.5, -0.5), 1.0, 40, 40)?;
//! let mut grid = OccupancyGrid::new(geometry, CellState::Free)?;
//! grid.set_state(Cell::new(14, 22), CellState::Occupied); // off the straight line
//! let goal = Point::new(35.0, 35.0);
//! let layers: Vec<Box<dyn FieldLayer>> = vec![
//!     Box::new(GoalAttraction::new(goal, 10.0)?),
//!     Box::new(ObstacleRepulsion::new(&grid, 1000.0, 5.0, false)?),
//! ];
//! let field = LayeredField::new(&grid, layers);
//! let line = field.streamline(Point::new(2.0, 2.0), goal, &StreamlineParams::default(), &grid);
//! assert_eq!(line.end, StreamlineEnd::ReachedGoal);
//! assert_eq!(line.points.last(), Some(&goal));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod layers;

pub use layers::{
    GoalAttraction, GriddedCurrent, KeepOutZone, ObstacleRepulsion, PathAttraction, UniformCurrent,
};

use crate::PlanError;
use grid::{Cell, CellState, CollisionChecker, GridGeometry, OccupancyGrid, Point, Real, Vector};
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

/// One layer of a [`LayeredField`]: a force at every world point, and a weight.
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

/// What an incremental update did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldUpdate {
    /// The cells recomputed; `None` when nothing changed.
    pub region: Option<CellBox>,
    /// How many cells were recomputed.
    pub cells: usize,
    /// Wall time of the update.
    pub time: Duration,
}

/// Weighted layers summed and sampled at every cell centre of a grid.
///
/// The per-cell sum is what the vehicle uses (through [`LayeredField::heading_matrix`]);
/// between centres [`LayeredField::interpolate`] blends it bilinearly, and streamlines
/// follow that blend.
#[derive(Debug)]
pub struct LayeredField {
    grid: OccupancyGrid,
    layers: Vec<Box<dyn FieldLayer>>,
    forces: Vec<Vector>,
}

impl LayeredField {
    /// Samples the weighted sum of `layers` at every cell centre of `grid` (whose non-free
    /// cells are the obstacles).
    pub fn new(grid: &OccupancyGrid, layers: Vec<Box<dyn FieldLayer>>) -> Self {
        let mut field = Self {
            grid: grid.clone(),
            layers,
            forces: vec![Vector::zeros(); grid.geometry().len()],
        };
        let all = CellBox {
            min: Cell::new(0, 0),
            max: Cell::new(
                grid.geometry().width() as i32 - 1,
                grid.geometry().height() as i32 - 1,
            ),
        };
        field.resample(all);
        field
    }

    fn resample(&mut self, region: CellBox) {
        let geometry = *self.grid.geometry();
        let w = geometry.width() as usize;
        for cell in region.cells() {
            let mut f = Vector::zeros();
            for layer in &self.layers {
                f += layer.cell_force(&geometry, cell) * layer.weight();
            }
            self.forces[cell.y as usize * w + cell.x as usize] = f;
        }
    }

    /// The grid the field lives on (with any obstacles added since).
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// The grid geometry.
    pub fn geometry(&self) -> &GridGeometry {
        self.grid.geometry()
    }

    /// The layers, in summation order.
    pub fn layers(&self) -> &[Box<dyn FieldLayer>] {
        &self.layers
    }

    /// The summed force at every cell centre, row-major.
    pub fn forces(&self) -> &[Vector] {
        &self.forces
    }

    /// The summed force at the centre of `cell`; `None` outside the grid.
    pub fn cell_force(&self, cell: Cell) -> Option<Vector> {
        self.grid.geometry().index(cell).map(|i| self.forces[i])
    }

    /// The weighted sum of the layers evaluated exactly at `p` (not interpolated).
    pub fn exact_force(&self, p: Point) -> Vector {
        self.layers
            .iter()
            .fold(Vector::zeros(), |f, l| f + l.force(p) * l.weight())
    }

    /// The per-cell sum interpolated bilinearly at `p` (clamped outside the cell centres);
    /// `None` for a non-finite point.
    pub fn interpolate(&self, p: Point) -> Option<Vector> {
        bilinear(self.grid.geometry(), &self.forces, p)
    }

    /// The per-cell heading and speed the vehicle follows.
    pub fn heading_matrix(&self, speed: &SpeedParams) -> HeadingMatrix {
        let n = self.forces.len();
        let mut heading = vec![0.0; n];
        let mut speeds = vec![0.0; n];
        for i in 0..n {
            let f = self.forces[i];
            let norm = f.norm();
            if self.grid.states()[i] != CellState::Free || !(norm > 0.0 && norm.is_finite()) {
                continue;
            }
            heading[i] = f.y.atan2(f.x);
            speeds[i] = if speed.slowdown_force > 0.0 {
                speed.max_speed * (norm / speed.slowdown_force).min(1.0)
            } else {
                speed.max_speed
            };
        }
        HeadingMatrix {
            geometry: *self.grid.geometry(),
            heading,
            speed: speeds,
        }
    }

    /// Cells in `cells` that were free have become obstacles: marks them in the field's
    /// grid and recomputes only the cells whose force can change - for obstacle repulsion,
    /// those within the range of influence (plus the distance transform's stencil) of the
    /// new cells. The result equals a full rebuild on the updated grid, bit for bit.
    pub fn add_obstacles(&mut self, cells: &[Cell]) -> FieldUpdate {
        let started = Instant::now();
        let geometry = *self.grid.geometry();
        let new: Vec<Cell> = cells
            .iter()
            .copied()
            .filter(|&c| self.grid.state(c) == Some(CellState::Free))
            .collect();
        for &c in &new {
            self.grid.set_state(c, CellState::Occupied);
        }
        if new.is_empty() {
            return FieldUpdate {
                region: None,
                cells: 0,
                time: started.elapsed(),
            };
        }
        let mut region: Option<CellBox> = None;
        for layer in &mut self.layers {
            if let Some(b) = layer.obstacles_added(&self.grid, &new) {
                region = Some(region.map_or(b, |r| r.union(b)));
            }
        }
        let region = region.and_then(|r| r.clipped(&geometry));
        if let Some(r) = region {
            self.resample(r);
        }
        FieldUpdate {
            region,
            cells: region.map_or(0, |r| r.len()),
            time: started.elapsed(),
        }
    }

    /// Replaces the grid (cells cleared, a new static layer) and recomputes everything.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] if `grid` has another geometry.
    pub fn rebuild(&mut self, grid: &OccupancyGrid) -> Result<FieldUpdate, PlanError> {
        let started = Instant::now();
        if grid.geometry() != self.grid.geometry() {
            return Err(PlanError::InvalidParameter {
                name: "grid",
                value: format!("{} x {}", grid.geometry().width(), grid.geometry().height()),
                reason: "a field can only be rebuilt on a grid of the same geometry",
            });
        }
        self.grid = grid.clone();
        for layer in &mut self.layers {
            layer.rebuild(grid);
        }
        let all = CellBox {
            min: Cell::new(0, 0),
            max: Cell::new(
                grid.geometry().width() as i32 - 1,
                grid.geometry().height() as i32 - 1,
            ),
        };
        self.resample(all);
        Ok(FieldUpdate {
            region: Some(all),
            cells: all.len(),
            time: started.elapsed(),
        })
    }

    /// Brings the field up to date with a [`grid::LayeredGrid`]'s combined grid given the
    /// changes since the field's revision: only new obstacles are applied incrementally;
    /// cleared cells or [`grid::ChangeSet::Everything`] rebuild.
    ///
    /// # Errors
    /// As [`LayeredField::rebuild`].
    pub fn sync(
        &mut self,
        combined: &OccupancyGrid,
        changes: &grid::ChangeSet,
    ) -> Result<FieldUpdate, PlanError> {
        match changes {
            grid::ChangeSet::Cells { cells, .. } => {
                let cleared = cells.iter().any(|&c| {
                    combined.state(c) == Some(CellState::Free)
                        && self.grid.state(c) != Some(CellState::Free)
                });
                let other = cells.iter().any(|&c| {
                    combined.state(c) == Some(CellState::Unknown)
                        && self.grid.state(c) == Some(CellState::Free)
                });
                if cleared || other || combined.geometry() != self.grid.geometry() {
                    return self.rebuild(combined);
                }
                let added: Vec<Cell> = cells
                    .iter()
                    .copied()
                    .filter(|&c| combined.state(c) == Some(CellState::Occupied))
                    .collect();
                Ok(self.add_obstacles(&added))
            }
            grid::ChangeSet::Everything => self.rebuild(combined),
        }
    }

    /// Follows the interpolated field from `start` in steps of `params.step` metres along
    /// the force direction, until within `params.goal_radius` of `goal` with a free segment
    /// to it (the goal is then the last point), until stuck, or until `params.max_steps`.
    /// Every segment of the result passed `checker.segment_free`.
    pub fn streamline(
        &self,
        start: Point,
        goal: Point,
        params: &StreamlineParams,
        checker: &dyn CollisionChecker,
    ) -> Streamline {
        let mut points = vec![start];
        let mut p = start;
        let window = params.stall_steps.max(1);
        let end = 'run: {
            for step in 0..params.max_steps {
                let dg = (goal - p).norm();
                if dg <= params.goal_radius && checker.segment_free(p, goal) {
                    if dg > 0.0 {
                        points.push(goal);
                    }
                    break 'run StreamlineEnd::ReachedGoal;
                }
                // Every quarter window, look at the last `window` steps: confined within the
                // trap radius is a local minimum; confined within an eighth of the distance
                // travelled is an oscillation. (Distance to the goal is no progress measure:
                // the hybrid's path may lead away from the goal.)
                if step >= window && step % (window / 4).max(1) == 0 {
                    let recent = &points[points.len() - 1 - window..];
                    if let Some(end) = stuck(recent, params) {
                        break 'run end;
                    }
                }
                let f = self.interpolate(p).unwrap_or_else(Vector::zeros);
                let norm = f.norm();
                if !(norm > 0.0 && norm.is_finite()) {
                    break 'run StreamlineEnd::LocalMinimum { point: p };
                }
                let dir = f / norm;
                let mut h = params.step;
                let next = loop {
                    let q = p + dir * h;
                    if checker.segment_free(p, q) {
                        break Some(q);
                    }
                    h *= 0.5;
                    if h < params.step / 16.0 {
                        break None;
                    }
                };
                let Some(q) = next else {
                    break 'run StreamlineEnd::Blocked { point: p };
                };
                points.push(q);
                p = q;
            }
            let dg = (goal - p).norm();
            if dg <= params.goal_radius && checker.segment_free(p, goal) {
                if dg > 0.0 {
                    points.push(goal);
                }
                break 'run StreamlineEnd::ReachedGoal;
            }
            StreamlineEnd::StepBudget
        };
        Streamline { points, end }
    }
}

/// Centroid of `points` and their largest distance from it.
fn spread(points: &[Point]) -> (Point, Real) {
    let n = points.len() as Real;
    let centroid = Point::from(points.iter().fold(Vector::zeros(), |s, p| s + p.coords) / n);
    let radius = points
        .iter()
        .map(|p| (p - centroid).norm())
        .fold(0.0, Real::max);
    (centroid, radius)
}

fn stuck(window: &[Point], params: &StreamlineParams) -> Option<StreamlineEnd> {
    let (centroid, radius) = spread(window);
    if radius <= params.trap_radius {
        return Some(StreamlineEnd::LocalMinimum { point: centroid });
    }
    // Settling into a minimum (the recent half already confined): wait for the window to
    // fill with it rather than call it an oscillation.
    let (_, recent) = spread(&window[window.len() / 2..]);
    if recent <= params.trap_radius {
        return None;
    }
    // The window's path is `window.len() - 1` steps long; progress spreads it over about
    // half that, so staying within an eighth of it is going round in circles.
    let length = (window.len() - 1) as Real * params.step;
    (radius <= length / 8.0).then_some(StreamlineEnd::Oscillation { point: centroid })
}

/// How [`LayeredField::streamline`] steps and when it gives up.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StreamlineParams {
    /// Step length along the force direction, metres. Default 0.25.
    pub step: Real,
    /// Step budget. Default 20000.
    pub max_steps: usize,
    /// The goal counts as reached within this distance (with a free segment to it), metres.
    /// Default 1 (the dissertation's "goal circle of acceptance").
    pub goal_radius: Real,
    /// The window, in steps, over which being stuck is judged. Default 400.
    pub stall_steps: usize,
    /// Stuck in a local minimum when the last `stall_steps` points stay within this radius
    /// of their centroid (oscillating when they stay within an eighth of the distance they
    /// travelled). Metres, default 1.
    pub trap_radius: Real,
}

impl Default for StreamlineParams {
    fn default() -> Self {
        Self {
            step: 0.25,
            max_steps: 20_000,
            goal_radius: 1.0,
            stall_steps: 400,
            trap_radius: 1.0,
        }
    }
}

/// How a streamline ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StreamlineEnd {
    /// It reached the goal (the last point).
    ReachedGoal,
    /// The force vanished, or the descent stayed within the trap radius of `point`.
    LocalMinimum {
        /// Where it stopped (the centroid of the last window of steps).
        point: Point,
    },
    /// The descent kept moving but stayed around `point` (bouncing between walls,
    /// circling): a window of steps stayed within an eighth of its length.
    Oscillation {
        /// Centroid of the last window of steps.
        point: Point,
    },
    /// The force pointed into an obstacle (or out of the map) at `point`: even a sixteenth
    /// of a step was not free.
    Blocked {
        /// The last free point.
        point: Point,
    },
    /// The step budget ran out while still making progress.
    StepBudget,
}

/// A path integrated through a field.
#[derive(Clone, Debug, PartialEq)]
pub struct Streamline {
    /// The points, from the start.
    pub points: Vec<Point>,
    /// Why it ended.
    pub end: StreamlineEnd,
}

impl Streamline {
    /// The planner error for an unsuccessful end (`None` when the goal was reached):
    /// a local minimum or a blocked descent is [`PlanError::LocalMinimum`], oscillation
    /// [`PlanError::Oscillation`], the step budget [`PlanError::BudgetExhausted`].
    pub fn error(&self, goal: Point, max_steps: usize) -> Option<PlanError> {
        match self.end {
            StreamlineEnd::ReachedGoal => None,
            StreamlineEnd::LocalMinimum { point } | StreamlineEnd::Blocked { point } => {
                Some(PlanError::LocalMinimum {
                    point,
                    distance: (goal - point).norm(),
                })
            }
            StreamlineEnd::Oscillation { point } => Some(PlanError::Oscillation { point }),
            StreamlineEnd::StepBudget => Some(PlanError::BudgetExhausted {
                budget: max_steps as u64,
                unit: "steps",
            }),
        }
    }
}

/// How force magnitude becomes speed in a [`HeadingMatrix`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpeedParams {
    /// Speed where the force is at least `slowdown_force`, m/s. Default 1.
    pub max_speed: Real,
    /// Below this force magnitude the speed falls linearly to zero; 0 (the default) means
    /// constant speed wherever the force is non-zero, as TUPPS ran (constant thrust).
    pub slowdown_force: Real,
}

impl Default for SpeedParams {
    fn default() -> Self {
        Self {
            max_speed: 1.0,
            slowdown_force: 0.0,
        }
    }
}

/// A desired heading (yaw, radians CCW from east) and speed (m/s) per cell: the matrix the
/// vehicle indexes by its current cell (section 3.4.1). Non-free cells and cells where the
/// force vanishes have speed 0 (no command).
#[derive(Clone, Debug, PartialEq)]
pub struct HeadingMatrix {
    geometry: GridGeometry,
    heading: Vec<Real>,
    speed: Vec<Real>,
}

impl HeadingMatrix {
    /// The grid geometry the matrix lives on.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// Headings, row-major (0 where there is no command).
    pub fn headings(&self) -> &[Real] {
        &self.heading
    }

    /// Speeds, row-major (0 where there is no command).
    pub fn speeds(&self) -> &[Real] {
        &self.speed
    }

    /// `(yaw, speed)` at `cell`; `None` outside the grid or where there is no command.
    pub fn at_cell(&self, cell: Cell) -> Option<(Real, Real)> {
        let i = self.geometry.index(cell)?;
        (self.speed[i] > 0.0).then(|| (self.heading[i], self.speed[i]))
    }

    /// `(yaw, speed)` of the cell containing `p`, as TUPPS looked it up.
    pub fn at(&self, p: Point) -> Option<(Real, Real)> {
        self.at_cell(self.geometry.world_to_cell(p)?)
    }

    /// Unit heading vectors scaled by speed, `None` without a command (for drawing with
    /// `grid::svg::SvgMap::cell_arrows`).
    pub fn vectors(&self) -> Vec<Option<Vector>> {
        self.heading
            .iter()
            .zip(&self.speed)
            .map(|(&h, &s)| (s > 0.0).then(|| Vector::new(h.cos(), h.sin()) * s))
            .collect()
    }
}
