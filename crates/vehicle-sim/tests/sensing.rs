//! Lidar, ultrasonic sensors, detections in the world frame, unknown obstacles and the
//! replan hook.

use crate::{config, quiet_tupps};
use grid::{CellState, GridGeometry, Obstacle, OccupancyGrid, Point, Real, Vector};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use vehicle_sim::{
    Detection, EndReason, EventKind, Guidance, LidarParams, Mount, NoiseModel, RangeReturn,
    RangeSensor, ReplanContext, ScanScratch, SimConfig, Simulation, StartState, UltrasonicParams,
    VehicleConfig, WaypointGuidance, WaypointParams, World,
};

fn exact_lidar(resolution_deg: Real) -> LidarParams {
    LidarParams {
        max_range: 20.0,
        resolution: resolution_deg.to_radians(),
        range_noise: NoiseModel::None,
        mount: Mount::default(),
        ..LidarParams::default()
    }
}

fn read(sensor: &RangeSensor, world: &World, pose: (Real, Real, Real)) -> Vec<RangeReturn> {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut out = Vec::new();
    sensor.read(world, pose, &mut rng, &mut ScanScratch::default(), &mut out);
    out
}

#[test]
fn lidar_sees_a_box_at_its_known_range_within_one_step() {
    // A 1 m x 2 m box whose near face is 5 m ahead, spanning bearings +/- atan(1/5).
    let world = World::from_obstacles(
        &[Obstacle::Rectangle {
            min: [5.0, -1.0],
            max: [6.0, 1.0],
        }],
        &[],
    )
    .unwrap();
    for res in [1.0, 0.25] {
        let sensor = RangeSensor::lidar(&exact_lidar(res)).unwrap();
        let step = res.to_radians();
        for heading in [0.0, FRAC_PI_2, -2.5] {
            // Rotate the vehicle; the box then appears at bearing -heading in the sensor frame.
            let ret = read(&sensor, &world, (0.0, 0.0, heading));
            let nearest = ret.iter().map(|r| r.range).fold(Real::INFINITY, Real::min);
            assert!(
                nearest >= 5.0 - 1e-9 && nearest <= 5.0 / (step / 2.0).cos() + 1e-9,
                "{nearest}"
            );
            let half = (1.0_f64 / 5.0).atan();
            let rel = |b: Real| grid::wrap_angle(b + heading);
            let lo = ret
                .iter()
                .map(|r| rel(r.bearing))
                .fold(Real::INFINITY, Real::min);
            let hi = ret
                .iter()
                .map(|r| rel(r.bearing))
                .fold(Real::NEG_INFINITY, Real::max);
            assert!(
                (lo + half).abs() <= step && (hi - half).abs() <= step,
                "{lo} {hi}"
            );
            // Every return is on the box face at range 5 / cos(bearing).
            for r in &ret {
                let b = rel(r.bearing);
                assert!((r.range - 5.0 / b.cos()).abs() < 1e-9, "{r:?}");
            }
        }
    }
}

#[test]
fn lidar_range_limit_and_field_of_view() {
    let world = World::from_obstacles(
        &[Obstacle::Circle {
            center: [0.0, 12.0],
            radius: 1.0,
        }],
        &[],
    )
    .unwrap();
    let mut p = exact_lidar(1.0);
    p.max_range = 10.0;
    assert!(read(&RangeSensor::lidar(&p).unwrap(), &world, (0.0, 0.0, 0.0)).is_empty());
    p.max_range = 12.0;
    assert!(!read(&RangeSensor::lidar(&p).unwrap(), &world, (0.0, 0.0, 0.0)).is_empty());
    // A 180 degree lidar facing east does not see the circle behind it... but north is at
    // the edge (+90 degrees) of its view; facing south it is out of view.
    p.fov = PI;
    assert!(
        read(
            &RangeSensor::lidar(&p).unwrap(),
            &world,
            (0.0, 0.0, -FRAC_PI_2)
        )
        .is_empty()
    );
    assert!(
        !read(
            &RangeSensor::lidar(&p).unwrap(),
            &world,
            (0.0, 0.0, FRAC_PI_2)
        )
        .is_empty()
    );
}

#[test]
fn ultrasonic_layout_of_tupps_2() {
    // A wall 1.5 m ahead of the sensor: the forward beam reads 1.5 m; the +/-30 degree beams
    // see it first along their cones' inner edges at 15 degrees: 1.5 / cos(15 deg).
    let mount_x = UltrasonicParams::default().mount.forward;
    let wall = |d: Real| {
        World::from_obstacles(
            &[Obstacle::Rectangle {
                min: [mount_x + d, -20.0],
                max: [mount_x + d + 0.5, 20.0],
            }],
            &[],
        )
        .unwrap()
    };
    let p = UltrasonicParams {
        range_noise: NoiseModel::None,
        ..UltrasonicParams::default()
    };
    let s = RangeSensor::ultrasonic(&p).unwrap();
    let ret = read(&s, &wall(1.5), (0.0, 0.0, 0.0));
    assert_eq!(ret.len(), 3);
    assert!((ret[0].range - 1.5).abs() < 1e-9 && ret[0].bearing == 0.0);
    let side = 1.5 / 15.0_f64.to_radians().cos();
    for r in &ret[1..] {
        assert!((r.range - side).abs() < 1e-9, "{r:?}");
        assert!((r.bearing.abs() - 30.0_f64.to_radians()).abs() < 1e-12);
    }
    // The 5 m sensors are cut to 2 m: a wall at 2.5 m is not seen.
    assert!(read(&s, &wall(2.5), (0.0, 0.0, 0.0)).is_empty());
}

#[test]
fn broad_phase_scan_agrees_with_brute_force_on_50_shapes() {
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut obstacles = Vec::new();
    for i in 0..50 {
        let c = [rng.random_range(-20.0..20.0), rng.random_range(-20.0..20.0)];
        obstacles.push(match i % 3 {
            0 => Obstacle::Circle {
                center: c,
                radius: rng.random_range(0.2..2.0),
            },
            1 => Obstacle::RotatedRectangle {
                center: c,
                size: [rng.random_range(0.3..6.0), rng.random_range(0.3..2.0)],
                angle: rng.random_range(-PI..PI),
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
    let world = World::from_obstacles(&obstacles, &[]).unwrap();
    // A full circle and wide and narrow partial fans (a wide fan's interval can wrap past
    // its back edge).
    for fov in [360.0, 300.0, 90.0_f64] {
        brute_force_check(&world, fov, &mut rng);
    }
}

fn brute_force_check(world: &World, fov_deg: Real, rng: &mut ChaCha8Rng) {
    let sensor = RangeSensor::lidar(&LidarParams {
        fov: fov_deg.to_radians().min(TAU),
        ..exact_lidar(1.0)
    })
    .unwrap();
    let n = sensor.ray_count();
    let (first, step) = if fov_deg >= 360.0 {
        (-PI, TAU / n as Real)
    } else {
        (
            -(n as Real - 1.0) * 1.0_f64.to_radians() / 2.0,
            1.0_f64.to_radians(),
        )
    };
    for _ in 0..20 {
        let pose = (
            rng.random_range(-15.0..15.0),
            rng.random_range(-15.0..15.0),
            rng.random_range(-PI..PI),
        );
        let ret = read(&sensor, world, pose);
        // Brute force: every beam against every obstacle with the single-ray cast.
        let mut expected = Vec::new();
        for i in 0..n {
            let bearing = first + i as Real * step;
            let a = pose.2 + bearing;
            if let Some(h) = world.cast_ray(
                Point::new(pose.0, pose.1),
                Vector::new(a.cos(), a.sin()),
                20.0,
            ) && h.range >= 0.1
            {
                // Returns closer than the 0.1 m minimum range are dropped.
                expected.push((bearing, h.range, h.obstacle));
            }
        }
        assert_eq!(ret.len(), expected.len());
        for (r, e) in ret.iter().zip(&expected) {
            assert!(
                (r.bearing - e.0).abs() < 1e-12 && (r.range - e.1).abs() < 1e-9,
                "{r:?} {e:?}"
            );
        }
    }
}

fn tank_walls() -> Vec<Obstacle> {
    // The 18 m x 12 m UNH tank's walls, 0.5 m thick, outside [0, 18] x [0, 12].
    vec![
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
    ]
}

#[test]
fn detections_land_on_the_obstacles_through_eqs_3_8_to_3_11() {
    // Exact navigation: every detection, placed with the lidar 0.2 m to port (eq. 3.9),
    // must lie on an obstacle's boundary.
    let world = World::from_obstacles(
        &tank_walls(),
        &[Obstacle::Circle {
            center: [9.0, 6.0],
            radius: 1.0,
        }],
    )
    .unwrap();
    let vehicle = VehicleConfig {
        lidar: Some(LidarParams {
            range_noise: NoiseModel::None,
            ..LidarParams::default()
        }),
        ..quiet_tupps()
    };
    let sim = Simulation::new(
        SimConfig {
            start: StartState {
                x: 2.0,
                y: 2.0,
                heading: 0.6,
                speed: 0.0,
            },
            ..config(20.0)
        },
        vehicle,
        world.clone(),
    )
    .unwrap();
    let mut seen: Vec<Detection> = Vec::new();
    let mut hook = |ctx: &ReplanContext<'_, OccupancyGrid>| -> Option<Box<dyn Guidance>> {
        seen.extend_from_slice(ctx.detections);
        None
    };
    let mut layer = OccupancyGrid::new(
        GridGeometry::new(Point::new(-1.0, -1.0), 0.5, 40, 28).unwrap(),
        CellState::Free,
    )
    .unwrap();
    let g = WaypointGuidance::new(vec![Point::new(15.0, 10.0)], WaypointParams::default()).unwrap();
    sim.run_with(Box::new(g), &mut layer, &mut hook).unwrap();
    assert!(seen.len() > 100);
    for d in &seen {
        let dist = world.obstacles()[d.obstacle]
            .distance_to_point(d.position)
            .unwrap();
        assert!(dist < 1e-9, "{d:?} is {dist} m off obstacle {}", d.obstacle);
    }
}

#[test]
fn unknown_obstacle_is_detected_and_the_hook_replans() {
    // Section 3.5: a path planned through an empty tank; an unknown obstacle sits on it.
    // The first map change makes the hook swap in a detour.
    let world = World::from_obstacles(
        &tank_walls(),
        &[Obstacle::Circle {
            center: [9.0, 6.0],
            radius: 1.0,
        }],
    )
    .unwrap();
    let unknown = 4;
    // A priori static map with the walls: the dynamic layer starts as a copy of it.
    let geo = GridGeometry::new(Point::new(-1.0, -1.0), 1.0, 20, 14).unwrap();
    let mut layer = OccupancyGrid::new(geo, CellState::Free).unwrap();
    for i in 0..geo.len() {
        let c = geo.cell(i);
        let p = geo.cell_center(c);
        if !(0.0..18.0).contains(&p.x) || !(0.0..12.0).contains(&p.y) {
            layer.set_state(c, CellState::Occupied);
        }
    }
    let vehicle = VehicleConfig {
        lidar: Some(LidarParams {
            max_range: 4.0,
            ..LidarParams::default()
        }),
        ..VehicleConfig::tupps()
    };
    let sim = Simulation::new(
        SimConfig {
            start: StartState {
                x: 2.0,
                y: 6.0,
                ..StartState::default()
            },
            ..config(120.0)
        },
        vehicle,
        world,
    )
    .unwrap();
    let direct =
        WaypointGuidance::new(vec![Point::new(16.0, 6.0)], WaypointParams::default()).unwrap();
    let mut replanned = false;
    let mut hook = |ctx: &ReplanContext<'_, OccupancyGrid>| -> Option<Box<dyn Guidance>> {
        // Wall returns can change the seeded layer too (a detection on the wall's inner face
        // may round into the first cell inside the tank), so replan only for the obstacle.
        if replanned || !ctx.detections.iter().any(|d| d.obstacle == unknown) {
            return None;
        }
        replanned = true;
        assert!(ctx.layer.count(CellState::Occupied) > 0);
        let detour = vec![
            Point::new(7.0, 9.0),
            Point::new(11.0, 9.0),
            Point::new(16.0, 6.0),
        ];
        Some(Box::new(
            WaypointGuidance::new(detour, WaypointParams::default()).unwrap(),
        ))
    };
    let out = sim
        .run_with(Box::new(direct), &mut layer, &mut hook)
        .unwrap();
    assert_eq!(out.end, EndReason::Finished);
    let ev = &out.log.events;
    let detected = ev
        .iter()
        .find(|e| matches!(e.kind, EventKind::ObstacleDetected { obstacle, .. } if obstacle == unknown))
        .expect("the unknown obstacle is detected");
    // Seen within the 4 m lidar range of the obstacle's edge.
    if let EventKind::ObstacleDetected { range, x, y, .. } = detected.kind {
        assert!(range <= 4.0);
        assert!(((x - 9.0).hypot(y - 6.0) - 1.0).abs() < 0.1);
    }
    // Only the unknown obstacle raises a detection event (the walls were known).
    assert_eq!(
        ev.iter()
            .filter(|e| e.kind.tag() == "obstacle_detected")
            .count(),
        1
    );
    let replanned = ev
        .iter()
        .find(|e| e.kind.tag() == "replanned")
        .expect("replanned");
    assert!(replanned.t >= detected.t);
    assert!(ev.iter().all(|e| e.kind.tag() != "collision"));
    // The layer now holds the obstacle's cells; the true track kept clear of it.
    assert_eq!(
        layer.state(geo.world_to_cell(Point::new(8.1, 6.0)).unwrap()),
        Some(CellState::Occupied)
    );
    let cpa = out
        .log
        .records
        .iter()
        .map(|r| (r.position() - Point::new(9.0, 6.0)).norm() - 1.0)
        .fold(Real::INFINITY, Real::min);
    assert!(cpa > 0.45, "closest approach {cpa} m");
}

#[test]
fn navigation_noise_matches_its_specification() {
    use vehicle_sim::{Guidance, GuidanceInput, NavSensorParams, PositionSensorParams, Setpoint};
    struct Idle;
    impl Guidance for Idle {
        fn name(&self) -> &str {
            "idle"
        }
        fn update(&mut self, _: &GuidanceInput, _: &mut Vec<EventKind>) -> Setpoint {
            Setpoint::Idle
        }
    }
    let errors = |position: PositionSensorParams| {
        let vehicle = VehicleConfig {
            nav: NavSensorParams {
                position,
                ..NavSensorParams::default()
            },
            lidar: None,
            ..VehicleConfig::tupps()
        };
        let sim = Simulation::new(config(2000.0), vehicle, World::new()).unwrap();
        let out = sim.run(Box::new(Idle)).unwrap();
        out.log
            .records
            .iter()
            .map(|r| {
                let m = r.measured.unwrap();
                (
                    m.x - r.x,
                    m.y - r.y,
                    grid::wrap_angle(m.heading - r.heading),
                )
            })
            .collect::<Vec<_>>()
    };
    // Indoor (Marvelmind): bounded by +/-0.02 m and spread over the band (uniform: sd
    // 0.02 / sqrt 3).
    let e = errors(PositionSensorParams::indoor());
    assert!(
        e.iter()
            .all(|&(x, y, _)| x.abs() <= 0.02 && y.abs() <= 0.02)
    );
    let sd = |v: Vec<Real>| (v.iter().map(|x| x * x).sum::<Real>() / v.len() as Real).sqrt();
    let sx = sd(e.iter().map(|p| p.0).collect());
    assert!((sx - 0.02 / 3f64.sqrt()).abs() < 0.001, "{sx}");
    // Heading: 1 degree standard deviation.
    let sh = sd(e.iter().map(|p| p.2).collect()).to_degrees();
    assert!((sh - 1.0).abs() < 0.05, "{sh}");
    // GPS: 1 m horizontal RMS.
    let e = errors(PositionSensorParams::gps());
    let rms = (e.iter().map(|p| p.0 * p.0 + p.1 * p.1).sum::<Real>() / e.len() as Real).sqrt();
    assert!((rms - 1.0).abs() < 0.05, "{rms}");
}
