//! What the loop tells the caller when detections change the map, and the hook that may
//! replace the guidance then.

use crate::guidance::{Guidance, GuidanceInput};
use grid::{Point, Real};
use serde::{Deserialize, Serialize};

/// Which sensor produced a detection.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorKind {
    /// The lidar.
    Lidar,
    /// An ultrasonic range finder.
    Ultrasonic,
}

/// A range return placed in the world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Detection {
    /// World position from the *measured* pose (eq. 3.11), m.
    pub position: Point,
    /// Measured range, m.
    pub range: Real,
    /// Bearing in the sensor frame, rad.
    pub bearing: Real,
    /// The obstacle that caused it (simulation truth).
    pub obstacle: usize,
    /// The sensor.
    pub sensor: SensorKind,
}

/// What the replan hook sees.
#[derive(Debug)]
#[non_exhaustive]
pub struct ReplanContext<'a, L> {
    /// Simulation time, s.
    pub t: Real,
    /// The measured navigation state.
    pub nav: &'a GuidanceInput,
    /// The detection layer after this scan's marks.
    pub layer: &'a L,
    /// Detections of this scan that changed the layer.
    pub new_marks: &'a [Point],
    /// Every detection of this scan.
    pub detections: &'a [Detection],
    /// Name of the guidance in charge.
    pub guidance: &'a str,
}

/// Called when detections change the layer (the section 3.5 experiment: detect, update the
/// map, replan, steer the new way). Return new guidance to replace the current one, or
/// `None` to keep it. Closures `FnMut(&ReplanContext<L>) -> Option<Box<dyn Guidance>>`
/// implement it.
pub trait ReplanHook<L> {
    /// Decide whether to replace the guidance.
    fn replan(&mut self, ctx: &ReplanContext<'_, L>) -> Option<Box<dyn Guidance>>;
}

impl<L, F> ReplanHook<L> for F
where
    F: FnMut(&ReplanContext<'_, L>) -> Option<Box<dyn Guidance>>,
{
    fn replan(&mut self, ctx: &ReplanContext<'_, L>) -> Option<Box<dyn Guidance>> {
        self(ctx)
    }
}

/// A hook that never replans.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoReplan;

impl<L> ReplanHook<L> for NoReplan {
    fn replan(&mut self, _: &ReplanContext<'_, L>) -> Option<Box<dyn Guidance>> {
        None
    }
}
