//! Scores with their uncertainty interval, and the weighted-mean roll-up tree.
//!
//! A [`Score`] is what one IT2 fuzzy evaluation gives: the type-reduced interval
//! `[lower, upper]` = `[cL, cR]` and the crisp `y = (cL + cR) / 2` (dissertation eq 5.7).
//! Binary tasks score [`Score::FAIL`] (0) or [`Score::PASS`] (10); a prior score from earlier
//! tests is a [`Score`] given by the test engineer.
//!
//! Scores roll up a tree of weighted means (dissertation eqs 6.9-6.10 and 8.9-8.12): each
//! [`ScoreNode`] group's score is `sum w_n P_n` over its children. Because every weight is
//! non-negative, the interval rolls up the same way - `lower = sum w_n lower_n` and
//! `upper = sum w_n upper_n` are exactly the bounds of the weighted mean over the children's
//! intervals - so the interval is carried next to the crisp score all the way to the top.
//!
//! Weights must be finite and non-negative (an error otherwise). Weights that do not sum to 1
//! are, by default ([`WeightPolicy::Normalise`]), divided by their sum, and the roll-up
//! returns a [`RollUpWarning`] saying so - as data, for the caller to show.
//! [`WeightPolicy::AsGiven`] applies the weights literally, as the dissertation's arithmetic
//! does (its "0.33" and "0.167" weights sum to 0.99 and 1.002).

use crate::PerformError;
use serde::{Deserialize, Serialize};

/// Bottom of the score scale used for binary tasks (dissertation section 8.4.1.1).
pub const SCORE_MIN: f64 = 0.0;
/// Top of the score scale used for binary tasks.
pub const SCORE_MAX: f64 = 10.0;
/// Weights summing to within this of 1 are taken as normalised (no warning).
pub const WEIGHT_SUM_TOLERANCE: f64 = 1e-9;

/// A score with its uncertainty interval: `lower <= crisp <= upper`, all finite.
///
/// In JSON: `{"lower": L, "upper": U, "crisp": Y}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct Score {
    /// Lower end of the interval (the type-reduced `cL` for a fuzzy score).
    pub lower: f64,
    /// Upper end of the interval (`cR`).
    pub upper: f64,
    /// The crisp score (`y = (cL + cR) / 2` for a fuzzy score).
    pub crisp: f64,
}

impl Score {
    /// A passed binary task: 10, with no uncertainty.
    pub const PASS: Score = Score {
        lower: SCORE_MAX,
        upper: SCORE_MAX,
        crisp: SCORE_MAX,
    };
    /// A failed binary task: 0, with no uncertainty.
    pub const FAIL: Score = Score {
        lower: SCORE_MIN,
        upper: SCORE_MIN,
        crisp: SCORE_MIN,
    };

    /// A score with an interval.
    ///
    /// # Errors
    /// [`PerformError::InvalidScore`] if a value is NaN or infinite, or the values are not
    /// ordered `lower <= crisp <= upper`.
    ///
    /// ```
    /// let s = perform::Score::new(7.9, 8.6, 8.25)?;
    /// assert_eq!(s.width(), 8.6 - 7.9);
    /// assert!(perform::Score::new(8.0, 7.0, 7.5).is_err());
    /// # Ok::<(), perform::PerformError>(())
    /// ```
    pub fn new(lower: f64, upper: f64, crisp: f64) -> Result<Score, PerformError> {
        let s = Score {
            lower,
            upper,
            crisp,
        };
        s.validate().map(|()| s)
    }

    /// A score known exactly: the interval is the single point `value`.
    ///
    /// # Errors
    /// [`PerformError::InvalidScore`] if `value` is NaN or infinite.
    pub fn exact(value: f64) -> Result<Score, PerformError> {
        Score::new(value, value, value)
    }

    /// The score of a binary task: [`Score::PASS`] or [`Score::FAIL`].
    pub fn binary(passed: bool) -> Score {
        if passed { Score::PASS } else { Score::FAIL }
    }

    /// The score of a fuzzy evaluation with type-reduced interval `[c_l, c_r]`, whose crisp
    /// value is the midpoint (eq 5.7).
    ///
    /// # Errors
    /// As [`Score::new`].
    pub fn from_centroid(c_l: f64, c_r: f64) -> Result<Score, PerformError> {
        Score::new(c_l, c_r, 0.5 * (c_l + c_r))
    }

    /// Width of the interval, `upper - lower`.
    pub fn width(&self) -> f64 {
        self.upper - self.lower
    }

    /// Checks finiteness and the order `lower <= crisp <= upper`.
    ///
    /// # Errors
    /// [`PerformError::InvalidScore`] naming the problem.
    pub fn validate(&self) -> Result<(), PerformError> {
        let bad = |reason: &str| PerformError::InvalidScore {
            lower: self.lower,
            upper: self.upper,
            crisp: self.crisp,
            reason: reason.to_string(),
        };
        if !(self.lower.is_finite() && self.upper.is_finite() && self.crisp.is_finite()) {
            return Err(bad("every value must be finite"));
        }
        // A tiny slack absorbs rounding in weighted sums of valid scores.
        let slack = 1e-9 * (1.0 + self.upper.abs().max(self.lower.abs()));
        if self.lower > self.upper + slack {
            return Err(bad("lower must not exceed upper"));
        }
        if self.crisp < self.lower - slack || self.crisp > self.upper + slack {
            return Err(bad("crisp must lie within [lower, upper]"));
        }
        Ok(())
    }
}

impl std::fmt::Display for Score {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let p = f.precision().unwrap_or(2);
        write!(
            f,
            "{:.p$} [{:.p$}, {:.p$}]",
            self.crisp,
            self.lower,
            self.upper,
            p = p
        )
    }
}

/// How a group treats weights that do not sum to 1.
#[derive(
    Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema,
)]
#[serde(rename_all = "kebab-case")]
pub enum WeightPolicy {
    /// Divide each weight by the group's sum and report a [`RollUpWarning`]. The default.
    #[default]
    Normalise,
    /// Apply the weights literally (eq 6.9 as written), still reporting a
    /// [`RollUpWarning`]. Reproduces the dissertation's arithmetic with rounded weights.
    AsGiven,
}

/// A node of the scoring tree: a leaf carrying a score, or a group of weighted children.
///
/// The weight is the node's importance among its siblings (the `w_n` of eqs 6.9-6.10); the
/// root's weight is ignored.
#[derive(Clone, Debug, PartialEq)]
pub struct ScoreNode {
    /// Name shown in tables and reports (task, subtask, platform or mission name).
    pub name: String,
    /// Weight among siblings; finite and non-negative.
    pub weight: f64,
    /// Leaf score or children.
    pub kind: ScoreNodeKind,
}

/// What a [`ScoreNode`] holds.
#[derive(Clone, Debug, PartialEq)]
pub enum ScoreNodeKind {
    /// A scored (sub)task.
    Leaf(Score),
    /// A group scored by the weighted mean of its children.
    Group(Vec<ScoreNode>),
}

impl ScoreNode {
    /// A leaf.
    pub fn leaf(name: impl Into<String>, weight: f64, score: Score) -> ScoreNode {
        ScoreNode {
            name: name.into(),
            weight,
            kind: ScoreNodeKind::Leaf(score),
        }
    }

    /// A group.
    pub fn group(name: impl Into<String>, weight: f64, children: Vec<ScoreNode>) -> ScoreNode {
        ScoreNode {
            name: name.into(),
            weight,
            kind: ScoreNodeKind::Group(children),
        }
    }

    /// Rolls the tree up with `policy`.
    ///
    /// # Errors
    /// [`PerformError::InvalidWeight`] for a negative or non-finite weight,
    /// [`PerformError::EmptyGroup`] for a group without children or whose weights are all
    /// zero, [`PerformError::InvalidScore`] for a leaf with an invalid score. Every node is
    /// checked before the first error is returned only in the sense that the first one found
    /// depth-first is reported.
    ///
    /// ```
    /// use perform::{Score, ScoreNode, WeightPolicy};
    /// // Dissertation eq 8.11: the AUV's four tasks, equal weights 0.25.
    /// let auv = ScoreNode::group("auv", 0.5, [8.2, 6.3, 8.2, 7.6].iter().enumerate()
    ///     .map(|(i, &s)| ScoreNode::leaf(format!("task {}", i + 1), 0.25, Score::exact(s).unwrap()))
    ///     .collect());
    /// let rolled = auv.roll_up(WeightPolicy::Normalise)?;
    /// assert!((rolled.root.score.crisp - 7.575).abs() < 1e-12);
    /// assert!(rolled.warnings.is_empty());
    /// # Ok::<(), perform::PerformError>(())
    /// ```
    pub fn roll_up(&self, policy: WeightPolicy) -> Result<RollUp, PerformError> {
        let mut warnings = Vec::new();
        let root = roll(self, 1.0, policy, &mut warnings, &mut Vec::new())?;
        Ok(RollUp { root, warnings })
    }
}

/// A rolled-up tree: every node's score, and the warnings raised on the way.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RollUp {
    /// The root's result, with its children's.
    pub root: RolledNode,
    /// Groups whose weights were normalised (or applied as given though not summing to 1).
    pub warnings: Vec<RollUpWarning>,
}

/// One node's result in a [`RollUp`].
#[derive(Clone, Debug, PartialEq, Serialize, schemars::JsonSchema)]
#[schemars(deny_unknown_fields)]
pub struct RolledNode {
    /// The node's name.
    pub name: String,
    /// The weight as given.
    pub weight: f64,
    /// The weight actually applied (after normalisation); 1 for the root.
    pub applied_weight: f64,
    /// The node's score (a leaf's own, or its group's weighted mean).
    pub score: Score,
    /// The children's results (empty for a leaf).
    pub children: Vec<RolledNode>,
}

impl RolledNode {
    /// The descendant (or this node) at `path` of names below this one, e.g. `["asv",
    /// "search-region"]`.
    pub fn find(&self, path: &[&str]) -> Option<&RolledNode> {
        match path.split_first() {
            None => Some(self),
            Some((head, rest)) => self
                .children
                .iter()
                .find(|c| c.name == *head)
                .and_then(|c| c.find(rest)),
        }
    }
}

/// A problem with a group's weights that the roll-up worked around.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
#[non_exhaustive]
pub enum RollUpWarning {
    /// The weights of `group` summed to `sum`, not 1; under [`WeightPolicy::Normalise`] they
    /// were divided by `sum`, under [`WeightPolicy::AsGiven`] applied as they are.
    WeightsDoNotSumToOne {
        /// Path of the group from the root, joined with `/`.
        group: String,
        /// The sum of its children's weights.
        sum: f64,
        /// Whether the weights were normalised.
        normalised: bool,
    },
}

impl std::fmt::Display for RollUpWarning {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RollUpWarning::WeightsDoNotSumToOne {
                group,
                sum,
                normalised,
            } => {
                if *normalised {
                    write!(
                        f,
                        "weights of {group:?} sum to {sum}, not 1: normalised by their sum"
                    )
                } else {
                    write!(
                        f,
                        "weights of {group:?} sum to {sum}, not 1: applied as given"
                    )
                }
            }
        }
    }
}

fn roll(
    node: &ScoreNode,
    applied_weight: f64,
    policy: WeightPolicy,
    warnings: &mut Vec<RollUpWarning>,
    path: &mut Vec<String>,
) -> Result<RolledNode, PerformError> {
    path.push(node.name.clone());
    let result = match &node.kind {
        ScoreNodeKind::Leaf(score) => {
            score.validate().map_err(|e| match e {
                PerformError::InvalidScore { reason, .. } => PerformError::InvalidScore {
                    lower: score.lower,
                    upper: score.upper,
                    crisp: score.crisp,
                    reason: format!("{reason} (node {:?})", path.join("/")),
                },
                other => other,
            })?;
            RolledNode {
                name: node.name.clone(),
                weight: node.weight,
                applied_weight,
                score: *score,
                children: Vec::new(),
            }
        }
        ScoreNodeKind::Group(children) => {
            let group = path.join("/");
            if children.is_empty() {
                return Err(PerformError::EmptyGroup {
                    group,
                    reason: "it has no children".into(),
                });
            }
            for c in children {
                if !c.weight.is_finite() || c.weight < 0.0 {
                    return Err(PerformError::InvalidWeight {
                        node: format!("{group}/{}", c.name),
                        weight: c.weight,
                    });
                }
            }
            let sum: f64 = children.iter().map(|c| c.weight).sum();
            if sum <= 0.0 {
                return Err(PerformError::EmptyGroup {
                    group,
                    reason: "all its children's weights are zero".into(),
                });
            }
            let off = (sum - 1.0).abs() > WEIGHT_SUM_TOLERANCE;
            let scale = match (off, policy) {
                (true, WeightPolicy::Normalise) => 1.0 / sum,
                _ => 1.0,
            };
            if off {
                warnings.push(RollUpWarning::WeightsDoNotSumToOne {
                    group: group.clone(),
                    sum,
                    normalised: policy == WeightPolicy::Normalise,
                });
            }
            let mut rolled = Vec::with_capacity(children.len());
            let (mut lower, mut upper, mut crisp) = (0.0, 0.0, 0.0);
            for c in children {
                let w = c.weight * scale;
                let r = roll(c, w, policy, warnings, path)?;
                lower += w * r.score.lower;
                upper += w * r.score.upper;
                crisp += w * r.score.crisp;
                rolled.push(r);
            }
            RolledNode {
                name: node.name.clone(),
                weight: node.weight,
                applied_weight,
                score: Score {
                    lower,
                    upper,
                    crisp,
                },
                children: rolled,
            }
        }
    };
    path.pop();
    Ok(result)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interval_of_weighted_mean_is_weighted_mean_of_bounds() {
        let tree = ScoreNode::group(
            "m",
            1.0,
            vec![
                ScoreNode::leaf("a", 0.25, Score::new(6.0, 8.0, 7.0).unwrap()),
                ScoreNode::leaf("b", 0.75, Score::new(2.0, 3.0, 2.5).unwrap()),
            ],
        );
        let r = tree.roll_up(WeightPolicy::Normalise).unwrap();
        assert_eq!(r.root.score.lower, 0.25 * 6.0 + 0.75 * 2.0);
        assert_eq!(r.root.score.upper, 0.25 * 8.0 + 0.75 * 3.0);
        assert_eq!(r.root.score.crisp, 0.25 * 7.0 + 0.75 * 2.5);
    }
}
