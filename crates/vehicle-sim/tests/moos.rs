//! The kinematic model against a real MOOS-IvP uSimMarineV22 run (tests/data/README.md).

use grid::{Real, compass_deg_to_yaw, wrap_angle};
use vehicle_sim::{KinematicModel, KinematicParams, VehicleState};

fn rows(name: &str) -> Vec<Vec<Real>> {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}

/// Replays the logged DESIRED_THRUST / DESIRED_RUDDER open loop through the rudder mode,
/// in uSimMarine's 0.25 s ticks, and returns (speed RMS m/s, heading RMS deg, max position
/// error m) against NAV_* over the helm's run.
fn replay(params: KinematicParams) -> (Real, Real, Real) {
    let model = KinematicModel::new(params).unwrap();
    let cmds = rows("moos_transit_commands.csv");
    let nav = rows("moos_transit_nav.csv");
    let first = &nav[0];
    let mut s = VehicleState::at_rest(first[1], first[2], compass_deg_to_yaw(first[3]));
    let mut t = first[0];
    let mut ci = 0;
    let (mut se, mut he, mut worst, mut n) = (0.0, 0.0, 0.0_f64, 0);
    for row in &nav[1..] {
        let tn = row[0];
        if tn > 234.0 {
            break; // MISSION=complete
        }
        while t < tn {
            while ci + 1 < cmds.len() && cmds[ci + 1][0] <= t {
                ci += 1;
            }
            let (thrust, rudder) = if cmds[ci][0] <= t {
                (cmds[ci][1], cmds[ci][2])
            } else {
                (0.0, 0.0)
            };
            let h = (tn - t).min(0.25);
            model
                .step_rudder(&mut s, thrust, rudder, grid::Vector::zeros(), h)
                .unwrap();
            t += h;
        }
        let dh = wrap_angle(s.yaw - compass_deg_to_yaw(row[3])).to_degrees();
        se += (s.surge - row[4]).powi(2);
        he += dh * dh;
        worst = worst.max((s.x - row[1]).hypot(s.y - row[2]));
        n += 1;
    }
    ((se / n as Real).sqrt(), (he / n as Real).sqrt(), worst)
}

#[test]
fn kinematic_rudder_mode_reproduces_the_usimmarine_log() {
    let (speed, heading, pos) = replay(KinematicParams::moos_transit());
    // 210 s open loop, 400 m of track: speed within a few cm/s, heading within degrees.
    assert!(speed < 0.05, "speed RMS {speed} m/s");
    assert!(heading < 2.5, "heading RMS {heading} deg");
    assert!(pos < 4.0, "max position error {pos} m");
    // Without the turn-speed reference (the older documented formula) the turns are far
    // too fast: the fit is what makes the match.
    let (_, heading_old, _) = replay(KinematicParams {
        turn_speed_reference: None,
        ..KinematicParams::moos_transit()
    });
    assert!(
        heading_old > 20.0,
        "old formula heading RMS {heading_old} deg"
    );
}
