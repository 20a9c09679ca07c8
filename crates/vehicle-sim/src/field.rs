//! Heading/speed fields: the output of the hybrid PFM/A* planner, and how the vehicle
//! follows one.

use crate::error::{SimError, positive};
use crate::events::EventKind;
use crate::guidance::{Guidance, GuidanceInput, Setpoint};
use grid::{Cell, GridGeometry, Point, Real, wrap_angle};
use serde::{Deserialize, Serialize};

/// A desired heading and speed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldSample {
    /// Desired heading, radians CCW from east.
    pub yaw: Real,
    /// Desired speed, m/s.
    pub speed: Real,
}

/// Anything that gives a desired heading and speed at a world position; `None` where the
/// field has no command (outside it, in an obstacle, at the goal).
///
/// The dissertation's TUPPS "retrieves a desired heading by indexing into this matrix based on
/// the ASV's current location" (section 3.4.1). [`HeadingSpeedMatrix`] is that matrix, over a
/// [`GridGeometry`], with a heading and a speed per cell; any other field (a closure, a
/// planner's own type adapted by the caller) implements [`HeadingField`].
/// [`FieldGuidance`] turns a field into a [`Guidance`].
///
/// Closures `Fn(Point) -> Option<FieldSample>` implement it:
///
/// ```
/// use vehicle_sim::{FieldSample, HeadingField};
/// let east = |_p: grid::Point| Some(FieldSample { yaw: 0.0, speed: 1.0 });
/// assert_eq!(east.desired(grid::Point::origin()).unwrap().speed, 1.0);
/// ```
pub trait HeadingField {
    /// The command at `p`.
    fn desired(&self, p: Point) -> Option<FieldSample>;
}

impl<F: Fn(Point) -> Option<FieldSample>> HeadingField for F {
    fn desired(&self, p: Point) -> Option<FieldSample> {
        self(p)
    }
}

/// How a [`HeadingSpeedMatrix`] is read between cell centres.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FieldInterpolation {
    /// The value of the cell containing the point, as TUPPS did.
    #[default]
    Nearest,
    /// Bilinear blend of the four surrounding cell centres: headings blended as unit
    /// vectors, speeds as numbers, over the cells that have a command.
    Bilinear,
}

/// A heading and a speed per cell of a grid (row-major from the south-west cell, as the grid
/// crate stores cells); `None` for cells without a command.
#[derive(Clone, Debug, PartialEq)]
pub struct HeadingSpeedMatrix {
    geometry: GridGeometry,
    cells: Vec<Option<FieldSample>>,
    interpolation: FieldInterpolation,
}

impl HeadingSpeedMatrix {
    /// A matrix from one entry per cell.
    ///
    /// # Errors
    /// [`SimError::FieldMismatch`] if the count differs from the number of cells;
    /// [`SimError::InvalidParameter`] for a non-finite heading or speed.
    pub fn new(geometry: GridGeometry, cells: Vec<Option<FieldSample>>) -> Result<Self, SimError> {
        if cells.len() != geometry.len() {
            return Err(SimError::FieldMismatch {
                reason: format!(
                    "heading/speed matrix has {} entries for {} cells",
                    cells.len(),
                    geometry.len()
                ),
            });
        }
        for (i, c) in cells.iter().enumerate() {
            if let Some(s) = c
                && !(s.yaw.is_finite() && s.speed.is_finite())
            {
                return Err(SimError::invalid(
                    &format!("field cell {:?}", geometry.cell(i)),
                    format!("yaw {} speed {}", s.yaw, s.speed),
                    "must be finite",
                ));
            }
        }
        Ok(Self {
            geometry,
            cells,
            interpolation: FieldInterpolation::Nearest,
        })
    }

    /// A matrix with a heading matrix and a speed matrix of the same shape (the hybrid
    /// planner's two outputs).
    ///
    /// # Errors
    /// As [`HeadingSpeedMatrix::new`].
    pub fn from_matrices(
        geometry: GridGeometry,
        yaw: &[Real],
        speed: &[Real],
    ) -> Result<Self, SimError> {
        if yaw.len() != speed.len() {
            return Err(SimError::FieldMismatch {
                reason: format!("{} headings but {} speeds", yaw.len(), speed.len()),
            });
        }
        Self::new(
            geometry,
            yaw.iter()
                .zip(speed)
                .map(|(&yaw, &speed)| Some(FieldSample { yaw, speed }))
                .collect(),
        )
    }

    /// A matrix filled by `f(cell, cell centre)`.
    ///
    /// # Errors
    /// As [`HeadingSpeedMatrix::new`].
    pub fn from_fn(
        geometry: GridGeometry,
        mut f: impl FnMut(Cell, Point) -> Option<FieldSample>,
    ) -> Result<Self, SimError> {
        let cells = (0..geometry.len())
            .map(|i| {
                let c = geometry.cell(i);
                f(c, geometry.cell_center(c))
            })
            .collect();
        Self::new(geometry, cells)
    }

    /// The same matrix read with `interpolation`.
    pub fn with_interpolation(mut self, interpolation: FieldInterpolation) -> Self {
        self.interpolation = interpolation;
        self
    }

    /// The grid.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// The entry of `cell` (`None` outside the grid too).
    pub fn get(&self, cell: Cell) -> Option<FieldSample> {
        self.geometry.index(cell).and_then(|i| self.cells[i])
    }

    /// Sets the entry of `cell`; false (and nothing changed) outside the grid or for a
    /// non-finite sample.
    pub fn set(&mut self, cell: Cell, sample: Option<FieldSample>) -> bool {
        if let Some(s) = sample
            && !(s.yaw.is_finite() && s.speed.is_finite())
        {
            return false;
        }
        match self.geometry.index(cell) {
            Some(i) => {
                self.cells[i] = sample;
                true
            }
            None => false,
        }
    }

    fn bilinear(&self, p: Point) -> Option<FieldSample> {
        let g = &self.geometry;
        let r = g.resolution();
        let o = g.origin();
        let fx = (p.x - o.x) / r - 0.5;
        let fy = (p.y - o.y) / r - 0.5;
        let (x0, y0) = (fx.floor(), fy.floor());
        let (ax, ay) = (fx - x0, fy - y0);
        let (x0, y0) = (x0 as i32, y0 as i32);
        let (mut vx, mut vy, mut sp, mut wsum) = (0.0, 0.0, 0.0, 0.0);
        for (dx, dy, w) in [
            (0, 0, (1.0 - ax) * (1.0 - ay)),
            (1, 0, ax * (1.0 - ay)),
            (0, 1, (1.0 - ax) * ay),
            (1, 1, ax * ay),
        ] {
            if w <= 0.0 {
                continue;
            }
            if let Some(s) = self.get(Cell::new(x0 + dx, y0 + dy)) {
                vx += w * s.yaw.cos();
                vy += w * s.yaw.sin();
                sp += w * s.speed;
                wsum += w;
            }
        }
        if wsum <= 0.0 {
            return None;
        }
        if vx.hypot(vy) < 1e-9 * wsum {
            // Opposing headings cancel: fall back to the containing cell.
            return g.world_to_cell(p).and_then(|c| self.get(c));
        }
        Some(FieldSample {
            yaw: vy.atan2(vx),
            speed: sp / wsum,
        })
    }
}

impl HeadingField for HeadingSpeedMatrix {
    fn desired(&self, p: Point) -> Option<FieldSample> {
        // Outside the grid there is no command, whatever the interpolation.
        let cell = self.geometry.world_to_cell(p)?;
        match self.interpolation {
            FieldInterpolation::Nearest => self.get(cell),
            FieldInterpolation::Bilinear => self.bilinear(p),
        }
    }
}

/// Parameters of [`FieldGuidance`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FieldGuidanceParams {
    /// Finish when within `goal_radius` of this point; `None` = follow until the run ends.
    /// Default: none.
    pub goal: Option<[Real; 2]>,
    /// Goal radius, m. Default: 1.0.
    pub goal_radius: Real,
    /// Use this speed instead of the field's, m/s. Default: none.
    pub speed: Option<Real>,
}

impl Default for FieldGuidanceParams {
    fn default() -> Self {
        Self {
            goal: None,
            goal_radius: 1.0,
            speed: None,
        }
    }
}

/// Follows a [`HeadingField`]: at each step the heading and speed of the field at the
/// measured position. Where the field has no command the thrusters idle.
#[derive(Clone, Debug)]
pub struct FieldGuidance<F> {
    field: F,
    params: FieldGuidanceParams,
}

impl<F: HeadingField> FieldGuidance<F> {
    /// Guidance following `field`.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-positive goal radius or non-finite goal or
    /// speed.
    pub fn new(field: F, params: FieldGuidanceParams) -> Result<Self, SimError> {
        positive("field.goal_radius", params.goal_radius)?;
        if let Some(g) = params.goal {
            crate::error::finite("field.goal[0]", g[0])?;
            crate::error::finite("field.goal[1]", g[1])?;
        }
        if let Some(s) = params.speed {
            crate::error::finite("field.speed", s)?;
        }
        Ok(Self { field, params })
    }

    /// The field.
    pub fn field(&self) -> &F {
        &self.field
    }

    /// The field, mutable (to update cells after a detection without rebuilding).
    pub fn field_mut(&mut self) -> &mut F {
        &mut self.field
    }
}

impl<F: HeadingField> Guidance for FieldGuidance<F> {
    fn name(&self) -> &str {
        "field"
    }

    fn update(&mut self, input: &GuidanceInput, events: &mut Vec<EventKind>) -> Setpoint {
        if let Some([gx, gy]) = self.params.goal
            && (Point::new(gx, gy) - input.position).norm() <= self.params.goal_radius
        {
            events.push(EventKind::WaypointReached {
                index: 0,
                x: gx,
                y: gy,
            });
            return Setpoint::Finished;
        }
        match self.field.desired(input.position) {
            Some(s) => Setpoint::HeadingSpeed {
                yaw: wrap_angle(s.yaw),
                speed: self.params.speed.unwrap_or(s.speed),
            },
            None => Setpoint::Idle,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn nearest_and_bilinear_lookup() {
        let geo = GridGeometry::new(Point::new(-0.5, -0.5), 1.0, 2, 1).unwrap();
        let m = HeadingSpeedMatrix::from_matrices(geo, &[0.0, FRAC_PI_2], &[1.0, 2.0]).unwrap();
        assert_eq!(m.desired(Point::new(0.4, 0.0)).unwrap().yaw, 0.0);
        assert_eq!(m.desired(Point::new(0.6, 0.0)).unwrap().yaw, FRAC_PI_2);
        assert!(m.desired(Point::new(2.0, 0.0)).is_none());
        let b = m.with_interpolation(FieldInterpolation::Bilinear);
        let s = b.desired(Point::new(0.5, 0.0)).unwrap();
        assert!((s.yaw - FRAC_PI_2 / 2.0).abs() < 1e-12);
        assert!((s.speed - 1.5).abs() < 1e-12);
        assert!(HeadingSpeedMatrix::from_matrices(geo, &[0.0], &[1.0]).is_err());
        assert!(HeadingSpeedMatrix::from_matrices(geo, &[0.0, Real::NAN], &[1.0, 1.0]).is_err());
    }
}
