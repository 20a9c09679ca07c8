//! The scenario's `[[requirements]]`: the keys of [`crate::requirements`], each item and
//! autonomy name checked against the scenario's, with a suggestion for a misspelt one.

use super::context::{Context, unknown};
use crate::names::edit_distance;
use crate::requirements::{On, Requirement};
use serde::Deserialize;
use toml::Spanned;

/// One `[[requirements]]` table, located.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawRequirement {
    pub name: Option<String>,
    pub item: Spanned<String>,
    pub min: Spanned<f64>,
    #[serde(default)]
    pub on: On,
    pub autonomy: Option<Vec<Spanned<String>>>,
}

/// The requirements built; a problem recorded for every item or autonomy the scenario does
/// not have and every minimum off [0, 10].
pub(super) fn requirements(
    cx: &mut Context<'_>,
    raw: &[Spanned<RawRequirement>],
    item_names: &[String],
    autonomy_names: &[String],
) -> Vec<Requirement> {
    let items: Vec<String> = std::iter::once("mission".to_string())
        .chain(item_names.iter().cloned())
        .collect();
    let mut out = Vec::new();
    for r in raw {
        let r = r.get_ref();
        let mut ok = true;
        let item = r.item.get_ref();
        if !items.contains(item) {
            cx.at(&r.item, with_suggestion("requirement item", item, &items));
            ok = false;
        }
        for a in r.autonomy.iter().flatten() {
            if !autonomy_names.contains(a.get_ref()) {
                let what = "autonomy in requirement";
                cx.at(a, with_suggestion(what, a.get_ref(), autonomy_names));
                ok = false;
            }
        }
        let autonomy = r
            .autonomy
            .as_ref()
            .map(|l| l.iter().map(|a| a.get_ref().clone()).collect());
        match Requirement::new(
            r.name.clone(),
            item.clone(),
            *r.min.get_ref(),
            r.on,
            autonomy,
        ) {
            Ok(req) if ok => out.push(req),
            Ok(_) => {}
            Err(e) => cx.at(&r.min, e.to_string()),
        }
    }
    out
}

/// "unknown WHAT "x" (did you mean "y"?); known: ..." - the suggestion when one known name
/// is within a third of the name's length in edits (at least one edit).
fn with_suggestion(what: &str, name: &str, known: &[String]) -> String {
    let message = unknown(what, name, known);
    match did_you_mean(name, known) {
        Some(s) => message.replacen("; known:", &format!(" (did you mean {s:?}?); known:"), 1),
        None => message,
    }
}

/// The known name nearest `name` in edit distance, if near enough to be a typo.
pub(super) fn did_you_mean<'a>(name: &str, known: &'a [String]) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(1);
    known
        .iter()
        .map(|k| (edit_distance(&name.to_lowercase(), &k.to_lowercase()), k))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, k)| k.as_str())
}

#[cfg(test)]
mod tests {
    use super::{did_you_mean, edit_distance};

    #[test]
    fn edit_distances_and_suggestions() {
        // kitten -> sitting: k->s, e->i, +g (the textbook example); ca -> abc is 3 with
        // swaps counted once and no substring edited twice (OSA, not full Damerau's 2).
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("transit", "transit"), 0);
        assert_eq!(edit_distance("pmr", "prm"), 1);
        assert_eq!(edit_distance("ca", "abc"), 3);
        let known = vec!["mission".to_string(), "transit".to_string()];
        assert_eq!(did_you_mean("transt", &known), Some("transit"));
        assert_eq!(did_you_mean("Mission", &known), Some("mission"));
        assert_eq!(did_you_mean("survey", &known), None);
        let autonomies = vec!["PFM/A*".to_string(), "PRM".to_string()];
        assert_eq!(did_you_mean("PMR", &autonomies), Some("PRM"));
    }
}
