//! What an evaluation returns ([`Centroid`], [`AggregatedSet`], [`Evaluation`]) and the
//! working memory it reuses ([`Scratch`]).

use std::sync::Arc;

use crate::error::{EvalError, quoted_list};
use crate::reduce::Segment;
use crate::set::Interval;

/// The type-reduced value of one output: the centroid interval [cL, cR] and the crisp
/// output y = (cL + cR) / 2 (eq 5.7). For
/// [`TypeReduction::NieTan`](crate::TypeReduction::NieTan) all three are equal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Centroid {
    /// cL, the left end of the type-reduced interval.
    pub lower: f64,
    /// cR, the right end.
    pub upper: f64,
    /// The defuzzified output.
    pub crisp: f64,
}

/// An aggregated output set sampled on the output grid, for plotting.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AggregatedSet {
    /// Grid points.
    pub x: Vec<f64>,
    /// Aggregated lower membership at each point.
    pub lower: Vec<f64>,
    /// Aggregated upper membership at each point.
    pub upper: Vec<f64>,
}

/// The result of one evaluation.
#[derive(Clone, Debug)]
pub struct Evaluation {
    pub(super) outputs: Vec<Option<Centroid>>,
    pub(super) firing: Vec<Interval>,
    pub(super) aggregated: Vec<AggregatedSet>,
    pub(super) names: Arc<[String]>,
}

impl Evaluation {
    /// One value per output, in output order; `None` where no rule fired.
    pub fn outputs(&self) -> &[Option<Centroid>] {
        &self.outputs
    }

    /// The value of the output called `name`.
    ///
    /// # Errors
    /// [`EvalError::UnknownOutput`], or [`EvalError::NoRuleFired`] if no rule concluding on
    /// it fired.
    pub fn output(&self, name: &str) -> Result<Centroid, EvalError> {
        let i =
            self.names
                .iter()
                .position(|n| n == name)
                .ok_or_else(|| EvalError::UnknownOutput {
                    name: name.to_string(),
                    known: quoted_list(self.names.iter().map(String::as_str)),
                })?;
        self.output_at(i)
    }

    /// The value of output `i`.
    ///
    /// # Errors
    /// [`EvalError::NoRuleFired`] if no rule concluding on it fired.
    ///
    /// # Panics
    /// If `i` is not an output index.
    pub fn output_at(&self, i: usize) -> Result<Centroid, EvalError> {
        self.outputs[i].ok_or_else(|| EvalError::NoRuleFired {
            output: self.names[i].clone(),
        })
    }

    /// The value of the only (or first) output.
    ///
    /// # Errors
    /// [`EvalError::NoRuleFired`] if no rule concluding on it fired.
    pub fn first(&self) -> Result<Centroid, EvalError> {
        self.output_at(0)
    }

    /// Firing interval of every rule, in rule order (after the rule weight).
    pub fn firing(&self) -> &[Interval] {
        &self.firing
    }

    /// The aggregated output set of output `i`, if the scratch was created with
    /// [`Scratch::with_aggregated_sets`] (always present in
    /// [`System::evaluate_detailed`](crate::System::evaluate_detailed)).
    pub fn aggregated(&self, i: usize) -> Option<&AggregatedSet> {
        self.aggregated.get(i)
    }

    /// Output names, in output order.
    pub fn output_names(&self) -> &[String] {
        &self.names
    }
}

/// Reusable working memory for [`System::evaluate_into`](crate::System::evaluate_into):
/// once created, evaluation allocates nothing.
#[derive(Clone, Debug)]
pub struct Scratch {
    pub(super) mu: Vec<Interval>,
    pub(super) contrib: Vec<Contribution>,
    pub(super) cons_firing: Vec<Interval>,
    pub(super) xs: Vec<f64>,
    pub(super) lower: Vec<f64>,
    pub(super) upper: Vec<f64>,
    pub(super) bp: Vec<f64>,
    pub(super) bp2: Vec<f64>,
    pub(super) segments: Vec<Segment>,
    pub(super) ends: Vec<(f64, f64)>,
    pub(super) prefix: Vec<f64>,
    pub(super) keep_aggregated: bool,
    pub(super) eval: Evaluation,
}

impl Scratch {
    /// Also fill the aggregated output sets (sampled on the output grid) at each evaluation.
    pub fn with_aggregated_sets(mut self, keep: bool) -> Self {
        self.keep_aggregated = keep;
        if keep {
            let n = self.xs.len();
            for a in &mut self.eval.aggregated {
                a.x.resize(n, 0.0);
                a.lower.resize(n, 0.0);
                a.upper.resize(n, 0.0);
            }
        }
        self
    }

    /// The last evaluation's result.
    pub fn evaluation(&self) -> &Evaluation {
        &self.eval
    }
}

/// One consequent's firing interval, as aggregation adds it to its output.
#[derive(Clone, Copy, Debug)]
pub(super) struct Contribution {
    pub(super) cons: u32,
    pub(super) firing: Interval,
}
