//! [`LayeredField`]: weighted layers summed per cell, interpolated, followed as
//! streamlines, updated incrementally; and the [`HeadingMatrix`] the vehicle follows.

use super::layer::{CellBox, FieldLayer, bilinear};
use super::streamline::{Streamline, StreamlineEnd, StreamlineParams, stuck};
use crate::PlanError;
use grid::{Cell, CellState, CollisionChecker, GridGeometry, OccupancyGrid, Point, Real, Vector};
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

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
