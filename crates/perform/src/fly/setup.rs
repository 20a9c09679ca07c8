//! What an autonomy flies with: the planning grids, the simulated world, the guidance and
//! simulation settings, and its planner.

use crate::PerformError;
use crate::derive_seed;
use crate::instance::FlightSettings;
use crate::instance::Instance;
use crate::metrics::extract::RunContext;
use crate::scenario::{AutonomySpec, Guidance as AutonomyGuidance, Scenario};
use grid::{Obstacle, OccupancyGrid, Real};
use planners::registry::{self, BoxedPlanner};
use vehicle_sim::{LosParams, SimConfig, StartState, World};

/// What every autonomy flying one instance shares.
pub(crate) struct Trial<'a> {
    pub scenario: &'a Scenario,
    pub settings: FlightSettings,
    /// Fast mode: the scenario's `[fast]` planner overrides apply.
    pub fast: bool,
    pub instance: &'a Instance,
    /// The true obstacles (built once for the world and the metrics).
    pub truth: &'a RunContext,
    /// Planner parameters that replace the scenario's and the fast-mode ones (a sweep's
    /// point), for the autonomy being flown.
    pub planner_overrides: Option<&'a toml::Table>,
}

/// The grids an autonomy plans on, updated as it detects obstacles.
#[derive(Clone, Debug)]
pub(crate) struct PlanningGrids {
    /// The a-priori configuration space: the map's grid plus the scenario's known
    /// obstacles, grown by the map's inflation radius (buffer + footprint).
    pub plan: OccupancyGrid,
    /// The obstacles grown by the vehicle's footprint radius alone: what the hybrid's
    /// repulsion measures `d_o` from and its descent is checked against.
    pub footprint: OccupancyGrid,
    /// The map's inflation radius, m.
    pub inflation: Real,
    /// The vehicle's footprint radius, m.
    pub footprint_radius: Real,
}

impl PlanningGrids {
    /// Marks detected points into both grids, each grown by its own radius; returns the
    /// number of planning-grid cells that changed.
    pub fn mark(&mut self, marks: &[Obstacle]) -> usize {
        let changed = self.plan.rasterise(marks, self.inflation).unwrap_or(0);
        // The footprint grid only matters once the planning grid changed; its count is not
        // needed.
        let _ = self.footprint.rasterise(marks, self.footprint_radius);
        changed
    }
}

/// The planner an autonomy builds for each leg.
#[derive(Clone, Debug)]
pub(crate) struct LegPlanner {
    /// Registry name.
    pub name: String,
    /// Parameters in force (the scenario's, with fast-mode overrides).
    pub params: toml::Table,
    /// Whether the planner takes a seed the scenario leaves unset: each leg then gets
    /// `derive_seed(instance seed, 10_000 * (autonomy + 1) + leg)`.
    pub seeded: bool,
}

/// One autonomy's flight context.
pub(crate) struct Flyer<'a> {
    pub autonomy: &'a AutonomySpec,
    pub autonomy_index: usize,
    pub planner: Option<LegPlanner>,
    pub grids: PlanningGrids,
    /// The detection layer the sensors mark (carried from task to task).
    pub layer: OccupancyGrid,
    pub world: World,
    /// The simulation settings shared by every segment (start, seed and time set per task);
    /// `max_time` is the mission's time limit.
    pub sim: SimConfig,
    /// Line-of-sight guidance (lookahead, speed); the acceptance radius is set per route.
    pub los: LosParams,
    pub legs_planned: u64,
    pub instance_seed: u64,
    /// The scenario's limits, which every leg is planned within.
    pub limits: grid::Limits,
}

impl<'a> Flyer<'a> {
    /// The context for `autonomy` (index `index`) flying the trial's instance, in a world
    /// of its true obstacles.
    ///
    /// # Errors
    /// [`PerformError::Grid`] when the obstacles cannot be rasterised;
    /// [`PerformError::Simulation`] for a world the simulator rejects;
    /// [`PerformError::Registry`] for an unknown planner.
    pub fn new(
        trial: &Trial<'a>,
        index: usize,
        autonomy: &'a AutonomySpec,
    ) -> Result<Flyer<'a>, PerformError> {
        let Trial {
            scenario,
            settings,
            fast,
            instance,
            truth,
            planner_overrides,
        } = *trial;
        let map = scenario
            .map
            .as_ref()
            .expect("cannot fail: only simulated scenarios are flown");
        let grids = planning_grids(map, &instance.known)?;
        let mut world = World::from_set(truth.obstacles.clone(), truth.known);
        if let Some(c) = instance.current {
            world = world
                .with_current(vehicle_sim::Current::Uniform {
                    velocity: [c.x, c.y],
                })
                .map_err(|source| PerformError::Simulation {
                    context: format!("the current [{}, {}]", c.x, c.y),
                    source,
                })?;
        }
        let sim = SimConfig {
            dt: settings.dt,
            control_period: settings.control_period,
            log_period: settings.log_period,
            max_time: settings.time_limit,
            seed: 0,
            start: StartState::default(),
            end_on_collision: false,
            stop_when_finished: true,
        };
        let los = LosParams {
            lookahead: scenario.vehicle.lookahead,
            acceptance_radius: 0.5,
            speed: autonomy.speed,
            integral_gain: 0.0,
            lead_to_start: true,
        };
        Ok(Flyer {
            autonomy,
            autonomy_index: index,
            planner: leg_planner(scenario, fast, autonomy, planner_overrides)?,
            layer: grids.plan.clone(),
            grids,
            world,
            sim,
            los,
            legs_planned: 0,
            instance_seed: instance.seed,
            limits: scenario.limits,
        })
    }

    /// A planner for the next leg (a fresh seed per leg for random planners), or `None`
    /// for a scripted autonomy.
    ///
    /// # Errors
    /// [`PerformError::Registry`] if the registry rejects the parameters.
    pub fn leg_planner(&mut self) -> Result<Option<BoxedPlanner>, PerformError> {
        let Some(p) = &self.planner else {
            return Ok(None);
        };
        let mut params = p.params.clone();
        if p.seeded {
            let seed = derive_seed(
                self.instance_seed,
                10_000 * (self.autonomy_index as u64 + 1) + self.legs_planned,
            );
            // Seeds are TOML integers (i64); keep the value in range.
            params.insert("seed".into(), toml::Value::Integer((seed >> 1) as i64));
        }
        self.legs_planned += 1;
        registry::build_from_table(&p.name, &params)
            .map(Some)
            .map_err(|source| PerformError::Registry {
                context: format!("autonomy {:?}: planner {}", self.autonomy.name, p.name),
                source,
            })
    }
}

/// The planning and footprint grids of `map` with the scenario's `known` obstacles.
///
/// # Errors
/// [`PerformError::Grid`] when a grid cannot be built or rasterised.
pub(crate) fn planning_grids(
    map: &grid::Map,
    known: &[Obstacle],
) -> Result<PlanningGrids, PerformError> {
    let inflation = map.inflation_radius();
    let footprint_radius = map.vehicle_radius();
    let raster = |source| PerformError::Grid {
        context: format!("rasterising the {} known obstacles", known.len()),
        source,
    };
    let mut plan = map.grid().clone();
    let mut footprint = map.footprint_grid().map_err(|source| PerformError::Grid {
        context: "building the footprint grid".into(),
        source,
    })?;
    if !known.is_empty() {
        plan.rasterise(known, inflation).map_err(raster)?;
        footprint
            .rasterise(known, footprint_radius)
            .map_err(raster)?;
    }
    Ok(PlanningGrids {
        plan,
        footprint,
        inflation,
        footprint_radius,
    })
}

fn leg_planner(
    scenario: &Scenario,
    fast: bool,
    autonomy: &AutonomySpec,
    overrides: Option<&toml::Table>,
) -> Result<Option<LegPlanner>, PerformError> {
    let AutonomyGuidance::Planner { planner, params } = &autonomy.guidance else {
        return Ok(None);
    };
    let mut params = params.clone();
    if fast && let Some(over) = scenario.fast.params.get(&autonomy.name) {
        params.extend(over.iter().map(|(k, v)| (k.clone(), v.clone())));
    }
    if let Some(over) = overrides {
        params.extend(over.iter().map(|(k, v)| (k.clone(), v.clone())));
    }
    let entry = registry::entry(planner).map_err(|source| PerformError::Registry {
        context: format!("autonomy {:?}", autonomy.name),
        source,
    })?;
    let seeded = entry.defaults().contains_key("seed") && !params.contains_key("seed");
    Ok(Some(LegPlanner {
        name: planner.clone(),
        params,
        seeded,
    }))
}
