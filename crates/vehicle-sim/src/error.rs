//! The simulation error type (CSV log errors have their own type, [`crate::LogError`]).

use grid::Real;

/// Everything that can go wrong configuring or running a simulation.
///
/// Each variant names the offending value; messages are lowercase and say what to change.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A parameter is out of its valid range (negative mass, zero time step, ...). Change it
    /// to a value inside the range the message states.
    #[error("invalid {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter, e.g. "dynamic.mass".
        name: String,
        /// The rejected value, formatted.
        value: String,
        /// What the value must satisfy.
        reason: String,
    },
    /// A thrust command is NaN. Commands are saturated to [-1, 1]; NaN has no meaning, so
    /// the controller or guidance that produced it must be fixed.
    #[error("thrust command is not a number: port {port}, starboard {starboard}")]
    NonFiniteCommand {
        /// Port command as given.
        port: Real,
        /// Starboard command as given.
        starboard: Real,
    },
    /// Guidance returned a setpoint that is NaN or infinite.
    #[error("guidance {guidance:?} returned a non-finite setpoint at t = {t} s: {setpoint}")]
    NonFiniteSetpoint {
        /// Simulation time, seconds.
        t: Real,
        /// The guidance's name.
        guidance: String,
        /// The setpoint, formatted.
        setpoint: String,
    },
    /// The vehicle state is (or would become) NaN or infinite: a non-finite initial state or
    /// current. The state is left as it was before the step.
    #[error("vehicle state became non-finite ({what}); check the initial state and currents")]
    NonFiniteState {
        /// What was non-finite.
        what: String,
    },
    /// An obstacle could not be turned into an exact shape.
    #[error("obstacle {index}: {source}")]
    Obstacle {
        /// Index of the obstacle in the world.
        index: usize,
        /// The grid crate's complaint.
        #[source]
        source: grid::GridError,
    },
    /// A heading/speed matrix or gridded current whose data does not fit its grid.
    #[error("field data does not fit its grid: {reason}")]
    FieldMismatch {
        /// How they differ.
        reason: String,
    },
}

impl SimError {
    /// Shorthand for [`SimError::InvalidParameter`].
    pub(crate) fn invalid(name: &str, value: impl std::fmt::Display, reason: &str) -> Self {
        SimError::InvalidParameter {
            name: name.to_string(),
            value: value.to_string(),
            reason: reason.to_string(),
        }
    }
}

/// Checks `value` is finite and strictly positive.
pub(crate) fn positive(name: &str, value: Real) -> Result<(), SimError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SimError::invalid(
            name,
            value,
            "must be a positive finite number",
        ))
    }
}

/// Checks `value` is finite and not negative.
pub(crate) fn non_negative(name: &str, value: Real) -> Result<(), SimError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(SimError::invalid(
            name,
            value,
            "must be a finite number >= 0",
        ))
    }
}

/// Checks `value` is finite.
pub(crate) fn finite(name: &str, value: Real) -> Result<(), SimError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(SimError::invalid(name, value, "must be finite"))
    }
}

/// Checks `lo <= value <= hi` (and finite).
pub(crate) fn in_range(name: &str, value: Real, lo: Real, hi: Real) -> Result<(), SimError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(SimError::invalid(
            name,
            value,
            &format!("must lie in [{lo}, {hi}]"),
        ))
    }
}
