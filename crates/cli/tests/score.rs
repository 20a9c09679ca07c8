//! `perform-cli score`: scoring logged runs - a real MOOS-IvP alog and vehicle-sim CSVs.

mod common;

use common::{perform, repo};
use serde_json::Value;
use std::path::PathBuf;

fn temp_dir(tag: &str) -> PathBuf {
    common::temp_dir(&format!("score-{tag}"))
}

/// The MOOS transit mission as a scenario task: its five waypoints, scored with Case Study
/// I's system re-scaled to [400, 800] m.
fn moos_scenario(dir: &std::path::Path) -> PathBuf {
    let text = format!(
        r#"name = "moos-transit"
[vehicle]
position_uncertainty = 1.0
[[tasks]]
name = "transit"
kind = "transit"
waypoints = [[60.0, -40.0], [60.0, -160.0], [150.0, -160.0], [180.0, -100.0], [150.0, -40.0]]
goal_tolerance = 5.0
score = {{ fis = "{}", inputs = {{ distance = "total_distance", cpa = "cpa" }}, rescale = {{ distance = [400.0, 800.0] }} }}
[[obstacles]]
shape = {{ kind = "circle", center = [100.0, -100.0], radius = 10.0 }}
"#,
        repo("fixtures/fis/case-study-1-5set.toml").display()
    );
    let p = dir.join("moos.toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn a_real_moos_alog_is_scored_with_the_reference_metrics() {
    let dir = temp_dir("alog");
    let scenario = moos_scenario(&dir);
    let alog = repo("fixtures/data/moos/transit.alog");
    let o = perform(&[
        "score",
        alog.to_str().unwrap(),
        "--scenario",
        scenario.to_str().unwrap(),
        "--task",
        "transit",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let m = &v["metrics"];
    let reference: Value = serde_json::from_str(
        &std::fs::read_to_string(repo("fixtures/data/moos/transit.json")).unwrap(),
    )
    .unwrap();
    let r = &reference["reference_metrics"];
    assert_eq!(v["samples"], 511);
    assert!(
        (m["total_distance"].as_f64().unwrap() - r["total_distance_m"].as_f64().unwrap()).abs()
            < 5e-4
    );
    assert!((m["duration"].as_f64().unwrap() - r["duration_s"].as_f64().unwrap()).abs() < 1e-6);
    assert!(
        (m["average_speed"].as_f64().unwrap()
            - r["avg_speed_distance_over_duration_mps"].as_f64().unwrap())
        .abs()
            < 5e-5
    );
    // eq 7.2 with 1 m per fix over 511 fixes.
    assert!((m["total_distance_uncertainty"].as_f64().unwrap() - 511f64.sqrt()).abs() < 1e-9);
    // The circle at (100, -100) of radius 10 is nearest to the route's x = 60 leg, 40 m from
    // its centre: 30 m, give or take the track's deviation from the leg.
    let cpa = m["cpa"].as_f64().unwrap();
    assert!(cpa > 29.5 && cpa < 31.0, "{cpa}");
    assert!(m["final_distance_to_goal"].as_f64().unwrap() < 13.0);
    let s = &v["score"];
    let (lo, hi, y) = (
        s["lower"].as_f64().unwrap(),
        s["upper"].as_f64().unwrap(),
        s["crisp"].as_f64().unwrap(),
    );
    assert!(lo <= y && y <= hi && (0.0..=10.0).contains(&y), "{s}");
    assert_eq!(v["scoring"]["inputs"][0]["metric"], "total_distance");

    // The underway window alone (helm active to MISSION=complete).
    let o = perform(&[
        "score",
        alog.to_str().unwrap(),
        "--scenario",
        scenario.to_str().unwrap(),
        "--task",
        "transit",
        "--from",
        "23.01542",
        "--to",
        "234.237",
        "--json",
    ]);
    assert!(o.status.success());
    let w: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(w["samples"], 420);
    let d = w["metrics"]["total_distance"].as_f64().unwrap();
    assert!(
        (d - r["underway_window"]["distance_m"].as_f64().unwrap()).abs() < 5e-4,
        "{d}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_simulated_csv_scores_as_it_did_in_the_run() {
    let dir = temp_dir("csv");
    let scenario = repo("fixtures/case-study-1.toml");
    let o = perform(&[
        "run",
        scenario.to_str().unwrap(),
        "--fast",
        "--no-figures",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    for run in report["runs"].as_array().unwrap() {
        let csv = dir.join(run["trajectory_csv"].as_str().unwrap());
        let o = perform(&[
            "score",
            csv.to_str().unwrap(),
            "--scenario",
            scenario.to_str().unwrap(),
            "--task",
            "transit",
            "--json",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: Value = serde_json::from_slice(&o.stdout).unwrap();
        let task = &run["tasks"][0];
        for k in ["total_distance", "cpa", "duration", "average_speed"] {
            let a = v["metrics"][k].as_f64().unwrap();
            let b = task["metrics"][k].as_f64().unwrap();
            assert!((a - b).abs() < 1e-9, "{} {k}: {a} vs {b}", run["autonomy"]);
        }
        assert_eq!(v["score"], task["score"], "{}", run["autonomy"]);
    }
    // Human-readable form.
    let csv = dir.join(report["runs"][0]["trajectory_csv"].as_str().unwrap());
    let o = perform(&[
        "score",
        csv.to_str().unwrap(),
        "--scenario",
        scenario.to_str().unwrap(),
        "--task",
        "transit",
    ]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("total_distance") && text.contains("score (fis:case-study-1-5set)"),
        "{text}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn malformed_logs_and_unknown_tasks_exit_2_with_specific_messages() {
    let dir = temp_dir("bad");
    let scenario = moos_scenario(&dir);
    let s = scenario.to_str().unwrap();
    let cases: [(&str, &str, &str); 4] = [
        (
            "no-speed.csv",
            "t,x,y,heading_rad\n0,0,0,0\n1,1,0,0\n",
            "missing column \"speed\"",
        ),
        (
            "nan.csv",
            "t,x,y,heading_rad,speed\n0,0,0,0,1\n1,NaN,0,0,1\n",
            "line 3: column \"x\" is NaN",
        ),
        (
            "backwards.csv",
            "t,x,y,heading_rad,speed\n1,0,0,0,1\n0,1,0,0,1\n",
            "time 0 is before the previous row's 1",
        ),
        ("empty.csv", "t,x,y,heading_rad,speed\n", "no rows"),
    ];
    for (name, text, expect) in cases {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        let o = perform(&[
            "score",
            p.to_str().unwrap(),
            "--scenario",
            s,
            "--task",
            "transit",
        ]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(name) && err.contains(expect), "{name}: {err}");
    }
    let alog = dir.join("nonav.alog");
    std::fs::write(&alog, "%% LOGSTART 1\n1.0 DEPLOY pHelm true\n2.0 NAV_X\n").unwrap();
    let o = perform(&[
        "score",
        alog.to_str().unwrap(),
        "--scenario",
        s,
        "--task",
        "transit",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("nonav.alog, line 3: expected `time VARIABLE source value`"),
        "{err}"
    );
    let log = repo("fixtures/data/moos/transit.alog");
    let o = perform(&[
        "score",
        log.to_str().unwrap(),
        "--scenario",
        s,
        "--task",
        "survey",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("unknown task or objective \"survey\"; known: transit"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Issue 15: an input outside its fuzzy system's domain is scored at the bound and said so
/// in the text (marked), on stderr (a warning) and in the JSON (`saturated_to`). Case I's
/// 5-set system takes distance in [16, 32] m (the MOOS scenario rescales 400-800 m onto it)
/// and cpa in [0, 4] m (fixtures/fis/case-study-1-5set.toml).
#[test]
fn inputs_outside_the_fuzzy_domain_are_reported_as_saturated() {
    let dir = temp_dir("saturated");
    let scenario = moos_scenario(&dir);
    let alog = repo("fixtures/data/moos/transit.alog");
    let args = [
        "score",
        alog.to_str().unwrap(),
        "--scenario",
        scenario.to_str().unwrap(),
        "--task",
        "transit",
    ];
    let o = perform(&[&args[..], &["--json"]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_slice(&o.stdout).unwrap();
    let domains = [("distance", 16.0, 32.0), ("cpa", 0.0, 4.0)];
    let mut outside = 0;
    for i in v["scoring"]["inputs"].as_array().unwrap() {
        let &(_, lo, hi) = domains.iter().find(|d| i["input"] == d.0).unwrap();
        let crisp = i["crisp"].as_f64().unwrap();
        match i.get("saturated_to") {
            Some(b) => {
                outside += 1;
                assert!(!(lo..=hi).contains(&crisp), "{i}");
                assert_eq!(b.as_f64().unwrap(), crisp.clamp(lo, hi), "{i}");
            }
            None => assert!((lo..=hi).contains(&crisp), "{i}"),
        }
    }
    // The log passes the obstacle at about 30 m, far beyond cpa's 4 m; the distance,
    // 415.9 m rescaled to 16.6, is inside.
    assert_eq!(outside, 1, "{}", v["scoring"]);
    let text = perform(&args);
    let stdout = String::from_utf8_lossy(&text.stdout);
    let stderr = String::from_utf8_lossy(&text.stderr);
    assert_eq!(
        stdout
            .matches("(outside the input's domain: scored as")
            .count(),
        outside,
        "{stdout}"
    );
    assert_eq!(
        stderr.matches("is outside the domain of input").count(),
        outside,
        "{stderr}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
