//! Scoring groups, the group of each task and objective, and the rule that siblings are
//! weighted all or none.

use super::context::{Context, unknown};
use super::raw::{RawGroup, RawItemRef};
use super::scoring::weight;
use super::types::GroupSpec;
use std::collections::BTreeSet;
use toml::Spanned;

/// The scenario's groups, checked, with what the sibling-weight rule needs to know.
pub(super) struct Groups<'a> {
    /// The groups, first of each name.
    pub specs: Vec<GroupSpec>,
    /// The entry each was built from.
    raw: Vec<&'a RawGroup>,
    /// False for a group whose parent is unknown or that is its own ancestor: no sibling
    /// set counts it.
    sound: Vec<bool>,
}

/// The groups, each with its weight and parent checked; a duplicate is left out.
pub(super) fn groups<'a>(cx: &mut Context<'_>, raw: &'a [Spanned<RawGroup>]) -> Groups<'a> {
    let mut specs: Vec<GroupSpec> = Vec::new();
    let mut kept = Vec::new();
    for g in raw {
        let gr = g.get_ref();
        let name = gr.name.get_ref().clone();
        if specs.iter().any(|x| x.name == name) {
            cx.at(&gr.name, format!("duplicate group name {name:?}"));
            continue;
        }
        specs.push(GroupSpec {
            name,
            weight: weight(cx, &gr.weight),
            parent: gr.parent.as_ref().map(|p| p.get_ref().clone()),
        });
        kept.push(gr);
    }
    let names: Vec<String> = specs.iter().map(|g| g.name.clone()).collect();
    let sound = kept
        .iter()
        .zip(&specs)
        .map(|(gr, g)| parent_is_sound(cx, gr, g, &specs, &names))
        .collect();
    Groups {
        specs,
        raw: kept,
        sound,
    }
}

/// Whether `g`'s parent exists and `g` is not its own ancestor; records the problem if not.
fn parent_is_sound(
    cx: &mut Context<'_>,
    raw: &RawGroup,
    g: &GroupSpec,
    groups: &[GroupSpec],
    names: &[String],
) -> bool {
    let Some(span) = &raw.parent else {
        return true;
    };
    let parent = span.get_ref();
    if !names.contains(parent) {
        cx.at(span, unknown("group", parent, names));
        return false;
    }
    // Walk up: a group must not be its own ancestor.
    let mut at = Some(parent.clone());
    let mut steps = 0;
    while let Some(p) = at {
        if p == g.name || steps > groups.len() {
            cx.at(span, format!("group {:?} is its own ancestor", g.name));
            return false;
        }
        at = groups
            .iter()
            .find(|x| x.name == p)
            .and_then(|x| x.parent.clone());
        steps += 1;
    }
    true
}

/// The group of a task or objective: its `group`, else its platform's group if there is
/// one. `Err(())` after recording an unknown group.
pub(super) fn item_group(
    cx: &mut Context<'_>,
    group: &Option<Spanned<String>>,
    platform: Option<&str>,
    groups: &[GroupSpec],
) -> Result<Option<String>, ()> {
    match group {
        Some(g) if groups.iter().any(|x| &x.name == g.get_ref()) => Ok(Some(g.get_ref().clone())),
        Some(g) => {
            let names: Vec<String> = groups.iter().map(|g| g.name.clone()).collect();
            cx.at(g, unknown("group", g.get_ref(), &names));
            Err(())
        }
        None => Ok(platform
            .filter(|p| groups.iter().any(|g| g.name == *p))
            .map(String::from)),
    }
}

/// A task or objective as the sibling-weight rule sees it.
pub(super) struct Member<'a> {
    /// Its scoring group; `Err` if that failed to resolve (then it is in no sibling set).
    pub group: Result<Option<String>, ()>,
    /// The raw item: whether it is scored and weighted.
    pub item: RawItemRef<'a>,
}

/// Among siblings - groups, scored tasks and objectives sharing a parent group, or the
/// mission root - all or none carry a weight.
pub(super) fn check_sibling_weights(
    cx: &mut Context<'_>,
    groups: &Groups<'_>,
    tasks: &[Member<'_>],
    objectives: &[Member<'_>],
) {
    let mut parents: BTreeSet<Option<String>> = BTreeSet::new();
    parents.insert(None);
    parents.extend(groups.specs.iter().map(|g| Some(g.name.clone())));
    for parent in parents {
        // (weighted, offset, name) of each sibling under `parent`.
        let mut entries: Vec<(bool, usize, &str)> = Vec::new();
        for ((g, raw), ok) in groups.specs.iter().zip(&groups.raw).zip(&groups.sound) {
            if *ok && g.parent == parent {
                entries.push((raw.weight.is_some(), raw.name.span().start, &g.name));
            }
        }
        // Tasks count when scored; objectives always (they must be scored).
        for (m, scored_only) in tasks
            .iter()
            .map(|m| (m, true))
            .chain(objectives.iter().map(|m| (m, false)))
        {
            if m.group.as_ref().is_ok_and(|g| *g == parent) && (!scored_only || m.item.is_scored())
            {
                entries.push((
                    m.item.weight.is_some(),
                    m.item.name.span().start,
                    m.item.name.get_ref(),
                ));
            }
        }
        let weighted = entries.iter().filter(|e| e.0).count();
        if weighted != 0
            && weighted != entries.len()
            && let Some((_, at, n)) = entries.iter().find(|e| !e.0)
        {
            let level = parent
                .as_deref()
                .map_or("the mission".to_string(), |p| format!("group {p:?}"));
            cx.at_offset(
                Some(*at),
                format!(
                    "{n:?} has no weight but its siblings in {level} do; weight all of them or none (equal weights)"
                ),
            );
        }
    }
}
