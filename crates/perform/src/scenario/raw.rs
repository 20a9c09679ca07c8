//! The scenario file as serde reads it: every key, with its location where a later check
//! may point at it. Defaults are not applied here; [`super::build`] resolves them once.

use crate::metrics::Detection;
use crate::mission::TaskKind;
use crate::param::Param;
use crate::score::WeightPolicy;
use serde::Deserialize;
use std::collections::{BTreeMap, BTreeSet};
use toml::Spanned;

/// A given value keyed by metric name, located.
pub(super) type RawGiven = BTreeMap<String, Spanned<toml::Value>>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScenario {
    pub schema: Option<Spanned<u32>>,
    pub name: Spanned<String>,
    pub description: Option<String>,
    pub mission: Option<String>,
    pub seed: Option<Spanned<u64>>,
    pub instances: Option<Spanned<u32>>,
    #[serde(default)]
    pub weight_policy: WeightPolicy,
    pub map: Option<Spanned<toml::Value>>,
    pub origin: Option<Spanned<super::origin::RawOrigin>>,
    #[serde(default)]
    pub obstacles: Vec<Spanned<RawObstacle>>,
    pub vehicle: Option<Spanned<RawVehicle>>,
    pub current: Option<RawCurrent>,
    pub sim: Option<Spanned<RawSim>>,
    pub fast: Option<Spanned<RawFast>>,
    #[serde(default)]
    pub autonomy: Vec<Spanned<RawAutonomy>>,
    #[serde(default)]
    pub groups: Vec<Spanned<RawGroup>>,
    #[serde(default)]
    pub tasks: Vec<Spanned<RawTask>>,
    #[serde(default)]
    pub objectives: Vec<Spanned<RawItem>>,
    #[serde(default)]
    pub transitions: Vec<Spanned<RawTransition>>,
    /// Pass or fail: minimum scores (`crate::requirements`).
    #[serde(default)]
    pub requirements: Vec<Spanned<super::requirements::RawRequirement>>,
    /// A sweep over the scenario's parameters: read and checked by the `sweep` crate
    /// (`perform-cli sweep`); a plain run ignores it.
    #[allow(dead_code)]
    pub sweep: Option<toml::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawObstacle {
    pub shape: Spanned<toml::Table>,
    #[serde(default = "yes")]
    pub known: bool,
    pub offset: Option<[Param; 2]>,
}

fn yes() -> bool {
    true
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawVehicle {
    pub model: Option<Spanned<String>>,
    pub config: Option<Spanned<toml::Table>>,
    pub start: Option<[Param; 2]>,
    pub heading: Option<Param>,
    pub battery: Option<Spanned<Param>>,
    pub speed: Option<Spanned<f64>>,
    pub lookahead: Option<Spanned<f64>>,
    pub position_uncertainty: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawCurrent {
    pub velocity: [Param; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSim {
    pub dt: Option<f64>,
    pub log_interval: Option<f64>,
    pub time_limit: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawFast {
    pub dt: Option<f64>,
    pub log_interval: Option<f64>,
    pub time_limit: Option<f64>,
    #[serde(default)]
    pub params: BTreeMap<String, toml::Table>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAutonomy {
    pub name: Spanned<String>,
    pub planner: Option<Spanned<String>>,
    #[serde(default)]
    pub params: toml::Table,
    pub paths: Option<BTreeMap<String, Vec<[f64; 2]>>>,
    pub speed: Option<Spanned<f64>>,
    #[serde(default = "yes")]
    pub replan: bool,
    #[serde(default)]
    pub given: BTreeMap<String, RawGiven>,
    /// `"external"` for a program run per instance (`crate::external`); the other kinds
    /// are told by `planner` or `paths`.
    pub kind: Option<Spanned<String>>,
    pub command: Option<Spanned<Vec<String>>>,
    #[serde(default)]
    pub templates: Vec<Spanned<RawTemplate>>,
    pub log: Option<Spanned<String>>,
    pub timeout: Option<Spanned<f64>>,
    #[serde(default)]
    pub env: BTreeMap<String, String>,
    pub workdir: Option<Spanned<String>>,
    pub alog: Option<Spanned<RawAlog>>,
}

/// A template an external autonomy renders per run.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTemplate {
    pub from: String,
    pub to: Option<String>,
}

/// How an external autonomy's `.alog` is read (`perform-cli score`'s options).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAlog {
    pub vehicle: Option<String>,
    pub battery_variable: Option<String>,
    pub battery_full: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawGroup {
    pub name: Spanned<String>,
    pub weight: Option<Spanned<f64>>,
    pub parent: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTask {
    pub name: Spanned<String>,
    pub kind: TaskKind,
    pub platform: Option<String>,
    pub group: Option<Spanned<String>>,
    pub weight: Option<Spanned<f64>>,
    #[serde(default)]
    pub behaviours: BTreeSet<String>,
    pub goal: Option<[Param; 2]>,
    #[serde(default)]
    pub waypoints: Vec<[Param; 2]>,
    pub goal_tolerance: Option<Spanned<f64>>,
    pub survey: Option<Spanned<RawSurvey>>,
    pub station: Option<[Param; 2]>,
    pub zone_radius: Option<Spanned<f64>>,
    pub hold: Option<Spanned<f64>>,
    pub dock: Option<[Param; 2]>,
    pub approach_radius: Option<Spanned<f64>>,
    pub capture_radius: Option<Spanned<f64>>,
    pub object: Option<[Param; 2]>,
    pub match_radius: Option<Spanned<f64>>,
    #[serde(default)]
    pub detections: Vec<Detection>,
    pub time_limit: Option<Spanned<f64>>,
    pub score: Option<Spanned<RawScore>>,
    #[serde(default)]
    pub given: RawGiven,
    #[serde(default)]
    pub subtasks: Vec<Spanned<RawItem>>,
}

impl RawTask {
    /// The scored part of the task, in the shape objectives and subtasks share.
    pub fn item(&self) -> RawItemRef<'_> {
        RawItemRef {
            name: &self.name,
            weight: &self.weight,
            score: self.score.as_ref(),
            given: &self.given,
            subtasks: &self.subtasks,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSurvey {
    pub center: [Param; 2],
    pub length: Param,
    pub width: Param,
    #[serde(default)]
    pub heading: f64,
    pub spacing: f64,
    #[serde(default)]
    pub turn: vehicle_sim::TurnStyle,
    #[serde(default)]
    pub start_left: bool,
    pub tolerance: Option<f64>,
    pub min_coverage: Option<f64>,
    #[serde(default = "yes")]
    pub planned: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawItem {
    pub name: Spanned<String>,
    pub group: Option<Spanned<String>>,
    pub weight: Option<Spanned<f64>>,
    pub score: Option<Spanned<RawScore>>,
    #[serde(default)]
    pub given: RawGiven,
    #[serde(default)]
    pub subtasks: Vec<Spanned<RawItem>>,
}

impl RawItem {
    /// The item as [`super::scoring`] builds it.
    pub fn item(&self) -> RawItemRef<'_> {
        RawItemRef {
            name: &self.name,
            weight: &self.weight,
            score: self.score.as_ref(),
            given: &self.given,
            subtasks: &self.subtasks,
        }
    }
}

/// What a task, an objective and a subtask have in common: the scored item.
#[derive(Clone, Copy)]
pub(super) struct RawItemRef<'a> {
    pub name: &'a Spanned<String>,
    pub weight: &'a Option<Spanned<f64>>,
    pub score: Option<&'a Spanned<RawScore>>,
    pub given: &'a RawGiven,
    pub subtasks: &'a [Spanned<RawItem>],
}

impl RawItemRef<'_> {
    /// Whether the item asks to be scored (its own score or subtasks); a score that fails
    /// to build still counts, so its siblings are not blamed for it.
    pub fn is_scored(&self) -> bool {
        self.score.is_some() || !self.subtasks.is_empty()
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawScore {
    pub fis: Option<Spanned<toml::Value>>,
    pub inputs: Option<Spanned<BTreeMap<String, Spanned<String>>>>,
    pub output: Option<Spanned<String>>,
    #[serde(default)]
    pub rescale: BTreeMap<String, Spanned<[f64; 2]>>,
    pub binary: Option<Spanned<String>>,
    pub prior: Option<Spanned<f64>>,
    pub lower: Option<f64>,
    pub upper: Option<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawTransition {
    pub from: String,
    pub event: String,
    pub to: String,
    pub on: Option<Spanned<String>>,
}
