//! The figures: contours against analytic fields, well-formed and deterministic SVG, round
//! ticks, and the colour bar and legend outside the plot.
//!
//! Set `SWEEP_FIGURE_DIR` to a directory to have `example_figures` write its SVGs there for
//! viewing.

use perform::figures::chart::ticks;
use sweep::figures::{
    Axis, Band, BandPoint, Layout, Map2, MapSample, contour, heat_map, heat_map_layout,
    score_bands, score_bands_layout, score_maps, success_map, unit_of,
};

/// Checks that `svg` is one `<svg>` element with balanced tags and no non-finite number.
fn assert_well_formed(svg: &str) {
    assert!(
        svg.starts_with("<svg"),
        "starts with {:?}",
        &svg[..20.min(svg.len())]
    );
    assert!(svg.ends_with("</svg>"));
    for bad in ["NaN", "nan", "inf"] {
        assert!(!svg.contains(bad), "contains {bad}");
    }
    let mut stack: Vec<&str> = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        let end = rest[start..].find('>').expect("a tag is closed") + start;
        let tag = &rest[start + 1..end];
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(stack.pop(), Some(name.trim()), "closing {name}");
        } else if !tag.ends_with('/') {
            let name = tag.split_whitespace().next().expect("a tag has a name");
            stack.push(name);
        }
        rest = &rest[end + 1..];
    }
    assert!(stack.is_empty(), "unclosed {stack:?}");
}

/// The numbers of the colour bar's `<text class="tick" ...>` elements.
fn tick_labels(svg: &str) -> Vec<f64> {
    // The axes' tick labels carry the class too (grid::plot::axes, issue 16); the colour
    // bar's are the ones inside its group.
    let bar = &svg[svg.find("<g class=\"colour-bar\"").expect("a colour bar")..];
    let bar = &bar[..bar.find("</g>").expect("the bar's group ends")];
    bar.split("<text class=\"tick\"")
        .skip(1)
        .map(|s| {
            let body = &s[s.find('>').expect("tag ends") + 1..s.find("</text>").expect("closed")];
            body.trim().parse().expect("a tick label is a number")
        })
        .collect()
}

/// The value of attribute `name` of the root element.
fn root_attribute(svg: &str, name: &str) -> f64 {
    let head = &svg[..svg.find('>').expect("root tag ends")];
    let key = format!(" {name}=\"");
    let at = head.find(&key).expect("attribute present") + key.len();
    head[at..at + head[at..].find('"').expect("quoted")]
        .parse()
        .expect("a number")
}

/// Whether consecutive ticks are a round step apart: 1, 2, 2.5 or 5 times a power of ten,
/// and each tick a multiple of it (the definition of round the figures promise).
fn assert_round(ts: &[f64]) {
    assert!(ts.len() >= 2, "{ts:?}");
    let step = ts[1] - ts[0];
    let mag = 10f64.powf(step.log10().floor());
    let m = step / mag;
    assert!(
        [1.0, 2.0, 2.5, 5.0, 10.0]
            .iter()
            .any(|r| (m - r).abs() < 1e-6),
        "step {step} of {ts:?}"
    );
    for w in ts.windows(2) {
        assert!(((w[1] - w[0]) - step).abs() < 1e-6 * step, "{ts:?}");
    }
    for t in ts {
        let k = t / step;
        assert!(
            (k - k.round()).abs() < 1e-6,
            "{t} is not a multiple of {step}"
        );
    }
}

fn axis(name: &str, range: (f64, f64)) -> Axis {
    Axis::of(name, range)
}

/// An `nx` x `ny` grid over `[0, 1]^2` with the value `f(x, y)`.
fn grid_map(nx: usize, ny: usize, f: impl Fn(f64, f64) -> Option<f64>) -> Map2 {
    let mut samples = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            let (x, y) = (i as f64 / (nx - 1) as f64, j as f64 / (ny - 1) as f64);
            samples.push(MapSample {
                x,
                y,
                value: f(x, y),
            });
        }
    }
    Map2 {
        title: "mean score".into(),
        x: axis("obstacles[0].offset.x", (0.0, 1.0)),
        y: axis("obstacles[0].offset.y", (0.0, 1.0)),
        samples,
        value_label: "mean crisp score".into(),
        value_range: (0.0, 10.0),
        threshold: Some(5.0),
    }
}

/// The radical inverse of `k` in `base` (van der Corput), for a Halton design.
fn radical_inverse(mut k: u64, base: u64) -> f64 {
    let (mut r, mut f) = (0.0, 1.0 / base as f64);
    while k > 0 {
        r += f * (k % base) as f64;
        k /= base;
        f /= base as f64;
    }
    r
}

fn halton_map(n: u64) -> Map2 {
    let samples = (1..=n)
        .map(|k| {
            let (u, v) = (radical_inverse(k, 2), radical_inverse(k, 3));
            let (x, y) = (-3.0 + 6.0 * u, -0.2 + 0.4 * v);
            // A score falling with the offset's distance from 1 m and with the current.
            let score = 10.0 - 2.0 * (x - 1.0).abs() - 15.0 * y.abs();
            MapSample {
                x,
                y,
                value: (k % 37 != 0).then_some(score.clamp(0.0, 10.0)),
            }
        })
        .collect();
    Map2 {
        title: "mean score, Halton design".into(),
        x: axis("obstacles[0].offset.y", (-3.0, 3.0)),
        y: axis("current.velocity.x", (-0.2, 0.2)),
        samples,
        value_label: "mean crisp score".into(),
        value_range: (0.0, 10.0),
        threshold: Some(7.0),
    }
}

fn bands() -> Vec<Band> {
    let band = |label: &str, f: &dyn Fn(f64) -> f64, half: f64| Band {
        label: label.into(),
        points: (0..13)
            .map(|k| {
                let x = -3.0 + 0.5 * k as f64;
                let m = f(x);
                BandPoint {
                    x,
                    mean: m,
                    lower: m - half * (1.0 + 0.2 * x.abs()),
                    upper: m + half * (1.0 + 0.1 * x.abs()),
                }
            })
            .collect(),
    };
    vec![
        band("PFM/A*", &|x| 8.0 - 0.3 * x * x, 0.6),
        band("PRM", &|x| 7.0 - 0.5 * x.abs(), 1.0),
    ]
}

#[test]
fn contour_of_linear_field_is_the_vertical_line_at_the_level() {
    // value = x on an 11 x 11 grid of [0, 1]^2: the 0.5 contour is x = 0.5 exactly, from the
    // bottom edge to the top edge.
    let xs: Vec<f64> = (0..11).map(|i| i as f64 / 10.0).collect();
    let ys = xs.clone();
    let values: Vec<Option<f64>> = (0..121).map(|k| Some(xs[k % 11])).collect();
    let lines = contour(&xs, &ys, &values, 0.5);
    assert_eq!(lines.len(), 1);
    for &(x, _) in &lines[0] {
        assert!((x - 0.5).abs() < 1e-9, "vertex at x = {x}");
    }
    let ys_on: Vec<f64> = lines[0].iter().map(|p| p.1).collect();
    assert_eq!(ys_on.len(), 11);
    assert!(
        (ys_on[0] - 0.0).abs() < 1e-12 && (ys_on[10] - 1.0).abs() < 1e-12
            || (ys_on[0] - 1.0).abs() < 1e-12 && ys_on[10].abs() < 1e-12
    );
    // Off the nodes: the 0.45 contour interpolates half-way between columns 4 and 5.
    for &(x, _) in &contour(&xs, &ys, &values, 0.45)[0] {
        assert!((x - 0.45).abs() < 1e-9, "vertex at x = {x}");
    }
}

#[test]
fn contour_of_distance_field_is_a_closed_circle() {
    // value = distance from the centre on a 41 x 41 grid of [-1, 1]^2 (cell 0.05): the
    // contour of r = 0.6 is one closed line whose vertices lie within a cell of the circle.
    let n = 41;
    let xs: Vec<f64> = (0..n)
        .map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64)
        .collect();
    let ys = xs.clone();
    let values: Vec<Option<f64>> = (0..n * n)
        .map(|k| Some(xs[k % n].hypot(ys[k / n])))
        .collect();
    let lines = contour(&xs, &ys, &values, 0.6);
    assert_eq!(lines.len(), 1);
    let line = &lines[0];
    assert!(line.len() > 40);
    assert_eq!(line.first(), line.last(), "closed");
    for &(x, y) in line {
        assert!(
            (x.hypot(y) - 0.6).abs() < 0.05,
            "vertex at distance {}",
            x.hypot(y)
        );
    }
}

#[test]
fn contour_skips_missing_values_and_resolves_saddles() {
    let xs = [0.0, 1.0];
    let ys = [0.0, 1.0];
    assert!(contour(&xs, &ys, &[Some(0.0), None, Some(1.0), Some(1.0)], 0.5).is_empty());
    assert!(
        contour(
            &xs,
            &ys,
            &[Some(0.0), Some(f64::NAN), Some(1.0), Some(1.0)],
            0.5
        )
        .is_empty()
    );
    assert!(
        contour(&xs, &ys, &[Some(0.0)], 0.5).is_empty(),
        "too few values"
    );
    assert!(contour(&xs, &ys, &[Some(0.0); 4], f64::NAN).is_empty());
    // A saddle: two lines, each cutting one corner.
    let saddle = contour(&xs, &ys, &[Some(1.0), Some(0.0), Some(0.0), Some(1.0)], 0.5);
    assert_eq!(saddle.len(), 2);
    for l in &saddle {
        assert_eq!(l.len(), 2);
    }
}

#[test]
fn heat_map_of_grid_is_well_formed_and_deterministic() {
    let map = grid_map(11, 9, |x, y| {
        Some(10.0 * (0.3 + 0.7 * x - 0.4 * y).clamp(0.0, 1.0))
    });
    let svg = heat_map(&map);
    assert_well_formed(&svg);
    assert_eq!(svg, heat_map(&map));
    assert!(svg.contains("threshold 5"));
    assert!(svg.contains("obstacles[0].offset.x (m)"));
    assert!(svg.contains("mean crisp score"));
    assert!(svg.contains("class=\"contour\""));
    // 99 cells plus the colour bar: no raster.
    assert!(!svg.contains("design point"));
}

#[test]
fn heat_map_draws_missing_values_as_no_data_and_never_nan() {
    let map = grid_map(5, 5, |x, y| {
        if x > 0.6 && y > 0.6 {
            None
        } else if x == 0.0 && y == 0.0 {
            Some(f64::NAN)
        } else {
            Some(10.0 * x)
        }
    });
    let svg = heat_map(&map);
    assert_well_formed(&svg);
    assert!(svg.contains("no data"));
    assert!(svg.contains("url(#map-no-data)"));

    let mut odd = map.clone();
    odd.samples.push(MapSample {
        x: f64::NAN,
        y: 0.5,
        value: Some(1.0),
    });
    odd.x.range = (1.0, 1.0);
    odd.y.range = (f64::NAN, 2.0);
    odd.value_range = (5.0, 5.0);
    odd.threshold = Some(f64::INFINITY);
    assert_well_formed(&heat_map(&odd));

    let mut empty = map;
    empty.samples.clear();
    let svg = heat_map(&empty);
    assert_well_formed(&svg);
    assert!(svg.contains("no data"));
}

#[test]
fn heat_map_of_scattered_points_is_rasterised_with_the_points_marked() {
    let map = halton_map(200);
    let svg = heat_map(&map);
    assert_well_formed(&svg);
    assert_eq!(svg, heat_map(&map));
    assert!(svg.contains("design point"));
    assert!(svg.contains("no data"), "every 37th point has no value");
    assert!(svg.contains("<polyline"), "the threshold is crossed");
    assert_eq!(
        svg.matches("<circle").count(),
        200 + 1,
        "each point and the legend's dot"
    );
}

#[test]
fn colour_bar_and_axis_ticks_are_round() {
    let mut map = grid_map(3, 3, |x, _| Some(x));
    for range in [
        (0.0, 10.0),
        (0.0, 1.0),
        (0.13, 0.87),
        (-2.5, 7.3),
        (0.0, 0.004),
    ] {
        map.value_range = range;
        let ts = tick_labels(&heat_map(&map));
        assert_round(&ts);
        assert!(
            ts.iter()
                .all(|t| *t >= range.0 - 1e-9 && *t <= range.1 + 1e-9)
        );
    }
    // The axes' ticks come from the same function.
    for (lo, hi) in [
        (-3.0, 3.0),
        (-0.2, 0.2),
        (0.0, 1.0),
        (4.0, 8.0),
        (0.55, 0.95),
    ] {
        assert_round(&ticks(lo, hi));
    }
}

fn assert_outside_plot(layout: &Layout) {
    let figure = sweep::figures::Frame {
        x: 0.0,
        y: 0.0,
        width: layout.width,
        height: layout.height,
    };
    assert!(figure.contains(&layout.plot));
    let parts: Vec<_> = layout.colour_bar.iter().chain(&layout.legend).collect();
    for p in &parts {
        assert!(
            !p.overlaps(&layout.plot),
            "{p:?} overlaps the plot {:?}",
            layout.plot
        );
        assert!(figure.contains(p), "{p:?} outside the figure");
    }
    if let [a, b] = parts[..] {
        assert!(!a.overlaps(b), "colour bar and legend overlap");
    }
}

#[test]
fn colour_bar_and_legend_lie_outside_the_plot() {
    for map in [
        grid_map(11, 9, |x, _| Some(10.0 * x)),
        grid_map(4, 4, |x, _| (x < 0.5).then_some(3.0)),
        halton_map(200),
    ] {
        let layout = heat_map_layout(&map);
        assert!(layout.colour_bar.is_some() && layout.legend.is_some());
        assert_outside_plot(&layout);
        let svg = heat_map(&map);
        assert_eq!(root_attribute(&svg, "width"), layout.width);
        assert_eq!(root_attribute(&svg, "height"), layout.height);
        // The colour bar's gradient rectangle is where the layout says.
        let bar = layout.colour_bar.expect("a colour bar");
        let at = svg
            .find("class=\"colour-bar\"")
            .expect("a colour bar group");
        let rect = &svg[at..];
        let rect = &rect[rect.find("<rect").expect("the bar")..];
        let x = format!(" x=\"{}\"", bar.x);
        assert!(rect[..rect.find('>').expect("ends")].contains(&x));
    }
    let b = bands();
    let layout = score_bands_layout(&b, Some(7.0));
    assert!(layout.colour_bar.is_none());
    assert_outside_plot(&layout);
    let svg = score_bands(
        "score",
        &axis("obstacles[0].offset.y", (-3.0, 3.0)),
        "score",
        (0.0, 10.0),
        &b,
        Some(7.0),
    );
    assert_eq!(root_attribute(&svg, "width"), layout.width);
}

#[test]
fn score_maps_put_the_two_maps_side_by_side() {
    let mean = grid_map(11, 9, |x, y| Some(10.0 * (0.2 + 0.8 * x * (1.0 - 0.5 * y))));
    let mut width = grid_map(11, 9, |x, y| Some(1.0 + 2.0 * (x - 0.5).abs() + y));
    width.title = "interval width".into();
    width.value_label = "score interval width".into();
    width.value_range = (0.0, 4.0);
    width.threshold = None;
    let svg = score_maps(&mean, &width);
    assert_well_formed(&svg);
    assert_eq!(svg, score_maps(&mean, &width));
    assert_eq!(svg.matches("class=\"panel\"").count(), 2);
    let left = heat_map_layout(&mean).width;
    assert!(svg.contains(&format!("transform=\"translate({left} 0)\"")));
    assert!(root_attribute(&svg, "width") >= left + heat_map_layout(&width).width);
    // The mean's threshold contour is drawn dashed on the width map too.
    assert!(svg.contains("mean crisp score = 5"));
    assert_eq!(
        svg.matches("stroke-dasharray").count(),
        2,
        "overlay line and its legend"
    );
    // Each panel's definitions have their own ids.
    assert!(svg.contains("id=\"mean-colours\"") && svg.contains("id=\"width-colours\""));
    assert!(svg.contains("score interval width"));
}

#[test]
fn success_map_draws_the_half_contour() {
    let mut map = grid_map(11, 11, |x, y| Some((x + 0.5 * y).clamp(0.0, 1.0)));
    map.value_label = "success rate".into();
    map.value_range = (0.0, 1.0);
    map.threshold = None;
    let svg = success_map(&map);
    assert_well_formed(&svg);
    assert!(svg.contains("threshold 0.5"));
    assert!(svg.contains("<polyline"));
    // The diverging palette is white at one half.
    assert!(svg.contains("stop-color=\"#f7f7f7\""));
}

#[test]
fn score_bands_draw_line_band_and_threshold_per_autonomy() {
    let mut b = bands();
    b[1].points.push(BandPoint {
        x: f64::NAN,
        mean: 1.0,
        lower: 0.0,
        upper: 2.0,
    });
    b.push(Band {
        label: "lone".into(),
        points: vec![BandPoint {
            x: 0.5,
            mean: 5.0,
            lower: 4.0,
            upper: 6.5,
        }],
    });
    let x = axis("obstacles[0].offset.y", (-3.0, 3.0));
    let svg = score_bands(
        "score by offset",
        &x,
        "mean crisp score",
        (0.0, 10.0),
        &b,
        Some(7.0),
    );
    assert_well_formed(&svg);
    assert_eq!(
        svg,
        score_bands(
            "score by offset",
            &x,
            "mean crisp score",
            (0.0, 10.0),
            &b,
            Some(7.0)
        )
    );
    for label in [
        "PFM/A*",
        "PRM",
        "lone",
        "threshold 7",
        "obstacles[0].offset.y (m)",
    ] {
        assert!(svg.contains(label), "{label}");
    }
    assert_eq!(
        svg.matches("<polygon").count(),
        2,
        "a band per autonomy with two points or more"
    );
    assert!(svg.contains("stroke-dasharray"));
    assert!(svg.contains("clip-path=\"url(#bands-plot)\""));
    // Degenerate ranges are widened, never NaN.
    assert_well_formed(&score_bands(
        "t",
        &axis("vehicle.battery", (0.8, 0.8)),
        "s",
        (f64::NAN, 1.0),
        &b,
        None,
    ));
}

#[test]
fn units_follow_the_parameter_names() {
    for (name, unit) in [
        ("vehicle.start.x", "m"),
        ("vehicle.start.y", "m"),
        ("obstacles[2].offset.x", "m"),
        ("tasks[0].points[1].y", "m"),
        ("current.velocity.x", "m/s"),
        ("current.velocity.y", "m/s"),
        ("vehicle.heading", "rad"),
        ("vehicle.battery", ""),
        ("autonomy.PRM.nodes", ""),
        ("autonomy.PFM/A*.offset.x", ""),
    ] {
        assert_eq!(unit_of(name), unit, "{name}");
    }
    assert_eq!(
        axis("vehicle.heading", (0.0, 1.0)).label(),
        "vehicle.heading (rad)"
    );
}

#[test]
fn example_figures() {
    let heat = grid_map(11, 9, |x, y| {
        Some(10.0 * (0.25 + 0.9 * x - 0.5 * (y - 0.4).powi(2) * 2.0).clamp(0.0, 1.0))
    });
    let mean = grid_map(11, 9, |x, y| Some(10.0 * (0.2 + 0.8 * x * (1.0 - 0.5 * y))));
    let mut width = grid_map(11, 9, |x, y| {
        (!(x > 0.85 && y > 0.8)).then_some(0.5 + 2.0 * (x - 0.5).abs() + y)
    });
    width.title = "score interval width".into();
    width.value_label = "interval width".into();
    width.value_range = (0.0, 3.5);
    width.threshold = None;
    let mut success = grid_map(11, 9, |x, y| Some((1.6 * x - 0.6 * y).clamp(0.0, 1.0)));
    success.title = "success rate".into();
    success.value_label = "success rate".into();
    success.value_range = (0.0, 1.0);
    success.threshold = None;
    let figures = [
        ("heat-map", heat_map(&heat)),
        ("score-maps", score_maps(&mean, &width)),
        (
            "score-bands",
            score_bands(
                "mean score against the obstacle's offset",
                &axis("obstacles[0].offset.y", (-3.0, 3.0)),
                "mean crisp score",
                (0.0, 10.0),
                &bands(),
                Some(7.0),
            ),
        ),
        ("halton-map", heat_map(&halton_map(200))),
        ("success-map", success_map(&success)),
    ];
    for (name, svg) in &figures {
        assert_well_formed(svg);
        if let Some(dir) = std::env::var_os("SWEEP_FIGURE_DIR") {
            std::fs::write(std::path::Path::new(&dir).join(format!("{name}.svg")), svg)
                .expect("the figure directory is writable");
        }
    }
}
