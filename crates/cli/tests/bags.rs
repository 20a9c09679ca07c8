//! `perform-cli score` on ROS 2 bags (issue 17): the rosbag2 fixture
//! `fixtures/data/ros2/harbour_bag/` (written by the `rosbags` package's Writer, see
//! `make_bag.py` there) against `expected.json`, computed by that script from the positions
//! it wrote, not by PERFORM.

mod common;

use common::{perform, repo, stderr};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// A transit along the bag's two legs, (0, 0) -> (40, 0) -> (40, 30), with a buoy at
/// (20, 15), radius 5.
fn scenario(dir: &Path) -> PathBuf {
    let text = format!(
        r#"name = "bag-harbour"
[[tasks]]
name = "transit"
kind = "transit"
waypoints = [[40.0, 0.0], [40.0, 30.0]]
goal_tolerance = 2.0
score = {{ fis = "{}", inputs = {{ distance = "total_distance", cpa = "cpa" }}, rescale = {{ distance = [60.0, 200.0] }} }}
[[obstacles]]
shape = {{ kind = "circle", center = [20.0, 15.0], radius = 5.0 }}
"#,
        repo("fixtures/fis/case-study-1-5set.toml").display()
    );
    let p = dir.join("bag.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn expected() -> Value {
    serde_json::from_str(
        &std::fs::read_to_string(repo("fixtures/data/ros2/expected.json")).unwrap(),
    )
    .unwrap()
}

fn score(log: &Path, extra: &[&str]) -> std::process::Output {
    let dir = common::temp_dir("bags");
    let s = scenario(&dir);
    let mut args = vec![
        "score",
        log.to_str().unwrap(),
        "--scenario",
        s.to_str().unwrap(),
        "--task",
        "transit",
    ];
    args.extend_from_slice(extra);
    perform(&args)
}

#[test]
fn a_rosbag2_directory_is_scored_with_the_independent_metrics() {
    let o = score(
        &repo("fixtures/data/ros2/harbour_bag"),
        &["--topic", "/odom", "--json"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let e = expected();
    let m = &v["metrics"];
    let near = |k: &str, r: &str, tol: f64| {
        let (a, b) = (m[k].as_f64().unwrap(), e[r].as_f64().unwrap());
        assert!((a - b).abs() < tol, "{k}: {a} vs {r}: {b}");
    };
    assert_eq!(v["samples"], e["samples"]);
    near("total_distance", "total_distance_m", 1e-9);
    near("duration", "duration_s", 1e-9);
    near("average_speed", "average_speed_mps", 1e-9);
    // The track ends on the goal (40, 30); the buoy at (20, 15), radius 5, is 15 m from
    // the first leg (y = 0) and 20 m from the second (x = 40): 15 m less the radius.
    assert!(m["final_distance_to_goal"].as_f64().unwrap().abs() < 1e-9);
    assert!((m["cpa"].as_f64().unwrap() - 10.0).abs() < 1e-9);
    assert_eq!(v["bag"]["topic"], "/odom");
    assert_eq!(v["bag"]["msg_type"], "nav_msgs/msg/Odometry");
    assert_eq!(v["bag"]["time"], "header_stamp");
    assert_eq!(
        v["bag"]["start_s"].as_f64(),
        e["first_header_stamp_s"].as_f64()
    );
    assert!(stderr(&o).contains("topic /odom (nav_msgs/msg/Odometry), 176 messages"));
}

#[test]
fn a_bag_without_topic_lists_the_candidates_and_exits_2() {
    let o = score(&repo("fixtures/data/ros2/harbour_bag"), &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains(
            "has 3 topics a track can be read from; choose one with --topic: \
             /gps/odom (nav_msgs/msg/Odometry, 36 messages), /odom (nav_msgs/msg/Odometry, \
             176 messages), /goal_pose (geometry_msgs/msg/PoseStamped, 1 message)"
        ),
        "{err}"
    );
}

#[test]
fn an_mcap_file_with_topic_and_log_time() {
    let o = score(
        &repo("fixtures/data/ros2/harbour_bag/harbour_bag.mcap"),
        &["--topic", "/gps/odom", "--log-time", "--json"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let e = expected();
    assert_eq!(v["samples"], e["gps_odom_samples"]);
    assert_eq!(v["bag"]["time"], "log_time");
    let delay = v["bag"]["start_s"].as_f64().unwrap() - e["first_header_stamp_s"].as_f64().unwrap();
    assert!(
        (delay - e["log_time_minus_header_s"].as_f64().unwrap()).abs() < 1e-6,
        "{delay}"
    );
    // /gps/odom is the track 1 m east: it ends 1 m from the goal.
    let d = v["metrics"]["final_distance_to_goal"].as_f64().unwrap();
    assert!((d - 1.0).abs() < 1e-9, "{d}");
}

#[test]
fn a_bag_over_the_sample_limit_is_refused() {
    let o = score(
        &repo("fixtures/data/ros2/harbour_bag"),
        &["--topic", "/odom", "--max-samples", "100"],
    );
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("176 samples exceed the limit of 100 (raise it with --max-samples)"),
        "{err}"
    );
}
