//! The events a run raises, to which a mission's transitions react (`on = ...`).

use serde::{Deserialize, Serialize};
use std::fmt;

/// An event raised while a run flies a task; a transition with `on = "<event>"` fires on it.
///
/// `Launch` is the start of the mission (the transitions out of `start`); the others end
/// a task's segment.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RunEvent {
    /// The mission starts: the transition out of `start`.
    Launch,
    /// The task's guidance finished (or, for a task not flown, it was reached).
    TaskComplete,
    /// The battery fell below its warning level.
    BatteryWarning,
    /// A sensor detected an obstacle.
    ObstacleDetected,
    /// A fault began (a thruster failure, a positioning dropout).
    Fault,
    /// The task's or the mission's time limit passed.
    Timeout,
}

impl RunEvent {
    /// The events a transition may name in `on`, in documentation order.
    pub const TRIGGERS: [RunEvent; 5] = [
        RunEvent::TaskComplete,
        RunEvent::BatteryWarning,
        RunEvent::ObstacleDetected,
        RunEvent::Fault,
        RunEvent::Timeout,
    ];

    /// The name scenarios use, e.g. `battery-warning`.
    pub fn name(self) -> &'static str {
        match self {
            RunEvent::Launch => "launch",
            RunEvent::TaskComplete => "task-complete",
            RunEvent::BatteryWarning => "battery-warning",
            RunEvent::ObstacleDetected => "obstacle-detected",
            RunEvent::Fault => "fault",
            RunEvent::Timeout => "timeout",
        }
    }

    /// The trigger event called `name` (one of [`RunEvent::TRIGGERS`]).
    ///
    /// ```
    /// use perform::RunEvent;
    /// assert_eq!(RunEvent::from_trigger_name("fault"), Some(RunEvent::Fault));
    /// assert_eq!(RunEvent::from_trigger_name("launch"), None); // not a transition's `on`
    /// ```
    pub fn from_trigger_name(name: &str) -> Option<RunEvent> {
        RunEvent::TRIGGERS.into_iter().find(|e| e.name() == name)
    }
}

impl fmt::Display for RunEvent {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
