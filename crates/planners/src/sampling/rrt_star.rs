//! RRT*: asymptotically optimal RRT with rewiring (Karaman and Frazzoli 2011).

use super::primitives::{BoxSampler, rng_from_seed, steer, trace_to_root};
use crate::budget::{self, Derived};
use crate::check::{
    check_budget, check_endpoints, check_limit, check_positive, check_probability, limited_budget,
};
use crate::index::PointIndex;
use crate::{Plan, PlanError, PlanStats, Planner, Problem, Trace};
use grid::{CellState, CollisionChecker, Point, Real};
use grid::{Limit, Limits};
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
    /// Iteration budget: random samples drawn. Default 0: derived from the map,
    /// [`crate::budget::sampling_iterations`] (10 per grid cell, at least 3000).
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
    /// Record the final tree's edges in [`Plan::trace`] ([`Trace::Tree`]) for drawing.
    /// Default false; [`Planner::plan_traced`] records them regardless.
    pub record_explored: bool,
}

impl Default for RrtStarParams {
    fn default() -> Self {
        Self {
            connection_distance: 5.0,
            iterations: 0,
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
        check_budget("iterations", self.iterations)?;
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
        let radius = RewireRadius::new(problem, &sampler, p.gamma_factor, step);
        let link = GoalLink {
            goal,
            tolerance: problem.goal_tolerance,
            step,
            checker,
        };

        let mut rng = rng_from_seed(p.seed);
        let mut tree = StarTree::new(start);
        // Nodes from which the goal is reached, with the extra cost from the node.
        let mut goal_links: Vec<(u32, Real)> = Vec::new();
        let mut best: Option<(u32, Real)> = None;
        let mut history = Vec::new();
        let mut stats = PlanStats::default();
        let mut near = Vec::new();
        let mut candidates: Vec<(Real, u32)> = Vec::new();
        let mut stack = Vec::new();

        link.add(0, start, &mut goal_links);
        if let Some(&(n, extra)) = goal_links.first() {
            best = Some((n, extra));
            history.push((0, extra));
        }

        while stats.iterations < iterations && (best.is_none() || p.continue_after_goal) {
            stats.iterations += 1;
            stats.samples += 1;
            let target = if rng.random::<Real>() < p.goal_bias {
                goal
            } else {
                sampler.sample(&mut rng)
            };
            let (nearest, d2) = tree
                .index
                .nearest(target)
                .expect("cannot fail: the tree holds the start");
            if d2 == 0.0 {
                continue;
            }
            let q_nearest = tree.nodes[nearest as usize];
            let q_new = steer(q_nearest, target, d2.sqrt(), step);
            if !checker.segment_free(q_nearest, q_new) {
                continue;
            }
            let r = radius.at(tree.nodes.len() + 1);
            tree.index.within(q_new, r, &mut near);
            // Choose the parent: cheapest first, so the first free edge is the best one.
            candidates.clear();
            candidates.extend(near.iter().filter(|&&(_, d2)| d2 > 0.0).map(|&(j, _)| {
                (
                    tree.cost[j as usize] + (q_new - tree.nodes[j as usize]).norm(),
                    j,
                )
            }));
            candidates.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let via_nearest = tree.cost[nearest as usize] + (q_new - q_nearest).norm();
            let mut chosen = (via_nearest, nearest);
            for &(c, j) in &candidates {
                if c >= chosen.0 {
                    break;
                }
                if j == nearest || checker.segment_free(tree.nodes[j as usize], q_new) {
                    chosen = (c, j);
                    break;
                }
            }
            let id = tree.add(q_new, chosen.1, chosen.0);

            // Rewire the neighbours through the new node where that is cheaper.
            for &(j, d2) in &near {
                if j == chosen.1 || d2 == 0.0 {
                    continue;
                }
                // Every edge cost is `(a - b).norm()`, so recomputed costs round the same
                // way and a cheaper parent never makes a descendant dearer.
                let through = chosen.0 + (tree.nodes[j as usize] - q_new).norm();
                if through >= tree.cost[j as usize]
                    || !checker.segment_free(q_new, tree.nodes[j as usize])
                {
                    continue;
                }
                tree.reparent(j, id, through, &mut stack);
            }

            link.add(id, q_new, &mut goal_links);
            if let Some((n, total)) = tree.best_link(&goal_links)
                && best.is_none_or(|(_, c)| total < c)
            {
                best = Some((n, total));
                history.push((stats.iterations, total));
            }
        }
        let plan = tree.finish(&goal_links, goal, p, iterations, stats, started)?;
        Ok(RrtStarSolution {
            plan,
            cost_history: history,
        })
    }
}

/// The rewiring radius `r(n) = min(step, gamma (ln n / n)^(1/2))`, with `gamma` from the
/// free area of the problem's grid (the sampling box's area if the grid has no free cell).
struct RewireRadius {
    step: Real,
    gamma: Real,
}

impl RewireRadius {
    fn new(problem: &Problem<'_>, sampler: &BoxSampler, gamma_factor: Real, step: Real) -> Self {
        let geometry = problem.grid.geometry();
        let free_area = problem.grid.count(CellState::Free) as Real
            * geometry.resolution()
            * geometry.resolution();
        let free_area = if free_area > 0.0 {
            free_area
        } else {
            sampler.area()
        };
        Self {
            step,
            gamma: gamma_factor * (3.0 * free_area / std::f64::consts::PI).sqrt(),
        }
    }

    /// The radius for a tree of `n` nodes.
    #[inline]
    fn at(&self, n: usize) -> Real {
        let n = n as Real;
        if n < 2.0 {
            self.step
        } else {
            self.step.min(self.gamma * (n.ln() / n).sqrt())
        }
    }
}

/// When a node links to the goal: within the goal tolerance (extra cost 0), or within one
/// step with a free segment (extra cost the segment's length).
struct GoalLink<'a> {
    goal: Point,
    tolerance: Real,
    step: Real,
    checker: &'a dyn CollisionChecker,
}

impl GoalLink<'_> {
    /// Records node `id` at `q` in `links` if it links to the goal.
    #[inline]
    fn add(&self, id: u32, q: Point, links: &mut Vec<(u32, Real)>) {
        let d = (self.goal - q).norm();
        if d <= self.tolerance {
            links.push((id, 0.0));
        } else if d <= self.step && self.checker.segment_free(q, self.goal) {
            links.push((id, d));
        }
    }
}

/// The RRT* tree: nodes, parent links, costs from the root, child lists (to push a
/// rewiring's saving down a subtree) and the nearest-neighbour index.
struct StarTree {
    nodes: Vec<Point>,
    parent: Vec<u32>,
    cost: Vec<Real>,
    children: Vec<Vec<u32>>,
    index: PointIndex,
}

impl StarTree {
    /// The tree holding only `root` (node 0, its own parent).
    fn new(root: Point) -> Self {
        let mut index = PointIndex::new();
        index.add(root, 0);
        Self {
            nodes: vec![root],
            parent: vec![0],
            cost: vec![0.0],
            children: vec![Vec::new()],
            index,
        }
    }

    /// Adds `q` as a child of `parent` at `cost` from the root; returns its index.
    #[inline]
    fn add(&mut self, q: Point, parent: u32, cost: Real) -> u32 {
        let id = self.nodes.len() as u32;
        self.nodes.push(q);
        self.parent.push(parent);
        self.cost.push(cost);
        self.children.push(Vec::new());
        self.children[parent as usize].push(id);
        self.index.add(q, id);
        id
    }

    /// Makes `id` the parent of `j`, whose cost becomes `through`, and recomputes the
    /// costs of `j`'s subtree (`stack` is scratch).
    #[inline]
    fn reparent(&mut self, j: u32, id: u32, through: Real, stack: &mut Vec<u32>) {
        let old = self.parent[j as usize] as usize;
        if let Some(pos) = self.children[old].iter().position(|&c| c == j) {
            self.children[old].swap_remove(pos);
        }
        self.parent[j as usize] = id;
        self.children[id as usize].push(j);
        self.cost[j as usize] = through;
        stack.clear();
        stack.extend_from_slice(&self.children[j as usize]);
        while let Some(c) = stack.pop() {
            let pc = self.parent[c as usize] as usize;
            self.cost[c as usize] =
                self.cost[pc] + (self.nodes[c as usize] - self.nodes[pc]).norm();
            stack.extend_from_slice(&self.children[c as usize]);
        }
    }

    /// The goal link of least total cost (node cost + extra), ties to the smaller node:
    /// `(node, total cost)`.
    #[inline]
    fn best_link(&self, links: &[(u32, Real)]) -> Option<(u32, Real)> {
        links
            .iter()
            .map(|&(n, extra)| (n, self.cost[n as usize] + extra))
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)))
    }

    /// The plan through the best goal link.
    fn finish(
        &self,
        links: &[(u32, Real)],
        goal: Point,
        params: &RrtStarParams,
        iterations: u64,
        mut stats: PlanStats,
        started: Instant,
    ) -> Result<Plan, PlanError> {
        // Rewiring may have lowered the best link's cost since it was recorded: take the
        // current minimum (equal to the plan's length, summed in the same order).
        let Some((leaf, extra)) = links
            .iter()
            .min_by(|a, b| {
                (self.cost[a.0 as usize] + a.1)
                    .total_cmp(&(self.cost[b.0 as usize] + b.1))
                    .then(a.0.cmp(&b.0))
            })
            .copied()
        else {
            return Err(PlanError::BudgetExhausted {
                budget: iterations,
                unit: "iterations",
                parameter: "iterations",
            });
        };
        let mut waypoints = trace_to_root(&self.nodes, &self.parent, leaf);
        if extra > 0.0 {
            waypoints.push(goal);
        }
        stats.expansions = self.nodes.len() as u64 - 1;
        stats.wall_time = started.elapsed();
        let mut plan = Plan::from_waypoints(waypoints, stats);
        if params.record_explored {
            plan.trace = Some(Trace::Tree(
                (1..self.nodes.len())
                    .map(|i| [self.nodes[self.parent[i] as usize], self.nodes[i]])
                    .collect(),
            ));
        }
        Ok(plan)
    }
}

impl Planner for RrtStar {
    fn name(&self) -> &str {
        "rrt-star"
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        self.solve(problem).map(|s| s.plan)
    }

    fn plan_traced(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        let mut traced = self.clone();
        traced.params.record_explored = true;
        traced.plan(problem)
    }

    fn derived(&self, problem: &Problem<'_>) -> Vec<Derived> {
        if self.params.iterations == 0 {
            vec![budget::sampling_iterations_derived(problem.grid)]
        } else {
            Vec::new()
        }
    }

    fn check_limits(&self, limits: &Limits) -> Result<(), PlanError> {
        check_limit(limits, Limit::Iterations, self.params.iterations)
    }
}
