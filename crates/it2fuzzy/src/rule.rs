//! Rules as written (by variable and set names), resolved to indices when the system is
//! built.

#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// How a rule's antecedent terms combine.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Connective {
    /// Conjunction (the t-norm, or the weighted sum of eq 6.4): intersection rule
    /// configuration (IRC).
    #[default]
    And,
    /// Disjunction (the s-norm).
    Or,
}

/// One antecedent term: `input is set`, or `input is not set`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Term {
    /// The input variable's name.
    pub variable: String,
    /// The set's name.
    pub set: String,
    /// True for "not set" (membership 1 - mu; the interval [1 - upper, 1 - lower]).
    pub negated: bool,
}

impl Term {
    /// Parses `"close"` or `"not close"` for `variable`.
    pub fn parse(variable: impl Into<String>, text: &str) -> Term {
        let t = text.trim();
        let (negated, set) = match t.strip_prefix("not ") {
            Some(rest) => (true, rest.trim()),
            None => (false, t),
        };
        Term {
            variable: variable.into(),
            set: set.to_string(),
            negated,
        }
    }

    /// The set as written in a file: `"close"` or `"not close"`.
    pub fn set_text(&self) -> String {
        if self.negated {
            format!("not {}", self.set)
        } else {
            self.set.clone()
        }
    }
}

/// A rule by names: `if <terms joined by connective> then <output is set, ...>` with a weight.
///
/// Single-antecedent rules combined by the (max) aggregation are the union rule
/// configuration (URC) of Combs and Andrews (eqs 6.6-6.8); see [`Rule::union_of`].
///
/// ```
/// use it2fuzzy::Rule;
/// let r = Rule::when([("distance", "short"), ("cpa", "not close")])
///     .then([("score", "good")])
///     .with_weight(0.8);
/// assert!(r.antecedents[1].negated);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Rule {
    /// Antecedent terms; inputs left out are "any".
    pub antecedents: Vec<Term>,
    /// Consequents `(output, set)`.
    pub consequents: Vec<(String, String)>,
    /// How the antecedent terms combine. Default [`Connective::And`].
    pub connective: Connective,
    /// Rule weight in [0, 1], multiplying the firing interval. Default 1.
    pub weight: f64,
}

impl Rule {
    /// A conjunctive rule from `(input, set)` pairs; a set may be written `"not close"`.
    pub fn when<I, A, B>(terms: I) -> Rule
    where
        I: IntoIterator<Item = (A, B)>,
        A: Into<String>,
        B: AsRef<str>,
    {
        Rule {
            antecedents: terms
                .into_iter()
                .map(|(v, s)| Term::parse(v, s.as_ref()))
                .collect(),
            consequents: Vec::new(),
            connective: Connective::And,
            weight: 1.0,
        }
    }

    /// A disjunctive rule from `(input, set)` pairs.
    pub fn when_any<I, A, B>(terms: I) -> Rule
    where
        I: IntoIterator<Item = (A, B)>,
        A: Into<String>,
        B: AsRef<str>,
    {
        Rule {
            connective: Connective::Or,
            ..Rule::when(terms)
        }
    }

    /// Sets the consequents from `(output, set)` pairs.
    pub fn then<I, A, B>(mut self, consequents: I) -> Rule
    where
        I: IntoIterator<Item = (A, B)>,
        A: Into<String>,
        B: Into<String>,
    {
        self.consequents = consequents
            .into_iter()
            .map(|(o, s)| (o.into(), s.into()))
            .collect();
        self
    }

    /// Sets the weight.
    pub fn with_weight(mut self, weight: f64) -> Rule {
        self.weight = weight;
        self
    }

    /// The union rule configuration: one single-antecedent rule per `(input, set, output
    /// set)` triple, all concluding on `output`.
    pub fn union_of<'a>(
        output: &str,
        table: impl IntoIterator<Item = (&'a str, &'a str, &'a str)>,
    ) -> Vec<Rule> {
        table
            .into_iter()
            .map(|(input, set, out_set)| Rule::when([(input, set)]).then([(output, out_set)]))
            .collect()
    }
}
