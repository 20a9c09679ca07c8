//! Linguistic variables: a name, a bounded domain and its sets.

use crate::error::Error;
use crate::set::It2Set;

/// A linguistic variable (input or output): a name, a domain `[lo, hi]` and its sets.
///
/// Crisp inputs outside the domain saturate to the nearest bound before fuzzification (the
/// dissertation's rule, section 7.1.1: "any test run value greater than the maximum will
/// automatically default to this saturated maximum value"). NaN or infinite inputs are an
/// error ([`EvalError::NonFiniteInput`](crate::EvalError::NonFiniteInput)).
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    name: String,
    lo: f64,
    hi: f64,
    weight: Option<f64>,
    sets: Vec<It2Set>,
}

impl Variable {
    /// A variable with no sets yet.
    ///
    /// # Errors
    /// [`Error::EmptyDomain`] unless `lo < hi`, both finite.
    pub fn new(name: impl Into<String>, lo: f64, hi: f64) -> Result<Self, Error> {
        let name = name.into();
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(Error::EmptyDomain {
                variable: name,
                lo,
                hi,
            });
        }
        Ok(Variable {
            name,
            lo,
            hi,
            weight: None,
            sets: Vec::new(),
        })
    }

    /// Adds a set.
    ///
    /// # Errors
    /// [`Error::DuplicateName`] if the variable already has a set of that name.
    pub fn with_set(mut self, set: It2Set) -> Result<Self, Error> {
        self.add_set(set)?;
        Ok(self)
    }

    /// Adds a set in place.
    ///
    /// # Errors
    /// [`Error::DuplicateName`] if the variable already has a set of that name.
    pub fn add_set(&mut self, set: It2Set) -> Result<(), Error> {
        if self.sets.iter().any(|s| s.name() == set.name()) {
            return Err(Error::DuplicateName {
                kind: "set",
                name: set.name().to_string(),
            });
        }
        self.sets.push(set);
        Ok(())
    }

    /// Sets the input weight used by the weighted-sum antecedent (eq 6.4).
    pub fn with_weight(mut self, weight: f64) -> Self {
        self.weight = Some(weight);
        self
    }

    /// The name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The domain `[lo, hi]`.
    pub fn domain(&self) -> [f64; 2] {
        [self.lo, self.hi]
    }
    /// The weight for the weighted-sum antecedent, if given.
    pub fn weight(&self) -> Option<f64> {
        self.weight
    }
    /// The sets, in definition order.
    pub fn sets(&self) -> &[It2Set] {
        &self.sets
    }
    /// The set called `name`.
    pub fn set(&self, name: &str) -> Option<&It2Set> {
        self.sets.iter().find(|s| s.name() == name)
    }
    /// Index of the set called `name`.
    pub fn set_index(&self, name: &str) -> Option<usize> {
        self.sets.iter().position(|s| s.name() == name)
    }
    /// `x` saturated into the domain.
    #[inline]
    pub fn saturate(&self, x: f64) -> f64 {
        x.clamp(self.lo, self.hi)
    }
    /// Samples every set on `n` points of the domain for plotting: `(x, [(name, lower,
    /// upper)])`.
    pub fn sample_sets(&self, n: usize) -> (Vec<f64>, Vec<SampledSet>) {
        let mut xs = Vec::new();
        let sets = self
            .sets
            .iter()
            .map(|s| {
                let (x, lower, upper) = s.sample(self.lo, self.hi, n);
                xs = x;
                SampledSet {
                    name: s.name().to_string(),
                    lower,
                    upper,
                }
            })
            .collect();
        if xs.is_empty() {
            xs = (0..n.max(2))
                .map(|i| crate::set::grid_point(self.lo, self.hi, n.max(2), i))
                .collect();
        }
        (xs, sets)
    }
}

/// One set sampled for plotting (see [`Variable::sample_sets`]).
#[derive(Clone, Debug, PartialEq)]
pub struct SampledSet {
    /// The set's name.
    pub name: String,
    /// Lower MF values at the sample points.
    pub lower: Vec<f64>,
    /// Upper MF values at the sample points.
    pub upper: Vec<f64>,
}
