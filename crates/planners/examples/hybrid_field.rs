//! The hybrid PFM/A* planner on the Chapter 3 U-shape: PFM alone is trapped, the hybrid
//! reaches the goal; its field becomes the vehicle's heading matrix and takes a newly
//! detected obstacle in real time.
//!
//! `cargo run -p planners --example hybrid_field`
#![allow(clippy::print_stdout)]

use grid::{Cell, Map};
use planners::field::SpeedParams;
use planners::hybrid::{Hybrid, HybridParams};
use planners::pfm::{Pfm, PfmParams};
use planners::{PlanError, Planner, Problem};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/ch3-u-shape/map.toml");
    let map = Map::load(path)?;
    let problem = Problem::new(map.grid(), map.start().unwrap(), map.goal().unwrap());

    // Table 3.1, U-shaped: alpha 10, beta 1000, k_A 600.
    let trapped = Pfm::new(PfmParams::default())?.plan(&problem);
    println!("pfm: {trapped:?}");
    assert!(matches!(trapped, Err(PlanError::LocalMinimum { .. })));

    let hybrid = Hybrid::new(HybridParams::default())?;
    let plan = hybrid.plan(&problem)?;
    println!(
        "hybrid: {:.1} m in {} steps",
        plan.length, plan.stats.iterations
    );
    assert_eq!(plan.waypoints.last(), Some(&problem.goal));

    // What the vehicle indexes by its cell.
    let mut built = hybrid.build(&problem)?;
    let matrix = built.field.heading_matrix(&SpeedParams::default());
    let (yaw, speed) = matrix.at(problem.start).expect("a command at the start");
    println!(
        "at the start: heading {:.1} deg, {speed} m/s",
        yaw.to_degrees()
    );

    // A 3 x 3 m obstacle is detected on the way: only its range of influence is recomputed.
    let cells: Vec<Cell> = (0..3)
        .flat_map(|dy| (0..3).map(move |dx| Cell::new(8 + dx, 14 + dy)))
        .collect();
    let update = built.field.add_obstacles(&cells);
    println!(
        "update: {} of {} cells in {:?}",
        update.cells,
        map.grid().geometry().len(),
        update.time
    );
    assert!(update.cells < map.grid().geometry().len() / 5);
    Ok(())
}
