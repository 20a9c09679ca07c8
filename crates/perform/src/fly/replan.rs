//! Following a route and replanning it when detections block it.
//!
//! When the vehicle's lidar or ultrasonic returns mark new cells, they are inflated into
//! the planning grid (and grown by the footprint radius into the footprint grid); if the
//! rest of the path now crosses a blocked cell, the autonomy replans from where the vehicle
//! is through the via points it has not reached (unless its `replan = false`).

use super::setup::Flyer;
use crate::PerformError;
use grid::{Obstacle, OccupancyGrid, Point, Real};
use std::cell::Cell;
use std::rc::Rc;
use vehicle_sim::{
    EventKind, Guidance, GuidanceInput, GuidanceSequence, LineOfSight, LosParams, ReplanContext,
    ReplanHook, Setpoint, StationKeeping, StationKeepingParams,
};

/// Seconds to wait after a failed replan before trying again: detections keep arriving at
/// the sensor rate, and replanning on each would only fail the same way.
const REPLAN_RETRY: Real = 2.0;

/// The route a segment follows: the path through its via points, and a station to hold at
/// its end.
#[derive(Clone, Debug)]
pub(crate) struct Route {
    /// The points the route must pass, in order.
    pub via: Vec<Point>,
    /// The path flown, from the vehicle's position.
    pub path: Vec<Point>,
    /// Acceptance radius at each path point, m.
    pub acceptance_radius: Real,
    /// The station held at the end, if any.
    pub station: Option<(Point, StationKeepingParams)>,
}

/// Line-of-sight tracking of a path that reports how far along it the vehicle is.
struct RouteGuidance {
    los: LineOfSight,
    progress: Rc<Cell<usize>>,
}

impl Guidance for RouteGuidance {
    fn name(&self) -> &str {
        "route"
    }
    fn update(&mut self, input: &GuidanceInput, events: &mut Vec<EventKind>) -> Setpoint {
        let s = self.los.update(input, events);
        self.progress.set(self.los.target_index());
        s
    }
}

/// Guidance that is finished at once (an empty route).
struct Done;

impl Guidance for Done {
    fn name(&self) -> &str {
        "done"
    }
    fn update(&mut self, _: &GuidanceInput, _: &mut Vec<EventKind>) -> Setpoint {
        Setpoint::Finished
    }
}

/// The index in `path` of each via point (the first vertex at or after the previous one
/// within a micrometre of it).
fn via_indices(path: &[Point], via: &[Point]) -> Vec<usize> {
    let mut out = Vec::with_capacity(via.len());
    let mut from = 0;
    for v in via {
        let i = (from..path.len())
            .find(|&i| (path[i] - v).norm() < 1e-6)
            .unwrap_or(path.len() - 1);
        out.push(i);
        from = i;
    }
    out
}

/// Follows a [`Route`] and replans it around detections.
pub(crate) struct Replanner<'c, 'a> {
    flyer: &'c mut Flyer<'a>,
    route: Route,
    /// Index in `route.path` of each via point.
    via_index: Vec<usize>,
    progress: Rc<Cell<usize>>,
    /// Replans done.
    pub replans: usize,
    /// Warnings for the report.
    pub warnings: Vec<String>,
    /// Failed replans, and the time before which no new attempt is made.
    pub failures: usize,
    retry_after: Real,
}

impl<'c, 'a> Replanner<'c, 'a> {
    /// A replanner following `route`.
    pub fn new(flyer: &'c mut Flyer<'a>, route: Route) -> Self {
        Replanner {
            via_index: via_indices(&route.path, &route.via),
            flyer,
            route,
            progress: Rc::new(Cell::new(0)),
            replans: 0,
            warnings: Vec::new(),
            failures: 0,
            retry_after: Real::NEG_INFINITY,
        }
    }

    /// The guidance for the current path (and the station hold after it).
    ///
    /// # Errors
    /// [`PerformError::Simulation`] for a path or station the guidance rejects.
    pub fn guidance(&self) -> Result<Box<dyn Guidance>, PerformError> {
        let path = &self.route.path;
        let los = if path.len() >= 2 {
            let params = LosParams {
                acceptance_radius: self.route.acceptance_radius,
                ..self.flyer.los
            };
            Some(LineOfSight::new(path.clone(), params).map_err(|source| {
                PerformError::Simulation {
                    context: format!("the route of {} points", path.len()),
                    source,
                }
            })?)
        } else {
            None
        };
        self.progress.set(0);
        let route: Option<Box<dyn Guidance>> = los.map(|los| {
            Box::new(RouteGuidance {
                los,
                progress: Rc::clone(&self.progress),
            }) as Box<dyn Guidance>
        });
        match (&self.route.station, route) {
            (None, Some(r)) => Ok(r),
            (None, None) => Ok(Box::new(Done)),
            (Some((st, params)), r) => {
                let hold = StationKeeping::new(*st, *params).map_err(|source| {
                    PerformError::Simulation {
                        context: format!("the station ({}, {})", st.x, st.y),
                        source,
                    }
                })?;
                let mut parts: Vec<Box<dyn Guidance>> = Vec::new();
                parts.extend(r);
                parts.push(Box::new(hold));
                Ok(Box::new(GuidanceSequence::new(parts)))
            }
        }
    }

    /// Whether the rest of the path, from `here`, crosses a blocked cell.
    fn blocked_ahead(&self, here: Point) -> bool {
        let grid = &self.flyer.grids.plan;
        let path = &self.route.path;
        let target = self.progress.get().min(path.len().saturating_sub(1));
        !grid.segment_free(here, path[target])
            || path[target..]
                .windows(2)
                .any(|w| !grid.segment_free(w[0], w[1]))
    }

    /// The via points not yet reached.
    fn remaining(&self) -> Vec<Point> {
        let target = self
            .progress
            .get()
            .min(self.route.path.len().saturating_sub(1));
        self.route
            .via
            .iter()
            .zip(&self.via_index)
            .filter(|(_, i)| **i >= target)
            .map(|(p, _)| *p)
            .collect()
    }
}

impl ReplanHook<OccupancyGrid> for Replanner<'_, '_> {
    fn replan(&mut self, rc: &ReplanContext<'_, OccupancyGrid>) -> Option<Box<dyn Guidance>> {
        let marks: Vec<Obstacle> = rc
            .new_marks
            .iter()
            .map(|p| Obstacle::Circle {
                center: [p.x, p.y],
                radius: 1e-3,
            })
            .collect();
        let changed = self.flyer.grids.mark(&marks);
        let enabled = self.flyer.autonomy.replan && self.flyer.planner.is_some();
        if !enabled || changed == 0 {
            return None;
        }
        let here = rc.nav.position;
        if !self.blocked_ahead(here) || rc.t < self.retry_after {
            return None;
        }
        let remaining = self.remaining();
        if remaining.is_empty() {
            return None;
        }
        let tolerance = self.route.acceptance_radius;
        match self.flyer.plan_route(here, &remaining, tolerance) {
            Ok(path) => {
                self.via_index = via_indices(&path, &remaining);
                self.route.via = remaining;
                self.route.path = path;
                self.replans += 1;
                match self.guidance() {
                    Ok(g) => Some(g),
                    Err(e) => {
                        self.warnings.push(format!(
                            "t = {:.1} s: {}",
                            rc.t,
                            crate::error::chain(&e)
                        ));
                        None
                    }
                }
            }
            Err(e) => {
                self.failures += 1;
                self.retry_after = rc.t + REPLAN_RETRY;
                if self.failures == 1 {
                    self.warnings.push(format!(
                        "t = {:.1} s: replanning failed: {}",
                        rc.t,
                        crate::error::chain(&e)
                    ));
                }
                None
            }
        }
    }
}
