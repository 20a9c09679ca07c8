//! The legend: entries of a swatch and a label, laid out in a rectangle of their own.

use super::ticks::num;
use crate::Real;
use svg::node::element::{Circle, Group, Line, Polygon, Rectangle, Text};

/// Average width of a character of the 12 px sans-serif text, for laying out margins.
pub const CHAR_W: Real = 7.0;
/// Height of one legend row in pixels.
pub const ROW: Real = 18.0;

/// A rectangle of a figure in SVG pixels (y grows downwards).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x: Real,
    /// Top edge.
    pub y: Real,
    /// Width.
    pub width: Real,
    /// Height.
    pub height: Real,
}

impl Rect {
    /// Whether the two rectangles share interior points (touching edges do not count).
    pub fn overlaps(&self, other: &Rect) -> bool {
        self.x < other.x + other.width
            && other.x < self.x + self.width
            && self.y < other.y + other.height
            && other.y < self.y + self.height
    }

    /// Whether `other` lies inside this rectangle (edges included).
    pub fn contains(&self, other: &Rect) -> bool {
        other.x >= self.x
            && other.y >= self.y
            && other.x + other.width <= self.x + self.width
            && other.y + other.height <= self.y + self.height
    }

    /// The right edge.
    pub fn right(&self) -> Real {
        self.x + self.width
    }

    /// The bottom edge.
    pub fn bottom(&self) -> Real {
        self.y + self.height
    }
}

/// What a legend entry shows left of its label.
#[derive(Clone, Debug, PartialEq)]
pub enum Swatch {
    /// A line, dashed or solid, with a white halo (a contour) or without.
    Line {
        /// Stroke colour.
        colour: String,
        /// Dashed.
        dashed: bool,
        /// A white halo beneath.
        halo: bool,
    },
    /// A line over a shaded band (a mean and its spread).
    Band {
        /// Colour of the line and the band.
        colour: String,
    },
    /// A filled area: an obstacle, a no-data hatching (`fill` = `url(#id)`).
    Fill {
        /// Fill (any SVG paint).
        fill: String,
        /// Outline colour, if any.
        stroke: Option<String>,
        /// The outline dashed.
        dashed: bool,
    },
    /// A disc marker (the start, a design point, a waypoint).
    Disc {
        /// Fill colour.
        fill: String,
        /// Outline colour, if any.
        stroke: Option<String>,
        /// Radius in pixels.
        radius: Real,
    },
    /// A ring marker (the goal).
    Ring {
        /// Stroke colour.
        colour: String,
    },
    /// A diamond marker (a run on a surface).
    Diamond {
        /// Fill colour.
        colour: String,
    },
    /// A cross: a failed run or point.
    Cross {
        /// Stroke colour.
        colour: String,
    },
    /// A line with a short bar at each end: an error bar.
    ErrorBar {
        /// Stroke colour.
        colour: String,
    },
}

impl Swatch {
    /// A plain line, dashed or solid.
    pub fn line(colour: &str, dashed: bool) -> Swatch {
        Swatch::Line {
            colour: colour.into(),
            dashed,
            halo: false,
        }
    }
}

/// One legend row.
#[derive(Clone, Debug, PartialEq)]
pub struct LegendEntry {
    /// The swatch.
    pub swatch: Swatch,
    /// The label.
    pub label: String,
}

/// The legend: entries top-down, each a swatch and a label. Figures set it in a margin of
/// its own, right of the plot ([`Legend::frame_right_of`]), so it covers no data.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Legend {
    /// The entries, in drawing order.
    pub entries: Vec<LegendEntry>,
}

impl Legend {
    /// Adds an entry, unless one with the same label is there already.
    pub fn push(&mut self, swatch: Swatch, label: impl Into<String>) {
        let label = label.into();
        if !self.entries.iter().any(|e| e.label == label) {
            self.entries.push(LegendEntry { swatch, label });
        }
    }

    /// Whether there is no entry.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The width in pixels: swatch, gap, the longest label.
    pub fn width(&self) -> Real {
        let widest = self
            .entries
            .iter()
            .map(|e| e.label.chars().count())
            .max()
            .unwrap_or(0);
        24.0 + 8.0 + CHAR_W * widest as Real + 8.0
    }

    /// The height in pixels.
    pub fn height(&self) -> Real {
        ROW * self.entries.len() as Real + 6.0
    }

    /// The legend's rectangle with its top-left corner at `(x, y)`; `None` if empty.
    pub fn frame(&self, x: Real, y: Real) -> Option<Rect> {
        (!self.is_empty()).then(|| Rect {
            x,
            y,
            width: self.width(),
            height: self.height(),
        })
    }

    /// The legend's rectangle right of `plot`, 16 px from it, tops aligned.
    pub fn frame_right_of(&self, plot: &Rect) -> Option<Rect> {
        self.frame(plot.right() + 16.0, plot.y)
    }

    /// The entries drawn in `at`.
    pub fn draw(&self, at: &Rect) -> Group {
        let mut g = Group::new().set("class", "legend");
        for (k, e) in self.entries.iter().enumerate() {
            let y = at.y + ROW * (k as Real + 0.5) + 3.0;
            let (x0, x1) = (at.x + 4.0, at.x + 28.0);
            g = draw_swatch(g, &e.swatch, x0, x1, y).add(
                Text::new(e.label.clone())
                    .set("x", num(x1 + 8.0))
                    .set("y", num(y + 4.0)),
            );
        }
        g
    }
}

/// A horizontal line from `x0` to `x1` at `y`.
fn hline(x0: Real, x1: Real, y: Real, colour: &str, width: Real) -> Line {
    Line::new()
        .set("x1", num(x0))
        .set("x2", num(x1))
        .set("y1", num(y))
        .set("y2", num(y))
        .set("stroke", colour.to_string())
        .set("stroke-width", num(width))
}

/// `swatch` drawn between `x0` and `x1`, centred on row `y`, added to `g`.
fn draw_swatch(g: Group, swatch: &Swatch, x0: Real, x1: Real, y: Real) -> Group {
    let cx = (x0 + x1) / 2.0;
    match swatch {
        Swatch::Line {
            colour,
            dashed,
            halo,
        } => {
            let g = if *halo {
                g.add(hline(x0, x1, y, "#ffffff", 5.0))
            } else {
                g
            };
            let mut l = hline(x0, x1, y, colour, 2.0);
            if *dashed {
                l = l.set("stroke-dasharray", "6 3");
            }
            g.add(l)
        }
        Swatch::Band { colour } => g
            .add(
                Rectangle::new()
                    .set("x", num(x0))
                    .set("y", num(y - 6.0))
                    .set("width", num(x1 - x0))
                    .set("height", 12)
                    .set("fill", colour.clone())
                    .set("fill-opacity", 0.3),
            )
            .add(hline(x0, x1, y, colour, 2.0)),
        Swatch::Fill {
            fill,
            stroke,
            dashed,
        } => {
            let mut r = Rectangle::new()
                .set("x", num(x0))
                .set("y", num(y - 6.0))
                .set("width", num(x1 - x0))
                .set("height", 12)
                .set("fill", fill.clone());
            if let Some(s) = stroke {
                r = r.set("stroke", s.clone()).set("stroke-width", 1.5);
            }
            if *dashed {
                r = r.set("stroke-dasharray", "4 2");
            }
            g.add(r)
        }
        Swatch::Disc {
            fill,
            stroke,
            radius,
        } => {
            let mut c = Circle::new()
                .set("cx", num(cx))
                .set("cy", num(y))
                .set("r", num(*radius))
                .set("fill", fill.clone());
            if let Some(s) = stroke {
                c = c.set("stroke", s.clone()).set("stroke-width", 0.8);
            }
            g.add(c)
        }
        Swatch::Ring { colour } => g.add(
            Circle::new()
                .set("cx", num(cx))
                .set("cy", num(y))
                .set("r", 5)
                .set("fill", "none")
                .set("stroke", colour.clone())
                .set("stroke-width", 2.5),
        ),
        Swatch::Diamond { colour } => g.add(
            Polygon::new()
                .set(
                    "points",
                    format!(
                        "{},{} {},{} {},{} {},{}",
                        num(cx),
                        num(y - 6.0),
                        num(cx + 6.0),
                        num(y),
                        num(cx),
                        num(y + 6.0),
                        num(cx - 6.0),
                        num(y)
                    ),
                )
                .set("fill", colour.clone()),
        ),
        Swatch::Cross { colour } => segments(
            g,
            &[
                (cx - 5.0, cx + 5.0, y - 5.0, y + 5.0),
                (cx - 5.0, cx + 5.0, y + 5.0, y - 5.0),
            ],
            colour,
            2.0,
        ),
        Swatch::ErrorBar { colour } => segments(g, &error_bar(cx, y - 6.0, y + 6.0), colour, 1.5),
    }
}

/// Line segments `(x1, x2, y1, y2)` (pixels) in `colour`, `width` pixels wide, added to
/// `g`: the strokes of error bars and crosses.
pub fn segments(
    mut g: Group,
    segs: &[(Real, Real, Real, Real)],
    colour: &str,
    width: Real,
) -> Group {
    for &(x1, x2, y1, y2) in segs {
        g = g.add(
            Line::new()
                .set("x1", num(x1))
                .set("x2", num(x2))
                .set("y1", num(y1))
                .set("y2", num(y2))
                .set("stroke", colour.to_string())
                .set("stroke-width", num(width)),
        );
    }
    g
}

/// The three strokes of an error bar at pixel column `x` from row `lo` to row `hi`: the bar
/// and a cap 8 pixels wide at each end.
pub fn error_bar(x: Real, lo: Real, hi: Real) -> [(Real, Real, Real, Real); 3] {
    [
        (x, x, lo, hi),
        (x - 4.0, x + 4.0, lo, lo),
        (x - 4.0, x + 4.0, hi, hi),
    ]
}
