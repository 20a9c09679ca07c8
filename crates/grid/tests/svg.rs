//! SVG drawings: deterministic, well-formed, in the right place.

use grid::svg::{PathStyle, SvgMap};
use grid::{DistanceField, Map, Point, Vector};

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
    // 800 px on the long side: 100 m tall, so 8 px per metre and a 400 x 800 picture.
    assert!(a.contains(r#"viewBox="0 0 400 800""#), "{}", &a[..200]);
    // y is flipped: the start (0, 0) is 0.5 m from the left and bottom edges.
    let start = a.find("<g class=\"start\">").unwrap();
    assert!(
        a[start..].contains(r#"cx="4" cy="796""#),
        "{}",
        &a[start..start + 200]
    );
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
    // One occupied and one unknown cell, as 10 px squares at the top row.
    assert!(
        svg.contains(r#"<rect height="10" width="10" x="20" y="0"/>"#),
        "{svg}"
    );
    assert!(
        svg.contains(r#"<rect height="10" width="10" x="30" y="0"/>"#),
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
