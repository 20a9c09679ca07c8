//! The study file: which maps, planners, sweeps and seeds, read from TOML with every error
//! located in the file.

use crate::PerformError;
use grid::Real;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;
use toml::Spanned;

/// A planner study as written in its TOML file; the schema is in [the module docs](super).
///
/// [`StudySpec::from_toml_str`] checks what the file alone can say (at least one map, one
/// planner or sweep, one seed, sweep axes with values); [`super::Study::new`] checks the
/// rest (maps that load, planners and parameters that exist).
#[derive(Clone, Debug, PartialEq)]
pub struct StudySpec {
    /// Title printed above the tables. By default, none.
    pub name: Option<String>,
    /// Free text for the reader; not used by the runner. By default, none.
    pub description: Option<String>,
    /// Runs per case, with seeds `base_seed .. base_seed + seeds`. By default, 10.
    pub seeds: u64,
    /// The first seed. By default, 0.
    pub base_seed: u64,
    /// A plan may end this many metres from the goal. By default, 0 m.
    pub goal_tolerance: Real,
    /// The maps, in table order.
    pub maps: Vec<MapSpec>,
    /// One table row per planner on each map. By default, none.
    pub planners: Vec<PlannerSpec>,
    /// Parameter sweeps, one chart per map, sweep and metric. By default, none.
    pub sweeps: Vec<SweepSpec>,
}

impl Default for StudySpec {
    fn default() -> Self {
        Self {
            name: None,
            description: None,
            seeds: 10,
            base_seed: 0,
            goal_tolerance: 0.0,
            maps: Vec::new(),
            planners: Vec::new(),
            sweeps: Vec::new(),
        }
    }
}

/// One map of a study.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum MapSpec {
    /// A map TOML file (start and goal inside), relative to the study file.
    File(String),
    /// A map file with its endpoints, buffer, name or planner parameters given here: how
    /// ROS `map.yaml` and Moving AI `.map` files, which carry none of these, are used.
    Table(MapTable),
}

impl MapSpec {
    /// The map file as written, relative to the study file.
    pub fn file(&self) -> &str {
        match self {
            MapSpec::File(f) => f,
            MapSpec::Table(t) => &t.file,
        }
    }
}

/// A map given as a table: `{ file = "map.yaml", start = [x, y], goal = [x, y], ... }`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapTable {
    /// The map file (`.toml`, `.yaml`/`.yml` or `.map`), relative to the study file.
    pub file: String,
    /// Start, world metres. By default, the map file's.
    pub start: Option<[Real; 2]>,
    /// Goal, world metres. By default, the map file's.
    pub goal: Option<[Real; 2]>,
    /// Obstacle buffer of a raster map (metres); a map TOML keeps its own. By default, 0 m.
    #[serde(default)]
    pub buffer: Real,
    /// Name in tables and file names. By default, the map file's name, else `file`.
    pub name: Option<String>,
    /// Planner parameters for this map, as a map TOML's `[planners.NAME]` tables, over
    /// the map file's own. By default, none.
    #[serde(default)]
    pub planners: BTreeMap<String, toml::Table>,
}

/// One `[[planners]]` row: a planner run on every map.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerSpec {
    /// Registry name, e.g. `"rrt"`.
    pub name: String,
    /// Name in tables and figures. By default, `name`.
    pub label: Option<String>,
    /// Parameters over the map file's `[planners.NAME]` table. By default, none.
    #[serde(default)]
    pub params: toml::Table,
}

/// One `[[sweeps]]` entry: a planner run for every value of one parameter (`x`), optionally
/// once per value of a second (`series`, one chart line each).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Registry name, e.g. `"prm"`.
    pub planner: String,
    /// Name in tables, figures and file names. By default, `planner`.
    pub label: Option<String>,
    /// Fixed parameters over the map file's `[planners.NAME]` table. By default, none.
    #[serde(default)]
    pub params: toml::Table,
    /// The swept parameter, the charts' horizontal axis.
    pub x: AxisSpec,
    /// A parameter with one chart line per value. By default, none: one line.
    pub series: Option<AxisSpec>,
}

/// A parameter and its values: `{ name = "nodes", values = [100, 200] }`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisSpec {
    /// The planner parameter.
    pub name: String,
    /// Its values, in order.
    pub values: Vec<toml::Value>,
}

/// The file as serde reads it, with the spans that validation errors point at.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StudyRaw {
    name: Option<String>,
    description: Option<String>,
    seeds: Option<Spanned<u64>>,
    base_seed: Option<u64>,
    goal_tolerance: Option<Real>,
    maps: Spanned<Vec<MapSpec>>,
    #[serde(default)]
    planners: Vec<PlannerSpec>,
    #[serde(default)]
    sweeps: Vec<Spanned<SweepSpec>>,
}

impl StudySpec {
    /// Reads and checks the study file at `path`.
    ///
    /// # Errors
    /// [`PerformError::Io`] if the file cannot be read; otherwise as
    /// [`StudySpec::from_toml_str`].
    pub fn load(path: &Path) -> Result<StudySpec, PerformError> {
        let text = std::fs::read_to_string(path).map_err(|source| PerformError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        StudySpec::from_toml_str(&text, path)
    }

    /// Parses and checks a study; `path` names the file in errors.
    ///
    /// ```
    /// use perform::study::StudySpec;
    /// let text = "maps = [\"m.toml\"]\n[[planners]]\nname = \"astar\"\n";
    /// let spec = StudySpec::from_toml_str(text, "s.toml".as_ref())?;
    /// assert_eq!((spec.seeds, spec.planners[0].name.as_str()), (10, "astar"));
    /// let bad = "maps = [\"m.toml\"]\nseeds = 0\n[[planners]]\nname = \"astar\"\n";
    /// let err = StudySpec::from_toml_str(bad, "s.toml".as_ref());
    /// assert!(err.unwrap_err().to_string().starts_with("s.toml, line 2, column 9:"));
    /// # Ok::<(), perform::PerformError>(())
    /// ```
    ///
    /// # Errors
    /// [`PerformError::Study`] with the line and column of a syntax error, an unknown key,
    /// a wrong type, `seeds = 0`, an empty `maps` list or sweep axis, or a study with
    /// neither `[[planners]]` nor `[[sweeps]]`.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<StudySpec, PerformError> {
        let at = |offset: Option<usize>, message: String| {
            let (line, column) =
                offset.map_or((0, 0), |o| grid::TomlSource::new(text, path).line_column(o));
            PerformError::Study {
                path: path.to_path_buf(),
                line,
                column,
                message,
            }
        };
        let raw: StudyRaw = toml::from_str(text).map_err(|e| {
            at(
                Some(e.span().map_or(0, |s| s.start)),
                e.message().trim_end().to_string(),
            )
        })?;
        let defaults = StudySpec::default();
        if raw.maps.get_ref().is_empty() {
            return Err(at(
                Some(raw.maps.span().start),
                "`maps` lists no map".into(),
            ));
        }
        if raw.planners.is_empty() && raw.sweeps.is_empty() {
            return Err(at(
                None,
                "give at least one [[planners]] or [[sweeps]] entry".into(),
            ));
        }
        if let Some(seeds) = &raw.seeds
            && *seeds.get_ref() == 0
        {
            return Err(at(
                Some(seeds.span().start),
                "seeds = 0, expected at least 1".into(),
            ));
        }
        for s in &raw.sweeps {
            let sweep = s.get_ref();
            if sweep.x.values.is_empty()
                || sweep.series.as_ref().is_some_and(|a| a.values.is_empty())
            {
                return Err(at(
                    Some(s.span().start),
                    format!("sweep of {} has an axis without values", sweep.planner),
                ));
            }
        }
        Ok(StudySpec {
            name: raw.name,
            description: raw.description,
            seeds: raw.seeds.map_or(defaults.seeds, Spanned::into_inner),
            base_seed: raw.base_seed.unwrap_or(defaults.base_seed),
            goal_tolerance: raw.goal_tolerance.unwrap_or(defaults.goal_tolerance),
            maps: raw.maps.into_inner(),
            planners: raw.planners,
            sweeps: raw.sweeps.into_iter().map(Spanned::into_inner).collect(),
        })
    }
}
