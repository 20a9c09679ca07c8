//! The potential field method (Khatib 1986; the dissertation's eqs 3.1-3.6) as a planner.

use super::layer::FieldLayer;
use super::layered::LayeredField;
use super::layers::{GoalAttraction, ObstacleRepulsion};
use super::streamline::StreamlineParams;
use crate::check::{check_endpoints, check_non_negative, check_positive, check_steps};
use crate::{Plan, PlanError, PlanStats, Planner, Problem, Trace};
use grid::{Point, Real};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Parameters of [`Pfm`]. Every field has a default; TOML and `name=value` use the field
/// names. Defaults are Table 3.1's U-shape and narrow-passage gains.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PfmParams {
    /// Attractive gain `alpha` (eqs 3.2, 3.5). Default 10 (Table 3.1).
    pub alpha: Real,
    /// Repulsive gain `beta` (eqs 3.3, 3.6). Default 1000 (Table 3.1).
    pub beta: Real,
    /// Range of influence `s` of the repulsion, metres. Default 5 (Table 3.1 gives none;
    /// the experiments of section 3.5 used 2 m with a 2 m sensor range).
    pub influence: Real,
    /// Descent step along the force direction, metres. Default 0.25.
    pub step_size: Real,
    /// Step budget. Default 20000.
    pub max_steps: u64,
    /// The goal counts as reached within this distance (and the path then ends at it),
    /// metres. Default 1.
    pub goal_radius: Real,
    /// The window, in steps, over which being stuck is judged. Default 400.
    pub stall_steps: u64,
    /// Stuck in a local minimum when a window of steps stays within this radius, oscillating
    /// when it stays within an eighth of its length; metres. Default 1.
    pub trap_radius: Real,
    /// Whether the map's outer edge repels like an obstacle. Default false.
    pub repel_boundary: bool,
    /// Record the sampled field in [`Plan::trace`] ([`Trace::Field`]) for drawing as
    /// arrows: one segment per cell from its centre, 0.8 cell long along the force
    /// direction. Default false; [`Planner::plan_traced`] records it regardless.
    pub record_explored: bool,
}

impl Default for PfmParams {
    fn default() -> Self {
        Self {
            alpha: 10.0,
            beta: 1000.0,
            influence: 5.0,
            step_size: 0.25,
            max_steps: 20_000,
            goal_radius: 1.0,
            stall_steps: 400,
            trap_radius: 1.0,
            repel_boundary: false,
            record_explored: false,
        }
    }
}

impl PfmParams {
    /// Checks every field's range.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), PlanError> {
        check_non_negative("alpha", self.alpha)?;
        check_non_negative("beta", self.beta)?;
        check_positive("influence", self.influence)?;
        check_positive("step_size", self.step_size)?;
        check_steps("max_steps", self.max_steps)?;
        check_non_negative("goal_radius", self.goal_radius)?;
        check_steps("stall_steps", self.stall_steps)?;
        check_non_negative("trap_radius", self.trap_radius)?;
        Ok(())
    }

    /// The streamline settings, with the goal radius raised to `goal_tolerance`.
    pub fn streamline(&self, goal_tolerance: Real) -> StreamlineParams {
        StreamlineParams {
            step: self.step_size,
            max_steps: self.max_steps as usize,
            goal_radius: self.goal_radius.max(goal_tolerance),
            stall_steps: self.stall_steps as usize,
            trap_radius: self.trap_radius,
        }
    }
}

/// The field as drawing segments: per cell, from its centre 0.8 cell along the force.
pub(crate) fn field_segments(field: &LayeredField) -> Vec<[Point; 2]> {
    let g = field.geometry();
    let len = 0.8 * g.resolution();
    field
        .forces()
        .iter()
        .enumerate()
        .filter_map(|(i, f)| {
            let n = f.norm();
            (n > 0.0 && n.is_finite()).then(|| {
                let c = g.cell_center(g.cell(i));
                [c, c + *f * (len / n)]
            })
        })
        .collect()
}

/// Follows `field` from the problem's start and turns the outcome into a plan or error.
pub(crate) fn descend(
    field: &LayeredField,
    problem: &Problem<'_>,
    params: &StreamlineParams,
    mut stats: PlanStats,
    record: bool,
    started: Instant,
) -> Result<Plan, PlanError> {
    let line = field.streamline(
        problem.start,
        problem.goal,
        params,
        problem.collision_checker(),
    );
    if let Some(e) = line.error(problem.goal, params.max_steps) {
        return Err(e);
    }
    stats.iterations += line.points.len() as u64 - 1;
    stats.wall_time = started.elapsed();
    let mut plan = Plan::from_waypoints(line.points, stats);
    if record {
        plan.trace = Some(Trace::Field(field_segments(field)));
    }
    Ok(plan)
}

/// The potential field method (Khatib 1986): attraction to the goal (eq 3.5) plus
/// repulsion from obstacles within the range of influence (eq 3.6), sampled per cell and
/// followed from the start in fixed steps along the force (section 3.1).
///
/// A classic failure mode is reported as such: trapped where attraction and repulsion
/// cancel (a U-shaped obstacle, the mouth of a narrow passage) is
/// [`PlanError::LocalMinimum`] with the point; bouncing without progress is
/// [`PlanError::Oscillation`]. See [`super::Hybrid`] for the dissertation's cure.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Pfm {
    params: PfmParams,
}

impl Pfm {
    /// A potential field planner with `params`.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an out-of-range parameter.
    pub fn new(params: PfmParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &PfmParams {
        &self.params
    }

    /// The layers for `problem`: goal attraction, then obstacle repulsion from its grid.
    ///
    /// # Errors
    /// As [`Planner::plan`] for bad inputs.
    pub fn layers(&self, problem: &Problem<'_>) -> Result<Vec<Box<dyn FieldLayer>>, PlanError> {
        let p = &self.params;
        Ok(vec![
            Box::new(GoalAttraction::new(problem.goal, p.alpha)?),
            Box::new(ObstacleRepulsion::new(
                problem.grid,
                p.beta,
                p.influence,
                p.repel_boundary,
            )?),
        ])
    }

    /// The sampled field for `problem`.
    ///
    /// # Errors
    /// As [`Planner::plan`] for bad inputs.
    pub fn field(&self, problem: &Problem<'_>) -> Result<LayeredField, PlanError> {
        problem.validate()?;
        Ok(LayeredField::new(problem.grid, self.layers(problem)?))
    }
}

impl Planner for Pfm {
    fn name(&self) -> &str {
        "pfm"
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        let started = Instant::now();
        check_endpoints(problem, problem.collision_checker())?;
        let field = self.field(problem)?;
        let stats = PlanStats {
            expansions: field.forces().len() as u64,
            ..PlanStats::default()
        };
        descend(
            &field,
            problem,
            &self.params.streamline(problem.goal_tolerance),
            stats,
            self.params.record_explored,
            started,
        )
    }

    fn plan_traced(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        let mut traced = self.clone();
        traced.params.record_explored = true;
        traced.plan(problem)
    }
}
