//! `perform-cli mission diff|show` on scenario files.

mod common;

use std::path::PathBuf;
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_perform-cli"))
}

fn temp_dir(tag: &str) -> PathBuf {
    common::temp_dir(&format!("mission-{tag}"))
}

const TRANSIT: &str = r#"
name = "one-transit"
[[tasks]]
name = "transit"
kind = "transit"
behaviours = ["avoid-new-obstacle"]
score = { prior = 8.0 }
"#;

const COMBINED: &str = r#"
name = "combined"
[[tasks]]
name = "transit-1"
kind = "transit"
behaviours = ["avoid-new-obstacle"]
score = { prior = 8.0 }
[[tasks]]
name = "survey"
kind = "survey"
score = { prior = 7.0 }
[[tasks]]
name = "transit-2"
kind = "transit"
behaviours = ["avoid-new-obstacle"]
score = { prior = 8.0 }
"#;

#[test]
fn diff_reports_shared_kinds_and_redundant_tests() {
    let d = temp_dir("diff");
    std::fs::write(d.join("a.toml"), TRANSIT).unwrap();
    std::fs::write(d.join("b.toml"), COMBINED).unwrap();
    let out = bin()
        .args(["mission", "diff"])
        .arg(d.join("a.toml"))
        .arg(d.join("b.toml"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("  shared:    transit\n"), "{text}");
    assert!(text.contains("  only in B: survey\n"), "{text}");
    assert!(
        text.contains("B's transit-1, transit-2 repeat tasks A already tests"),
        "{text}"
    );
    assert!(
        text.contains("within B: transit-1 and transit-2 are the same test"),
        "{text}"
    );

    let out = bin()
        .args(["mission", "diff", "--json"])
        .arg(d.join("a.toml"))
        .arg(d.join("b.toml"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["diff"]["shared_kinds"], serde_json::json!(["transit"]));
    assert_eq!(v["diff"]["kinds_only_in_b"], serde_json::json!(["survey"]));
    assert_eq!(
        v["diff"]["redundant_in_b"],
        serde_json::json!(["transit-1", "transit-2"])
    );
    assert_eq!(
        v["redundant_in_b"],
        serde_json::json!([["transit-1", "transit-2"]])
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn show_prints_paths_through_the_graph() {
    let d = temp_dir("show");
    std::fs::write(d.join("b.toml"), COMBINED).unwrap();
    let out = bin()
        .args(["mission", "show"])
        .arg(d.join("b.toml"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("start --launch--> transit-1 --task-complete--> survey --task-complete--> transit-2 --task-complete--> end"),
        "{text}"
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn malformed_scenarios_exit_2_with_a_located_message() {
    let d = temp_dir("bad");
    std::fs::write(d.join("a.toml"), TRANSIT).unwrap();
    std::fs::write(d.join("bad.toml"), "name = \"x\"\n[[tasks]]\nname = \"t\"\nkind = \"transit\"\nweight = -1.0\nscore = { prior = 1.0 }\n").unwrap();
    let out = bin()
        .args(["mission", "diff"])
        .arg(d.join("a.toml"))
        .arg(d.join("bad.toml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("bad.toml:5:10: weight must be a finite number >= 0, got -1"),
        "{err}"
    );
    let out = bin()
        .args(["mission", "show"])
        .arg(d.join("missing.toml"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn case_study_4_repeats_case_study_1s_transit_test() {
    // Section 8.2.2: "Task 1 & 3 are the same type of task", already tested in Case Study I.
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures");
    let out = bin()
        .args(["mission", "diff", "--json"])
        .arg(root.join("case-study-1.toml"))
        .arg(root.join("case-study-4.toml"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["diff"]["shared_kinds"], serde_json::json!(["transit"]));
    assert_eq!(v["diff"]["kinds_only_in_b"], serde_json::json!(["survey"]));
    assert_eq!(
        v["diff"]["redundant_in_b"],
        serde_json::json!(["transit-1", "transit-2"])
    );
    assert_eq!(
        v["redundant_in_b"],
        serde_json::json!([["transit-1", "transit-2"]])
    );
}
