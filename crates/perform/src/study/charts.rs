//! The study's SVG figures: per map, the first successful seed's path of every planner;
//! per map and sweep, mean time, mean length and success rate against the swept parameter,
//! and the swept cases' paths.

use super::results::{CaseResult, CaseSummary, StudyResults, SweepMap, SweepResult};
use super::runner::{Study, StudyMap};
use crate::PerformError;
use crate::figures::{Figure, slug};
use crate::report::write_atomically;
use grid::svg::{PathStyle, SvgMap};
use grid::{Point, Real};
use std::fmt::Write as _;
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

fn paths_figure(m: &StudyMap, paths: &[(&str, &[Point])], name: String, title: String) -> Figure {
    let mut drawing = SvgMap::new(m.map().geometry()).map(m.map());
    for (label, waypoints) in paths {
        drawing = drawing.path(waypoints, &PathStyle::labelled(*label));
    }
    Figure {
        name,
        svg: drawing
            .start(m.start())
            .goal(m.goal())
            .title(title)
            .render(),
    }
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
    for chart in &SWEEP_CHARTS {
        let series: Vec<Series> = sm
            .lines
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
        let title = format!(
            "{}: {}, {metric} against {}",
            m.name(),
            sweep.label,
            sweep.x
        );
        out.push(Figure {
            name: format!("{stem}-{metric}.svg"),
            svg: line_chart(&title, &sweep.x, chart.unit, &series),
        });
    }
    let labels: Vec<(String, &[Point])> = sm
        .lines
        .iter()
        .flat_map(|line| line.cases.iter().map(move |c| (line, c)))
        .filter_map(|(line, c)| {
            let x = c.x.as_ref().map_or(String::new(), |x| x.value_text());
            Some((format!("{}, {} {x}", line.label, sweep.x), first_path(c)?))
        })
        .collect();
    let paths: Vec<(&str, &[Point])> = labels.iter().map(|(l, w)| (l.as_str(), *w)).collect();
    out.push(paths_figure(
        m,
        &paths,
        format!("{stem}-paths.svg"),
        format!("{}: {}, first seed per {}", m.name(), sweep.label, sweep.x),
    ));
    out
}

/// One of a sweep's charts: the metric (in the title and file name), the y axis label and
/// the value of a case (NaN for none, which the chart skips).
struct SweepChart {
    metric: &'static str,
    unit: &'static str,
    value: fn(&CaseSummary) -> Real,
}

const SWEEP_CHARTS: [SweepChart; 3] = [
    SweepChart {
        metric: "time",
        unit: "mean planning time (ms)",
        value: |s| s.time_ms.map_or(Real::NAN, |t| t.mean),
    },
    SweepChart {
        metric: "length",
        unit: "mean path length (m)",
        value: |s| s.length.map_or(Real::NAN, |l| l.mean),
    },
    SweepChart {
        metric: "success",
        unit: "success rate",
        value: CaseSummary::success_rate,
    },
];

/// One chart line: a legend label and its `(x, y)` points (NaN points are skipped).
struct Series {
    label: String,
    points: Vec<(Real, Real)>,
}

/// Line colours, in series order.
const COLOURS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

/// The plot area of a line chart and its data ranges.
struct Frame {
    w: Real,
    h: Real,
    left: Real,
    right: Real,
    top: Real,
    bottom: Real,
    x: [Real; 2],
    y: [Real; 2],
}

impl Frame {
    /// A 760 x 400 frame whose ranges cover every finite point, the y range from 0 (or
    /// below) with 5 % headroom; a unit range where there is nothing to cover.
    fn covering(series: &[Series]) -> Frame {
        let finite: Vec<(Real, Real)> = series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let range = |pick: fn(&(Real, Real)) -> Real| {
            finite
                .iter()
                .map(pick)
                .fold((Real::INFINITY, Real::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                })
        };
        let (mut x0, mut x1) = range(|p| p.0);
        let (mut y0, mut y1) = range(|p| p.1);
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
        Frame {
            w: 760.0,
            h: 400.0,
            left: 70.0,
            right: 240.0,
            top: 40.0,
            bottom: 50.0,
            x: [x0, x1],
            y: [y0, y1],
        }
    }

    fn px(&self, x: Real) -> Real {
        self.left + (x - self.x[0]) / (self.x[1] - self.x[0]) * (self.w - self.left - self.right)
    }

    fn py(&self, y: Real) -> Real {
        self.h
            - self.bottom
            - (y - self.y[0]) / (self.y[1] - self.y[0]) * (self.h - self.top - self.bottom)
    }
}

/// A deterministic SVG line chart: one polyline with markers per series, axes with six
/// evenly spaced ticks, a legend.
fn line_chart(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> String {
    let f = Frame::covering(series);
    let mut s = String::new();
    // Cannot fail, here and below: writing to a String.
    let _ = write!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n",
        w = f.w,
        h = f.h
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">{}</text>",
        f.w / 2.0,
        escape(title)
    );
    axes(&mut s, &f, x_label, y_label);
    for (k, one) in series.iter().enumerate() {
        series_lines(&mut s, &f, k, one);
    }
    s.push_str("</svg>\n");
    s
}

/// The axis lines, ticks with their labels and horizontal grid lines, and the axis labels.
fn axes(s: &mut String, f: &Frame, x_label: &str, y_label: &str) {
    let (w, h) = (f.w, f.h);
    let _ = writeln!(
        s,
        "<path d=\"M{l} {t} L{l} {b} L{r} {b}\" fill=\"none\" stroke=\"black\"/>",
        l = f.left,
        t = f.top,
        b = h - f.bottom,
        r = w - f.right
    );
    for i in 0..=5 {
        let fx = f.x[0] + (f.x[1] - f.x[0]) * i as Real / 5.0;
        let fy = f.y[0] + (f.y[1] - f.y[0]) * i as Real / 5.0;
        let _ = writeln!(
            s,
            "<line x1=\"{0:.1}\" y1=\"{1}\" x2=\"{0:.1}\" y2=\"{2}\" stroke=\"black\"/><text x=\"{0:.1}\" y=\"{3}\" text-anchor=\"middle\">{4}</text>",
            f.px(fx),
            h - f.bottom,
            h - f.bottom + 5.0,
            h - f.bottom + 18.0,
            tick(fx)
        );
        let _ = writeln!(
            s,
            "<line x1=\"{0}\" y1=\"{1:.1}\" x2=\"{2}\" y2=\"{1:.1}\" stroke=\"#dddddd\"/><text x=\"{3}\" y=\"{4:.1}\" text-anchor=\"end\">{5}</text>",
            f.left,
            f.py(fy),
            w - f.right,
            f.left - 6.0,
            f.py(fy) + 4.0,
            tick(fy)
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
        (f.left + w - f.right) / 2.0,
        h - 12.0,
        escape(x_label)
    );
    let _ = writeln!(
        s,
        "<text x=\"16\" y=\"{0}\" text-anchor=\"middle\" transform=\"rotate(-90 16 {0})\">{1}</text>",
        (f.top + h - f.bottom) / 2.0,
        escape(y_label)
    );
}

/// Series `k`: its polyline and markers (finite points only) and its legend entry.
fn series_lines(s: &mut String, f: &Frame, k: usize, series: &Series) {
    let colour = COLOURS[k % COLOURS.len()];
    let pts: Vec<(Real, Real)> = series
        .points
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    if !pts.is_empty() {
        let d: Vec<String> = pts
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let step = if i == 0 { "M" } else { "L" };
                format!("{step}{:.1} {:.1}", f.px(p.0), f.py(p.1))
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
                f.px(p.0),
                f.py(p.1)
            );
        }
    }
    let ly = f.top + 16.0 * k as Real;
    let _ = writeln!(
        s,
        "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{colour}\" stroke-width=\"2\"/><text x=\"{3}\" y=\"{4}\">{5}</text>",
        f.w - f.right + 10.0,
        ly,
        f.w - f.right + 30.0,
        f.w - f.right + 35.0,
        ly + 4.0,
        escape(&series.label)
    );
}

/// A tick label: whole numbers and values from 100 up without decimals, from 1 up with
/// one, smaller values with three.
fn tick(v: Real) -> String {
    if v.abs() >= 100.0 || v == v.round() {
        format!("{v:.0}")
    } else if v.abs() >= 1.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.3}")
    }
}

/// `s` with the characters XML text cannot hold escaped.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_drop_decimals_as_values_grow() {
        assert_eq!(tick(250.4), "250");
        assert_eq!(tick(3.0), "3");
        assert_eq!(tick(2.25), "2.2");
        assert_eq!(tick(0.125), "0.125");
    }

    #[test]
    fn the_frame_starts_y_at_zero_with_headroom() {
        let series = [Series {
            label: "a".into(),
            points: vec![(1.0, 2.0), (3.0, 4.0), (Real::NAN, 9.0)],
        }];
        let f = Frame::covering(&series);
        assert_eq!((f.x, f.y), ([1.0, 3.0], [0.0, 4.2]));
        // The plot area spans 70 .. 520 px across and 350 .. 40 px up.
        assert_eq!((f.px(1.0), f.px(3.0)), (70.0, 520.0));
        assert!((f.py(0.0) - 350.0).abs() < 1e-9 && (f.py(4.2) - 40.0).abs() < 1e-9);
    }

    #[test]
    fn labels_are_escaped() {
        assert_eq!(escape("a<b & c>"), "a&lt;b &amp; c&gt;");
    }
}
