//! The study's SVG figures: per map, the first successful seed's path of every planner;
//! per map and sweep, mean time, mean length and success rate against the swept parameter
//! with error bars of one standard deviation over the seeds and a cross where no seed
//! succeeded, and the swept cases' paths. No chart draws more than [`MAX_SERIES`] series:
//! more lines are split into numbered charts, and a paths figure with more cases becomes
//! panels, one per swept value, sharing one legend.

use super::results::{CaseResult, CaseSummary, StudyResults, SweepMap, SweepResult};
use super::runner::{Study, StudyMap};
use crate::PerformError;
use crate::figures::chart::Chart;
use crate::figures::{Figure, slug};
use crate::report::write_atomically;
use grid::plot::{MAX_SERIES, Swatch, chunks};
use grid::svg::{PALETTE, PathStyle, SvgMap};
use grid::{Point, Real};
use std::path::Path;

/// Every figure of a study run, named as files: `{map}-paths.svg` for the planner table's
/// maps with at least one path, and for each sweep and map
/// `{map}-{label}-{x}-{time,length,success,paths}.svg` (names through [`slug`]).
pub fn figures(study: &Study, results: &StudyResults) -> Vec<Figure> {
    let mut out = Vec::new();
    for (index, m) in study.maps().iter().enumerate() {
        let firsts: Vec<(&str, &[Point])> = results
            .table
            .iter()
            .filter(|c| c.map == index)
            .filter_map(|c| Some((c.label.as_str(), first_path(c)?)))
            .collect();
        if !firsts.is_empty() {
            out.push(paths_figure(
                m,
                &firsts,
                format!("{}-paths.svg", slug(m.name())),
                format!("{}: first seed of each planner", m.name()),
            ));
        }
    }
    for sweep in &results.sweeps {
        for sm in &sweep.maps {
            out.extend(sweep_figures(&study.maps()[sm.map], sweep, sm));
        }
    }
    out
}

/// Writes `figures` into `dir` (created if missing), each file atomically.
///
/// # Errors
/// [`PerformError::Io`] if the directory or a file cannot be written.
pub fn write_figures(dir: &Path, figures: &[Figure]) -> Result<(), PerformError> {
    std::fs::create_dir_all(dir).map_err(|source| PerformError::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    for f in figures {
        write_atomically(&dir.join(&f.name), |tmp| {
            std::fs::write(tmp, f.svg.as_bytes())
        })?;
    }
    Ok(())
}

fn first_path(case: &CaseResult) -> Option<&[Point]> {
    case.first_success().map(|r| r.waypoints.as_slice())
}

/// The map with `paths` (label, colour, waypoints), the start and the goal; for a panel
/// (`small`), 360 pixels on the map's longer side.
fn paths_drawing(
    m: &StudyMap,
    paths: &[(&str, &str, &[Point])],
    title: String,
    small: bool,
) -> SvgMap {
    let mut drawing = SvgMap::new(m.map().geometry());
    if small {
        let (lo, hi) = m.map().geometry().bounds();
        drawing = drawing.scale(360.0 / (hi.x - lo.x).max(hi.y - lo.y));
    }
    let mut drawing = drawing.map(m.map());
    for (label, colour, waypoints) in paths {
        drawing = drawing.path(waypoints, &PathStyle::labelled(*label).colour(*colour));
    }
    drawing.start(m.start()).goal(m.goal()).title(title)
}

fn paths_figure(m: &StudyMap, paths: &[(&str, &[Point])], name: String, title: String) -> Figure {
    let coloured: Vec<(&str, &str, &[Point])> = paths
        .iter()
        .enumerate()
        .map(|(k, (l, w))| (*l, PALETTE[k % PALETTE.len()], *w))
        .collect();
    let groups = chunks(coloured.len(), MAX_SERIES);
    let svg = if groups.len() <= 1 {
        paths_drawing(m, &coloured, title, false).render()
    } else {
        let panels: Vec<SvgMap> = groups
            .iter()
            .map(|g| {
                let recoloured: Vec<_> = coloured[g.clone()]
                    .iter()
                    .enumerate()
                    .map(|(k, (l, _, w))| (*l, PALETTE[k], *w))
                    .collect();
                let heading = format!("{} to {}", g.start + 1, g.end);
                paths_drawing(m, &recoloured, heading, true)
            })
            .collect();
        SvgMap::panels(&title, &panels, 4)
    };
    Figure { name, svg }
}

/// The three charts and the paths of one sweep on one map.
fn sweep_figures(m: &StudyMap, sweep: &SweepResult, sm: &SweepMap) -> Vec<Figure> {
    let stem = format!(
        "{}-{}-{}",
        slug(m.name()),
        slug(&sweep.label),
        slug(&sweep.x)
    );
    let mut out = Vec::new();
    let groups = chunks(sm.lines.len(), MAX_SERIES);
    for chart in &SWEEP_CHARTS {
        for (g, range) in groups.iter().enumerate() {
            let series: Vec<Series> = sm.lines[range.clone()]
                .iter()
                .map(|line| Series {
                    label: line.label.clone(),
                    points: line
                        .cases
                        .iter()
                        .map(|c| {
                            let x = c.x.as_ref().and_then(|x| x.as_real());
                            (x.unwrap_or(Real::NAN), (chart.value)(&c.summary()))
                        })
                        .collect(),
                })
                .collect();
            let metric = chart.metric;
            let mut title = format!(
                "{}: {}, {metric} against {}",
                m.name(),
                sweep.label,
                sweep.x
            );
            let mut name = format!("{stem}-{metric}.svg");
            if groups.len() > 1 {
                title.push_str(&format!(" ({} of {})", g + 1, groups.len()));
                name = format!("{stem}-{metric}-{}.svg", g + 1);
            }
            out.push(Figure {
                name,
                svg: line_chart(&title, &sweep.x, chart, &series),
            });
        }
    }
    out.push(sweep_paths(m, sweep, sm, &stem));
    out
}

/// The first seed's path of every case of a sweep: one drawing if there are at most
/// [`MAX_SERIES`] cases; otherwise one panel per swept value, a colour per line (the same in
/// every panel), or for a sweep of one line panels of at most that many values.
fn sweep_paths(m: &StudyMap, sweep: &SweepResult, sm: &SweepMap, stem: &str) -> Figure {
    let name = format!("{stem}-paths.svg");
    let title = format!("{}: {}, first seed per {}", m.name(), sweep.label, sweep.x);
    let x_text = |c: &CaseResult| c.x.as_ref().map_or(String::new(), |x| x.value_text());
    let cases: usize = sm.lines.iter().map(|l| l.cases.len()).sum();
    if cases <= MAX_SERIES || sm.lines.len() > MAX_SERIES || sm.lines.len() == 1 {
        let labels: Vec<(String, &[Point])> = sm
            .lines
            .iter()
            .flat_map(|line| line.cases.iter().map(move |c| (line, c)))
            .filter_map(|(line, c)| {
                let label = if sm.lines.len() == 1 {
                    format!("{} {}", sweep.x, x_text(c))
                } else {
                    format!("{}, {} {}", line.label, sweep.x, x_text(c))
                };
                Some((label, first_path(c)?))
            })
            .collect();
        let paths: Vec<(&str, &[Point])> = labels.iter().map(|(l, w)| (l.as_str(), *w)).collect();
        return paths_figure(m, &paths, name, title);
    }
    // One panel per swept value (the k-th case of every line), a colour per line.
    let values = sm.lines.iter().map(|l| l.cases.len()).max().unwrap_or(0);
    let panels: Vec<SvgMap> = (0..values)
        .map(|k| {
            let paths: Vec<(&str, &str, &[Point])> = sm
                .lines
                .iter()
                .enumerate()
                .filter_map(|(i, line)| {
                    let c = line.cases.get(k)?;
                    Some((line.label.as_str(), PALETTE[i], first_path(c)?))
                })
                .collect();
            let heading = sm.lines.iter().find_map(|l| l.cases.get(k)).map_or_else(
                || format!("case {}", k + 1),
                |c| format!("{} {}", sweep.x, x_text(c)),
            );
            let mut d = paths_drawing(m, &paths, heading, true);
            for (i, line) in sm.lines.iter().enumerate() {
                d = d.key(Swatch::line(PALETTE[i], false), line.label.clone());
            }
            d
        })
        .collect();
    Figure {
        name,
        svg: SvgMap::facets(&title, &panels, 5),
    }
}

/// One of a sweep's charts: the metric (in the title and file name), the y axis label, the
/// value of a case (NaN for none, drawn as a failed point) and its spread over the seeds
/// (one standard deviation either side).
struct SweepChart {
    metric: &'static str,
    unit: &'static str,
    value: fn(&CaseSummary) -> (Real, Real),
    /// The y range the values cannot leave (a rate stays in 0 to 1).
    clamp: [Real; 2],
}

/// The sample standard deviation of a case's successes (1) and failures (0).
fn success_sd(s: &CaseSummary) -> Real {
    let (n, p) = (s.runs as Real, s.success_rate());
    if s.runs > 1 {
        (p * (1.0 - p) * n / (n - 1.0)).sqrt()
    } else {
        0.0
    }
}

const SWEEP_CHARTS: [SweepChart; 3] = [
    SweepChart {
        metric: "time",
        unit: "mean planning time (ms)",
        value: |s| s.time_ms.map_or((Real::NAN, 0.0), |t| (t.mean, t.sd)),
        clamp: [0.0, Real::INFINITY],
    },
    SweepChart {
        metric: "length",
        unit: "mean path length (m)",
        value: |s| s.length.map_or((Real::NAN, 0.0), |l| (l.mean, l.sd)),
        clamp: [0.0, Real::INFINITY],
    },
    SweepChart {
        metric: "success",
        unit: "success rate (0-1)",
        value: |s| (s.success_rate(), success_sd(s)),
        clamp: [0.0, 1.0],
    },
];

/// One chart line: a legend label and its `(x, (mean, sd))` points; a NaN mean is a case
/// without a value (no seed succeeded), drawn as a cross.
struct Series {
    label: String,
    points: Vec<(Real, (Real, Real))>,
}

/// The data ranges of a line chart: x over every finite point, y from 0 (or below) to the
/// highest mean plus its spread with 5 % headroom; a unit range where there is nothing.
fn ranges(series: &[Series], clamp: [Real; 2]) -> ([Real; 2], [Real; 2]) {
    let mut x = [Real::INFINITY, Real::NEG_INFINITY];
    let mut y = [0.0, Real::NEG_INFINITY];
    for (px, (mean, sd)) in series.iter().flat_map(|s| s.points.iter().copied()) {
        if !px.is_finite() {
            continue;
        }
        x = [x[0].min(px), x[1].max(px)];
        if mean.is_finite() {
            let sd = if sd.is_finite() { sd } else { 0.0 };
            y = [y[0].min(mean - sd), y[1].max((mean + sd).min(clamp[1]))];
        }
    }
    y[0] = y[0].max(clamp[0].min(0.0));
    if !(x[0].is_finite() && x[1].is_finite()) {
        x = [0.0, 1.0];
    }
    if x[1] <= x[0] {
        x[1] = x[0] + 1.0;
    }
    // 3 % either side, so the first and last markers and error bars sit inside the frame.
    let pad = 0.03 * (x[1] - x[0]);
    x = [x[0] - pad, x[1] + pad];
    if !y[1].is_finite() || y[1] <= y[0] {
        y[1] = y[0] + 1.0;
    }
    y[1] += 0.05 * (y[1] - y[0]);
    (x, y)
}

/// The swept parameter with its unit: planner distances are in metres, node and iteration
/// budgets are counts.
fn x_axis_label(name: &str) -> String {
    if name.contains("distance") || name.contains("radius") || name.ends_with("step") {
        format!("{name} (m)")
    } else if [
        "nodes",
        "iterations",
        "samples",
        "neighbors",
        "connectivity",
    ]
    .contains(&name)
    {
        format!("{name} (count)")
    } else {
        name.to_string()
    }
}

/// A line chart of a sweep: per series (at most [`MAX_SERIES`]) a line through the means
/// with a marker and an error bar of one standard deviation over the seeds at each point,
/// a cross on the x axis where no seed succeeded; round ticks, the legend right of the plot.
fn line_chart(title: &str, x_label: &str, spec: &SweepChart, series: &[Series]) -> String {
    let (xr, yr) = ranges(series, spec.clamp);
    let mut chart = Chart::new(title, xr, yr, &x_axis_label(x_label), spec.unit);
    // Series at the same x are moved 4 px apart, so their error bars do not hide each other.
    let px_to_x = (xr[1] - xr[0]) / (chart.w - chart.left - chart.right);
    let dodge = |k: usize| (k as Real - (series.len() as Real - 1.0) / 2.0) * 4.0 * px_to_x;
    chart.w = 760.0;
    chart.left = 72.0;
    let mut failed = false;
    for (k, one) in series.iter().enumerate() {
        let colour = PALETTE[k % PALETTE.len()];
        let pts: Vec<(Real, Real, Real)> = one
            .points
            .iter()
            .filter(|p| p.0.is_finite() && p.1.0.is_finite())
            .map(|&(x, (m, sd))| (x + dodge(k), m, if sd.is_finite() { sd } else { 0.0 }))
            .collect();
        let (xs, ms): (Vec<Real>, Vec<Real>) = pts.iter().map(|p| (p.0, p.1)).unzip();
        chart.line(&xs, &ms, colour, 2.0, false);
        for &(x, m, sd) in &pts {
            if sd > 0.0 {
                let lo = (m - sd).max(spec.clamp[0]);
                let hi = (m + sd).min(spec.clamp[1]);
                chart.error_bar(x, lo, hi, colour);
            }
        }
        chart.dots(&xs, &ms, colour);
        for &(x, _) in one
            .points
            .iter()
            .filter(|p| p.0.is_finite() && !p.1.0.is_finite())
        {
            chart.cross(
                x,
                yr[0],
                colour,
                &format!("{}: no seed succeeded", one.label),
            );
            failed = true;
        }
        chart.legend.push(
            Swatch::Line {
                colour: colour.into(),
                dashed: false,
                halo: false,
            },
            one.label.clone(),
        );
    }
    chart.legend.push(
        Swatch::ErrorBar {
            colour: "#444444".into(),
        },
        "one standard deviation over the seeds",
    );
    if failed {
        chart.legend.push(
            Swatch::Cross {
                colour: "#444444".into(),
            },
            "no seed succeeded (no value)",
        );
    }
    chart.render()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_range_starts_y_at_zero_and_covers_the_spread() {
        let series = [Series {
            label: "a".into(),
            points: vec![
                (1.0, (2.0, 1.0)),
                (3.0, (4.0, 0.0)),
                (Real::NAN, (9.0, 0.0)),
            ],
        }];
        // y: 0 up to 4 (the 2 + 1 bar is lower), with 5 % headroom: 4.2.
        let (x, y) = ranges(&series, [0.0, Real::INFINITY]);
        // x: 1 to 3 and 3 % of the span (0.06) either side.
        assert!(
            (x[0] - 0.94).abs() < 1e-12 && (x[1] - 3.06).abs() < 1e-12,
            "{x:?}"
        );
        assert!(
            (y[0] - 0.0).abs() < 1e-12 && (y[1] - 4.2).abs() < 1e-12,
            "{y:?}"
        );
        // A rate's bar is cut at 1: 0.9 + 0.3 reaches 1, then 5 % headroom.
        let rate = [Series {
            label: "r".into(),
            points: vec![(1.0, (0.9, 0.3))],
        }];
        let (_, y) = ranges(&rate, [0.0, 1.0]);
        assert!((y[1] - 1.05).abs() < 1e-12, "{y:?}");
    }

    #[test]
    fn a_case_of_one_run_has_no_spread_of_success() {
        let s = CaseSummary {
            successes: 1,
            runs: 1,
            length: None,
            time_ms: None,
        };
        assert_eq!(success_sd(&s), 0.0);
        // 3 of 4: p = 0.75, sd = sqrt(0.75 * 0.25 * 4 / 3) = 0.5.
        let s = CaseSummary {
            successes: 3,
            runs: 4,
            length: None,
            time_ms: None,
        };
        assert!((success_sd(&s) - 0.5).abs() < 1e-12);
    }
}
