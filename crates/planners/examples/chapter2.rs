//! The Chapter 2 study in miniature: A* (with and without the Table 2.1 connection
//! distance), jump point search and Theta* on the U-shaped obstacle configuration.
//!
//! `cargo run -p planners --example chapter2`
#![allow(clippy::print_stdout)]

use grid::Map;
use planners::path::PathMetrics;
use planners::{Problem, registry};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/maps/ch2-u-shape.toml"
    );
    let map = Map::load(path)?;
    let problem = Problem::new(map.grid(), map.start().unwrap(), map.goal().unwrap());
    let checker = map.shape_checker().unwrap();
    let mut lengths = Vec::new();
    for (name, params) in [
        ("astar", vec![]),
        ("astar", vec![("connection_distance", "10")]),
        ("jps", vec![]),
        ("theta-star", vec![]),
    ] {
        let plan = registry::build(name, &params)?.plan(&problem)?;
        let m = PathMetrics::new(&plan.waypoints).with_shape_clearance(&plan.waypoints, &checker);
        println!(
            "{name:<10} {params:?}: {:.3} m, {} waypoints, {} expansions, turning {:.2} rad, clearance {:.2} m",
            plan.length,
            plan.waypoints.len(),
            plan.stats.expansions,
            m.total_turning,
            m.min_clearance.unwrap()
        );
        lengths.push(plan.length);
    }
    // JPS finds A*'s 8-connected optimum; longer moves and any-angle paths are shorter.
    assert!((lengths[0] - lengths[2]).abs() < 1e-9);
    assert!(lengths[1] < lengths[0] && lengths[3] < lengths[0]);
    Ok(())
}
