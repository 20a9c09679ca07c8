//! The tables `perform-cli compare` prints, as Markdown text.

use super::results::{CaseResult, StudyResults, SweepResult};
use super::runner::Study;
use std::fmt::Write as _;

/// The study's tables: the title line, the planner table (success, length mean ± sd and
/// range, time mean ± sd), the failed runs' reasons, and one table per sweep (success,
/// mean length, mean time per value).
pub fn tables(study: &Study, results: &StudyResults) -> String {
    let mut out = String::new();
    if let Some(name) = &study.spec().name {
        line(&mut out, format_args!("{name}: {} seeds", results.seeds));
    }
    if !study.spec().planners.is_empty() {
        out.push('\n');
        out.push_str(
            "| map | planner | success | length m: mean ± sd (min - max) | time ms: mean ± sd |\n",
        );
        out.push_str("|---|---|---:|---|---|\n");
    }
    let mut failures = Vec::new();
    for case in &results.table {
        let map = study.maps()[case.map].name();
        planner_row(&mut out, map, case);
        failures.extend(
            case.failure_reasons()
                .into_iter()
                .map(|r| format!("{map} / {}: {r}", case.label)),
        );
    }
    if !failures.is_empty() {
        out.push_str("\nfailed runs:\n");
        for f in &failures {
            line(&mut out, format_args!("- {f}"));
        }
    }
    for sweep in &results.sweeps {
        sweep_table(&mut out, study, sweep);
    }
    out
}

fn line(out: &mut String, args: std::fmt::Arguments<'_>) {
    // Cannot fail: writing to a String.
    let _ = out.write_fmt(args);
    out.push('\n');
}

fn planner_row(out: &mut String, map: &str, case: &CaseResult) {
    let s = case.summary();
    let length = s.length.map_or("-".into(), |l| {
        format!("{:.2} ± {:.2} ({:.2} - {:.2})", l.mean, l.sd, l.min, l.max)
    });
    let time = s
        .time_ms
        .map_or("-".into(), |t| format!("{:.3} ± {:.3}", t.mean, t.sd));
    line(
        out,
        format_args!(
            "| {map} | {} | {}/{} | {length} | {time} |",
            case.label, s.successes, s.runs
        ),
    );
}

fn sweep_table(out: &mut String, study: &Study, sweep: &SweepResult) {
    let series = sweep.series.as_deref();
    let per_line = series.map_or(String::new(), |s| format!(", one line per {s}"));
    out.push('\n');
    line(
        out,
        format_args!(
            "sweep {}: time, length, success against {}{per_line}",
            sweep.label, sweep.x
        ),
    );
    line(
        out,
        format_args!(
            "| map | {} | {} | success | length m (mean) | time ms (mean) |",
            series.unwrap_or("-"),
            sweep.x
        ),
    );
    out.push_str("|---|---|---|---:|---:|---:|\n");
    let mean = |v: Option<f64>, decimals: usize| match v.filter(|v| v.is_finite()) {
        Some(v) => format!("{v:.decimals$}"),
        None => "-".into(),
    };
    for m in &sweep.maps {
        let map = study.maps()[m.map].name();
        for case in m.lines.iter().flat_map(|l| &l.cases) {
            let s = case.summary();
            line(
                out,
                format_args!(
                    "| {map} | {} | {} | {}/{} | {} | {} |",
                    case.series.as_ref().map_or("-".into(), |s| s.value_text()),
                    case.x.as_ref().map_or(String::new(), |x| x.value_text()),
                    s.successes,
                    s.runs,
                    mean(s.length.map(|l| l.mean), 2),
                    mean(s.time_ms.map(|t| t.mean), 3),
                ),
            );
        }
    }
}
