//! The TOML/JSON schema of a system (feature `serde`) and the loaders.
//!
//! [`SystemConfig`] mirrors the file format key for key; [`System`] deserialises through it
//! (`#[serde(try_from)]`), so a `System` can sit inline in another TOML document:
//!
//! ```
//! #[derive(serde::Deserialize)]
//! struct Task { name: String, fis: it2fuzzy::System }
//! let task: Task = toml::from_str(r#"
//!     name = "station keeping"
//!     [fis]
//!     name = "sk"
//!     [[fis.inputs]]
//!     name = "offset"
//!     domain = [0.0, 20.0]
//!     sets = [ { name = "near", mf = { shape = "triangle", params = [0.0, 0.0, 20.0] } },
//!              { name = "far", mf = { shape = "triangle", params = [0.0, 20.0, 20.0] } } ]
//!     [[fis.outputs]]
//!     name = "score"
//!     domain = [0.0, 10.0]
//!     sets = [ { name = "poor", mf = { shape = "triangle", params = [0.0, 0.0, 10.0] } },
//!              { name = "good", mf = { shape = "triangle", params = [0.0, 10.0, 10.0] } } ]
//!     [[fis.rules]]
//!     if = { offset = "near" }
//!     then = { score = "good" }
//!     [[fis.rules]]
//!     if = { offset = "far" }
//!     then = { score = "poor" }
//! "#)?;
//! let y = task.fis.evaluate_named([("offset", 0.0)])?.output("score")?;
//! assert!(y.crisp > 6.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::Error;
use crate::mf::Mf;
use crate::ops::Options;
use crate::rule::{Connective, Rule, Term};
use crate::set::It2Set;
use crate::system::System;
use crate::variable::Variable;

/// A whole system as written in a file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemConfig {
    /// The system's name.
    pub name: String,
    /// Inference options (all optional).
    #[serde(default)]
    pub options: Options,
    /// Input variables (`[[inputs]]`).
    pub inputs: Vec<VariableConfig>,
    /// Output variables (`[[outputs]]`).
    pub outputs: Vec<VariableConfig>,
    /// Rules (`[[rules]]`).
    #[serde(default)]
    pub rules: Vec<RuleConfig>,
}

/// A variable as written in a file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariableConfig {
    /// Name.
    pub name: String,
    /// `[lo, hi]`.
    pub domain: [f64; 2],
    /// Weight for the weighted-sum antecedent (inputs only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weight: Option<f64>,
    /// Sets (`[[inputs.sets]]`).
    #[serde(default)]
    pub sets: Vec<SetConfig>,
}

/// A set as written in a file: `upper` and `lower`, or `mf` for a type-1 set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SetConfig {
    /// The linguistic term.
    pub name: String,
    /// Upper MF.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub upper: Option<MfConfig>,
    /// Lower MF.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lower: Option<MfConfig>,
    /// The MF of a type-1 set (instead of upper and lower).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mf: Option<MfConfig>,
}

/// A membership function as written in a file: `{ shape, params, height }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MfConfig {
    /// The shape.
    pub shape: Shape,
    /// Parameters: numbers, or `[[x, mu], ...]` for `piecewise`.
    pub params: Params,
    /// Peak value. Default 1.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub height: f64,
}

fn one() -> f64 {
    1.0
}
fn is_one(h: &f64) -> bool {
    *h == 1.0
}

/// MF shape names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Shape {
    /// `[a, b, c]`
    Triangle,
    /// `[a, b, c, d]`
    Trapezoid,
    /// `[mean, sigma]`
    Gaussian,
    /// `[m1, s1, m2, s2]`
    Gaussian2,
    /// `[a, b, c]`
    Bell,
    /// `[a, c]`
    Sigmoid,
    /// `[[x, mu], ...]`
    Piecewise,
    /// `[lo, hi]`
    Crisp,
}

/// MF parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Params {
    /// A flat list of numbers.
    Numbers(Vec<f64>),
    /// Breakpoints `[x, mu]`.
    Points(Vec<[f64; 2]>),
}

/// A rule as written in a file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuleConfig {
    /// Antecedent: input name -> set name (`"close"` or `"not close"`).
    #[serde(rename = "if")]
    pub antecedent: BTreeMap<String, String>,
    /// Consequent: output name -> set name.
    pub then: BTreeMap<String, String>,
    /// `"and"` (default) or `"or"`.
    #[serde(default, skip_serializing_if = "is_and")]
    pub connective: Connective,
    /// Rule weight in [0, 1]. Default 1.
    #[serde(default = "one", skip_serializing_if = "is_one")]
    pub weight: f64,
}

fn is_and(c: &Connective) -> bool {
    *c == Connective::And
}

/// A step in a path to a value of the document, for locating errors.
#[derive(Clone, Debug, PartialEq, Eq)]
enum Seg {
    Key(String),
    Index(usize),
}

fn key(k: &str) -> Seg {
    Seg::Key(k.to_string())
}

impl MfConfig {
    /// The membership function.
    ///
    /// # Errors
    /// [`Error::Schema`] for a wrong parameter count or kind.
    pub fn to_mf(&self) -> Result<Mf, String> {
        let h = self.height;
        let nums = |n: usize, names: &str| -> Result<&[f64], String> {
            match &self.params {
                Params::Numbers(v) if v.len() == n => Ok(v),
                Params::Numbers(v) => Err(format!(
                    "shape {:?} takes {n} params [{names}], got {}",
                    shape_str(self.shape),
                    v.len()
                )),
                Params::Points(_) => Err(format!(
                    "shape {:?} takes {n} numbers [{names}], got [x, mu] pairs",
                    shape_str(self.shape)
                )),
            }
        };
        Ok(match self.shape {
            Shape::Triangle => {
                let p = nums(3, "a, b, c")?;
                Mf::Triangle {
                    a: p[0],
                    b: p[1],
                    c: p[2],
                    height: h,
                }
            }
            Shape::Trapezoid => {
                let p = nums(4, "a, b, c, d")?;
                Mf::Trapezoid {
                    a: p[0],
                    b: p[1],
                    c: p[2],
                    d: p[3],
                    height: h,
                }
            }
            Shape::Gaussian => {
                let p = nums(2, "mean, sigma")?;
                Mf::Gaussian {
                    mean: p[0],
                    sigma: p[1],
                    height: h,
                }
            }
            Shape::Gaussian2 => {
                let p = nums(4, "m1, s1, m2, s2")?;
                Mf::Gaussian2 {
                    m1: p[0],
                    s1: p[1],
                    m2: p[2],
                    s2: p[3],
                    height: h,
                }
            }
            Shape::Bell => {
                let p = nums(3, "a, b, c")?;
                Mf::Bell {
                    a: p[0],
                    b: p[1],
                    c: p[2],
                    height: h,
                }
            }
            Shape::Sigmoid => {
                let p = nums(2, "a, c")?;
                Mf::Sigmoid {
                    a: p[0],
                    c: p[1],
                    height: h,
                }
            }
            Shape::Crisp => {
                let p = nums(2, "lo, hi")?;
                Mf::Crisp {
                    lo: p[0],
                    hi: p[1],
                    height: h,
                }
            }
            Shape::Piecewise => match &self.params {
                Params::Points(v) => {
                    let pts: Vec<(f64, f64)> = v.iter().map(|p| (p[0], p[1])).collect();
                    let mf = Mf::Piecewise { points: pts };
                    if h != 1.0 { mf.with_height(h) } else { mf }
                }
                Params::Numbers(v) if v.is_empty() => Mf::Piecewise { points: Vec::new() },
                Params::Numbers(_) => {
                    return Err("shape \"piecewise\" takes [[x, mu], ...] pairs".to_string());
                }
            },
        })
    }

    /// The file form of an MF.
    pub fn from_mf(mf: &Mf) -> MfConfig {
        let (shape, params, height) = match *mf {
            Mf::Triangle { a, b, c, height } => (Shape::Triangle, vec![a, b, c], height),
            Mf::Trapezoid { a, b, c, d, height } => (Shape::Trapezoid, vec![a, b, c, d], height),
            Mf::Gaussian {
                mean,
                sigma,
                height,
            } => (Shape::Gaussian, vec![mean, sigma], height),
            Mf::Gaussian2 {
                m1,
                s1,
                m2,
                s2,
                height,
            } => (Shape::Gaussian2, vec![m1, s1, m2, s2], height),
            Mf::Bell { a, b, c, height } => (Shape::Bell, vec![a, b, c], height),
            Mf::Sigmoid { a, c, height } => (Shape::Sigmoid, vec![a, c], height),
            Mf::Crisp { lo, hi, height } => (Shape::Crisp, vec![lo, hi], height),
            Mf::Piecewise { ref points } => {
                return MfConfig {
                    shape: Shape::Piecewise,
                    params: Params::Points(points.iter().map(|p| [p.0, p.1]).collect()),
                    height: 1.0,
                };
            }
        };
        MfConfig {
            shape,
            params: Params::Numbers(params),
            height,
        }
    }
}

fn shape_str(s: Shape) -> &'static str {
    match s {
        Shape::Triangle => "triangle",
        Shape::Trapezoid => "trapezoid",
        Shape::Gaussian => "gaussian",
        Shape::Gaussian2 => "gaussian2",
        Shape::Bell => "bell",
        Shape::Sigmoid => "sigmoid",
        Shape::Piecewise => "piecewise",
        Shape::Crisp => "crisp",
    }
}

impl SystemConfig {
    /// Builds the system.
    ///
    /// # Errors
    /// Any build error (see [`Error`]).
    pub fn build(&self) -> Result<System, Error> {
        self.build_located().map_err(|(e, _)| e)
    }

    /// Builds the system; on error also returns the path of the offending value.
    fn build_located(&self) -> Result<System, (Error, Vec<Seg>)> {
        let mut inputs = Vec::new();
        for (i, v) in self.inputs.iter().enumerate() {
            inputs.push(variable(v, "inputs", i)?);
        }
        let mut outputs = Vec::new();
        for (i, v) in self.outputs.iter().enumerate() {
            outputs.push(variable(v, "outputs", i)?);
        }
        let rules: Vec<Rule> = self
            .rules
            .iter()
            .map(|r| Rule {
                antecedents: r
                    .antecedent
                    .iter()
                    .map(|(k, v)| Term::parse(k.clone(), v))
                    .collect(),
                consequents: r.then.iter().map(|(k, v)| (k.clone(), v.clone())).collect(),
                connective: r.connective,
                weight: r.weight,
            })
            .collect();
        let mut b = System::builder(self.name.clone()).options(self.options);
        for v in inputs {
            b = b.input(v);
        }
        for v in outputs {
            b = b.output(v);
        }
        b.rules(rules).build().map_err(|e| {
            let path = self.locate(&e);
            (e, path)
        })
    }

    /// Path in the document of the value a build error is about.
    fn locate(&self, e: &Error) -> Vec<Seg> {
        let var_path = |name: &str| -> Vec<Seg> {
            if let Some(i) = self.inputs.iter().position(|v| v.name == name) {
                vec![key("inputs"), Seg::Index(i)]
            } else if let Some(i) = self.outputs.iter().position(|v| v.name == name) {
                vec![key("outputs"), Seg::Index(i)]
            } else {
                Vec::new()
            }
        };
        match e {
            Error::UnknownVariable {
                rule, kind, name, ..
            } => {
                let part = if *kind == "input" { "if" } else { "then" };
                vec![key("rules"), Seg::Index(rule - 1), key(part), key(name)]
            }
            Error::UnknownSet { rule, variable, .. }
            | Error::RepeatedVariable { rule, variable } => {
                let r = &self.rules[rule - 1];
                let part = if r.antecedent.contains_key(variable) {
                    "if"
                } else {
                    "then"
                };
                vec![key("rules"), Seg::Index(rule - 1), key(part), key(variable)]
            }
            Error::EmptyRulePart { rule, part } => {
                vec![key("rules"), Seg::Index(rule - 1), key(part)]
            }
            Error::InvalidRuleWeight { rule, .. } => {
                vec![key("rules"), Seg::Index(rule - 1), key("weight")]
            }
            Error::InvalidPoints { .. } => vec![key("options"), key("points")],
            Error::InputWeightsSum { .. } => vec![key("options"), key("antecedent")],
            Error::InvalidInputWeight { variable, .. } => {
                let mut p = var_path(variable);
                p.push(key("weight"));
                p
            }
            Error::DuplicateName {
                kind: "input" | "output",
                name,
            } => {
                let all: Vec<(&str, usize)> = self
                    .inputs
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (v.name.as_str(), i))
                    .filter(|(n, _)| n == name)
                    .map(|(_, i)| ("inputs", i))
                    .chain(
                        self.outputs
                            .iter()
                            .enumerate()
                            .filter(|(_, v)| &v.name == name)
                            .map(|(i, _)| ("outputs", i)),
                    )
                    .collect();
                all.last()
                    .map_or_else(Vec::new, |&(k, i)| vec![key(k), Seg::Index(i), key("name")])
            }
            Error::NoSets { variable } => var_path(variable),
            Error::ExactNeedsPiecewiseLinear { output, set, .. } => {
                let mut p = var_path(output);
                if let Some(j) = self
                    .outputs
                    .iter()
                    .find(|v| &v.name == output)
                    .and_then(|o| o.sets.iter().position(|s| &s.name == set))
                {
                    p.extend([key("sets"), Seg::Index(j)]);
                }
                p
            }
            Error::Empty { what } => vec![key(what)],
            _ => Vec::new(),
        }
    }

    /// The file form of a system.
    pub fn from_system(s: &System) -> SystemConfig {
        let var = |v: &Variable| VariableConfig {
            name: v.name().to_string(),
            domain: v.domain(),
            weight: v.weight(),
            sets: v
                .sets()
                .iter()
                .map(|s| {
                    if s.is_type1() {
                        SetConfig {
                            name: s.name().to_string(),
                            upper: None,
                            lower: None,
                            mf: Some(MfConfig::from_mf(s.upper())),
                        }
                    } else {
                        SetConfig {
                            name: s.name().to_string(),
                            upper: Some(MfConfig::from_mf(s.upper())),
                            lower: Some(MfConfig::from_mf(s.lower())),
                            mf: None,
                        }
                    }
                })
                .collect(),
        };
        SystemConfig {
            name: s.name().to_string(),
            options: *s.options(),
            inputs: s.inputs().iter().map(var).collect(),
            outputs: s.outputs().iter().map(var).collect(),
            rules: s
                .rules()
                .iter()
                .map(|r| RuleConfig {
                    antecedent: r
                        .antecedents
                        .iter()
                        .map(|t| (t.variable.clone(), t.set_text()))
                        .collect(),
                    then: r.consequents.iter().cloned().collect(),
                    connective: r.connective,
                    weight: r.weight,
                })
                .collect(),
        }
    }
}

fn variable(v: &VariableConfig, kind: &str, i: usize) -> Result<Variable, (Error, Vec<Seg>)> {
    let at = |extra: Vec<Seg>| {
        let mut p = vec![key(kind), Seg::Index(i)];
        p.extend(extra);
        p
    };
    let mut var = Variable::new(v.name.clone(), v.domain[0], v.domain[1])
        .map_err(|e| (e, at(vec![key("domain")])))?;
    if let Some(w) = v.weight {
        var = var.with_weight(w);
    }
    for (j, s) in v.sets.iter().enumerate() {
        let here = |extra: &str| at(vec![key("sets"), Seg::Index(j), key(extra)]);
        let mf = |m: &MfConfig, field: &'static str| {
            m.to_mf().map_err(|reason| {
                (
                    Error::InvalidMembership {
                        set: s.name.clone(),
                        bound: field,
                        reason,
                    },
                    here(field),
                )
            })
        };
        let set = match (&s.upper, &s.lower, &s.mf) {
            (Some(u), Some(l), None) => {
                It2Set::new(s.name.clone(), mf(u, "upper")?, mf(l, "lower")?).map_err(|e| {
                    let field = match &e {
                        Error::InvalidMembership { bound, .. } => *bound,
                        _ => "lower",
                    };
                    (e, here(field))
                })?
            }
            (None, None, Some(m)) => {
                It2Set::type1(s.name.clone(), mf(m, "mf")?).map_err(|e| (e, here("mf")))?
            }
            _ => {
                return Err((
                    Error::Schema {
                        message: format!(
                            "set {:?} needs either `upper` and `lower`, or `mf` alone",
                            s.name
                        ),
                    },
                    at(vec![key("sets"), Seg::Index(j)]),
                ));
            }
        };
        var.add_set(set).map_err(|e| (e, here("name")))?;
    }
    Ok(var)
}

impl TryFrom<SystemConfig> for System {
    type Error = Error;
    fn try_from(c: SystemConfig) -> Result<Self, Error> {
        c.build()
    }
}

impl From<&System> for SystemConfig {
    fn from(s: &System) -> Self {
        SystemConfig::from_system(s)
    }
}

impl Serialize for System {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        SystemConfig::from_system(self).serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for System {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let c = SystemConfig::deserialize(deserializer)?;
        c.build().map_err(serde::de::Error::custom)
    }
}

/// 1-based (line, column) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before.chars().count(), |p| before[p + 1..].chars().count())
        + 1;
    (line, col)
}

/// Byte span of the value at `path` in a TOML document (the deepest part of the path that
/// exists).
fn toml_span(text: &str, path: &[Seg]) -> Option<std::ops::Range<usize>> {
    let root = toml::de::DeTable::parse(text).ok()?;
    let mut span = root.span();
    let root = toml::de::DeValue::Table(root.into_inner());
    let mut cur = &root;
    for seg in path {
        let next = match seg {
            Seg::Key(k) => cur.get(k.as_str()),
            Seg::Index(i) => cur.get(*i),
        };
        match next {
            Some(v) => {
                span = v.span();
                cur = v.get_ref();
            }
            None => break,
        }
    }
    Some(span)
}

impl System {
    /// Loads a system from TOML text; `source_name` (usually the file name) labels errors.
    ///
    /// # Errors
    /// [`Error::Located`] with the line and column of a syntax error, a schema mismatch, or
    /// the offending set or rule (e.g. a rule naming a missing set lists the sets that
    /// exist).
    ///
    /// ```
    /// let text = "name = \"x\"\noutputs = []\n[[inputs]]\nname = \"a\"\ndomain = [1.0, 0.0]\n";
    /// let err = it2fuzzy::System::from_toml_str(text, "x.toml").unwrap_err();
    /// assert!(err.to_string().starts_with("x.toml:5:10: variable \"a\": domain"), "{err}");
    /// ```
    pub fn from_toml_str(text: &str, source_name: &str) -> Result<System, Error> {
        let located = |span: Option<std::ops::Range<usize>>, error: Error| {
            let (line, column) = line_col(text, span.map_or(0, |s| s.start));
            Error::Located {
                source_name: source_name.to_string(),
                line,
                column,
                error: Box::new(error),
            }
        };
        let config: SystemConfig = toml::from_str(text).map_err(|e| {
            located(
                e.span(),
                Error::Schema {
                    message: e.message().trim_end().to_string(),
                },
            )
        })?;
        config
            .build_located()
            .map_err(|(e, path)| located(toml_span(text, &path), e))
    }

    /// Loads a system from JSON text (same schema). Syntax and schema errors carry line and
    /// column; build errors name the set or rule.
    ///
    /// # Errors
    /// As [`System::from_toml_str`].
    pub fn from_json_str(text: &str, source_name: &str) -> Result<System, Error> {
        let config: SystemConfig = serde_json::from_str(text).map_err(|e| Error::Located {
            source_name: source_name.to_string(),
            line: e.line(),
            column: e.column(),
            error: Box::new(Error::Schema {
                message: strip_json_position(&e.to_string()),
            }),
        })?;
        config.build_located().map_err(|(e, _)| e)
    }

    /// Loads a system from a `.toml` or `.json` file (by extension; TOML otherwise).
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read, else as [`System::from_toml_str`].
    pub fn from_path(path: impl AsRef<Path>) -> Result<System, Error> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let name = path.display().to_string();
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        {
            System::from_json_str(&text, &name)
        } else {
            System::from_toml_str(&text, &name)
        }
    }

    /// The system as TOML in the file schema.
    ///
    /// # Errors
    /// [`Error::Serialize`] (not expected for valid systems).
    pub fn to_toml_string(&self) -> Result<String, Error> {
        toml::to_string(&SystemConfig::from_system(self)).map_err(|e| Error::Serialize {
            message: e.to_string(),
        })
    }

    /// The system as pretty JSON in the file schema.
    ///
    /// # Errors
    /// [`Error::Serialize`] (not expected for valid systems).
    pub fn to_json_string(&self) -> Result<String, Error> {
        serde_json::to_string_pretty(&SystemConfig::from_system(self)).map_err(|e| {
            Error::Serialize {
                message: e.to_string(),
            }
        })
    }
}

fn strip_json_position(s: &str) -> String {
    match s.rfind(" at line ") {
        Some(i) => s[..i].to_string(),
        None => s.to_string(),
    }
}
