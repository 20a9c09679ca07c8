//! The mission-level simulation loop.

use crate::battery::{Battery, BatteryTransition};
use crate::config::{SimConfig, multiple};
use crate::control::Autopilot;
use crate::error::SimError;
use crate::events::{Event, EventKind, FaultKind, FaultSpec, Thruster};
use crate::guidance::{Guidance, GuidanceInput, Setpoint};
use crate::layer::{DetectionLayer, NoLayer};
use crate::log::{LogRecord, MeasuredRecord, SetpointRecord, TrajectoryLog};
use crate::model::{ThrustCommand, VehicleModel, VehicleState};
use crate::presets::VehicleConfig;
use crate::replan::{Detection, NoReplan, ReplanContext, ReplanHook, SensorKind};
use crate::sensors::{RangeReturn, RangeSensor, ScanScratch};
use crate::world::World;
use grid::{Point, Real, wrap_angle};
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::ops::ControlFlow;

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
    /// Each physics step at `t` runs, in order: faults switch; on a control step the vehicle
    /// senses (navigation, range sensors, detections into `layer`, the hook) and the guidance
    /// and autopilot choose the thrusts (control); the log records when due; then the model
    /// and battery integrate to `t + dt`. Guidance finishing, the time limit, a collision
    /// (with `end_on_collision`) or an empty battery at rest end the run.
    ///
    /// # Errors
    /// As [`Simulation::run`].
    pub fn run_with<L: DetectionLayer>(
        &self,
        guidance: Box<dyn Guidance>,
        layer: &mut L,
        hook: &mut dyn ReplanHook<L>,
    ) -> Result<RunOutput, SimError> {
        let dt = self.config.dt;
        let max_steps = (self.config.max_time / dt - 1e-9).ceil().max(0.0) as u64;
        let mut run = Run::start(self, guidance)?;
        let mut k: u64 = 0;
        let end = loop {
            let t = k as Real * dt;
            let faults = run.switch_faults(t);
            if k.is_multiple_of(self.control_every) {
                run.sense(t, faults.dropout, layer, hook);
                if let ControlFlow::Break(end) = run.control(t)? {
                    break end;
                }
            }
            if let ControlFlow::Break(end) = run.log(k, t, max_steps) {
                break end;
            }
            k += 1;
            if let ControlFlow::Break(end) = run.integrate(&faults, k as Real * dt)? {
                break end;
            }
        };
        Ok(run.finish(end))
    }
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

/// A range sensor's schedule and noise stream.
struct RangeClock {
    /// Time of the next reading, s.
    next_t: Real,
    rng: ChaCha8Rng,
}

/// What the faults active at one step change.
struct ActiveFaults {
    /// The positioning system holds its last fix.
    dropout: bool,
    /// Thrust each failed thruster delivers instead of its command, `[port, starboard]`.
    stuck: [Option<Real>; 2],
}

/// One run in progress: everything [`Simulation::run_with`] changes from step to step, with
/// one method per step of the loop.
struct Run<'s> {
    sim: &'s Simulation,
    guidance: Box<dyn Guidance>,
    autopilot: Autopilot,
    battery: Battery,
    /// The true state.
    state: VehicleState,
    /// The measured state the guidance saw last.
    nav: GuidanceInput,
    /// The last position fix (held between fixes and during a dropout).
    fix: Point,
    next_fix_t: Real,
    rng_position: ChaCha8Rng,
    rng_nav: ChaCha8Rng,
    lidar: RangeClock,
    ultrasonic: RangeClock,
    setpoint: Setpoint,
    cmd: ThrustCommand,
    log: TrajectoryLog,
    events: Vec<Event>,
    /// Whether each fault was active at the previous step.
    fault_active: Vec<bool>,
    /// Whether each obstacle has raised its detection event.
    detected: Vec<bool>,
    /// The obstacle the footprint touched after the previous step.
    contact: Option<usize>,
    /// The battery is empty: no thrust, no load.
    empty: bool,
    /// Guidance has finished once (the arrival event is raised once).
    arrived: bool,
    // Scratch buffers reused by every control step.
    scratch: ScanScratch,
    returns: Vec<RangeReturn>,
    detections: Vec<Detection>,
    new_marks: Vec<Point>,
    guidance_events: Vec<EventKind>,
}

impl<'s> Run<'s> {
    /// The state at launch: `sim`'s start state, a full battery, the launch event.
    fn start(sim: &'s Simulation, guidance: Box<dyn Guidance>) -> Result<Self, SimError> {
        let cfg = &sim.config;
        let state = VehicleState {
            surge: cfg.start.speed,
            ..VehicleState::at_rest(cfg.start.x, cfg.start.y, cfg.start.heading)
        };
        let mut log = TrajectoryLog::new();
        log.records
            .reserve(((cfg.max_time / cfg.log_period) as usize + 2).min(1 << 20));
        let battery = Battery::new(sim.vehicle.battery)?;
        let autopilot = Autopilot::new(sim.vehicle.autopilot, sim.model.clone())?;
        Ok(Self {
            guidance,
            autopilot,
            battery,
            nav: GuidanceInput::new(0.0, state.position(), state.yaw, 0.0),
            fix: Point::origin(),
            next_fix_t: 0.0,
            rng_position: rng(cfg.seed, STREAM_POSITION),
            rng_nav: rng(cfg.seed, STREAM_NAV),
            lidar: RangeClock {
                next_t: 0.0,
                rng: rng(cfg.seed, STREAM_LIDAR),
            },
            ultrasonic: RangeClock {
                next_t: 0.0,
                rng: rng(cfg.seed, STREAM_ULTRASONIC),
            },
            setpoint: Setpoint::Idle,
            cmd: ThrustCommand::ZERO,
            log,
            events: vec![Event {
                t: 0.0,
                kind: EventKind::Launch,
            }],
            fault_active: vec![false; sim.faults.len()],
            detected: vec![false; sim.world.obstacles().len()],
            contact: sim
                .world
                .contact(state.position(), sim.vehicle.footprint_radius),
            empty: false,
            arrived: false,
            scratch: ScanScratch::default(),
            returns: Vec::new(),
            detections: Vec::new(),
            new_marks: Vec::new(),
            guidance_events: Vec::new(),
            state,
            sim,
        })
    }

    /// Faults: raises the start and end events due at `t` and returns what is active.
    fn switch_faults(&mut self, t: Real) -> ActiveFaults {
        let mut active_faults = ActiveFaults {
            dropout: false,
            stuck: [None, None],
        };
        for (i, f) in self.sim.faults.iter().enumerate() {
            let active = f.active_at(t);
            if active != self.fault_active[i] {
                self.fault_active[i] = active;
                let fault = f.fault.clone();
                self.events.push(Event {
                    t,
                    kind: if active {
                        EventKind::FaultStarted { fault }
                    } else {
                        EventKind::FaultEnded { fault }
                    },
                });
            }
            if active {
                match f.fault {
                    FaultKind::PositioningDropout => active_faults.dropout = true,
                    FaultKind::ThrusterFailure { thruster, stuck_at } => {
                        active_faults.stuck[match thruster {
                            Thruster::Port => 0,
                            Thruster::Starboard => 1,
                        }] = Some(stuck_at);
                    }
                }
            }
        }
        active_faults
    }

    /// Sense: navigation, the range sensors that are due, and their detections into
    /// `layer` (calling `hook` when they change it).
    fn sense<L: DetectionLayer>(
        &mut self,
        t: Real,
        dropout: bool,
        layer: &mut L,
        hook: &mut dyn ReplanHook<L>,
    ) {
        self.navigate(t, dropout);
        self.scan(t);
        if !self.detections.is_empty() {
            self.mark_detections(t, layer, hook);
        }
    }

    /// The measured state: positioning at its own rate (sample and hold, frozen during a
    /// dropout), heading, speed over ground and yaw rate with their noise.
    fn navigate(&mut self, t: Real, dropout: bool) {
        let nav_params = &self.sim.vehicle.nav;
        let state = &self.state;
        if t + 1e-9 >= self.next_fix_t {
            if !dropout {
                let nx = nav_params.position.noise.sample(&mut self.rng_position);
                let ny = nav_params.position.noise.sample(&mut self.rng_position);
                self.fix = Point::new(state.x + nx, state.y + ny);
            }
            let position_period = 1.0 / nav_params.position.rate_hz;
            while self.next_fix_t <= t + 1e-9 {
                self.next_fix_t += position_period;
            }
        }
        let current = self.sim.world.current();
        let sog = (state.water_velocity() + current.velocity_at(state.position())).norm();
        let rng = &mut self.rng_nav;
        self.nav = GuidanceInput {
            t,
            position: self.fix,
            yaw: wrap_angle(state.yaw + nav_params.heading_noise.sample(rng)),
            speed: sog + nav_params.speed_noise.sample(rng),
            yaw_rate: state.yaw_rate + nav_params.yaw_rate_noise.sample(rng),
            position_valid: !dropout,
        };
    }

    /// Reads the range sensors that are due at `t` into `detections`, placed in the world
    /// from the measured pose.
    fn scan(&mut self, t: Real) {
        self.detections.clear();
        let pose = (self.state.x, self.state.y, self.state.yaw);
        let measured = (self.nav.position.x, self.nav.position.y, self.nav.yaw);
        for (sensor, clock, kind) in [
            (&self.sim.lidar, &mut self.lidar, SensorKind::Lidar),
            (
                &self.sim.ultrasonic,
                &mut self.ultrasonic,
                SensorKind::Ultrasonic,
            ),
        ] {
            let Some(sensor) = sensor else { continue };
            if t + 1e-9 < clock.next_t {
                continue;
            }
            while clock.next_t <= t + 1e-9 {
                clock.next_t += sensor.period();
            }
            sensor.read(
                &self.sim.world,
                pose,
                &mut clock.rng,
                &mut self.scratch,
                &mut self.returns,
            );
            let points = sensor.world_points(&self.returns, measured);
            for (r, position) in self.returns.iter().zip(points) {
                self.detections.push(Detection {
                    position,
                    range: r.range,
                    bearing: r.bearing,
                    obstacle: r.obstacle,
                    sensor: kind,
                });
            }
        }
    }

    /// Raises the first detection of each unknown obstacle, marks every detection into
    /// `layer`, and if that changed it, asks `hook` whether to replace the guidance.
    fn mark_detections<L: DetectionLayer>(
        &mut self,
        t: Real,
        layer: &mut L,
        hook: &mut dyn ReplanHook<L>,
    ) {
        let world = &self.sim.world;
        self.new_marks.clear();
        for d in &self.detections {
            if !world.is_known(d.obstacle) && !self.detected[d.obstacle] {
                self.detected[d.obstacle] = true;
                self.events.push(Event {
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
                self.new_marks.push(d.position);
            }
        }
        if self.new_marks.is_empty() {
            return;
        }
        self.events.push(Event {
            t,
            kind: EventKind::MapUpdated {
                changes: self.new_marks.len(),
            },
        });
        let ctx = ReplanContext {
            t,
            nav: &self.nav,
            layer: &*layer,
            new_marks: &self.new_marks,
            detections: &self.detections,
            guidance: self.guidance.name(),
        };
        if let Some(g) = hook.replan(&ctx) {
            self.guidance = g;
            self.events.push(Event {
                t,
                kind: EventKind::Replanned {
                    guidance: self.guidance.name().to_string(),
                },
            });
        }
    }

    /// Control: the guidance's setpoint for the measured state and the autopilot's thrusts.
    /// Guidance finishing raises the arrival event once and, with `stop_when_finished`, ends
    /// the run with a last record.
    fn control(&mut self, t: Real) -> Result<ControlFlow<EndReason>, SimError> {
        self.guidance_events.clear();
        self.setpoint = self.guidance.update(&self.nav, &mut self.guidance_events);
        self.events
            .extend(self.guidance_events.drain(..).map(|kind| Event { t, kind }));
        if !self.setpoint.is_finite() {
            return Err(SimError::NonFiniteSetpoint {
                t,
                guidance: self.guidance.name().to_string(),
                setpoint: format!("{:?}", self.setpoint),
            });
        }
        let period = self.sim.config.control_period;
        self.cmd = self.autopilot.command(&self.setpoint, &self.nav, period)?;
        if self.setpoint == Setpoint::Finished && !self.arrived {
            self.arrived = true;
            self.events.push(Event {
                t,
                kind: EventKind::Arrival {
                    x: self.state.x,
                    y: self.state.y,
                },
            });
            if self.sim.config.stop_when_finished {
                return Ok(self.end(EndReason::Finished, t));
            }
        }
        Ok(ControlFlow::Continue(()))
    }

    /// Log: a record every `log_period`; at step `max_steps` the time-limit event and a last
    /// record end the run.
    fn log(&mut self, k: u64, t: Real, max_steps: u64) -> ControlFlow<EndReason> {
        let due = k.is_multiple_of(self.sim.log_every);
        if due {
            self.log.records.push(self.record(t));
        }
        if k < max_steps {
            return ControlFlow::Continue(());
        }
        self.events.push(Event {
            t,
            kind: EventKind::TimeLimit,
        });
        if due {
            ControlFlow::Break(EndReason::TimeLimit)
        } else {
            self.end(EndReason::TimeLimit, t)
        }
    }

    /// Integrate: one physics step to `t_next` under the commanded thrusts (failed thrusters
    /// hold their stuck values; an empty battery gives none), then the battery's transitions,
    /// a new contact, and the vehicle at rest on an empty battery, which end the run as
    /// configured.
    fn integrate(
        &mut self,
        faults: &ActiveFaults,
        t_next: Real,
    ) -> Result<ControlFlow<EndReason>, SimError> {
        let sim = self.sim;
        let empty = self.empty;
        let mut actual = if empty { ThrustCommand::ZERO } else { self.cmd };
        if let Some(s) = faults.stuck[0] {
            actual.port = s;
        }
        if let Some(s) = faults.stuck[1] {
            actual.starboard = s;
        }
        let params = *self.battery.params();
        let energy = sim.model.step_with_power(
            &mut self.state,
            actual,
            sim.world.current(),
            sim.config.dt,
            |tp, ts| if empty { 0.0 } else { params.power(tp, ts) },
        )?;
        match self.battery.draw(energy) {
            BatteryTransition::None => {}
            BatteryTransition::Warning => self.events.push(Event {
                t: t_next,
                kind: EventKind::BatteryWarning {
                    remaining: self.battery.remaining_fraction(),
                },
            }),
            BatteryTransition::Empty => {
                self.empty = true;
                self.events.push(Event {
                    t: t_next,
                    kind: EventKind::BatteryEmpty,
                });
            }
        }
        let now = sim
            .world
            .contact(self.state.position(), sim.vehicle.footprint_radius);
        if let Some(j) = now
            && self.contact != now
        {
            self.events.push(Event {
                t: t_next,
                kind: EventKind::Collision { obstacle: j },
            });
            if sim.config.end_on_collision {
                return Ok(self.end(EndReason::Collision, t_next));
            }
        }
        self.contact = now;
        let s = &self.state;
        if self.empty && s.surge.abs() < 0.01 && s.yaw_rate.abs() < 0.01 {
            return Ok(self.end(EndReason::BatteryDepleted, t_next));
        }
        Ok(ControlFlow::Continue(()))
    }

    /// Ends the run for `reason` with a last record at `t`.
    fn end(&mut self, reason: EndReason, t: Real) -> ControlFlow<EndReason> {
        self.log.records.push(self.record(t));
        ControlFlow::Break(reason)
    }

    /// The log record of the current state at `t`.
    fn record(&self, t: Real) -> LogRecord {
        let s = &self.state;
        let nav = &self.nav;
        let battery = &self.battery;
        let ground = s.water_velocity() + self.sim.world.current().velocity_at(s.position());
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
            command: Some(self.cmd),
            thrust: Some(ThrustCommand::new(s.thrust_port, s.thrust_starboard)),
            setpoint: match self.setpoint {
                Setpoint::HeadingSpeed { yaw, speed } => Some(SetpointRecord {
                    heading: yaw,
                    speed,
                }),
                _ => None,
            },
        }
    }

    /// The output of a run that ended for `end`.
    fn finish(self, end: EndReason) -> RunOutput {
        let mut log = self.log;
        let end_time = log.records.last().map_or(0.0, |r| r.t);
        log.events = self.events;
        RunOutput {
            log,
            end,
            end_time,
            final_state: self.state,
            battery_remaining: self.battery.remaining_fraction(),
            energy_used_wh: self.battery.used_wh(),
            guidance: self.guidance,
        }
    }
}
