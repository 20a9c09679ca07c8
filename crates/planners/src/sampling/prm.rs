//! Probabilistic roadmaps: PRM (Kavraki et al. 1996; the dissertation's Algorithm 3) and
//! PRM* (Karaman and Frazzoli 2011), their parameters, and how a [`Roadmap`] is built from
//! them.

use super::primitives::{BoxSampler, rng_from_seed};
use super::roadmap::{Connect, Roadmap};
use crate::budget::{self, Derived};
use crate::check::{
    check_budget, check_count, check_endpoints, check_limit, check_positive, limited_budget,
};
use crate::{Plan, PlanError, PlanStats, Planner, Problem, Trace};
use grid::{CollisionChecker, Real};
use grid::{Limit, Limits};
use rand::rngs::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Parameters of [`Prm`]. Every field has a default; TOML and `name=value` use the field
/// names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PrmParams {
    /// Number of roadmap nodes (free samples). Default 300 (Table 2.1; Table 7.2 uses 1000
    /// and 2000).
    pub nodes: u64,
    /// Maximum neighbour distance: nodes closer than this are candidates for an edge, and
    /// the start and goal join the roadmap through nodes within it, metres. Default 10
    /// (Table 2.1; Table 7.2 uses 1).
    pub connection_distance: Real,
    /// Maximum number of neighbours: each new node keeps at most this many edges to the
    /// nodes sampled before it (nearest first), and the start and goal at most this many
    /// links into the roadmap. 0 (the default) means no limit (Table 7.2 uses 3).
    pub max_neighbors: u64,
    /// Try only the `max_neighbors` nearest candidates, keeping those with a free edge
    /// (OMPL's k-nearest connection strategy), instead of trying nearest-first until
    /// `max_neighbors` edges are made. Fewer edge checks, sparser roadmap. Default false;
    /// no effect without a neighbour limit.
    pub nearest_only: bool,
    /// Skip candidate neighbours already in the new node's connected component, as in the
    /// dissertation's Algorithm 3: fewer edge checks, a forest instead of a graph, longer
    /// paths. Default false (connect to every free neighbour, like MATLAB's
    /// `mobileRobotPRM`).
    pub skip_connected: bool,
    /// Put the start and goal in the roadmap first and stop sampling as soon as they are
    /// connected (time to first solution, as OMPL's PRM); `max_nodes` is then the budget.
    /// Default false: build all `nodes`, then query (and grow if they do not connect).
    pub stop_at_first_solution: bool,
    /// Node budget: when the `nodes`-node roadmap does not connect the start and goal, the
    /// start and goal join it as nodes and it grows one free sample at a time until they
    /// share a component, up to this many sampled nodes; then
    /// [`PlanError::BudgetExhausted`] names this parameter. Default 0: derived from the
    /// map, [`crate::budget::roadmap_nodes`] (one per 2 free cells, at least `nodes`).
    pub max_nodes: u64,
    /// With `stop_at_first_solution`: the least number of roadmap nodes (start and goal
    /// included) before a solution is returned; when the start and goal connect earlier,
    /// sampling goes on to this size (within the `nodes` budget) and the shortest path in
    /// the denser roadmap is returned. Shorter paths for a little more time on small maps;
    /// no effect where the first connection needs more nodes anyway. OMPL's PRM behaves
    /// alike by design: it grows its roadmap while a second thread polls for a solution
    /// every millisecond, so its first solution comes from a roadmap several times the
    /// size of the first connected one. Default 0 (stop at the first connection).
    pub min_nodes: u64,
    /// Random seed. Default 0.
    pub seed: u64,
    /// Record the roadmap's edges in [`Plan::trace`] ([`Trace::Roadmap`]) for drawing.
    /// Default false; [`Planner::plan_traced`] records them regardless.
    pub record_explored: bool,
}

impl Default for PrmParams {
    fn default() -> Self {
        Self {
            nodes: 300,
            connection_distance: 10.0,
            max_neighbors: 0,
            nearest_only: false,
            skip_connected: false,
            stop_at_first_solution: false,
            max_nodes: 0,
            min_nodes: 0,
            seed: 0,
            record_explored: false,
        }
    }
}

impl PrmParams {
    /// Checks every field's range.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), PlanError> {
        check_count("nodes", self.nodes)?;
        check_positive("connection_distance", self.connection_distance)?;
        check_budget("max_nodes", self.max_nodes)?;
        Ok(())
    }
}

/// Parameters of [`PrmStar`]. Every field has a default; TOML and `name=value` use the
/// field names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PrmStarParams {
    /// Number of roadmap nodes (free samples). Default 1000.
    pub nodes: u64,
    /// Multiplier on Karaman and Frazzoli's bound
    /// `gamma* = 2 (1 + 1/d)^(1/d) (mu(X_free) / pi)^(1/d)` (d = 2) for the connection
    /// radius `r(n) = gamma (ln n / n)^(1/2)`; must exceed 1 for asymptotic optimality.
    /// Default 1.1.
    pub gamma_factor: Real,
    /// Node budget: when the `nodes`-node roadmap does not connect the start and goal,
    /// they join it as nodes and it grows one free sample at a time (each joined within
    /// the radius `r(n)` of the roadmap's size at the time) until they share a component,
    /// up to this many sampled nodes. Default 0: derived from the map,
    /// [`crate::budget::roadmap_nodes`] (one per 2 free cells, at least `nodes`).
    pub max_nodes: u64,
    /// Random seed. Default 0.
    pub seed: u64,
    /// Record the roadmap's edges in [`Plan::trace`] ([`Trace::Roadmap`]) for drawing.
    /// Default false; [`Planner::plan_traced`] records them regardless.
    pub record_explored: bool,
}

impl Default for PrmStarParams {
    fn default() -> Self {
        Self {
            nodes: 1000,
            gamma_factor: 1.1,
            max_nodes: 0,
            seed: 0,
            record_explored: false,
        }
    }
}

impl PrmStarParams {
    /// Checks every field's range.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), PlanError> {
        check_count("nodes", self.nodes)?;
        check_positive("gamma_factor", self.gamma_factor)?;
        check_budget("max_nodes", self.max_nodes)?;
        Ok(())
    }
}

/// `max_neighbors` as a limit: 0 means none.
fn neighbor_limit(max_neighbors: u64) -> usize {
    match max_neighbors {
        0 => usize::MAX,
        k => usize::try_from(k).unwrap_or(usize::MAX),
    }
}

/// A roadmap with the generator and sampler it was built with, so it can keep growing
/// the same sample sequence.
struct Growing {
    roadmap: Roadmap,
    sampler: BoxSampler,
    rng: ChaCha8Rng,
    /// PRM*'s `gamma`: the radius follows `r(n)` as the roadmap grows; `None` keeps it.
    star_gamma: Option<Real>,
}

/// PRM*'s connection radius `gamma (ln n / n)^(1/2)` for `n` nodes.
fn star_radius(gamma: Real, n: Real, area: Real) -> Real {
    if n < 2.0 {
        area.sqrt() * 2.0
    } else {
        gamma * (n.ln() / n).sqrt()
    }
}

impl Growing {
    fn prm(checker: &dyn CollisionChecker, params: &PrmParams) -> Result<Self, PlanError> {
        params.validate()?;
        let started = Instant::now();
        let mut roadmap = Roadmap::empty(Connect {
            radius: params.connection_distance,
            max_neighbors: neighbor_limit(params.max_neighbors),
            nearest_only: params.nearest_only,
            skip_connected: params.skip_connected,
        });
        let sampler = BoxSampler::new(checker.bounds());
        let mut rng = rng_from_seed(params.seed);
        let mut scratch = Vec::new();
        for _ in 0..params.nodes {
            let q = roadmap.sample_free(checker, &sampler, &mut rng, params.nodes)?;
            roadmap.insert(checker, q, &mut scratch);
        }
        roadmap.stats.build_time = started.elapsed();
        Ok(Self {
            roadmap,
            sampler,
            rng,
            star_gamma: None,
        })
    }

    fn prm_star(checker: &dyn CollisionChecker, params: &PrmStarParams) -> Result<Self, PlanError> {
        params.validate()?;
        let started = Instant::now();
        let sampler = BoxSampler::new(checker.bounds());
        let mut rng = rng_from_seed(params.seed);
        let mut roadmap = Roadmap::empty(Connect {
            radius: 0.0,
            max_neighbors: usize::MAX,
            nearest_only: false,
            skip_connected: false,
        });
        let mut samples = Vec::with_capacity(params.nodes as usize);
        for _ in 0..params.nodes {
            samples.push(roadmap.sample_free(checker, &sampler, &mut rng, params.nodes)?);
        }
        let n = params.nodes as Real;
        let free_area = sampler.area() * n / roadmap.stats.samples as Real;
        let gamma =
            params.gamma_factor * 2.0 * 1.5f64.sqrt() * (free_area / std::f64::consts::PI).sqrt();
        roadmap.connect.radius = star_radius(gamma, n, sampler.area());
        let mut scratch = Vec::new();
        for q in samples {
            roadmap.insert(checker, q, &mut scratch);
        }
        roadmap.stats.build_time = started.elapsed();
        Ok(Self {
            roadmap,
            sampler,
            rng,
            star_gamma: Some(gamma),
        })
    }

    /// One more free sample, joined to the roadmap (within PRM*'s radius for the new size).
    fn add_sample(
        &mut self,
        checker: &dyn CollisionChecker,
        budget: u64,
        scratch: &mut Vec<(u32, Real)>,
    ) -> Result<(), PlanError> {
        let q = self
            .roadmap
            .sample_free(checker, &self.sampler, &mut self.rng, budget)?;
        if let Some(gamma) = self.star_gamma {
            let n = (self.roadmap.nodes.len() + 1) as Real;
            self.roadmap.connect.radius = star_radius(gamma, n, self.sampler.area());
        }
        self.roadmap.insert(checker, q, scratch);
        Ok(())
    }

    /// Answers the query, growing the roadmap when it does not connect `problem`'s start
    /// and goal: they join it as nodes and free samples are added until they share a
    /// component or `max_nodes` sampled nodes are reached.
    fn plan(
        mut self,
        problem: &Problem<'_>,
        max_nodes: u64,
        record: bool,
        started: Instant,
    ) -> Result<Plan, PlanError> {
        let checker = problem.collision_checker();
        match plan_with_roadmap(&self.roadmap, problem, record, started) {
            Err(PlanError::BudgetExhausted { .. }) => {}
            done => return done,
        }
        let sampled = self.roadmap.nodes.len() as u64;
        let mut scratch = Vec::new();
        let s = self.roadmap.insert(checker, problem.start, &mut scratch);
        let g = self.roadmap.insert(checker, problem.goal, &mut scratch);
        let mut added = sampled;
        while self.roadmap.components.find(s) != self.roadmap.components.find(g) {
            if added >= max_nodes {
                return Err(PlanError::BudgetExhausted {
                    budget: max_nodes,
                    unit: "roadmap nodes",
                    parameter: "max_nodes",
                });
            }
            self.add_sample(checker, max_nodes, &mut scratch)?;
            added += 1;
        }
        let roadmap = &self.roadmap;
        let mut stats = PlanStats {
            samples: roadmap.stats.samples,
            ..PlanStats::default()
        };
        let path = roadmap
            .search_nodes(s, g, &mut stats)
            .expect("cannot fail: start and goal share a component");
        let waypoints = path.iter().map(|&i| roadmap.nodes[i as usize]).collect();
        stats.expansions += roadmap.nodes.len() as u64;
        stats.iterations = roadmap.stats.edge_checks;
        stats.wall_time = started.elapsed();
        let mut plan = Plan::from_waypoints(waypoints, stats);
        if record {
            plan.trace = Some(Trace::Roadmap(roadmap.edge_segments()));
        }
        Ok(plan)
    }
}

impl Roadmap {
    /// Builds a PRM roadmap of `params.nodes` free samples (the learning phase).
    /// `stop_at_first_solution` and `max_nodes` are ignored here (there is no query yet).
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for bad parameters; [`PlanError::BudgetExhausted`]
    /// when the free space is so small that `1000 * nodes` uniform samples do not yield
    /// `nodes` free ones.
    pub fn build(checker: &dyn CollisionChecker, params: &PrmParams) -> Result<Self, PlanError> {
        Growing::prm(checker, params).map(|g| g.roadmap)
    }

    /// Builds a PRM* roadmap (Karaman and Frazzoli 2011): `params.nodes` free samples, each
    /// pair closer than `r(n) = gamma (ln n / n)^(1/2)` joined if free, where `gamma` is
    /// `gamma_factor` times `2 (3/2)^(1/2) (mu(X_free) / pi)^(1/2)` and the free area
    /// `mu(X_free)` is estimated from the fraction of uniform samples that were free.
    /// Queries join the start and goal through nodes within the same radius.
    ///
    /// # Errors
    /// As [`Roadmap::build`].
    pub fn build_star(
        checker: &dyn CollisionChecker,
        params: &PrmStarParams,
    ) -> Result<Self, PlanError> {
        Growing::prm_star(checker, params).map(|g| g.roadmap)
    }
}

/// PRM with the dissertation's parameters: number of nodes, maximum neighbour distance,
/// maximum number of neighbours (Tables 2.1 and 7.2).
///
/// [`Planner::plan`] builds a [`Roadmap`] of `nodes` nodes and answers one query; when the
/// roadmap does not connect the start and goal it grows until it does (or `max_nodes` runs
/// out, by default scaled to the map, [`crate::budget`]). To answer many queries on one
/// map, build the [`Roadmap`] yourself and call [`Roadmap::query`]. With
/// `stop_at_first_solution` the start and goal go into the roadmap first and sampling stops
/// when they share a component (OMPL's time-to-first-solution behaviour).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Prm {
    params: PrmParams,
}

impl Prm {
    /// A PRM planner with `params`.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an out-of-range parameter.
    pub fn new(params: PrmParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &PrmParams {
        &self.params
    }

    /// The node budget within `problem`'s limits, after checking `nodes` and
    /// `max_neighbors` against them.
    fn max_nodes(&self, problem: &Problem<'_>) -> Result<u64, PlanError> {
        let p = &self.params;
        self.check_limits(&problem.limits)?;
        limited_budget(
            p.max_nodes,
            || budget::roadmap_nodes(problem.grid, p.nodes),
            Limit::Nodes,
            &problem.limits,
        )
    }

    fn plan_first_solution(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        let started = Instant::now();
        let checker = problem.collision_checker();
        check_endpoints(problem, checker)?;
        let p = &self.params;
        let max_nodes = self.max_nodes(problem)?;
        let mut roadmap = Roadmap::empty(Connect {
            radius: p.connection_distance,
            max_neighbors: neighbor_limit(p.max_neighbors),
            nearest_only: p.nearest_only,
            skip_connected: p.skip_connected,
        });
        let sampler = BoxSampler::new(checker.bounds());
        let mut rng = rng_from_seed(p.seed);
        let mut scratch = Vec::new();
        let s = roadmap.insert(checker, problem.start, &mut scratch);
        let g = roadmap.insert(checker, problem.goal, &mut scratch);
        let mut added = 0;
        while roadmap.components.find(s) != roadmap.components.find(g) {
            if added == max_nodes {
                return Err(PlanError::BudgetExhausted {
                    budget: max_nodes,
                    unit: "roadmap nodes",
                    parameter: "max_nodes",
                });
            }
            let q = roadmap.sample_free(checker, &sampler, &mut rng, max_nodes)?;
            roadmap.insert(checker, q, &mut scratch);
            added += 1;
        }
        while (roadmap.nodes.len() as u64) < p.min_nodes && added < max_nodes {
            let q = roadmap.sample_free(checker, &sampler, &mut rng, max_nodes)?;
            roadmap.insert(checker, q, &mut scratch);
            added += 1;
        }
        let mut stats = PlanStats {
            samples: roadmap.stats.samples,
            ..PlanStats::default()
        };
        let path = roadmap
            .search_nodes(s, g, &mut stats)
            .expect("cannot fail: start and goal share a component");
        let waypoints = path.iter().map(|&i| roadmap.nodes[i as usize]).collect();
        stats.iterations = roadmap.stats.edge_checks;
        stats.wall_time = started.elapsed();
        let mut plan = Plan::from_waypoints(waypoints, stats);
        plan.stats.expansions = roadmap.nodes.len() as u64;
        if p.record_explored {
            plan.trace = Some(Trace::Roadmap(roadmap.edge_segments()));
        }
        Ok(plan)
    }
}

fn plan_with_roadmap(
    roadmap: &Roadmap,
    problem: &Problem<'_>,
    record: bool,
    started: Instant,
) -> Result<Plan, PlanError> {
    let checker = problem.collision_checker();
    let mut plan = roadmap.query(checker, problem.start, problem.goal)?;
    plan.stats.samples = roadmap.stats.samples;
    plan.stats.expansions += roadmap.nodes.len() as u64;
    plan.stats.iterations += roadmap.stats.edge_checks;
    plan.stats.wall_time = started.elapsed();
    if record {
        plan.trace = Some(Trace::Roadmap(roadmap.edge_segments()));
    }
    Ok(plan)
}

impl Planner for Prm {
    fn name(&self) -> &str {
        "prm"
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        if self.params.stop_at_first_solution {
            return self.plan_first_solution(problem);
        }
        let started = Instant::now();
        let checker = problem.collision_checker();
        check_endpoints(problem, checker)?;
        let max_nodes = self.max_nodes(problem)?;
        Growing::prm(checker, &self.params)?.plan(
            problem,
            max_nodes,
            self.params.record_explored,
            started,
        )
    }

    fn plan_traced(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        let mut traced = self.clone();
        traced.params.record_explored = true;
        traced.plan(problem)
    }

    fn derived(&self, problem: &Problem<'_>) -> Vec<Derived> {
        if self.params.max_nodes == 0 {
            vec![budget::roadmap_nodes_derived(
                problem.grid,
                self.params.nodes,
            )]
        } else {
            Vec::new()
        }
    }

    fn check_limits(&self, limits: &Limits) -> Result<(), PlanError> {
        let p = &self.params;
        check_limit(limits, Limit::Nodes, p.nodes)?;
        check_limit(limits, Limit::Nodes, p.max_nodes)?;
        if p.max_neighbors != 0 {
            limits.check(Limit::Neighbors, p.max_neighbors)?;
        }
        Ok(())
    }
}

/// PRM* (Karaman and Frazzoli 2011): a PRM whose connection radius shrinks as
/// `(ln n / n)^(1/2)` at the rate that keeps it asymptotically optimal; see
/// [`Roadmap::build_star`]. Like [`Prm`] it grows its roadmap until the start and goal
/// connect or `max_nodes` runs out.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PrmStar {
    params: PrmStarParams,
}

impl PrmStar {
    /// A PRM* planner with `params`.
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for an out-of-range parameter.
    pub fn new(params: PrmStarParams) -> Result<Self, PlanError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The parameters.
    pub fn params(&self) -> &PrmStarParams {
        &self.params
    }
}

impl Planner for PrmStar {
    fn name(&self) -> &str {
        "prm-star"
    }

    fn plan(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        let started = Instant::now();
        let checker = problem.collision_checker();
        check_endpoints(problem, checker)?;
        let p = &self.params;
        self.check_limits(&problem.limits)?;
        let max_nodes = limited_budget(
            p.max_nodes,
            || budget::roadmap_nodes(problem.grid, p.nodes),
            Limit::Nodes,
            &problem.limits,
        )?;
        Growing::prm_star(checker, p)?.plan(problem, max_nodes, p.record_explored, started)
    }

    fn plan_traced(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        let mut traced = self.clone();
        traced.params.record_explored = true;
        traced.plan(problem)
    }

    fn derived(&self, problem: &Problem<'_>) -> Vec<Derived> {
        if self.params.max_nodes == 0 {
            vec![budget::roadmap_nodes_derived(
                problem.grid,
                self.params.nodes,
            )]
        } else {
            Vec::new()
        }
    }

    fn check_limits(&self, limits: &Limits) -> Result<(), PlanError> {
        check_limit(limits, Limit::Nodes, self.params.nodes)?;
        check_limit(limits, Limit::Nodes, self.params.max_nodes)
    }
}
