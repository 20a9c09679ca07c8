//! `perform-cli init` writes templates that run as they are; `perform-cli list` names the
//! metrics (with units), planners (with defaults) and presets a scenario may use (issue 16).

mod common;

use common::{perform, stderr, stdout};

#[test]
fn every_template_checks_runs_and_scores() {
    let dir = common::temp_dir("init");
    for kind in ["transit", "survey"] {
        let file = dir.join(format!("{kind}.toml"));
        let o = perform(&["init", "--kind", kind, "--out", file.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let text = std::fs::read_to_string(&file).unwrap();
        assert!(text.starts_with(&format!("# A {kind} test")), "{text}");
        // Printing gives the same text.
        let o = perform(&["init", "--kind", kind]);
        assert_eq!(stdout(&o), text);
        let o = perform(&["mission", "show", file.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
        let out = dir.join(format!("out-{kind}"));
        let o = perform(&[
            "run",
            file.to_str().unwrap(),
            "--fast",
            "--no-figures",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{kind}: {}", stderr(&o));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        for run in v["runs"].as_array().unwrap() {
            assert_eq!(run["status"], "ok", "{kind}: {run}");
            let y = run["mission"]["crisp"].as_f64().unwrap();
            assert!((0.0..=10.0).contains(&y), "{kind}: {y}");
        }
    }
    // An existing file is not overwritten.
    let file = dir.join("transit.toml");
    std::fs::write(&file, "mine").unwrap();
    let o = perform(&["init", "--out", file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("exists"), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
    let o = perform(&["init", "--kind", "docking"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn list_names_metrics_with_units_planners_with_defaults_and_presets() {
    let o = perform(&["list", "metrics"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    let row = |name: &str| {
        text.lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("no {name} in {text}"))
            .to_string()
    };
    assert_eq!(row("total_distance").split_whitespace().nth(1), Some("m"));
    assert_eq!(row("cpa").split_whitespace().nth(1), Some("m"));
    assert_eq!(row("duration").split_whitespace().nth(1), Some("s"));
    let o = perform(&["list", "planners"]);
    let text = stdout(&o);
    assert!(text.lines().any(|l| l.starts_with("astar: ")), "{text}");
    let prm = text
        .lines()
        .find(|l| l.starts_with("prm (seeded): "))
        .unwrap();
    assert!(prm.contains("nodes = "), "{prm}");
    let o = perform(&["list", "presets"]);
    let text = stdout(&o);
    let tupps = text.lines().find(|l| l.starts_with("tupps ")).unwrap();
    // TUPPS is 0.9 m x 0.6 m with a 0.45 m footprint (vehicle-sim's preset).
    let cols: Vec<&str> = tupps.split_whitespace().collect();
    assert_eq!(cols[cols.len() - 3..], ["0.9", "0.6", "0.45"], "{tupps}");
    assert!(text.contains("remus100"), "{text}");
}

/// Issue 16: completions and man pages come from the argument definitions, so every
/// subcommand and flag the parser knows is in them.
#[test]
fn completions_and_man_pages_cover_every_command() {
    let o = perform(&["completions", "bash"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let bash = stdout(&o);
    assert!(bash.contains("_perform__cli()"), "{bash}");
    for word in [
        "run",
        "score",
        "sweep",
        "--max-nodes",
        "--geojson",
        "--topic",
    ] {
        assert!(
            bash.contains(word),
            "{word} missing from the bash completions"
        );
    }
    assert_eq!(perform(&["completions", "tcsh"]).status.code(), Some(2));
    let o = perform(&["man"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let page = stdout(&o);
    assert!(
        page.starts_with(".ie") || page.contains(".TH perform-cli 1"),
        "{page}"
    );
    assert!(page.contains("completions"), "{page}");
    let dir = std::env::temp_dir().join(format!("perform-man-{}", std::process::id()));
    let o = perform(&["man", "--out", dir.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let run = std::fs::read_to_string(dir.join("perform-cli-run.1")).unwrap();
    assert!(run.contains(".TH perform-cli-run 1"), "{run}");
    assert!(run.contains("max\\-iterations"), "{run}");
    assert!(dir.join("perform-cli-sweep.1").is_file());
    assert!(dir.join("perform-cli-fis-eval.1").is_file());
    std::fs::remove_dir_all(&dir).ok();
}
