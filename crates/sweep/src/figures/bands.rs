//! The score bands: the score against one parameter, a line and a shaded band per
//! autonomy, with the threshold dashed.

use grid::plot::{error_bar, num, segments};
use grid::svg::PALETTE;
use perform::figures::chart::Chart;
use svg::node::element::{Circle, ClipPath, Definitions, Group, Rectangle};

use super::data::{Axis, Band, BandPoint};
use super::layout::{Frame, Layout, Legend, Swatch, legend_of, place, span};

/// Margins and plot size of a band figure, in pixels.
const BAND_LEFT: f64 = 72.0;
const BAND_TOP: f64 = 44.0;
const BAND_BOTTOM: f64 = 54.0;
const BAND_PLOT_W: f64 = 480.0;
const BAND_PLOT_H: f64 = 320.0;

fn band_legend(bands: &[Band], threshold: Option<f64>) -> Legend {
    let mut entries: Vec<(Swatch, String)> = bands
        .iter()
        .enumerate()
        .map(|(k, b)| {
            (
                Swatch::Band {
                    colour: PALETTE[k % PALETTE.len()].into(),
                },
                b.label.clone(),
            )
        })
        .collect();
    if let Some(t) = threshold.filter(|t| t.is_finite()) {
        entries.push((
            Swatch::Line {
                colour: "#000000".into(),
                dashed: true,
                halo: false,
            },
            format!("threshold {}", num(t)),
        ));
    }
    legend_of(entries)
}

/// Where [`score_bands`] puts the plot and the legend.
pub fn score_bands_layout(bands: &[Band], threshold: Option<f64>) -> Layout {
    band_layout_with(&band_legend(bands, threshold))
}

fn band_layout_with(legend: &Legend) -> Layout {
    let plot = Frame {
        x: BAND_LEFT,
        y: BAND_TOP,
        width: BAND_PLOT_W,
        height: BAND_PLOT_H,
    };
    let legend_frame = legend.frame(plot.x + plot.width + 16.0, plot.y);
    let right_edge = legend_frame.map_or(plot.x + plot.width, |l| l.x + l.width);
    let bottom = legend_frame.map_or(0.0, |l| l.y + l.height);
    Layout {
        width: right_edge + 16.0,
        height: (BAND_TOP + BAND_PLOT_H + BAND_BOTTOM).max(bottom + 8.0),
        plot,
        colour_bar: None,
        legend: legend_frame,
    }
}

/// The score against one parameter: per autonomy (in palette order) a line through the
/// means and the band from `lower` to `upper` shaded, a lone point drawn as an error bar;
/// the threshold as a dashed line; the legend right of the plot, where
/// [`score_bands_layout`] says. Points with a non-finite coordinate are skipped; what lies
/// outside `y_range` is clipped at the frame.
pub fn score_bands(
    title: &str,
    x: &Axis,
    y_label: &str,
    y_range: (f64, f64),
    bands: &[Band],
    threshold: Option<f64>,
) -> String {
    let (xr, yr) = (span(x.range), span(y_range));
    let legend = band_legend(bands, threshold);
    let layout = band_layout_with(&legend);
    let mut chart = Chart::new(title, xr, yr, &x.label(), y_label);
    place(&mut chart, &layout);
    for (k, band) in bands.iter().enumerate() {
        draw_band(&mut chart, band, PALETTE[k % PALETTE.len()]);
    }
    if let Some(t) = threshold.filter(|t| t.is_finite()) {
        chart.line(&xr, &[t, t], "#000000", 1.5, true);
    }
    // Clip the data to the plot rectangle.
    let clip = ClipPath::new().set("id", "bands-plot").add(
        Rectangle::new()
            .set("x", num(layout.plot.x))
            .set("y", num(layout.plot.y))
            .set("width", num(layout.plot.width))
            .set("height", num(layout.plot.height)),
    );
    let data = std::mem::take(&mut chart.body).set("clip-path", "url(#bands-plot)");
    chart.body = Group::new().add(Definitions::new().add(clip)).add(data);
    if let Some(at) = layout.legend {
        chart.body = std::mem::take(&mut chart.body).add(legend.draw(&at));
    }
    chart.render()
}

/// Draws one autonomy's band into `chart` in `colour`: the band and the line through the
/// means if it has two points or more, an error bar if it has one, and a dot per point.
fn draw_band(chart: &mut Chart, band: &Band, colour: &str) {
    let mut pts: Vec<BandPoint> = band
        .points
        .iter()
        .filter(|p| {
            p.x.is_finite() && p.mean.is_finite() && p.lower.is_finite() && p.upper.is_finite()
        })
        .copied()
        .collect();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x));
    let xs: Vec<f64> = pts.iter().map(|p| p.x).collect();
    let means: Vec<f64> = pts.iter().map(|p| p.mean).collect();
    let lower: Vec<f64> = pts.iter().map(|p| p.lower.min(p.upper)).collect();
    let upper: Vec<f64> = pts.iter().map(|p| p.lower.max(p.upper)).collect();
    if pts.len() >= 2 {
        chart.band(&xs, &lower, &upper, colour);
        chart.line(&xs, &means, colour, 2.0, false);
    }
    let mut g = Group::new().set("class", "points");
    for p in 0..pts.len() {
        let (cx, cy) = (chart.px(xs[p]), chart.py(means[p]));
        if pts.len() == 1 {
            let (lo, hi) = (chart.py(lower[p]), chart.py(upper[p]));
            g = segments(g, &error_bar(cx, lo, hi), colour, 1.5);
        }
        g = g.add(
            Circle::new()
                .set("cx", num(cx))
                .set("cy", num(cy))
                .set("r", 2.5)
                .set("fill", colour),
        );
    }
    chart.body = std::mem::take(&mut chart.body).add(g);
}
