//! SVG figures of a run: the map with every path (dissertation figures 7.9, 7.15, 7.19,
//! 8.5), each fuzzy input's sets with their footprint of uncertainty shaded and the runs'
//! values marked (figures 7.2, 7.3), the score surface of a two-input system with each run
//! marked (figures 7.8, 7.14, 7.18) and the aggregated output set with cL, cR and y (figures
//! 7.11, 7.12).
//!
//! Drawings are deterministic: the same inputs give the same bytes.

use crate::evaluate::ItemScore;
use crate::result::{RunResult, RunSet};
use crate::scenario::{ScoreSpec, ScoredItem};
use crate::{PerformError, Scenario};
use grid::Point;
use grid::svg::{PALETTE, PathStyle, SvgMap};
use it2fuzzy::System;
use svg::Document;
use svg::node::element::{Group, Line, Polygon, Polyline, Rectangle, Text, Title};

/// A figure: file name (no directory) and SVG text.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// File name, e.g. `"paths-0.svg"`.
    pub name: String,
    /// The SVG document.
    pub svg: String,
}

fn num(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" { "0".into() } else { s }
}

/// A file-name-safe form of `s`: lowercase letters, digits and dashes.
pub fn slug(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    let t = out.trim_matches('-').to_string();
    if t.is_empty() { "x".into() } else { t }
}

/// "Nice" tick positions covering `[lo, hi]`.
fn ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return vec![lo];
    }
    let raw = span / 5.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| span / s <= 6.0)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() * step;
    let mut out = Vec::new();
    let mut v = first;
    while v <= hi + 1e-9 * span {
        out.push(if v.abs() < 1e-12 * span { 0.0 } else { v });
        v += step;
    }
    out
}

/// A plot area with data coordinates.
struct Chart {
    w: f64,
    h: f64,
    left: f64,
    right: f64,
    top: f64,
    bottom: f64,
    x: [f64; 2],
    y: [f64; 2],
    body: Group,
    legend: Vec<(String, String, bool)>,
    title: String,
    xlabel: String,
    ylabel: String,
}

impl Chart {
    fn new(title: &str, x: [f64; 2], y: [f64; 2], xlabel: &str, ylabel: &str) -> Chart {
        Chart {
            w: 640.0,
            h: 400.0,
            left: 64.0,
            right: 24.0,
            top: 40.0,
            bottom: 52.0,
            x,
            y,
            body: Group::new(),
            legend: Vec::new(),
            title: title.into(),
            xlabel: xlabel.into(),
            ylabel: ylabel.into(),
        }
    }

    fn px(&self, x: f64) -> f64 {
        let t = (x - self.x[0]) / (self.x[1] - self.x[0]);
        self.left + t * (self.w - self.left - self.right)
    }

    fn py(&self, y: f64) -> f64 {
        let t = (y - self.y[0]) / (self.y[1] - self.y[0]);
        self.h - self.bottom - t * (self.h - self.top - self.bottom)
    }

    fn points(&self, xs: &[f64], ys: &[f64]) -> String {
        xs.iter()
            .zip(ys)
            .map(|(&x, &y)| format!("{},{}", num(self.px(x)), num(self.py(y))))
            .collect::<Vec<_>>()
            .join(" ")
    }

    fn line(&mut self, xs: &[f64], ys: &[f64], colour: &str, width: f64, dashed: bool) {
        let mut l = Polyline::new()
            .set("points", self.points(xs, ys))
            .set("fill", "none")
            .set("stroke", colour)
            .set("stroke-width", num(width));
        if dashed {
            l = l.set("stroke-dasharray", "6 3");
        }
        self.body = std::mem::take(&mut self.body).add(l);
    }

    fn band(&mut self, xs: &[f64], lower: &[f64], upper: &[f64], colour: &str) {
        let mut pts: Vec<String> = xs
            .iter()
            .zip(upper)
            .map(|(&x, &y)| format!("{},{}", num(self.px(x)), num(self.py(y))))
            .collect();
        pts.extend(
            xs.iter()
                .zip(lower)
                .rev()
                .map(|(&x, &y)| format!("{},{}", num(self.px(x)), num(self.py(y)))),
        );
        let p = Polygon::new()
            .set("points", pts.join(" "))
            .set("fill", colour)
            .set("fill-opacity", 0.3)
            .set("stroke", "none");
        self.body = std::mem::take(&mut self.body).add(p);
    }

    /// A vertical line with its label on text row `row` (0 = top), so close lines'
    /// labels do not overlap.
    fn vline_row(&mut self, x: f64, colour: &str, dashed: bool, label: &str, row: usize) {
        let mut l = Line::new()
            .set("x1", num(self.px(x)))
            .set("x2", num(self.px(x)))
            .set("y1", num(self.py(self.y[0])))
            .set("y2", num(self.py(self.y[1])))
            .set("stroke", colour)
            .set("stroke-width", 1.5);
        if dashed {
            l = l.set("stroke-dasharray", "4 3");
        }
        let t = Text::new(label.to_string())
            .set("x", num(self.px(x) + 3.0))
            .set("y", num(self.py(self.y[1]) + 12.0 + 13.0 * row as f64))
            .set("fill", colour)
            .set("font-size", 11);
        self.body = std::mem::take(&mut self.body)
            .add(l.add(Title::new(label.to_string())))
            .add(t);
    }

    fn marker(&mut self, x: f64, y: f64, colour: &str, label: &str) {
        let (cx, cy) = (self.px(x), self.py(y));
        let m = Polygon::new()
            .set(
                "points",
                format!(
                    "{},{} {},{} {},{} {},{}",
                    num(cx),
                    num(cy - 6.0),
                    num(cx + 6.0),
                    num(cy),
                    num(cx),
                    num(cy + 6.0),
                    num(cx - 6.0),
                    num(cy)
                ),
            )
            .set("fill", colour)
            .set("stroke", "#ffffff")
            .set("stroke-width", 1)
            .add(Title::new(label.to_string()));
        let t = Text::new(label.to_string())
            .set("x", num(cx + 8.0))
            .set("y", num(cy - 6.0))
            .set("fill", "#000000")
            .set("font-size", 11);
        self.body = std::mem::take(&mut self.body).add(m).add(t);
    }

    fn rect(&mut self, x0: f64, y0: f64, x1: f64, y1: f64, fill: &str) {
        let (a, b) = (self.px(x0), self.px(x1));
        let (c, d) = (self.py(y1), self.py(y0));
        let r = Rectangle::new()
            .set("x", num(a.min(b)))
            .set("y", num(c.min(d)))
            .set("width", num((b - a).abs() + 0.5))
            .set("height", num((d - c).abs() + 0.5))
            .set("fill", fill)
            .set("stroke", "none");
        self.body = std::mem::take(&mut self.body).add(r);
    }

    fn render(mut self) -> String {
        if !self.legend.is_empty() {
            // The legend sits in a right margin of its own.
            let widest = self
                .legend
                .iter()
                .map(|l| l.0.chars().count())
                .max()
                .unwrap_or(0) as f64;
            let extra = 44.0 + 7.0 * widest;
            self.w += extra;
            self.right += extra;
        }
        let mut doc = Document::new()
            .set("xmlns", "http://www.w3.org/2000/svg")
            .set("width", num(self.w))
            .set("height", num(self.h))
            .set("viewBox", format!("0 0 {} {}", num(self.w), num(self.h)))
            .set("font-family", "sans-serif")
            .set("font-size", 12)
            .add(Title::new(self.title.clone()))
            .add(
                Rectangle::new()
                    .set("width", num(self.w))
                    .set("height", num(self.h))
                    .set("fill", "#ffffff"),
            );
        let axes = self.axes();
        let legend = (!self.legend.is_empty()).then(|| self.legend_group());
        doc = doc.add(self.body).add(axes);
        if let Some(g) = legend {
            doc = doc.add(g);
        }
        doc.to_string()
    }

    /// The frame, ticks, axis labels and title.
    fn axes(&self) -> Group {
        let (x0, x1) = (self.px(self.x[0]), self.px(self.x[1]));
        let (y0, y1) = (self.py(self.y[0]), self.py(self.y[1]));
        let mut axes = Group::new().set("class", "axes");
        axes = axes.add(
            Rectangle::new()
                .set("x", num(x0))
                .set("y", num(y1))
                .set("width", num(x1 - x0))
                .set("height", num(y0 - y1))
                .set("fill", "none")
                .set("stroke", "#000000"),
        );
        for t in ticks(self.x[0], self.x[1]) {
            let x = self.px(t);
            axes = axes
                .add(
                    Line::new()
                        .set("x1", num(x))
                        .set("x2", num(x))
                        .set("y1", num(y0))
                        .set("y2", num(y0 + 5.0))
                        .set("stroke", "#000000"),
                )
                .add(
                    Text::new(num(t))
                        .set("x", num(x))
                        .set("y", num(y0 + 18.0))
                        .set("text-anchor", "middle"),
                );
        }
        for t in ticks(self.y[0], self.y[1]) {
            let y = self.py(t);
            axes = axes
                .add(
                    Line::new()
                        .set("x1", num(x0 - 5.0))
                        .set("x2", num(x0))
                        .set("y1", num(y))
                        .set("y2", num(y))
                        .set("stroke", "#000000"),
                )
                .add(
                    Text::new(num(t))
                        .set("x", num(x0 - 8.0))
                        .set("y", num(y + 4.0))
                        .set("text-anchor", "end"),
                );
        }
        axes = axes
            .add(
                Text::new(self.xlabel.clone())
                    .set("x", num((x0 + x1) / 2.0))
                    .set("y", num(self.h - 12.0))
                    .set("text-anchor", "middle"),
            )
            .add(
                Text::new(self.ylabel.clone())
                    .set("x", 16)
                    .set("y", num((y0 + y1) / 2.0))
                    .set("text-anchor", "middle")
                    .set(
                        "transform",
                        format!("rotate(-90 16 {})", num((y0 + y1) / 2.0)),
                    ),
            )
            .add(
                Text::new(self.title.clone())
                    .set("x", num(self.w / 2.0))
                    .set("y", 22)
                    .set("text-anchor", "middle")
                    .set("font-size", 14),
            );
        axes
    }

    /// The legend, in the right margin.
    fn legend_group(&self) -> Group {
        let mut g = Group::new().set("class", "legend");
        for (k, (label, colour, dashed)) in self.legend.iter().enumerate() {
            let y = self.top + 14.0 + 16.0 * k as f64;
            let x = self.w - self.right + 12.0;
            let mut l = Line::new()
                .set("x1", num(x))
                .set("x2", num(x + 22.0))
                .set("y1", num(y - 4.0))
                .set("y2", num(y - 4.0))
                .set("stroke", colour.clone())
                .set("stroke-width", 3);
            if *dashed {
                l = l.set("stroke-dasharray", "4 3");
            }
            g = g.add(l).add(
                Text::new(label.clone())
                    .set("x", num(x + 28.0))
                    .set("y", num(y)),
            );
        }
        g
    }
}

/// A colour from a perceptually ordered map (viridis stops) for `t` in [0, 1].
fn colour_map(t: f64) -> String {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [68.0, 1.0, 84.0]),
        (0.25, [59.0, 82.0, 139.0]),
        (0.5, [33.0, 145.0, 140.0]),
        (0.75, [94.0, 201.0, 98.0]),
        (1.0, [253.0, 231.0, 37.0]),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let k = STOPS
        .windows(2)
        .position(|w| t <= w[1].0)
        .unwrap_or(STOPS.len() - 2);
    let (t0, c0) = STOPS[k];
    let (t1, c1) = STOPS[k + 1];
    let f = (t - t0) / (t1 - t0);
    let c: Vec<u8> = (0..3)
        .map(|i| (c0[i] + f * (c1[i] - c0[i])).round() as u8)
        .collect();
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// The map with every run's trajectory of one instance (and the first plan of each task
/// dashed), unknown obstacles drawn in orange.
pub fn paths_figure(scenario: &Scenario, set: &RunSet, instance: u32) -> Option<Figure> {
    let map = scenario.map.as_ref()?;
    let mut fig = SvgMap::new(map.geometry())
        .title(format!("{}: paths (instance {instance})", scenario.name))
        .map(map);
    let unknown: Vec<_> = scenario
        .obstacles
        .iter()
        .filter(|o| !o.known)
        .map(|o| o.shape.clone())
        .collect();
    let known: Vec<_> = scenario
        .obstacles
        .iter()
        .filter(|o| o.known)
        .map(|o| o.shape.clone())
        .collect();
    fig = fig.obstacles(&known);
    for (k, run) in set
        .runs
        .iter()
        .filter(|r| r.instance == instance)
        .enumerate()
    {
        let colour = PALETTE[k % PALETTE.len()];
        if let Some(log) = &run.log {
            let pts: Vec<Point> = log.records.iter().map(|r| r.position()).collect();
            let style = PathStyle {
                waypoints: false,
                ..PathStyle::labelled(run.autonomy.clone()).colour(colour)
            };
            fig = fig.path(&pts, &style);
        }
        for t in &run.tasks {
            if t.planned_path.len() >= 2 {
                let pts: Vec<Point> = t
                    .planned_path
                    .iter()
                    .map(|p| Point::new(p[0], p[1]))
                    .collect();
                let style = PathStyle {
                    dashed: true,
                    width: 1.0,
                    waypoints: false,
                    ..PathStyle::default().colour(colour)
                };
                fig = fig.path(&pts, &style);
            }
        }
    }
    // Unknown obstacles last so they stand out (drawn as edges of their outline).
    for o in &unknown {
        let outline = outline(o);
        let edges: Vec<[Point; 2]> = outline
            .iter()
            .zip(outline.iter().cycle().skip(1))
            .map(|(a, b)| [*a, *b])
            .collect();
        fig = fig.edges(&edges, "#ff7f0e");
    }
    if let Some(first) = set.runs.iter().find(|r| r.instance == instance)
        && let Some(log) = &first.log
        && let Some(r) = log.records.first()
    {
        fig = fig.start(r.position());
    }
    Some(Figure {
        name: format!("paths-{instance}.svg"),
        svg: fig.render(),
    })
}

fn outline(o: &grid::Obstacle) -> Vec<Point> {
    use grid::Obstacle as O;
    match o {
        O::Rectangle { min, max } => vec![
            Point::new(min[0], min[1]),
            Point::new(max[0], min[1]),
            Point::new(max[0], max[1]),
            Point::new(min[0], max[1]),
        ],
        O::RotatedRectangle {
            center,
            size,
            angle,
        } => {
            let (s, c) = angle.sin_cos();
            [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .iter()
                .map(|&(a, b)| {
                    let (dx, dy) = (a * size[0] / 2.0, b * size[1] / 2.0);
                    Point::new(center[0] + c * dx - s * dy, center[1] + s * dx + c * dy)
                })
                .collect()
        }
        O::Circle { center, radius } => (0..24)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / 24.0;
                Point::new(center[0] + radius * a.cos(), center[1] + radius * a.sin())
            })
            .collect(),
        O::ConvexPolygon { points } | O::Polygon { points } => {
            points.iter().map(|p| Point::new(p[0], p[1])).collect()
        }
    }
}

/// Every fuzzy-scored item of the scenario with its path of names, depth first.
fn fuzzy_items(scenario: &Scenario) -> Vec<(String, &ScoredItem)> {
    fn walk<'a>(prefix: &str, item: &'a ScoredItem, out: &mut Vec<(String, &'a ScoredItem)>) {
        let name = if prefix.is_empty() {
            item.name.clone()
        } else {
            format!("{prefix}/{}", item.name)
        };
        if matches!(item.score, Some(ScoreSpec::Fuzzy { .. })) {
            out.push((name.clone(), item));
        }
        for s in &item.subtasks {
            walk(&name, s, out);
        }
    }
    let mut out = Vec::new();
    for t in &scenario.tasks {
        walk("", &t.item, &mut out);
    }
    for o in &scenario.objectives {
        walk("", &o.item, &mut out);
    }
    out
}

/// The result of the item at `path` (names joined by `/`) in a run.
fn find_result<'a>(run: &'a RunResult, path: &str) -> Option<&'a ItemScore> {
    let mut parts = path.split('/');
    let first = parts.next()?;
    let mut cur = run
        .tasks
        .iter()
        .filter_map(|t| t.scoring.as_ref())
        .chain(run.objectives.iter().filter_map(|o| o.scoring.as_ref()))
        .find(|s| s.name == first)?;
    for p in parts {
        cur = cur.subtasks.iter().find(|s| s.name == p)?;
    }
    Some(cur)
}

fn input_value(res: &ItemScore, input: &str) -> Option<f64> {
    res.inputs
        .iter()
        .find(|i| i.input == input)
        .map(|i| i.crisp)
}

/// One figure per fuzzy input of each fuzzy-scored item: its sets with the FOU shaded and
/// each run's value marked.
pub fn input_figures(scenario: &Scenario, set: &RunSet) -> Vec<Figure> {
    let mut out = Vec::new();
    for (path, item) in fuzzy_items(scenario) {
        let Some(ScoreSpec::Fuzzy { system, inputs, .. }) = &item.score else {
            continue;
        };
        for b in inputs {
            let var = &system.inputs()[b.index];
            let dom = var.domain();
            let mut chart = Chart::new(
                &format!("{path}: input {} (bound to {})", var.name(), b.metric),
                dom,
                [0.0, 1.05],
                var.name(),
                "membership",
            );
            let (xs, sets) = var.sample_sets(401);
            for (k, s) in sets.iter().enumerate() {
                let colour = PALETTE[k % PALETTE.len()];
                chart.band(&xs, &s.lower, &s.upper, colour);
                chart.line(&xs, &s.upper, colour, 1.5, false);
                chart.line(&xs, &s.lower, colour, 1.0, true);
                chart
                    .legend
                    .push((s.name.clone(), colour.to_string(), false));
            }
            for (k, run) in set.runs.iter().enumerate() {
                if let Some(v) = find_result(run, &path).and_then(|r| input_value(r, &b.input)) {
                    chart.vline_row(
                        v.clamp(dom[0], dom[1]),
                        "#000000",
                        true,
                        &run.autonomy,
                        k % 4,
                    );
                }
            }
            out.push(Figure {
                name: format!("input-{}-{}.svg", slug(&path), slug(var.name())),
                svg: chart.render(),
            });
        }
    }
    out
}

/// For each two-input fuzzy-scored item, the score surface as a heat map with each run's
/// inputs marked.
///
/// # Errors
/// [`PerformError::Fuzzy`] if the surface cannot be evaluated.
pub fn surface_figures(
    scenario: &Scenario,
    set: &RunSet,
    steps: usize,
) -> Result<Vec<Figure>, PerformError> {
    let mut out = Vec::new();
    for (path, item) in fuzzy_items(scenario) {
        let Some(ScoreSpec::Fuzzy {
            system,
            inputs,
            output,
            ..
        }) = &item.score
        else {
            continue;
        };
        if system.inputs().len() != 2 {
            continue;
        }
        out.push(surface_figure(system, *output, &path, inputs, set, steps)?);
    }
    Ok(out)
}

fn surface_figure(
    system: &System,
    output: usize,
    path: &str,
    inputs: &[crate::scenario::InputBinding],
    set: &RunSet,
    steps: usize,
) -> Result<Figure, PerformError> {
    let (xv, yv) = (&system.inputs()[0], &system.inputs()[1]);
    let out_var = &system.outputs()[output];
    let surface = system
        .surface(out_var.name(), xv.name(), yv.name(), steps, None)
        .map_err(|e| PerformError::Fuzzy {
            system: system.name().to_string(),
            reason: e.to_string(),
        })?;
    let [olo, ohi] = out_var.domain();
    let mut chart = Chart::new(
        &format!(
            "{path}: {} over {} and {}",
            out_var.name(),
            xv.name(),
            yv.name()
        ),
        xv.domain(),
        yv.domain(),
        &format!("{} ({})", xv.name(), inputs[0].metric),
        &format!("{} ({})", yv.name(), inputs[1].metric),
    );
    chart.right = 90.0;
    let n = surface.x.len();
    let half = |v: &[f64], i: usize| -> (f64, f64) {
        let lo = if i == 0 {
            v[0]
        } else {
            0.5 * (v[i - 1] + v[i])
        };
        let hi = if i + 1 == v.len() {
            v[i]
        } else {
            0.5 * (v[i] + v[i + 1])
        };
        (lo, hi)
    };
    for iy in 0..surface.y.len() {
        for ix in 0..n {
            let (x0, x1) = half(&surface.x, ix);
            let (y0, y1) = half(&surface.y, iy);
            let fill = match surface.get(ix, iy) {
                Some(c) => colour_map((c.crisp - olo) / (ohi - olo)),
                None => "#dddddd".to_string(),
            };
            chart.rect(x0, y0, x1, y1, &fill);
        }
    }
    for run in &set.runs {
        if let Some(r) = find_result(run, path)
            && let (Some(x), Some(y)) = (input_value(r, xv.name()), input_value(r, yv.name()))
        {
            let x = x.clamp(xv.domain()[0], xv.domain()[1]);
            let y = y.clamp(yv.domain()[0], yv.domain()[1]);
            chart.marker(
                x,
                y,
                "#d62728",
                &format!("{} {:.2}", run.autonomy, r.score.crisp),
            );
        }
    }
    // Colour bar.
    let bar_x = chart.w - 70.0;
    let (top, bottom) = (chart.top, chart.h - chart.bottom);
    let mut bar = Group::new().set("class", "colour-bar");
    for k in 0..50 {
        let t = k as f64 / 49.0;
        let y = bottom - t * (bottom - top);
        bar = bar.add(
            Rectangle::new()
                .set("x", num(bar_x))
                .set("y", num(y - (bottom - top) / 49.0))
                .set("width", 14)
                .set("height", num((bottom - top) / 49.0 + 0.5))
                .set("fill", colour_map(t)),
        );
    }
    for t in ticks(olo, ohi) {
        let y = bottom - (t - olo) / (ohi - olo) * (bottom - top);
        bar = bar.add(
            Text::new(num(t))
                .set("x", num(bar_x + 18.0))
                .set("y", num(y + 4.0))
                .set("font-size", 11),
        );
    }
    chart.body = std::mem::take(&mut chart.body).add(bar);
    Ok(Figure {
        name: format!("surface-{}.svg", slug(path)),
        svg: chart.render(),
    })
}

/// For each run and fuzzy-scored item, the aggregated output set (upper and lower, the FOU
/// shaded) with the type-reduced interval [cL, cR] and y marked.
pub fn output_figures(scenario: &Scenario, set: &RunSet) -> Vec<Figure> {
    let mut out = Vec::new();
    for (path, item) in fuzzy_items(scenario) {
        let Some(ScoreSpec::Fuzzy { system, output, .. }) = &item.score else {
            continue;
        };
        let dom = system.outputs()[*output].domain();
        for run in &set.runs {
            let Some(r) = find_result(run, &path) else {
                continue;
            };
            let Some(agg) = &r.output_set else {
                continue;
            };
            let mut chart = Chart::new(
                &format!("{path}: output set, {}", run.autonomy),
                dom,
                [0.0, 1.05],
                system.outputs()[*output].name(),
                "membership",
            );
            chart.band(&agg.x, &agg.lower, &agg.upper, "#1f77b4");
            chart.line(&agg.x, &agg.upper, "#1f77b4", 1.5, false);
            chart.line(&agg.x, &agg.lower, "#1f77b4", 1.0, true);
            chart.vline_row(
                r.score.lower,
                "#d62728",
                true,
                &format!("cL {:.2}", r.score.lower),
                0,
            );
            chart.vline_row(
                r.score.crisp,
                "#000000",
                false,
                &format!("y {:.2}", r.score.crisp),
                1,
            );
            chart.vline_row(
                r.score.upper,
                "#d62728",
                true,
                &format!("cR {:.2}", r.score.upper),
                2,
            );
            chart.legend.push(("upper".into(), "#1f77b4".into(), false));
            chart.legend.push(("lower".into(), "#1f77b4".into(), true));
            out.push(Figure {
                name: format!(
                    "output-{}-{}-{}.svg",
                    slug(&path),
                    run.instance,
                    slug(&run.autonomy)
                ),
                svg: chart.render(),
            });
        }
    }
    out
}

/// Every figure of a run set.
///
/// # Errors
/// As [`surface_figures`].
pub fn all_figures(
    scenario: &Scenario,
    set: &RunSet,
    surface_steps: usize,
) -> Result<Vec<Figure>, PerformError> {
    let mut out = Vec::new();
    let instances: std::collections::BTreeSet<u32> = set.runs.iter().map(|r| r.instance).collect();
    for i in instances {
        out.extend(paths_figure(scenario, set, i));
    }
    out.extend(input_figures(scenario, set));
    out.extend(surface_figures(scenario, set, surface_steps)?);
    out.extend(output_figures(scenario, set));
    Ok(out)
}
