//! Run settings: time step, control and log periods, time limit, seed and launch state.

use crate::error::{SimError, finite, non_negative, positive};
use grid::Real;
use serde::{Deserialize, Serialize};

/// The vehicle's state at launch.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StartState {
    /// East, m. Default: 0.
    pub x: Real,
    /// North, m. Default: 0.
    pub y: Real,
    /// Heading, radians CCW from east. Default: 0.
    pub heading: Real,
    /// Surge speed, m/s. Default: 0.
    pub speed: Real,
}

/// Run settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimConfig {
    /// Physics step, s. Default: 0.01.
    pub dt: Real,
    /// Guidance, autopilot and sensor period, s; a whole multiple of `dt`. Default: 0.1.
    pub control_period: Real,
    /// Log period, s; a whole multiple of `dt`. Default: 0.1.
    pub log_period: Real,
    /// The run stops at this time, s. Default: 600.
    pub max_time: Real,
    /// Seed of every noise source. Default: 0.
    pub seed: u64,
    /// Launch state. Default: at rest at the origin heading east.
    pub start: StartState,
    /// Stop the run at the first collision. Default: false.
    pub end_on_collision: bool,
    /// Stop the run when guidance finishes. Default: true (false keeps drifting to
    /// `max_time`).
    pub stop_when_finished: bool,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt: 0.01,
            control_period: 0.1,
            log_period: 0.1,
            max_time: 600.0,
            seed: 0,
            start: StartState::default(),
            end_on_collision: false,
            stop_when_finished: true,
        }
    }
}

/// Steps per period, if `period` is a whole multiple of `dt`.
pub(crate) fn multiple(name: &str, period: Real, dt: Real) -> Result<u64, SimError> {
    positive(name, period)?;
    let k = (period / dt).round();
    if k < 1.0 || ((k * dt) - period).abs() > 1e-9 * period.max(1.0) {
        return Err(SimError::invalid(
            name,
            period,
            &format!("must be a whole multiple of dt = {dt}"),
        ));
    }
    Ok(k as u64)
}

impl SimConfig {
    /// Checks the steps and times.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`].
    pub fn validate(&self) -> Result<(), SimError> {
        positive("sim.dt", self.dt)?;
        multiple("sim.control_period", self.control_period, self.dt)?;
        multiple("sim.log_period", self.log_period, self.dt)?;
        non_negative("sim.max_time", self.max_time)?;
        if self.max_time / self.dt > 1e10 {
            return Err(SimError::invalid(
                "sim.max_time",
                self.max_time,
                "needs more than 1e10 steps; raise dt",
            ));
        }
        finite("sim.start.x", self.start.x)?;
        finite("sim.start.y", self.start.y)?;
        finite("sim.start.heading", self.start.heading)?;
        finite("sim.start.speed", self.start.speed)
    }
}
