//! Errors: [`Error`] for building and loading systems, [`EvalError`] for evaluating them.

use std::path::PathBuf;

/// Why a set, variable or system could not be built or loaded.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A membership function has bad parameters (wrong order, non-positive sigma, height
    /// outside (0, 1], ...). Fix the parameters named in `reason`.
    #[error("set {set:?}: {bound} membership function: {reason}")]
    InvalidMembership {
        /// The set's name.
        set: String,
        /// `"upper"`, `"lower"` or `"mf"`.
        bound: &'static str,
        /// What is wrong, quoting the bad value.
        reason: String,
    },
    /// The lower MF rises above the upper MF somewhere (usually the two are swapped).
    #[error("set {set:?}: lower membership {lower} is above upper membership {upper} at x = {x}")]
    LowerAboveUpper {
        /// The set's name.
        set: String,
        /// Where the bounds cross.
        x: f64,
        /// Lower MF value there.
        lower: f64,
        /// Upper MF value there.
        upper: f64,
    },
    /// A FOU builder cannot make the requested footprint.
    #[error("set {set:?}: {reason}")]
    InvalidFou {
        /// The set's name.
        set: String,
        /// What is wrong.
        reason: String,
    },
    /// A variable's domain is empty or not finite: give `[lo, hi]` with lo < hi.
    #[error("variable {variable:?}: domain [{lo}, {hi}] is empty or not finite; need lo < hi")]
    EmptyDomain {
        /// The variable's name.
        variable: String,
        /// Lower end given.
        lo: f64,
        /// Upper end given.
        hi: f64,
    },
    /// Two inputs, two outputs or two sets of one variable share a name.
    #[error("duplicate {kind} name {name:?}")]
    DuplicateName {
        /// `"input"`, `"output"`, `"variable"` or `"set"`.
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A variable has no sets.
    #[error("variable {variable:?} has no sets")]
    NoSets {
        /// The variable's name.
        variable: String,
    },
    /// The system has no inputs, no outputs or no rules.
    #[error("the system has no {what}")]
    Empty {
        /// `"inputs"`, `"outputs"` or `"rules"`.
        what: &'static str,
    },
    /// A rule names an input or output variable that does not exist.
    #[error("rule {rule}: unknown {kind} {name:?}; the {kind}s are {known}")]
    UnknownVariable {
        /// 1-based rule number.
        rule: usize,
        /// `"input"` or `"output"`.
        kind: &'static str,
        /// The name used.
        name: String,
        /// The variables that exist, quoted and comma separated.
        known: String,
    },
    /// A rule names a set that its variable does not have.
    #[error("rule {rule}: {variable:?} has no set {set:?}; its sets are {known}")]
    UnknownSet {
        /// 1-based rule number.
        rule: usize,
        /// The variable.
        variable: String,
        /// The set name used.
        set: String,
        /// The sets that exist, quoted and comma separated.
        known: String,
    },
    /// A rule has an empty `if` or `then` part.
    #[error("rule {rule}: empty {part} part")]
    EmptyRulePart {
        /// 1-based rule number.
        rule: usize,
        /// `"if"` or `"then"`.
        part: &'static str,
    },
    /// A rule names one variable twice in the same part.
    #[error("rule {rule}: variable {variable:?} appears twice")]
    RepeatedVariable {
        /// 1-based rule number.
        rule: usize,
        /// The repeated variable.
        variable: String,
    },
    /// A rule weight outside [0, 1].
    #[error("rule {rule}: weight must be in [0, 1], got {weight}")]
    InvalidRuleWeight {
        /// 1-based rule number.
        rule: usize,
        /// The weight given.
        weight: f64,
    },
    /// An input weight (weighted-sum antecedent, eq 6.4) is missing or outside [0, 1].
    #[error("input {variable:?}: weighted-sum antecedent needs a weight in [0, 1], got {weight:?}")]
    InvalidInputWeight {
        /// The input.
        variable: String,
        /// The weight given, if any.
        weight: Option<f64>,
    },
    /// The input weights of a weighted-sum antecedent do not sum to 1 (eq 6.3).
    #[error("input weights must sum to 1 (eq 6.3), got {sum}")]
    InputWeightsSum {
        /// The sum.
        sum: f64,
    },
    /// `points` (the output grid size) below 2 or above 1,000,000.
    #[error("points must be in 2..=1000000, got {points}")]
    InvalidPoints {
        /// The value given.
        points: usize,
    },
    /// The exact reducer needs piecewise-linear output sets.
    #[error(
        "type reduction \"exact\" needs piecewise-linear output sets, but {output:?}/{set:?} is {shape}; use km, ekm or eiasc"
    )]
    ExactNeedsPiecewiseLinear {
        /// The output variable.
        output: String,
        /// The offending set.
        set: String,
        /// Its shape.
        shape: &'static str,
    },
    /// A value in a file is not what the schema expects (wrong shape name, parameter count,
    /// missing key, ...).
    #[error("{message}")]
    Schema {
        /// What is wrong.
        message: String,
    },
    /// A parse or build error with its place in a file.
    #[error("{source_name}:{line}:{column}: {error}")]
    Located {
        /// The file name or other label given to the loader.
        source_name: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What went wrong there.
        error: Box<Error>,
    },
    /// The file could not be read or written.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// Serialising the system failed.
    #[error("cannot serialise system: {message}")]
    Serialize {
        /// What failed.
        message: String,
    },
}

impl Error {
    /// The error without its file location (see [`Error::Located`]).
    pub fn kind(&self) -> &Error {
        match self {
            Error::Located { error, .. } => error.kind(),
            other => other,
        }
    }
}

/// Why an evaluation produced no value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum EvalError {
    /// The input slice has the wrong length.
    #[error("expected {expected} inputs, got {got}")]
    InputCount {
        /// Number of inputs of the system.
        expected: usize,
        /// Number given.
        got: usize,
    },
    /// An input is NaN or infinite (finite values outside the domain saturate instead).
    #[error("input {input:?} must be finite, got {value}")]
    NonFiniteInput {
        /// The input's name.
        input: String,
        /// The value given.
        value: f64,
    },
    /// A named evaluation did not give a value for this input.
    #[error("missing input {name:?}")]
    MissingInput {
        /// The input's name.
        name: String,
    },
    /// A named evaluation gave a name that is not an input.
    #[error("unknown input {name:?}; the inputs are {known}")]
    UnknownInput {
        /// The name given.
        name: String,
        /// The inputs, quoted and comma separated.
        known: String,
    },
    /// An output was asked for by a name that does not exist.
    #[error("unknown output {name:?}; the outputs are {known}")]
    UnknownOutput {
        /// The name given.
        name: String,
        /// The outputs, quoted and comma separated.
        known: String,
    },
    /// No rule concluding on this output fired (every upper firing strength was zero), so
    /// it has no centroid. Widen the sets or add rules covering these inputs.
    #[error("no rule fired for output {output:?}")]
    NoRuleFired {
        /// The output's name.
        output: String,
    },
}

/// Formats names as `"a", "b", "c"`.
pub(crate) fn quoted_list<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    let v: Vec<String> = names.into_iter().map(|n| format!("{n:?}")).collect();
    if v.is_empty() {
        "(none)".to_string()
    } else {
        v.join(", ")
    }
}
