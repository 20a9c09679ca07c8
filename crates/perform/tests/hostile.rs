//! Issue 15: numbers a scenario reads that would make a run's output infinite or off the
//! score scale are refused at their line and column, before anything runs.

use perform::{PerformError, Scenario, ScenarioProblem};
use std::path::Path;

const SURVEY: &str = r#"name = "survey"
[map]
size = [20.0, 12.0]
resolution = 0.5
[vehicle]
start = [0.0, 0.0]
[[tasks]]
name = "survey"
kind = "survey"
survey = { center = [10.0, 6.0], length = 8.0, width = 4.0, heading = 0.0, spacing = 2.0 }
score = { prior = 5.0 }
"#;

/// The single problem of `text`: (line, column, message).
fn problem(text: &str) -> (usize, usize, String) {
    match Scenario::from_toml_str(text, Path::new("s.toml")) {
        Err(PerformError::Scenario { problems, .. }) => match problems.as_slice() {
            [
                ScenarioProblem {
                    line,
                    column,
                    message,
                },
            ] => (*line, *column, message.clone()),
            many => panic!("expected one problem, got {many:#?}"),
        },
        other => panic!("expected a scenario error, got {other:?}"),
    }
}

#[test]
fn the_base_scenario_builds() {
    assert!(Scenario::from_toml_str(SURVEY, Path::new("s.toml")).is_ok());
}

#[test]
fn a_prior_of_11_is_off_the_score_scale() {
    let (line, column, message) = problem(&SURVEY.replace("prior = 5.0", "prior = 11.0"));
    // `score = { prior = 11.0 }` on line 11: the value starts at column 19.
    assert_eq!((line, column), (11, 19));
    assert_eq!(
        message,
        "prior score must lie in [0, 10] (with its lower and upper), got 11 in [11, 11]"
    );
    let (_, _, message) =
        problem(&SURVEY.replace("prior = 5.0", "prior = 5.0, lower = -1.0, upper = 6.0"));
    assert!(message.contains("got 5 in [-1, 6]"), "{message}");
    // The ends of the scale are scores.
    for p in ["0.0", "10.0"] {
        let text = SURVEY.replace("prior = 5.0", &format!("prior = {p}"));
        assert!(
            Scenario::from_toml_str(&text, Path::new("s.toml")).is_ok(),
            "{p}"
        );
    }
}

#[test]
fn a_weight_of_1e308_is_refused() {
    let text = SURVEY.replace(
        "score = { prior = 5.0 }",
        "weight = 1e308\nscore = { prior = 5.0 }",
    );
    let (line, column, message) = problem(&text);
    assert_eq!((line, column), (11, 10));
    assert_eq!(
        message,
        "weight must be at most 1e9, got 1e308; weights express relative importance, so scale them all down"
    );
    let text = SURVEY.replace(
        "score = { prior = 5.0 }",
        "weight = 1e9\nscore = { prior = 5.0 }",
    );
    assert!(Scenario::from_toml_str(&text, Path::new("s.toml")).is_ok());
}

#[test]
fn a_position_uncertainty_of_1e308_is_refused() {
    let text = SURVEY.replace(
        "start = [0.0, 0.0]",
        "start = [0.0, 0.0]\nposition_uncertainty = 1e308",
    );
    let (line, column, message) = problem(&text);
    assert_eq!((line, column), (7, 24));
    assert_eq!(
        message,
        "vehicle.position_uncertainty must be at most 1e7 m (the largest map extent), got 1e308"
    );
}

#[test]
fn a_resolution_of_1e308_is_refused() {
    let text = SURVEY.replace("resolution = 0.5", "resolution = 1e308");
    assert!(Scenario::from_toml_str(&text, Path::new("s.toml")).is_err());
}

fn problem_with(text: &str, limits: &grid::Limits) -> (usize, usize, String) {
    match Scenario::from_toml_str_with(text, Path::new("s.toml"), limits) {
        Err(PerformError::Scenario { problems, .. }) => match problems.as_slice() {
            [p] => (p.line, p.column, p.message.clone()),
            many => panic!("expected one problem, got {many:#?}"),
        },
        other => panic!("expected a scenario error, got {other:?}"),
    }
}

#[test]
fn tasks_and_obstacles_are_counted_before_they_are_built() {
    let limits = grid::Limits {
        max_tasks: 2,
        max_obstacles: 2,
        ..grid::Limits::default()
    };
    let task = "\n[[tasks]]\nname = \"t{}\"\nkind = \"deploy\"\nscore = { prior = 5.0 }\n";
    let two = SURVEY.to_string() + &task.replace("{}", "2");
    assert!(Scenario::from_toml_str_with(&two, Path::new("s.toml"), &limits).is_ok());
    let three = two.clone() + &task.replace("{}", "3");
    let (line, column, message) = problem_with(&three, &limits);
    // Located at the first task, line 7.
    assert_eq!(
        (line, column, message.as_str()),
        (
            7,
            1,
            "3 tasks exceed the limit of 2 (raise it with --max-tasks)"
        )
    );
    let obstacle =
        "\n[[obstacles]]\nshape = { kind = \"circle\", center = [3.0, 3.0], radius = 0.5 }\n";
    let three = SURVEY.to_string() + &obstacle.repeat(3);
    let (_, _, message) = problem_with(&three, &limits);
    assert_eq!(
        message,
        "3 obstacles exceed the limit of 2 (raise it with --max-obstacles)"
    );
    // 20,000 obstacles are over the default limit of 10,000.
    let many = SURVEY.to_string() + &obstacle.repeat(20_000);
    let (_, _, message) = problem_with(&many, &grid::Limits::default());
    assert!(
        message.starts_with("20000 obstacles exceed the limit of 10000"),
        "{message}"
    );
}

#[test]
fn a_fine_resolution_is_refused_by_its_cell_count_before_allocating() {
    // 18 x 12 m at 1 mm: 216 million cells (1.7 GB of grids), over the 2^26 cell limit.
    let text = SURVEY
        .replace("size = [20.0, 12.0]", "size = [18.0, 12.0]")
        .replace("resolution = 0.5", "resolution = 0.001");
    let (_, _, message) = problem_with(&text, &grid::Limits::default());
    assert!(
        message.contains("grid of 18000 x 12000 cells exceeds the limit of 67108864 cells"),
        "{message}"
    );
}

#[test]
fn a_scenario_or_map_that_is_dev_zero_is_refused_at_the_byte_limit() {
    let limits = grid::Limits {
        max_file_bytes: 4096,
        ..grid::Limits::default()
    };
    let e = Scenario::load_with("/dev/zero", &limits).unwrap_err();
    let PerformError::Io { path, source } = &e else {
        panic!("{e:?}")
    };
    assert_eq!(path, Path::new("/dev/zero"));
    assert_eq!(
        source.to_string(),
        "4097 bytes exceed the limit of 4096 (raise it with --max-file-mib)"
    );
    let text = SURVEY.replace(
        "[map]\nsize = [20.0, 12.0]\nresolution = 0.5\n",
        "map = \"/dev/zero\"\n",
    );
    let (line, _, message) = problem_with(&text, &limits);
    assert_eq!(line, 2);
    assert!(
        message.contains("4097 bytes exceed the limit of 4096"),
        "{message}"
    );
}

#[test]
fn a_start_inside_an_obstacle_is_refused_as_plan_refuses_it() {
    let text = SURVEY.replace("start = [0.0, 0.0]", "start = [3.0, 3.0]")
        + "\n[[obstacles]]\nshape = { kind = \"circle\", center = [3.2, 3.0], radius = 0.5 }\n";
    let s = Scenario::from_toml_str(&text, Path::new("s.toml")).unwrap();
    let e = perform::instance::Instance::nominal(&s).unwrap_err();
    let PerformError::Plan { context, source } = &e else {
        panic!("{e:?}")
    };
    assert!(
        matches!(source, planners::PlanError::StartBlocked { start } if start.x == 3.0 && start.y == 3.0),
        "{source:?}"
    );
    assert!(
        context.starts_with("the vehicle starts inside obstacle 0 (a circle)"),
        "{context}"
    );
    // 0.6 m away from the centre the start is outside the 0.5 m circle: it builds.
    let text = text.replace("center = [3.2, 3.0]", "center = [3.6, 3.0]");
    let s = Scenario::from_toml_str(&text, Path::new("s.toml")).unwrap();
    assert!(perform::instance::Instance::nominal(&s).is_ok());
}

#[test]
fn a_seed_over_2_pow_53_is_refused_at_its_key() {
    let text = SURVEY.replace(
        "name = \"survey\"\n[map]",
        "name = \"survey\"\nseed = 9007199254740992\n[map]",
    );
    let (line, column, message) = problem(&text);
    assert_eq!((line, column), (2, 8));
    assert!(
        message.contains("9007199254740992 is over 2^53 - 1"),
        "{message}"
    );
    let text = SURVEY.replace(
        "name = \"survey\"\n[map]",
        "name = \"survey\"\nseed = 9007199254740991\n[map]",
    );
    let scenario = Scenario::from_toml_str(&text, Path::new("s.toml")).unwrap();
    assert_eq!(scenario.seed, (1 << 53) - 1);
}

#[test]
fn an_unknown_key_in_an_inline_survey_is_located() {
    let text = SURVEY.replace("spacing = 2.0 }", "spacing = 2.0, spaceing = 3.0 }");
    let (line, _, message) = problem(&text);
    assert_eq!(line, 10);
    assert!(message.contains("spaceing"), "{message}");
    let text = SURVEY.replace("prior = 5.0 }", "prior = 5.0, priro = 1.0 }");
    let (line, _, message) = problem(&text);
    assert_eq!(line, 11);
    assert!(message.contains("priro"), "{message}");
}

#[test]
fn a_planner_over_the_node_limit_is_refused_when_the_scenario_is_read() {
    let text = format!(
        "{SURVEY}[[autonomy]]\nname = \"PRM\"\nplanner = \"prm\"\nparams = {{ nodes = 2147483648 }}\n"
    );
    // Located at the autonomy's table, the line after the survey's 11.
    let (line, _, message) = problem(&text);
    assert_eq!(line, 12);
    assert_eq!(
        message,
        "autonomy \"PRM\": planner budget: 2147483648 nodes exceed the limit of 1000000 (raise it with --max-nodes)"
    );
    let raised = grid::Limits {
        max_nodes: 1 << 32,
        max_memory: 1 << 40,
        ..grid::Limits::DEFAULT
    };
    assert!(Scenario::from_toml_str_with(&text, Path::new("s.toml"), &raised).is_ok());
}

/// Issue 15: a metric outside its fuzzy input's domain is scored at the domain's bound (the
/// dissertation's rule) and said so: a warning on the run and `saturated_to` in the report.
/// Case VI's station-keeping input `distance` has the domain [0, 20] m.
#[test]
fn a_metric_outside_its_fuzzy_domain_is_reported_as_saturated() {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/case-study-6-fis.toml"
    ));
    let run_with = |radius: &str| {
        let text = std::fs::read_to_string(path).unwrap().replace(
            "station_keeping_radius = 5.5",
            &format!("station_keeping_radius = {radius}"),
        );
        let scenario = Scenario::from_toml_str(&text, path).unwrap();
        perform::run(&scenario, &perform::RunOptions::default()).unwrap()
    };
    let set = run_with("1000.0");
    let run = &set.runs[0];
    let notes: Vec<&String> = run
        .warnings
        .iter()
        .filter(|w| w.contains("outside"))
        .collect();
    assert_eq!(notes.len(), 1, "{:?}", run.warnings);
    assert!(
        notes[0].contains(
            "metric station_keeping_radius = 1000 is outside the domain of input distance: scored as 20"
        ),
        "{}",
        notes[0]
    );
    let json: serde_json::Value =
        serde_json::from_str(&perform::report::report_json(&set).unwrap()).unwrap();
    let inputs: Vec<&serde_json::Value> = json["runs"][0]["tasks"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|t| t["scoring"]["inputs"].as_array())
        .flatten()
        .collect();
    let saturated: Vec<_> = inputs
        .iter()
        .filter(|i| i.get("saturated_to").is_some())
        .collect();
    assert_eq!(saturated.len(), 1, "{inputs:?}");
    assert_eq!(saturated[0]["crisp"], 1000.0);
    assert_eq!(saturated[0]["saturated_to"], 20.0);
    // Scored as its bound: the same task score as a radius of exactly 20 m, which is no
    // saturation.
    let at_bound = run_with("20.0");
    assert!(
        at_bound.runs[0]
            .warnings
            .iter()
            .all(|w| !w.contains("outside"))
    );
    let task = |s: &perform::RunSet| {
        s.runs[0]
            .tasks
            .iter()
            .find_map(|t| {
                t.scored
                    .scoring()
                    .filter(|sc| sc.inputs.iter().any(|i| i.input == "distance"))
                    .map(|sc| sc.score.crisp)
            })
            .unwrap()
    };
    assert_eq!(task(&set), task(&at_bound));
}
