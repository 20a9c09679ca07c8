//! `perform-cli run SCENARIO.toml`: plan, simulate and score every autonomy of a scenario.

use crate::exit::{Failure, Outcome, bad_input, evaluation};
use crate::signals;
use clap::Args;
use perform::evaluate::ItemScore;
use perform::report::{WriteOptions, report_json, write_outputs};
use perform::{MetricValue, PerformError, RunOptions, RunSet, Scenario, Score};
use std::fmt::Write as _;
use std::path::PathBuf;

/// 2^53 - 1: the largest integer a JSON reader that parses numbers as doubles (JavaScript,
/// jq) keeps exactly. `--seed 18446744073709551615` was written to report.json beyond it.
const MAX_JSON_INTEGER: u64 = (1 << 53) - 1;

/// Arguments of `run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The scenario file.
    pub scenario: PathBuf,
    /// Directory for report.json, trajectory CSVs and figures [default:
    /// out/SCENARIO_NAME].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print report.json to stdout instead of the tables.
    #[arg(long)]
    pub json: bool,
    /// Seed, replacing the scenario's: at most 2^53 - 1 (9007199254740991), the largest
    /// integer every JSON reader keeps exactly, since report.json records it.
    #[arg(long, value_parser = clap::value_parser!(u64).range(..=MAX_JSON_INTEGER))]
    pub seed: Option<u64>,
    /// Fast mode: the settings of the scenario's fast table (coarser time step, smaller planner
    /// budgets), as CI uses.
    #[arg(long)]
    pub fast: bool,
    /// Do not write SVG figures.
    #[arg(long)]
    pub no_figures: bool,
    /// Also write one MCAP file per run (runs/INSTANCE-AUTONOMY.mcap) for Foxglove: pose,
    /// paths, obstacles, grid, events and scores over time.
    #[arg(long)]
    pub mcap: bool,
    /// Also write runs.geojson: trajectories, planned paths, obstacles, start and goals in
    /// longitude and latitude, with autonomy, task and score properties. Needs the
    /// scenario's [origin].
    #[arg(long)]
    pub geojson: bool,
    /// Bounds on the scenario and the files it references.
    #[command(flatten)]
    pub limits: crate::limits::LimitArgs,
    /// Pass/fail (`--junit`) and optional outputs (`--html`, `--png`).
    #[command(flatten)]
    pub report: crate::run_checks::RunReportArgs,
}

/// Runs `run`. SIGINT or SIGTERM ends it with exit code 130 or 143 and leaves `--out` as it
/// was (see [`signals`]).
pub fn run(args: RunArgs) -> Outcome {
    signals::install();
    let scenario = Scenario::load_with(&args.scenario, &args.limits.limits()).map_err(bad_input)?;
    if args.geojson && scenario.origin.is_none() {
        return Err(bad_input(perform::export::ExportError::NoOrigin {
            scenario: args.scenario.clone(),
        }));
    }
    let options = RunOptions {
        seed: args.seed,
        fast: args.fast,
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(perform::figures::slug(&scenario.name)));
    // External autonomies run beside the output, in `<out>.work/`.
    let mut work = out.clone().into_os_string();
    work.push(".work");
    let set = perform::run_in(&scenario, &options, &PathBuf::from(work)).map_err(bad_input)?;
    let interrupted = |signal: i32| {
        Failure::Interrupted(
            anyhow::anyhow!(
                "interrupted by {}: {} was left as it was",
                signals::name(signal),
                out.display()
            ),
            signal,
        )
    };
    signals::begin_writing().map_err(interrupted)?;
    let options = WriteOptions {
        figures: !args.no_figures,
        interrupt: Some(&signals::INTERRUPT),
        html: args.report.html,
        png: args.report.png,
        mcap: args.mcap,
        geojson: args.geojson,
    };
    let files = match write_outputs(&scenario, &set, &out, &options) {
        Ok(files) => files,
        Err(PerformError::Interrupted { .. }) => {
            return Err(interrupted(signals::interrupted().unwrap_or(0)));
        }
        Err(e @ (PerformError::ForeignOutputDir { .. } | PerformError::NotADirectory { .. })) => {
            return Err(bad_input(e));
        }
        Err(e) => return Err(evaluation(e)),
    };
    // A signal during the swap: the new output is complete, but the run was still asked to stop.
    if let Some(signal) = signals::interrupted() {
        return Err(Failure::Interrupted(
            anyhow::anyhow!(
                "interrupted by {} after {} was written",
                signals::name(signal),
                out.display()
            ),
            signal,
        ));
    }
    if args.json {
        println!("{}", report_json(&set).map_err(evaluation)?);
    } else {
        print!("{}", tables(&scenario, &set));
        println!(
            "\nwrote {} ({} {}, {} {})",
            files.report.display(),
            files.trajectories.len(),
            if files.trajectories.len() == 1 {
                "trajectory"
            } else {
                "trajectories"
            },
            files.figures.len(),
            if files.figures.len() == 1 {
                "figure"
            } else {
                "figures"
            }
        );
    }
    let requirements = crate::run_checks::check(&scenario, &set, &args.report, args.json);
    let failed: Vec<String> = set
        .runs
        .iter()
        .filter_map(|r| {
            r.error()
                .as_ref()
                .map(|e| format!("{} (instance {}): {e}", r.autonomy, r.instance))
        })
        .collect();
    if failed.is_empty() {
        requirements
    } else {
        Err(evaluation(anyhow::anyhow!(
            "{} of {} runs failed:\n  {}",
            failed.len(),
            set.runs.len(),
            failed.join("\n  ")
        )))
    }
}

fn fmt_value(v: &MetricValue) -> String {
    match v {
        MetricValue::Number(x) => format!("{x:.2}"),
        MetricValue::Bool(b) => b.to_string(),
        MetricValue::Term(t) => t.clone(),
    }
}

fn fmt_score(s: &Score) -> String {
    format!("{:.2} [{:.2}, {:.2}]", s.crisp, s.lower, s.upper)
}

/// Left-aligned text table.
pub(crate) fn table(header: &[String], rows: &[Vec<String>]) -> String {
    let n = header.len();
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for r in rows {
        for (i, c) in r.iter().enumerate().take(n) {
            widths[i] = widths[i].max(c.chars().count());
        }
    }
    let line = |cells: &[String]| -> String {
        let mut s = String::new();
        for (i, c) in cells.iter().enumerate().take(n) {
            let pad = widths[i] - c.chars().count();
            s.push_str(c);
            if i + 1 < n {
                s.push_str(&" ".repeat(pad + 2));
            }
        }
        s.trim_end().to_string()
    };
    let mut out = line(header);
    out.push('\n');
    out.push_str(
        &widths
            .iter()
            .map(|w| "-".repeat(*w))
            .collect::<Vec<_>>()
            .join("  "),
    );
    out.push('\n');
    for r in rows {
        out.push_str(&line(r));
        out.push('\n');
    }
    out
}

fn item_rows<'a>(prefix: &str, s: &'a ItemScore, out: &mut Vec<(String, &'a ItemScore)>) {
    let name = if prefix.is_empty() {
        s.name.clone()
    } else {
        format!("{prefix}/{}", s.name)
    };
    out.push((name.clone(), s));
    for c in &s.subtasks {
        item_rows(&name, c, out);
    }
}

/// The inputs-and-scores table per scored item (like Tables 7.8-7.9), then the mission
/// roll-up (Tables 8.4, 8.5, 8.9).
pub fn tables(scenario: &Scenario, set: &RunSet) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "scenario {} (sha256:{}), seed {}{}",
        scenario.name,
        &scenario.hash[..12],
        set.seed,
        if set.fast { ", fast mode" } else { "" }
    );
    let instances: std::collections::BTreeSet<u32> = set.runs.iter().map(|r| r.instance).collect();
    let multi = instances.len() > 1;
    let label = |r: &perform::RunResult| {
        if multi {
            format!("{} #{}", r.autonomy, r.instance)
        } else {
            r.autonomy.clone()
        }
    };
    // Every scored item, in scenario order, with the first run that scored it.
    let mut names: Vec<String> = Vec::new();
    for r in &set.runs {
        let mut rows = Vec::new();
        for sc in r
            .tasks
            .iter()
            .filter_map(|t| t.scored.scoring())
            .chain(r.objectives.iter().filter_map(|o| o.scored.scoring()))
        {
            item_rows("", sc, &mut rows);
        }
        for (n, _) in rows {
            if !names.contains(&n) {
                names.push(n);
            }
        }
    }
    for name in &names {
        let mut header: Vec<String> = vec!["autonomy".into()];
        let mut rows: Vec<Vec<String>> = Vec::new();
        let mut method = String::new();
        for r in &set.runs {
            let mut items = Vec::new();
            for sc in r
                .tasks
                .iter()
                .filter_map(|t| t.scored.scoring())
                .chain(r.objectives.iter().filter_map(|o| o.scored.scoring()))
            {
                item_rows("", sc, &mut items);
            }
            let Some((_, it)) = items.into_iter().find(|(n, _)| n == name) else {
                continue;
            };
            method.clone_from(&it.method);
            if header.len() == 1 {
                for i in &it.inputs {
                    header.push(format!("{} [{}]", i.input, i.metric));
                }
                header.push("score [lower, upper]".into());
            }
            let mut row = vec![label(r)];
            for i in &it.inputs {
                row.push(fmt_value(&i.value));
            }
            row.push(fmt_score(&it.score));
            rows.push(row);
        }
        let _ = writeln!(s, "\n{name} ({method})");
        s.push_str(&table(&header, &rows));
    }
    // Mission roll-up: each top-level entry's score and applied weight.
    let mut header: Vec<String> = vec!["autonomy".into()];
    let mut rows = Vec::new();
    for r in &set.runs {
        let mut row = vec![label(r)];
        match (&r.score_tree, &r.mission) {
            (Some(tree), Some(m)) => {
                if header.len() == 1 {
                    for c in &tree.children {
                        header.push(format!("{} (w {:.3})", c.name, c.applied_weight));
                    }
                    header.push(format!("mission {}", scenario.mission.name()));
                }
                for c in &tree.children {
                    row.push(format!("{:.2}", c.score.crisp));
                }
                row.push(fmt_score(m));
            }
            _ => row.push("failed: see the error below".into()),
        }
        rows.push(row);
    }
    let _ = writeln!(
        s,
        "\nmission roll-up ({})",
        match scenario.weight_policy {
            perform::WeightPolicy::Normalise => "weights normalised to sum to 1",
            perform::WeightPolicy::AsGiven => "weights as given",
        }
    );
    s.push_str(&table(&header, &rows));
    let mut warnings: Vec<&String> = set.runs.iter().flat_map(|r| &r.warnings).collect();
    warnings.sort();
    warnings.dedup();
    for w in warnings {
        let _ = writeln!(s, "warning: {w}");
    }
    s
}
