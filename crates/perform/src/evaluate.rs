//! Scoring scored items from metric values, and building the mission's roll-up tree.
//!
//! A leaf's score comes from its [`ScoreSpec`]: the bound metrics go through the fuzzy
//! system (saturated to each input's domain, as the dissertation does), a boolean metric
//! gives 0 or 10, or the prior is taken as it is. A linguistic term given by the test
//! engineer (image clarity, Table 8.8) enters a fuzzy input as the centre of that set's
//! upper-membership core: the middle of the points where the set's upper MF reaches its
//! maximum - the value that is most certainly that term.

use crate::scenario::{InputBinding, MetricValue, ScoreSpec, ScoredItem};
use crate::{PerformError, RollUp, Score, ScoreNode, WeightPolicy};
use it2fuzzy::System;
use std::collections::BTreeMap;

/// Metric values by name.
pub type Metrics = BTreeMap<String, MetricValue>;

/// One fuzzy input as evaluated.
#[derive(Clone, Debug, PartialEq, serde::Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct InputValue {
    /// The fuzzy system's input.
    pub input: String,
    /// The metric bound to it.
    pub metric: String,
    /// The metric's value.
    pub value: MetricValue,
    /// The crisp value the input received (after rescaling or term lookup, before
    /// saturation to the domain).
    pub crisp: f64,
    /// When `crisp` lies outside the input's domain: the bound it was saturated to, the
    /// value the system evaluated (the dissertation's rule: "automatically default to this
    /// saturated maximum value"). Absent inside the domain.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub saturated_to: Option<f64>,
}

impl InputValue {
    /// "metric cpa = 12.5 is outside the domain of input cpa: scored as 10", when the
    /// input was saturated.
    pub fn saturation_note(&self) -> Option<String> {
        let used = self.saturated_to?;
        Some(format!(
            "metric {} = {} is outside the domain of input {}: scored as {used}",
            self.metric, self.crisp, self.input
        ))
    }
}

impl ItemScore {
    /// The [`InputValue::saturation_note`]s of this item and its subtasks, each prefixed
    /// with the item's path (`survey/lines: metric ...`).
    pub fn saturation_notes(&self) -> Vec<String> {
        let mut notes: Vec<String> = self
            .inputs
            .iter()
            .filter_map(InputValue::saturation_note)
            .map(|n| format!("{}: {n}", self.name))
            .collect();
        for sub in &self.subtasks {
            notes.extend(
                sub.saturation_notes()
                    .into_iter()
                    .map(|n| format!("{}/{n}", self.name)),
            );
        }
        notes
    }
}

/// The scored result of one item, with its subtasks'.
///
/// In the report (`scoring`) it is `{method, score, inputs, subtasks}`, each subtask with its
/// `name` too; the item's own name and weight are where the item is.
#[derive(Clone, Debug, PartialEq, serde::Serialize, schemars::JsonSchema)]
pub struct ItemScore {
    /// The item's name.
    #[serde(skip)]
    pub name: String,
    /// Its weight among its siblings as given (`None`: equal weights).
    #[serde(skip)]
    pub weight: Option<f64>,
    /// How it was scored: `"fis:<system>"`, `"binary:<metric>"`, `"prior"` or `"subtasks"`.
    pub method: String,
    /// The score.
    pub score: Score,
    /// The fuzzy inputs, for a fuzzy score.
    pub inputs: Vec<InputValue>,
    /// Subtask results (their roll-up is this item's score).
    #[serde(serialize_with = "named_subtasks")]
    #[schemars(with = "Vec<SubtaskScore<'static>>")]
    pub subtasks: Vec<ItemScore>,
    /// The aggregated output set of a fuzzy score (x, lower, upper), for figures.
    #[serde(skip)]
    pub output_set: Option<it2fuzzy::AggregatedSet>,
}

/// A subtask's [`ItemScore`] in the report: its name and how it was scored.
#[derive(Debug, serde::Serialize, schemars::JsonSchema)]
pub struct SubtaskScore<'a> {
    /// The subtask's name.
    pub name: &'a str,
    /// How it was scored.
    #[serde(flatten)]
    pub scoring: &'a ItemScore,
}

fn named_subtasks<S: serde::Serializer>(subs: &[ItemScore], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(subs.iter().map(|c| SubtaskScore {
        name: &c.name,
        scoring: c,
    }))
}

/// The crisp value of a linguistic term for a fuzzy input: the centre of the set's
/// upper-MF core (see the module docs).
///
/// # Errors
/// [`PerformError::UnknownName`] listing the input's sets if `term` is not one of them.
pub fn term_value(system: &System, input: usize, term: &str) -> Result<f64, PerformError> {
    let var = &system.inputs()[input];
    let set = var.set(term).ok_or_else(|| PerformError::UnknownName {
        what: "linguistic term",
        name: term.to_string(),
        known: var.sets().iter().map(|s| s.name().to_string()).collect(),
    })?;
    let [lo, hi] = var.domain();
    let n = 2001;
    let (xs, _, upper) = set.sample(lo, hi, n);
    let max = upper.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let first = upper
        .iter()
        .position(|&u| u >= max - 1e-12)
        .expect("cannot fail: the maximum is attained");
    let last = upper
        .iter()
        .rposition(|&u| u >= max - 1e-12)
        .expect("cannot fail: the maximum is attained");
    Ok(0.5 * (xs[first] + xs[last]))
}

fn input_crisp(
    system: &System,
    b: &InputBinding,
    value: &MetricValue,
    item: &str,
) -> Result<f64, PerformError> {
    match value {
        MetricValue::Number(v) => Ok(b.input_value(*v, system.inputs()[b.index].domain())),
        MetricValue::Term(t) => term_value(system, b.index, t),
        MetricValue::Bool(_) => Err(PerformError::InvalidValue {
            name: format!("{item}: metric {}", b.metric),
            value: value.to_string(),
            reason: format!(
                "is a boolean and cannot feed fuzzy input {:?}; score it with `binary`",
                b.input
            ),
        }),
    }
}

/// Scores `item` from `metrics`, which already hold the item's given values (the run
/// merges them once, measured values first, then the item's, then the autonomy's); each
/// subtask is scored on these with its own given values on top.
///
/// # Errors
/// [`PerformError::MetricUnavailable`] when a bound metric has no value,
/// [`PerformError::Fuzzy`] when no rule fires, and the errors of [`term_value`].
pub fn score_item(
    item: &ScoredItem,
    metrics: &Metrics,
    policy: WeightPolicy,
) -> Result<ItemScore, PerformError> {
    if !item.subtasks.is_empty() {
        let subtasks = item
            .subtasks
            .iter()
            .map(|s| {
                let mut with_given = metrics.clone();
                with_given.extend(s.given.iter().map(|(k, v)| (k.clone(), v.clone())));
                score_item(s, &with_given, policy)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let node = ScoreNode::group(item.name.clone(), 1.0, sub_nodes(&subtasks));
        // Warnings about these weights are raised again, with the full path, by the
        // mission roll-up.
        let rolled = node.roll_up(policy)?;
        return Ok(ItemScore {
            name: item.name.clone(),
            weight: item.weight,
            method: "subtasks".into(),
            score: rolled.root.score,
            inputs: Vec::new(),
            subtasks,
            output_set: None,
        });
    }
    let spec = item
        .score
        .as_ref()
        .ok_or_else(|| PerformError::InvalidValue {
            name: item.name.clone(),
            value: "no score".into(),
            reason: "the item has neither a score nor subtasks".into(),
        })?;
    let get = |metric: &str| -> Result<&MetricValue, PerformError> {
        metrics
            .get(metric)
            .ok_or_else(|| PerformError::MetricUnavailable {
                metric: metric.to_string(),
                reason: format!(
                    "{:?} needs it, but this run did not produce it and no value is given",
                    item.name
                ),
            })
    };
    match spec {
        ScoreSpec::Prior(s) => Ok(ItemScore {
            name: item.name.clone(),
            weight: item.weight,
            method: "prior".into(),
            score: *s,
            inputs: Vec::new(),
            subtasks: Vec::new(),
            output_set: None,
        }),
        ScoreSpec::Binary { metric } => match get(metric)? {
            MetricValue::Bool(b) => Ok(ItemScore {
                name: item.name.clone(),
                weight: item.weight,
                method: format!("binary:{metric}"),
                score: Score::binary(*b),
                inputs: Vec::new(),
                subtasks: Vec::new(),
                output_set: None,
            }),
            other => Err(PerformError::InvalidValue {
                name: format!("{}: metric {metric}", item.name),
                value: other.to_string(),
                reason: "a binary score needs a boolean".into(),
            }),
        },
        ScoreSpec::Fuzzy {
            system,
            inputs,
            output,
            ..
        } => fuzzy_score(item, system, inputs, *output, get),
    }
}

/// A fuzzy score: every bound metric through `system`, then output `output`.
fn fuzzy_score<'m>(
    item: &ScoredItem,
    system: &System,
    inputs: &[InputBinding],
    output: usize,
    get: impl Fn(&str) -> Result<&'m MetricValue, PerformError>,
) -> Result<ItemScore, PerformError> {
    let mut values = Vec::with_capacity(inputs.len());
    let mut crisp = Vec::with_capacity(inputs.len());
    for b in inputs {
        let v = get(&b.metric)?;
        let x = input_crisp(system, b, v, &item.name)?;
        if !x.is_finite() {
            return Err(PerformError::InvalidValue {
                name: format!("{}: metric {}", item.name, b.metric),
                value: x.to_string(),
                reason: "must be finite".into(),
            });
        }
        crisp.push(x);
        let saturated_to = system
            .inputs()
            .iter()
            .find(|var| var.name() == b.input)
            .map(|var| var.saturate(x))
            .filter(|&used| used != x);
        values.push(InputValue {
            input: b.input.clone(),
            metric: b.metric.clone(),
            value: v.clone(),
            crisp: x,
            saturated_to,
        });
    }
    let context = || format!("fuzzy system {:?} (item {:?})", system.name(), item.name);
    let eval =
        system
            .evaluate_detailed(&crisp)
            .map_err(|source| PerformError::FuzzyEvaluation {
                context: context(),
                source,
            })?;
    let c = eval
        .output_at(output)
        .map_err(|source| PerformError::FuzzyEvaluation {
            context: context(),
            source,
        })?;
    Ok(ItemScore {
        name: item.name.clone(),
        weight: item.weight,
        method: format!("fis:{}", system.name()),
        score: Score::new(c.lower, c.upper, c.crisp)?,
        inputs: values,
        subtasks: Vec::new(),
        output_set: eval.aggregated(output).cloned(),
    })
}

/// The scoring-tree nodes of subtask results, with their weights (equal when none given).
fn sub_nodes(subs: &[ItemScore]) -> Vec<ScoreNode> {
    let n = subs.len() as f64;
    subs.iter()
        .map(|s| {
            let w = s.weight.unwrap_or(1.0 / n);
            if s.subtasks.is_empty() {
                ScoreNode::leaf(s.name.clone(), w, s.score)
            } else {
                ScoreNode::group(s.name.clone(), w, sub_nodes(&s.subtasks))
            }
        })
        .collect()
}

/// A node of the mission's scoring layout: a group of entries or a scored item's result.
#[derive(Clone, Debug)]
pub enum Entry {
    /// A group.
    Group {
        /// Name.
        name: String,
        /// Weight, if given.
        weight: Option<f64>,
        /// Members.
        children: Vec<Entry>,
    },
    /// A scored task or objective.
    Item {
        /// Weight, if given.
        weight: Option<f64>,
        /// Its result.
        result: ItemScore,
    },
}

/// Rolls `entries` (the mission's top level) up into one score under `mission`.
/// Unweighted siblings share equal weights.
///
/// # Errors
/// As [`ScoreNode::roll_up`].
pub fn roll_up_entries(
    mission: &str,
    entries: &[Entry],
    policy: WeightPolicy,
) -> Result<RollUp, PerformError> {
    fn node(e: &Entry, default_weight: f64) -> ScoreNode {
        match e {
            Entry::Group {
                name,
                weight,
                children,
            } => ScoreNode::group(
                name.clone(),
                weight.unwrap_or(default_weight),
                nodes(children),
            ),
            Entry::Item { weight, result } => {
                let w = weight.unwrap_or(default_weight);
                if result.subtasks.is_empty() {
                    ScoreNode::leaf(result.name.clone(), w, result.score)
                } else {
                    ScoreNode::group(result.name.clone(), w, sub_nodes(&result.subtasks))
                }
            }
        }
    }
    fn nodes(entries: &[Entry]) -> Vec<ScoreNode> {
        let n = entries.len().max(1) as f64;
        entries.iter().map(|e| node(e, 1.0 / n)).collect()
    }
    ScoreNode::group(mission, 1.0, nodes(entries)).roll_up(policy)
}
