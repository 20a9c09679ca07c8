//! Pass or fail: a test's requirements checked on a run's report (issue 16).
//!
//! A [`Requirement`] bounds one score from below: the mission's, a task's or an
//! objective's, on the crisp value or the interval's lower bound, for every autonomy or some.
//! [`check`] applies each requirement to every run it names and returns one [`Check`] per
//! requirement and run; [`junit`] writes the checks as JUnit XML, one test case each.
//!
//! Requirements come from a scenario's `[[requirements]]` (checked with the scenario, see
//! [`crate::scenario`], and on its runs by [`crate::report::check_run_set`]) or from a file
//! of their own ([`parse_requirements`], the file `perform-cli verify` reads). Both use the same keys:
//!
//! ```toml
//! [[requirements]]
//! name = "safe transit"      # optional; default "ITEM ON >= MIN"
//! item = "transit"           # "mission", or a task or objective name
//! min = 7.0                  # the least score accepted, on [0, 10]
//! on = "lower"               # crisp (default) | lower: the interval's lower bound
//! autonomy = ["PFM/A*"]      # optional: the autonomies it applies to (default: every one)
//! ```
//!
//! A run that failed (no path, say) fails every requirement that applies to it; so does an
//! item the run did not score.
//!
//! ```
//! use perform::requirements::{Requirement, On, check};
//! let report: serde_json::Value = serde_json::from_str(r#"{ "runs": [
//!   { "instance": 0, "autonomy": "A", "status": "ok",
//!     "tasks": [], "objectives": [], "mission": { "lower": 6.5, "upper": 7.5, "crisp": 7.0 } }
//! ] }"#).unwrap();
//! let req = Requirement::new(None, "mission".into(), 7.0, On::Lower, None)?;
//! let checks = check(report["runs"].as_array().unwrap(), &[req], &["mission".to_string()])?;
//! assert_eq!(checks.len(), 1);
//! assert!(!checks[0].passed()); // the lower bound 6.5 is below 7
//! # Ok::<(), perform::requirements::RequirementError>(())
//! ```

use serde::Deserialize;
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What went wrong reading or applying requirements.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RequirementError {
    /// The requirements file is not valid TOML or has an unknown or mistyped key: fix it at
    /// the line and column given.
    #[error("{}:{line}:{column}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the parser said.
        message: String,
    },
    /// The file lists no requirement: add a `[[requirements]]` table.
    #[error("{}: no [[requirements]]", path.display())]
    Empty {
        /// The file.
        path: PathBuf,
    },
    /// A minimum outside the score range [0, 10] (or not a number): give one on [0, 10].
    #[error("requirement {item:?}: min {min} is not a score on [0, 10]")]
    InvalidMin {
        /// The item the requirement bounds.
        item: String,
        /// The value given.
        min: f64,
    },
    /// The requirement names an item the report does not score: use one of `known`.
    #[error(
        "requirement on {item:?}: the report has no such item; its items are {}",
        quoted(known)
    )]
    UnknownItem {
        /// The item named.
        item: String,
        /// The items the report has, sorted.
        known: Vec<String>,
    },
    /// No run of the autonomies the requirement names is in the report: check the names.
    #[error("requirement {name:?}: no run of the autonomies {autonomies:?} in the report")]
    NoRun {
        /// The requirement's name.
        name: String,
        /// The autonomies it names.
        autonomies: Vec<String>,
    },
    /// The run set could not be turned into a report (a value that is not finite).
    #[error("the run cannot be written as a report")]
    Report(#[source] serde_json::Error),
}

fn quoted(names: &[String]) -> String {
    names
        .iter()
        .map(|n| format!("{n:?}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Which number of a score a requirement bounds.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum On {
    /// The crisp score y = (cL + cR) / 2. The default.
    #[default]
    Crisp,
    /// The lower bound cL of the score interval.
    Lower,
}

impl On {
    /// The key of this number in a report's score object: `"crisp"` or `"lower"`.
    pub fn key(self) -> &'static str {
        match self {
            On::Crisp => "crisp",
            On::Lower => "lower",
        }
    }
}

/// One requirement: `item`'s score `on` at least `min`, for the autonomies named (all when
/// `None`).
#[derive(Clone, Debug, PartialEq)]
pub struct Requirement {
    /// The name shown and used as the JUnit test name; by default `"ITEM ON >= MIN"`.
    pub name: String,
    /// `"mission"`, or a task or objective name.
    pub item: String,
    /// The least score accepted, on [0, 10].
    pub min: f64,
    /// The number bounded: crisp (default) or the lower bound.
    pub on: On,
    /// The autonomies it applies to; `None`: every one.
    pub autonomy: Option<Vec<String>>,
}

impl Requirement {
    /// A requirement, its default name resolved.
    ///
    /// # Errors
    /// [`RequirementError::InvalidMin`] if `min` is not a finite score on [0, 10].
    pub fn new(
        name: Option<String>,
        item: String,
        min: f64,
        on: On,
        autonomy: Option<Vec<String>>,
    ) -> Result<Requirement, RequirementError> {
        if !(min.is_finite() && (0.0..=10.0).contains(&min)) {
            return Err(RequirementError::InvalidMin { item, min });
        }
        let name = name.unwrap_or_else(|| format!("{item} {} >= {min}", on.key()));
        Ok(Requirement {
            name,
            item,
            min,
            on,
            autonomy,
        })
    }

    /// Whether the requirement applies to runs of `autonomy`.
    pub fn applies_to(&self, autonomy: &str) -> bool {
        self.autonomy
            .as_ref()
            .is_none_or(|l| l.iter().any(|x| x == autonomy))
    }
}

/// One requirement as a file gives it, before its default name is resolved.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRequirement {
    name: Option<String>,
    item: String,
    min: f64,
    #[serde(default)]
    on: On,
    autonomy: Option<Vec<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RequirementsFile {
    requirements: Vec<RawRequirement>,
}

/// The requirements of a requirements file's `text` (`path` locates errors).
///
/// # Errors
/// [`RequirementError::Parse`] with line and column, [`RequirementError::Empty`],
/// [`RequirementError::InvalidMin`].
pub fn parse_requirements(text: &str, path: &Path) -> Result<Vec<Requirement>, RequirementError> {
    let file: RequirementsFile = toml::from_str(text).map_err(|e| {
        let at = e.span().map_or(0, |s| s.start).min(text.len());
        let before = text.get(..at).unwrap_or_default();
        RequirementError::Parse {
            path: path.to_path_buf(),
            line: before.matches('\n').count() + 1,
            column: before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1,
            message: e.message().trim_end().to_string(),
        }
    })?;
    if file.requirements.is_empty() {
        return Err(RequirementError::Empty {
            path: path.to_path_buf(),
        });
    }
    file.requirements
        .into_iter()
        .map(|r| Requirement::new(r.name, r.item, r.min, r.on, r.autonomy))
        .collect()
}

/// One requirement checked on one run.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// The requirement's name.
    pub requirement: String,
    /// The item bounded.
    pub item: String,
    /// The number bounded.
    pub on: On,
    /// The bound.
    pub min: f64,
    /// The run's autonomy.
    pub autonomy: String,
    /// The run's instance.
    pub instance: u64,
    /// The run's score, if it scored the item.
    pub value: Option<f64>,
    /// `None` when met; the reason otherwise.
    pub failure: Option<String>,
}

impl Check {
    /// Whether the requirement is met on this run.
    pub fn passed(&self) -> bool {
        self.failure.is_none()
    }

    /// What the run shows for the item: the score to two decimals, `"run failed"` or `"not
    /// scored"`.
    pub fn shown(&self) -> String {
        match (self.value, &self.failure) {
            (Some(v), _) => format!("{v:.2}"),
            (None, Some(f)) if f.starts_with("the run failed") => "run failed".to_string(),
            (None, _) => "not scored".to_string(),
        }
    }

    /// The check as one line: `PASS  NAME  AUTONOMY #I: ON VALUE (min MIN)`.
    pub fn line(&self) -> String {
        format!(
            "{}  {}  {} #{}: {} {} (min {})",
            if self.passed() { "PASS" } else { "FAIL" },
            self.requirement,
            self.autonomy,
            self.instance,
            self.on.key(),
            self.shown(),
            self.min
        )
    }
}

/// The names a report's run lets a requirement name: `"mission"`, its tasks, its objectives.
pub fn report_items(runs: &[Value]) -> Vec<String> {
    let mut out = vec!["mission".to_string()];
    for run in runs {
        for list in ["tasks", "objectives"] {
            for t in run[list].as_array().into_iter().flatten() {
                if let Some(n) = t["name"].as_str() {
                    out.push(n.to_string());
                }
            }
        }
    }
    out.sort();
    out.dedup();
    out
}

/// The score `item` of `run`, if the run scored it.
fn score<'a>(run: &'a Value, item: &str) -> Option<&'a Value> {
    if item == "mission" {
        return Some(&run["mission"]).filter(|v| v.is_object());
    }
    ["tasks", "objectives"]
        .iter()
        .flat_map(|list| run[*list].as_array().into_iter().flatten())
        .find(|t| t["name"].as_str() == Some(item))
        .map(|t| &t["score"])
        .filter(|v| v.is_object())
}

/// Every requirement checked on every run (a report's `runs`) it applies to, in
/// requirement order; `known` lists the items a requirement may name.
///
/// # Errors
/// [`RequirementError::UnknownItem`] for an item not in `known`;
/// [`RequirementError::NoRun`] for a requirement that applies to no run.
pub fn check(
    runs: &[Value],
    requirements: &[Requirement],
    known: &[String],
) -> Result<Vec<Check>, RequirementError> {
    let mut out = Vec::new();
    for r in requirements {
        if !known.contains(&r.item) {
            let mut names = known.to_vec();
            names.sort();
            names.dedup();
            return Err(RequirementError::UnknownItem {
                item: r.item.clone(),
                known: names,
            });
        }
        let mut matched = false;
        for run in runs {
            let autonomy = run["autonomy"].as_str().unwrap_or_default().to_string();
            if !r.applies_to(&autonomy) {
                continue;
            }
            matched = true;
            let value = score(run, &r.item).and_then(|s| s[r.on.key()].as_f64());
            let failure = match (run["status"].as_str(), value) {
                (Some("failed"), _) => Some(format!(
                    "the run failed: {}",
                    run["error"].as_str().unwrap_or("no reason given")
                )),
                (_, None) => Some(format!("the run did not score {:?}", r.item)),
                (_, Some(v)) if v < r.min => {
                    Some(format!("{} {} {v:.2} < {}", r.item, r.on.key(), r.min))
                }
                (_, Some(_)) => None,
            };
            out.push(Check {
                requirement: r.name.clone(),
                item: r.item.clone(),
                on: r.on,
                min: r.min,
                autonomy,
                instance: run["instance"].as_u64().unwrap_or(0),
                value: if run["status"].as_str() == Some("failed") {
                    None
                } else {
                    value
                },
                failure,
            });
        }
        if !matched {
            return Err(RequirementError::NoRun {
                name: r.name.clone(),
                autonomies: r.autonomy.clone().unwrap_or_default(),
            });
        }
    }
    Ok(out)
}

/// Text escaped for an XML attribute or element.
pub fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// The checks as JUnit XML: one suite (named `suite`, the scenario), one test case per
/// requirement and run, classed by autonomy; a case not met carries a `<failure>`.
pub fn junit(suite: &str, checks: &[Check]) -> String {
    let failures = checks.iter().filter(|c| !c.passed()).count();
    let mut t = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        t,
        "<testsuites name=\"perform\" tests=\"{}\" failures=\"{failures}\">",
        checks.len()
    );
    let _ = writeln!(
        t,
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failures}\" errors=\"0\">",
        xml_escape(suite),
        checks.len()
    );
    for c in checks {
        let case = format!(
            "    <testcase classname=\"{}\" name=\"{} (instance {})\"",
            xml_escape(&c.autonomy),
            xml_escape(&c.requirement),
            c.instance
        );
        match &c.failure {
            None => {
                let _ = writeln!(t, "{case}/>");
            }
            Some(why) => {
                let _ = writeln!(
                    t,
                    "{case}>\n      <failure message=\"{}\">{}</failure>\n    </testcase>",
                    xml_escape(why),
                    xml_escape(&c.line())
                );
            }
        }
    }
    t.push_str("  </testsuite>\n</testsuites>\n");
    t
}

/// `"N requirement check(s)"`, the plural right.
pub fn count_checks(n: usize) -> String {
    format!(
        "{n} {}",
        if n == 1 {
            "requirement check"
        } else {
            "requirement checks"
        }
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_name_and_the_range_of_min() {
        let r = Requirement::new(None, "transit".into(), 7.5, On::Lower, None).unwrap();
        assert_eq!(r.name, "transit lower >= 7.5");
        for bad in [-0.1, 10.5, f64::NAN, f64::INFINITY] {
            assert!(Requirement::new(None, "m".into(), bad, On::Crisp, None).is_err());
        }
        assert!(Requirement::new(None, "m".into(), 10.0, On::Crisp, None).is_ok());
    }

    #[test]
    fn junit_escapes_and_counts() {
        let c = |failure: Option<&str>| Check {
            requirement: "a<b".into(),
            item: "mission".into(),
            on: On::Crisp,
            min: 7.0,
            autonomy: "x&y".into(),
            instance: 2,
            value: Some(6.0),
            failure: failure.map(String::from),
        };
        let x = junit("s\"1", &[c(None), c(Some("low"))]);
        assert!(x.contains("<testsuite name=\"s&quot;1\" tests=\"2\" failures=\"1\""));
        assert!(x.contains("classname=\"x&amp;y\" name=\"a&lt;b (instance 2)\"/>"));
        assert!(x.contains("<failure message=\"low\">FAIL  a&lt;b  x&amp;y #2: crisp 6.00"));
    }
}
