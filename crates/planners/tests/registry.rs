//! Building planners by name from `name=value` strings and TOML tables.

use grid::{OccupancyGrid, Point};
use planners::registry::{self, PLANNERS, RegistryError};
use planners::{PlanError, Problem};

#[test]
fn every_entry_builds_with_defaults_and_names_agree() {
    let grid = OccupancyGrid::from_ascii("....\n....", Point::origin(), 1.0).unwrap();
    let p = Problem::new(&grid, Point::new(0.5, 0.5), Point::new(3.5, 1.5));
    for entry in PLANNERS {
        let planner = entry.build(&[]).unwrap();
        assert_eq!(planner.name(), entry.name);
        assert!(planner.plan(&p).is_ok(), "{}", entry.name);
        // Every default round-trips through name=value.
        let defaults = entry.defaults();
        assert!(!defaults.is_empty());
        for (name, value) in &defaults {
            let text = match value {
                toml::Value::String(s) => s.clone(),
                v => v.to_string(),
            };
            entry
                .build(&[(name.as_str(), text.as_str())])
                .unwrap_or_else(|e| panic!("{}: {name}={text}: {e}", entry.name));
        }
    }
    for name in ["astar", "jps", "dijkstra", "theta-star", "lazy-theta-star"] {
        assert!(registry::names().contains(&name));
    }
}

#[test]
fn typed_values_are_parsed_and_applied() {
    let grid = OccupancyGrid::from_ascii("..........", Point::origin(), 1.0).unwrap();
    let p = Problem::new(&grid, Point::new(0.5, 0.5), Point::new(9.5, 0.5));
    let planner = registry::build("astar", &[("max_expansions", "3")]).unwrap();
    assert!(matches!(
        planner.plan(&p),
        Err(PlanError::BudgetExhausted { budget: 3, .. })
    ));
    // An integer where a float is expected is fine.
    registry::build("astar", &[("connection_distance", "10")]).unwrap();
    let planner = registry::build("astar", &[("every_cell", "true")]).unwrap();
    assert_eq!(planner.plan(&p).unwrap().waypoints.len(), 10);
}

#[test]
fn errors_name_the_planner_and_parameter() {
    let err = registry::build("a-star", &[]).unwrap_err();
    assert!(matches!(err, RegistryError::UnknownPlanner { ref name, .. } if name == "a-star"));
    assert!(err.to_string().contains("astar, jps"));

    let err = registry::build("jps", &[("connectivity", "4")]).unwrap_err();
    assert!(matches!(
        err,
        RegistryError::UnknownParameter { planner: "jps", ref name, .. } if name == "connectivity"
    ));

    let err = registry::build("astar", &[("connectivity", "6")]).unwrap_err();
    let RegistryError::InvalidValue {
        planner,
        name,
        value,
        reason,
    } = err
    else {
        panic!("{err:?}")
    };
    assert_eq!(
        (planner, name.as_str(), value.as_str()),
        ("astar", "connectivity", "6")
    );
    assert!(reason.contains("4 or 8"), "{reason}");

    let err = registry::build("astar", &[("heuristic", "cosine")]).unwrap_err();
    assert!(matches!(err, RegistryError::InvalidValue { ref name, .. } if name == "heuristic"));
    assert!(err.to_string().contains("octile"), "{err}");

    let err = registry::build("astar", &[("smooth", "yes")]).unwrap_err();
    assert!(
        matches!(err, RegistryError::InvalidValue { ref reason, .. } if reason == "expected true or false")
    );

    let err = registry::build("astar", &[("heuristic_weight", "-2")]).unwrap_err();
    assert!(matches!(
        err,
        RegistryError::Rejected {
            planner: "astar",
            source: PlanError::InvalidParameter {
                name: "heuristic_weight",
                ..
            }
        }
    ));

    let err = registry::build("astar", &[("smooth", "true"), ("smooth", "false")]).unwrap_err();
    assert!(matches!(err, RegistryError::DuplicateParameter { .. }));

    assert!(matches!(
        registry::parse_assignment("=3"),
        Err(RegistryError::MalformedParameter { .. })
    ));
}

#[test]
fn build_from_toml_table() {
    let table: toml::Table = "connectivity = 4\nheuristic = \"manhattan\""
        .parse()
        .unwrap();
    registry::build_from_table("astar", &table).unwrap();
    let table: toml::Table = "connectivity = \"four\"".parse().unwrap();
    assert!(matches!(
        registry::build_from_table("astar", &table),
        Err(RegistryError::InvalidValue { .. })
    ));
    let table: toml::Table = "bogus = 1".parse().unwrap();
    assert!(matches!(
        registry::build_from_table("theta-star", &table),
        Err(RegistryError::UnknownParameter { .. })
    ));
}
