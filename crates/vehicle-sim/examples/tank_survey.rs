//! TUPPS flies a lawnmower survey in the UNH tank and writes its log as CSV.

use vehicle_sim::{
    EndReason, EventKind, LawnmowerParams, LosParams, SimConfig, Simulation, StartState,
    TrajectoryLog, TurnStyle, VehicleConfig, World, lawnmower,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let survey = lawnmower(&LawnmowerParams {
        center: [9.0, 6.0],
        length: 12.0,
        width: 8.0,
        heading: 0.0,
        spacing: 2.0,
        turn: TurnStyle::RunOut { distance: 1.5 },
        start_left: false,
    })?;
    let sim = Simulation::new(
        SimConfig {
            start: StartState {
                x: 1.0,
                y: 3.0,
                ..StartState::default()
            },
            max_time: 600.0,
            seed: 1,
            ..SimConfig::default()
        },
        VehicleConfig::tupps(),
        World::new(),
    )?;
    let out = sim.run(Box::new(survey.line_of_sight(LosParams::default())?))?;
    let path = std::env::temp_dir().join("tank_survey.csv");
    out.log.write_csv_file(&path)?;
    let back = TrajectoryLog::read_csv_file(&path)?;
    std::fs::remove_file(&path)?;

    assert_eq!(out.end, EndReason::Finished);
    let reached = out
        .log
        .events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::WaypointReached { .. }));
    assert_eq!(reached.count(), survey.waypoints.len());
    assert_eq!(back, out.log);
    assert!(out.log.path_length() > survey.line_length());
    Ok(())
}
