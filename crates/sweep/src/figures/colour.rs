//! The maps' colours: the palettes, the definitions (no-data hatching, gradient) and the
//! colour bar.

use grid::plot::{num, tick_labels, ticks};
use perform::figures::chart::colour_map;
use svg::node::element::{
    Definitions, Group, Line, LinearGradient, Pattern, Rectangle, Stop, Text,
};

use super::layout::{CHAR_W, Frame};

/// The fill of a cell without data (a pattern of grey hatching).
const NO_DATA_GREY: &str = "#d9d9d9";
/// The colour bar: gap from the plot, bar width, tick length.
pub(super) const BAR_GAP: f64 = 16.0;
pub(super) const BAR_W: f64 = 16.0;
pub(super) const TICK: f64 = 5.0;

/// A colour palette of the maps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Palette {
    /// perform's viridis map: dark (low) to yellow (high).
    Viridis,
    /// Red (0) through white (one half) to blue (1), ColorBrewer's RdBu.
    Diverging,
}

impl Palette {
    pub(super) fn colour(self, t: f64) -> String {
        match self {
            Palette::Viridis => colour_map(t),
            Palette::Diverging => diverging(t),
        }
    }
}

/// ColorBrewer's five-class RdBu, linear between its classes, for `t` in [0, 1].
fn diverging(t: f64) -> String {
    const STOPS: [[f64; 3]; 5] = [
        [202.0, 0.0, 32.0],
        [244.0, 165.0, 130.0],
        [247.0, 247.0, 247.0],
        [146.0, 197.0, 222.0],
        [5.0, 113.0, 176.0],
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = t * 4.0;
    let k = (s.floor() as usize).min(3);
    let f = s - k as f64;
    let c: Vec<u8> = (0..3)
        .map(|i| (STOPS[k][i] + f * (STOPS[k + 1][i] - STOPS[k][i])).round() as u8)
        .collect();
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// The hatching of cells without data and the colour bar's gradient.
pub(super) fn definitions(hatch: &str, gradient: &str, palette: Palette) -> Definitions {
    let pattern = Pattern::new()
        .set("id", hatch)
        .set("patternUnits", "userSpaceOnUse")
        .set("width", 6)
        .set("height", 6)
        .set("patternTransform", "rotate(45)")
        .add(
            Rectangle::new()
                .set("width", 6)
                .set("height", 6)
                .set("fill", NO_DATA_GREY),
        )
        .add(
            Line::new()
                .set("x1", 0)
                .set("y1", 0)
                .set("x2", 0)
                .set("y2", 6)
                .set("stroke", "#8c8c8c")
                .set("stroke-width", 2),
        );
    // Both palettes are linear between stops at quarters, so 17 stops reproduce them.
    let mut grad = LinearGradient::new()
        .set("id", gradient)
        .set("x1", 0)
        .set("y1", 1)
        .set("x2", 0)
        .set("y2", 0);
    for k in 0..=16 {
        let t = k as f64 / 16.0;
        grad = grad.add(
            Stop::new()
                .set("offset", num(t))
                .set("stop-color", palette.colour(t)),
        );
    }
    Definitions::new().add(pattern).add(grad)
}

/// The colour bar in `at`: the gradient, round ticks with labels, the threshold marked and
/// the value label.
pub(super) fn colour_bar(
    at: &Frame,
    vr: [f64; 2],
    label: &str,
    gradient: &str,
    level: Option<f64>,
) -> Group {
    let (top, bottom) = (at.y, at.y + at.height);
    let y_of = |v: f64| bottom - (v - vr[0]) / (vr[1] - vr[0]) * (bottom - top);
    let mut g = Group::new().set("class", "colour-bar").add(
        Rectangle::new()
            .set("x", num(at.x))
            .set("y", num(top))
            .set("width", num(BAR_W))
            .set("height", num(at.height))
            .set("fill", format!("url(#{gradient})"))
            .set("stroke", "#000000"),
    );
    let x1 = at.x + BAR_W;
    let ts = ticks(vr[0], vr[1]);
    let labels = tick_labels(&ts);
    let widest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0);
    for (&t, text) in ts.iter().zip(labels) {
        let y = y_of(t);
        g = g
            .add(
                Line::new()
                    .set("x1", num(x1))
                    .set("x2", num(x1 + TICK))
                    .set("y1", num(y))
                    .set("y2", num(y))
                    .set("stroke", "#000000"),
            )
            .add(
                Text::new(text)
                    .set("class", "tick")
                    .set("x", num(x1 + TICK + 4.0))
                    .set("y", num(y + 4.0)),
            );
    }
    if let Some(t) = level.filter(|t| (vr[0]..=vr[1]).contains(t)) {
        let y = y_of(t);
        for (colour, width) in [("#ffffff", 4.5), ("#000000", 2.0)] {
            g = g.add(
                Line::new()
                    .set("x1", num(at.x - 3.0))
                    .set("x2", num(x1 + 3.0))
                    .set("y1", num(y))
                    .set("y2", num(y))
                    .set("stroke", colour)
                    .set("stroke-width", width),
            );
        }
    }
    let lx = x1 + TICK + 4.0 + CHAR_W * widest as f64 + 14.0;
    let ly = (top + bottom) / 2.0;
    g.add(
        Text::new(label.to_string())
            .set("x", num(lx))
            .set("y", num(ly))
            .set("text-anchor", "middle")
            .set("transform", format!("rotate(-90 {} {})", num(lx), num(ly))),
    )
}
