//! Guidance behaviours flown end to end.

use crate::{config, quiet_tupps};
use grid::{GridGeometry, Point, Real};
use vehicle_sim::{
    Current, EndReason, EventKind, FieldGuidance, FieldGuidanceParams, FieldSample, Guidance,
    GuidanceSequence, HeadingSpeedMatrix, LawnmowerParams, LineOfSight, LosParams, SimConfig,
    Simulation, StartState, StationKeeping, StationKeepingParams, TurnStyle, VehicleConfig,
    WaypointGuidance, WaypointParams, World, lawnmower,
};

fn reached(events: &[vehicle_sim::Event]) -> Vec<(Real, usize)> {
    events
        .iter()
        .filter_map(|e| match e.kind {
            EventKind::WaypointReached { index, .. } => Some((e.t, index)),
            _ => None,
        })
        .collect()
}

#[test]
fn a_square_of_waypoints_is_visited_in_order() {
    // TUPPS with its default (noisy) sensors, a 10 m square in the tank.
    let square = vec![
        Point::new(12.0, 2.0),
        Point::new(12.0, 10.0),
        Point::new(4.0, 10.0),
        Point::new(4.0, 2.0),
    ];
    let sim = Simulation::new(
        SimConfig {
            start: StartState {
                x: 4.0,
                y: 2.0,
                ..StartState::default()
            },
            ..config(200.0)
        },
        VehicleConfig {
            lidar: None,
            ..VehicleConfig::tupps()
        },
        World::new(),
    )
    .unwrap();
    let params = WaypointParams {
        acceptance_radius: 0.5,
        speed: 0.8,
        ..WaypointParams::default()
    };
    let out = sim
        .run(Box::new(
            WaypointGuidance::new(square.clone(), params).unwrap(),
        ))
        .unwrap();
    assert_eq!(out.end, EndReason::Finished);
    let r = reached(&out.log.events);
    assert_eq!(
        r.iter().map(|&(_, i)| i).collect::<Vec<_>>(),
        vec![0, 1, 2, 3]
    );
    assert!(r.windows(2).all(|w| w[0].0 < w[1].0));
    // The true track passes within the acceptance circle (plus the +/-2 cm positioning
    // noise) of every corner, each at about the time its event fired.
    for (k, wp) in square.iter().enumerate() {
        let (t_event, _) = r[k];
        let d = out
            .log
            .records
            .iter()
            .filter(|rec| (rec.t - t_event).abs() <= 0.1)
            .map(|rec| (rec.position() - wp).norm())
            .fold(Real::INFINITY, Real::min);
        assert!(d <= 0.5 + 0.03 + 0.08 * 0.1, "corner {k}: {d} m");
    }
    // 32 m of sides at 0.8 m/s plus four turns: well under the limit.
    assert!(out.end_time < 70.0, "{}", out.end_time);
}

#[test]
fn lawnmower_cross_track_error_is_bounded() {
    // A 14 m x 8 m survey in the 18 m x 12 m tank, 2 m spacing, 2 m run-outs, LOS with a
    // 2 m lookahead at 0.5 m/s, TUPPS with indoor positioning and IMU noise.
    let survey = lawnmower(&LawnmowerParams {
        center: [9.0, 6.0],
        length: 12.0,
        width: 8.0,
        heading: 0.0,
        spacing: 2.0,
        turn: TurnStyle::RunOut { distance: 1.5 },
        start_left: false,
    })
    .unwrap();
    assert_eq!(survey.lines.len(), 4);
    let sim = Simulation::new(
        SimConfig {
            start: StartState {
                x: 1.0,
                y: 3.0,
                ..StartState::default()
            },
            ..config(400.0)
        },
        VehicleConfig {
            lidar: None,
            ..VehicleConfig::tupps()
        },
        World::new(),
    )
    .unwrap();
    let los = survey
        .line_of_sight(LosParams {
            lookahead: 2.0,
            acceptance_radius: 0.5,
            speed: 0.5,
            ..LosParams::default()
        })
        .unwrap();
    let out = sim.run(Box::new(los)).unwrap();
    assert_eq!(out.end, EndReason::Finished);
    // Cross-track error of the true track on each line, ignoring the first 2 m after the
    // line starts (the vehicle is still settling from the turn).
    let settle = 2.0;
    let mut worst: Real = 0.0;
    for [a, b] in &survey.lines {
        let len = (b - a).norm();
        let t = (b - a) / len;
        let mut samples = 0;
        for r in &out.log.records {
            let d = r.position() - a;
            let along = t.dot(&d);
            let cross = t.x * d.y - t.y * d.x;
            if (settle..=len).contains(&along) && cross.abs() < 1.0 {
                samples += 1;
                worst = worst.max(cross.abs());
            }
        }
        // 10 m at 0.5 m/s logged at 10 Hz: about 200 samples per line.
        assert!(samples > 150, "line {a:?}: {samples} samples");
    }
    assert!(worst < 0.1, "cross-track error {worst} m");
}

#[test]
fn heading_matrix_is_followed_to_the_goal() {
    // A 20 x 10 grid of 1 m cells whose headings converge on the line y = 5 (the hybrid
    // planner's kind of output), read cell by cell as TUPPS did.
    let geo = GridGeometry::new(Point::new(0.0, 0.0), 1.0, 20, 10).unwrap();
    let field = HeadingSpeedMatrix::from_fn(geo, |_, c| {
        Some(FieldSample {
            yaw: -((c.y - 5.0) / 2.0).atan(),
            speed: 0.6,
        })
    })
    .unwrap();
    let sim = Simulation::new(
        SimConfig {
            start: StartState {
                x: 1.0,
                y: 1.5,
                ..StartState::default()
            },
            ..config(120.0)
        },
        quiet_tupps(),
        World::new(),
    )
    .unwrap();
    let g = FieldGuidance::new(
        field,
        FieldGuidanceParams {
            goal: Some([18.0, 5.0]),
            goal_radius: 1.0,
            speed: None,
        },
    )
    .unwrap();
    let out = sim.run(Box::new(g)).unwrap();
    assert_eq!(out.end, EndReason::Finished);
    // Converged: the last 5 m of track within the half-cell band around y = 5.
    for r in out.log.records.iter().filter(|r| r.x > 13.0) {
        assert!((r.y - 5.0).abs() < 0.5, "{r:?}");
    }
}

#[test]
fn station_keeping_holds_against_a_current() {
    // 3 cm/s current setting east; hold within 1 m of (5, 5) for four minutes.
    let world = World::new()
        .with_current(Current::Uniform {
            velocity: [0.03, 0.0],
        })
        .unwrap();
    let sim = Simulation::new(config(300.0), quiet_tupps(), world).unwrap();
    let station = Point::new(5.0, 5.0);
    let g = StationKeeping::new(station, StationKeepingParams::default()).unwrap();
    let out = sim.run(Box::new(g)).unwrap();
    assert_eq!(out.end, EndReason::TimeLimit);
    let t_reached = reached(&out.log.events)[0].0;
    let worst = out
        .log
        .records
        .iter()
        .filter(|r| r.t > t_reached + 10.0)
        .map(|r| (r.position() - station).norm())
        .fold(0.0, Real::max);
    // The 1 m radius plus the overshoot before the autopilot turns back.
    assert!(worst < 1.5, "furthest point {worst} m");
    // It really drifted and came back more than once (the current is doing work).
    let returns = out
        .log
        .records
        .windows(2)
        .filter(|w| w[0].setpoint.is_none() && w[1].setpoint.is_some())
        .count();
    assert!(returns >= 2, "{returns} returns");
}

#[test]
fn integral_los_removes_the_current_offset() {
    // A 60 m line east against a 0.1 m/s cross current setting north.
    let world = || {
        World::new()
            .with_current(Current::Uniform {
                velocity: [0.0, 0.1],
            })
            .unwrap()
    };
    let path = vec![Point::new(0.0, 0.0), Point::new(60.0, 0.0)];
    let offset = |sigma: Real| {
        let sim = Simulation::new(config(200.0), quiet_tupps(), world()).unwrap();
        let g = LineOfSight::new(
            path.clone(),
            LosParams {
                lookahead: 3.0,
                speed: 0.6,
                integral_gain: sigma,
                ..LosParams::default()
            },
        )
        .unwrap();
        let out = sim.run(Box::new(g)).unwrap();
        let tail: Vec<Real> = out
            .log
            .records
            .iter()
            .filter(|r| r.x > 40.0 && r.x < 58.0)
            .map(|r| r.y)
            .collect();
        tail.iter().sum::<Real>() / tail.len() as Real
    };
    let plain = offset(0.0);
    let integral = offset(0.5);
    // Plain LOS settles where atan(e / Delta) cancels the drift angle asin(0.1 / 0.6):
    // e = -Delta tan(asin(1/6)) ... but measured from the left, so the vehicle sits north.
    let expected = 3.0 * (0.1_f64 / 0.6).asin().tan();
    assert!(
        (plain - expected).abs() < 0.1,
        "plain LOS offset {plain}, expected {expected}"
    );
    assert!(integral.abs() < 0.1, "integral LOS offset {integral}");
}

#[test]
fn a_sequence_runs_its_parts_in_turn() {
    let parts: Vec<Box<dyn Guidance>> = vec![
        Box::new(
            WaypointGuidance::new(vec![Point::new(6.0, 0.0)], WaypointParams::default()).unwrap(),
        ),
        Box::new(
            StationKeeping::new(
                Point::new(6.0, 4.0),
                StationKeepingParams {
                    hold_time: Some(20.0),
                    ..StationKeepingParams::default()
                },
            )
            .unwrap(),
        ),
    ];
    let sim = Simulation::new(config(200.0), quiet_tupps(), World::new()).unwrap();
    let out = sim.run(Box::new(GuidanceSequence::new(parts))).unwrap();
    assert_eq!(out.end, EndReason::Finished);
    let r = reached(&out.log.events);
    assert_eq!(r.len(), 2);
    assert!(
        (out.end_time - (r[1].0 + 20.0)).abs() < 0.11,
        "{} {:?}",
        out.end_time,
        r
    );
}

#[test]
fn bang_bang_control_flies_a_heading_matrix_like_tupps_1() {
    // TUPPS 1.0: 1 m cells, a desired heading per cell, bang-bang heading control.
    use vehicle_sim::{AutopilotParams, BangBangParams, HeadingControl};
    let geo = GridGeometry::new(Point::new(-0.5, -0.5), 1.0, 18, 12).unwrap();
    let goal = Point::new(15.0, 9.0);
    let field = HeadingSpeedMatrix::from_fn(geo, |_, c| {
        let d = goal - c;
        Some(FieldSample {
            yaw: d.y.atan2(d.x),
            speed: 0.5,
        })
    })
    .unwrap();
    let vehicle = VehicleConfig {
        autopilot: AutopilotParams {
            heading: HeadingControl::BangBang(BangBangParams::default()),
            ..AutopilotParams::default()
        },
        ..quiet_tupps()
    };
    let sim = Simulation::new(
        SimConfig {
            start: StartState {
                x: 1.0,
                y: 1.0,
                heading: 2.0,
                speed: 0.0,
            },
            ..config(200.0)
        },
        vehicle,
        World::new(),
    )
    .unwrap();
    let g = FieldGuidance::new(
        field,
        FieldGuidanceParams {
            goal: Some([goal.x, goal.y]),
            goal_radius: 1.0,
            speed: None,
        },
    )
    .unwrap();
    let out = sim.run(Box::new(g)).unwrap();
    assert_eq!(out.end, EndReason::Finished);
    // Bang-bang only ever asks for no turn or the full effort (0.5): the commanded yaw
    // moment, as a fraction of the largest, is one of three values.
    let rho = 0.58;
    let f = |t: Real| if t >= 0.0 { t } else { rho * t };
    for r in &out.log.records {
        let c = r.command.unwrap();
        let n = (f(c.starboard) - f(c.port)) / (1.0 + rho);
        assert!([0.0, 0.5, -0.5].iter().any(|v| (n - v).abs() < 1e-9), "{n}");
    }
    let straight =
        (out.log.path_length() - (goal - Point::new(1.0, 1.0)).norm()) / out.log.path_length();
    assert!(straight < 0.15, "path {} m", out.log.path_length());
}
