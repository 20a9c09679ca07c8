//! RRT*: asymptotically optimal RRT with rewiring (Karaman and Frazzoli 2011).

use super::index::PointIndex;
use super::{
    BoxSampler, MAX_NODES, check_count, check_endpoints, check_positive, check_probability,
    checker_of, rng_from_seed, steer, trace_to_root,
};
use crate::{Plan, PlanError, PlanStats, Planner, Problem};
use grid::{CellState, Real};
use rand::RngExt;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Parameters of [`RrtStar`]. Every field has a default; TOML and `name=value` use the
/// field names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RrtStarParams {
    /// Maximum connection distance (steering step, `eta` in Karaman and Frazzoli), metres;
    /// also the cap on the rewiring radius. Default 5 (Table 2.1's RRT value).
    pub connection_distance: Real,
    /// Iteration budget: random samples drawn. Default 3000.
    pub iterations: u64,
    /// Probability of sampling the goal instead of a uniform point. Default 0.05.
    pub goal_bias: Real,
    /// Multiplier on Karaman and Frazzoli's lower bound `gamma* = sqrt(3 mu(X_free) / pi)`
    /// for the rewiring radius `r(n) = min(connection_distance, gamma (ln n / n)^(1/2))`;
    /// must exceed 1 for asymptotic optimality. Default 1.1 (OMPL's rewire factor).
    pub gamma_factor: Real,
    /// Keep sampling after the first solution until the budget is spent, improving the path
    /// (anytime behaviour). Default false: return the first solution, as MATLAB's
    /// `plannerRRTStar` does by default.
    pub continue_after_goal: bool,
    /// Random seed. Default 0.
    pub seed: u64,
    /// Record the final tree's edges in [`Plan::explored`] for drawing. Default false.
    pub record_explored: bool,
}

impl Default for RrtStarParams {
    fn default() -> Self {
        Self {
            connection_distance: 5.0,
            iterations: 3000,
            goal_bias: 0.05,
            gamma_factor: 1.1,
            continue_after_goal: false,
            seed: 0,
            record_explored: false,
        }
    }
}

impl RrtStarParams {
    /// Checks every field's range.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), PlanError> {
        check_positive("connection_distance", self.connection_distance)?;
        check_count("iterations", self.iterations, MAX_NODES)?;
        check_probability("goal_bias", self.goal_bias)?;
        check_positive("gamma_factor", self.gamma_factor)?;
        Ok(())
    }
}

/// An RRT* result: the plan and how its cost fell.
#[derive(Clone, Debug, PartialEq)]
pub struct RrtStarSolution {
    /// The best path found.
    pub plan: Plan,
    /// `(iteration, cost)` each time the best path to the goal improved, in order; the
    /// costs strictly decrease.
    pub cost_history: Vec<(u64, Real)>,
}

/// RRT* (Karaman and Frazzoli 2011, "Sampling-based algorithms for optimal motion
/// planning").
///
/// As [`super::Rrt`], but a new node takes the parent among its neighbours within
/// `r(n) = min(connection_distance, gamma (ln n / n)^(1/2))` that gives it the lowest cost,
/// and then becomes the parent of any neighbour it can reach more cheaply (rewiring, with
/// the saving pushed down that neighbour's subtree). `gamma` is `gamma_factor` times the
/// paper's bound `sqrt(3 mu(X_free) / pi)`, with the free area `mu(X_free)` taken from the
/// grid's free cells.
///
/// Node costs only ever decrease, and the goal can be reached from a growing set of nodes,
/// so the best cost is monotone non-increasing in the iteration count: for a fixed seed,
/// more iterations never give a longer path.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RrtStar {
    params: RrtStarParams,
}

impl RrtStar {
    /// An RRT* planner with `params`.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an out-of-range parameter.
    pub fn new(params: RrtStarParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &RrtStarParams {
        &self.params
    }

    /// Plans and also returns the cost history.
    ///
    /// # Errors
    /// As [`Planner::plan`].
    pub fn solve(&self, problem: &Problem<'_>) -> Result<RrtStarSolution, PlanError> {
        let started = Instant::now();
        let checker = checker_of(problem);
        check_endpoints(problem, checker)?;
        let p = &self.params;
        let (start, goal) = (problem.start, problem.goal);
        let step = p.connection_distance;
        let sampler = BoxSampler::new(checker.bounds());
        let geometry = problem.grid.geometry();
        let free_area = problem.grid.count(CellState::Free) as Real
            * geometry.resolution()
            * geometry.resolution();
        let free_area = if free_area > 0.0 {
            free_area
        } else {
            sampler.area()
        };
        let gamma = p.gamma_factor * (3.0 * free_area / std::f64::consts::PI).sqrt();
        let radius = |n: usize| {
            let n = n as Real;
            if n < 2.0 {
                step
            } else {
                step.min(gamma * (n.ln() / n).sqrt())
            }
        };

        let mut rng = rng_from_seed(p.seed);
        let mut nodes = vec![start];
        let mut parent = vec![0u32];
        let mut cost: Vec<Real> = vec![0.0];
        let mut children: Vec<Vec<u32>> = vec![Vec::new()];
        let mut index = PointIndex::new();
        index.add(start, 0);
        // Nodes from which the goal is reached, with the extra cost from the node.
        let mut goal_links: Vec<(u32, Real)> = Vec::new();
        let mut best: Option<(u32, Real)> = None;
        let mut history = Vec::new();
        let mut stats = PlanStats::default();
        let mut near = Vec::new();
        let mut candidates: Vec<(Real, u32)> = Vec::new();
        let mut stack = Vec::new();

        let d0 = (goal - start).norm();
        if d0 <= problem.goal_tolerance {
            goal_links.push((0, 0.0));
        } else if d0 <= step && checker.segment_free(start, goal) {
            goal_links.push((0, d0));
        }
        if let Some(&(n, extra)) = goal_links.first() {
            best = Some((n, extra));
            history.push((0, extra));
        }

        while stats.iterations < p.iterations && (best.is_none() || p.continue_after_goal) {
            stats.iterations += 1;
            stats.samples += 1;
            let target = if rng.random::<Real>() < p.goal_bias {
                goal
            } else {
                sampler.sample(&mut rng)
            };
            let (nearest, d2) = index
                .nearest(target)
                .expect("cannot fail: the tree holds the start");
            if d2 == 0.0 {
                continue;
            }
            let q_nearest = nodes[nearest as usize];
            let q_new = steer(q_nearest, target, d2.sqrt(), step);
            if !checker.segment_free(q_nearest, q_new) {
                continue;
            }
            let r = radius(nodes.len() + 1);
            index.within(q_new, r, &mut near);
            // Choose the parent: cheapest first, so the first free edge is the best one.
            candidates.clear();
            candidates.extend(
                near.iter()
                    .filter(|&&(_, d2)| d2 > 0.0)
                    .map(|&(j, _)| (cost[j as usize] + (q_new - nodes[j as usize]).norm(), j)),
            );
            candidates.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let via_nearest = cost[nearest as usize] + (q_new - q_nearest).norm();
            let mut chosen = (via_nearest, nearest);
            for &(c, j) in &candidates {
                if c >= chosen.0 {
                    break;
                }
                if j == nearest || checker.segment_free(nodes[j as usize], q_new) {
                    chosen = (c, j);
                    break;
                }
            }
            let id = nodes.len() as u32;
            nodes.push(q_new);
            parent.push(chosen.1);
            cost.push(chosen.0);
            children.push(Vec::new());
            children[chosen.1 as usize].push(id);
            index.add(q_new, id);

            // Rewire the neighbours through the new node where that is cheaper.
            for &(j, d2) in &near {
                if j == chosen.1 || d2 == 0.0 {
                    continue;
                }
                // Every edge cost is `(a - b).norm()`, so recomputed costs round the same
                // way and a cheaper parent never makes a descendant dearer.
                let through = chosen.0 + (nodes[j as usize] - q_new).norm();
                if through >= cost[j as usize] || !checker.segment_free(q_new, nodes[j as usize]) {
                    continue;
                }
                let old = parent[j as usize] as usize;
                if let Some(pos) = children[old].iter().position(|&c| c == j) {
                    children[old].swap_remove(pos);
                }
                parent[j as usize] = id;
                children[id as usize].push(j);
                cost[j as usize] = through;
                stack.clear();
                stack.extend_from_slice(&children[j as usize]);
                while let Some(c) = stack.pop() {
                    let pc = parent[c as usize] as usize;
                    cost[c as usize] = cost[pc] + (nodes[c as usize] - nodes[pc]).norm();
                    stack.extend_from_slice(&children[c as usize]);
                }
            }

            let dg = (goal - q_new).norm();
            if dg <= problem.goal_tolerance {
                goal_links.push((id, 0.0));
            } else if dg <= step && checker.segment_free(q_new, goal) {
                goal_links.push((id, dg));
            }
            if let Some(candidate) = goal_links
                .iter()
                .map(|&(n, extra)| (n, cost[n as usize] + extra))
                .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
                && best.is_none_or(|(_, c)| candidate.1 < c)
            {
                best = Some(candidate);
                history.push((stats.iterations, candidate.1));
            }
        }

        // Rewiring may have lowered the best link's cost since it was recorded: take the
        // current minimum (equal to the plan's length, summed in the same order).
        let Some((leaf, extra)) = goal_links
            .iter()
            .min_by(|a, b| {
                (cost[a.0 as usize] + a.1)
                    .total_cmp(&(cost[b.0 as usize] + b.1))
                    .then(a.0.cmp(&b.0))
            })
            .copied()
        else {
            return Err(PlanError::BudgetExhausted {
                budget: p.iterations,
                unit: "iterations",
            });
        };
        let mut waypoints = trace_to_root(&nodes, &parent, leaf);
        if extra > 0.0 {
            waypoints.push(goal);
        }
        stats.expansions = nodes.len() as u64 - 1;
        stats.wall_time = started.elapsed();
        let mut plan = Plan::from_waypoints(waypoints, stats);
        if p.record_explored {
            plan.explored = Some(
                (1..nodes.len())
                    .map(|i| [nodes[parent[i] as usize], nodes[i]])
                    .collect(),
            );
        }
        Ok(RrtStarSolution {
            plan,
            cost_history: history,
        })
    }
}

impl Planner for RrtStar {
    fn name(&self) -> &str {
        "rrt-star"
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        self.solve(problem).map(|s| s.plan)
    }
}
