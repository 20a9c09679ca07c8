//! Planning a route leg by leg with the autonomy's planner.
//!
//! Every planner is built by the registry and called through [`planners::Planner::plan`]
//! with the same [`Problem`]: the planning grid (the configuration space), and the
//! footprint grid for planners that measure clearance (the hybrid PFM/A*'s repulsion, eq
//! 3.6, acts on `d_o`, the distance between the hull and the obstacle, section 3.2.1:
//! repelling from the buffered grid would count the buffer twice, and in the UNH tank of
//! Case Study I that band is wider than the passage between the obstacle and the wall).

use super::setup::Flyer;
use crate::PerformError;
use grid::{OccupancyGrid, Point, Real};
use planners::{PlanError, Planner, Problem};

/// How far (in cells) a vehicle inside an obstacle's buffer looks for a free cell to plan
/// from.
const NEAREST_FREE_RINGS: u32 = 50;

/// Removes consecutive points closer than a nanometre.
pub(crate) fn dedup(path: &mut Vec<Point>) {
    path.dedup_by(|a, b| (*a - *b).norm() < 1e-9);
}

impl Flyer<'_> {
    /// Plans from `from` through `via` on the current planning grid; a scripted autonomy
    /// flies straight between the points.
    ///
    /// # Errors
    /// [`PerformError::Plan`] when a leg has no path; [`PerformError::Registry`].
    pub fn plan_route(
        &mut self,
        from: Point,
        via: &[Point],
        tolerance: Real,
    ) -> Result<Vec<Point>, PerformError> {
        let mut path = vec![from];
        let mut at = from;
        for &goal in via {
            let leg = match self.leg_planner()? {
                None => vec![at, goal],
                Some(p) => plan_leg(
                    p.as_ref(),
                    &self.limits,
                    &self.grids.plan,
                    &self.grids.footprint,
                    at,
                    goal,
                    tolerance,
                )?,
            };
            path.extend(leg.into_iter().skip(1));
            at = *path.last().expect("cannot fail: the path has its start");
        }
        dedup(&mut path);
        Ok(path)
    }
}

/// One leg from `from` to `goal`, planned from where the vehicle is. A planner that refuses
/// a blocked start (the vehicle detected an obstacle late, or drifted into a buffer zone)
/// plans again from the nearest free cell; planners that handle such starts themselves
/// (the hybrid descends from the footprint) keep `from`. The path begins at `from` and
/// ends at `goal`.
fn plan_leg(
    planner: &dyn Planner,
    limits: &grid::Limits,
    grid: &OccupancyGrid,
    footprint: &OccupancyGrid,
    from: Point,
    goal: Point,
    tolerance: Real,
) -> Result<Vec<Point>, PerformError> {
    let tolerance = tolerance.min(0.5 * grid.geometry().resolution());
    let problem = |start: Point| {
        Problem::new(grid, start, goal)
            .with_footprint(footprint)
            .with_goal_tolerance(tolerance)
            .with_limits(*limits)
    };
    let failed = |source| PerformError::Plan {
        context: format!(
            "planner {}: ({:.2}, {:.2}) -> ({:.2}, {:.2})",
            planner.name(),
            from.x,
            from.y,
            goal.x,
            goal.y
        ),
        source,
    };
    let plan = match planner.plan(&problem(from)) {
        Err(PlanError::StartBlocked { .. }) if !grid.point_free(from) => {
            let start = grid.nearest_free(from, NEAREST_FREE_RINGS).ok_or_else(|| {
                PerformError::InvalidValue {
                    name: "plan start".into(),
                    value: format!("({:.2}, {:.2})", from.x, from.y),
                    reason: "no free cell near the vehicle".into(),
                }
            })?;
            planner.plan(&problem(start)).map_err(failed)?
        }
        other => other.map_err(failed)?,
    };
    let mut path = Vec::with_capacity(plan.waypoints.len() + 2);
    path.push(from);
    path.extend(plan.waypoints);
    if (path[path.len() - 1] - goal).norm() > 1e-9 {
        path.push(goal);
    }
    dedup(&mut path);
    Ok(path)
}
