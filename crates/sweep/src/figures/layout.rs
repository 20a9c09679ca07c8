//! Where a figure puts its parts: its rectangles, the drawable ranges, and the legend each
//! figure sets right of its plot (grid's [`grid::plot::Legend`], shared with every figure).

use grid::plot::num;
pub(super) use grid::plot::{CHAR_W, Legend, Swatch};
use perform::figures::chart::Chart;
use svg::node::element::Circle;

/// A rectangle of a figure in SVG pixels (y grows downwards): grid's [`grid::plot::Rect`], the one
/// every figure shares.
pub use grid::plot::Rect as Frame;

/// Where a figure puts its parts, in SVG pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    /// The figure's width.
    pub width: f64,
    /// The figure's height.
    pub height: f64,
    /// The plot rectangle (the frame the data is drawn in).
    pub plot: Frame,
    /// The colour bar with its tick labels and label, if the figure has one.
    pub colour_bar: Option<Frame>,
    /// The legend, if the figure has one.
    pub legend: Option<Frame>,
}

/// Sets `chart`'s size and margins to `layout`'s, so that its plot is `layout.plot`.
pub(super) fn place(chart: &mut Chart, layout: &Layout) {
    chart.w = layout.width;
    chart.h = layout.height;
    chart.left = layout.plot.x;
    chart.top = layout.plot.y;
    chart.right = layout.width - layout.plot.x - layout.plot.width;
    chart.bottom = layout.height - layout.plot.y - layout.plot.height;
}

/// A drawable range: `(lo, hi)` sorted; an empty range is widened by one either side; a
/// non-finite one becomes `[0, 1]`.
pub(super) fn span(r: (f64, f64)) -> [f64; 2] {
    let (a, b) = r;
    if !(a.is_finite() && b.is_finite()) {
        return [0.0, 1.0];
    }
    let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
    if hi > lo {
        [lo, hi]
    } else {
        [lo - 1.0, hi + 1.0]
    }
}

/// The legend of `entries` (swatch, label), top-down.
pub(super) fn legend_of(entries: Vec<(Swatch, String)>) -> Legend {
    let mut legend = Legend::default();
    for (swatch, label) in entries {
        legend.push(swatch, label);
    }
    legend
}

/// The legend swatch of cells without data: the hatching `pattern`.
pub(super) fn hatch(pattern: String) -> Swatch {
    Swatch::Fill {
        fill: format!("url(#{pattern})"),
        stroke: Some("#808080".into()),
        dashed: false,
    }
}

/// The legend swatch of a design point, as [`dot`] draws it.
pub(super) fn dot_swatch() -> Swatch {
    Swatch::Disc {
        fill: "#ffffff".into(),
        stroke: Some("#000000".into()),
        radius: 2.0,
    }
}

/// A design point's marker at pixel `(x, y)`.
pub(super) fn dot(x: f64, y: f64) -> Circle {
    Circle::new()
        .set("cx", num(x))
        .set("cy", num(y))
        .set("r", 2)
        .set("fill", "#ffffff")
        .set("stroke", "#000000")
        .set("stroke-width", 0.8)
}
