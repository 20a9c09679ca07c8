//! The vehicle's true state and its body frame.

use crate::error::SimError;
use grid::{Point, Real, Vector, wrap_angle};
use serde::{Deserialize, Serialize};

/// The vehicle's true state.
///
/// # Body frame
///
/// x forward, y to port (left), z up; yaw rate positive counter-clockwise, as in the world
/// frame of the [`grid`] crate. The port thruster sits at `y = +arm`, the starboard thruster
/// at `y = -arm`, so more starboard thrust turns the vehicle to port (counter-clockwise).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct VehicleState {
    /// East position, m.
    pub x: Real,
    /// North position, m.
    pub y: Real,
    /// Heading (yaw), radians counter-clockwise from east, in (-pi, pi].
    pub yaw: Real,
    /// Surge speed through the water, m/s (body x, forward).
    pub surge: Real,
    /// Sway speed through the water, m/s (body y, to port). Zero unless sway is enabled.
    pub sway: Real,
    /// Yaw rate, rad/s, counter-clockwise positive.
    pub yaw_rate: Real,
    /// Actual (lagged) normalised port thrust.
    pub thrust_port: Real,
    /// Actual (lagged) normalised starboard thrust.
    pub thrust_starboard: Real,
}

impl VehicleState {
    /// At rest at `(x, y)` heading `yaw`.
    pub fn at_rest(x: Real, y: Real, yaw: Real) -> Self {
        Self {
            x,
            y,
            yaw: wrap_angle(yaw),
            ..Self::default()
        }
    }

    /// Position in the world frame.
    pub fn position(&self) -> Point {
        Point::new(self.x, self.y)
    }

    /// Velocity through the water in world axes, m/s.
    pub fn water_velocity(&self) -> Vector {
        let (s, c) = self.yaw.sin_cos();
        Vector::new(
            self.surge * c - self.sway * s,
            self.surge * s + self.sway * c,
        )
    }

    /// Whether every field is finite.
    pub fn is_finite(&self) -> bool {
        [
            self.x,
            self.y,
            self.yaw,
            self.surge,
            self.sway,
            self.yaw_rate,
            self.thrust_port,
            self.thrust_starboard,
        ]
        .iter()
        .all(|v| v.is_finite())
    }

    pub(super) fn check(&self) -> Result<(), SimError> {
        if self.is_finite() {
            Ok(())
        } else {
            Err(SimError::NonFiniteState {
                what: format!("{self:?}"),
            })
        }
    }
}
