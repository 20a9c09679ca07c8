//! Operators and inference options.

#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// T-norm used for AND between antecedents (and between lower/upper memberships).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum TNorm {
    /// min(a, b) (MATLAB's default, Table 6.5).
    #[default]
    Min,
    /// a * b.
    Product,
}

/// S-norm used for OR between antecedents of disjunctive rules.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum SNorm {
    /// max(a, b).
    #[default]
    Max,
    /// a + b - a b.
    ProbabilisticSum,
}

/// How a rule's firing strength shapes its consequent set.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Implication {
    /// Clip: min(f, mu(y)) (Mamdani).
    #[default]
    Min,
    /// Scale: f * mu(y) (Larsen).
    Product,
}

/// How the rules' output sets are combined.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Aggregation {
    /// Pointwise max (union).
    #[default]
    Max,
    /// Pointwise min(1, a + b).
    BoundedSum,
}

/// Type reducer: turns the aggregated IT2 output set into the interval [cL, cR].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum TypeReduction {
    /// Karnik-Mendel iterative algorithm (Karnik & Mendel 2001) on the output grid.
    #[default]
    Km,
    /// Enhanced Karnik-Mendel (Wu & Mendel 2009): better start and incremental sums.
    Ekm,
    /// Enhanced iterative algorithm with stop condition (Wu & Nie 2011).
    Eiasc,
    /// Nie-Tan closed form (Nie & Tan 2008): the centroid of (lower + upper) / 2. Gives only
    /// a crisp value: the result's lower and upper equal it.
    NieTan,
    /// Exact continuous centroid with no discretisation: the aggregated sets of
    /// piecewise-linear consequents are piecewise linear, and cL, cR are roots of a cubic
    /// between breakpoints. Needs piecewise-linear output sets; ignores `points` (except for
    /// the sampled aggregated sets returned for plotting).
    Exact,
}

/// How inputs combine into a rule's antecedent strength.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum Antecedent {
    /// The t-norm of the terms' memberships.
    #[default]
    TNorm,
    /// Eq 6.4: a = sum w_i mu_i over the rule's inputs, applied to the lower and upper
    /// memberships separately. Each input then has a `weight`; the weights sum to 1 (eq 6.3).
    /// A rule over a subset of inputs renormalises the weights of the inputs it names.
    /// Disjunctive rules still use the s-norm.
    WeightedSum,
}

/// Where the output grid for the discrete reducers lies.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(rename_all = "kebab-case")
)]
pub enum OutputGrid {
    /// The whole output domain sampled at `points` points (MATLAB's convention).
    #[default]
    Domain,
    /// The union of the supports of the fired consequents (upper MFs) sampled at `points`
    /// points, as Juzzy does. Slower: the consequents are sampled at every evaluation.
    FiredSupport,
}

/// Inference options; the TOML `[options]` table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(default, deny_unknown_fields)
)]
pub struct Options {
    /// AND operator. Default [`TNorm::Min`].
    pub t_norm: TNorm,
    /// OR operator. Default [`SNorm::Max`].
    pub s_norm: SNorm,
    /// Implication. Default [`Implication::Min`].
    pub implication: Implication,
    /// Aggregation. Default [`Aggregation::Max`].
    pub aggregation: Aggregation,
    /// Type reducer. Default [`TypeReduction::Km`].
    pub type_reduction: TypeReduction,
    /// Number of output grid points N for the discrete reducers. Default 101 (MATLAB's).
    pub points: usize,
    /// Antecedent combination. Default [`Antecedent::TNorm`].
    pub antecedent: Antecedent,
    /// Output grid convention. Default [`OutputGrid::Domain`].
    pub output_grid: OutputGrid,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            t_norm: TNorm::Min,
            s_norm: SNorm::Max,
            implication: Implication::Min,
            aggregation: Aggregation::Max,
            type_reduction: TypeReduction::Km,
            points: 101,
            antecedent: Antecedent::TNorm,
            output_grid: OutputGrid::Domain,
        }
    }
}

impl TNorm {
    /// Applies the t-norm.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            TNorm::Min => a.min(b),
            TNorm::Product => a * b,
        }
    }
}

impl SNorm {
    /// Applies the s-norm.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            SNorm::Max => a.max(b),
            SNorm::ProbabilisticSum => a + b - a * b,
        }
    }
}

impl Implication {
    /// Applies the implication to firing strength `f` and consequent membership `mu`.
    #[inline]
    pub fn apply(self, f: f64, mu: f64) -> f64 {
        match self {
            Implication::Min => f.min(mu),
            Implication::Product => f * mu,
        }
    }
}

impl Aggregation {
    /// Combines two output memberships.
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Aggregation::Max => a.max(b),
            Aggregation::BoundedSum => (a + b).min(1.0),
        }
    }
}
