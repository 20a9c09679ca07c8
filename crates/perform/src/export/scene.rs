//! The geometry of one run in the world frame, gathered once for every export: where the
//! vehicle started, the task goals, and the obstacles known and unknown to the autonomy.

use crate::instance::Instance;
use crate::metrics::Detection;
use crate::result::RunResult;
use crate::{PerformError, Scenario};
use grid::{Obstacle, Point, Real};

/// Points on a circle's outline in exports.
pub const CIRCLE_POINTS: usize = 48;

/// A task's goal (the point it ends at).
#[derive(Clone, Debug, PartialEq)]
pub struct Goal {
    /// The task.
    pub task: String,
    /// The goal, m.
    pub point: Point,
}

/// The detections a search task was given (the autonomy's reported candidates).
#[derive(Clone, Debug, PartialEq)]
pub struct SearchDetections {
    /// The task.
    pub task: String,
    /// Its detections.
    pub detections: Vec<Detection>,
}

/// One run's world: the instance it flew, drawn again from its seed.
#[derive(Clone, Debug)]
pub struct RunScene {
    /// The start position, m.
    pub start: Point,
    /// Each task's goal, in mission order (tasks without one are left out).
    pub goals: Vec<Goal>,
    /// The obstacles known a priori: the map's shapes, then the scenario's known obstacles
    /// moved by their offsets. A raster map's obstacles are its occupied cells, not shapes,
    /// and are not listed.
    pub known: Vec<Obstacle>,
    /// The obstacles the vehicle had to detect, moved by their offsets.
    pub unknown: Vec<Obstacle>,
    /// Search tasks' given detections.
    pub searches: Vec<SearchDetections>,
}

impl RunScene {
    /// The world `run` flew: its instance drawn again with the run's `instance_seed` (the
    /// draw is deterministic, so it is the instance that was flown).
    ///
    /// # Errors
    /// As [`Instance::sample`] (it did not fail for the run, so it does not here).
    pub fn new(scenario: &Scenario, run: &RunResult) -> Result<RunScene, PerformError> {
        let instance = Instance::sample(scenario, run.instance_seed)?;
        let names = scenario.mission.tasks().iter().map(|t| t.name.clone());
        let mut goals = Vec::new();
        let mut searches = Vec::new();
        for (task, plan) in names.zip(&instance.tasks) {
            if let Some(point) = plan.flight.goal() {
                goals.push(Goal {
                    task: task.clone(),
                    point,
                });
            }
            if let Some(s) = plan.search.as_ref().filter(|s| !s.detections.is_empty()) {
                searches.push(SearchDetections {
                    task,
                    detections: s.detections.clone(),
                });
            }
        }
        let mut known: Vec<Obstacle> = scenario
            .map
            .as_ref()
            .map(|m| m.obstacles().to_vec())
            .unwrap_or_default();
        known.extend(instance.known);
        Ok(RunScene {
            start: instance.start,
            goals,
            known,
            unknown: instance.unknown,
            searches,
        })
    }
}

/// `o`'s outline as a closed ring, counter-clockwise (first vertex repeated at the end).
pub fn closed_ring(o: &Obstacle) -> Vec<Point> {
    let mut ring = o.outline(CIRCLE_POINTS);
    let area2: Real = ring
        .iter()
        .zip(ring.iter().cycle().skip(1))
        .map(|(a, b)| a.x * b.y - b.x * a.y)
        .sum();
    if area2 < 0.0 {
        ring.reverse();
    }
    if let Some(first) = ring.first().copied() {
        ring.push(first);
    }
    ring
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rings_are_closed_and_counter_clockwise() {
        // Given clockwise: (0,0) (0,1) (1,1) (1,0); shoelace area -1, so reversed.
        let cw = Obstacle::Polygon {
            points: vec![[0.0, 0.0], [0.0, 1.0], [1.0, 1.0], [1.0, 0.0]],
        };
        let ring = closed_ring(&cw);
        let expected = [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0], [1.0, 0.0]];
        let got: Vec<[Real; 2]> = ring.iter().map(|p| [p.x, p.y]).collect();
        assert_eq!(got, expected);
        // A rectangle's outline is counter-clockwise already and kept as it is.
        let r = Obstacle::Rectangle {
            min: [0.0, 0.0],
            max: [2.0, 1.0],
        };
        let got: Vec<[Real; 2]> = closed_ring(&r).iter().map(|p| [p.x, p.y]).collect();
        assert_eq!(
            got,
            [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0], [0.0, 0.0]]
        );
        let c = Obstacle::Circle {
            center: [0.0, 0.0],
            radius: 1.0,
        };
        assert_eq!(closed_ring(&c).len(), CIRCLE_POINTS + 1);
    }
}
