//! The heat maps: a value over two parameters with the threshold contour, the colour bar
//! and the legend; the success-rate map; the mean and interval-width maps side by side.

use grid::plot::{num, ticks};
use perform::figures::chart::Chart;
use svg::Document;
use svg::node::Blob;
use svg::node::element::{Group, Polyline, Rectangle, Title};

use super::cells::{Cells, RASTER, cells_of};
use super::colour::{BAR_GAP, BAR_W, Palette, TICK, colour_bar, definitions};
use super::contour::contour;
use super::data::Map2;
use super::layout::{
    CHAR_W, Frame, Layout, Legend, Swatch, dot, dot_swatch, hatch, legend_of, place, span,
};
use grid::plot::tick_labels;

/// Margins and plot size of a map, in pixels.
const MAP_LEFT: f64 = 72.0;
const MAP_TOP: f64 = 44.0;
const MAP_BOTTOM: f64 = 54.0;
const MAP_PLOT_W: f64 = 420.0;
const MAP_PLOT_H: f64 = 340.0;

/// A map's legend entries.
fn map_legend(
    map: &Map2,
    cells: Option<&Cells>,
    id: &str,
    palette: Palette,
    overlay: Option<&Overlay>,
) -> Legend {
    let mut entries = Vec::new();
    if let Some(t) = map.level(palette) {
        entries.push((
            Swatch::Line {
                colour: "#000000".into(),
                dashed: false,
                halo: true,
            },
            format!("threshold {}", num(t)),
        ));
    }
    if let Some(o) = overlay {
        entries.push((
            Swatch::Line {
                colour: "#000000".into(),
                dashed: true,
                halo: true,
            },
            o.label.clone(),
        ));
    }
    let (missing, scattered) = match cells {
        Some(Cells::Grid { values, .. }) => (values.iter().any(Option::is_none), false),
        Some(Cells::Raster { values, .. }) => (values.iter().any(Option::is_none), true),
        None => (true, false),
    };
    if missing {
        entries.push((hatch(format!("{id}-no-data")), "no data".into()));
    }
    if scattered {
        entries.push((dot_swatch(), "design point".into()));
    }
    legend_of(entries)
}

impl Map2 {
    /// The level whose contour is drawn: the threshold, or one half on a success map.
    fn level(&self, palette: Palette) -> Option<f64> {
        match palette {
            Palette::Viridis => self.threshold,
            Palette::Diverging => self.threshold.or(Some(0.5)),
        }
        .filter(|t| t.is_finite())
    }
}

/// The layout of a map, given its legend.
fn map_layout_with(map: &Map2, legend: &Legend) -> Layout {
    let plot = Frame {
        x: MAP_LEFT,
        y: MAP_TOP,
        width: MAP_PLOT_W,
        height: MAP_PLOT_H,
    };
    let vr = span(map.value_range);
    let widest_tick = tick_labels(&ticks(vr[0], vr[1]))
        .iter()
        .map(|t| t.chars().count())
        .max()
        .unwrap_or(1) as f64;
    // Bar, tick marks, tick labels, then the rotated label (one text line high).
    let bar_width = BAR_W + TICK + 4.0 + CHAR_W * widest_tick + 10.0 + 14.0;
    let colour_bar = Frame {
        x: plot.x + plot.width + BAR_GAP,
        y: plot.y,
        width: bar_width,
        height: plot.height,
    };
    let legend_frame = legend.frame(colour_bar.x + colour_bar.width + 16.0, plot.y);
    let right_edge = legend_frame.map_or(colour_bar.x + colour_bar.width, |l| l.x + l.width);
    Layout {
        width: (right_edge + 12.0).max(plot.x + plot.width + 24.0),
        height: MAP_TOP + MAP_PLOT_H + MAP_BOTTOM,
        plot,
        colour_bar: Some(colour_bar),
        legend: legend_frame,
    }
}

/// Where [`heat_map`] puts the plot, the colour bar and the legend; [`success_map`] and each
/// panel of [`score_maps`] are laid out the same way.
pub fn heat_map_layout(map: &Map2) -> Layout {
    let cells = cells_of(map);
    map_layout_with(
        map,
        &map_legend(map, cells.as_ref(), "map", Palette::Viridis, None),
    )
}

/// Another map's contour drawn dashed over a map, with its legend label.
struct Overlay {
    label: String,
    lines: Vec<Vec<(f64, f64)>>,
}

/// The contour of `level` on a map's cells: on the grid, or on the raster's pixel centres.
fn cells_contour(cells: Option<&Cells>, level: Option<f64>) -> Vec<Vec<(f64, f64)>> {
    match (cells, level) {
        (Some(Cells::Grid { xs, ys, values }), Some(t))
        | (Some(Cells::Raster { xs, ys, values, .. }), Some(t)) => contour(xs, ys, values, t),
        _ => Vec::new(),
    }
}

/// Contour lines in `chart`'s pixels, black on a white halo, dashed or solid.
fn contour_group(chart: &Chart, lines: &[Vec<(f64, f64)>], dashed: bool, title: &str) -> Group {
    let mut g = Group::new().set("class", "contour");
    for l in lines {
        let (lx, ly): (Vec<f64>, Vec<f64>) = l.iter().copied().unzip();
        let pts = chart.points(&lx, &ly);
        for (colour, width) in [("#ffffff", 4.5), ("#000000", 2.0)] {
            let mut p = Polyline::new()
                .set("points", pts.clone())
                .set("fill", "none")
                .set("stroke", colour)
                .set("stroke-width", width)
                .set("stroke-linejoin", "round");
            if dashed && colour == "#000000" {
                p = p.set("stroke-dasharray", "6 3");
            }
            g = g.add(p);
        }
    }
    g.add(Title::new(title.to_string()))
}

/// A heat map as a chart (not yet rendered); `id` prefixes the ids of its definitions so
/// two maps can share a document; `overlay` is another map's contour to draw dashed.
fn map_chart(map: &Map2, palette: Palette, id: &str, overlay: Option<&Overlay>) -> Chart {
    let (xr, yr, vr) = (span(map.x.range), span(map.y.range), span(map.value_range));
    let cells = cells_of(map);
    let legend = map_legend(map, cells.as_ref(), id, palette, overlay);
    let layout = map_layout_with(map, &legend);
    let mut chart = Chart::new(&map.title, xr, yr, &map.x.label(), &map.y.label());
    place(&mut chart, &layout);
    let hatch = format!("{id}-no-data");
    let gradient = format!("{id}-colours");
    chart.body = std::mem::take(&mut chart.body).add(definitions(&hatch, &gradient, palette));
    let fill = |v: Option<f64>| match v {
        Some(v) => palette.colour((v - vr[0]) / (vr[1] - vr[0])),
        None => format!("url(#{hatch})"),
    };
    let level = map.level(palette);
    draw_cells(&mut chart, cells.as_ref(), xr, yr, fill);
    if let Some(o) = overlay {
        let g = contour_group(&chart, &o.lines, true, &o.label);
        chart.body = std::mem::take(&mut chart.body).add(g);
    }
    if let Some(t) = level {
        let lines = cells_contour(cells.as_ref(), Some(t));
        let g = contour_group(&chart, &lines, false, &format!("threshold {}", num(t)));
        chart.body = std::mem::take(&mut chart.body).add(g);
    }
    if let Some(bar) = layout.colour_bar {
        chart.body = std::mem::take(&mut chart.body).add(colour_bar(
            &bar,
            vr,
            &map.value_label,
            &gradient,
            level,
        ));
    }
    if let Some(at) = layout.legend {
        chart.body = std::mem::take(&mut chart.body).add(legend.draw(&at));
    }
    chart
}

/// Draws a map's cells into `chart`, each filled by `fill` of its value: the grid's
/// rectangles, or the raster's runs of pixels with the design points as dots, or one
/// no-data rectangle over the plot if there are no cells.
fn draw_cells(
    chart: &mut Chart,
    cells: Option<&Cells>,
    xr: [f64; 2],
    yr: [f64; 2],
    fill: impl Fn(Option<f64>) -> String,
) {
    match cells {
        Some(Cells::Grid { xs, ys, values }) => {
            let edges = |v: &[f64], r: [f64; 2], i: usize| {
                let lo = if i == 0 {
                    r[0]
                } else {
                    0.5 * (v[i - 1] + v[i])
                };
                let hi = if i + 1 == v.len() {
                    r[1]
                } else {
                    0.5 * (v[i] + v[i + 1])
                };
                (lo.clamp(r[0], r[1]), hi.clamp(r[0], r[1]))
            };
            for (j, _) in ys.iter().enumerate() {
                for (i, _) in xs.iter().enumerate() {
                    let (x0, x1) = edges(xs, xr, i);
                    let (y0, y1) = edges(ys, yr, j);
                    if x1 > x0 && y1 > y0 {
                        chart.rect(x0, y0, x1, y1, &fill(values[j * xs.len() + i]));
                    }
                }
            }
        }
        Some(Cells::Raster {
            nearest,
            values,
            samples,
            ..
        }) => {
            let (dx, dy) = (
                (xr[1] - xr[0]) / RASTER as f64,
                (yr[1] - yr[0]) / RASTER as f64,
            );
            // One rectangle per run of pixels with the same nearest sample along a row.
            for j in 0..RASTER {
                let mut i = 0;
                while i < RASTER {
                    let k = nearest[j * RASTER + i];
                    let mut e = i + 1;
                    while e < RASTER && nearest[j * RASTER + e] == k {
                        e += 1;
                    }
                    let (x0, x1) = (xr[0] + i as f64 * dx, xr[0] + e as f64 * dx);
                    let (y0, y1) = (yr[0] + j as f64 * dy, yr[0] + (j + 1) as f64 * dy);
                    chart.rect(x0, y0, x1, y1, &fill(values[j * RASTER + i]));
                    i = e;
                }
            }
            let mut g = Group::new().set("class", "design-points");
            for s in samples {
                if (xr[0]..=xr[1]).contains(&s.x) && (yr[0]..=yr[1]).contains(&s.y) {
                    g = g.add(dot(chart.px(s.x), chart.py(s.y)));
                }
            }
            chart.body = std::mem::take(&mut chart.body).add(g);
        }
        None => {
            chart.rect(xr[0], yr[0], xr[1], yr[1], &fill(None));
        }
    }
}

/// A heat map of a value over two parameters, as SVG text.
///
/// A full grid of samples is drawn as one rectangle per point, reaching half-way to its
/// neighbours (and to the axis range at the edges); the threshold contour is found by
/// [`contour`] on the grid. Scattered samples (Halton, Sobol, random, adaptive designs) are
/// drawn without a Voronoi diagram: the plot is rasterised into [`RASTER`] x [`RASTER`]
/// pixels, each coloured by its nearest sample (distance in shares of each axis' range), and
/// the contour is found on that raster; the samples are marked as dots. Samples without a
/// value are hatched grey ("no data"); samples with non-finite coordinates are skipped. The
/// colour bar (viridis over `value_range`, round ticks, the threshold marked) and the legend
/// sit right of the plot, where [`heat_map_layout`] says. An empty or non-finite axis or
/// value range is widened by one either side (or replaced by `[0, 1]`).
pub fn heat_map(map: &Map2) -> String {
    map_chart(map, Palette::Viridis, "map", None).render()
}

/// A success-rate map: as [`heat_map`], but on a diverging palette (red for 0, white for
/// one half, blue for 1, over `value_range`, normally `(0, 1)`) with the contour of the
/// threshold, one half if the map has none.
pub fn success_map(map: &Map2) -> String {
    map_chart(map, Palette::Diverging, "success", None).render()
}

/// The mean score map and the interval-width map side by side in one SVG, each as
/// [`heat_map`] draws it; the mean map's threshold contour is drawn dashed on the width map
/// too (named `<mean's value label> = <threshold>`), so the width along the boundary can be
/// read. The width map's own threshold, if any, is drawn solid.
pub fn score_maps(mean: &Map2, width: &Map2) -> String {
    let a = map_chart(mean, Palette::Viridis, "mean", None);
    let overlay = mean.level(Palette::Viridis).map(|t| Overlay {
        label: format!("{} = {}", mean.value_label, num(t)),
        lines: cells_contour(cells_of(mean).as_ref(), Some(t)),
    });
    let b = map_chart(width, Palette::Viridis, "width", overlay.as_ref());
    let (wa, w, h) = (a.w, a.w + b.w, a.h.max(b.h));
    Document::new()
        .set("xmlns", "http://www.w3.org/2000/svg")
        .set("width", num(w))
        .set("height", num(h))
        .set("viewBox", format!("0 0 {} {}", num(w), num(h)))
        .add(Title::new(format!("{}; {}", mean.title, width.title)))
        .add(
            Rectangle::new()
                .set("width", num(w))
                .set("height", num(h))
                .set("fill", "#ffffff"),
        )
        .add(
            Group::new()
                .set("class", "panel")
                .add(Blob::new(a.render())),
        )
        .add(
            Group::new()
                .set("class", "panel")
                .set("transform", format!("translate({} 0)", num(wa)))
                .add(Blob::new(b.render())),
        )
        .to_string()
}
