//! Probabilistic roadmaps: PRM (Kavraki et al. 1996; the dissertation's Algorithm 3) and
//! PRM* (Karaman and Frazzoli 2011), with a reusable multi-query [`Roadmap`].

use super::index::PointIndex;
use super::{
    BoxSampler, MAX_NODES, check_count, check_endpoints, check_positive, checker_of, rng_from_seed,
};
use crate::{Plan, PlanError, PlanStats, Planner, Problem};
use grid::{CollisionChecker, Point, Real};
use rand::rngs::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::{Duration, Instant};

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
    /// connected (time to first solution, as OMPL's PRM); `nodes` is then the budget.
    /// Default false: build all `nodes`, then query.
    pub stop_at_first_solution: bool,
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
    /// Record the roadmap's edges in [`Plan::explored`] for drawing. Default false.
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
        check_count("nodes", self.nodes, MAX_NODES)?;
        check_positive("connection_distance", self.connection_distance)?;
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
    /// Random seed. Default 0.
    pub seed: u64,
    /// Record the roadmap's edges in [`Plan::explored`] for drawing. Default false.
    pub record_explored: bool,
}

impl Default for PrmStarParams {
    fn default() -> Self {
        Self {
            nodes: 1000,
            gamma_factor: 1.1,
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
        check_count("nodes", self.nodes, MAX_NODES)?;
        check_positive("gamma_factor", self.gamma_factor)?;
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

/// Counters of a roadmap's construction.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RoadmapStats {
    /// Uniform samples drawn, free or not.
    pub samples: u64,
    /// Edge collision checks made.
    pub edge_checks: u64,
    /// Construction wall time.
    pub build_time: Duration,
}

/// Disjoint sets with path halving and union by size.
#[derive(Clone, Debug, Default)]
struct Components {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl Components {
    fn push(&mut self) {
        self.parent.push(self.parent.len() as u32);
        self.size.push(1);
    }

    fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let grand = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = grand;
            x = grand;
        }
        x
    }

    fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            return;
        }
        let (big, small) = if self.size[ra as usize] >= self.size[rb as usize] {
            (ra, rb)
        } else {
            (rb, ra)
        };
        self.parent[small as usize] = big;
        self.size[big as usize] += self.size[small as usize];
    }
}

/// How nodes are connected while the roadmap grows.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Connect {
    radius: Real,
    max_neighbors: usize,
    nearest_only: bool,
    skip_connected: bool,
}

/// A probabilistic roadmap built once and queried for many start/goal pairs (the
/// multi-query use of section 2.2.3: a learning phase, then query phases).
///
/// Nodes are free samples; an edge joins two nodes whose straight segment passed the
/// checker's `segment_free`. [`Roadmap::query`] takes `&self`, so one roadmap answers any
/// number of queries (from several threads if the checker allows) without changing.
///
/// ```
/// use grid::{Obstacle, Point, ShapeChecker};
/// use planners::sampling::{PrmParams, Roadmap};
/// let wall = Obstacle::Rectangle { min: [0.0, 45.0], max: [40.0, 50.0] };
/// let checker = ShapeChecker::new(&[wall], 2.0, (Point::new(-0.5, -0.5), Point::new(49.5, 99.5)))?;
/// let roadmap = Roadmap::build(&checker, &PrmParams { nodes: 400, seed: 1, ..PrmParams::default() })?;
/// for (start, goal) in [((0.0, 0.0), (49.0, 99.0)), ((5.0, 90.0), (45.0, 10.0))] {
///     let plan = roadmap.query(&checker, Point::new(start.0, start.1), Point::new(goal.0, goal.1))?;
///     assert_eq!(plan.waypoints.first(), Some(&Point::new(start.0, start.1)));
///     assert_eq!(plan.waypoints.last(), Some(&Point::new(goal.0, goal.1)));
/// }
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct Roadmap {
    nodes: Vec<Point>,
    adjacency: Vec<Vec<(u32, Real)>>,
    index: PointIndex,
    components: Components,
    connect: Connect,
    edge_count: u64,
    stats: RoadmapStats,
}

impl Roadmap {
    fn empty(connect: Connect) -> Self {
        Self {
            nodes: Vec::new(),
            adjacency: Vec::new(),
            index: PointIndex::new(),
            components: Components::default(),
            connect,
            edge_count: 0,
            stats: RoadmapStats::default(),
        }
    }

    /// Builds a PRM roadmap of `params.nodes` free samples (the learning phase).
    /// `stop_at_first_solution` is ignored here (there is no query yet).
    ///
    /// # Errors
    /// [`PlanError::InvalidParameter`] for bad parameters; [`PlanError::BudgetExhausted`]
    /// when the free space is so small that `1000 * nodes` uniform samples do not yield
    /// `nodes` free ones.
    pub fn build(checker: &dyn CollisionChecker, params: &PrmParams) -> Result<Self, PlanError> {
        params.validate()?;
        let started = Instant::now();
        let mut roadmap = Self::empty(Connect {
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
        Ok(roadmap)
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
        params.validate()?;
        let started = Instant::now();
        let sampler = BoxSampler::new(checker.bounds());
        let mut rng = rng_from_seed(params.seed);
        let mut roadmap = Self::empty(Connect {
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
        roadmap.connect.radius = if n < 2.0 {
            Real::INFINITY.min(sampler.area().sqrt() * 2.0)
        } else {
            gamma * (n.ln() / n).sqrt()
        };
        let mut scratch = Vec::new();
        for q in samples {
            roadmap.insert(checker, q, &mut scratch);
        }
        roadmap.stats.build_time = started.elapsed();
        Ok(roadmap)
    }

    fn sample_free(
        &mut self,
        checker: &dyn CollisionChecker,
        sampler: &BoxSampler,
        rng: &mut ChaCha8Rng,
        nodes: u64,
    ) -> Result<Point, PlanError> {
        let budget = nodes.saturating_mul(1000);
        loop {
            if self.stats.samples >= budget {
                return Err(PlanError::BudgetExhausted {
                    budget,
                    unit: "samples (the free space is too small to sample)",
                });
            }
            self.stats.samples += 1;
            let q = sampler.sample(rng);
            if checker.point_free(q) {
                return Ok(q);
            }
        }
    }

    /// The candidate neighbours of `p` in increasing distance (then index): all within the
    /// radius without a neighbour limit, else a nearest-first batch of `want` of them.
    fn candidates(&self, p: Point, want: usize, near: &mut Vec<(u32, Real)>) {
        if self.connect.max_neighbors == usize::MAX {
            self.index.within(p, self.connect.radius, near);
        } else {
            self.index
                .nearest_within(p, want, self.connect.radius, near);
        }
    }

    /// Calls `try_edge` on the candidate neighbours of `p` nearest first until it has
    /// succeeded `max_neighbors` times (asking the k-d tree for more candidates as needed).
    fn for_neighbors(
        &self,
        p: Point,
        near: &mut Vec<(u32, Real)>,
        mut try_edge: impl FnMut(u32) -> bool,
    ) {
        let limit = self.connect.max_neighbors;
        if self.connect.nearest_only && limit != usize::MAX {
            self.candidates(p, limit, near);
            for &(j, _) in near.iter() {
                try_edge(j);
            }
            return;
        }
        let mut want = limit.saturating_mul(2).max(8);
        let mut tried = 0usize;
        let mut made = 0usize;
        loop {
            self.candidates(p, want, near);
            for &(j, _) in &near[tried.min(near.len())..] {
                if made >= limit {
                    return;
                }
                if try_edge(j) {
                    made += 1;
                }
            }
            // All candidates in range were seen when the batch came back short.
            if limit == usize::MAX || near.len() < want || made >= limit {
                return;
            }
            tried = near.len();
            want = want.saturating_mul(4);
        }
    }

    /// Adds node `q` and its edges to earlier nodes (Algorithm 3's inner loop).
    fn insert(
        &mut self,
        checker: &dyn CollisionChecker,
        q: Point,
        near: &mut Vec<(u32, Real)>,
    ) -> u32 {
        let id = self.nodes.len() as u32;
        let mut edges = Vec::new();
        let mut checks = 0;
        let skip = self.connect.skip_connected;
        // Components are only read here (find with path halving needs &mut; a clone of
        // the roots would cost more than the rare extra find), so collect first.
        let mut components = std::mem::take(&mut self.components);
        components.push();
        self.for_neighbors(q, near, |j| {
            if skip && components.find(j) == components.find(id) {
                return false;
            }
            let pj = self.nodes[j as usize];
            checks += 1;
            if checker.segment_free(q, pj) {
                components.union(id, j);
                edges.push((j, (pj - q).norm()));
                true
            } else {
                false
            }
        });
        self.components = components;
        self.stats.edge_checks += checks;
        self.nodes.push(q);
        self.adjacency.push(Vec::new());
        for (j, d) in edges {
            self.adjacency[id as usize].push((j, d));
            self.adjacency[j as usize].push((id, d));
            self.edge_count += 1;
        }
        self.index.add(q, id);
        id
    }

    /// The roadmap's nodes, world metres.
    pub fn nodes(&self) -> &[Point] {
        &self.nodes
    }

    /// Number of (undirected) edges.
    pub fn edge_count(&self) -> u64 {
        self.edge_count
    }

    /// Every edge once, as node index pairs `(i, j)` with `i < j`.
    pub fn edges(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        self.adjacency.iter().enumerate().flat_map(|(i, adj)| {
            adj.iter()
                .filter(move |&&(j, _)| (i as u32) < j)
                .map(move |&(j, _)| (i as u32, j))
        })
    }

    /// Every edge once as a segment (for drawing).
    pub fn edge_segments(&self) -> Vec<[Point; 2]> {
        self.edges()
            .map(|(i, j)| [self.nodes[i as usize], self.nodes[j as usize]])
            .collect()
    }

    /// The radius within which nodes are connected, metres.
    pub fn connection_radius(&self) -> Real {
        self.connect.radius
    }

    /// Construction counters.
    pub fn stats(&self) -> &RoadmapStats {
        &self.stats
    }

    /// Number of connected components.
    pub fn component_count(&self) -> usize {
        let mut components = self.components.clone();
        (0..self.nodes.len() as u32)
            .filter(|&i| components.find(i) == i)
            .count()
    }

    /// The shortest roadmap path from `start` to `goal` (a query phase): both join the
    /// roadmap through their free links to nodes within the connection radius (at most
    /// `max_neighbors` each, nearest first), then A* searches the graph.
    ///
    /// # Errors
    /// [`PlanError::NonFinite`], [`PlanError::StartBlocked`], [`PlanError::GoalBlocked`];
    /// [`PlanError::BudgetExhausted`] when the roadmap does not connect them (more nodes or
    /// a longer connection distance may).
    pub fn query(
        &self,
        checker: &dyn CollisionChecker,
        start: Point,
        goal: Point,
    ) -> Result<Plan, PlanError> {
        let started = Instant::now();
        for (what, p) in [("start", start), ("goal", goal)] {
            if !(p.x.is_finite() && p.y.is_finite()) {
                return Err(PlanError::NonFinite { what });
            }
        }
        if !checker.point_free(start) {
            return Err(PlanError::StartBlocked { start });
        }
        if !checker.point_free(goal) {
            return Err(PlanError::GoalBlocked { goal });
        }
        let n = self.nodes.len() as u32;
        let (s, g) = (n, n + 1);
        let mut stats = PlanStats::default();
        let mut near = Vec::new();
        let mut links = |p: Point, stats: &mut PlanStats| {
            let mut out = Vec::new();
            self.for_neighbors(p, &mut near, |j| {
                let pj = self.nodes[j as usize];
                stats.iterations += 1;
                if checker.segment_free(p, pj) {
                    out.push((j, (pj - p).norm()));
                    true
                } else {
                    false
                }
            });
            out
        };
        let start_links = links(start, &mut stats);
        let goal_links = links(goal, &mut stats);
        let direct = (goal - start).norm();
        let direct =
            (direct <= self.connect.radius && checker.segment_free(start, goal)).then_some(direct);
        let path = self.search(
            s,
            g,
            start,
            goal,
            &start_links,
            &goal_links,
            direct,
            &mut stats,
        );
        let Some(path) = path else {
            return Err(PlanError::BudgetExhausted {
                budget: n as u64,
                unit: "roadmap nodes",
            });
        };
        let point = |i: u32| match i {
            i if i == s => start,
            i if i == g => goal,
            i => self.nodes[i as usize],
        };
        let waypoints = path.into_iter().map(point).collect();
        stats.wall_time = started.elapsed();
        Ok(Plan::from_waypoints(waypoints, stats))
    }

    /// A* from virtual node `s` to virtual node `g` over the roadmap plus their links.
    #[allow(clippy::too_many_arguments)]
    fn search(
        &self,
        s: u32,
        g: u32,
        start: Point,
        goal: Point,
        start_links: &[(u32, Real)],
        goal_links: &[(u32, Real)],
        direct: Option<Real>,
        stats: &mut PlanStats,
    ) -> Option<Vec<u32>> {
        let total = self.nodes.len() + 2;
        let mut best = vec![Real::INFINITY; total];
        let mut came = vec![u32::MAX; total];
        let mut closed = vec![false; total];
        // Extra edge into the goal from each linked node.
        let mut to_goal = vec![Real::INFINITY; self.nodes.len()];
        for &(j, d) in goal_links {
            to_goal[j as usize] = d;
        }
        let h = |i: u32| -> Real {
            if i == g {
                0.0
            } else if i == s {
                (goal - start).norm()
            } else {
                (goal - self.nodes[i as usize]).norm()
            }
        };
        let mut heap = BinaryHeap::new();
        let mut counter = 0u64;
        best[s as usize] = 0.0;
        heap.push(Entry {
            f: h(s),
            g: 0.0,
            order: 0,
            node: s,
        });
        while let Some(Entry { g: cost, node, .. }) = heap.pop() {
            if closed[node as usize] {
                continue;
            }
            closed[node as usize] = true;
            stats.expansions += 1;
            if node == g {
                let mut path = vec![g];
                let mut i = g;
                while i != s {
                    i = came[i as usize];
                    path.push(i);
                }
                path.reverse();
                return Some(path);
            }
            let mut relax = |next: u32, d: Real, heap: &mut BinaryHeap<Entry>| {
                let c = cost + d;
                if c < best[next as usize] {
                    best[next as usize] = c;
                    came[next as usize] = node;
                    counter += 1;
                    heap.push(Entry {
                        f: c + h(next),
                        g: c,
                        order: counter,
                        node: next,
                    });
                }
            };
            if node == s {
                for &(j, d) in start_links {
                    relax(j, d, &mut heap);
                }
                if let Some(d) = direct {
                    relax(g, d, &mut heap);
                }
            } else {
                for &(j, d) in &self.adjacency[node as usize] {
                    relax(j, d, &mut heap);
                }
                let d = to_goal[node as usize];
                if d.is_finite() {
                    relax(g, d, &mut heap);
                }
            }
        }
        None
    }
}

/// A* queue entry: smallest `f`, then larger `g` (deeper), then earliest insertion.
#[derive(Clone, Copy, Debug)]
struct Entry {
    f: Real,
    g: Real,
    order: u64,
    node: u32,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        // BinaryHeap is a max-heap: reverse so the smallest f pops first.
        other
            .f
            .total_cmp(&self.f)
            .then(self.g.total_cmp(&other.g))
            .then(other.order.cmp(&self.order))
    }
}

/// PRM with the dissertation's parameters: number of nodes, maximum neighbour distance,
/// maximum number of neighbours (Tables 2.1 and 7.2).
///
/// [`Planner::plan`] builds a [`Roadmap`] and answers one query; to answer many queries
/// on one map, build the [`Roadmap`] yourself and call [`Roadmap::query`]. With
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

    fn plan_first_solution(&self, problem: &Problem<'_>) -> Result<Plan, PlanError> {
        let started = Instant::now();
        let checker = checker_of(problem);
        check_endpoints(problem, checker)?;
        let p = &self.params;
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
            if added == p.nodes {
                return Err(PlanError::BudgetExhausted {
                    budget: p.nodes,
                    unit: "roadmap nodes",
                });
            }
            let q = roadmap.sample_free(checker, &sampler, &mut rng, p.nodes)?;
            roadmap.insert(checker, q, &mut scratch);
            added += 1;
        }
        while (roadmap.nodes.len() as u64) < p.min_nodes && added < p.nodes {
            let q = roadmap.sample_free(checker, &sampler, &mut rng, p.nodes)?;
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
            plan.explored = Some(roadmap.edge_segments());
        }
        Ok(plan)
    }
}

impl Roadmap {
    /// A* between two roadmap nodes.
    fn search_nodes(&self, s: u32, g: u32, stats: &mut PlanStats) -> Option<Vec<u32>> {
        let goal = self.nodes[g as usize];
        let mut best = vec![Real::INFINITY; self.nodes.len()];
        let mut came = vec![u32::MAX; self.nodes.len()];
        let mut heap = BinaryHeap::new();
        let mut counter = 0u64;
        best[s as usize] = 0.0;
        heap.push(Entry {
            f: (goal - self.nodes[s as usize]).norm(),
            g: 0.0,
            order: 0,
            node: s,
        });
        while let Some(Entry { g: cost, node, .. }) = heap.pop() {
            if cost > best[node as usize] {
                continue;
            }
            stats.expansions += 1;
            if node == g {
                let mut path = vec![g];
                let mut i = g;
                while i != s {
                    i = came[i as usize];
                    path.push(i);
                }
                path.reverse();
                return Some(path);
            }
            for &(j, d) in &self.adjacency[node as usize] {
                let c = cost + d;
                if c < best[j as usize] {
                    best[j as usize] = c;
                    came[j as usize] = node;
                    counter += 1;
                    let f = c + (goal - self.nodes[j as usize]).norm();
                    heap.push(Entry {
                        f,
                        g: c,
                        order: counter,
                        node: j,
                    });
                }
            }
        }
        None
    }
}

fn plan_with_roadmap(
    roadmap: &Roadmap,
    problem: &Problem<'_>,
    record: bool,
    started: Instant,
) -> Result<Plan, PlanError> {
    let checker = checker_of(problem);
    let mut plan = roadmap.query(checker, problem.start, problem.goal)?;
    plan.stats.samples = roadmap.stats.samples;
    plan.stats.expansions += roadmap.nodes.len() as u64;
    plan.stats.iterations += roadmap.stats.edge_checks;
    plan.stats.wall_time = started.elapsed();
    if record {
        plan.explored = Some(roadmap.edge_segments());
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
        let checker = checker_of(problem);
        check_endpoints(problem, checker)?;
        let roadmap = Roadmap::build(checker, &self.params)?;
        plan_with_roadmap(&roadmap, problem, self.params.record_explored, started)
    }
}

/// PRM* (Karaman and Frazzoli 2011): a PRM whose connection radius shrinks as
/// `(ln n / n)^(1/2)` at the rate that keeps it asymptotically optimal; see
/// [`Roadmap::build_star`].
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
        let checker = checker_of(problem);
        check_endpoints(problem, checker)?;
        let roadmap = Roadmap::build_star(checker, &self.params)?;
        plan_with_roadmap(&roadmap, problem, self.params.record_explored, started)
    }
}
