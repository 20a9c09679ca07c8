//! Simulation of a differential-thrust marine vehicle that drives missions, senses, and logs.
//!
//! Every public item lives at the crate root (`vehicle_sim::Simulation`); the modules are
//! private and arranged by topic. The principal pieces:
//!
//! - [`Simulation`]: the mission loop. Built from a [`SimConfig`] (time step, periods, seed,
//!   start), a [`VehicleConfig`] (model, autopilot, battery, sensors; presets
//!   [`VehicleConfig::tupps`], [`VehicleConfig::tupps_v2`], [`VehicleConfig::survey_asv`],
//!   [`VehicleConfig::remus100`]) and a [`World`] (true obstacles, known or not, and the
//!   [`Current`]). [`Simulation::run`] and [`Simulation::run_with`] return a [`RunOutput`]
//!   holding the [`TrajectoryLog`].
//! - [`Guidance`]: the trait planners implement to drive the vehicle from outside, answering
//!   each [`GuidanceInput`] (measured state) with a [`Setpoint`]. Built in:
//!   [`WaypointGuidance`], [`LineOfSight`] track following, [`StationKeeping`],
//!   [`FieldGuidance`] over any [`HeadingField`] such as a [`HeadingSpeedMatrix`] (the hybrid
//!   planner's output), [`GuidanceSequence`], and the [`lawnmower`] survey generator.
//! - [`VehicleModel`]: the 3-DOF dynamic model ([`DynamicParams`], whose docs give the
//!   equations, RK4; or derived from a [`PerformanceSpec`]) or the uSimMarine-style kinematic
//!   model ([`KinematicParams`]), both stepping a [`VehicleState`] (body frame documented
//!   there) under a [`ThrustCommand`].
//! - [`Autopilot`]: PID or bang-bang heading control, PID speed control with feedforward and
//!   thrust [`allocate`]ion.
//! - Sensing: [`NavSensorParams`], [`LidarParams`], [`UltrasonicParams`], detections into the
//!   world frame by [`sensor_to_world`] (dissertation eqs. 3.8-3.11) and into a
//!   [`DetectionLayer`]; the [`ReplanHook`] may swap the guidance when the layer changes.
//! - [`BatteryParams`], [`Event`]s, injected [`FaultSpec`]s, and the CSV [`TrajectoryLog`]
//!   whose columns ([`LOG_COLUMNS`]) are documented there.
//!
//! Frame and units are the [`grid`] crate's: x east, y north, metres, seconds, headings in
//! radians counter-clockwise from east (logs also carry compass degrees).
//!
//! # Example
//!
//! ```
//! use grid::Point;
//! use vehicle_sim::{
//!     EndReason, EventKind, SimConfig, Simulation, VehicleConfig, WaypointGuidance,
//!     WaypointParams, World,
//! };
//!
//! // TUPPS in an empty tank, visiting two waypoints.
//! let sim = Simulation::new(
//!     SimConfig { max_time: 120.0, seed: 7, ..SimConfig::default() },
//!     VehicleConfig::tupps(),
//!     World::new(),
//! )?;
//! let route = vec![Point::new(8.0, 0.0), Point::new(8.0, 6.0)];
//! let guidance = WaypointGuidance::new(route, WaypointParams::default())?;
//! let out = sim.run(Box::new(guidance))?;
//! assert_eq!(out.end, EndReason::Finished);
//! let reached = out.log.events.iter()
//!     .filter(|e| matches!(e.kind, EventKind::WaypointReached { .. }))
//!     .count();
//! assert_eq!(reached, 2);
//! // The CSV log reads back to the same records.
//! let csv = out.log.to_csv_string()?;
//! let back = vehicle_sim::TrajectoryLog::read_csv(csv.as_bytes())?;
//! assert_eq!(back, out.log);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # Features
//!
//! - Fixed-step integration: the same inputs give bit-identical trajectories; one seeded
//!   ChaCha8 stream per noise source.
//! - Exact ray casts against the true parry shapes with an angular broad phase.
//! - Faults (thruster failure, positioning dropout) at given times; battery warning and
//!   depletion; collision events.
//!
//! # Layout
//!
//! A run's data path, one source file per stop: `config.rs` ([`SimConfig`]) and
//! `presets.rs` ([`VehicleConfig`]) set it up, `world.rs` holds the truth; `sim.rs` runs
//! the loop, one method per step of a run in progress: faults switch, then *sense*
//! (`sensors.rs` for navigation and range readings, `layer.rs` and `replan.rs` for
//! detections and the [`ReplanHook`]), *control* (`guidance.rs`, `field.rs`, `survey.rs`
//! for the setpoint, `control.rs` for the thrusts), *log* (`log.rs`) and *integrate*
//! (`model/` for the vehicle, `battery.rs`, `current.rs`). `events.rs` and `error.rs` are
//! shared by all. The model is split by topic: `thrust.rs`, `state.rs`, `dynamic.rs`,
//! `performance.rs` and `kinematic.rs`, with [`VehicleModel`] in `model/mod.rs`.
#![deny(missing_docs)]

mod battery;
mod config;
mod control;
mod current;
mod error;
mod events;
mod field;
mod guidance;
mod layer;
mod log;
mod model;
mod presets;
mod replan;
mod sensors;
mod sim;
mod survey;
mod world;

pub use battery::{Battery, BatteryParams, BatteryTransition};
pub use config::{SimConfig, StartState};
pub use control::{
    Autopilot, AutopilotParams, BangBangParams, HeadingControl, Pid, PidParams, allocate,
};
pub use current::{Current, GriddedCurrent};
pub use error::SimError;
pub use events::{Event, EventKind, FaultKind, FaultSpec, Thruster};
pub use field::{
    FieldGuidance, FieldGuidanceParams, FieldInterpolation, FieldSample, HeadingField,
    HeadingSpeedMatrix,
};
pub use guidance::{
    Guidance, GuidanceInput, GuidanceSequence, LineOfSight, LosParams, Setpoint, StationKeeping,
    StationKeepingParams, WaypointGuidance, WaypointParams,
};
pub use layer::{DetectionLayer, NoLayer};
pub use log::{LOG_COLUMNS, LogError, LogRecord, MeasuredRecord, SetpointRecord, TrajectoryLog};
pub use model::{
    DynamicModel, DynamicParams, KinematicModel, KinematicParams, ModelParams, PerformanceSpec,
    ThrustCommand, VehicleModel, VehicleState,
};
pub use presets::VehicleConfig;
pub use replan::{Detection, NoReplan, ReplanContext, ReplanHook, SensorKind};
pub use sensors::{
    LidarParams, Mount, NavSensorParams, NoiseModel, PositionSensorParams, RangeReturn,
    RangeSensor, ScanScratch, UltrasonicParams, sensor_to_world,
};
pub use sim::{EndReason, RunOutput, Simulation};
pub use survey::{LawnmowerParams, Survey, TurnStyle, lawnmower};
pub use world::{BeamFan, RayHit, World};
