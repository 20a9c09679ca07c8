//! The run pipeline on small scenarios: detection and replanning, event transitions,
//! parameters, station keeping and docking, reproducibility.

use perform::SegmentEnd;
use perform::{MetricValue, RunOptions, RunSet, Scenario, run};
use std::path::Path;

fn scenario(text: &str) -> Scenario {
    Scenario::from_toml_str(text, Path::new("inline.toml")).unwrap_or_else(|e| panic!("{e}"))
}

fn go(text: &str) -> RunSet {
    run(&scenario(text), &RunOptions::default()).unwrap()
}

fn num(m: &perform::evaluate::Metrics, k: &str) -> f64 {
    match m.get(k) {
        Some(MetricValue::Number(v)) => *v,
        other => panic!("metric {k}: {other:?}"),
    }
}

const OPEN: &str = r#"
name = "open"
seed = 3
[map]
size = [20.0, 12.0]
resolution = 0.25
buffer = 0.3
vehicle_radius = 0.45
[vehicle]
start = [1.0, 6.0]
speed = 0.6
[sim]
time_limit = 200.0
"#;

fn with(extra: &str) -> String {
    format!("{OPEN}{extra}")
}

const TRANSIT: &str = r#"
[[tasks]]
name = "go"
kind = "transit"
goal = [18.0, 6.0]
goal_tolerance = 0.3
score = { prior = 5.0 }
"#;

#[test]
fn an_unknown_obstacle_is_detected_and_avoided_by_replanning() {
    let text = with(&format!(
        "[[obstacles]]\nshape = {{ kind = \"circle\", center = [10.0, 6.0], radius = 1.0 }}\nknown = false\n[[autonomy]]\nname = \"A*\"\nplanner = \"astar\"\n[[autonomy]]\nname = \"blind\"\nplanner = \"astar\"\nreplan = false\n{TRANSIT}"
    ));
    let set = go(&text);
    let (seeing, blind) = (&set.runs[0], &set.runs[1]);
    assert!(seeing.error().is_none() && blind.error().is_none());
    let t = &seeing.tasks[0];
    assert_eq!(t.end, Some(SegmentEnd::TaskComplete));
    assert!(t.replans >= 1, "{}", t.replans);
    // The first plan went straight through the unknown obstacle; the flown path did not.
    let through = t.planned_path.windows(2).any(|w| {
        let (a, b) = (
            grid::Point::new(w[0][0], w[0][1]),
            grid::Point::new(w[1][0], w[1][1]),
        );
        grid::point_segment_distance(grid::Point::new(10.0, 6.0), a, b) < 1.0
    });
    assert!(through, "{:?}", t.planned_path);
    let cpa = num(&t.metrics, "cpa");
    assert!(cpa > 0.2, "cpa {cpa}");
    assert!(num(&t.metrics, "total_distance") > 17.0);
    // Without replanning the vehicle drives into it.
    assert_eq!(blind.tasks[0].replans, 0);
    assert_eq!(num(&blind.tasks[0].metrics, "cpa"), 0.0);
    assert!(
        blind
            .log
            .as_ref()
            .unwrap()
            .events
            .iter()
            .any(|e| e.kind.tag() == "collision")
    );
}

#[test]
fn the_same_seed_gives_bit_identical_logs() {
    let text = with(&format!(
        "[[autonomy]]\nname = \"RRT\"\nplanner = \"rrt\"\nparams = {{ connection_distance = 2.0 }}\n{TRANSIT}"
    ));
    let a = go(&text);
    let b = go(&text);
    assert_eq!(a.runs[0].log, b.runs[0].log);
    assert_eq!(a.runs[0].mission, b.runs[0].mission);
    let s = scenario(&text);
    let c = run(
        &s,
        &RunOptions {
            seed: Some(99),
            fast: false,
        },
    )
    .unwrap();
    assert_eq!(c.seed, 99);
    // RRT's tree, and so its path, depends on the seed.
    assert_ne!(
        a.runs[0].tasks[0].planned_path,
        c.runs[0].tasks[0].planned_path
    );
}

#[test]
fn a_battery_warning_takes_the_battery_transition() {
    let text = with(
        r#"
[vehicle.config.battery]
capacity_wh = 2.0
warning_fraction = 0.5
[[autonomy]]
name = "A*"
planner = "astar"
[[tasks]]
name = "survey"
kind = "survey"
survey = { center = [10.0, 6.0], length = 16.0, width = 8.0, spacing = 1.0, planned = false }
[[tasks]]
name = "home"
kind = "transit"
goal = [1.5, 1.5]
[[transitions]]
from = "start"
event = "launch"
to = "survey"
[[transitions]]
from = "survey"
event = "finish-survey"
to = "home"
[[transitions]]
from = "survey"
event = "detect-battery-charge-warning"
on = "battery-warning"
to = "home"
[[transitions]]
from = "home"
event = "arrive"
to = "end"
[[objectives]]
name = "endurance"
score = { prior = 5.0 }
"#,
    );
    let text = text.replace("speed = 0.6", "speed = 0.6\n");
    let set = go(&text);
    let r = &set.runs[0];
    assert!(r.error().is_none(), "{:?}", r.error());
    let survey = &r.tasks[0];
    assert_eq!(survey.end, Some(SegmentEnd::BatteryWarning));
    assert_eq!(
        survey.next_event.as_deref(),
        Some("detect-battery-charge-warning")
    );
    let home = &r.tasks[1];
    assert!(home.reached);
    assert_eq!(home.start_time, survey.end_time);
    // The warning fired at half charge: the survey's last battery reading is about 50 %.
    let at_warning = num(&survey.metrics, "battery_remaining");
    assert!((at_warning - 50.0).abs() < 1.0, "{at_warning}");
    let completion = num(&r.objectives[0].metrics, "survey_completion");
    assert!(completion > 0.0 && completion < 100.0, "{completion}");
    assert_eq!(
        r.objectives[0].metrics.get("completed"),
        Some(&MetricValue::Bool(true))
    );
}

#[test]
fn a_timeout_without_a_transition_stops_the_mission() {
    let text = with(
        r#"
[[autonomy]]
name = "A*"
planner = "astar"
[[tasks]]
name = "go"
kind = "transit"
goal = [18.0, 6.0]
time_limit = 5.0
score = { binary = "completed" }
[[tasks]]
name = "back"
kind = "transit"
goal = [1.0, 6.0]
"#,
    );
    let r = &go(&text).runs[0];
    assert_eq!(r.tasks[0].end, Some(SegmentEnd::Timeout));
    assert!(!r.tasks[1].reached);
    assert!(
        r.warnings.iter().any(|w| w.contains("the mission stopped")),
        "{:?}",
        r.warnings
    );
    // The binary task failed: 0.
    assert_eq!(r.tasks[0].scored.score().unwrap().crisp, 0.0);
    assert_eq!(r.mission.unwrap().crisp, 0.0);
}

#[test]
fn station_keeping_and_docking_give_their_metrics() {
    let text = with(
        r#"
[[autonomy]]
name = "A*"
planner = "astar"
[[tasks]]
name = "hold"
kind = "station-keep"
station = [8.0, 6.0]
zone_radius = 2.0
hold = 20.0
score = { fis = "../../../fixtures/fis/case-study-6-station-keeping.toml", inputs = { distance = "station_keeping_radius" } }
[[tasks]]
name = "dock"
kind = "dock"
dock = [15.0, 6.0]
approach_radius = 3.0
capture_radius = 0.3
"#,
    );
    let s = Scenario::from_toml_str(
        &text,
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/inline.toml"),
    )
    .unwrap();
    let set = run(&s, &RunOptions::default()).unwrap();
    let r = &set.runs[0];
    assert!(r.error().is_none(), "{:?}", r.error());
    let hold = &r.tasks[0];
    let radius = num(&hold.metrics, "station_keeping_radius");
    assert!(radius <= 2.0 + 1e-9 && radius > 0.0, "{radius}");
    assert!(num(&hold.metrics, "duration") >= 20.0);
    let score = hold.scored.score().unwrap();
    assert!(score.crisp > 7.0, "{score:?}");
    let dock = &r.tasks[1];
    let t = num(&dock.metrics, "docking_time");
    // 2.7 m from the approach circle to the capture circle at about 0.6 m/s.
    assert!(t > 2.5 && t < 12.0, "{t}");
}

#[test]
fn ranges_are_drawn_per_instance_and_recorded() {
    let text = OPEN.replace(
        "start = [1.0, 6.0]",
        "start = [1.0, { range = [4.0, 8.0] }]",
    ) + "instances = 3\n"
        + &format!("[[autonomy]]\nname = \"A*\"\nplanner = \"astar\"\n{TRANSIT}");
    // `instances` is a top-level key: put it before the first table.
    let text = text
        .replacen("seed = 3", "seed = 3\ninstances = 3", 1)
        .replace("\ninstances = 3\n[[autonomy]]", "\n[[autonomy]]");
    let set = go(&text);
    assert_eq!(set.runs.len(), 3);
    let ys: Vec<f64> = set
        .runs
        .iter()
        .map(|r| r.parameters["vehicle.start.y"])
        .collect();
    assert!(ys.iter().all(|y| (4.0..=8.0).contains(y)), "{ys:?}");
    assert!(ys[0] != ys[1] && ys[1] != ys[2]);
    for (r, y) in set.runs.iter().zip(&ys) {
        let first = r.log.as_ref().unwrap().records[0];
        assert_eq!(first.y, *y);
    }
}

/// Issue 11 (fair seeds): two autonomies that reach the second task at different times,
/// after different numbers of log records, still fly it with the same sensor noise. The
/// position sensor samples at the log rate, so each record's measured-minus-true position
/// is the noise drawn for that sample.
#[test]
fn autonomies_flying_the_same_task_see_the_same_noise() {
    let text = with(
        r#"
[vehicle.config.nav.position]
noise = { kind = "uniform", half_width = 0.08 }
rate_hz = 10.0
[[autonomy]]
name = "slow"
planner = "astar"
speed = 0.4
[[autonomy]]
name = "fast"
planner = "astar"
speed = 0.8
[[tasks]]
name = "first"
kind = "transit"
goal = [8.0, 6.0]
score = { prior = 5.0 }
[[tasks]]
name = "second"
kind = "transit"
goal = [16.0, 6.0]
score = { prior = 5.0 }
"#,
    );
    let set = go(&text);
    let noise = |r: &perform::RunResult| -> Vec<(f64, f64)> {
        let t0 = r.tasks[1].start_time.unwrap();
        let log = r.log.as_ref().unwrap();
        log.records
            .iter()
            .filter(|rec| rec.t > t0 + 1e-9)
            .take(30)
            .map(|rec| {
                let m = rec.measured.expect("the position sensor is on");
                (m.x - rec.x, m.y - rec.y)
            })
            .collect()
    };
    let (slow, fast) = (&set.runs[0], &set.runs[1]);
    assert!(slow.error().is_none() && fast.error().is_none());
    let (t_slow, t_fast) = (
        slow.tasks[1].start_time.unwrap(),
        fast.tasks[1].start_time.unwrap(),
    );
    assert!(
        t_slow > t_fast + 5.0,
        "the first task took {t_slow} s and {t_fast} s"
    );
    let (a, b) = (noise(slow), noise(fast));
    assert_eq!(a.len(), 30);
    // (x + n) - x recovers n up to the rounding of x + n, which depends on x.
    for (k, (p, q)) in a.iter().zip(&b).enumerate() {
        assert!(
            (p.0 - q.0).abs() < 1e-12 && (p.1 - q.1).abs() < 1e-12,
            "sample {k}: {p:?} and {q:?}"
        );
    }
    // And it is noise: not all zero, spread like a uniform +/- 0.08 m (RMS 0.08 / sqrt 3 = 0.046 m).
    let rms = (a.iter().map(|(x, y)| x * x + y * y).sum::<f64>() / (2.0 * a.len() as f64)).sqrt();
    assert!((0.02..0.1).contains(&rms), "rms {rms}");
}
