//! Energy use against the analytic integral, battery warning and depletion.

use crate::{config, quiet_tupps};
use grid::Real;
use vehicle_sim::{
    BatteryParams, Current, EndReason, EventKind, Guidance, GuidanceInput, ModelParams, Setpoint,
    Simulation, ThrustCommand, VehicleModel, VehicleState, World,
};

/// Constant raw thrust forever.
struct Constant(ThrustCommand);
impl Guidance for Constant {
    fn name(&self) -> &str {
        "constant"
    }
    fn update(&mut self, _: &GuidanceInput, _: &mut Vec<EventKind>) -> Setpoint {
        Setpoint::Thrust(self.0)
    }
}

#[test]
fn linear_power_law_with_thruster_lag_integrates_exactly() {
    // With exponent 1 the load is H + 2 P T(t), T(t) = c (1 - exp(-t / tau)) from rest, so
    // E(t) = H t + 2 P c (t - tau (1 - exp(-t / tau))).
    let battery = BatteryParams {
        capacity_wh: 1000.0,
        hotel_power_w: 12.0,
        thruster_power_w: 30.0,
        power_exponent: 1.0,
        ..BatteryParams::default()
    };
    let vehicle = vehicle_sim::VehicleConfig {
        battery,
        ..quiet_tupps()
    };
    let tau = match &vehicle.model {
        ModelParams::Dynamic(p) => p.thruster_time_constant,
        ModelParams::Kinematic(_) => unreachable!(),
    };
    let c = 0.7;
    let t = 100.0;
    let sim = Simulation::new(config(t), vehicle, World::new()).unwrap();
    let out = sim.run(Box::new(Constant(ThrustCommand::both(c)))).unwrap();
    assert_eq!(out.end, EndReason::TimeLimit);
    let expected_j = 12.0 * t + 2.0 * 30.0 * c * (t - tau * (1.0 - (-t / tau).exp()));
    let got_j = out.energy_used_wh * 3600.0;
    assert!(
        (got_j - expected_j).abs() < 1e-6 * expected_j,
        "{got_j} J vs {expected_j} J"
    );
    // The log's battery column agrees.
    let last = out.log.records.last().unwrap();
    assert_eq!(last.t, t);
    assert!((last.energy_wh.unwrap() - out.energy_used_wh).abs() < 1e-12);
    assert!((last.battery.unwrap() - (1.0 - expected_j / 3.6e6)).abs() < 1e-9);
}

#[test]
fn bollard_power_law_at_steady_thrust() {
    // Thrusters already at the command: E = (H + 2 P c^1.5) t.
    let battery = BatteryParams {
        hotel_power_w: 20.0,
        thruster_power_w: 25.0,
        power_exponent: 1.5,
        ..BatteryParams::default()
    };
    let model = VehicleModel::new(&ModelParams::default()).unwrap();
    let c: Real = 0.64;
    let mut s = VehicleState {
        thrust_port: c,
        thrust_starboard: -c,
        ..VehicleState::at_rest(0.0, 0.0, 0.0)
    };
    let mut e = 0.0;
    for _ in 0..10_000 {
        e += model
            .step_with_power(
                &mut s,
                ThrustCommand::new(c, -c),
                &Current::None,
                0.01,
                |a, b| battery.power(a, b),
            )
            .unwrap();
    }
    let expected = (20.0 + 2.0 * 25.0 * c.powf(1.5)) * 100.0;
    assert!((e - expected).abs() < 1e-9 * expected, "{e} vs {expected}");
}

#[test]
fn warning_then_empty_then_the_vehicle_stops() {
    // 0.05 Wh at 180 W total load (hotel 20 + 2 x 80 at full thrust, exponent 1): the 20 %
    // warning falls at 0.8 of the endurance, 0.8 s, and the battery is empty at 1.0 s,
    // within the thruster lag's small shortfall.
    let battery = BatteryParams {
        capacity_wh: 0.05,
        hotel_power_w: 20.0,
        thruster_power_w: 80.0,
        power_exponent: 1.0,
        warning_fraction: 0.2,
        initial_charge: 1.0,
    };
    let vehicle = vehicle_sim::VehicleConfig {
        battery,
        ..quiet_tupps()
    };
    let sim = Simulation::new(config(60.0), vehicle, World::new()).unwrap();
    let out = sim
        .run(Box::new(Constant(ThrustCommand::both(1.0))))
        .unwrap();
    let time_of = |tag: &str| {
        out.log
            .events
            .iter()
            .find(|e| e.kind.tag() == tag)
            .map(|e| e.t)
            .unwrap_or_else(|| panic!("no {tag} event"))
    };
    let endurance = 0.05 * 3600.0 / 180.0;
    let lag_loss = 2.0 * 80.0 * 0.08 / 180.0; // seconds of full load lost to the lag
    let (warn, empty) = (time_of("battery_warning"), time_of("battery_empty"));
    assert!(
        (warn - (0.8 * endurance + lag_loss)).abs() < 0.011,
        "warning at {warn}"
    );
    assert!(
        (empty - (endurance + lag_loss)).abs() < 0.011,
        "empty at {empty}"
    );
    assert_eq!(out.end, EndReason::BatteryDepleted);
    assert_eq!(out.battery_remaining, 0.0);
    // After depletion the thrusters decay to zero and the vehicle comes to rest.
    assert!(out.final_state.surge.abs() < 0.01);
    assert!(out.final_state.thrust_port.abs() < 1e-6);
}

#[test]
fn remus_endurance_at_survey_speed_is_about_a_day() {
    // Case study V: the REMUS 100 surveys at 1 m/s with an endurance of about 24 h. Fly a
    // long line at 1 m/s on 5 % of the battery and scale the time to empty up.
    use vehicle_sim::{LineOfSight, LosParams, NavSensorParams, SimConfig, VehicleConfig};
    let mut v = VehicleConfig::remus100();
    v.battery.initial_charge = 0.05;
    v.nav = NavSensorParams::exact();
    let sim = Simulation::new(
        SimConfig {
            dt: 0.1,
            control_period: 1.0,
            log_period: 10.0,
            max_time: 6000.0,
            ..SimConfig::default()
        },
        v,
        World::new(),
    )
    .unwrap();
    let line = LineOfSight::new(
        vec![grid::Point::new(0.0, 0.0), grid::Point::new(100_000.0, 0.0)],
        LosParams {
            speed: 1.0,
            lookahead: 20.0,
            ..LosParams::default()
        },
    )
    .unwrap();
    let out = sim.run(Box::new(line)).unwrap();
    let empty = out
        .log
        .events
        .iter()
        .find(|e| e.kind == EventKind::BatteryEmpty)
        .expect("battery runs out")
        .t;
    let endurance_h = empty / 0.05 / 3600.0;
    assert!((22.0..26.0).contains(&endurance_h), "{endurance_h} h");
    // It went about 1 m/s the whole time.
    let x_at_empty = out.log.records.iter().rfind(|r| r.t <= empty).unwrap().x;
    assert!(
        (x_at_empty / empty - 1.0).abs() < 0.02,
        "{} m in {empty} s",
        x_at_empty
    );
}
