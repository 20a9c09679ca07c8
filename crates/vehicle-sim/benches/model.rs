//! Model steps per second, bare and with a 360-beam lidar against 50 shapes.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use grid::{Obstacle, Real};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use std::hint::black_box;
use vehicle_sim::{
    Current, DynamicParams, KinematicParams, LidarParams, ModelParams, RangeReturn, RangeSensor,
    ScanScratch, ThrustCommand, VehicleModel, VehicleState, World,
};

const STEPS: u64 = 10_000;

fn steps(c: &mut Criterion) {
    let mut g = c.benchmark_group("model_step");
    g.throughput(Throughput::Elements(STEPS));
    let models = [
        ("dynamic", ModelParams::Dynamic(DynamicParams::default())),
        (
            "dynamic_sway",
            ModelParams::Dynamic(DynamicParams {
                sway: true,
                ..DynamicParams::default()
            }),
        ),
        (
            "kinematic",
            ModelParams::Kinematic(KinematicParams::default()),
        ),
    ];
    for (name, params) in models {
        let model = VehicleModel::new(&params).unwrap();
        let cmd = ThrustCommand::new(0.6, 0.8);
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut s = VehicleState::at_rest(0.0, 0.0, 0.0);
                for _ in 0..STEPS {
                    model
                        .step(&mut s, black_box(cmd), &Current::None, black_box(0.01))
                        .unwrap();
                }
                black_box(s)
            })
        });
    }
    g.finish();
}

fn fifty_shapes() -> World {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut shapes = Vec::new();
    for i in 0..50 {
        let c = [rng.random_range(-20.0..20.0), rng.random_range(-20.0..20.0)];
        shapes.push(match i % 3 {
            0 => Obstacle::Circle {
                center: c,
                radius: rng.random_range(0.2..2.0),
            },
            1 => Obstacle::RotatedRectangle {
                center: c,
                size: [rng.random_range(0.3..6.0), rng.random_range(0.3..2.0)],
                angle: rng.random_range(-3.0..3.0),
            },
            _ => Obstacle::ConvexPolygon {
                points: vec![
                    [c[0], c[1]],
                    [c[0] + 1.5, c[1] + 0.2],
                    [c[0] + 0.4, c[1] + 1.3],
                ],
            },
        });
    }
    World::from_obstacles(&shapes, &[]).unwrap()
}

fn lidar(c: &mut Criterion) {
    let world = fifty_shapes();
    let model = VehicleModel::new(&ModelParams::default()).unwrap();
    let mut g = c.benchmark_group("lidar_360_beams_50_shapes");
    for range in [10.0, 30.0] {
        let sensor = RangeSensor::lidar(&LidarParams {
            max_range: range,
            ..LidarParams::default()
        })
        .unwrap();
        g.throughput(Throughput::Elements(1));
        g.bench_function(format!("scan_range_{range}m"), |b| {
            let mut rng = ChaCha8Rng::seed_from_u64(1);
            let mut scratch = ScanScratch::default();
            let mut out: Vec<RangeReturn> = Vec::new();
            let mut k = 0u32;
            b.iter(|| {
                // Walk the pose around so the broad phase sees varied geometry.
                k = k.wrapping_add(1);
                let a = k as Real * 0.01;
                let pose = (10.0 * a.cos(), 10.0 * a.sin(), a);
                sensor.read(&world, black_box(pose), &mut rng, &mut scratch, &mut out);
                black_box(out.len())
            })
        });
        // A model step plus a full scan every step (the worst case; the simulation scans
        // at the lidar's rate, 10 Hz against a 100 Hz step by default).
        g.bench_function(format!("step_plus_scan_range_{range}m"), |b| {
            let mut rng = ChaCha8Rng::seed_from_u64(1);
            let mut scratch = ScanScratch::default();
            let mut out: Vec<RangeReturn> = Vec::new();
            let mut s = VehicleState::at_rest(0.0, 0.0, 0.0);
            b.iter(|| {
                model
                    .step(&mut s, ThrustCommand::new(0.6, 0.8), &Current::None, 0.01)
                    .unwrap();
                sensor.read(&world, (s.x, s.y, s.yaw), &mut rng, &mut scratch, &mut out);
                black_box(out.len())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, steps, lidar);
criterion_main!(benches);
