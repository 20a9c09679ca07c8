//! RRT-Connect: two trees grown towards each other (Kuffner and LaValle 2000).

use super::primitives::{BoxSampler, Reach, rng_from_seed, steer, trace_to_root};
use crate::budget::{self, Derived};
use crate::check::{check_budget, check_endpoints, check_limit, check_positive, limited_budget};
use crate::index::PointIndex;
use crate::{Plan, PlanError, PlanStats, Planner, Problem, Trace};
use grid::{CollisionChecker, Point, Real};
use grid::{Limit, Limits};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Parameters of [`RrtConnect`]. Every field has a default; TOML and `name=value` use the
/// field names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RrtConnectParams {
    /// Maximum connection distance: the longest edge added in one extension step, metres.
    /// Default 5 (the RRT value of Table 2.1).
    pub connection_distance: Real,
    /// Iteration budget: random samples drawn before giving up. Default 0: derived from
    /// the map, [`crate::budget::sampling_iterations`] (10 per grid cell, at least 3000).
    pub iterations: u64,
    /// Random seed. Default 0.
    pub seed: u64,
    /// Record both trees' edges in [`Plan::trace`] ([`Trace::Tree`]) for drawing. Default
    /// false; [`Planner::plan_traced`] records them regardless.
    pub record_explored: bool,
}

impl Default for RrtConnectParams {
    fn default() -> Self {
        Self {
            connection_distance: 5.0,
            iterations: 0,
            seed: 0,
            record_explored: false,
        }
    }
}

impl RrtConnectParams {
    /// Checks every field's range.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), PlanError> {
        check_positive("connection_distance", self.connection_distance)?;
        check_budget("iterations", self.iterations)?;
        Ok(())
    }
}

/// RRT-Connect (Kuffner and LaValle 2000): one tree from the start and one from the goal.
///
/// Each iteration samples a uniform point, extends one tree a single step towards it, then
/// greedily extends the other tree towards the new node until it is reached (the trees
/// connect) or blocked; then the trees swap roles. The path ends exactly at the goal.
/// After `iterations` samples (by default scaled to the map, [`crate::budget`]) it fails
/// with [`PlanError::BudgetExhausted`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RrtConnect {
    params: RrtConnectParams,
}

impl RrtConnect {
    /// An RRT-Connect planner with `params`.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an out-of-range parameter.
    pub fn new(params: RrtConnectParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &RrtConnectParams {
        &self.params
    }
}

struct Tree {
    nodes: Vec<Point>,
    parent: Vec<u32>,
    index: PointIndex,
    reach: Option<Reach>,
}

impl Tree {
    fn new(root: Point, reach: Option<Reach>) -> Self {
        let mut tree = Self {
            nodes: Vec::new(),
            parent: Vec::new(),
            index: PointIndex::new(),
            reach,
        };
        tree.push(root, 0);
        tree
    }

    fn push(&mut self, p: Point, parent: u32) -> u32 {
        let id = self.nodes.len() as u32;
        self.nodes.push(p);
        self.parent.push(parent);
        self.index.add(p, id);
        if let Some(reach) = self.reach.as_mut() {
            reach.mark(p);
        }
        id
    }

    /// Whether extending towards `target` is certainly trapped: `target` is blocked and
    /// the nearest node within one step, so the step would end at `target` (see [`Reach`]).
    fn surely_trapped(&self, target: Point, checker: &dyn CollisionChecker) -> bool {
        self.reach.as_ref().is_some_and(|r| r.within_step(target)) && !checker.point_free(target)
    }
}

enum Extend {
    Trapped,
    Advanced(u32),
    Reached(u32),
}

/// One step of `tree` towards `target`.
fn extend(
    tree: &mut Tree,
    target: Point,
    step: Real,
    checker: &dyn CollisionChecker,
    explored: &mut Option<Vec<[Point; 2]>>,
) -> Extend {
    let (near, d2) = tree
        .index
        .nearest(target)
        .expect("cannot fail: every tree holds its root");
    extend_from(tree, near, d2, target, step, checker, explored)
}

/// One step of `tree` from its node `near`, at squared distance `d2` from `target`.
fn extend_from(
    tree: &mut Tree,
    near: u32,
    d2: Real,
    target: Point,
    step: Real,
    checker: &dyn CollisionChecker,
    explored: &mut Option<Vec<[Point; 2]>>,
) -> Extend {
    if d2 == 0.0 {
        return Extend::Reached(near);
    }
    let q_near = tree.nodes[near as usize];
    let d = d2.sqrt();
    let q_new = steer(q_near, target, d, step);
    if !checker.segment_free(q_near, q_new) {
        return Extend::Trapped;
    }
    let id = tree.push(q_new, near);
    if let Some(e) = explored.as_mut() {
        e.push([q_near, q_new]);
    }
    if d <= step {
        Extend::Reached(id)
    } else {
        Extend::Advanced(id)
    }
}

/// Extends `tree` towards `target` until it reaches it (`Some(node)`) or is blocked.
///
/// Only the first step asks the k-d tree: each later step starts from the node just added,
/// which is the tree's nearest node to `target` without a query. It lies `step` closer to
/// `target` than the previous nearest node, which was no farther than any other node.
fn connect(
    tree: &mut Tree,
    target: Point,
    step: Real,
    checker: &dyn CollisionChecker,
    explored: &mut Option<Vec<[Point; 2]>>,
) -> Option<u32> {
    let mut state = extend(tree, target, step, checker, explored);
    loop {
        match state {
            Extend::Trapped => return None,
            Extend::Reached(id) => return Some(id),
            Extend::Advanced(id) => {
                let d2 = (target - tree.nodes[id as usize]).norm_squared();
                state = extend_from(tree, id, d2, target, step, checker, explored);
            }
        }
    }
}

impl Planner for RrtConnect {
    fn name(&self) -> &str {
        "rrt-connect"
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        let started = Instant::now();
        let checker = problem.collision_checker();
        check_endpoints(problem, checker)?;
        let p = &self.params;
        let step = p.connection_distance;
        let iterations = limited_budget(
            p.iterations,
            || budget::sampling_iterations(problem.grid),
            Limit::Iterations,
            &problem.limits,
        )?;
        let sampler = BoxSampler::new(checker.bounds());
        let mut rng = rng_from_seed(p.seed);
        let mut explored = p.record_explored.then(Vec::new);
        let mut stats = PlanStats::default();
        let reach = Reach::new(checker.bounds(), step);
        let mut trees = [
            Tree::new(problem.start, reach.clone()),
            Tree::new(problem.goal, reach),
        ];
        // `a` is the tree extended towards the sample this iteration; 0 = start tree.
        let mut a = 0usize;
        let mut joint = None;
        if (problem.goal - problem.start).norm() <= step
            && checker.segment_free(problem.start, problem.goal)
        {
            joint = Some((0u32, 0u32));
        }
        while joint.is_none() {
            if stats.iterations == iterations {
                return Err(PlanError::BudgetExhausted {
                    budget: iterations,
                    unit: "iterations",
                    parameter: "iterations",
                });
            }
            stats.iterations += 1;
            stats.samples += 1;
            let target = sampler.sample(&mut rng);
            let (ta, tb) = if a == 0 {
                let [x, y] = &mut trees;
                (x, y)
            } else {
                let [x, y] = &mut trees;
                (y, x)
            };
            if ta.surely_trapped(target, checker) {
                a = 1 - a;
                continue;
            }
            let new = match extend(ta, target, step, checker, &mut explored) {
                Extend::Trapped => {
                    a = 1 - a;
                    continue;
                }
                Extend::Advanced(id) | Extend::Reached(id) => id,
            };
            let q_new = ta.nodes[new as usize];
            // Connect: extend the other tree towards q_new until reached or trapped.
            if let Some(id) = connect(tb, q_new, step, checker, &mut explored) {
                joint = Some(if a == 0 { (new, id) } else { (id, new) });
            }
            a = 1 - a;
        }
        let (s, g) = joint.expect("cannot fail: the loop ends only with a joint");
        let [ts, tg] = &trees;
        let mut waypoints = trace_to_root(&ts.nodes, &ts.parent, s);
        let mut back = trace_to_root(&tg.nodes, &tg.parent, g);
        back.reverse();
        // The two meeting nodes coincide when the connection reached exactly.
        if waypoints.last() == back.first() {
            back.remove(0);
        }
        waypoints.extend(back);
        stats.expansions = (ts.nodes.len() + tg.nodes.len() - 2) as u64;
        stats.wall_time = started.elapsed();
        let mut plan = Plan::from_waypoints(waypoints, stats);
        plan.trace = explored.map(Trace::Tree);
        Ok(plan)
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
