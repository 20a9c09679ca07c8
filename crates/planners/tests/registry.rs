//! Building planners by name from `name=value` strings and TOML tables.

use grid::{OccupancyGrid, Point};
use planners::registry::{self, PLANNERS, RegistryError};
use planners::{PlanError, Problem, Trace};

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

/// Issue 11: what `perform-cli plan --svg` draws comes from the trait, not from a list of
/// planner names. `plan_traced` returns `plan`'s path and the trace the planner kind
/// implies: trees for the RRTs, roadmaps for the PRMs, fields for pfm and the hybrid,
/// nothing for the graph searches (whose expansions only `record_explored` records).
#[test]
fn plan_traced_keeps_the_path_and_traces_by_kind() {
    // One blocked cell, beyond the fields' 5 m range of influence from the straight line.
    let grid = OccupancyGrid::from_ascii(
        "..#.................\n\
         ....................\n\
         ....................\n\
         ....................\n\
         ....................\n\
         ....................\n\
         ....................\n\
         ....................",
        Point::origin(),
        1.0,
    )
    .unwrap();
    let p = Problem::new(&grid, Point::new(0.5, 0.5), Point::new(19.5, 3.5));
    for entry in PLANNERS {
        let planner = entry.build(&[]).unwrap();
        let plain = planner.plan(&p).unwrap();
        let traced = planner.plan_traced(&p).unwrap();
        assert_eq!(traced.waypoints, plain.waypoints, "{}", entry.name);
        assert_eq!(traced.length, plain.length, "{}", entry.name);
        assert!(plain.trace.is_none(), "{}", entry.name);
        let kind = match &traced.trace {
            None => "none",
            Some(Trace::Tree(_)) => "tree",
            Some(Trace::Roadmap(_)) => "roadmap",
            Some(Trace::Field(_)) => "field",
            Some(_) => "other",
        };
        let expected = match entry.name {
            "rrt" | "rrt-star" | "rrt-connect" => "tree",
            "prm" | "prm-star" => "roadmap",
            "pfm" | "hybrid" => "field",
            _ => "none",
        };
        assert_eq!(kind, expected, "{}", entry.name);
        if let Some(trace) = &traced.trace {
            assert!(!trace.segments().is_empty(), "{}", entry.name);
        }
    }
    // A graph search's expansions are traced when its parameters ask.
    let astar = registry::build("astar", &[("record_explored", "true")]).unwrap();
    assert!(matches!(
        astar.plan(&p).unwrap().trace,
        Some(Trace::Tree(ref edges)) if !edges.is_empty()
    ));
}
