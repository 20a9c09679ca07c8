//! The tables `run` prints: inputs and scores per scored item (like Tables 7.8-7.9), the
//! mission roll-up (Tables 8.4, 8.5, 8.9) and, for a multi-instance run, each instance's
//! drawn parameters and a summary per autonomy. Warnings are kept apart, for stderr.

use crate::text_table::table;
use perform::evaluate::ItemScore;
use perform::{Metric, MetricValue, RunResult, RunSet, Scenario, Score};
use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write as _;

/// A number as the tables print it.
fn fmt_value(v: &MetricValue) -> String {
    match v {
        MetricValue::Number(x) => format!("{x:.2}"),
        MetricValue::Bool(b) => b.to_string(),
        MetricValue::Term(t) => t.clone(),
    }
}

/// A score with its interval: `7.45 [6.90, 8.01]`.
pub fn fmt_score(s: &Score) -> String {
    format!("{:.2} [{:.2}, {:.2}]", s.crisp, s.lower, s.upper)
}

/// `metric, unit` for a header: `total_distance, m`; a metric outside the catalogue (a
/// given value) by its name alone.
fn metric_with_unit(metric: &str) -> String {
    match Metric::from_name(metric).map(Metric::unit) {
        Some(unit) if !matches!(unit, "boolean" | "count" | "rank") => format!("{metric}, {unit}"),
        _ => metric.to_string(),
    }
}

/// The row label of `run`: its autonomy, with the instance when there are several.
fn label(run: &RunResult, multi: bool) -> String {
    if multi {
        format!("{} #{}", run.autonomy, run.instance)
    } else {
        run.autonomy.clone()
    }
}

/// Every table `run` prints, without the warnings ([`warnings`]).
pub fn tables(scenario: &Scenario, set: &RunSet) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "scenario {} (sha256:{}), seed {}{}",
        scenario.name,
        scenario.hash.get(..12).unwrap_or(&scenario.hash),
        set.seed,
        if set.fast {
            ", fast mode (the scenario's [fast] settings)"
        } else {
            ""
        }
    );
    let instances: BTreeSet<u32> = set.runs.iter().map(|r| r.instance).collect();
    let multi = instances.len() > 1;
    // Each run's items by name, built once: a lookup per (item, run) keeps a scenario of
    // thousands of tasks linear.
    let items: Vec<Vec<(String, &ItemScore)>> =
        set.runs.iter().map(RunResult::scored_items).collect();
    let by_name: Vec<HashMap<&str, &ItemScore>> = items
        .iter()
        .map(|v| v.iter().map(|(n, s)| (n.as_str(), *s)).collect())
        .collect();
    let mut names: Vec<&str> = Vec::new();
    let mut seen = std::collections::HashSet::new();
    for (n, _) in items.iter().flatten() {
        if seen.insert(n.as_str()) {
            names.push(n);
        }
    }
    let mut saturated = false;
    for name in names {
        let mut header: Vec<String> = vec!["autonomy".into()];
        let mut rows: Vec<Vec<String>> = Vec::new();
        let mut method = String::new();
        for (r, lookup) in set.runs.iter().zip(&by_name) {
            let Some(it) = lookup.get(name) else {
                continue;
            };
            method.clone_from(&it.method);
            if header.len() == 1 {
                for i in &it.inputs {
                    header.push(format!("{} [{}]", i.input, metric_with_unit(&i.metric)));
                }
                header.push("score 0-10 [lower, upper]".into());
            }
            let mut row = vec![label(r, multi)];
            for i in &it.inputs {
                let mark = if i.saturated_to.is_some() {
                    saturated = true;
                    "*"
                } else {
                    ""
                };
                row.push(format!("{}{mark}", fmt_value(&i.value)));
            }
            row.push(fmt_score(&it.score));
            rows.push(row);
        }
        let _ = writeln!(s, "\n{name} ({method})");
        s.push_str(&table(&header, &rows));
    }
    if saturated {
        s.push_str("* outside the fuzzy input's domain: scored at the domain's bound\n");
    }
    roll_up(&mut s, scenario, set, multi);
    if multi {
        instance_tables(&mut s, set);
    }
    s
}

/// The mission roll-up: each top-level entry's score and applied weight.
fn roll_up(s: &mut String, scenario: &Scenario, set: &RunSet, multi: bool) {
    let mut header: Vec<String> = vec!["autonomy".into()];
    let mut rows = Vec::new();
    for r in &set.runs {
        let mut row = vec![label(r, multi)];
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
        "\nmission roll-up, scores 0-10 ({})",
        match scenario.weight_policy {
            perform::WeightPolicy::Normalise => "weights normalised to sum to 1",
            perform::WeightPolicy::AsGiven => "weights as given",
        }
    );
    s.push_str(&table(&header, &rows));
}

/// For a multi-instance run: the values each instance drew, then each autonomy's mission
/// score over the instances (mean, sample standard deviation, range).
fn instance_tables(s: &mut String, set: &RunSet) {
    let mut drawn: BTreeMap<u32, &BTreeMap<String, f64>> = BTreeMap::new();
    for r in &set.runs {
        drawn.entry(r.instance).or_insert(&r.parameters);
    }
    let params: BTreeSet<&String> = drawn.values().flat_map(|p| p.keys()).collect();
    if !params.is_empty() {
        let mut header = vec!["instance".to_string()];
        header.extend(params.iter().map(|p| p.to_string()));
        let rows: Vec<Vec<String>> = drawn
            .iter()
            .map(|(i, p)| {
                let mut row = vec![format!("#{i}")];
                row.extend(
                    params
                        .iter()
                        .map(|k| p.get(*k).map_or("-".into(), |v| format!("{v:.3}"))),
                );
                row
            })
            .collect();
        let _ = writeln!(s, "\ndrawn parameters (SI units)");
        s.push_str(&table(&header, &rows));
    }
    let mut by_autonomy: BTreeMap<&str, (Vec<f64>, usize)> = BTreeMap::new();
    let mut order: Vec<&str> = Vec::new();
    for r in &set.runs {
        let entry = by_autonomy.entry(&r.autonomy).or_insert_with(|| {
            order.push(&r.autonomy);
            (Vec::new(), 0)
        });
        match &r.mission {
            Some(m) => entry.0.push(m.crisp),
            None => entry.1 += 1,
        }
    }
    let header: Vec<String> = [
        "autonomy",
        "instances",
        "failed",
        "mean",
        "std dev",
        "min",
        "max",
    ]
    .map(String::from)
    .to_vec();
    let rows: Vec<Vec<String>> = order
        .iter()
        .filter_map(|a| by_autonomy.get(a).map(|v| (a, v)))
        .map(|(a, (scores, failed))| {
            let mut row = vec![
                a.to_string(),
                (scores.len() + failed).to_string(),
                failed.to_string(),
            ];
            row.extend(summary(scores));
            row
        })
        .collect();
    let _ = writeln!(s, "\nmission score over instances, 0-10");
    s.push_str(&table(&header, &rows));
}

/// Mean, sample standard deviation, min and max of `xs`, formatted; `-` where undefined.
fn summary(xs: &[f64]) -> Vec<String> {
    if xs.is_empty() {
        return vec!["-".into(); 4];
    }
    let n = xs.len() as f64;
    let mean = xs.iter().sum::<f64>() / n;
    let sd = if xs.len() > 1 {
        format!(
            "{:.2}",
            (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
        )
    } else {
        "-".into()
    };
    let min = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let max = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    vec![
        format!("{mean:.2}"),
        sd,
        format!("{min:.2}"),
        format!("{max:.2}"),
    ]
}

/// The runs' warnings, sorted and without repeats, for stderr.
pub fn warnings(set: &RunSet) -> Vec<&str> {
    let mut w: Vec<&str> = set
        .runs
        .iter()
        .flat_map(|r| &r.warnings)
        .map(String::as_str)
        .collect();
    w.sort_unstable();
    w.dedup();
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summary_of_three_scores() {
        // mean 6, deviations -2, 0, 2: sample variance 8 / 2 = 4, sd 2.
        assert_eq!(summary(&[4.0, 6.0, 8.0]), ["6.00", "2.00", "4.00", "8.00"]);
        assert_eq!(summary(&[5.0]), ["5.00", "-", "5.00", "5.00"]);
        assert_eq!(summary(&[]), ["-", "-", "-", "-"]);
    }

    #[test]
    fn headers_carry_units_from_the_catalogue() {
        assert_eq!(metric_with_unit("total_distance"), "total_distance, m");
        assert_eq!(metric_with_unit("image_clarity"), "image_clarity");
    }
}
