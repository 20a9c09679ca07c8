//! Deterministic SVG drawings of maps, paths, trees and vector fields, for the CLI and for
//! report figures.
//!
//! [`SvgMap`] is a builder: start from the world area, add layers in drawing order, then
//! [`SvgMap::render`] or [`SvgMap::save`]. World y points up; the drawing flips it. The same
//! inputs always give the same bytes (coordinates are printed with fixed precision and
//! attributes in sorted order), so drawings can be snapshot-tested.
//!
//! ```
//! use grid::svg::{PathStyle, SvgMap};
//! use grid::{Map, Point};
//! let map = Map::from_ascii("S..#\n...G", Point::origin(), 1.0)?;
//! let path = [Point::new(0.5, 1.5), Point::new(2.5, 0.5), Point::new(3.5, 0.5)];
//! let svg = SvgMap::new(map.geometry())
//!     .map(&map)
//!     .path(&path, &PathStyle::labelled("A*"))
//!     .render();
//! assert!(svg.starts_with("<svg"));
//! assert!(svg.contains("A*"));
//! assert_eq!(svg, SvgMap::new(map.geometry()).map(&map).path(&path, &PathStyle::labelled("A*")).render());
//! # Ok::<(), grid::GridError>(())
//! ```

use crate::{
    CellState, GridError, GridGeometry, Map, Obstacle, OccupancyGrid, Point, Real, Vector,
};
use ::svg::Document;
use ::svg::node::element::{
    Circle, Definitions, Group, Line, Marker, Path, Polygon, Polyline, Rectangle, Text, Title,
};
use std::path::Path as FsPath;

/// Colours given to paths without one, in order.
pub const PALETTE: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
];

/// How to draw a path.
#[derive(Clone, Debug, PartialEq)]
pub struct PathStyle {
    /// Stroke colour (any SVG colour). By default, `None`: the next colour of [`PALETTE`].
    pub colour: Option<String>,
    /// Stroke width in pixels. By default, 2.
    pub width: Real,
    /// Dashed line. By default, `false`.
    pub dashed: bool,
    /// Dots at the waypoints. By default, `true`.
    pub waypoints: bool,
    /// Legend entry. By default, `None` (not in the legend).
    pub label: Option<String>,
}

impl Default for PathStyle {
    fn default() -> Self {
        Self {
            colour: None,
            width: 2.0,
            dashed: false,
            waypoints: true,
            label: None,
        }
    }
}

impl PathStyle {
    /// The default style with a legend label.
    pub fn labelled(label: impl Into<String>) -> Self {
        Self {
            label: Some(label.into()),
            ..Self::default()
        }
    }

    /// This style with stroke colour `colour`.
    pub fn colour(mut self, colour: impl Into<String>) -> Self {
        self.colour = Some(colour.into());
        self
    }
}

/// Builder for an SVG drawing of a world area; see the [module docs](crate::svg).
#[derive(Clone, Debug)]
pub struct SvgMap {
    min: Point,
    max: Point,
    scale: Real,
    layers: Vec<Group>,
    legend: Vec<(String, String, bool)>,
    title: Option<String>,
    next_colour: usize,
    uses_arrows: bool,
}

/// Fixed-precision number text: no exponent, no trailing zeros, "-0" folded to "0".
fn num(v: Real) -> String {
    let s = format!("{:.3}", v);
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" { "0".into() } else { s }
}

impl SvgMap {
    /// A drawing of the area covered by `geometry`, about 800 pixels on its longer side.
    pub fn new(geometry: &GridGeometry) -> Self {
        let (min, max) = geometry.bounds();
        Self::with_bounds(min, max)
    }

    /// A drawing of the rectangle `[min, max]` (metres), about 800 pixels on its longer
    /// side. A degenerate or non-finite rectangle is widened to 1 m.
    pub fn with_bounds(min: Point, max: Point) -> Self {
        let ok = |v: Real| if v.is_finite() { v } else { 0.0 };
        let min = Point::new(ok(min.x), ok(min.y));
        let max = Point::new(ok(max.x).max(min.x + 1e-9), ok(max.y).max(min.y + 1e-9));
        let longer = (max.x - min.x).max(max.y - min.y);
        Self {
            min,
            max,
            scale: 800.0 / longer,
            layers: Vec::new(),
            legend: Vec::new(),
            title: None,
            next_colour: 0,
            uses_arrows: false,
        }
    }

    /// Sets the scale in pixels per metre (default: 800 pixels on the longer side).
    pub fn scale(mut self, pixels_per_metre: Real) -> Self {
        if pixels_per_metre.is_finite() && pixels_per_metre > 0.0 {
            self.scale = pixels_per_metre;
        }
        self
    }

    /// A title drawn at the top and stored as the SVG `<title>`.
    pub fn title(mut self, title: impl Into<String>) -> Self {
        self.title = Some(title.into());
        self
    }

    fn x(&self, wx: Real) -> String {
        num((wx - self.min.x) * self.scale)
    }

    fn y(&self, wy: Real) -> String {
        num((self.max.y - wy) * self.scale)
    }

    fn xy(&self, p: Point) -> String {
        format!("{},{}", self.x(p.x), self.y(p.y))
    }

    fn cells(&self, grid: &OccupancyGrid, state: CellState, fill: &str, class: &str) -> Group {
        let g = grid.geometry();
        let (w, h) = (g.width() as usize, g.height() as usize);
        let r = g.resolution();
        let mut group = Group::new().set("class", class).set("fill", fill);
        // Horizontal runs of equal cells become one rectangle each.
        for y in 0..h {
            let row = &grid.states()[y * w..(y + 1) * w];
            let mut x = 0;
            while x < w {
                if row[x] != state {
                    x += 1;
                    continue;
                }
                let start = x;
                while x < w && row[x] == state {
                    x += 1;
                }
                let (lo, _) = g.cell_bounds(crate::Cell::new(start as i32, y as i32));
                group = group.add(
                    Rectangle::new()
                        .set("x", self.x(lo.x))
                        .set("y", self.y(lo.y + r))
                        .set("width", num((x - start) as Real * r * self.scale))
                        .set("height", num(r * self.scale)),
                );
            }
        }
        group
    }

    /// Draws the occupied cells of `grid` dark and its unknown cells grey (the true
    /// obstacles of a raster map).
    pub fn grid(mut self, grid: &OccupancyGrid) -> Self {
        let occupied = self.cells(grid, CellState::Occupied, "#333333", "occupied");
        let unknown = self.cells(grid, CellState::Unknown, "#aaaaaa", "unknown");
        self.layers.push(unknown);
        self.layers.push(occupied);
        self
    }

    /// Draws the occupied cells of a planning grid in a light colour: the inflated
    /// obstacles (buffer and vehicle radius).
    pub fn inflated(mut self, grid: &OccupancyGrid) -> Self {
        let layer = self.cells(grid, CellState::Occupied, "#f4c2c2", "inflated");
        self.layers.push(layer);
        self
    }

    /// Draws obstacle shapes, filled dark with an outline.
    pub fn obstacles(mut self, obstacles: &[Obstacle]) -> Self {
        let mut group = Group::new()
            .set("class", "obstacles")
            .set("fill", "#555555")
            .set("stroke", "#111111")
            .set("stroke-width", 1);
        for o in obstacles {
            group = match o {
                // A circle is drawn as one, not as its sampled outline.
                Obstacle::Circle { center, radius } => group.add(
                    Circle::new()
                        .set("cx", self.x(center[0]))
                        .set("cy", self.y(center[1]))
                        .set("r", num(radius * self.scale)),
                ),
                _ => {
                    let points = o
                        .outline(0)
                        .into_iter()
                        .map(|p| self.xy(p))
                        .collect::<Vec<_>>()
                        .join(" ");
                    group.add(Polygon::new().set("points", points))
                }
            };
        }
        self.layers.push(group);
        self
    }

    /// Draws a map: its inflated planning grid, its true obstacles (shapes, or the base
    /// raster), and its start and goal if given.
    pub fn map(self, map: &Map) -> Self {
        let mut s = self.inflated(map.grid());
        s = if map.is_raster() {
            s.grid(map.base_grid())
        } else {
            s.obstacles(map.obstacles())
        };
        if let Some(p) = map.start() {
            s = s.start(p);
        }
        if let Some(p) = map.goal() {
            s = s.goal(p);
        }
        s
    }

    fn take_colour(&mut self, colour: &Option<String>) -> String {
        match colour {
            Some(c) => c.clone(),
            None => {
                let c = PALETTE[self.next_colour % PALETTE.len()].to_string();
                self.next_colour += 1;
                c
            }
        }
    }

    /// Draws a path (world points) in `style`; non-finite points are skipped.
    pub fn path(mut self, points: &[Point], style: &PathStyle) -> Self {
        let colour = self.take_colour(&style.colour);
        let pts: Vec<Point> = points
            .iter()
            .copied()
            .filter(|p| p.x.is_finite() && p.y.is_finite())
            .collect();
        let mut group = Group::new().set("class", "path");
        if let Some(label) = &style.label {
            group = group.add(Title::new(label.clone()));
            self.legend
                .push((label.clone(), colour.clone(), style.dashed));
        }
        let mut line = Polyline::new()
            .set("fill", "none")
            .set("stroke", colour.clone())
            .set("stroke-width", num(style.width))
            .set("stroke-linejoin", "round")
            .set(
                "points",
                pts.iter()
                    .map(|&p| self.xy(p))
                    .collect::<Vec<_>>()
                    .join(" "),
            );
        if style.dashed {
            line = line.set(
                "stroke-dasharray",
                format!("{} {}", num(4.0 * style.width), num(2.0 * style.width)),
            );
        }
        group = group.add(line);
        if style.waypoints {
            let mut dots = Group::new().set("fill", colour);
            for &p in &pts {
                dots = dots.add(
                    Circle::new()
                        .set("cx", self.x(p.x))
                        .set("cy", self.y(p.y))
                        .set("r", num(style.width * 1.2)),
                );
            }
            group = group.add(dots);
        }
        self.layers.push(group);
        self
    }

    /// Draws the edges of a sampled tree or roadmap (pairs of world points) as thin lines.
    pub fn edges(mut self, edges: &[[Point; 2]], colour: &str) -> Self {
        let mut d = String::new();
        for [a, b] in edges {
            if [a.x, a.y, b.x, b.y].iter().all(|v| v.is_finite()) {
                d.push_str(&format!("M{}L{}", self.xy(*a), self.xy(*b)));
            }
        }
        self.layers.push(
            Group::new().set("class", "edges").add(
                Path::new()
                    .set("fill", "none")
                    .set("stroke", colour)
                    .set("stroke-width", 0.6)
                    .set("stroke-opacity", 0.7)
                    .set("d", d),
            ),
        );
        self
    }

    /// Draws an arrow at each `(point, vector)`: heading along the vector, length
    /// proportional to its magnitude with the longest arrow `max_length` metres. Zero and
    /// non-finite vectors are skipped.
    pub fn arrows(mut self, arrows: &[(Point, Vector)], max_length: Real, colour: &str) -> Self {
        let longest = arrows
            .iter()
            .map(|(_, v)| v.norm())
            .filter(|n| n.is_finite())
            .fold(0.0, Real::max);
        let mut group = Group::new()
            .set("class", "arrows")
            .set("stroke", colour)
            .set("stroke-width", 1)
            .set("marker-end", "url(#arrowhead)");
        if longest > 0.0 && max_length.is_finite() && max_length > 0.0 {
            for &(p, v) in arrows {
                let n = v.norm();
                if !(n.is_finite() && n > 0.0 && p.x.is_finite() && p.y.is_finite()) {
                    continue;
                }
                let tip = p + v * (max_length / longest);
                group = group.add(
                    Line::new()
                        .set("x1", self.x(p.x))
                        .set("y1", self.y(p.y))
                        .set("x2", self.x(tip.x))
                        .set("y2", self.y(tip.y)),
                );
            }
        }
        self.uses_arrows = true;
        self.layers.push(group);
        self
    }

    /// Draws one arrow per cell of `geometry` from a row-major field of vectors (a heading
    /// matrix, a potential-field gradient), every `stride` cells, each at most 0.8 of the
    /// spacing long. `None` entries and a field of the wrong length draw nothing.
    pub fn cell_arrows(
        self,
        geometry: &GridGeometry,
        field: &[Option<Vector>],
        stride: usize,
        colour: &str,
    ) -> Self {
        let stride = stride.max(1);
        let mut arrows = Vec::new();
        if field.len() == geometry.len() {
            let w = geometry.width() as usize;
            for (i, v) in field.iter().enumerate() {
                let (x, y) = (i % w, i / w);
                if x % stride == 0
                    && y % stride == 0
                    && let Some(v) = v
                {
                    arrows.push((geometry.cell_center(geometry.cell(i)), *v));
                }
            }
        }
        let len = 0.8 * stride as Real * geometry.resolution();
        self.arrows(&arrows, len, colour)
    }

    /// Marks the start: a green disc.
    pub fn start(mut self, p: Point) -> Self {
        let m = self.marker(p, "#2ca02c", "start");
        self.layers.push(m);
        self
    }

    /// Marks the goal: a red ring.
    pub fn goal(mut self, p: Point) -> Self {
        let m = self.marker(p, "#d62728", "goal");
        self.layers.push(m);
        self
    }

    fn marker(&self, p: Point, colour: &str, class: &str) -> Group {
        let mut g = Group::new().set("class", class);
        if p.x.is_finite() && p.y.is_finite() {
            let c = Circle::new()
                .set("cx", self.x(p.x))
                .set("cy", self.y(p.y))
                .set("r", 6);
            g = g
                .add(Title::new(class.to_string()))
                .add(if class == "goal" {
                    c.set("fill", "none")
                        .set("stroke", colour)
                        .set("stroke-width", 3)
                } else {
                    c.set("fill", colour)
                });
        }
        g
    }

    /// The SVG document as text.
    pub fn render(&self) -> String {
        let width = (self.max.x - self.min.x) * self.scale;
        let height = (self.max.y - self.min.y) * self.scale;
        let mut doc = Document::new()
            .set("xmlns", "http://www.w3.org/2000/svg")
            .set("width", num(width))
            .set("height", num(height))
            .set("viewBox", format!("0 0 {} {}", num(width), num(height)))
            .set("font-family", "sans-serif")
            .set("font-size", 12);
        if let Some(t) = &self.title {
            doc = doc.add(Title::new(t.clone()));
        }
        if self.uses_arrows {
            doc = doc.add(
                Definitions::new().add(
                    Marker::new()
                        .set("id", "arrowhead")
                        .set("markerWidth", 6)
                        .set("markerHeight", 6)
                        .set("refX", 5)
                        .set("refY", 3)
                        .set("orient", "auto")
                        .add(
                            Polygon::new()
                                .set("points", "0,0 6,3 0,6")
                                .set("fill", "context-stroke"),
                        ),
                ),
            );
        }
        doc = doc.add(
            Rectangle::new()
                .set("width", num(width))
                .set("height", num(height))
                .set("fill", "#ffffff")
                .set("stroke", "#000000"),
        );
        for layer in &self.layers {
            doc = doc.add(layer.clone());
        }
        if let Some(t) = &self.title {
            doc = doc.add(
                Text::new(t.clone())
                    .set("x", num(width / 2.0))
                    .set("y", 16)
                    .set("text-anchor", "middle")
                    .set("font-size", 14),
            );
        }
        if !self.legend.is_empty() {
            let rows = self.legend.len() as Real;
            let mut legend = Group::new().set("class", "legend");
            legend = legend.add(
                Rectangle::new()
                    .set("x", 8)
                    .set("y", 8)
                    .set("width", 150)
                    .set("height", num(10.0 + 18.0 * rows))
                    .set("fill", "#ffffff")
                    .set("fill-opacity", 0.85)
                    .set("stroke", "#888888"),
            );
            for (k, (label, colour, dashed)) in self.legend.iter().enumerate() {
                let y = 22.0 + 18.0 * k as Real;
                let mut l = Line::new()
                    .set("x1", 14)
                    .set("x2", 40)
                    .set("y1", num(y - 4.0))
                    .set("y2", num(y - 4.0))
                    .set("stroke", colour.clone())
                    .set("stroke-width", 2);
                if *dashed {
                    l = l.set("stroke-dasharray", "6 3");
                }
                legend = legend
                    .add(l)
                    .add(Text::new(label.clone()).set("x", 46).set("y", num(y)));
            }
            doc = doc.add(legend);
        }
        doc.to_string()
    }

    /// Writes the drawing to `path`.
    ///
    /// # Errors
    /// [`GridError::Io`].
    pub fn save(&self, path: impl AsRef<FsPath>) -> Result<(), GridError> {
        let path = path.as_ref();
        std::fs::write(path, self.render()).map_err(|source| GridError::Io {
            path: path.to_path_buf(),
            source,
        })
    }
}
