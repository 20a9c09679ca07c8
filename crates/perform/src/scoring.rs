//! Scoring a run: given values merged into the measured metrics once, every task and
//! objective scored, and the mission rolled up the scoring tree built once per scenario.

use crate::evaluate::{Entry, ItemScore, Metrics, roll_up_entries, score_item};
use crate::result::{RunResult, Scored};
use crate::scenario::{AutonomySpec, MetricValue, Scenario, ScoredItem};
use crate::{PerformError, WeightPolicy};
use std::collections::BTreeMap;

/// The metrics an item is scored on: the measured ones, the item's given values over them,
/// and the autonomy's given values for the item over those; with the names of the given
/// ones, sorted.
pub(crate) fn merge_given(
    measured: &Metrics,
    item: &ScoredItem,
    autonomy_given: Option<&BTreeMap<String, MetricValue>>,
) -> (Metrics, Vec<String>) {
    let mut m = measured.clone();
    let mut given: Vec<String> = item.given.keys().cloned().collect();
    m.extend(item.given.iter().map(|(k, v)| (k.clone(), v.clone())));
    if let Some(ag) = autonomy_given {
        m.extend(ag.iter().map(|(k, v)| (k.clone(), v.clone())));
        given.extend(ag.keys().cloned());
    }
    given.sort();
    given.dedup();
    (m, given)
}

/// A node of the scenario's scoring tree: a group, a task or an objective, by index.
#[derive(Clone, Debug)]
enum Node {
    Group {
        name: String,
        weight: Option<f64>,
        children: Vec<Node>,
    },
    Task {
        index: usize,
        weight: Option<f64>,
    },
    Objective {
        index: usize,
        weight: Option<f64>,
    },
}

/// The mission's scoring tree (groups, then the tasks and objectives of each level), built
/// once for a scenario and filled with each run's scores.
#[derive(Clone, Debug)]
pub(crate) struct ScoringTree {
    mission: String,
    policy: WeightPolicy,
    top: Vec<Node>,
}

impl ScoringTree {
    /// The tree of `scenario`.
    pub fn new(scenario: &Scenario) -> ScoringTree {
        ScoringTree {
            mission: scenario.mission.name().to_string(),
            policy: scenario.weight_policy,
            top: level(scenario, None),
        }
    }

    /// Scores every task and objective of `run` (its metrics already extracted) and rolls
    /// the mission up; the first failure is recorded in `run`.
    pub fn score(&self, scenario: &Scenario, run: &mut RunResult, autonomy: Option<&AutonomySpec>) {
        let given_for = |name: &str| autonomy.and_then(|a| a.given.get(name));
        let mut first_error: Option<PerformError> = None;
        let items = run
            .tasks
            .iter_mut()
            .zip(&scenario.tasks)
            .map(|(t, s)| {
                (
                    &t.name,
                    &mut t.metrics,
                    &mut t.given,
                    &mut t.scored,
                    &s.item,
                    "task",
                )
            })
            .chain(
                run.objectives
                    .iter_mut()
                    .zip(&scenario.objectives)
                    .map(|(o, s)| {
                        (
                            &o.name,
                            &mut o.metrics,
                            &mut o.given,
                            &mut o.scored,
                            &s.item,
                            "objective",
                        )
                    }),
            );
        let mut saturated = Vec::new();
        for (name, metrics, given, scored, item, what) in items {
            let (m, g) = merge_given(metrics, item, given_for(name));
            *metrics = m;
            *given = g;
            if !item.is_scored() {
                continue;
            }
            match score_item(item, metrics, self.policy) {
                Ok(s) => {
                    // Inputs outside a fuzzy system's domain are scored at its bound, and said.
                    saturated.extend(
                        s.saturation_notes()
                            .into_iter()
                            .map(|n| format!("{what} {n}")),
                    );
                    *scored = Scored(Some(s));
                }
                Err(e) => {
                    first_error.get_or_insert(PerformError::Scoring {
                        item: format!("{what} {name:?}"),
                        source: Box::new(e),
                    });
                }
            }
        }
        run.warnings.append(&mut saturated);
        if let Some(e) = first_error {
            run.fail(e);
            return;
        }
        let entries = fill(&self.top, run);
        match roll_up_entries(&self.mission, &entries, self.policy) {
            Ok(r) => {
                run.mission = Some(r.root.score);
                run.warnings
                    .extend(r.warnings.iter().map(|w| w.to_string()));
                run.score_tree = Some(r.root);
            }
            Err(e) => run.fail(PerformError::Scoring {
                item: "the mission roll-up".into(),
                source: Box::new(e),
            }),
        }
    }
}

/// The nodes under group `parent` (`None` = the mission): its groups, then its tasks and
/// objectives.
fn level(scenario: &Scenario, parent: Option<&str>) -> Vec<Node> {
    let mut out: Vec<Node> = scenario
        .groups
        .iter()
        .filter(|g| g.parent.as_deref() == parent)
        .map(|g| Node::Group {
            name: g.name.clone(),
            weight: g.weight,
            children: level(scenario, Some(&g.name)),
        })
        .collect();
    for (index, s) in scenario.tasks.iter().enumerate() {
        if s.group.as_deref() == parent {
            out.push(Node::Task {
                index,
                weight: s.item.weight,
            });
        }
    }
    for (index, s) in scenario.objectives.iter().enumerate() {
        if s.group.as_deref() == parent {
            out.push(Node::Objective {
                index,
                weight: s.item.weight,
            });
        }
    }
    out
}

/// The roll-up entries of `nodes` with `run`'s scores; unscored items and empty groups are
/// left out.
fn fill(nodes: &[Node], run: &RunResult) -> Vec<Entry> {
    let item = |weight: Option<f64>, score: &Option<ItemScore>| {
        score.as_ref().map(|result| Entry::Item {
            weight,
            result: result.clone(),
        })
    };
    nodes
        .iter()
        .filter_map(|n| match n {
            Node::Group {
                name,
                weight,
                children,
            } => {
                let children = fill(children, run);
                (!children.is_empty()).then(|| Entry::Group {
                    name: name.clone(),
                    weight: *weight,
                    children,
                })
            }
            Node::Task { index, weight } => item(*weight, &run.tasks[*index].scored.0),
            Node::Objective { index, weight } => item(*weight, &run.objectives[*index].scored.0),
        })
        .collect()
}
