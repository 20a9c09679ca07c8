//! Issue 15: `run`'s output directory is replaced whole (old complete output or new complete
//! output, never a mix, no stale file), SIGINT and SIGTERM stop cleanly with 130 and 143,
//! and a stdout pipe its reader closed ends the program quietly with exit 0.

mod common;

use common::{perform, repo, stderr};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

/// A scenario of `instances` straight transits (no planner): quick to fly, one trajectory
/// and one path figure per instance to write.
fn scenario(dir: &Path, name: &str, instances: u32) -> PathBuf {
    let text = format!(
        r#"name = "{name}"
instances = {instances}
seed = 3
[map]
size = [20.0, 10.0]
[vehicle]
start = [1.0, {{ range = [3.0, 7.0] }}]
[sim]
time_limit = 60.0
[[autonomy]]
name = "straight"
paths = {{ go = [[19.0, 5.0]] }}
[[tasks]]
name = "go"
kind = "transit"
goal = [19.0, 5.0]
score = {{ prior = 5.0 }}
"#
    );
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

fn run(scenario: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    perform(&args)
}

/// Every file under `dir`, relative, sorted.
fn files(dir: &Path) -> Vec<String> {
    fn walk(base: &Path, dir: &Path, out: &mut Vec<String>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(base, &p, out);
            } else {
                out.push(p.strip_prefix(base).unwrap().display().to_string());
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

/// The trajectories a report lists, sorted.
fn listed(out: &Path) -> Vec<String> {
    let report: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let mut names: Vec<String> = report["runs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["trajectory_csv"].as_str().unwrap().to_string())
        .collect();
    names.sort();
    names
}

/// Entries of `dir` whose names start with `.`: staging or old directories left behind.
fn hidden(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect()
}

#[test]
fn a_second_run_into_the_same_directory_leaves_no_stale_file() {
    let dir = common::temp_dir("outputs-stale");
    let out = dir.join("out");
    let big = scenario(&dir, "big", 4);
    let small = scenario(&dir, "small", 1);
    assert!(run(&big, &out, &["--no-figures"]).status.success());
    assert_eq!(listed(&out).len(), 4);
    let o = run(&small, &out, &[]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csvs: Vec<String> = files(&out)
        .into_iter()
        .filter(|f| f.starts_with("runs/"))
        .collect();
    assert_eq!(csvs, listed(&out));
    assert_eq!(csvs.len(), 1);
    assert!(hidden(&dir).is_empty(), "{:?}", hidden(&dir));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_directory_holding_other_files_is_refused_and_left_as_it_was() {
    let dir = common::temp_dir("outputs-foreign");
    let s = scenario(&dir, "one", 1);
    // The scenario's own folder: replacing it would delete the scenario.
    let o = run(&s, &dir, &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("holds files a run's output does not (one.toml)")
            && err.contains("give a directory of its own"),
        "{err}"
    );
    assert_eq!(files(&dir), ["one.toml"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_out_path_through_a_file_names_that_file() {
    let dir = common::temp_dir("outputs-file");
    let s = scenario(&dir, "one", 1);
    std::fs::write(dir.join("notes"), "not a folder").unwrap();
    let out = dir.join("notes").join("sub").join("out");
    let o = run(&s, &out, &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    let file = dir.join("notes");
    assert!(
        err.contains(&format!("{} is a file, not a directory", file.display())),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Whether process `pid` catches `signal` (Linux: the SigCgt mask in /proc).
fn catches(pid: u32, signal: u32) -> bool {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).unwrap_or_default();
    status
        .lines()
        .find_map(|l| l.strip_prefix("SigCgt:"))
        .and_then(|m| u64::from_str_radix(m.trim(), 16).ok())
        .is_some_and(|mask| mask & (1 << (signal - 1)) != 0)
}

fn spawn_run(scenario: &Path, out: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_perform-cli"))
        .args(["run", scenario.to_str().unwrap(), "--out"])
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn kill(child: &Child, signal: &str) {
    let sent = Command::new("kill")
        .args([format!("-{signal}"), child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
}

/// Sends `signal` to a run as soon as its staging directory appears (the write phase has
/// begun), then checks that it exits with `code` and that `out` still holds the earlier
/// complete output, byte for byte, with nothing left beside it.
fn interrupt_while_writing(signal: &str, code: i32) {
    let dir = common::temp_dir(&format!("outputs-{signal}"));
    let out = dir.join("out");
    let old = scenario(&dir, "old", 1);
    assert!(run(&old, &out, &[]).status.success());
    let before = files(&out);
    let report = std::fs::read(out.join("report.json")).unwrap();
    // Enough files that the write phase lasts far longer than the signal takes to land.
    let new = scenario(&dir, "new", 40);
    let mut child = spawn_run(&new, &out);
    let staging = loop {
        if let Some(h) = hidden(&dir).into_iter().find(|h| h.contains("partial")) {
            break h;
        }
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::yield_now();
    };
    kill(&child, signal);
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(code), "{staging}: {err}");
    assert!(err.contains("was left as it was"), "{err}");
    assert_eq!(files(&out), before);
    assert_eq!(std::fs::read(out.join("report.json")).unwrap(), report);
    assert!(hidden(&dir).is_empty(), "{:?}", hidden(&dir));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sigint_while_writing_exits_130_and_leaves_the_old_output() {
    interrupt_while_writing("INT", 130);
}

#[test]
fn sigterm_while_writing_exits_143_and_leaves_the_old_output() {
    interrupt_while_writing("TERM", 143);
}

#[test]
fn sigint_while_computing_exits_130_and_writes_nothing() {
    let dir = common::temp_dir("outputs-computing");
    let out = dir.join("out");
    let s = scenario(&dir, "long", 40);
    let mut child = spawn_run(&s, &out);
    // Wait for the handler: until then SIGINT would kill the process outright.
    while !catches(child.id(), 2) {
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::yield_now();
    }
    kill(&child, "INT");
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(130), "{}", stderr_of(&o));
    assert!(!out.exists());
    assert!(hidden(&dir).is_empty(), "{:?}", hidden(&dir));
    std::fs::remove_dir_all(&dir).ok();
}

fn stderr_of(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs `args` with a stdout pipe closed before the program writes to it.
fn closed_stdout(args: &[&str]) -> std::process::Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_perform-cli"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    child.wait_with_output().unwrap()
}

#[test]
fn a_closed_stdout_pipe_ends_run_json_and_plan_quietly_with_exit_0() {
    let dir = common::temp_dir("outputs-pipe");
    let out = dir.join("out");
    let case6 = repo("fixtures/case-study-6.toml");
    let map = repo("fixtures/ch3-u-shape/map.toml");
    let cases: [Vec<&str>; 2] = [
        vec![
            "run",
            case6.to_str().unwrap(),
            "--json",
            "--fast",
            "--no-figures",
            "--out",
            out.to_str().unwrap(),
        ],
        vec!["plan", map.to_str().unwrap(), "--planner", "astar"],
    ];
    for args in cases {
        let o = closed_stdout(&args);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {}", stderr_of(&o));
        // Quietly: no panic, no error; the run's own warnings (Case VI's weights sum to
        // 1.002) still go to stderr, which is open.
        let stderr = stderr_of(&o);
        assert!(
            stderr.lines().all(|l| l.starts_with("warning: ")),
            "{args:?}: {stderr}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}
