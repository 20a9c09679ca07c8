//! A full trajectory pinned bit for bit.
//!
//! This is a snapshot, not a reference: `data/snapshot_mission.csv` is the log the code wrote
//! before `Simulation::run_with` was split into sense / control / integrate / log steps
//! (issue 11), recorded to guard that refactor and any later one that must keep behaviour.
//! The mission exercises every part of the loop: navigation noise (positioning at its own
//! rate, heading, speed, yaw rate), a noisy lidar and ultrasonic fan, a uniform current, a
//! thruster failure and a positioning dropout with end times, a detection layer, a replan
//! hook that swaps the guidance, waypoint and arrival events, a collision while drifting,
//! a battery warning, an empty battery and the run ending at rest.
//!
//! Recorded on x86_64 Linux, where it runs: the trajectory goes through libm's `sin`, `cos`
//! and `exp`, which other platforms may round differently in the last bit.
//!
//! Every number of the CSV is written in Rust's shortest round-trip form, so equal text is
//! equal bits. On a mismatch the test writes the new log next to the build's other scratch
//! files and names the first line that differs; re-record only for an intended change of
//! behaviour, and say so in the commit.

use crate::config;
use grid::{CellState, GridGeometry, Obstacle, OccupancyGrid, Point};
use vehicle_sim::{
    BatteryParams, Current, EndReason, FaultKind, FaultSpec, Guidance, LidarParams, ReplanContext,
    RunOutput, SimConfig, Simulation, StartState, Thruster, UltrasonicParams, VehicleConfig,
    WaypointGuidance, WaypointParams, World,
};

const SNAPSHOT: &str = include_str!("data/snapshot_mission.csv");

fn tank() -> World {
    let walls = [
        ([-0.5, -0.5], [18.5, 0.0]),
        ([-0.5, 12.0], [18.5, 12.5]),
        ([-0.5, 0.0], [0.0, 12.0]),
        ([18.0, 0.0], [18.5, 12.0]),
    ]
    .map(|(min, max)| Obstacle::Rectangle { min, max });
    let unknown = [
        Obstacle::Circle {
            center: [9.0, 6.0],
            radius: 1.0,
        },
        Obstacle::RotatedRectangle {
            center: [15.0, 3.0],
            size: [2.0, 0.6],
            angle: 0.4,
        },
    ];
    World::from_obstacles(&walls, &unknown)
        .unwrap()
        .with_current(Current::Uniform {
            velocity: [0.03, -0.05],
        })
        .unwrap()
}

fn run() -> RunOutput {
    let vehicle = VehicleConfig {
        lidar: Some(LidarParams {
            max_range: 4.0,
            ..LidarParams::default()
        }),
        ultrasonic: Some(UltrasonicParams::default()),
        battery: BatteryParams {
            capacity_wh: 0.42,
            ..BatteryParams::default()
        },
        ..VehicleConfig::tupps()
    };
    let sim = Simulation::new(
        SimConfig {
            log_period: 0.5,
            seed: 2024,
            start: StartState {
                x: 2.0,
                y: 6.0,
                heading: 0.1,
                speed: 0.2,
            },
            stop_when_finished: false,
            ..config(200.0)
        },
        vehicle,
        tank(),
    )
    .unwrap()
    .with_faults(vec![
        FaultSpec {
            at: 4.0,
            duration: Some(3.0),
            fault: FaultKind::ThrusterFailure {
                thruster: Thruster::Port,
                stuck_at: 0.3,
            },
        },
        FaultSpec {
            at: 10.0,
            duration: Some(2.5),
            fault: FaultKind::PositioningDropout,
        },
    ])
    .unwrap();
    // The dynamic layer starts as the a-priori map: the walls are occupied.
    let geo = GridGeometry::new(Point::new(-1.0, -1.0), 0.5, 40, 28).unwrap();
    let mut layer = OccupancyGrid::new(geo, CellState::Free).unwrap();
    for i in 0..geo.len() {
        let c = geo.cell(i);
        let p = geo.cell_center(c);
        if !(0.0..18.0).contains(&p.x) || !(0.0..12.0).contains(&p.y) {
            layer.set_state(c, CellState::Occupied);
        }
    }
    let mut replans = 0;
    let mut hook = |ctx: &ReplanContext<'_, OccupancyGrid>| -> Option<Box<dyn Guidance>> {
        if replans > 0 || !ctx.detections.iter().any(|d| d.obstacle == 4) {
            return None;
        }
        replans += 1;
        let detour = vec![
            Point::new(7.0, 9.0),
            Point::new(11.0, 9.0),
            Point::new(16.0, 6.0),
            Point::new(17.0, 1.0),
        ];
        Some(Box::new(
            WaypointGuidance::new(detour, WaypointParams::default()).unwrap(),
        ))
    };
    let direct = WaypointGuidance::new(
        vec![Point::new(16.0, 6.0), Point::new(17.0, 1.0)],
        WaypointParams::default(),
    )
    .unwrap();
    sim.run_with(Box::new(direct), &mut layer, &mut hook)
        .unwrap()
}

/// The first line where `actual` and `expected` differ, 1-based, with both lines.
fn first_difference<'a>(actual: &'a str, expected: &'a str) -> Option<(usize, &'a str, &'a str)> {
    let (mut a, mut e) = (actual.lines(), expected.lines());
    (1..).find_map(|n| match (a.next(), e.next()) {
        (None, None) => Some(None),
        (x, y) if x == y => None,
        (x, y) => Some(Some((n, x.unwrap_or("<end>"), y.unwrap_or("<end>")))),
    })?
}

#[test]
#[cfg_attr(
    not(all(target_arch = "x86_64", target_os = "linux")),
    ignore = "recorded on x86_64 Linux; another libm may round sin, cos or exp differently"
)]
fn seeded_mission_matches_the_pre_refactor_snapshot() {
    let out = run();
    let csv = out.log.to_csv_string().unwrap();
    if let Some((line, actual, expected)) = first_difference(&csv, SNAPSHOT) {
        let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("snapshot_mission.csv");
        std::fs::write(&path, &csv).unwrap();
        panic!(
            "the log differs from tests/data/snapshot_mission.csv at line {line} (new log \
             written to {}):\n  now: {actual}\n  was: {expected}",
            path.display()
        );
    }
    // The run's summary is the last record's state.
    assert_eq!(out.end, EndReason::BatteryDepleted);
    let last = out.log.records.last().unwrap();
    assert_eq!(out.end_time.to_bits(), last.t.to_bits());
    let s = out.final_state;
    for (got, logged) in [
        (s.x, last.x),
        (s.y, last.y),
        (s.yaw, last.heading),
        (s.surge, last.surge.unwrap()),
        (s.sway, last.sway.unwrap()),
        (s.yaw_rate, last.yaw_rate.unwrap()),
        (s.thrust_port, last.thrust.unwrap().port),
        (s.thrust_starboard, last.thrust.unwrap().starboard),
        (out.battery_remaining, last.battery.unwrap()),
        (out.energy_used_wh, last.energy_wh.unwrap()),
    ] {
        assert_eq!(got.to_bits(), logged.to_bits());
    }
    // The mission still exercises what the module docs promise it does.
    let tags: Vec<&str> = out.log.events.iter().map(|e| e.kind.tag()).collect();
    for tag in [
        "launch",
        "fault_started",
        "fault_ended",
        "obstacle_detected",
        "map_updated",
        "replanned",
        "waypoint_reached",
        "battery_warning",
        "arrival",
        "collision",
        "battery_empty",
    ] {
        assert!(tags.contains(&tag), "no {tag} event");
    }
    assert_eq!(out.guidance.name(), "waypoints");
}
