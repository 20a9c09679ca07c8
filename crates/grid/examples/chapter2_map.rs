//! Load a Chapter 2 map, query it every way the planners do, and draw it.
//!
//! `cargo run -p grid --example chapter2_map` (writes `target/chapter2_map.svg`).

use grid::svg::{PathStyle, SvgMap};
use grid::{Cell, CollisionChecker, DistanceField, LayeredGrid, Map, Obstacle, Point};

fn main() -> Result<(), grid::GridError> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../");
    let map = Map::load(format!("{root}fixtures/maps/ch2-two-obstacles.toml"))?;
    let (start, goal) = (map.start().unwrap(), map.goal().unwrap());

    // The straight line is blocked by the first obstacle and its 2 m buffer, both on the
    // grid (supercover) and against the exact shapes.
    let checker = map.shape_checker().unwrap();
    assert!(!checker.segment_free(start, goal));
    assert!(!map.grid().line_of_sight(Cell::new(0, 0), Cell::new(49, 99)));
    // A dog-leg east of the first obstacle (x <= 35 + 2) and west of the second (x >= 15 - 2).
    let path = [
        start,
        Point::new(38.0, 23.0),
        Point::new(38.0, 36.0),
        Point::new(12.0, 58.0),
        Point::new(12.0, 72.0),
        goal,
    ];
    assert!(path.windows(2).all(|w| checker.segment_free(w[0], w[1])));
    assert!(path.windows(2).all(|w| map.grid().segment_free(w[0], w[1])));

    // Clearance: exact to the shapes, and from the distance transform of the grid.
    let cpa = checker.path_distance_to_obstacles(&path);
    assert!(cpa > map.buffer(), "{cpa}");
    let field = DistanceField::new(map.base_grid());
    let approx = field.path_clearance(&path);
    assert!((approx - cpa).abs() <= 2.0, "{approx} vs {cpa}");

    // A new obstacle is detected on the path: the combined grid and its change set.
    let mut layers = LayeredGrid::from_map(&map)?;
    let seen = layers.revision();
    layers.mark_obstacle(&Obstacle::Circle {
        center: [12.0, 65.0],
        radius: 1.5,
    })?;
    assert!(!layers.combined().is_free(Cell::new(12, 65)));
    assert!(matches!(
        layers.changes_since(seen),
        grid::ChangeSet::Cells { .. }
    ));

    let svg = SvgMap::new(map.geometry())
        .title("ch2 two obstacles")
        .map(&map)
        .path(&path, &PathStyle::labelled("hand-drawn"))
        .render();
    std::fs::write(format!("{root}target/chapter2_map.svg"), &svg).map_err(|source| {
        grid::GridError::Io {
            path: "target/chapter2_map.svg".into(),
            source,
        }
    })?;
    assert!(svg.contains("hand-drawn"));
    Ok(())
}
