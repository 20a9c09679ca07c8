//! The mission-level simulation loop.

use crate::battery::{Battery, BatteryTransition};
use crate::control::Autopilot;
use crate::error::{SimError, finite, non_negative, positive};
use crate::events::{Event, EventKind, FaultKind, FaultSpec, Thruster};
use crate::guidance::{Guidance, GuidanceInput, Setpoint};
use crate::layer::{DetectionLayer, NoLayer};
use crate::log::{LogRecord, MeasuredRecord, SetpointRecord, TrajectoryLog};
use crate::model::{ThrustCommand, VehicleModel, VehicleState};
use crate::presets::VehicleConfig;
use crate::sensors::{RangeReturn, RangeSensor, ScanScratch};
use crate::world::World;
use grid::{Point, Real, wrap_angle};
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// The vehicle's state at launch.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StartState {
    /// East, m. Default: 0.
    pub x: Real,
    /// North, m. Default: 0.
    pub y: Real,
    /// Heading, radians CCW from east. Default: 0.
    pub heading: Real,
    /// Surge speed, m/s. Default: 0.
    pub speed: Real,
}

/// Run settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimConfig {
    /// Physics step, s. Default: 0.01.
    pub dt: Real,
    /// Guidance, autopilot and sensor period, s; a whole multiple of `dt`. Default: 0.1.
    pub control_period: Real,
    /// Log period, s; a whole multiple of `dt`. Default: 0.1.
    pub log_period: Real,
    /// The run stops at this time, s. Default: 600.
    pub max_time: Real,
    /// Seed of every noise source. Default: 0.
    pub seed: u64,
    /// Launch state. Default: at rest at the origin heading east.
    pub start: StartState,
    /// Stop the run at the first collision. Default: false.
    pub end_on_collision: bool,
    /// Stop the run when guidance finishes. Default: true (false keeps drifting to
    /// `max_time`).
    pub stop_when_finished: bool,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt: 0.01,
            control_period: 0.1,
            log_period: 0.1,
            max_time: 600.0,
            seed: 0,
            start: StartState::default(),
            end_on_collision: false,
            stop_when_finished: true,
        }
    }
}

/// Steps per period, if `period` is a whole multiple of `dt`.
fn multiple(name: &str, period: Real, dt: Real) -> Result<u64, SimError> {
    positive(name, period)?;
    let k = (period / dt).round();
    if k < 1.0 || ((k * dt) - period).abs() > 1e-9 * period.max(1.0) {
        return Err(SimError::invalid(
            name,
            period,
            &format!("must be a whole multiple of dt = {dt}"),
        ));
    }
    Ok(k as u64)
}

impl SimConfig {
    /// Checks the steps and times.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`].
    pub fn validate(&self) -> Result<(), SimError> {
        positive("sim.dt", self.dt)?;
        multiple("sim.control_period", self.control_period, self.dt)?;
        multiple("sim.log_period", self.log_period, self.dt)?;
        non_negative("sim.max_time", self.max_time)?;
        if self.max_time / self.dt > 1e10 {
            return Err(SimError::invalid(
                "sim.max_time",
                self.max_time,
                "needs more than 1e10 steps; raise dt",
            ));
        }
        finite("sim.start.x", self.start.x)?;
        finite("sim.start.y", self.start.y)?;
        finite("sim.start.heading", self.start.heading)?;
        finite("sim.start.speed", self.start.speed)
    }
}

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// Guidance finished.
    Finished,
    /// `max_time` was reached.
    TimeLimit,
    /// The battery ran out and the vehicle came to rest.
    BatteryDepleted,
    /// The vehicle hit an obstacle and `end_on_collision` was set.
    Collision,
}

/// Which sensor produced a detection.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SensorKind {
    /// The lidar.
    Lidar,
    /// An ultrasonic range finder.
    Ultrasonic,
}

/// A range return placed in the world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Detection {
    /// World position from the *measured* pose (eq. 3.11), m.
    pub position: Point,
    /// Measured range, m.
    pub range: Real,
    /// Bearing in the sensor frame, rad.
    pub bearing: Real,
    /// The obstacle that caused it (simulation truth).
    pub obstacle: usize,
    /// The sensor.
    pub sensor: SensorKind,
}

/// What the replan hook sees.
#[derive(Debug)]
#[non_exhaustive]
pub struct ReplanContext<'a, L> {
    /// Simulation time, s.
    pub t: Real,
    /// The measured navigation state.
    pub nav: &'a GuidanceInput,
    /// The detection layer after this scan's marks.
    pub layer: &'a L,
    /// Detections of this scan that changed the layer.
    pub new_marks: &'a [Point],
    /// Every detection of this scan.
    pub detections: &'a [Detection],
    /// Name of the guidance in charge.
    pub guidance: &'a str,
}

/// Called when detections change the layer (the section 3.5 experiment: detect, update the
/// map, replan, steer the new way). Return new guidance to replace the current one, or
/// `None` to keep it. Closures `FnMut(&ReplanContext<L>) -> Option<Box<dyn Guidance>>`
/// implement it.
pub trait ReplanHook<L> {
    /// Decide whether to replace the guidance.
    fn replan(&mut self, ctx: &ReplanContext<'_, L>) -> Option<Box<dyn Guidance>>;
}

impl<L, F> ReplanHook<L> for F
where
    F: FnMut(&ReplanContext<'_, L>) -> Option<Box<dyn Guidance>>,
{
    fn replan(&mut self, ctx: &ReplanContext<'_, L>) -> Option<Box<dyn Guidance>> {
        self(ctx)
    }
}

/// A hook that never replans.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoReplan;

impl<L> ReplanHook<L> for NoReplan {
    fn replan(&mut self, _: &ReplanContext<'_, L>) -> Option<Box<dyn Guidance>> {
        None
    }
}

/// The result of a run.
pub struct RunOutput {
    /// The log (records and events).
    pub log: TrajectoryLog,
    /// Why the run ended.
    pub end: EndReason,
    /// Time at the end, s.
    pub end_time: Real,
    /// True state at the end.
    pub final_state: VehicleState,
    /// Remaining charge at the end, fraction of capacity.
    pub battery_remaining: Real,
    /// Energy drawn, Wh.
    pub energy_used_wh: Real,
    /// The guidance in charge at the end (after any replans).
    pub guidance: Box<dyn Guidance>,
}

impl std::fmt::Debug for RunOutput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunOutput")
            .field("records", &self.log.records.len())
            .field("events", &self.log.events.len())
            .field("end", &self.end)
            .field("end_time", &self.end_time)
            .field("final_state", &self.final_state)
            .field("battery_remaining", &self.battery_remaining)
            .field("energy_used_wh", &self.energy_used_wh)
            .field("guidance", &self.guidance.name())
            .finish()
    }
}

/// A validated simulation setup: run settings, vehicle, world and faults. Runs borrow it, so
/// one setup can be run many times (same seed, same log).
///
/// Each physics step of `dt` seconds integrates the vehicle (RK4) and the battery load. Every
/// `control_period` the loop samples the navigation sensors (positioning at its own rate,
/// sample-and-hold), reads the range sensors when due, marks detections into the caller's
/// [`DetectionLayer`], calls the [`ReplanHook`] if the layer changed, asks the [`Guidance`]
/// for a setpoint and turns it into thrusts with the [`Autopilot`]. Every `log_period` it
/// writes a [`LogRecord`]. Faults switch on and off at their times.
///
/// Randomness comes from one ChaCha8 generator per noise source, all seeded from
/// [`SimConfig::seed`] on separate streams, so the same configuration, seed and guidance give
/// a bit-identical log, and adding a sensor does not change the noise of the others.
#[derive(Debug, Clone)]
pub struct Simulation {
    config: SimConfig,
    vehicle: VehicleConfig,
    world: World,
    faults: Vec<FaultSpec>,
    model: VehicleModel,
    lidar: Option<RangeSensor>,
    ultrasonic: Option<RangeSensor>,
    control_every: u64,
    log_every: u64,
}

/// Stream numbers of the noise sources.
const STREAM_POSITION: u64 = 1;
const STREAM_NAV: u64 = 2;
const STREAM_LIDAR: u64 = 3;
const STREAM_ULTRASONIC: u64 = 4;

fn rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(stream);
    r
}

impl Simulation {
    /// Validates and prepares a setup.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] naming the first bad parameter.
    pub fn new(config: SimConfig, vehicle: VehicleConfig, world: World) -> Result<Self, SimError> {
        config.validate()?;
        vehicle.validate()?;
        let model = VehicleModel::new(&vehicle.model)?;
        // RK4 on the rigid-body states is stable for |lambda dt| < 2.78; keeping dt below the
        // fastest surge/yaw time constant also keeps it accurate.
        let tau = model.fastest_time_constant();
        if config.dt > tau {
            return Err(SimError::invalid(
                "sim.dt",
                config.dt,
                &format!(
                    "must be at most the vehicle's fastest time constant, {tau:.3} s, for a \
                     stable and accurate integration"
                ),
            ));
        }
        let lidar = vehicle.lidar.as_ref().map(RangeSensor::lidar).transpose()?;
        let ultrasonic = vehicle
            .ultrasonic
            .as_ref()
            .map(RangeSensor::ultrasonic)
            .transpose()?;
        Ok(Self {
            control_every: multiple("sim.control_period", config.control_period, config.dt)?,
            log_every: multiple("sim.log_period", config.log_period, config.dt)?,
            config,
            vehicle,
            world,
            faults: Vec::new(),
            model,
            lidar,
            ultrasonic,
        })
    }

    /// The same setup with `faults` injected.
    ///
    /// # Errors
    /// As [`FaultSpec::validate`].
    pub fn with_faults(mut self, faults: Vec<FaultSpec>) -> Result<Self, SimError> {
        for f in &faults {
            f.validate()?;
        }
        self.faults = faults;
        Ok(self)
    }

    /// The run settings.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The vehicle.
    pub fn vehicle(&self) -> &VehicleConfig {
        &self.vehicle
    }

    /// The world.
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The vehicle model.
    pub fn model(&self) -> &VehicleModel {
        &self.model
    }

    /// Runs `guidance` with no detection layer (detections of unknown obstacles still raise
    /// events).
    ///
    /// # Errors
    /// [`SimError::NonFiniteSetpoint`] if guidance returns NaN or infinity,
    /// [`SimError::NonFiniteCommand`] for a NaN raw thrust setpoint.
    pub fn run(&self, guidance: Box<dyn Guidance>) -> Result<RunOutput, SimError> {
        self.run_with(guidance, &mut NoLayer, &mut NoReplan)
    }

    /// Runs `guidance`, marking detections into `layer` and calling `hook` whenever they
    /// change it.
    ///
    /// # Errors
    /// As [`Simulation::run`].
    pub fn run_with<L: DetectionLayer>(
        &self,
        mut guidance: Box<dyn Guidance>,
        layer: &mut L,
        hook: &mut dyn ReplanHook<L>,
    ) -> Result<RunOutput, SimError> {
        let cfg = &self.config;
        let dt = cfg.dt;
        let world = &self.world;
        let current = world.current();
        let nav_params = self.vehicle.nav;
        let mut rng_pos = rng(cfg.seed, STREAM_POSITION);
        let mut rng_nav = rng(cfg.seed, STREAM_NAV);
        let mut rng_lidar = rng(cfg.seed, STREAM_LIDAR);
        let mut rng_us = rng(cfg.seed, STREAM_ULTRASONIC);
        let mut state = VehicleState {
            surge: cfg.start.speed,
            ..VehicleState::at_rest(cfg.start.x, cfg.start.y, cfg.start.heading)
        };
        let mut battery = Battery::new(self.vehicle.battery)?;
        let mut autopilot = Autopilot::new(self.vehicle.autopilot, self.model.clone())?;
        let mut log = TrajectoryLog::new();
        log.records
            .reserve(((cfg.max_time / cfg.log_period) as usize + 2).min(1 << 20));
        let mut events: Vec<Event> = vec![Event {
            t: 0.0,
            kind: EventKind::Launch,
        }];
        let mut guidance_events: Vec<EventKind> = Vec::new();
        let position_period = 1.0 / nav_params.position.rate_hz;
        let mut fix = Point::origin();
        let mut next_fix_t = 0.0;
        let mut next_lidar_t = 0.0;
        let mut next_us_t = 0.0;
        let mut nav = GuidanceInput::new(0.0, state.position(), state.yaw, 0.0);
        let mut cmd = ThrustCommand::ZERO;
        let mut setpoint = Setpoint::Idle;
        let mut detected = vec![false; world.obstacles().len()];
        let mut contact: Option<usize> =
            world.contact(state.position(), self.vehicle.footprint_radius);
        let mut fault_active = vec![false; self.faults.len()];
        let mut scratch = ScanScratch::default();
        let mut returns: Vec<RangeReturn> = Vec::new();
        let mut detections: Vec<Detection> = Vec::new();
        let mut new_marks: Vec<Point> = Vec::new();
        let mut empty = false;
        let mut arrived = false;
        let max_steps = (cfg.max_time / dt - 1e-9).ceil().max(0.0) as u64;
        let end;
        let mut k: u64 = 0;
        loop {
            let t = k as Real * dt;
            // Faults switch at their times.
            let mut dropout = false;
            let mut stuck = [None, None];
            for (i, f) in self.faults.iter().enumerate() {
                let active = f.active_at(t);
                if active != fault_active[i] {
                    fault_active[i] = active;
                    events.push(Event {
                        t,
                        kind: if active {
                            EventKind::FaultStarted {
                                fault: f.fault.clone(),
                            }
                        } else {
                            EventKind::FaultEnded {
                                fault: f.fault.clone(),
                            }
                        },
                    });
                }
                if active {
                    match f.fault {
                        FaultKind::PositioningDropout => dropout = true,
                        FaultKind::ThrusterFailure { thruster, stuck_at } => {
                            stuck[match thruster {
                                Thruster::Port => 0,
                                Thruster::Starboard => 1,
                            }] = Some(stuck_at);
                        }
                    }
                }
            }

            if k.is_multiple_of(self.control_every) {
                // Navigation: positioning at its own rate, the rest every control step.
                if t + 1e-9 >= next_fix_t {
                    if !dropout {
                        let nx = nav_params.position.noise.sample(&mut rng_pos);
                        let ny = nav_params.position.noise.sample(&mut rng_pos);
                        fix = Point::new(state.x + nx, state.y + ny);
                    }
                    while next_fix_t <= t + 1e-9 {
                        next_fix_t += position_period;
                    }
                }
                let sog = (state.water_velocity() + current.velocity_at(state.position())).norm();
                nav = GuidanceInput {
                    t,
                    position: fix,
                    yaw: wrap_angle(state.yaw + nav_params.heading_noise.sample(&mut rng_nav)),
                    speed: sog + nav_params.speed_noise.sample(&mut rng_nav),
                    yaw_rate: state.yaw_rate + nav_params.yaw_rate_noise.sample(&mut rng_nav),
                    position_valid: !dropout,
                };

                // Range sensors, when due.
                detections.clear();
                let pose = (state.x, state.y, state.yaw);
                for (sensor, next_t, rng, kind) in [
                    (
                        &self.lidar,
                        &mut next_lidar_t,
                        &mut rng_lidar,
                        SensorKind::Lidar,
                    ),
                    (
                        &self.ultrasonic,
                        &mut next_us_t,
                        &mut rng_us,
                        SensorKind::Ultrasonic,
                    ),
                ] {
                    let Some(sensor) = sensor else { continue };
                    if t + 1e-9 < *next_t {
                        continue;
                    }
                    while *next_t <= t + 1e-9 {
                        *next_t += sensor.period();
                    }
                    sensor.read(world, pose, rng, &mut scratch, &mut returns);
                    let measured = (nav.position.x, nav.position.y, nav.yaw);
                    let points = sensor.world_points(&returns, measured);
                    for (r, position) in returns.iter().zip(points) {
                        detections.push(Detection {
                            position,
                            range: r.range,
                            bearing: r.bearing,
                            obstacle: r.obstacle,
                            sensor: kind,
                        });
                    }
                }
                if !detections.is_empty() {
                    new_marks.clear();
                    for d in &detections {
                        if !world.is_known(d.obstacle) && !detected[d.obstacle] {
                            detected[d.obstacle] = true;
                            events.push(Event {
                                t,
                                kind: EventKind::ObstacleDetected {
                                    obstacle: d.obstacle,
                                    x: d.position.x,
                                    y: d.position.y,
                                    range: d.range,
                                },
                            });
                        }
                        if layer.mark_detection(d.position) {
                            new_marks.push(d.position);
                        }
                    }
                    if !new_marks.is_empty() {
                        events.push(Event {
                            t,
                            kind: EventKind::MapUpdated {
                                changes: new_marks.len(),
                            },
                        });
                        let ctx = ReplanContext {
                            t,
                            nav: &nav,
                            layer: &*layer,
                            new_marks: &new_marks,
                            detections: &detections,
                            guidance: guidance.name(),
                        };
                        if let Some(g) = hook.replan(&ctx) {
                            guidance = g;
                            events.push(Event {
                                t,
                                kind: EventKind::Replanned {
                                    guidance: guidance.name().to_string(),
                                },
                            });
                        }
                    }
                }

                // Guidance and autopilot.
                guidance_events.clear();
                setpoint = guidance.update(&nav, &mut guidance_events);
                events.extend(guidance_events.drain(..).map(|kind| Event { t, kind }));
                if !setpoint.is_finite() {
                    return Err(SimError::NonFiniteSetpoint {
                        t,
                        guidance: guidance.name().to_string(),
                        setpoint: format!("{setpoint:?}"),
                    });
                }
                cmd = autopilot.command(&setpoint, &nav, cfg.control_period)?;
                if setpoint == Setpoint::Finished && !arrived {
                    arrived = true;
                    events.push(Event {
                        t,
                        kind: EventKind::Arrival {
                            x: state.x,
                            y: state.y,
                        },
                    });
                    if cfg.stop_when_finished {
                        end = EndReason::Finished;
                        log.records
                            .push(self.record(t, &state, &nav, cmd, &setpoint, &battery));
                        break;
                    }
                }
            }

            if k.is_multiple_of(self.log_every) {
                log.records
                    .push(self.record(t, &state, &nav, cmd, &setpoint, &battery));
            }
            if k >= max_steps {
                events.push(Event {
                    t,
                    kind: EventKind::TimeLimit,
                });
                end = EndReason::TimeLimit;
                if !k.is_multiple_of(self.log_every) {
                    log.records
                        .push(self.record(t, &state, &nav, cmd, &setpoint, &battery));
                }
                break;
            }

            // Actuation: faults override the commands; an empty battery stops everything.
            let mut actual = if empty { ThrustCommand::ZERO } else { cmd };
            if let Some(s) = stuck[0] {
                actual.port = s;
            }
            if let Some(s) = stuck[1] {
                actual.starboard = s;
            }
            let params = *battery.params();
            let energy =
                self.model
                    .step_with_power(&mut state, actual, current, dt, |tp, ts| {
                        if empty { 0.0 } else { params.power(tp, ts) }
                    })?;
            k += 1;
            let t_next = k as Real * dt;
            match battery.draw(energy) {
                BatteryTransition::None => {}
                BatteryTransition::Warning => events.push(Event {
                    t: t_next,
                    kind: EventKind::BatteryWarning {
                        remaining: battery.remaining_fraction(),
                    },
                }),
                BatteryTransition::Empty => {
                    empty = true;
                    events.push(Event {
                        t: t_next,
                        kind: EventKind::BatteryEmpty,
                    });
                }
            }
            let now = world.contact(state.position(), self.vehicle.footprint_radius);
            if let Some(j) = now
                && contact != now
            {
                events.push(Event {
                    t: t_next,
                    kind: EventKind::Collision { obstacle: j },
                });
                if cfg.end_on_collision {
                    end = EndReason::Collision;
                    log.records
                        .push(self.record(t_next, &state, &nav, cmd, &setpoint, &battery));
                    break;
                }
            }
            contact = now;
            if empty && state.surge.abs() < 0.01 && state.yaw_rate.abs() < 0.01 {
                end = EndReason::BatteryDepleted;
                log.records
                    .push(self.record(t_next, &state, &nav, cmd, &setpoint, &battery));
                break;
            }
        }
        let end_time = log.records.last().map_or(0.0, |r| r.t);
        log.events = events;
        Ok(RunOutput {
            log,
            end,
            end_time,
            final_state: state,
            battery_remaining: battery.remaining_fraction(),
            energy_used_wh: battery.used_wh(),
            guidance,
        })
    }

    fn record(
        &self,
        t: Real,
        s: &VehicleState,
        nav: &GuidanceInput,
        cmd: ThrustCommand,
        setpoint: &Setpoint,
        battery: &Battery,
    ) -> LogRecord {
        let ground = s.water_velocity() + self.world.current().velocity_at(s.position());
        LogRecord {
            t,
            x: s.x,
            y: s.y,
            heading: s.yaw,
            speed: ground.norm(),
            surge: Some(s.surge),
            sway: Some(s.sway),
            yaw_rate: Some(s.yaw_rate),
            battery: Some(battery.remaining_fraction()),
            energy_wh: Some(battery.used_wh()),
            measured: Some(MeasuredRecord {
                x: nav.position.x,
                y: nav.position.y,
                heading: nav.yaw,
                speed: nav.speed,
                valid: nav.position_valid,
            }),
            command: Some(cmd),
            thrust: Some(ThrustCommand::new(s.thrust_port, s.thrust_starboard)),
            setpoint: match *setpoint {
                Setpoint::HeadingSpeed { yaw, speed } => Some(SetpointRecord {
                    heading: yaw,
                    speed,
                }),
                _ => None,
            },
        }
    }
}
