//! A 10-minute TUPPS tank mission end to end: 100 Hz physics, 10 Hz control, a 360-beam
//! lidar at 10 Hz marking an occupancy grid, noisy navigation, a lawnmower survey flown by
//! line of sight, a 10 Hz log, then the CSV written to memory.

use criterion::{Criterion, criterion_group, criterion_main};
use grid::{CellState, GridGeometry, Obstacle, OccupancyGrid, Point};
use std::hint::black_box;
use vehicle_sim::{
    LawnmowerParams, LosParams, NoReplan, SimConfig, Simulation, StartState, TurnStyle,
    VehicleConfig, World, lawnmower,
};

fn tank() -> World {
    let walls = [
        Obstacle::Rectangle {
            min: [-0.5, -0.5],
            max: [18.5, 0.0],
        },
        Obstacle::Rectangle {
            min: [-0.5, 12.0],
            max: [18.5, 12.5],
        },
        Obstacle::Rectangle {
            min: [-0.5, 0.0],
            max: [0.0, 12.0],
        },
        Obstacle::Rectangle {
            min: [18.0, 0.0],
            max: [18.5, 12.0],
        },
    ];
    let unknown = [
        Obstacle::Circle {
            center: [6.0, 6.0],
            radius: 0.4,
        },
        Obstacle::Circle {
            center: [12.0, 4.0],
            radius: 0.3,
        },
        Obstacle::Rectangle {
            min: [16.5, 10.0],
            max: [18.0, 12.0],
        },
    ];
    World::from_obstacles(&walls, &unknown).unwrap()
}

fn mission(c: &mut Criterion) {
    let survey = lawnmower(&LawnmowerParams {
        center: [9.0, 6.0],
        length: 12.0,
        width: 8.0,
        heading: 0.0,
        spacing: 1.0,
        turn: TurnStyle::RunOut { distance: 1.0 },
        start_left: false,
    })
    .unwrap();
    let sim = Simulation::new(
        SimConfig {
            max_time: 600.0,
            stop_when_finished: false,
            start: StartState {
                x: 1.0,
                y: 1.0,
                ..StartState::default()
            },
            ..SimConfig::default()
        },
        VehicleConfig::tupps(),
        tank(),
    )
    .unwrap();
    let geo = GridGeometry::new(Point::new(-1.0, -1.0), 0.25, 80, 56).unwrap();
    let mut g = c.benchmark_group("tank_mission");
    g.sample_size(10);
    g.bench_function("10_minutes_lidar_lawnmower", |b| {
        b.iter(|| {
            let mut layer = OccupancyGrid::new(geo, CellState::Free).unwrap();
            let los = survey.line_of_sight(LosParams::default()).unwrap();
            let out = sim
                .run_with(Box::new(los), &mut layer, &mut NoReplan)
                .unwrap();
            assert_eq!(out.end_time, 600.0);
            black_box(out.log.to_csv_string().unwrap().len())
        })
    });
    g.finish();
}

criterion_group!(benches, mission);
criterion_main!(benches);
