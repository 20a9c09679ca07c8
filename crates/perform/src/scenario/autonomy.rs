//! The autonomies under test: a registry planner with parameters, scripted paths, or an
//! external program (built in [`super::external`]).

use super::context::{Context, unknown};
use super::raw::{RawAutonomy, RawFast};
use super::scoring::metric_value;
use super::types::{AutonomySpec, FastSpec, Guidance};
use super::vehicle::positive;
use crate::error::chain as error_chain;
use std::collections::BTreeMap;
use toml::Spanned;

/// The autonomies that pass their checks; `item_names` are the tasks and objectives their
/// scripted paths and given values may name, and `vehicle_speed` is the cruise speed of
/// those that set none.
pub(super) fn autonomies(
    cx: &mut Context<'_>,
    raw: &[Spanned<RawAutonomy>],
    item_names: &[String],
    vehicle_speed: f64,
) -> Vec<AutonomySpec> {
    let mut out = Vec::with_capacity(raw.len());
    for (i, a) in raw.iter().enumerate() {
        let before = cx.problem_count();
        let ar = a.get_ref();
        let name = ar.name.get_ref().clone();
        if raw[..i].iter().any(|x| x.get_ref().name.get_ref() == &name) {
            cx.at(&ar.name, format!("duplicate autonomy name {name:?}"));
        }
        let guidance = guidance(cx, a, item_names);
        let speed = positive(cx, &ar.speed, "autonomy speed", "> 0 m/s");
        let mut given = BTreeMap::new();
        for (task, values) in &ar.given {
            if item_names.iter().all(|t| t != task) {
                cx.at(
                    a,
                    format!(
                        "autonomy {name:?}: given names {task:?}, which is not a task or objective; known: {}",
                        item_names.join(", ")
                    ),
                );
            }
            let mut m = BTreeMap::new();
            for (k, v) in values {
                if let Some(v) = metric_value(cx, k, v) {
                    m.insert(k.clone(), v);
                }
            }
            given.insert(task.clone(), m);
        }
        if let Some(guidance) = guidance
            && cx.problem_count() == before
        {
            out.push(AutonomySpec {
                name,
                guidance,
                speed: speed.unwrap_or(vehicle_speed),
                replan: ar.replan,
                given,
            });
        }
    }
    out
}

/// What the autonomy plans with: a registry planner whose parameters build, or scripted
/// paths for known tasks.
fn guidance(
    cx: &mut Context<'_>,
    a: &Spanned<RawAutonomy>,
    item_names: &[String],
) -> Option<Guidance> {
    let ar = a.get_ref();
    let name = ar.name.get_ref();
    if let Some(kind) = &ar.kind {
        return super::external::external(cx, a, kind);
    }
    if !super::external::no_external_keys(cx, a) {
        return None;
    }
    match (&ar.planner, &ar.paths) {
        (Some(p), None) => {
            let entry = planners::registry::entry(p.get_ref())
                .map_err(|e| cx.at(p, format!("autonomy {name:?}: {e}")))
                .ok()?;
            let planner = entry
                .build_from_table(&ar.params)
                .map_err(|e| cx.at(a, format!("autonomy {name:?}: {}", error_chain(&e))))
                .ok()?;
            planner
                .check_limits(cx.limits())
                .map_err(|e| cx.at(a, format!("autonomy {name:?}: {e}")))
                .ok()?;
            Some(Guidance::Planner {
                planner: p.get_ref().clone(),
                params: ar.params.clone(),
            })
        }
        (None, Some(paths)) => {
            let before = cx.problem_count();
            for (task, w) in paths {
                if item_names.iter().all(|t| t != task) {
                    cx.at(
                        a,
                        format!(
                            "autonomy {name:?}: paths names task {task:?}; {}",
                            unknown("task", task, item_names).trim_start_matches("unknown task ")
                        ),
                    );
                }
                if w.is_empty() || w.iter().flatten().any(|v| !v.is_finite()) {
                    cx.at(
                        a,
                        format!(
                            "autonomy {name:?}: the path of {task:?} must be finite and non-empty"
                        ),
                    );
                }
            }
            if !ar.params.is_empty() {
                cx.at(
                    a,
                    format!("autonomy {name:?}: a scripted autonomy takes no planner params"),
                );
            }
            (cx.problem_count() == before).then(|| Guidance::Scripted {
                paths: paths.clone(),
            })
        }
        (Some(_), Some(_)) => {
            cx.at(
                a,
                format!("autonomy {name:?}: give either `planner` or scripted `paths`, not both"),
            );
            None
        }
        (None, None) => {
            cx.at(
                a,
                format!("autonomy {name:?}: needs a `planner` (with `params`) or scripted `paths`"),
            );
            None
        }
    }
}

/// Each `[fast.params]` entry names an autonomy under test, and its overrides build with
/// that autonomy's planner. An autonomy that failed its own checks is not blamed again.
pub(super) fn check_fast_params(
    cx: &mut Context<'_>,
    raw_fast: Option<&Spanned<RawFast>>,
    fast: &FastSpec,
    raw_autonomies: &[Spanned<RawAutonomy>],
    autonomies: &[AutonomySpec],
) {
    let at = raw_fast.map(|f| f.span().start);
    for (name, over) in &fast.params {
        if !raw_autonomies
            .iter()
            .any(|a| a.get_ref().name.get_ref() == name)
        {
            cx.at_offset(
                at,
                format!(
                    "fast.params names autonomy {name:?}, which is not under test; known: {}",
                    autonomies
                        .iter()
                        .map(|a| a.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            );
            continue;
        }
        if let Some(Guidance::Planner { planner, params }) = autonomies
            .iter()
            .find(|a| &a.name == name)
            .map(|a| &a.guidance)
        {
            let mut merged = params.clone();
            merged.extend(over.iter().map(|(k, v)| (k.clone(), v.clone())));
            if let Err(e) = planners::registry::build_from_table(planner, &merged) {
                cx.at_offset(at, format!("fast.params.{name}: {}", error_chain(&e)));
            }
        }
    }
}
