//! `perform-cli compare STUDY.toml`: planner studies over seeds, as in the dissertation's
//! Chapter 2 (Table 2.1, figures 2.9-2.16): every listed planner on every listed map for
//! `seeds` runs, reported as success rate and mean, spread and range of path length and
//! planning time; and parameter sweeps (connection distance, nodes, iterations) written as
//! CSV and drawn as SVG charts.
//!
//! # Study TOML
//!
//! ```toml
//! name = "Chapter 2, Table 2.1"
//! seeds = 10                      # runs per case, seeds base_seed .. base_seed + seeds
//! base_seed = 0                   # optional
//! goal_tolerance = 0.0            # optional, metres
//! # Map TOML files (start and goal inside), relative to this file; or tables
//! # { file = "x/map.yaml", start = [x, y], goal = [x, y], buffer = 2.0 } for ROS and
//! # Moving AI maps (world metres), optionally with their own planner parameters:
//! # planners = { hybrid = { alpha = 100.0 } }.
//! maps = ["maps/ch2-two-obstacles.toml"]
//!
//! [[planners]]                    # one table row per planner
//! name = "rrt"
//! label = "RRT"                   # optional
//! params = { connection_distance = 5, iterations = 3000 }
//!
//! [[sweeps]]                      # optional: one chart per map and sweep
//! planner = "prm"
//! params = { }                    # fixed parameters
//! x = { name = "nodes", values = [100, 200, 300] }
//! series = { name = "connection_distance", values = [5, 10] }   # optional: one line each
//! ```
//!
//! Planner parameters are the map file's `[planners.NAME]` table, overridden by the study's
//! `params`; planners with a `seed` parameter get the run's seed. A run that finds no path
//! is data (a failure in the success rate), not an error: the command exits 0 once the
//! study ran, 2 for bad input.
//!
//! `--csv FILE` writes one row per run; `--svg DIR` draws, per map, the first seed's paths
//! of every planner, and per map and sweep the mean time, mean length and success rate
//! against the swept parameter.

use crate::exit::{Outcome, bad_input};
use anyhow::{Context, anyhow, bail};
use clap::Args;
use grid::svg::{PathStyle, SvgMap};
use grid::{CollisionChecker, Map, Point, Real, ShapeChecker};
use planners::{Problem, registry};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `perform-cli compare`.
#[derive(Debug, Args)]
#[command(
    after_help = "Exit codes: 0 the study ran (failed runs are part of the results), 2 bad input."
)]
pub struct CompareArgs {
    /// The study TOML.
    pub study: PathBuf,
    /// Write one CSV row per run to this file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write SVG figures (paths per map, sweep charts) into this directory.
    #[arg(long, value_name = "DIR")]
    pub svg: Option<PathBuf>,
    /// Override the study's number of seeds.
    #[arg(long, value_name = "N")]
    pub seeds: Option<u64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Study {
    name: Option<String>,
    #[serde(default)]
    #[allow(dead_code)]
    description: Option<String>,
    #[serde(default = "ten")]
    seeds: u64,
    #[serde(default)]
    base_seed: u64,
    #[serde(default)]
    goal_tolerance: Real,
    maps: Vec<MapSpec>,
    #[serde(default)]
    planners: Vec<PlannerSpec>,
    #[serde(default)]
    sweeps: Vec<SweepSpec>,
}

fn ten() -> u64 {
    10
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum MapSpec {
    File(String),
    Raster(RasterSpec),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RasterSpec {
    file: String,
    start: Option<[Real; 2]>,
    goal: Option<[Real; 2]>,
    #[serde(default)]
    buffer: Real,
    name: Option<String>,
    /// Planner parameters for this map, as a map TOML's `[planners.NAME]` tables.
    #[serde(default)]
    planners: BTreeMap<String, toml::Table>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlannerSpec {
    name: String,
    label: Option<String>,
    #[serde(default)]
    params: toml::Table,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepSpec {
    planner: String,
    label: Option<String>,
    #[serde(default)]
    params: toml::Table,
    x: Axis,
    series: Option<Axis>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Axis {
    name: String,
    values: Vec<toml::Value>,
}

/// A loaded map of the study.
struct StudyMap {
    name: String,
    map: Map,
    checker: Option<ShapeChecker>,
    start: Point,
    goal: Point,
}

fn value_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn load_study(path: &Path) -> anyhow::Result<Study> {
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read study {}", path.display()))?;
    let study: Study =
        toml::from_str(&text).map_err(|e| anyhow!("invalid study {}: {e}", path.display()))?;
    if study.maps.is_empty() {
        bail!("invalid study {}: `maps` lists no map", path.display());
    }
    if study.planners.is_empty() && study.sweeps.is_empty() {
        bail!(
            "invalid study {}: give at least one [[planners]] or [[sweeps]] entry",
            path.display()
        );
    }
    if study.seeds == 0 {
        bail!(
            "invalid study {}: seeds = 0, expected at least 1",
            path.display()
        );
    }
    for s in &study.sweeps {
        if s.x.values.is_empty() || s.series.as_ref().is_some_and(|a| a.values.is_empty()) {
            bail!(
                "invalid study {}: sweep of {} has an axis without values",
                path.display(),
                s.planner
            );
        }
    }
    Ok(study)
}

fn load_map(base: &Path, spec: &MapSpec) -> anyhow::Result<StudyMap> {
    let empty = BTreeMap::new();
    let (file, start, goal, buffer, name, own) = match spec {
        MapSpec::File(f) => (f.as_str(), None, None, 0.0, None, &empty),
        MapSpec::Raster(r) => (
            r.file.as_str(),
            r.start,
            r.goal,
            r.buffer,
            r.name.clone(),
            &r.planners,
        ),
    };
    let path = base.join(file);
    let what = || format!("cannot load map {}", path.display());
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let mut map = match ext.as_deref() {
        Some("toml") => Map::load(&path).with_context(what)?,
        Some("yaml" | "yml") => {
            Map::from_raster(grid::ros::load(&path).with_context(what)?, buffer, 0.0)
                .with_context(what)?
        }
        Some("map") => Map::from_raster(
            grid::movingai::load_map(&path).with_context(what)?,
            buffer,
            0.0,
        )
        .with_context(what)?,
        _ => bail!(
            "cannot load map {}: unknown format, expected .toml, .yaml or .map",
            path.display()
        ),
    };
    let point = |p: Option<[Real; 2]>, own: Option<Point>, what: &str| {
        p.map(|[x, y]| Point::new(x, y))
            .or(own)
            .ok_or_else(|| anyhow!("map {} has no {what}: add {what} = [x, y]", path.display()))
    };
    if !own.is_empty() {
        let mut planners = map.planners().clone();
        for (planner, table) in own {
            let entry = planners.entry(planner.clone()).or_default();
            for (k, v) in table {
                entry.insert(k.clone(), value_text(v));
            }
        }
        map.set_planners(planners);
    }
    let start = point(start, map.start(), "start")?;
    let goal = point(goal, map.goal(), "goal")?;
    let name = name
        .or_else(|| map.name().map(str::to_string))
        .unwrap_or_else(|| file.to_string());
    let checker = map.shape_checker();
    Ok(StudyMap {
        name,
        map,
        checker,
        start,
        goal,
    })
}

/// A sweep point: (x, mean time ms, mean length m, success rate).
type SweepPoint = (Real, Real, Real, Real);

/// One run's outcome.
#[derive(Clone, Debug)]
struct Run {
    seed: u64,
    length: Option<Real>,
    time_ms: Real,
    expansions: u64,
    error: Option<String>,
    waypoints: Vec<Point>,
}

/// Runs planner `name` with `params` over the study's seeds.
fn run_case(
    m: &StudyMap,
    name: &str,
    params: &BTreeMap<String, String>,
    seeds: std::ops::Range<u64>,
    goal_tolerance: Real,
) -> anyhow::Result<Vec<Run>> {
    let entry = registry::entry(name)?;
    let seeded = entry.defaults().contains_key("seed");
    // As `perform-cli plan` and `run`: on a buffered shape map the hybrid repels from the
    // obstacles grown by the vehicle radius alone (`Problem::footprint`).
    let footprint = if !m.map.is_raster() && m.map.buffer() > 0.0 {
        Some(m.map.footprint_grid()?)
    } else {
        None
    };
    let mut problem = Problem::new(m.map.grid(), m.start, m.goal);
    problem.goal_tolerance = goal_tolerance;
    problem.checker = m.checker.as_ref().map(|c| c as &dyn CollisionChecker);
    problem.footprint = footprint.as_ref();
    let mut runs = Vec::new();
    for seed in seeds {
        let mut p = params.clone();
        if seeded {
            p.insert("seed".into(), seed.to_string());
        }
        let pairs: Vec<(&str, &str)> = p.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
        let planner = entry
            .build(&pairs)
            .with_context(|| format!("planner {name} on map {}", m.name))?;
        let run = match planner.plan(&problem) {
            Ok(plan) => Run {
                seed,
                length: Some(plan.length),
                time_ms: plan.stats.wall_time.as_secs_f64() * 1e3,
                expansions: plan.stats.expansions,
                error: None,
                waypoints: plan.waypoints,
            },
            Err(e) => Run {
                seed,
                length: None,
                time_ms: Real::NAN,
                expansions: 0,
                error: Some(e.to_string()),
                waypoints: Vec::new(),
            },
        };
        runs.push(run);
    }
    Ok(runs)
}

/// Mean, sample standard deviation, minimum and maximum; `None` when empty.
fn summary(values: &[Real]) -> Option<(Real, Real, Real, Real)> {
    if values.is_empty() {
        return None;
    }
    let n = values.len() as Real;
    let mean = values.iter().sum::<Real>() / n;
    let var = if values.len() > 1 {
        values.iter().map(|v| (v - mean) * (v - mean)).sum::<Real>() / (n - 1.0)
    } else {
        0.0
    };
    let min = values.iter().copied().fold(Real::INFINITY, Real::min);
    let max = values.iter().copied().fold(Real::NEG_INFINITY, Real::max);
    Some((mean, var.sqrt(), min, max))
}

fn merged_params(m: &StudyMap, planner: &str, study: &toml::Table) -> BTreeMap<String, String> {
    let mut p = m.map.planner_params(planner).cloned().unwrap_or_default();
    for (k, v) in study {
        p.insert(k.clone(), value_text(v));
    }
    p
}

struct CsvRow<'a> {
    map: &'a str,
    planner: &'a str,
    label: &'a str,
    series: Option<(&'a str, String)>,
    x: Option<(&'a str, String)>,
    run: &'a Run,
}

fn csv_line(row: &CsvRow<'_>) -> String {
    let field = |s: &str| {
        if s.contains([',', '"', '\n']) {
            format!("\"{}\"", s.replace('"', "\"\""))
        } else {
            s.to_string()
        }
    };
    let pair = |p: &Option<(&str, String)>| match p {
        Some((n, v)) => (n.to_string(), v.clone()),
        None => (String::new(), String::new()),
    };
    let (sn, sv) = pair(&row.series);
    let (xn, xv) = pair(&row.x);
    format!(
        "{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
        field(row.map),
        field(row.planner),
        field(row.label),
        field(&sn),
        field(&sv),
        field(&xn),
        field(&xv),
        row.run.seed,
        row.run.length.is_some(),
        row.run.length.map_or(String::new(), |l| format!("{l:.6}")),
        if row.run.time_ms.is_finite() {
            format!("{:.6}", row.run.time_ms)
        } else {
            String::new()
        },
        row.run.expansions,
        field(row.run.error.as_deref().unwrap_or("")),
    )
}

const CSV_HEADER: &str = "map,planner,label,series_param,series_value,x_param,x_value,seed,success,length_m,time_ms,expansions,error\n";

/// File-name-safe form of a label.
fn slug(s: &str) -> String {
    let mut out: String = s
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    while out.contains("--") {
        out = out.replace("--", "-");
    }
    out.trim_matches('-').to_string()
}

/// Runs `perform-cli compare`.
pub fn run(args: CompareArgs) -> Outcome {
    let study = load_study(&args.study).map_err(bad_input)?;
    let base = args
        .study
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let maps = study
        .maps
        .iter()
        .map(|m| load_map(&base, m))
        .collect::<anyhow::Result<Vec<_>>>()
        .map_err(bad_input)?;
    let seeds = args.seeds.unwrap_or(study.seeds);
    if seeds == 0 {
        return Err(bad_input(anyhow!("--seeds 0: expected at least 1")));
    }
    let seed_range = study.base_seed..study.base_seed + seeds;
    // Validate every planner and parameter before running anything.
    for m in &maps {
        for p in &study.planners {
            let params = merged_params(m, &p.name, &p.params);
            let pairs: Vec<(&str, &str)> = params
                .iter()
                .map(|(k, v)| (k.as_str(), v.as_str()))
                .collect();
            registry::build(&p.name, &pairs)
                .with_context(|| format!("planner {} in {}", p.name, args.study.display()))
                .map_err(bad_input)?;
        }
        for s in &study.sweeps {
            registry::entry(&s.planner).map_err(bad_input)?;
        }
    }
    let mut csv = String::from(CSV_HEADER);
    if let Some(name) = &study.name {
        println!("{name}: {seeds} seeds");
    }
    if let Some(dir) = &args.svg {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create {}", dir.display()))
            .map_err(bad_input)?;
    }

    if !study.planners.is_empty() {
        println!();
        println!(
            "| map | planner | success | length m: mean ± sd (min - max) | time ms: mean ± sd |"
        );
        println!("|---|---|---:|---|---|");
    }
    let mut failures = Vec::new();
    for m in &maps {
        let mut firsts = Vec::new();
        for p in &study.planners {
            let label = p.label.clone().unwrap_or_else(|| p.name.clone());
            let params = merged_params(m, &p.name, &p.params);
            let runs = run_case(
                m,
                &p.name,
                &params,
                seed_range.clone(),
                study.goal_tolerance,
            )
            .map_err(bad_input)?;
            for run in &runs {
                csv.push_str(&csv_line(&CsvRow {
                    map: &m.name,
                    planner: &p.name,
                    label: &label,
                    series: None,
                    x: None,
                    run,
                }));
            }
            let lengths: Vec<Real> = runs.iter().filter_map(|r| r.length).collect();
            let times: Vec<Real> = runs
                .iter()
                .filter(|r| r.length.is_some())
                .map(|r| r.time_ms)
                .collect();
            let length = summary(&lengths).map_or("-".into(), |(mu, sd, lo, hi)| {
                format!("{mu:.2} ± {sd:.2} ({lo:.2} - {hi:.2})")
            });
            let time =
                summary(&times).map_or("-".into(), |(mu, sd, _, _)| format!("{mu:.3} ± {sd:.3}"));
            println!(
                "| {} | {} | {}/{} | {} | {} |",
                m.name,
                label,
                lengths.len(),
                runs.len(),
                length,
                time
            );
            let mut reasons: Vec<&str> = runs.iter().filter_map(|r| r.error.as_deref()).collect();
            reasons.sort_unstable();
            reasons.dedup();
            failures.extend(
                reasons
                    .into_iter()
                    .map(|r| format!("{} / {label}: {r}", m.name)),
            );
            if let Some(first) = runs.iter().find(|r| r.length.is_some()) {
                firsts.push((label, first.waypoints.clone()));
            }
        }
        if let (Some(dir), false) = (&args.svg, firsts.is_empty()) {
            let mut drawing = SvgMap::new(m.map.geometry()).map(&m.map);
            for (label, w) in &firsts {
                drawing = drawing.path(w, &PathStyle::labelled(label.clone()));
            }
            let file = dir.join(format!("{}-paths.svg", slug(&m.name)));
            drawing
                .start(m.start)
                .goal(m.goal)
                .title(format!("{}: first seed of each planner", m.name))
                .save(&file)
                .with_context(|| format!("cannot write {}", file.display()))
                .map_err(bad_input)?;
        }
    }

    if !failures.is_empty() {
        println!();
        println!("failed runs:");
        for f in &failures {
            println!("- {f}");
        }
    }

    for sweep in &study.sweeps {
        let label = sweep.label.clone().unwrap_or_else(|| sweep.planner.clone());
        println!();
        let series_name = sweep.series.as_ref().map_or("", |a| a.name.as_str());
        println!(
            "sweep {label}: time, length, success against {}{}",
            sweep.x.name,
            if series_name.is_empty() {
                String::new()
            } else {
                format!(", one line per {series_name}")
            }
        );
        println!(
            "| map | {} | {} | success | length m (mean) | time ms (mean) |",
            if series_name.is_empty() {
                "-"
            } else {
                series_name
            },
            sweep.x.name
        );
        println!("|---|---|---|---:|---:|---:|");
        let series_values: Vec<Option<&toml::Value>> = match &sweep.series {
            Some(a) => a.values.iter().map(Some).collect(),
            None => vec![None],
        };
        for m in &maps {
            // (series label, [(x, time, length, success)])
            let mut lines: Vec<(String, Vec<SweepPoint>)> = Vec::new();
            let mut paths: Vec<(String, Vec<Point>)> = Vec::new();
            for sv in &series_values {
                let mut points = Vec::new();
                let series_label = sv.map_or(label.clone(), |v| {
                    format!("{series_name} {}", value_text(v))
                });
                for xv in &sweep.x.values {
                    let mut table = sweep.params.clone();
                    if let (Some(a), Some(v)) = (&sweep.series, sv) {
                        table.insert(a.name.clone(), (*v).clone());
                    }
                    table.insert(sweep.x.name.clone(), xv.clone());
                    let params = merged_params(m, &sweep.planner, &table);
                    let runs = run_case(
                        m,
                        &sweep.planner,
                        &params,
                        seed_range.clone(),
                        study.goal_tolerance,
                    )
                    .map_err(bad_input)?;
                    for run in &runs {
                        csv.push_str(&csv_line(&CsvRow {
                            map: &m.name,
                            planner: &sweep.planner,
                            label: &label,
                            series: sv.map(|v| (series_name, value_text(v))),
                            x: Some((sweep.x.name.as_str(), value_text(xv))),
                            run,
                        }));
                    }
                    let ok: Vec<&Run> = runs.iter().filter(|r| r.length.is_some()).collect();
                    let mean = |f: &dyn Fn(&Run) -> Real| {
                        if ok.is_empty() {
                            Real::NAN
                        } else {
                            ok.iter().map(|r| f(r)).sum::<Real>() / ok.len() as Real
                        }
                    };
                    let (t, l) = (
                        mean(&|r| r.time_ms),
                        mean(&|r| r.length.unwrap_or(Real::NAN)),
                    );
                    let success = ok.len() as Real / runs.len() as Real;
                    let x = xv
                        .as_float()
                        .or_else(|| xv.as_integer().map(|i| i as Real))
                        .unwrap_or(Real::NAN);
                    points.push((x, t, l, success));
                    println!(
                        "| {} | {} | {} | {}/{} | {} | {} |",
                        m.name,
                        sv.map_or("-".into(), value_text),
                        value_text(xv),
                        ok.len(),
                        runs.len(),
                        if l.is_finite() {
                            format!("{l:.2}")
                        } else {
                            "-".into()
                        },
                        if t.is_finite() {
                            format!("{t:.3}")
                        } else {
                            "-".into()
                        },
                    );
                    if let Some(first) = ok.first() {
                        paths.push((
                            format!("{series_label}, {} {}", sweep.x.name, value_text(xv)),
                            first.waypoints.clone(),
                        ));
                    }
                }
                lines.push((series_label, points));
            }
            if let Some(dir) = &args.svg {
                let stem = format!("{}-{}-{}", slug(&m.name), slug(&label), slug(&sweep.x.name));
                for (metric, unit, pick) in [
                    ("time", "mean planning time (ms)", 1usize),
                    ("length", "mean path length (m)", 2),
                    ("success", "success rate", 3),
                ] {
                    let series: Vec<(String, Vec<(Real, Real)>)> = lines
                        .iter()
                        .map(|(n, pts)| {
                            let v = pts
                                .iter()
                                .map(|p| (p.0, [p.1, p.2, p.3][pick - 1]))
                                .collect();
                            (n.clone(), v)
                        })
                        .collect();
                    let title = format!("{}: {label}, {metric} against {}", m.name, sweep.x.name);
                    let svg = line_chart(&title, &sweep.x.name, unit, &series);
                    let file = dir.join(format!("{stem}-{metric}.svg"));
                    std::fs::write(&file, svg)
                        .with_context(|| format!("cannot write {}", file.display()))
                        .map_err(bad_input)?;
                }
                let mut drawing = SvgMap::new(m.map.geometry()).map(&m.map);
                for (l, w) in &paths {
                    drawing = drawing.path(w, &PathStyle::labelled(l.clone()));
                }
                let file = dir.join(format!("{stem}-paths.svg"));
                drawing
                    .start(m.start)
                    .goal(m.goal)
                    .title(format!(
                        "{}: {label}, first seed per {}",
                        m.name, sweep.x.name
                    ))
                    .save(&file)
                    .with_context(|| format!("cannot write {}", file.display()))
                    .map_err(bad_input)?;
            }
        }
    }

    if let Some(path) = &args.csv {
        std::fs::write(path, csv)
            .with_context(|| format!("cannot write {}", path.display()))
            .map_err(bad_input)?;
    }
    Ok(())
}

const COLOURS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

/// A deterministic SVG line chart: one polyline with markers per series, axes with ticks,
/// a legend. NaN points are skipped.
fn line_chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<(Real, Real)>)],
) -> String {
    let (w, h) = (760.0, 400.0);
    let (left, right, top, bottom) = (70.0, 240.0, 40.0, 50.0);
    let finite: Vec<(Real, Real)> = series
        .iter()
        .flat_map(|(_, p)| p.iter().copied())
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let (mut x0, mut x1) = finite
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), p| {
            (a.min(p.0), b.max(p.0))
        });
    let (mut y0, mut y1) = finite
        .iter()
        .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), p| {
            (a.min(p.1), b.max(p.1))
        });
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    y0 = y0.min(0.0);
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    if y1 <= y0 {
        y1 = y0 + 1.0;
    }
    y1 += 0.05 * (y1 - y0);
    let px = |x: Real| left + (x - x0) / (x1 - x0) * (w - left - right);
    let py = |y: Real| h - bottom - (y - y0) / (y1 - y0) * (h - top - bottom);
    let mut s = String::new();
    let _ = write!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n"
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">{}</text>",
        w / 2.0,
        escape(title)
    );
    let _ = writeln!(
        s,
        "<path d=\"M{l} {t} L{l} {b} L{r} {b}\" fill=\"none\" stroke=\"black\"/>",
        l = left,
        t = top,
        b = h - bottom,
        r = w - right
    );
    for i in 0..=5 {
        let fx = x0 + (x1 - x0) * i as Real / 5.0;
        let fy = y0 + (y1 - y0) * i as Real / 5.0;
        let _ = writeln!(
            s,
            "<line x1=\"{0:.1}\" y1=\"{1}\" x2=\"{0:.1}\" y2=\"{2}\" stroke=\"black\"/><text x=\"{0:.1}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>",
            px(fx),
            h - bottom,
            h - bottom + 5.0,
            h - bottom + 18.0,
            tick(fx)
        );
        let _ = writeln!(
            s,
            "<line x1=\"{0}\" y1=\"{1:.1}\" x2=\"{2}\" y2=\"{1:.1}\" stroke=\"#dddddd\"/><text x=\"{3}\" y=\"{4:.1}\" text-anchor=\"end\">{5}</text>",
            left,
            py(fy),
            w - right,
            left - 6.0,
            py(fy) + 4.0,
            tick(fy)
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
        (left + w - right) / 2.0,
        h - 12.0,
        escape(x_label)
    );
    let _ = writeln!(
        s,
        "<text x=\"16\" y=\"{0}\" text-anchor=\"middle\" transform=\"rotate(-90 16 {0})\">{1}</text>",
        (top + h - bottom) / 2.0,
        escape(y_label)
    );
    for (k, (name, points)) in series.iter().enumerate() {
        let colour = COLOURS[k % COLOURS.len()];
        let pts: Vec<(Real, Real)> = points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        if !pts.is_empty() {
            let d: Vec<String> = pts
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    format!(
                        "{}{:.1} {:.1}",
                        if i == 0 { "M" } else { "L" },
                        px(p.0),
                        py(p.1)
                    )
                })
                .collect();
            let _ = writeln!(
                s,
                "<path d=\"{}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\"/>",
                d.join(" ")
            );
            for p in &pts {
                let _ = writeln!(
                    s,
                    "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"3\" fill=\"{colour}\"/>",
                    px(p.0),
                    py(p.1)
                );
            }
        }
        let ly = top + 16.0 * k as Real;
        let _ = writeln!(
            s,
            "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{colour}\" stroke-width=\"2\"/><text x=\"{3}\" y=\"{4}\">{5}</text>",
            w - right + 10.0,
            ly,
            w - right + 30.0,
            w - right + 35.0,
            ly + 4.0,
            escape(name)
        );
    }
    s.push_str("</svg>\n");
    s
}

fn tick(v: Real) -> String {
    if v.abs() >= 100.0 || v == v.round() {
        format!("{v:.0}")
    } else if v.abs() >= 1.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.3}")
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
