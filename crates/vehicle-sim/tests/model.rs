//! The dynamic and kinematic models against their closed forms.

use grid::Real;
use proptest::prelude::*;
use vehicle_sim::{
    Current, DynamicParams, KinematicParams, ModelParams, SimError, ThrustCommand, VehicleModel,
    VehicleState,
};

fn tupps() -> (DynamicParams, VehicleModel) {
    let p = DynamicParams::default();
    (p, VehicleModel::new(&ModelParams::Dynamic(p)).unwrap())
}

/// Positive root of a x + b x^2 = f, written out independently of the crate.
fn root(a: Real, b: Real, f: Real) -> Real {
    (-a + (a * a + 4.0 * b * f).sqrt()) / (2.0 * b)
}

fn run(model: &VehicleModel, s: &mut VehicleState, cmd: ThrustCommand, dt: Real, secs: Real) {
    for _ in 0..(secs / dt).round() as usize {
        model.step(s, cmd, &Current::None, dt).unwrap();
    }
}

#[test]
fn steady_speed_matches_closed_form_forward_and_reverse() {
    let (p, m) = tupps();
    for t in [0.25, 0.6, 1.0] {
        let mut s = VehicleState::at_rest(0.0, 0.0, 0.0);
        run(&m, &mut s, ThrustCommand::both(t), 0.01, 40.0);
        let u = root(
            p.surge_drag_linear,
            p.surge_drag_quadratic,
            2.0 * p.max_thrust * t,
        );
        assert!((s.surge - u).abs() < 1e-9, "thrust {t}: {} vs {u}", s.surge);
        assert!(s.yaw_rate.abs() < 1e-12 && s.y.abs() < 1e-9);
    }
    // Reverse thrust is weaker by the reverse ratio.
    let mut s = VehicleState::at_rest(0.0, 0.0, 0.0);
    run(&m, &mut s, ThrustCommand::both(-1.0), 0.01, 40.0);
    let u = -root(
        p.surge_drag_linear,
        p.surge_drag_quadratic,
        2.0 * p.max_thrust * p.reverse_ratio,
    );
    assert!((s.surge - u).abs() < 1e-9, "{} vs {u}", s.surge);
    // TUPPS: 1 m/s at full thrust, as specified.
    assert!((m.top_speed() - 1.0).abs() < 1e-12);
}

/// Radius of the circle through three points.
fn circumradius(a: [Real; 2], b: [Real; 2], c: [Real; 2]) -> Real {
    let ab = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
    let bc = ((b[0] - c[0]).powi(2) + (b[1] - c[1]).powi(2)).sqrt();
    let ca = ((c[0] - a[0]).powi(2) + (c[1] - a[1]).powi(2)).sqrt();
    let area2 = ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs();
    ab * bc * ca / (2.0 * area2)
}

#[test]
fn turning_radius_matches_closed_form() {
    let (p, m) = tupps();
    for (tp, ts) in [(0.3, 0.8), (0.9, 0.2), (1.0, -0.5)] {
        let mut s = VehicleState::at_rest(0.0, 0.0, 0.0);
        run(&m, &mut s, ThrustCommand::new(tp, ts), 0.01, 60.0);
        let force = |t: Real| {
            if t >= 0.0 {
                p.max_thrust * t
            } else {
                p.reverse_ratio * p.max_thrust * t
            }
        };
        let x = force(tp) + force(ts);
        let n = p.thruster_arm * (force(ts) - force(tp));
        let u = x.signum() * root(p.surge_drag_linear, p.surge_drag_quadratic, x.abs());
        let r = n.signum() * root(p.yaw_drag_linear, p.yaw_drag_quadratic, n.abs());
        assert!((s.surge - u).abs() < 1e-9 && (s.yaw_rate - r).abs() < 1e-9);
        // Radius from the trajectory itself: three points a third of a turn apart.
        let period = std::f64::consts::TAU / r.abs();
        let mut pts = vec![];
        for _ in 0..3 {
            pts.push([s.x, s.y]);
            run(&m, &mut s, ThrustCommand::new(tp, ts), 0.001, period / 3.0);
        }
        let radius = circumradius(pts[0], pts[1], pts[2]);
        let expected = (u / r).abs();
        assert!(
            (radius - expected).abs() < 1e-3 * expected,
            "({tp}, {ts}): radius {radius} vs {expected}"
        );
    }
}

#[test]
fn full_differential_gives_the_specified_yaw_rate() {
    let (_, m) = tupps();
    let mut s = VehicleState::at_rest(0.0, 0.0, 0.0);
    run(&m, &mut s, ThrustCommand::new(-1.0, 1.0), 0.01, 20.0);
    assert!(
        (s.yaw_rate.to_degrees() - 35.0).abs() < 1e-9,
        "{}",
        s.yaw_rate.to_degrees()
    );
}

#[test]
fn rk4_converges_at_fourth_order() {
    let (_, m) = tupps();
    // A manoeuvre with changing commands; compare end positions at dt and dt/2 to dt/64.
    let sim = |dt: Real| {
        let mut s = VehicleState::at_rest(0.0, 0.0, 0.0);
        for k in 0..8 {
            let cmd = ThrustCommand::new(0.4 + 0.07 * k as Real, 1.0 - 0.2 * k as Real);
            run(&m, &mut s, cmd, dt, 2.0);
        }
        s
    };
    let reference = sim(0.2 / 64.0);
    let err = |dt| {
        let s = sim(dt);
        ((s.x - reference.x).powi(2) + (s.y - reference.y).powi(2)).sqrt()
    };
    let (e1, e2) = (err(0.2), err(0.1));
    let ratio = e1 / e2;
    assert!(
        (10.0..24.0).contains(&ratio),
        "error ratio {ratio} ({e1}, {e2})"
    );
}

#[test]
fn sway_skids_outwards_in_a_turn() {
    let p = DynamicParams {
        sway: true,
        ..DynamicParams::default()
    };
    let m = VehicleModel::new(&ModelParams::Dynamic(p)).unwrap();
    let mut s = VehicleState::at_rest(0.0, 0.0, 0.0);
    run(&m, &mut s, ThrustCommand::new(0.2, 1.0), 0.01, 30.0);
    assert!(s.yaw_rate > 0.1 && s.sway < -1e-3, "{s:?}");
    assert!(s.is_finite());
    let mut straight = VehicleState::at_rest(0.0, 0.0, 0.0);
    run(&m, &mut straight, ThrustCommand::both(1.0), 0.01, 30.0);
    assert_eq!(straight.sway, 0.0);
}

#[test]
fn nan_commands_are_errors_and_leave_the_state_alone() {
    let (_, m) = tupps();
    let mut s = VehicleState::at_rest(1.0, 2.0, 0.3);
    let before = s;
    let err = m.step(
        &mut s,
        ThrustCommand::new(Real::NAN, 0.0),
        &Current::None,
        0.01,
    );
    assert!(matches!(err, Err(SimError::NonFiniteCommand { .. })));
    assert_eq!(s, before);
    let err = m.step(&mut s, ThrustCommand::ZERO, &Current::None, 0.0);
    assert!(matches!(err, Err(SimError::InvalidParameter { .. })));
    let bad_current = Current::Uniform {
        velocity: [Real::INFINITY, 0.0],
    };
    assert!(matches!(
        m.step(&mut s, ThrustCommand::ZERO, &bad_current, 0.01),
        Err(SimError::NonFiniteState { .. })
    ));
    assert_eq!(s, before);
}

#[test]
fn extreme_commands_saturate() {
    let (_, m) = tupps();
    let mut a = VehicleState::at_rest(0.0, 0.0, 0.0);
    let mut b = a;
    for _ in 0..500 {
        m.step(
            &mut a,
            ThrustCommand::new(1e300, Real::NEG_INFINITY),
            &Current::None,
            0.01,
        )
        .unwrap();
        m.step(&mut b, ThrustCommand::new(1.0, -1.0), &Current::None, 0.01)
            .unwrap();
    }
    assert_eq!(a, b);
}

#[test]
fn kinematic_mode_follows_usimmarine_rules() {
    let m = VehicleModel::new(&ModelParams::Kinematic(KinematicParams::default())).unwrap();
    let mut s = VehicleState::at_rest(0.0, 0.0, 0.0);
    // Full forward: the default map's 5 m/s at once (no acceleration limit).
    m.step(&mut s, ThrustCommand::both(1.0), &Current::None, 0.1)
        .unwrap();
    assert_eq!(s.surge, 5.0);
    // Thrust off: the 0.5 m/s^2 deceleration limit.
    for _ in 0..20 {
        m.step(&mut s, ThrustCommand::ZERO, &Current::None, 0.1)
            .unwrap();
    }
    assert!((s.surge - 4.0).abs() < 1e-12);
    // Full differential, more port thrust: 36 deg/s clockwise, and speed falls by the 0.85
    // turn loss towards 0 (mean thrust 0 maps to 0).
    let mut s = VehicleState::at_rest(0.0, 0.0, 0.0);
    m.step(&mut s, ThrustCommand::new(1.0, -1.0), &Current::None, 0.5)
        .unwrap();
    assert!((s.yaw.to_degrees() + 18.0).abs() < 1e-9);
    // Half differential around full forward: speed 5 x (1 - 0.85 x 0.5).
    let mut s = VehicleState::at_rest(0.0, 0.0, 0.0);
    m.step(&mut s, ThrustCommand::new(1.0, 0.0), &Current::None, 0.1)
        .unwrap();
    assert!(
        (s.surge - 2.5 * (1.0 - 0.85 * 0.5)).abs() < 1e-12,
        "{}",
        s.surge
    );
}

#[test]
fn current_drifts_an_idle_vehicle() {
    for params in [
        ModelParams::default(),
        ModelParams::Kinematic(KinematicParams::default()),
    ] {
        let m = VehicleModel::new(&params).unwrap();
        let c = Current::Uniform {
            velocity: [0.1, -0.05],
        };
        let mut s = VehicleState::at_rest(0.0, 0.0, 1.0);
        for _ in 0..1000 {
            m.step(&mut s, ThrustCommand::ZERO, &c, 0.01).unwrap();
        }
        assert!(
            (s.x - 1.0).abs() < 1e-9 && (s.y + 0.5).abs() < 1e-9,
            "{s:?}"
        );
    }
}

proptest! {
    #[test]
    fn state_never_becomes_nan(
        cmds in proptest::collection::vec(
            (prop_oneof![-1e12..1e12, Just(Real::INFINITY), Just(Real::NEG_INFINITY), -2.0..2.0],
             prop_oneof![-1e12..1e12, Just(Real::INFINITY), -2.0..2.0]),
            1..60),
        dt in 0.001..0.5f64,
        sway in any::<bool>(),
        kinematic in any::<bool>(),
    ) {
        let params = if kinematic {
            ModelParams::Kinematic(KinematicParams::default())
        } else {
            ModelParams::Dynamic(DynamicParams { sway, ..DynamicParams::default() })
        };
        let m = VehicleModel::new(&params).unwrap();
        let top = m.top_speed();
        let mut s = VehicleState::at_rest(0.0, 0.0, 0.0);
        for (p, q) in cmds {
            for _ in 0..10 {
                m.step(&mut s, ThrustCommand::new(p, q), &Current::None, dt).unwrap();
                prop_assert!(s.is_finite());
                prop_assert!(s.thrust_port.abs() <= 1.0 && s.thrust_starboard.abs() <= 1.0);
                prop_assert!(s.surge.abs() <= top * (1.0 + 1e-9) + 1e-12, "{:?}", s);
            }
        }
    }
}
