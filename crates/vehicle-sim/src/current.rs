//! Water currents that drift the vehicle.

use crate::error::{SimError, finite};
use grid::{GridGeometry, Point, Real, Vector};
use serde::{Deserialize, Serialize};

/// A current field in the world frame, m/s (x east, y north).
///
/// The vehicle's velocity through the water comes from its model; the current adds to it, so
/// the velocity over ground is `R(yaw) [surge, sway] + current(x, y)` (the usual irrotational
/// current assumption, Fossen 2021 section 10.3).
///
/// In TOML: `{ kind = "uniform", velocity = [0.1, 0.0] }` or a gridded field
/// `{ kind = "gridded", origin = [0, 0], resolution = 10, width = 2, height = 1,
/// velocities = [[0.1, 0], [0.2, 0]] }`.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Current {
    /// Still water.
    #[default]
    None,
    /// The same current everywhere.
    Uniform {
        /// Velocity `[east, north]`, m/s.
        velocity: [Real; 2],
    },
    /// A current given at cell centres and interpolated bilinearly between them (clamped to
    /// the nearest edge value outside the grid).
    Gridded(GriddedCurrent),
}

impl Current {
    /// A uniform current of `speed` m/s flowing *towards* yaw `direction` (radians CCW from
    /// east). Oceanographic convention: a current "setting east" flows towards the east.
    pub fn uniform_towards(direction: Real, speed: Real) -> Self {
        Current::Uniform {
            velocity: [speed * direction.cos(), speed * direction.sin()],
        }
    }

    /// The current at `p`, m/s.
    #[inline]
    pub fn velocity_at(&self, p: Point) -> Vector {
        match self {
            Current::None => Vector::zeros(),
            Current::Uniform { velocity } => Vector::new(velocity[0], velocity[1]),
            Current::Gridded(g) => g.velocity_at(p),
        }
    }

    /// Whether the current depends on position (so the integrator must sample it at each
    /// stage).
    pub fn is_uniform(&self) -> bool {
        !matches!(self, Current::Gridded(_))
    }

    /// Checks every number is finite and a gridded field fits its grid.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] or [`SimError::FieldMismatch`].
    pub fn validate(&self) -> Result<(), SimError> {
        match self {
            Current::None => Ok(()),
            Current::Uniform { velocity } => {
                finite("current.velocity[0]", velocity[0])?;
                finite("current.velocity[1]", velocity[1])
            }
            Current::Gridded(g) => g.validate(),
        }
    }
}

/// A current sampled at the centres of a grid's cells.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "GriddedCurrentRaw", into = "GriddedCurrentRaw")]
pub struct GriddedCurrent {
    geometry: GridGeometry,
    velocities: Vec<Vector>,
}

impl GriddedCurrent {
    /// A field with one velocity `[east, north]` (m/s) per cell, row-major from the
    /// south-west cell (the grid crate's order).
    ///
    /// # Errors
    /// [`SimError::FieldMismatch`] when the count differs from the number of cells,
    /// [`SimError::InvalidParameter`] for a non-finite velocity.
    pub fn new(geometry: GridGeometry, velocities: Vec<[Real; 2]>) -> Result<Self, SimError> {
        let g = Self {
            geometry,
            velocities: velocities.iter().map(|v| Vector::new(v[0], v[1])).collect(),
        };
        g.validate()?;
        Ok(g)
    }

    fn validate(&self) -> Result<(), SimError> {
        if self.velocities.len() != self.geometry.len() {
            return Err(SimError::FieldMismatch {
                reason: format!(
                    "gridded current has {} velocities for {} cells",
                    self.velocities.len(),
                    self.geometry.len()
                ),
            });
        }
        for (i, v) in self.velocities.iter().enumerate() {
            if !(v.x.is_finite() && v.y.is_finite()) {
                return Err(SimError::invalid(
                    &format!("current.velocities[{i}]"),
                    format!("[{}, {}]", v.x, v.y),
                    "must be finite",
                ));
            }
        }
        Ok(())
    }

    /// The grid the velocities are given on.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// Bilinear interpolation between the four surrounding cell centres.
    pub fn velocity_at(&self, p: Point) -> Vector {
        let g = &self.geometry;
        let (w, h) = (g.width() as usize, g.height() as usize);
        let r = g.resolution();
        let o = g.origin();
        // Continuous cell coordinates of p relative to cell centres.
        let fx = ((p.x - o.x) / r - 0.5).clamp(0.0, (w - 1) as Real);
        let fy = ((p.y - o.y) / r - 0.5).clamp(0.0, (h - 1) as Real);
        if !(fx.is_finite() && fy.is_finite()) {
            return Vector::zeros();
        }
        let x0 = (fx.floor() as usize).min(w - 1);
        let y0 = (fy.floor() as usize).min(h - 1);
        let x1 = (x0 + 1).min(w - 1);
        let y1 = (y0 + 1).min(h - 1);
        let (ax, ay) = (fx - x0 as Real, fy - y0 as Real);
        let at = |x: usize, y: usize| self.velocities[y * w + x];
        let south = at(x0, y0) * (1.0 - ax) + at(x1, y0) * ax;
        let north = at(x0, y1) * (1.0 - ax) + at(x1, y1) * ax;
        south * (1.0 - ay) + north * ay
    }
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct GriddedCurrentRaw {
    origin: [Real; 2],
    resolution: Real,
    width: u32,
    height: u32,
    velocities: Vec<[Real; 2]>,
}

impl TryFrom<GriddedCurrentRaw> for GriddedCurrent {
    type Error = String;
    fn try_from(raw: GriddedCurrentRaw) -> Result<Self, String> {
        let geometry = GridGeometry::new(
            Point::new(raw.origin[0], raw.origin[1]),
            raw.resolution,
            raw.width,
            raw.height,
        )
        .map_err(|e| e.to_string())?;
        GriddedCurrent::new(geometry, raw.velocities).map_err(|e| e.to_string())
    }
}

impl From<GriddedCurrent> for GriddedCurrentRaw {
    fn from(g: GriddedCurrent) -> Self {
        let o = g.geometry.origin();
        Self {
            origin: [o.x, o.y],
            resolution: g.geometry.resolution(),
            width: g.geometry.width(),
            height: g.geometry.height(),
            velocities: g.velocities.iter().map(|v| [v.x, v.y]).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bilinear_between_centres_and_clamped_outside() {
        let geo = GridGeometry::new(Point::origin(), 10.0, 2, 1).unwrap();
        let c = GriddedCurrent::new(geo, vec![[0.0, 0.0], [1.0, 0.5]]).unwrap();
        // Centres at x = 5 and x = 15; halfway is x = 10.
        let v = c.velocity_at(Point::new(10.0, 5.0));
        assert!((v.x - 0.5).abs() < 1e-12 && (v.y - 0.25).abs() < 1e-12);
        assert_eq!(
            c.velocity_at(Point::new(-100.0, 5.0)),
            Vector::new(0.0, 0.0)
        );
        assert_eq!(
            c.velocity_at(Point::new(100.0, 50.0)),
            Vector::new(1.0, 0.5)
        );
        assert!(GriddedCurrent::new(geo, vec![[0.0, 0.0]]).is_err());
        let towards_north = Current::uniform_towards(std::f64::consts::FRAC_PI_2, 2.0);
        let v = towards_north.velocity_at(Point::origin());
        assert!(v.x.abs() < 1e-12 && (v.y - 2.0).abs() < 1e-12);
    }
}
