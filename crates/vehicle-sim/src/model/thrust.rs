//! Normalised thruster commands.

use crate::error::SimError;
use grid::Real;
use serde::{Deserialize, Serialize};

/// Normalised thruster commands, each in [-1, 1] (1 = full forward, -1 = full reverse).
///
/// Values outside [-1, 1] are saturated by the models; NaN is an error.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct ThrustCommand {
    /// Port (left) thruster.
    pub port: Real,
    /// Starboard (right) thruster.
    pub starboard: Real,
}

impl ThrustCommand {
    /// Both thrusters off.
    pub const ZERO: Self = Self {
        port: 0.0,
        starboard: 0.0,
    };

    /// A command `(port, starboard)`.
    pub const fn new(port: Real, starboard: Real) -> Self {
        Self { port, starboard }
    }

    /// Both thrusters at `thrust`.
    pub const fn both(thrust: Real) -> Self {
        Self::new(thrust, thrust)
    }

    /// The command clamped to [-1, 1] (infinities saturate).
    ///
    /// # Errors
    /// [`SimError::NonFiniteCommand`] if either value is NaN.
    pub fn saturated(self) -> Result<Self, SimError> {
        if self.port.is_nan() || self.starboard.is_nan() {
            return Err(SimError::NonFiniteCommand {
                port: self.port,
                starboard: self.starboard,
            });
        }
        Ok(Self::new(
            self.port.clamp(-1.0, 1.0),
            self.starboard.clamp(-1.0, 1.0),
        ))
    }
}
