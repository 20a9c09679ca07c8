//! The user guide in `docs/` checked against the tool (issue 16): every file the pages show
//! (a block marked `<!-- file: NAME -->`) loads with the real loaders and the walk-through
//! runs as it says; and for each table of each schema, every key the loader accepts is
//! named on its reference page. The loader is asked for its keys by feeding it an unknown
//! one: serde's error lists the keys it expected.

mod common;

use common::{repo, stderr, stdout};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The key slipped into a table to make the loader list the keys it knows.
const PROBE: &str = "zzz_docs_probe";

fn page(rel: &str) -> String {
    std::fs::read_to_string(repo("docs").join(rel)).unwrap_or_else(|e| panic!("docs/{rel}: {e}"))
}

/// The blocks of `text` marked `<!-- file: NAME -->` (the next fenced block), by name.
fn files(text: &str) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        let Some(name) = line
            .trim()
            .strip_prefix("<!-- file: ")
            .and_then(|r| r.strip_suffix(" -->"))
        else {
            continue;
        };
        let fence = lines.next().unwrap_or_default();
        assert!(
            fence.starts_with("```"),
            "{name}: no block after the marker"
        );
        let body: Vec<&str> = lines
            .by_ref()
            .take_while(|l| !l.starts_with("```"))
            .collect();
        out.insert(name.to_string(), body.join("\n") + "\n");
    }
    out
}

/// Every file of every page written into a fresh directory, with the repository's Case
/// Study I system where the walk-through names it.
fn workspace() -> PathBuf {
    let dir = common::temp_dir("docs");
    for rel in [
        "walkthrough.md",
        "reference/scenario.md",
        "reference/map.md",
        "reference/fis.md",
        "reference/study.md",
    ] {
        for (name, body) in files(&page(rel)) {
            std::fs::write(dir.join(&name), body).unwrap();
        }
    }
    std::fs::create_dir_all(dir.join("fixtures/fis")).unwrap();
    std::fs::copy(
        repo("fixtures/fis/case-study-1-5set.toml"),
        dir.join("fixtures/fis/case-study-1-5set.toml"),
    )
    .unwrap();
    dir
}

fn run_in(dir: &Path, args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_perform-cli"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("cannot run perform-cli")
}

#[test]
fn every_page_names_its_files_and_the_index_links_every_page() {
    let index = page("README.md");
    for rel in [
        "walkthrough.md",
        "commands.md",
        "reference/scenario.md",
        "reference/map.md",
        "reference/fis.md",
        "reference/study.md",
    ] {
        assert!(
            index.contains(&format!("({rel})")),
            "docs/README.md: no link to {rel}"
        );
        assert!(repo("docs").join(rel).is_file(), "{rel}");
    }
    let names: Vec<String> = ["walkthrough.md", "reference/scenario.md"]
        .iter()
        .flat_map(|p| files(&page(p)).into_keys())
        .collect();
    assert_eq!(
        names,
        ["moos-transit.toml", "my-transit.toml", "scenario.toml"]
    );
    let readme = std::fs::read_to_string(repo("README.md")).unwrap();
    assert!(
        readme.contains("(docs/README.md)"),
        "README.md: no link to the guide"
    );
}

#[test]
fn reference_files_load_and_run() {
    let dir = workspace();
    let o = run_in(&dir, &["fis", "check", "fis.toml"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).starts_with("ok: transit (2 inputs, 1 output, 3 rules)"),
        "{}",
        stdout(&o)
    );
    // The FIS example's rules by hand: at distance 17 m only "short" fires among the
    // distance sets (long starts at 19.25), at CPA 3.5 m only "far" (close ends at 2.5), so
    // only the rule short & far -> good fires, with strength [0.9, 1], and the score is
    // "good" alone: both its MFs are triangles with centroid (4 + 7.5 + 10) / 3 = 7.17 and
    // (4.5 + 7.5 + 9.5) / 3 = 7.17, and the interval lies around that.
    let o = run_in(
        &dir,
        &[
            "fis",
            "eval",
            "fis.toml",
            "--input",
            "distance=17",
            "--input",
            "cpa=3.5",
            "--json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let crisp = v["outputs"]["score"]["crisp"].as_f64().unwrap();
    let lower = v["outputs"]["score"]["lower"].as_f64().unwrap();
    let upper = v["outputs"]["score"]["upper"].as_f64().unwrap();
    assert!(lower < 7.1667 && 7.1667 < upper, "[{lower}, {upper}]");
    assert!((crisp - 7.1667).abs() < 0.05, "{crisp}");
    // The map has a start and a goal, so it plans as it stands.
    let o = run_in(&dir, &["plan", "map.toml", "--planner", "astar"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // The study runs both planners on that map.
    let o = run_in(&dir, &["compare", "study.toml"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("| two blocks | PRM | 3/3 |"),
        "{}",
        stdout(&o)
    );
    // The scenario loads with the map and the system beside it, and runs: two instances of
    // three autonomies, every run scored.
    let o = run_in(&dir, &["mission", "show", "scenario.toml"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = run_in(
        &dir,
        &[
            "run",
            "scenario.toml",
            "--fast",
            "--no-figures",
            "--json",
            "--out",
            "out",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(v["runs"].as_array().map(Vec::len), Some(6));
}

#[test]
fn the_walkthrough_runs_as_it_says() {
    let dir = workspace();
    let o = run_in(&dir, &["run", "my-transit.toml", "--fast", "--out", "out"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.lines()
            .next()
            .unwrap_or_default()
            .contains("fast mode"),
        "{text}"
    );
    // The roll-up says how the weights were used, not the policy's internal name.
    assert!(
        text.contains("\nmission roll-up, scores 0-10 (weights normalised to sum to 1)\n"),
        "{text}"
    );
    assert!(text.contains("(2 trajectories, "), "{text}");
    for f in ["report.json", "scores.csv", "metrics.csv"] {
        assert!(dir.join("out").join(f).is_file(), "{f}");
    }
    // The typo it shows is reported where it says, with the keys that exist.
    let text = std::fs::read_to_string(dir.join("my-transit.toml")).unwrap();
    std::fs::write(
        dir.join("bad.toml"),
        text.replace("planner = \"prm\"", "planer = \"prm\""),
    )
    .unwrap();
    let o = run_in(&dir, &["mission", "show", "bad.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o)
            .contains("bad.toml:36:1: unknown field `planer`, expected one of `name`, `planner`"),
        "{}",
        stderr(&o)
    );
    assert!(page("walkthrough.md").contains("my-transit.toml:36:1: unknown field `planer`"));
    // The logged run: the alog's distance is the 415.867 m of its SOURCE.md.
    let alog = repo("fixtures/data/moos/transit.alog");
    let o = run_in(
        &dir,
        &[
            "score",
            alog.to_str().unwrap(),
            "--scenario",
            "moos-transit.toml",
            "--task",
            "transit",
            "--json",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let d = v["metrics"]["total_distance"].as_f64().unwrap();
    assert!((d - 415.867).abs() < 5e-4, "{d}");
}

/// Where to slip the probe in: after the first occurrence of `after` (`None`: at the top
/// of the file), as a line of its own or (`inline`) as the first key of an inline table.
struct Probe {
    after: Option<&'static str>,
    inline: bool,
}

/// The keys the loader `args` (with the file last) expects where `probe` puts the unknown
/// key into `file`.
fn expected_keys(dir: &Path, file: &str, probe: &Probe, args: &[&str]) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join(file)).unwrap();
    let probed = match probe.after {
        None => format!("{PROBE} = 1\n{text}"),
        Some(after) => {
            let at = text
                .find(after)
                .unwrap_or_else(|| panic!("{file}: no {after:?}"))
                + after.len();
            if probe.inline {
                format!("{}{PROBE} = 1, {}", &text[..at], &text[at..])
            } else {
                let eol = text[at..].find('\n').map_or(text.len(), |i| at + i + 1);
                format!("{}{PROBE} = 1\n{}", &text[..eol], &text[eol..])
            }
        }
    };
    let probed_file = format!("probe-{file}");
    std::fs::write(dir.join(&probed_file), probed).unwrap();
    let mut all: Vec<&str> = args.to_vec();
    all.push(&probed_file);
    let o = run_in(dir, &all);
    let err = stderr(&o);
    let marker = format!("unknown field `{PROBE}`, expected ");
    let list = err
        .split_once(&marker)
        .map(|(_, rest)| rest.lines().next().unwrap_or_default().to_string())
        .unwrap_or_else(|| panic!("{file} after {:?}: no key list in {err:?}", probe.after));
    list.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

/// Whether `page` names `key` as a key: `key =`, `[key]`, `[key.`, `[[key]]`, `.key]`,
/// `key,` or `` `key` ``.
fn names_key(page: &str, key: &str) -> bool {
    [
        format!("{key} ="),
        format!("[{key}]"),
        format!("[{key}."),
        format!(".{key}]"),
        format!("`{key}`"),
        format!("{key},"),
    ]
    .iter()
    .any(|p| page.contains(p.as_str()))
}

fn check_keys(rel: &str, file: &str, args: &[&str], probes: &[Probe]) {
    let dir = workspace();
    let text = page(rel);
    let mut missing = Vec::new();
    for p in probes {
        let keys = expected_keys(&dir, file, p, args);
        assert!(!keys.is_empty(), "{file} after {:?}: no keys", p.after);
        for k in keys {
            if !names_key(&text, &k) {
                missing.push(format!("{k} (in {:?})", p.after.unwrap_or("the top level")));
            }
        }
    }
    assert!(missing.is_empty(), "docs/{rel} does not name: {missing:?}");
}

const fn line(after: &'static str) -> Probe {
    Probe {
        after: Some(after),
        inline: false,
    }
}

const fn inline(after: &'static str) -> Probe {
    Probe {
        after: Some(after),
        inline: true,
    }
}

const TOP: Probe = Probe {
    after: None,
    inline: false,
};

#[test]
fn the_scenario_page_names_every_scenario_key() {
    check_keys(
        "reference/scenario.md",
        "scenario.toml",
        &["mission", "show"],
        &[
            TOP,
            line("\n[[obstacles]]"),
            line("\n[vehicle]"),
            line("\n[current]"),
            line("\n[sim]"),
            line("\n[fast]"),
            line("\n[[autonomy]]"),
            line("\n[[groups]]"),
            line("\n[[tasks]]"),
            line("\n[[objectives]]"),
            line("\n[[transitions]]"),
            inline("score = { "),
        ],
    );
}

#[test]
fn the_map_page_names_every_map_key() {
    check_keys(
        "reference/map.md",
        "map.toml",
        &["plan"],
        &[
            TOP,
            line("kind = \"rectangle\""),
            line("kind = \"circle\""),
            line("kind = \"rotated-rectangle\""),
            line("kind = \"polygon\""),
        ],
    );
}

#[test]
fn the_fis_page_names_every_fis_key() {
    check_keys(
        "reference/fis.md",
        "fis.toml",
        &["fis", "check"],
        &[
            TOP,
            line("\n[options]"),
            line("\n[[inputs]]"),
            line("\n[[inputs.sets]]"),
            line("\n[[outputs]]"),
            line("\n[[rules]]"),
        ],
    );
}

#[test]
fn the_study_page_names_every_study_key() {
    check_keys(
        "reference/study.md",
        "study.toml",
        &["compare"],
        &[TOP, line("\n[[planners]]"), line("\n[[sweeps]]")],
    );
}
