//! Rendering a map drawing: the frame with its axes, the layers clipped to it, the markers,
//! the title, and the legend and scale bar in a column right of the frame; and panels of
//! drawings sharing one legend.

use super::{BOTTOM, SvgMap, TOP, UNKNOWN_COLOUR, num};
use crate::Real;
use crate::plot::{Legend, Rect, axes, scale_bar, scale_bar_length};
use ::svg::Document;
use ::svg::node::element::{
    ClipPath, Definitions, Group, Line, Marker, Pattern, Polygon, Rectangle, Text, Title,
};

/// Gap between the frame and the legend column, and around the figure, in pixels.
const GAP: Real = 16.0;
/// Approximate width of a character of the 14 px title.
const TITLE_CHAR_W: Real = 8.0;

impl SvgMap {
    /// The drawing without its legend column: the frame's white ground, the layers clipped
    /// to the frame, the markers, the axes in metres and the title centred on `centre`.
    /// `id` prefixes the ids of its definitions, so that several drawings can share a
    /// document.
    fn body(&self, id: &str, centre: Real) -> Group {
        let plot = self.plot_rect();
        let clip = format!("{id}plot");
        let mut defs = Definitions::new().add(
            ClipPath::new().set("id", clip.clone()).add(
                Rectangle::new()
                    .set("x", num(plot.x))
                    .set("y", num(plot.y))
                    .set("width", num(plot.width))
                    .set("height", num(plot.height)),
            ),
        );
        if self.uses_arrows {
            defs = defs.add(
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
            );
        }
        if self.uses_hatch {
            defs = defs.add(unknown_hatch());
        }
        let mut data = Group::new().set("clip-path", format!("url(#{clip})"));
        for layer in &self.layers {
            data = data.add(layer.clone());
        }
        let mut g = Group::new().add(defs).add(
            Rectangle::new()
                .set("x", num(plot.x))
                .set("y", num(plot.y))
                .set("width", num(plot.width))
                .set("height", num(plot.height))
                .set("fill", "#ffffff"),
        );
        g = g.add(data);
        for m in &self.markers {
            g = g.add(m.clone());
        }
        g = g.add(axes(
            &plot,
            [self.min.x, self.max.x],
            [self.min.y, self.max.y],
            "x (m)",
            "y (m)",
            false,
        ));
        if let Some(t) = &self.title {
            g = g.add(
                Text::new(t.clone())
                    .set("class", "title")
                    .set("x", num(centre))
                    .set("y", 22)
                    .set("text-anchor", "middle")
                    .set("font-size", 14),
            );
        }
        g
    }

    /// The legend and, under it, a scale bar, in a column whose top-left corner is at
    /// `(x, y)`; the column's group and rectangle.
    fn key_column(&self, legend: &Legend, x: Real, y: Real) -> (Group, Rect) {
        let mut g = Group::new();
        let mut bottom = y;
        let mut width: Real = 0.0;
        if let Some(at) = legend.frame(x, y) {
            g = g.add(legend.draw(&at));
            bottom = at.bottom();
            width = at.width;
        }
        let metres = scale_bar_length(self.max.x - self.min.x);
        let bar_y = bottom + 28.0;
        g = g.add(scale_bar(x + 4.0, bar_y, metres, self.scale));
        width = width.max(metres * self.scale + 8.0);
        let rect = Rect {
            x,
            y,
            width,
            height: bar_y + 5.0 - y,
        };
        (g, rect)
    }

    /// The SVG document as text: the map in its frame with ticks in metres, the title above
    /// it, and right of the frame the legend (every entry the layers added, and the
    /// [`SvgMap::key`]s) and a scale bar. Nothing but the markers is drawn outside the
    /// frame's clip, and the markers are kept inside it.
    pub fn render(&self) -> String {
        let plot = self.plot_rect();
        let (column, at) = self.key_column(&self.legend, plot.right() + GAP, plot.y);
        let title_w = self.title.as_ref().map_or(0.0, |t| {
            t.chars().count() as Real * TITLE_CHAR_W + 2.0 * GAP
        });
        let width = (at.right() + 12.0).max(title_w);
        let height = (TOP + plot.height + BOTTOM).max(at.bottom() + 8.0);
        let mut doc = document(width, height);
        if let Some(t) = &self.title {
            doc = doc.add(Title::new(t.clone()));
        }
        doc.add(self.body("", width / 2.0)).add(column).to_string()
    }

    /// Panels of drawings in a grid of `columns` (at least 1), each with its own frame, axes
    /// and title (the panel's heading), under one `title`, with one legend (the panels'
    /// entries, each label once) and the first panel's scale bar right of the grid: small
    /// multiples whose colours mean the same in every panel, how a figure with more paths
    /// than [`crate::plot::MAX_SERIES`] stays readable. Where colours differ between panels,
    /// use [`SvgMap::panels`].
    ///
    /// ```
    /// use grid::svg::{PathStyle, SvgMap};
    /// use grid::Point;
    /// let panel = |k: usize| {
    ///     SvgMap::with_bounds(Point::new(0.0, 0.0), Point::new(10.0, 10.0))
    ///         .title(format!("case {k}"))
    ///         .path(&[Point::new(1.0, 1.0), Point::new(9.0, 9.0)], &PathStyle::labelled("A*"))
    /// };
    /// let svg = SvgMap::facets("two cases", &[panel(1), panel(2)], 2);
    /// assert_eq!(svg.matches(r#"class="panel""#).count(), 2);
    /// assert_eq!(svg.matches(r#"class="legend""#).count(), 1);
    /// assert!(svg.contains("case 2"));
    /// ```
    pub fn facets(title: &str, panels: &[SvgMap], columns: usize) -> String {
        Self::grid_of(title, panels, columns, true)
    }

    /// Panels as [`SvgMap::facets`] lays them out, but each with its own legend and scale
    /// bar beside it: for panels whose colours name different things (runs 1 to 8, runs 9
    /// to 16).
    pub fn panels(title: &str, panels: &[SvgMap], columns: usize) -> String {
        Self::grid_of(title, panels, columns, false)
    }

    fn grid_of(title: &str, panels: &[SvgMap], columns: usize, shared: bool) -> String {
        let columns = columns.clamp(1, panels.len().max(1));
        let head = 30.0;
        // Each panel's own legend column, when not shared.
        let columns_of: Vec<Option<(Group, Rect)>> = panels
            .iter()
            .map(|p| {
                (!shared).then(|| {
                    let plot = p.plot_rect();
                    p.key_column(&p.legend, plot.right() + GAP, plot.y)
                })
            })
            .collect();
        let cell_w = panels
            .iter()
            .zip(&columns_of)
            .map(|(p, c)| c.as_ref().map_or(p.plot_rect().right(), |c| c.1.right()) + 12.0)
            .fold(0.0, Real::max);
        let cell_h = panels
            .iter()
            .zip(&columns_of)
            .map(|(p, c)| {
                let h = TOP + p.plot_rect().height + BOTTOM;
                c.as_ref().map_or(h, |c| h.max(c.1.bottom() + 8.0))
            })
            .fold(0.0, Real::max);
        let rows = panels.len().div_ceil(columns);
        let grid_w = columns as Real * cell_w;
        let mut g = Group::new();
        for (k, (p, column)) in panels.iter().zip(columns_of).enumerate() {
            let (cx, cy) = (
                (k % columns) as Real * cell_w,
                head + (k / columns) as Real * cell_h,
            );
            let mut cell = p
                .body(
                    &format!("p{k}-"),
                    p.plot_rect().x + p.plot_rect().width / 2.0,
                )
                .set("class", "panel")
                .set("transform", format!("translate({} {})", num(cx), num(cy)));
            if let Some((col, _)) = column {
                cell = cell.add(col);
            }
            g = g.add(cell);
        }
        let mut legend = Legend::default();
        for p in panels.iter().filter(|_| shared) {
            for e in &p.legend.entries {
                legend.push(e.swatch.clone(), e.label.clone());
            }
        }
        let (column, at) = match panels.first().filter(|_| shared) {
            Some(p) => p.key_column(&legend, grid_w + GAP, head + TOP),
            None => (
                Group::new(),
                Rect {
                    x: grid_w,
                    y: 0.0,
                    width: 0.0,
                    height: 0.0,
                },
            ),
        };
        let width =
            (at.right() + 12.0).max(title.chars().count() as Real * TITLE_CHAR_W + 2.0 * GAP);
        let height = (head + rows as Real * cell_h).max(at.bottom() + 8.0);
        document(width, height)
            .add(Title::new(title.to_string()))
            .add(g)
            .add(
                Text::new(title.to_string())
                    .set("class", "title")
                    .set("x", num(width / 2.0))
                    .set("y", 20)
                    .set("text-anchor", "middle")
                    .set("font-size", 15),
            )
            .add(column)
            .to_string()
    }
}

/// An empty document `width` x `height` pixels on a white ground.
fn document(width: Real, height: Real) -> Document {
    Document::new()
        .set("xmlns", "http://www.w3.org/2000/svg")
        .set("width", num(width))
        .set("height", num(height))
        .set("viewBox", format!("0 0 {} {}", num(width), num(height)))
        .set("font-family", "sans-serif")
        .set("font-size", 12)
        .add(
            Rectangle::new()
                .set("width", num(width))
                .set("height", num(height))
                .set("fill", "#ffffff"),
        )
}

/// The unknown obstacles' fill: diagonal lines in their colour over a pale ground.
fn unknown_hatch() -> Pattern {
    Pattern::new()
        .set("id", "unknown-hatch")
        .set("patternUnits", "userSpaceOnUse")
        .set("width", 7)
        .set("height", 7)
        .set("patternTransform", "rotate(45)")
        .add(
            Rectangle::new()
                .set("width", 7)
                .set("height", 7)
                .set("fill", "#fdd0a2"),
        )
        .add(
            Line::new()
                .set("x1", 0)
                .set("y1", 0)
                .set("x2", 0)
                .set("y2", 7)
                .set("stroke", UNKNOWN_COLOUR)
                .set("stroke-width", 3),
        )
}
