//! Mission events and injected faults.

use crate::error::{SimError, finite, non_negative};
use grid::Real;
use serde::{Deserialize, Serialize};

/// One of the two thrusters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Thruster {
    /// Port (left).
    Port,
    /// Starboard (right).
    Starboard,
}

/// Something that happened during a run, at time `t`.
///
/// Events are what the dissertation's missions are decomposed by (launch, arrival at a
/// region, obstacle detected, battery warning, system fault, arrival at the recovery point;
/// sections 8.3 and 8.4). Each is stamped with the simulation time. In the CSV log they are
/// written as JSON objects (`{"t":12.5,"kind":"waypoint_reached","index":2,...}`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Event {
    /// Simulation time, s.
    pub t: Real,
    /// What happened.
    #[serde(flatten)]
    pub kind: EventKind,
}

/// The kinds of [`Event`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum EventKind {
    /// The run started.
    Launch,
    /// Guidance reached waypoint `index` of its list (measured position within the circle
    /// of acceptance, or past the end of a track line).
    WaypointReached {
        /// Index in the guidance's waypoint list.
        index: usize,
        /// The waypoint, m.
        x: Real,
        /// The waypoint, m.
        y: Real,
    },
    /// A sensor first saw obstacle `obstacle` of the world that was not known a priori.
    ObstacleDetected {
        /// Index of the obstacle in the world.
        obstacle: usize,
        /// Where the detection was placed in the world frame (from the measured pose), m.
        x: Real,
        /// Where the detection was placed in the world frame, m.
        y: Real,
        /// Measured range, m.
        range: Real,
    },
    /// Detections changed the detection layer (newly marked cells).
    MapUpdated {
        /// How many detections changed the layer in this scan.
        changes: usize,
    },
    /// The replan hook replaced the guidance.
    Replanned {
        /// Name of the new guidance.
        guidance: String,
    },
    /// Remaining charge fell to the warning threshold.
    BatteryWarning {
        /// Remaining charge, fraction of capacity.
        remaining: Real,
    },
    /// The battery is empty; the thrusters stop.
    BatteryEmpty,
    /// Guidance reported its task complete.
    Arrival {
        /// True position, m.
        x: Real,
        /// True position, m.
        y: Real,
    },
    /// The vehicle's footprint touched obstacle `obstacle`.
    Collision {
        /// Index of the obstacle in the world.
        obstacle: usize,
    },
    /// An injected fault became active.
    FaultStarted {
        /// The fault.
        fault: FaultKind,
    },
    /// An injected fault with a duration ended.
    FaultEnded {
        /// The fault.
        fault: FaultKind,
    },
    /// The run reached its time limit.
    TimeLimit,
}

impl EventKind {
    /// The event's tag as written in logs, e.g. `"waypoint_reached"`.
    pub fn tag(&self) -> &'static str {
        match self {
            EventKind::Launch => "launch",
            EventKind::WaypointReached { .. } => "waypoint_reached",
            EventKind::ObstacleDetected { .. } => "obstacle_detected",
            EventKind::MapUpdated { .. } => "map_updated",
            EventKind::Replanned { .. } => "replanned",
            EventKind::BatteryWarning { .. } => "battery_warning",
            EventKind::BatteryEmpty => "battery_empty",
            EventKind::Arrival { .. } => "arrival",
            EventKind::Collision { .. } => "collision",
            EventKind::FaultStarted { .. } => "fault_started",
            EventKind::FaultEnded { .. } => "fault_ended",
            EventKind::TimeLimit => "time_limit",
        }
    }
}

/// A fault to inject, for reliability tests of the autonomy under evaluation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum FaultKind {
    /// A thruster stops answering its command and holds `stuck_at` (0 = dead) instead; its
    /// lag still applies.
    ThrusterFailure {
        /// Which thruster.
        thruster: Thruster,
        /// Normalised thrust it delivers while failed, in [-1, 1].
        stuck_at: Real,
    },
    /// The positioning system stops updating: navigation holds the last fix and reports it
    /// invalid.
    PositioningDropout,
}

/// A fault starting at `at` seconds, for `duration` seconds or (if `None`) until the end.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultSpec {
    /// Start time, s.
    pub at: Real,
    /// Duration, s; `None` = permanent.
    #[serde(default)]
    pub duration: Option<Real>,
    /// The fault.
    pub fault: FaultKind,
}

impl FaultSpec {
    /// Checks the times and the stuck thrust.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`].
    pub fn validate(&self) -> Result<(), SimError> {
        non_negative("fault.at", self.at)?;
        if let Some(d) = self.duration {
            non_negative("fault.duration", d)?;
        }
        if let FaultKind::ThrusterFailure { stuck_at, .. } = self.fault {
            finite("fault.stuck_at", stuck_at)?;
            crate::error::in_range("fault.stuck_at", stuck_at, -1.0, 1.0)?;
        }
        Ok(())
    }

    /// Whether the fault is active at time `t`.
    pub fn active_at(&self, t: Real) -> bool {
        t >= self.at && self.duration.is_none_or(|d| t < self.at + d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn events_serialise_flat_with_tags() {
        let e = Event {
            t: 1.5,
            kind: EventKind::WaypointReached {
                index: 2,
                x: 3.0,
                y: 4.0,
            },
        };
        let json = serde_json::to_string(&e).unwrap();
        assert_eq!(
            json,
            r#"{"t":1.5,"kind":"waypoint_reached","index":2,"x":3.0,"y":4.0}"#
        );
        let back: Event = serde_json::from_str(&json).unwrap();
        assert_eq!(back, e);
        let f = Event {
            t: 0.0,
            kind: EventKind::FaultStarted {
                fault: FaultKind::ThrusterFailure {
                    thruster: Thruster::Port,
                    stuck_at: 0.0,
                },
            },
        };
        let back: Event = serde_json::from_str(&serde_json::to_string(&f).unwrap()).unwrap();
        assert_eq!(back, f);
        assert_eq!(f.kind.tag(), "fault_started");
    }

    #[test]
    fn fault_windows() {
        let f = FaultSpec {
            at: 10.0,
            duration: Some(5.0),
            fault: FaultKind::PositioningDropout,
        };
        assert!(!f.active_at(9.99) && f.active_at(10.0) && f.active_at(14.99));
        assert!(!f.active_at(15.0));
        assert!(FaultSpec { at: -1.0, ..f }.validate().is_err());
    }
}
