//! The scenario's requirements checked on a run set: the bridge from a run to
//! [`crate::requirements`], used by `report.html` and by `perform-cli run`.

use crate::Scenario;
use crate::requirements::{Check, RequirementError, check};
use crate::result::RunSet;

/// The scenario's requirements checked on the run set `set` (see [`check`]); the items
/// known are the scenario's tasks and objectives, which the scenario loader checked.
///
/// # Errors
/// As [`check`]; [`RequirementError::Report`] if the set cannot be serialised.
pub fn check_run_set(scenario: &Scenario, set: &RunSet) -> Result<Vec<Check>, RequirementError> {
    let report = serde_json::to_value(set).map_err(RequirementError::Report)?;
    let runs = report["runs"].as_array().cloned().unwrap_or_default();
    let known: Vec<String> = std::iter::once("mission".to_string())
        .chain(scenario.tasks.iter().map(|t| t.item.name.clone()))
        .chain(scenario.objectives.iter().map(|o| o.item.name.clone()))
        .collect();
    check(&runs, &scenario.requirements, &known)
}
