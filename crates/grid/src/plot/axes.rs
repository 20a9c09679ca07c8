//! The plot frame with round ticks and axis labels, and the scale bar of a map.

use super::legend::{CHAR_W, Rect};
use super::ticks::{num, tick_labels, ticks};
use crate::Real;
use svg::node::element::{Group, Line, Rectangle, Text};

/// Length of a tick mark in pixels.
const TICK: Real = 5.0;

/// The frame of `plot` with round ticks ([`ticks`]) and their labels ([`tick_labels`]) on
/// the bottom and left edges, for data ranges `x` and `y` (y up), and the axis labels:
/// `xlabel` centred under the tick labels, `ylabel` rotated left of the widest y tick label.
/// `grid_lines` adds light horizontal lines at the y ticks. A range that is not increasing
/// and finite draws no ticks.
///
/// ```
/// use grid::plot::{Rect, axes};
/// let plot = Rect { x: 64.0, y: 40.0, width: 500.0, height: 300.0 };
/// let svg = axes(&plot, [0.0, 100.0], [0.0, 10.0], "x (m)", "score (0-10)", false).to_string();
/// assert!(svg.contains("100") && svg.contains("x (m)"));
/// ```
pub fn axes(
    plot: &Rect,
    x: [Real; 2],
    y: [Real; 2],
    xlabel: &str,
    ylabel: &str,
    grid_lines: bool,
) -> Group {
    let px = |v: Real| plot.x + (v - x[0]) / (x[1] - x[0]) * plot.width;
    let py = |v: Real| plot.bottom() - (v - y[0]) / (y[1] - y[0]) * plot.height;
    let mut g = Group::new().set("class", "axes").add(
        Rectangle::new()
            .set("x", num(plot.x))
            .set("y", num(plot.y))
            .set("width", num(plot.width))
            .set("height", num(plot.height))
            .set("fill", "none")
            .set("stroke", "#000000"),
    );
    let increasing = |r: [Real; 2]| r[0].is_finite() && r[1].is_finite() && r[1] > r[0];
    let xt = if increasing(x) {
        ticks(x[0], x[1])
    } else {
        Vec::new()
    };
    let yt = if increasing(y) {
        ticks(y[0], y[1])
    } else {
        Vec::new()
    };
    let bottom = plot.bottom();
    for (t, text) in xt.iter().zip(tick_labels(&xt)) {
        let cx = px(*t);
        g = g.add(tick(cx, cx, bottom, bottom + TICK)).add(
            Text::new(text)
                .set("class", "tick")
                .set("x", num(cx))
                .set("y", num(bottom + TICK + 13.0))
                .set("text-anchor", "middle"),
        );
    }
    let ylabels = tick_labels(&yt);
    let widest = ylabels.iter().map(|l| l.chars().count()).max().unwrap_or(1);
    for (t, text) in yt.iter().zip(ylabels) {
        let cy = py(*t);
        if grid_lines {
            g = g.add(
                Line::new()
                    .set("x1", num(plot.x))
                    .set("x2", num(plot.right()))
                    .set("y1", num(cy))
                    .set("y2", num(cy))
                    .set("stroke", "#e0e0e0"),
            );
        }
        g = g.add(tick(plot.x - TICK, plot.x, cy, cy)).add(
            Text::new(text)
                .set("class", "tick")
                .set("x", num(plot.x - TICK - 3.0))
                .set("y", num(cy + 4.0))
                .set("text-anchor", "end"),
        );
    }
    let lx = plot.x - TICK - 3.0 - CHAR_W * widest as Real - 10.0;
    let ly = plot.y + plot.height / 2.0;
    g.add(
        Text::new(xlabel.to_string())
            .set("class", "axis-label")
            .set("x", num(plot.x + plot.width / 2.0))
            .set("y", num(bottom + TICK + 32.0))
            .set("text-anchor", "middle"),
    )
    .add(
        Text::new(ylabel.to_string())
            .set("class", "axis-label")
            .set("x", num(lx))
            .set("y", num(ly))
            .set("text-anchor", "middle")
            .set("transform", format!("rotate(-90 {} {})", num(lx), num(ly))),
    )
}

fn tick(x1: Real, x2: Real, y1: Real, y2: Real) -> Line {
    Line::new()
        .set("x1", num(x1))
        .set("x2", num(x2))
        .set("y1", num(y1))
        .set("y2", num(y2))
        .set("stroke", "#000000")
}

/// The scale bar's length for a map `width` metres wide: the largest 1, 2 or 5 times a power
/// of ten not over a quarter of the width; 1 m for a width that is not positive and finite.
///
/// ```
/// use grid::plot::scale_bar_length;
/// assert_eq!(scale_bar_length(100.0), 20.0);
/// assert_eq!(scale_bar_length(1000.0), 200.0);
/// assert_eq!(scale_bar_length(30.0), 5.0);
/// ```
pub fn scale_bar_length(width: Real) -> Real {
    if !(width.is_finite() && width > 0.0) {
        return 1.0;
    }
    let quarter = width / 4.0;
    let mag = 10f64.powf(quarter.log10().floor());
    [5.0, 2.0, 1.0]
        .iter()
        .map(|m| m * mag)
        .find(|l| *l <= quarter * (1.0 + 1e-9))
        .unwrap_or(mag)
}

/// A scale bar `metres` long at `pixels_per_metre`, its left end at `(x, y)` (pixels):
/// alternating black and white halves with end ticks, and the length written above
/// (`20 m`).
pub fn scale_bar(x: Real, y: Real, metres: Real, pixels_per_metre: Real) -> Group {
    let w = metres * pixels_per_metre;
    let label = format!("{} m", num(metres));
    let mut g = Group::new().set("class", "scale-bar");
    for (k, fill) in ["#000000", "#ffffff"].iter().enumerate() {
        g = g.add(
            Rectangle::new()
                .set("x", num(x + k as Real * w / 2.0))
                .set("y", num(y))
                .set("width", num(w / 2.0))
                .set("height", 5)
                .set("fill", *fill)
                .set("stroke", "#000000"),
        );
    }
    g.add(
        Text::new(label)
            .set("x", num(x + w / 2.0))
            .set("y", num(y - 4.0))
            .set("text-anchor", "middle"),
    )
}
