//! The mission loop: reproducibility, faults, collisions, bad setpoints, configuration.

use crate::{config, quiet_tupps};
use grid::{Obstacle, Point, Real};
use vehicle_sim::{
    EndReason, EventKind, FaultKind, FaultSpec, Guidance, GuidanceInput, LidarParams, Setpoint,
    SimConfig, SimError, Simulation, StartState, ThrustCommand, Thruster, VehicleConfig,
    WaypointGuidance, WaypointParams, World,
};

fn busy_world() -> World {
    World::from_obstacles(
        &[Obstacle::Rectangle {
            min: [-1.0, -1.0],
            max: [19.0, -0.5],
        }],
        &[
            Obstacle::Circle {
                center: [9.0, 1.5],
                radius: 0.8,
            },
            Obstacle::RotatedRectangle {
                center: [5.0, 8.0],
                size: [3.0, 1.0],
                angle: 0.5,
            },
        ],
    )
    .unwrap()
}

fn route() -> Box<dyn Guidance> {
    Box::new(
        WaypointGuidance::new(
            vec![
                Point::new(14.0, 4.0),
                Point::new(14.0, 10.0),
                Point::new(2.0, 10.0),
            ],
            WaypointParams::default(),
        )
        .unwrap(),
    )
}

fn noisy_sim(seed: u64) -> Simulation {
    Simulation::new(
        SimConfig {
            seed,
            start: StartState {
                x: 1.0,
                y: 1.0,
                ..StartState::default()
            },
            ..config(150.0)
        },
        VehicleConfig::tupps(),
        busy_world(),
    )
    .unwrap()
}

#[test]
fn same_seed_gives_a_bit_identical_log() {
    let a = noisy_sim(11)
        .run(route())
        .unwrap()
        .log
        .to_csv_string()
        .unwrap();
    let b = noisy_sim(11)
        .run(route())
        .unwrap()
        .log
        .to_csv_string()
        .unwrap();
    assert_eq!(a, b);
    // The same setup run twice from one Simulation too.
    let sim = noisy_sim(11);
    let c = sim.run(route()).unwrap().log.to_csv_string().unwrap();
    assert_eq!(a, c);
    let d = noisy_sim(12)
        .run(route())
        .unwrap()
        .log
        .to_csv_string()
        .unwrap();
    assert_ne!(a, d);
    // The noise is there: measured and true positions differ.
    let log = noisy_sim(11).run(route()).unwrap().log;
    assert!(log.records.iter().any(|r| r.measured.unwrap().x != r.x));
}

#[test]
fn a_failed_thruster_stops_delivering_thrust() {
    let sim = Simulation::new(config(30.0), quiet_tupps(), World::new())
        .unwrap()
        .with_faults(vec![FaultSpec {
            at: 5.0,
            duration: None,
            fault: FaultKind::ThrusterFailure {
                thruster: Thruster::Port,
                stuck_at: 0.0,
            },
        }])
        .unwrap();
    let g = WaypointGuidance::new(vec![Point::new(50.0, 0.0)], WaypointParams::default()).unwrap();
    let out = sim.run(Box::new(g)).unwrap();
    let started = out
        .log
        .events
        .iter()
        .find(|e| e.kind.tag() == "fault_started")
        .unwrap();
    assert_eq!(started.t, 5.0);
    for r in &out.log.records {
        let port = r.thrust.unwrap().port;
        if r.t > 6.0 {
            // Lag 0.08 s: after a second the dead thruster is at zero.
            assert!(port.abs() < 1e-5, "t = {}: {port}", r.t);
        } else if r.t > 1.0 && r.t < 5.0 {
            assert!(port > 0.3);
        }
    }
    // With one thruster the vehicle cannot hold its course: it circles.
    assert!(out.final_state.y.abs() > 1.0 || out.final_state.x < 10.0);
}

#[test]
fn positioning_dropout_freezes_the_fix() {
    let sim = Simulation::new(
        config(30.0),
        VehicleConfig {
            lidar: None,
            ..VehicleConfig::tupps()
        },
        World::new(),
    )
    .unwrap()
    .with_faults(vec![FaultSpec {
        at: 10.0,
        duration: Some(5.0),
        fault: FaultKind::PositioningDropout,
    }])
    .unwrap();
    let g = WaypointGuidance::new(vec![Point::new(50.0, 0.0)], WaypointParams::default()).unwrap();
    let out = sim.run(Box::new(g)).unwrap();
    let tags: Vec<(Real, &str)> = out.log.events.iter().map(|e| (e.t, e.kind.tag())).collect();
    assert!(tags.contains(&(10.0, "fault_started")) && tags.contains(&(15.0, "fault_ended")));
    let during: Vec<_> = out
        .log
        .records
        .iter()
        .filter(|r| r.t >= 10.0 && r.t < 15.0)
        .collect();
    assert_eq!(during.len(), 50);
    let first = during[0].measured.unwrap();
    for r in &during {
        let m = r.measured.unwrap();
        assert!(!m.valid && m.x == first.x && m.y == first.y);
    }
    // The vehicle kept moving; the fix resumes after.
    assert!(during.last().unwrap().x - during[0].x > 2.0);
    let after = out.log.records.iter().find(|r| r.t >= 15.2).unwrap();
    assert!(after.measured.unwrap().valid && (after.measured.unwrap().x - after.x).abs() < 0.03);
}

struct Fixed(Setpoint);
impl Guidance for Fixed {
    fn name(&self) -> &str {
        "fixed"
    }
    fn update(&mut self, _: &GuidanceInput, _: &mut Vec<EventKind>) -> Setpoint {
        self.0
    }
}

#[test]
fn bad_setpoints_are_errors_extreme_ones_saturate() {
    let sim = Simulation::new(config(10.0), quiet_tupps(), World::new()).unwrap();
    let nan_heading = Fixed(Setpoint::HeadingSpeed {
        yaw: Real::NAN,
        speed: 1.0,
    });
    assert!(matches!(
        sim.run(Box::new(nan_heading)),
        Err(SimError::NonFiniteSetpoint { .. })
    ));
    let inf_speed = Fixed(Setpoint::HeadingSpeed {
        yaw: 0.0,
        speed: Real::INFINITY,
    });
    assert!(matches!(
        sim.run(Box::new(inf_speed)),
        Err(SimError::NonFiniteSetpoint { .. })
    ));
    let nan_thrust = Fixed(Setpoint::Thrust(ThrustCommand::new(0.0, Real::NAN)));
    assert!(sim.run(Box::new(nan_thrust)).is_err());
    // Huge but finite requests saturate: full thrust, never NaN.
    let huge = Fixed(Setpoint::HeadingSpeed {
        yaw: 1e6,
        speed: 1e12,
    });
    let out = sim.run(Box::new(huge)).unwrap();
    assert!(out.final_state.is_finite());
    for r in &out.log.records {
        let c = r.command.unwrap();
        assert!(c.port.abs() <= 1.0 && c.starboard.abs() <= 1.0);
    }
    let raw = Fixed(Setpoint::Thrust(ThrustCommand::new(Real::INFINITY, -1e300)));
    let out = sim.run(Box::new(raw)).unwrap();
    assert_eq!(
        out.log.records[5].command,
        Some(ThrustCommand::new(1.0, -1.0))
    );
}

#[test]
fn collisions_are_events_and_can_end_the_run() {
    let wall = World::from_obstacles(
        &[Obstacle::Rectangle {
            min: [5.0, -5.0],
            max: [6.0, 5.0],
        }],
        &[],
    )
    .unwrap();
    let ahead = || -> Box<dyn Guidance> {
        Box::new(
            WaypointGuidance::new(vec![Point::new(20.0, 0.0)], WaypointParams::default()).unwrap(),
        )
    };
    let cfg = SimConfig {
        end_on_collision: true,
        ..config(60.0)
    };
    let out = Simulation::new(cfg, quiet_tupps(), wall.clone())
        .unwrap()
        .run(ahead())
        .unwrap();
    assert_eq!(out.end, EndReason::Collision);
    let hit = out
        .log
        .events
        .iter()
        .find(|e| e.kind.tag() == "collision")
        .unwrap();
    assert!(matches!(hit.kind, EventKind::Collision { obstacle: 0 }));
    // The footprint (0.45 m) touched the face at x = 5.
    assert!(
        (out.final_state.x - (5.0 - 0.45)).abs() < 0.02,
        "{}",
        out.final_state.x
    );
    // Obstacles are not solid: without `end_on_collision` the vehicle passes through, and
    // the event is raised once for the contact.
    let out = Simulation::new(config(60.0), quiet_tupps(), wall)
        .unwrap()
        .run(ahead())
        .unwrap();
    assert_eq!(out.end, EndReason::Finished);
    assert_eq!(
        out.log
            .events
            .iter()
            .filter(|e| e.kind.tag() == "collision")
            .count(),
        1
    );
}

#[test]
fn arrival_is_raised_once_when_the_run_continues() {
    let cfg = SimConfig {
        stop_when_finished: false,
        ..config(40.0)
    };
    let sim = Simulation::new(cfg, quiet_tupps(), World::new()).unwrap();
    let g = WaypointGuidance::new(vec![Point::new(5.0, 0.0)], WaypointParams::default()).unwrap();
    let out = sim.run(Box::new(g)).unwrap();
    assert_eq!(out.end, EndReason::TimeLimit);
    let arrivals = out
        .log
        .events
        .iter()
        .filter(|e| e.kind.tag() == "arrival")
        .count();
    assert_eq!(arrivals, 1);
    // After arriving the thrusters stop and the vehicle coasts to rest.
    assert!(out.final_state.surge.abs() < 0.05);
}

#[test]
fn time_limit_and_fixed_rate() {
    let sim = Simulation::new(
        SimConfig {
            log_period: 0.5,
            max_time: 12.25,
            ..SimConfig::default()
        },
        quiet_tupps(),
        World::new(),
    )
    .unwrap();
    let out = sim.run(Box::new(Fixed(Setpoint::Idle))).unwrap();
    assert_eq!(out.end, EndReason::TimeLimit);
    let ts: Vec<Real> = out.log.records.iter().map(|r| r.t).collect();
    assert_eq!(ts.len(), 26);
    assert_eq!(*ts.last().unwrap(), 12.25);
    assert!(
        ts[..25]
            .iter()
            .enumerate()
            .all(|(i, &t)| (t - 0.5 * i as Real).abs() < 1e-9)
    );
    assert_eq!(out.log.events.last().unwrap().kind, EventKind::TimeLimit);
    assert_eq!(out.log.events[0].kind, EventKind::Launch);
}

#[test]
fn invalid_configuration_is_an_error() {
    let bad = SimConfig {
        control_period: 0.015,
        ..SimConfig::default()
    };
    let e = Simulation::new(bad, quiet_tupps(), World::new()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "invalid sim.control_period = 0.015: must be a whole multiple of dt = 0.01"
    );
    let coarse = SimConfig {
        dt: 1.0,
        control_period: 1.0,
        log_period: 1.0,
        ..SimConfig::default()
    };
    let e = Simulation::new(coarse, quiet_tupps(), World::new()).unwrap_err();
    assert!(
        e.to_string().starts_with(
            "invalid sim.dt = 1: must be at most the vehicle's fastest time constant, 0.5"
        ),
        "{e}"
    );
    let bad = SimConfig {
        dt: -1.0,
        ..SimConfig::default()
    };
    assert!(Simulation::new(bad, quiet_tupps(), World::new()).is_err());
    let bad_vehicle = VehicleConfig {
        lidar: Some(LidarParams {
            resolution: 0.0,
            ..LidarParams::default()
        }),
        ..VehicleConfig::tupps()
    };
    assert!(matches!(
        Simulation::new(SimConfig::default(), bad_vehicle, World::new()),
        Err(SimError::InvalidParameter { .. })
    ));
    let fault = FaultSpec {
        at: 1.0,
        duration: None,
        fault: FaultKind::ThrusterFailure {
            thruster: Thruster::Port,
            stuck_at: Real::NAN,
        },
    };
    assert!(
        Simulation::new(SimConfig::default(), quiet_tupps(), World::new())
            .unwrap()
            .with_faults(vec![fault])
            .is_err()
    );
    let mut w = World::new();
    assert!(matches!(
        w.add_obstacle(
            Obstacle::Circle {
                center: [0.0, 0.0],
                radius: -1.0
            },
            false
        ),
        Err(SimError::Obstacle { index: 0, .. })
    ));
}

#[test]
fn presets_fly_their_missions() {
    // Each preset reaches a waypoint 5 lengths away at a sensible speed.
    for (v, speed) in [
        (VehicleConfig::survey_asv(), 1.5),
        (VehicleConfig::remus100(), 1.0),
        (VehicleConfig::tupps_v2(), 0.5),
        (
            VehicleConfig {
                name: "TUPPS kinematic".into(),
                model: vehicle_sim::ModelParams::Kinematic(vehicle_sim::KinematicParams::tupps()),
                ..VehicleConfig::tupps()
            },
            0.5,
        ),
    ] {
        let d = 10.0 * v.length;
        let sim = Simulation::new(config(300.0), v.clone(), World::new()).unwrap();
        let g = WaypointGuidance::new(
            vec![Point::new(d, d)],
            WaypointParams {
                speed,
                acceptance_radius: v.length,
                ..WaypointParams::default()
            },
        )
        .unwrap();
        let out = sim.run(Box::new(g)).unwrap();
        assert_eq!(out.end, EndReason::Finished, "{}", v.name);
        let travel = d * std::f64::consts::SQRT_2 / speed;
        assert!(
            out.end_time < travel * 1.3 + 10.0,
            "{}: {} s",
            v.name,
            out.end_time
        );
    }
}

#[test]
fn configurations_load_from_toml() {
    let text = r#"
        name = "TUPPS tuned"
        footprint_radius = 0.5
        lidar = { max_range = 8.0, resolution = 0.0174533 }
        [model]
        kind = "dynamic"
        max_thrust = 6.0
        sway = true
        [autopilot.heading]
        kind = "bang-bang"
        deadband = 0.1
        [battery]
        capacity_wh = 60.0
        [nav.position]
        noise = { kind = "gaussian", sigma = 0.5 }
    "#;
    let v: VehicleConfig = toml::from_str(text).unwrap();
    v.validate().unwrap();
    assert_eq!(v.name, "TUPPS tuned");
    assert!(
        matches!(v.model, vehicle_sim::ModelParams::Dynamic(p) if p.max_thrust == 6.0 && p.sway)
    );
    assert!(
        matches!(v.autopilot.heading, vehicle_sim::HeadingControl::BangBang(b) if b.deadband == 0.1)
    );
    assert_eq!(v.battery.capacity_wh, 60.0);
    assert_eq!(v.battery.hotel_power_w, 20.0); // defaults fill the rest
    assert_eq!(v.lidar.unwrap().max_range, 8.0);
    // Unknown fields are errors that name the field.
    let e = toml::from_str::<VehicleConfig>("[battery]\ncapacity = 1.0\n").unwrap_err();
    assert!(e.to_string().contains("capacity"), "{e}");
    let e =
        toml::from_str::<VehicleConfig>("[model]\nkind = \"dynamic\"\nmas = 1.0\n").unwrap_err();
    assert!(e.to_string().contains("mas"), "{e}");
    let cfg: SimConfig = toml::from_str("dt = 0.02\nseed = 9\n[start]\nx = 3.0\n").unwrap();
    assert_eq!(
        (cfg.dt, cfg.seed, cfg.start.x, cfg.max_time),
        (0.02, 9, 3.0, 600.0)
    );
    let faults: Vec<FaultSpec> = toml::from_str::<std::collections::BTreeMap<String, Vec<FaultSpec>>>(
        "[[f]]\nat = 5.0\nfault = { kind = \"thruster_failure\", thruster = \"port\", stuck_at = 0.0 }\n[[f]]\nat = 8.0\nduration = 2.0\nfault = { kind = \"positioning_dropout\" }\n",
    )
    .unwrap()
    .remove("f")
    .unwrap();
    assert_eq!(faults.len(), 2);
    assert_eq!(faults[1].duration, Some(2.0));
}

#[test]
fn a_gridded_current_drifts_the_vehicle_by_position() {
    use vehicle_sim::{Current, GriddedCurrent};
    // Current 0.2 m/s north west of x = 5, none east of x = 15, linear between.
    let geo = grid::GridGeometry::new(Point::new(0.0, -50.0), 10.0, 2, 10).unwrap();
    let v: Vec<[Real; 2]> = (0..20)
        .map(|i| if i % 2 == 0 { [0.0, 0.2] } else { [0.0, 0.0] })
        .collect();
    let current = Current::Gridded(GriddedCurrent::new(geo, v).unwrap());
    let world = World::new().with_current(current).unwrap();
    let idle = || -> Box<dyn Guidance> { Box::new(Fixed(Setpoint::Idle)) };
    for (x, expected) in [(2.0, 0.2), (10.0, 0.1), (18.0, 0.0)] {
        let cfg = SimConfig {
            start: StartState {
                x,
                ..StartState::default()
            },
            ..config(50.0)
        };
        let out = Simulation::new(cfg, quiet_tupps(), world.clone())
            .unwrap()
            .run(idle())
            .unwrap();
        assert!(
            (out.final_state.y - expected * 50.0).abs() < 1e-9,
            "x = {x}: {}",
            out.final_state.y
        );
        assert!((out.final_state.x - x).abs() < 1e-12);
        assert!((out.log.records[10].speed - expected).abs() < 1e-12);
    }
}
