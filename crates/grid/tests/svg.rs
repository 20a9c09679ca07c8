//! SVG drawings: deterministic, well-formed, in the right place; the legend and the scale
//! bar outside the frame, the markers inside it, round ticks in metres (issue 16, item 3).

use grid::plot::{Rect, Swatch, is_round_step};
use grid::svg::{PathStyle, SvgMap};
use grid::{DistanceField, Map, Obstacle, Point, Vector};
use std::collections::BTreeMap;

/// One element of a drawing: its tag, attributes, the classes of the groups around it
/// (outermost first) and its text.
#[derive(Debug)]
pub struct El {
    pub tag: String,
    pub attrs: BTreeMap<String, String>,
    pub classes: Vec<String>,
    pub text: String,
}

impl El {
    pub fn num(&self, name: &str) -> f64 {
        self.attrs[name].parse().unwrap()
    }

    pub fn within(&self, class: &str) -> bool {
        self.classes.iter().any(|c| c == class)
    }
}

/// Every element of `svg` in document order, parsed with the svg crate's reader.
pub fn elements(svg: &str) -> Vec<El> {
    use svg::node::element::tag::Type;
    let mut out: Vec<El> = Vec::new();
    let mut stack: Vec<String> = Vec::new();
    for event in svg::read(svg).unwrap() {
        match event {
            svg::parser::Event::Tag(name, kind, attrs) => {
                let attrs: BTreeMap<String, String> = attrs
                    .iter()
                    .map(|(k, v)| (k.to_string(), v.to_string()))
                    .collect();
                let class = attrs.get("class").cloned().unwrap_or_default();
                match kind {
                    Type::Start | Type::Empty => {
                        out.push(El {
                            tag: name.to_string(),
                            attrs,
                            classes: stack.clone(),
                            text: String::new(),
                        });
                        if kind == Type::Start {
                            stack.push(class);
                        }
                    }
                    Type::End => {
                        stack.pop();
                    }
                }
            }
            svg::parser::Event::Text(t) => {
                if let Some(last) = out.last_mut() {
                    last.text.push_str(t.trim());
                }
            }
            svg::parser::Event::Error(e) => panic!("{e:?}"),
            _ => {}
        }
    }
    out
}

/// The plot frame: the axes' rectangle.
pub fn frame_of(els: &[El]) -> Rect {
    let r = els
        .iter()
        .find(|e| e.tag == "rect" && e.classes.last().is_some_and(|c| c == "axes"))
        .expect("an axes frame");
    Rect {
        x: r.num("x"),
        y: r.num("y"),
        width: r.num("width"),
        height: r.num("height"),
    }
}

/// The x coordinates an element covers (lines, rectangles, circles, text starts).
fn xs_of(e: &El) -> Vec<f64> {
    match e.tag.as_str() {
        "line" => vec![e.num("x1"), e.num("x2")],
        "rect" => vec![e.num("x"), e.num("x") + e.num("width")],
        "circle" => vec![e.num("cx") - e.num("r"), e.num("cx") + e.num("r")],
        "text" => vec![e.num("x")],
        _ => Vec::new(),
    }
}

fn figure(map: &Map) -> String {
    let path = [
        Point::new(0.0, 0.0),
        Point::new(45.0, 38.0),
        Point::new(49.0, 99.0),
    ];
    let tree = [
        [Point::new(0.0, 0.0), Point::new(5.0, 3.0)],
        [Point::new(5.0, 3.0), Point::new(9.0, 10.0)],
    ];
    let field = DistanceField::new(map.grid());
    let arrows: Vec<Option<Vector>> = (0..map.geometry().len())
        .map(|i| {
            field
                .direction_to_obstacle(map.geometry().cell(i))
                .map(|v| -v)
        })
        .collect();
    SvgMap::new(map.geometry())
        .title("ch2 U-shape")
        .map(map)
        .edges(&tree, "#888888")
        .cell_arrows(map.geometry(), &arrows, 5, "#1f77b4")
        .path(&path, &PathStyle::labelled("A*"))
        .path(
            &path[1..],
            &PathStyle {
                dashed: true,
                ..PathStyle::labelled("Theta*")
            },
        )
        .render()
}

#[test]
fn drawing_is_deterministic_and_well_formed() {
    let map = Map::load(crate::common::maps("ch2-u-shape.toml")).unwrap();
    let a = figure(&map);
    assert_eq!(a, figure(&map));
    // Well formed: the svg crate's parser reads it to the end with balanced tags.
    let mut depth = 0i32;
    let mut tags = std::collections::BTreeMap::new();
    for event in svg::read(&a).unwrap() {
        match event {
            svg::parser::Event::Tag(name, kind, _) => {
                use svg::node::element::tag::Type;
                match kind {
                    Type::Start => depth += 1,
                    Type::End => depth -= 1,
                    Type::Empty => {}
                }
                if kind != Type::End {
                    *tags.entry(name.to_string()).or_insert(0) += 1;
                }
            }
            svg::parser::Event::Error(e) => panic!("{e:?}"),
            _ => {}
        }
    }
    assert_eq!(depth, 0);
    assert_eq!(tags["polyline"], 2);
    assert_eq!(tags["marker"], 1);
    assert_eq!(tags["polygon"], 2); // the U outline and the arrowhead
    // Legend entries and the title are text.
    assert!(a.contains(">A*<") && a.contains(">Theta*<") && a.contains(">ch2 U-shape<"));
    // 800 px on the long side: 100 m tall, so 8 px per metre and a 400 x 800 frame, 70 px
    // from the left (the y axis) and 36 px from the top (the title).
    let els = elements(&a);
    assert_eq!(
        frame_of(&els),
        Rect {
            x: 70.0,
            y: 36.0,
            width: 400.0,
            height: 800.0
        }
    );
    // Intended change (issue 16): the start (0, 0) lies 0.5 m = 4 px inside the frame's
    // bottom-left corner, closer than the 6 px marker and its 1.5 px margin, so the marker
    // moves inward to 7.5 px from both edges: (70 + 7.5, 36 + 800 - 7.5).
    let start = els
        .iter()
        .find(|e| e.tag == "circle" && e.within("start"))
        .unwrap();
    assert_eq!((start.num("cx"), start.num("cy")), (77.5, 828.5));
}

#[test]
fn the_legend_and_scale_bar_sit_right_of_the_frame() {
    let map = Map::load(crate::common::maps("ch2-u-shape.toml")).unwrap();
    let els = elements(&figure(&map));
    let plot = frame_of(&els);
    let legend: Vec<&El> = els.iter().filter(|e| e.within("legend")).collect();
    let labels: Vec<&str> = legend
        .iter()
        .filter(|e| e.tag == "text")
        .map(|e| e.text.as_str())
        .collect();
    // Every layer named itself: inflated and true obstacles, the paths, the waypoints, the
    // tree's edges and the field's arrows.
    for want in [
        "inflated obstacle (safety margin)",
        "obstacle",
        "A*",
        "Theta*",
        "waypoint",
        "start",
        "goal",
    ] {
        assert!(labels.contains(&want), "{want} missing from {labels:?}");
    }
    for e in legend
        .iter()
        .copied()
        .chain(els.iter().filter(|e| e.within("scale-bar")))
    {
        for x in xs_of(e) {
            assert!(
                x > plot.right(),
                "{e:?} reaches into the frame (right edge {})",
                plot.right()
            );
        }
    }
    // The map is 50 m wide: the scale bar is 10 m (a quarter is 12.5 m), 80 px at 8 px/m.
    let bar: Vec<&El> = els.iter().filter(|e| e.within("scale-bar")).collect();
    assert!(bar.iter().any(|e| e.tag == "text" && e.text == "10 m"));
    let widths: f64 = bar
        .iter()
        .filter(|e| e.tag == "rect")
        .map(|e| e.num("width"))
        .sum();
    assert_eq!(widths, 80.0);
    // The title is above the frame.
    let title = els
        .iter()
        .find(|e| e.tag == "text" && e.text == "ch2 U-shape")
        .unwrap();
    assert!(title.num("y") < plot.y);
}

#[test]
fn axes_are_ticked_in_round_metres() {
    let map = Map::load(crate::common::maps("ch2-u-shape.toml")).unwrap();
    let els = elements(&figure(&map));
    let plot = frame_of(&els);
    let ticks: Vec<&El> = els
        .iter()
        .filter(|e| e.tag == "text" && e.attrs.get("class").is_some_and(|c| c == "tick"))
        .collect();
    // x ticks sit under the frame, y ticks left of it. The 1 m cells are centred on whole
    // metres, so the frame spans -0.5 to 49.5 m (step 10 m) and -0.5 to 99.5 m (step 20 m).
    let xs: Vec<f64> = ticks
        .iter()
        .filter(|e| e.num("y") > plot.bottom())
        .map(|e| e.text.parse().unwrap())
        .collect();
    let ys: Vec<f64> = ticks
        .iter()
        .filter(|e| e.num("x") < plot.x)
        .map(|e| e.text.parse().unwrap())
        .collect();
    assert_eq!(xs, [0.0, 10.0, 20.0, 30.0, 40.0]);
    assert_eq!(ys, [0.0, 20.0, 40.0, 60.0, 80.0]);
    assert!(xs.windows(2).all(|w| is_round_step(w[1] - w[0])));
    let labels: Vec<&str> = els
        .iter()
        .filter(|e| e.attrs.get("class").is_some_and(|c| c == "axis-label"))
        .map(|e| e.text.as_str())
        .collect();
    assert_eq!(labels, ["x (m)", "y (m)"]);
}

#[test]
fn corner_markers_are_drawn_whole_inside_the_frame() {
    // Start and goal exactly on opposite corners of a 10 m x 5 m area.
    let drawing = SvgMap::with_bounds(Point::new(0.0, 0.0), Point::new(10.0, 5.0))
        .start(Point::new(0.0, 0.0))
        .goal(Point::new(10.0, 5.0))
        .render();
    let els = elements(&drawing);
    let plot = frame_of(&els);
    for class in ["start", "goal"] {
        let c = els
            .iter()
            .find(|e| e.tag == "circle" && e.within(class))
            .unwrap();
        let (cx, cy, r) = (c.num("cx"), c.num("cy"), c.num("r"));
        assert!(
            cx - r >= plot.x && cx + r <= plot.right(),
            "{class}: {cx} +- {r} in {plot:?}"
        );
        assert!(
            cy - r >= plot.y && cy + r <= plot.bottom(),
            "{class}: {cy} +- {r} in {plot:?}"
        );
    }
}

#[test]
fn unknown_obstacles_are_hatched_and_keyed() {
    let unknown = [Obstacle::Rectangle {
        min: [2.0, 1.0],
        max: [4.0, 3.0],
    }];
    let drawing = SvgMap::with_bounds(Point::new(0.0, 0.0), Point::new(10.0, 5.0))
        .unknown_obstacles(&unknown)
        .key(Swatch::line("#000000", true), "planned path (dashed)")
        .render();
    let els = elements(&drawing);
    assert!(
        els.iter()
            .any(|e| e.tag == "pattern" && e.attrs["id"] == "unknown-hatch")
    );
    let shape = els
        .iter()
        .find(|e| e.tag == "polygon" && e.within("unknown-obstacles"))
        .unwrap();
    assert_eq!(
        shape.attrs.len(),
        1,
        "the group carries the style: {shape:?}"
    );
    let labels: Vec<&str> = els
        .iter()
        .filter(|e| e.tag == "text" && e.within("legend"))
        .map(|e| e.text.as_str())
        .collect();
    assert_eq!(
        labels,
        ["unknown obstacle (not in the map)", "planned path (dashed)"]
    );
}

#[test]
fn facets_share_one_legend() {
    let panel = |k: usize| {
        SvgMap::with_bounds(Point::new(0.0, 0.0), Point::new(10.0, 10.0))
            .title(format!("panel {k}"))
            .path(
                &[Point::new(1.0, 1.0), Point::new(9.0, 9.0)],
                &PathStyle::labelled("A*"),
            )
            .start(Point::new(1.0, 1.0))
    };
    let panels: Vec<SvgMap> = (0..5).map(panel).collect();
    let svg = SvgMap::facets("five", &panels, 3);
    let els = elements(&svg);
    assert_eq!(
        els.iter()
            .filter(|e| e.tag == "g" && e.attrs.get("class").is_some_and(|c| c == "panel"))
            .count(),
        5
    );
    let labels: Vec<&str> = els
        .iter()
        .filter(|e| e.tag == "text" && e.within("legend"))
        .map(|e| e.text.as_str())
        .collect();
    assert_eq!(labels, ["A*", "waypoint", "start"]);
    // Three columns of 800 px frames (70 px left margin, 12 px right): the legend starts
    // 16 px right of the third column.
    let legend_x = els
        .iter()
        .filter(|e| e.within("legend"))
        .flat_map(xs_of)
        .fold(f64::INFINITY, f64::min);
    assert!(legend_x >= 3.0 * (70.0 + 800.0 + 12.0) + 16.0, "{legend_x}");
}

#[test]
fn raster_map_and_degenerate_inputs() {
    let map = Map::from_ascii("S.#?\n...G", Point::origin(), 1.0).unwrap();
    let svg = SvgMap::new(map.geometry())
        .scale(10.0)
        .map(&map)
        .path(
            &[Point::new(f64::NAN, 0.0), Point::new(0.5, 1.5)],
            &PathStyle::default(),
        )
        .arrows(&[(Point::new(1.0, 1.0), Vector::zeros())], 1.0, "black")
        .edges(&[], "grey")
        .render();
    // One occupied and one unknown cell, as 10 px squares at the top row (the frame's
    // top-left corner is at (70, 36)).
    assert!(
        svg.contains(r#"<rect height="10" width="10" x="90" y="36"/>"#),
        "{svg}"
    );
    assert!(
        svg.contains(r#"<rect height="10" width="10" x="100" y="36"/>"#),
        "{svg}"
    );
    let out = std::env::temp_dir().join(format!("grid-svg-{}.svg", std::process::id()));
    SvgMap::new(map.geometry()).save(&out).unwrap();
    assert!(std::fs::read_to_string(&out).unwrap().starts_with("<svg"));
    std::fs::remove_file(&out).unwrap();
    assert!(
        SvgMap::new(map.geometry())
            .save("/nonexistent-dir/x.svg")
            .is_err()
    );
}

#[test]
#[ignore = "writes target/ch2-u.svg for a visual check"]
fn write_figure() {
    let map = Map::load(crate::common::maps("ch2-u-shape.toml")).unwrap();
    std::fs::write(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../target/ch2-u.svg"),
        figure(&map),
    )
    .unwrap();
}
