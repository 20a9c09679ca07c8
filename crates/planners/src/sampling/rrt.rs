//! Rapidly-exploring random tree (LaValle 1998; the dissertation's Algorithm 2).

use super::primitives::{BoxSampler, Reach, rng_from_seed, steer, trace_to_root};
use crate::budget::{self, Derived};
use crate::check::{
    check_budget, check_endpoints, check_limit, check_positive, check_probability, limited_budget,
};
use crate::index::PointIndex;
use crate::{Plan, PlanError, PlanStats, Planner, Problem, Trace};
use grid::{Limit, Limits};
use grid::{Point, Real};
use rand::RngExt;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Parameters of [`Rrt`]. Every field has a default; TOML and `name=value` use the field
/// names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RrtParams {
    /// Maximum connection distance: the longest edge the tree grows in one step (STEER of
    /// Algorithm 2), metres. Default 5 (Table 2.1).
    pub connection_distance: Real,
    /// Iteration budget: random samples drawn before giving up. Default 0: derived from
    /// the map, [`crate::budget::sampling_iterations`] (10 per grid cell, at least Table
    /// 2.1's 3000).
    pub iterations: u64,
    /// Probability of sampling the goal instead of a uniform point. Default 0.05.
    pub goal_bias: Real,
    /// Random seed. Default 0.
    pub seed: u64,
    /// Record the tree's edges in [`Plan::trace`] ([`Trace::Tree`]) for drawing. Default
    /// false; [`Planner::plan_traced`] records them regardless.
    pub record_explored: bool,
}

impl Default for RrtParams {
    fn default() -> Self {
        Self {
            connection_distance: 5.0,
            iterations: 0,
            goal_bias: 0.05,
            seed: 0,
            record_explored: false,
        }
    }
}

impl RrtParams {
    /// Checks every field's range.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), PlanError> {
        check_positive("connection_distance", self.connection_distance)?;
        check_budget("iterations", self.iterations)?;
        check_probability("goal_bias", self.goal_bias)?;
        Ok(())
    }
}

/// RRT with goal bias (LaValle 1998, the dissertation's Algorithm 2).
///
/// Each iteration samples a point (the goal with probability `goal_bias`), finds the
/// nearest tree node with a k-d tree, steers at most `connection_distance` towards the
/// sample and keeps the new node if the edge is free. The search ends when a new node can
/// see the goal within one connection distance (the path then ends exactly at the goal) or
/// lies within the problem's goal tolerance (the path ends at that node); after
/// `iterations` samples (by default scaled to the map, [`crate::budget`]) it fails with
/// [`PlanError::BudgetExhausted`].
///
/// Probabilistically complete, not optimal (see [`super::RrtStar`]).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Rrt {
    params: RrtParams,
}

impl Rrt {
    /// An RRT planner with `params`.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an out-of-range parameter.
    pub fn new(params: RrtParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &RrtParams {
        &self.params
    }
}

impl Planner for Rrt {
    fn name(&self) -> &str {
        "rrt"
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        let started = Instant::now();
        let checker = problem.collision_checker();
        check_endpoints(problem, checker)?;
        let p = &self.params;
        let (start, goal) = (problem.start, problem.goal);
        let step = p.connection_distance;
        let iterations = limited_budget(
            p.iterations,
            || budget::sampling_iterations(problem.grid),
            Limit::Iterations,
            &problem.limits,
        )?;
        let sampler = BoxSampler::new(checker.bounds());
        let mut rng = rng_from_seed(p.seed);
        let mut nodes = vec![start];
        let mut parent = vec![0u32];
        let mut index = PointIndex::new();
        index.add(start, 0);
        let mut reach = Reach::new(checker.bounds(), step);
        if let Some(r) = reach.as_mut() {
            r.mark(start);
        }
        let mut explored = p.record_explored.then(Vec::new);
        let mut stats = PlanStats::default();

        let finish = |nodes: &[Point],
                      parent: &[u32],
                      leaf: u32,
                      reach_goal: bool,
                      mut stats: PlanStats,
                      explored: Option<Vec<[Point; 2]>>| {
            let mut waypoints = trace_to_root(nodes, parent, leaf);
            if reach_goal {
                waypoints.push(goal);
            }
            stats.expansions = nodes.len() as u64 - 1;
            stats.wall_time = started.elapsed();
            let mut plan = Plan::from_waypoints(waypoints, stats);
            plan.trace = explored.map(Trace::Tree);
            plan
        };

        // The start may already see the goal.
        let d0 = (goal - start).norm();
        if d0 <= problem.goal_tolerance {
            return Ok(finish(
                &nodes,
                &parent,
                0,
                d0 > 0.0 && checker.segment_free(start, goal),
                stats,
                explored,
            ));
        }
        if d0 <= step && checker.segment_free(start, goal) {
            return Ok(finish(&nodes, &parent, 0, true, stats, explored));
        }

        for _ in 0..iterations {
            stats.iterations += 1;
            stats.samples += 1;
            let target = if rng.random::<Real>() < p.goal_bias {
                goal
            } else {
                sampler.sample(&mut rng)
            };
            // A blocked sample within one step of the tree would end the step on itself.
            if reach.as_ref().is_some_and(|r| r.within_step(target)) && !checker.point_free(target)
            {
                continue;
            }
            let (near, d2) = index
                .nearest(target)
                .expect("cannot fail: the tree holds the start");
            if d2 == 0.0 {
                continue;
            }
            let q_near = nodes[near as usize];
            let q_new = steer(q_near, target, d2.sqrt(), step);
            if !checker.segment_free(q_near, q_new) {
                continue;
            }
            let id = nodes.len() as u32;
            nodes.push(q_new);
            parent.push(near);
            index.add(q_new, id);
            if let Some(r) = reach.as_mut() {
                r.mark(q_new);
            }
            if let Some(e) = explored.as_mut() {
                e.push([q_near, q_new]);
            }
            let dg = (goal - q_new).norm();
            if dg == 0.0 {
                return Ok(finish(&nodes, &parent, id, false, stats, explored));
            }
            if dg <= step && checker.segment_free(q_new, goal) {
                return Ok(finish(&nodes, &parent, id, true, stats, explored));
            }
            if dg <= problem.goal_tolerance {
                return Ok(finish(&nodes, &parent, id, false, stats, explored));
            }
        }
        Err(PlanError::BudgetExhausted {
            budget: iterations,
            unit: "iterations",
            parameter: "iterations",
        })
    }

    fn derived(&self, problem: &Problem<'_>) -> Vec<Derived> {
        if self.params.iterations == 0 {
            vec![budget::sampling_iterations_derived(problem.grid)]
        } else {
            Vec::new()
        }
    }

    fn plan_traced(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        let mut traced = self.clone();
        traced.params.record_explored = true;
        traced.plan(problem)
    }

    fn check_limits(&self, limits: &Limits) -> Result<(), PlanError> {
        check_limit(limits, Limit::Iterations, self.params.iterations)
    }
}
