//! Deterministic SVG drawings of maps, paths, trees and vector fields, for the CLI and for
//! report figures.
//!
//! [`SvgMap`] is a builder: start from the world area, add layers in drawing order, then
//! [`SvgMap::render`] or [`SvgMap::save`]. World y points up; the drawing flips it. The map
//! sits in a frame with round ticks in metres on its left and bottom edges
//! ([`crate::plot::axes`]); the legend, which every layer fills in as it is added (paths,
//! inflated, true and unknown obstacles, start, goal, waypoints), and a scale bar sit in a
//! column right of the frame, so they never cover the map or the title. Markers near an edge
//! are moved inside the frame by at most their radius, so none is cut in half. Figures with
//! more paths than [`crate::plot::MAX_SERIES`] are split into panels by
//! [`SvgMap::facets`]. The same inputs always give the same bytes (coordinates are printed
//! with fixed precision and attributes in sorted order), so drawings can be snapshot-tested.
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

mod render;

use crate::plot::{Legend, Rect, Swatch};
use crate::{
    CellState, GridError, GridGeometry, Map, Obstacle, OccupancyGrid, Point, Real, Vector,
};
use ::svg::node::element::{Circle, Group, Line, Path, Polygon, Polyline, Rectangle, Title};
use std::path::Path as FsPath;

/// Left margin of a map drawing (y tick labels and the axis label), in pixels.
const LEFT: Real = 70.0;
/// Top margin (the title), in pixels.
const TOP: Real = 36.0;
/// Bottom margin (x tick labels and the axis label), in pixels.
const BOTTOM: Real = 48.0;
/// Radius of the start and goal markers, in pixels.
const MARKER_R: Real = 6.0;
/// The colour of unknown obstacles (outline and hatching).
pub const UNKNOWN_COLOUR: &str = "#e6550d";

/// Colours given to paths without one, in order: as many as a chart draws series
/// ([`crate::plot::MAX_SERIES`]), so no two series of a chart share a colour.
pub const PALETTE: [&str; crate::plot::MAX_SERIES] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2",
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
    /// Markers, drawn over the layers and outside the clip.
    markers: Vec<Group>,
    legend: Legend,
    title: Option<String>,
    next_colour: usize,
    uses_arrows: bool,
    uses_hatch: bool,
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
            markers: Vec::new(),
            legend: Legend::default(),
            title: None,
            next_colour: 0,
            uses_arrows: false,
            uses_hatch: false,
        }
    }

    /// Sets the scale in pixels per metre (default: 800 pixels on the longer side). Call it
    /// before adding layers: they are drawn at the scale set when they are added.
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

    /// The map's frame in the drawing's pixels: the world area, right of the y axis and
    /// under the title.
    pub fn plot_rect(&self) -> Rect {
        Rect {
            x: LEFT,
            y: TOP,
            width: (self.max.x - self.min.x) * self.scale,
            height: (self.max.y - self.min.y) * self.scale,
        }
    }

    /// Adds a legend entry (kept once per label): a key for what the layers do not name
    /// themselves, such as "planned path (dashed)".
    pub fn key(mut self, swatch: Swatch, label: impl Into<String>) -> Self {
        self.legend.push(swatch, label);
        self
    }

    fn px(&self, wx: Real) -> Real {
        LEFT + (wx - self.min.x) * self.scale
    }

    fn py(&self, wy: Real) -> Real {
        TOP + (self.max.y - wy) * self.scale
    }

    fn x(&self, wx: Real) -> String {
        num(self.px(wx))
    }

    fn y(&self, wy: Real) -> String {
        num(self.py(wy))
    }

    fn xy(&self, p: Point) -> String {
        format!("{},{}", self.x(p.x), self.y(p.y))
    }

    /// The cells of `grid` in `state` as runs of rectangles, and whether there is any.
    fn cells(
        &self,
        grid: &OccupancyGrid,
        state: CellState,
        fill: &str,
        class: &str,
    ) -> (Group, bool) {
        let g = grid.geometry();
        let (w, h) = (g.width() as usize, g.height() as usize);
        let r = g.resolution();
        let mut group = Group::new().set("class", class).set("fill", fill);
        let mut any = false;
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
                any = true;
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
        (group, any)
    }

    /// Draws the occupied cells of `grid` dark and its unknown cells grey (the true
    /// obstacles of a raster map).
    pub fn grid(mut self, grid: &OccupancyGrid) -> Self {
        let (occupied, any_occupied) = self.cells(grid, CellState::Occupied, "#333333", "occupied");
        let (unknown, any_unknown) = self.cells(grid, CellState::Unknown, "#aaaaaa", "unknown");
        self.layers.push(unknown);
        self.layers.push(occupied);
        if any_occupied {
            self.legend.push(fill("#333333", None), "obstacle");
        }
        if any_unknown {
            self.legend.push(fill("#aaaaaa", None), "unknown cell");
        }
        self
    }

    /// Draws the occupied cells of a planning grid in a light colour: the inflated
    /// obstacles (buffer and vehicle radius).
    pub fn inflated(mut self, grid: &OccupancyGrid) -> Self {
        let (layer, any) = self.cells(grid, CellState::Occupied, "#f4c2c2", "inflated");
        self.layers.push(layer);
        if any {
            self.legend
                .push(fill("#f4c2c2", None), "inflated obstacle (safety margin)");
        }
        self
    }

    /// Draws obstacle shapes, filled dark with an outline.
    pub fn obstacles(mut self, obstacles: &[Obstacle]) -> Self {
        let group = Group::new()
            .set("class", "obstacles")
            .set("fill", "#555555")
            .set("stroke", "#111111")
            .set("stroke-width", 1);
        let group = self.shapes(group, obstacles);
        self.layers.push(group);
        if !obstacles.is_empty() {
            self.legend
                .push(fill("#555555", Some("#111111")), "obstacle");
        }
        self
    }

    /// Draws obstacles the vehicle does not know in advance (found while it runs): hatched
    /// in [`UNKNOWN_COLOUR`] with a thick dashed outline, over everything drawn before, so
    /// they stand out from the known ones.
    pub fn unknown_obstacles(mut self, obstacles: &[Obstacle]) -> Self {
        if obstacles.is_empty() {
            return self;
        }
        let group = Group::new()
            .set("class", "unknown-obstacles")
            .set("fill", "url(#unknown-hatch)")
            .set("stroke", UNKNOWN_COLOUR)
            .set("stroke-width", 2.5)
            .set("stroke-dasharray", "7 3");
        let group = self.shapes(group, obstacles);
        self.layers.push(group);
        self.uses_hatch = true;
        self.legend.push(
            Swatch::Fill {
                fill: "url(#unknown-hatch)".into(),
                stroke: Some(UNKNOWN_COLOUR.into()),
                dashed: true,
            },
            "unknown obstacle (not in the map)",
        );
        self
    }

    /// `obstacles` as circles and polygons added to `group`.
    fn shapes(&self, mut group: Group, obstacles: &[Obstacle]) -> Group {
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
        group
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
                .push(Swatch::line(&colour, style.dashed), label.clone());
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
        if style.waypoints && !pts.is_empty() {
            self.legend.push(
                Swatch::Disc {
                    fill: "#555555".into(),
                    stroke: None,
                    radius: style.width * 1.2,
                },
                "waypoint",
            );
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
        if !d.is_empty() {
            self.legend.push(
                Swatch::line(colour, false),
                "explored edge (tree or roadmap)",
            );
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
        self.legend
            .push(Swatch::line(colour, false), "field direction (arrows)");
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
        self.markers.push(m);
        self.legend.push(
            Swatch::Disc {
                fill: "#2ca02c".into(),
                stroke: None,
                radius: MARKER_R,
            },
            "start",
        );
        self
    }

    /// Marks the goal: a red ring.
    pub fn goal(mut self, p: Point) -> Self {
        let m = self.marker(p, "#d62728", "goal");
        self.markers.push(m);
        self.legend.push(
            Swatch::Ring {
                colour: "#d62728".into(),
            },
            "goal",
        );
        self
    }

    /// The pixel centre of a marker at `p`, moved inside the frame by at most its radius
    /// (and the goal ring's half stroke), so a marker at a corner is drawn whole.
    fn marker_centre(&self, p: Point) -> (Real, Real) {
        let f = self.plot_rect();
        let r = MARKER_R + 1.5;
        let inside = |v: Real, lo: Real, hi: Real| {
            if hi - lo >= 2.0 * r {
                v.clamp(lo + r, hi - r)
            } else {
                (lo + hi) / 2.0
            }
        };
        (
            inside(self.px(p.x), f.x, f.right()),
            inside(self.py(p.y), f.y, f.bottom()),
        )
    }

    fn marker(&self, p: Point, colour: &str, class: &str) -> Group {
        let mut g = Group::new().set("class", class);
        if p.x.is_finite() && p.y.is_finite() {
            let (cx, cy) = self.marker_centre(p);
            let c = Circle::new()
                .set("cx", num(cx))
                .set("cy", num(cy))
                .set("r", num(MARKER_R));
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

/// A legend swatch for a filled area.
fn fill(colour: &str, stroke: Option<&str>) -> Swatch {
    Swatch::Fill {
        fill: colour.into(),
        stroke: stroke.map(Into::into),
        dashed: false,
    }
}
