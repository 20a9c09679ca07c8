//! Checking a sweep against its scenario: parameter names, whole-number parameters and
//! autonomy names.

use super::types::{DimensionSite, Place, Sampler, SweepFile, Sweepable, Values, sampler_name};
use super::values::levels;
use crate::SweepError;
use crate::error::SpecProblem;
use perform::names::edit_distance;
use std::path::Path;

impl SweepFile {
    /// Checks the sweep against its scenario: every parameter name must be one of
    /// `sweepable` (exactly), an [`Sweepable::integer`] parameter must get whole numbers only
    /// (a list of whole numbers, or a grid range whose every step is whole), and every
    /// `autonomies` entry must be one of `autonomies`, the scenario's autonomies.
    ///
    /// # Errors
    /// [`SweepError::Spec`] for `path` listing every problem, located at the parameter's
    /// name, value or list entry, or at the autonomy's name, in file order. An unknown
    /// name's message lists the known ones and suggests the closest when it is close.
    ///
    /// ```
    /// use sweep::spec::{read_sweep, Sweepable};
    /// use std::path::Path;
    ///
    /// let path = Path::new("harbour.toml");
    /// let text = "[sweep.parameters]\n\"vehicle.strat.y\" = [4.0, 6.0]\n";
    /// let file = read_sweep(text, path)?.unwrap();
    /// let start_y = Sweepable { name: "vehicle.start.y".into(), nominal: 5.0, range: None, integer: false };
    /// let Err(sweep::SweepError::Spec { problems, .. }) = file.check(path, &[start_y], &[]) else {
    ///     panic!()
    /// };
    /// assert_eq!((problems[0].line, problems[0].column), (2, 1));
    /// assert!(problems[0].message.contains("did you mean \"vehicle.start.y\"?"));
    /// # Ok::<(), sweep::SweepError>(())
    /// ```
    pub fn check(
        &self,
        path: &Path,
        sweepable: &[Sweepable],
        autonomies: &[String],
    ) -> Result<(), SweepError> {
        let mut problems = Vec::new();
        let mut at = |place: Place, message: String| {
            problems.push(SpecProblem {
                line: place.0,
                column: place.1,
                message,
            });
        };
        for (i, dimension) in self.spec.dimensions.iter().enumerate() {
            let site = self.sites.get(i).cloned().unwrap_or(DimensionSite {
                name: (1, 1),
                value: (1, 1),
                items: Vec::new(),
            });
            let name = &dimension.name;
            let Some(parameter) = sweepable.iter().find(|p| &p.name == name) else {
                let names: Vec<&str> = sweepable.iter().map(|p| p.name.as_str()).collect();
                at(
                    site.name,
                    unknown_name("parameter", name, &names, "sweepable parameters"),
                );
                continue;
            };
            let item = |k: usize| site.items.get(k).copied().unwrap_or(site.value);
            if parameter.integer {
                match &dimension.values {
                    Values::List(values) => {
                        for (k, v) in values.iter().enumerate() {
                            if v.fract() != 0.0 {
                                at(item(k), format!("{name:?} takes whole numbers, got {v}"));
                            }
                        }
                    }
                    Values::Range { min, max, steps } if self.spec.sampler == Sampler::Grid => {
                        let levels = levels(&dimension.values).unwrap_or_default();
                        if let Some(v) = levels.iter().find(|v| v.fract() != 0.0) {
                            at(
                                site.value,
                                format!(
                                    "{name:?} takes whole numbers, but range [{min}, {max}] with \
                                     {steps} steps gives {v}"
                                ),
                            );
                        }
                    }
                    Values::Range { .. } => at(
                        site.value,
                        format!(
                            "{name:?} takes whole numbers, but {} samples a range continuously; \
                             use a list of values",
                            sampler_name(self.spec.sampler)
                        ),
                    ),
                    Values::Uniform { .. } | Values::Normal { .. } => at(
                        site.value,
                        format!(
                            "{name:?} takes whole numbers; uniform and normal give fractional \
                             values, use a list of values or a range with steps"
                        ),
                    ),
                }
            }
        }
        if let Some(chosen) = &self.spec.autonomies {
            let names: Vec<&str> = autonomies.iter().map(String::as_str).collect();
            for (i, name) in chosen.iter().enumerate() {
                if !autonomies.contains(name) {
                    let place = self.autonomy_sites.get(i).copied().unwrap_or((1, 1));
                    at(
                        place,
                        unknown_name("autonomy", name, &names, "the scenario's autonomies"),
                    );
                }
            }
        }
        if problems.is_empty() {
            Ok(())
        } else {
            problems.sort_by_key(|p| (p.line, p.column));
            Err(SweepError::Spec {
                path: path.to_path_buf(),
                problems,
            })
        }
    }
}

/// `unknown {what} "name"; {known_label}: a, b, c`, with `did you mean` when one is close.
fn unknown_name(what: &str, name: &str, known: &[&str], known_label: &str) -> String {
    let list = if known.is_empty() {
        "none".to_string()
    } else {
        known.join(", ")
    };
    match closest(name, known) {
        Some(close) => {
            format!("unknown {what} {name:?} (did you mean {close:?}?); {known_label}: {list}")
        }
        None => format!("unknown {what} {name:?}; {known_label}: {list}"),
    }
}

/// The candidate nearest to `name` in edit distance (optimal string alignment: insertions,
/// deletions, substitutions and adjacent transpositions), if it is within a fifth of the
/// name's length (at least 1); ties go to the first.
fn closest<'c>(name: &str, candidates: &[&'c str]) -> Option<&'c str> {
    let limit = (name.chars().count() / 5).max(1);
    candidates
        .iter()
        .map(|c| (edit_distance(name, c), *c))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}
