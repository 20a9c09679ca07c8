//! The mission graph seen from a run: which transition a run event fires.

use crate::scenario::Scenario;
use crate::{MissionNode, RunEvent};

/// The mission event and next node for run event `on` leaving task `i`.
pub(crate) fn next_for(
    scenario: &Scenario,
    i: usize,
    on: RunEvent,
) -> Option<(String, MissionNode)> {
    let from = &scenario.mission.tasks()[i].name;
    let trig = scenario
        .triggers
        .iter()
        .find(|t| &t.from == from && t.on == on)?;
    scenario
        .mission
        .next(MissionNode::Task(i), &trig.event)
        .map(|n| (trig.event.clone(), n))
}

/// Whether task `i` has a transition on run event `on`.
pub(crate) fn has_trigger(scenario: &Scenario, i: usize, on: RunEvent) -> bool {
    let from = &scenario.mission.tasks()[i].name;
    scenario
        .triggers
        .iter()
        .any(|t| &t.from == from && t.on == on)
}
