//! `perform-cli report diff`: a mission's score against the same roll-up of task scores
//! tested on their own in other reports - Table 8.5 of the dissertation (Case Study IV's
//! mission against the Chapter 7 combined score of Case Studies I and III).

use crate::exit::{Outcome, bad_input};
use anyhow::{Context, anyhow, bail};
use perform::{Score, ScoreNode, WeightPolicy};
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The `report` subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum ReportCommand {
    /// Compare reports. `diff A/report.json B/report.json`: two runs of a scenario, every
    /// score and metric that changed by more than --tolerance (exit 1 when one did).
    /// `diff MISSION/report.json --task TASK=REPORT...`: roll the mission's scoring tree up
    /// again with task scores taken from other reports (the tasks tested on their own) and
    /// compare with the mission as tested: the difference and the percent difference
    /// 100 |a - b| / ((a + b) / 2) (Table 8.5).
    Diff(DiffArgs),
}

/// Arguments of `perform-cli report diff`.
#[derive(Debug, clap::Args)]
pub struct DiffArgs {
    /// The first report.json (with --task: the mission's).
    mission: PathBuf,
    /// The second report.json: compare two runs (not with --task).
    #[arg(conflicts_with = "tasks", required_unless_present = "tasks")]
    other: Option<PathBuf>,
    /// `TASK=REPORT[:FROM]`: the mission's task TASK takes the score of task FROM (default
    /// TASK) of the same autonomy and instance in REPORT. Give one per task; tasks not
    /// named keep their own score.
    #[arg(long = "task", value_name = "TASK=REPORT[:FROM]")]
    tasks: Vec<String>,
    /// Two runs: the largest difference ignored (scores are on [0, 10]; metrics in their
    /// units).
    #[arg(long, default_value_t = 1e-9, value_parser = tolerance)]
    tolerance: f64,
    /// Print the rows as JSON.
    #[arg(long)]
    json: bool,
}

/// Runs a `report` subcommand.
pub fn run(cmd: ReportCommand) -> Outcome {
    match cmd {
        ReportCommand::Diff(args) => match &args.other {
            Some(other) => {
                let a = read_report(&args.mission).map_err(bad_input)?;
                let b = read_report(other).map_err(bad_input)?;
                let (json, tol) = (args.json, args.tolerance);
                crate::report_compare::diff(&args.mission, &a, other, &b, tol, json)
            }
            None => diff(&args).map_err(bad_input),
        },
    }
}

/// A task score taken from another report.
struct Substitute {
    task: String,
    report: Value,
    from: String,
}

/// One row: an autonomy's mission as tested and rolled up from the substituted tasks.
struct Row {
    instance: u64,
    autonomy: String,
    combined: Score,
    mission: Score,
}

/// The percent difference of Table 8.5: `100 |a - b| / ((a + b) / 2)`, symmetric in its
/// arguments; `None` if `a + b` is not positive. Table 8.5's column is this applied to the
/// scores as printed: 7.73 and 7.38 give 4.63 %, 5.82 and 6.15 give 5.51 %.
pub fn percent_difference(a: f64, b: f64) -> Option<f64> {
    let mean = (a + b) / 2.0;
    (mean > 0.0).then(|| 100.0 * (a - b).abs() / mean)
}

/// A `--tolerance`: a finite number at least 0.
fn tolerance(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if t.is_finite() && t >= 0.0 => Ok(t),
        _ => Err(format!("{s:?} is not a finite number at least 0")),
    }
}

fn read_report(path: &Path) -> anyhow::Result<Value> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let v: Value = serde_json::from_str(&text)
        .with_context(|| format!("{} is not a report.json", path.display()))?;
    if !v["runs"].is_array() {
        bail!(
            "{} has no \"runs\": not a perform report.json",
            path.display()
        );
    }
    Ok(v)
}

fn parse_substitute(arg: &str) -> anyhow::Result<Substitute> {
    let (task, rest) = arg
        .split_once('=')
        .ok_or_else(|| anyhow!("--task {arg:?}: expected TASK=REPORT[:FROM]"))?;
    let (path, from) = match rest.rsplit_once(':') {
        Some((p, f)) if !f.is_empty() && !f.contains(['/', '\\']) => (p, f),
        _ => (rest, task),
    };
    Ok(Substitute {
        task: task.to_string(),
        report: read_report(Path::new(path)).with_context(|| format!("--task {arg:?}"))?,
        from: from.to_string(),
    })
}

fn diff(args: &DiffArgs) -> anyhow::Result<()> {
    let mission = read_report(&args.mission)?;
    let subs = args
        .tasks
        .iter()
        .map(|a| parse_substitute(a))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let policy: WeightPolicy = serde_json::from_value(mission["weight_policy"].clone())
        .context("the mission report's weight_policy")?;
    let mut rows = Vec::new();
    for s in &subs {
        if !has_leaf(&mission, &s.task) {
            bail!("--task {:?}: the mission report has no such task", s.task);
        }
    }
    for run in mission["runs"].as_array().into_iter().flatten() {
        if run["status"] != "ok" {
            continue;
        }
        let autonomy = run["autonomy"].as_str().unwrap_or_default().to_string();
        let instance = run["instance"].as_u64().unwrap_or(0);
        let tree = &run["score_tree"];
        let node = substituted(tree, &subs, &autonomy, instance)
            .with_context(|| format!("{autonomy}: the score tree"))?;
        let combined = node.roll_up(policy)?.root.score;
        rows.push(Row {
            instance,
            autonomy,
            combined,
            mission: score_of(tree)?,
        });
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&rows_json(&rows))?);
    } else {
        print!("{}", table(&mission, &rows));
    }
    Ok(())
}

/// Whether some run's score tree has a node called `task` below its root.
fn has_leaf(mission: &Value, task: &str) -> bool {
    fn find(v: &Value, task: &str) -> bool {
        v["children"]
            .as_array()
            .into_iter()
            .flatten()
            .any(|c| c["name"] == task || find(c, task))
    }
    mission["runs"]
        .as_array()
        .into_iter()
        .flatten()
        .any(|r| find(&r["score_tree"], task))
}

/// The score of task `from` for `autonomy` and `instance` in `report`.
fn task_score(s: &Substitute, autonomy: &str, instance: u64) -> anyhow::Result<Score> {
    let runs = s.report["runs"].as_array().into_iter().flatten();
    let run = runs
        .clone()
        .find(|r| r["autonomy"] == autonomy && r["instance"].as_u64() == Some(instance))
        .ok_or_else(|| {
            let have: Vec<String> = runs
                .map(|r| format!("{} #{}", r["autonomy"], r["instance"]))
                .collect();
            anyhow!(
                "--task {}: no run of {autonomy:?} instance {instance} in the report (it has {})",
                s.task,
                have.join(", ")
            )
        })?;
    let task = run["tasks"]
        .as_array()
        .into_iter()
        .flatten()
        .find(|t| t["name"] == s.from.as_str())
        .ok_or_else(|| anyhow!("--task {}: the report has no task {:?}", s.task, s.from))?;
    serde_json::from_value(task["score"].clone())
        .with_context(|| format!("--task {}: task {:?} is not scored", s.task, s.from))
}

/// The `score` of a report node.
fn score_of(node: &Value) -> anyhow::Result<Score> {
    serde_json::from_value(node["score"].clone())
        .with_context(|| format!("node {} has no score", node["name"]))
}

/// The report's score tree `tree` as a [`ScoreNode`] with the substituted tasks' leaves
/// replaced; the weights are those given (the roll-up applies the report's policy again).
fn substituted(
    tree: &Value,
    subs: &[Substitute],
    autonomy: &str,
    instance: u64,
) -> anyhow::Result<ScoreNode> {
    let name = tree["name"]
        .as_str()
        .ok_or_else(|| anyhow!("a score-tree node has no name"))?;
    let weight = tree["weight"]
        .as_f64()
        .ok_or_else(|| anyhow!("node {name:?} has no weight"))?;
    // A substituted task becomes a leaf, whatever subtasks it had.
    if let Some(s) = subs.iter().find(|s| s.task == name) {
        return Ok(ScoreNode::leaf(
            name,
            weight,
            task_score(s, autonomy, instance)?,
        ));
    }
    let children = tree["children"].as_array().map_or(&[][..], Vec::as_slice);
    if children.is_empty() {
        return Ok(ScoreNode::leaf(name, weight, score_of(tree)?));
    }
    let children = children
        .iter()
        .map(|c| substituted(c, subs, autonomy, instance))
        .collect::<anyhow::Result<Vec<_>>>()?;
    Ok(ScoreNode::group(name, weight, children))
}

fn rows_json(rows: &[Row]) -> Value {
    let score =
        |s: &Score| serde_json::json!({"lower": s.lower, "upper": s.upper, "crisp": s.crisp});
    Value::Array(
        rows.iter()
            .map(|r| {
                serde_json::json!({
                    "instance": r.instance,
                    "autonomy": r.autonomy,
                    "tasks_alone": score(&r.combined),
                    "mission": score(&r.mission),
                    "difference": r.mission.crisp - r.combined.crisp,
                    "percent_difference": percent_difference(r.combined.crisp, r.mission.crisp),
                })
            })
            .collect(),
    )
}

fn table(mission: &Value, rows: &[Row]) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{}: the mission as tested against its tasks tested alone",
        mission["scenario"]["name"].as_str().unwrap_or("mission")
    );
    let _ = writeln!(
        t,
        "{:<10} {:>8} {:<26} {:<26} {:>10} {:>9}",
        "autonomy", "instance", "tasks alone", "mission", "difference", "diff (%)"
    );
    for r in rows {
        let fmt = |s: &Score| format!("{:.2} [{:.2}, {:.2}]", s.crisp, s.lower, s.upper);
        let pct = percent_difference(r.combined.crisp, r.mission.crisp)
            .map_or("-".to_string(), |p| format!("{p:.2}"));
        let _ = writeln!(
            t,
            "{:<10} {:>8} {:<26} {:<26} {:>+10.2} {:>9}",
            r.autonomy,
            r.instance,
            fmt(&r.combined),
            fmt(&r.mission),
            r.mission.crisp - r.combined.crisp,
            pct
        );
    }
    let _ = writeln!(
        t,
        "difference = mission - tasks alone; diff (%) = 100 |a - b| / ((a + b) / 2) (Table 8.5)"
    );
    t
}

#[cfg(test)]
mod tests {
    use super::percent_difference;

    #[test]
    fn table_8_5_column_from_its_printed_scores() {
        // Table 8.5: Chapter 7 combined 7.73 and 5.82, Chapter 8 mission 7.38 and 6.15.
        let p = percent_difference(7.73, 7.38).unwrap();
        assert!((p - 4.63).abs() < 0.005, "{p}");
        let p = percent_difference(5.82, 6.15).unwrap();
        assert!((p - 5.51).abs() < 0.005, "{p}");
        assert_eq!(
            percent_difference(6.15, 5.82),
            percent_difference(5.82, 6.15)
        );
        assert_eq!(percent_difference(0.0, 0.0), None);
    }
}
