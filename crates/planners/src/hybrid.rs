//! The hybrid PFM/A* planner of the dissertation (section 3.2.1, eq 3.7): the potential
//! field method's layers plus a layer attracting every cell to the A* path.

use crate::field::{FieldLayer, GoalAttraction, LayeredField, ObstacleRepulsion, PathAttraction};
use crate::graph::{AStar, AStarParams};
use crate::pfm::{PfmParams, check_gain, check_steps, descend};
use crate::sampling::{check_endpoints, check_positive, checker_of};
use crate::{Plan, PlanError, PlanStats, Planner, Problem};
use grid::Real;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Parameters of [`Hybrid`]. Every field has a default; TOML and `name=value` use the
/// field names. Defaults are Table 3.1's U-shape and narrow-passage gains.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HybridParams {
    /// Attractive gain `alpha` (eq 3.5). Default 10 (Table 3.1).
    pub alpha: Real,
    /// Repulsive gain `beta` (eq 3.6). Default 1000 (Table 3.1).
    pub beta: Real,
    /// A*-path gain `k_A` (eq 3.7). Default 600 (Table 3.1).
    pub k_a: Real,
    /// Range of influence `s` of the repulsion, metres. Default 5.
    pub influence: Real,
    /// A*'s connection distance (Table 2.1's parameter), metres; 0 (the default) means
    /// plain 8-connected moves.
    pub astar_connection_distance: Real,
    /// The A* path is resampled to waypoints at most this far apart, metres. Default 1 (one
    /// per 1 m cell, as the dissertation's A* produced).
    pub waypoint_spacing: Real,
    /// Descent step along the force direction, metres. Default 0.25.
    pub step_size: Real,
    /// Step budget. Default 20000.
    pub max_steps: u64,
    /// The goal counts as reached within this distance, metres. Default 1.
    pub goal_radius: Real,
    /// The window, in steps, over which being stuck is judged. Default 400.
    pub stall_steps: u64,
    /// Stuck in a local minimum when a window of steps stays within this radius, oscillating
    /// when it stays within an eighth of its length; metres. Default 1.
    pub trap_radius: Real,
    /// Whether the map's outer edge repels like an obstacle. Default false.
    pub repel_boundary: bool,
    /// Record the sampled field in [`Plan::explored`] as one segment per cell (centre, 0.8
    /// cell along the force) for drawing as arrows. Default false.
    pub record_explored: bool,
}

impl Default for HybridParams {
    fn default() -> Self {
        let pfm = PfmParams::default();
        Self {
            alpha: pfm.alpha,
            beta: pfm.beta,
            k_a: 600.0,
            influence: pfm.influence,
            astar_connection_distance: 0.0,
            waypoint_spacing: 1.0,
            step_size: pfm.step_size,
            max_steps: pfm.max_steps,
            goal_radius: pfm.goal_radius,
            stall_steps: pfm.stall_steps,
            trap_radius: pfm.trap_radius,
            repel_boundary: pfm.repel_boundary,
            record_explored: false,
        }
    }
}

impl HybridParams {
    /// Checks every field's range.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), PlanError> {
        self.pfm().validate()?;
        check_gain("k_a", self.k_a)?;
        check_gain("astar_connection_distance", self.astar_connection_distance)?;
        check_positive("waypoint_spacing", self.waypoint_spacing)?;
        check_steps("max_steps", self.max_steps)?;
        Ok(())
    }

    /// The potential-field part of these parameters.
    pub fn pfm(&self) -> PfmParams {
        PfmParams {
            alpha: self.alpha,
            beta: self.beta,
            influence: self.influence,
            step_size: self.step_size,
            max_steps: self.max_steps,
            goal_radius: self.goal_radius,
            stall_steps: self.stall_steps,
            trap_radius: self.trap_radius,
            repel_boundary: self.repel_boundary,
            record_explored: self.record_explored,
        }
    }
}

/// The hybrid planner's field and the A* plan it was built around.
#[derive(Debug)]
pub struct HybridField {
    /// Goal attraction, obstacle repulsion and A*-path attraction, sampled per cell.
    pub field: LayeredField,
    /// The A* plan the path layer attracts to.
    pub astar: Plan,
}

/// The hybrid PFM/A* planner (section 3.2.1): A* plans a path on the grid first; a layer
/// pulls every cell towards the waypoint after its nearest one on that path (eq 3.7, gain
/// `k_a`); summed with the potential field method's goal attraction and obstacle repulsion
/// it gives a field without the U-shape and narrow-passage local minima, whose descent from
/// the start is the plan. The field is also the vehicle's heading matrix
/// ([`LayeredField::heading_matrix`]) and updates in real time when obstacles are detected
/// ([`LayeredField::add_obstacles`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Hybrid {
    params: HybridParams,
}

impl Hybrid {
    /// A hybrid planner with `params`.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an out-of-range parameter.
    pub fn new(params: HybridParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &HybridParams {
        &self.params
    }

    /// Plans A* on the problem's grid and builds the layered field around its path.
    ///
    /// # Errors
    /// A*'s errors (start or goal blocked, no path) and bad inputs.
    pub fn build(&self, problem: &Problem<'_>) -> Result<HybridField, PlanError> {
        let p = &self.params;
        let astar = AStar::new(AStarParams {
            connection_distance: p.astar_connection_distance,
            ..AStarParams::default()
        })?;
        let grid_problem = Problem {
            checker: None,
            goal_tolerance: 0.0,
            ..*problem
        };
        let astar_plan = astar.plan(&grid_problem)?;
        let layers: Vec<Box<dyn FieldLayer>> = vec![
            Box::new(GoalAttraction::new(problem.goal, p.alpha)?),
            Box::new(ObstacleRepulsion::new(
                problem.grid,
                p.beta,
                p.influence,
                p.repel_boundary,
            )?),
            Box::new(PathAttraction::new(
                &astar_plan.waypoints,
                p.k_a,
                p.waypoint_spacing,
            )?),
        ];
        Ok(HybridField {
            field: LayeredField::new(problem.grid, layers),
            astar: astar_plan,
        })
    }
}

impl Planner for Hybrid {
    fn name(&self) -> &str {
        "hybrid"
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        let started = Instant::now();
        check_endpoints(problem, checker_of(problem))?;
        let built = self.build(problem)?;
        let stats = PlanStats {
            expansions: built.astar.stats.expansions + built.field.forces().len() as u64,
            ..PlanStats::default()
        };
        descend(
            &built.field,
            problem,
            &self.params.pfm().streamline(problem.goal_tolerance),
            stats,
            self.params.record_explored,
            started,
        )
    }
}

impl crate::registry::RegisteredPlanner for Hybrid {
    const NAME: &'static str = "hybrid";
    const SUMMARY: &'static str =
        "hybrid PFM/A*: goal, obstacle and A*-path layers summed (eq 3.7), descent";
    type Params = HybridParams;
    fn from_params(params: HybridParams) -> Result<Self, PlanError> {
        Self::new(params)
    }
}
