//! Map TOML, ASCII maps, inflation and the Chapter 2 fixtures.

use crate::common::{data, maps, octile_distance};
use grid::{
    Cell, CellState, CollisionChecker, GridError, GridGeometry, Map, Obstacle, OccupancyGrid,
    Point, movingai, raster,
};
use proptest::prelude::*;
use std::collections::BTreeSet;

#[test]
fn chapter_two_fixtures_load() {
    for (file, shapes) in [
        ("ch2-two-obstacles.toml", 2),
        ("ch2-u-shape.toml", 1),
        ("ch2-three-obstacles.toml", 3),
    ] {
        let map = Map::load(maps(file)).unwrap();
        let g = map.geometry();
        assert_eq!(
            (g.width(), g.height(), g.resolution()),
            (50, 100, 1.0),
            "{file}"
        );
        assert_eq!(g.origin(), Point::new(-0.5, -0.5));
        assert_eq!(map.buffer(), 2.0);
        assert_eq!(map.obstacles().len(), shapes);
        assert_eq!(map.start(), Some(Point::new(0.0, 0.0)));
        assert_eq!(map.goal(), Some(Point::new(49.0, 99.0)));
        assert_eq!(map.start_cell(), Some(Cell::new(0, 0)));
        assert_eq!(map.goal_cell(), Some(Cell::new(49, 99)));
        assert_eq!(
            map.planner_params("astar").unwrap()["connection_distance"],
            "10"
        );
        assert_eq!(map.planner_params("rrt").unwrap()["iterations"], "3000");
        let (s, t) = (map.start_cell().unwrap(), map.goal_cell().unwrap());
        let d = octile_distance(map.grid(), s, t).expect("a path exists");
        // Never shorter than the obstacle-free octile distance 49 sqrt 2 + 50; the first two
        // configurations lengthen it (the gapped U does not: octile paths pass its gaps).
        let open = 49.0 * 2f64.sqrt() + 50.0;
        assert!(d >= open - 1e-9, "{file}: {d}");
        assert_eq!(d > open + 1.0, shapes < 3, "{file}: {d}");
        let checker = map.shape_checker().unwrap();
        assert!(
            checker.point_free(map.start().unwrap()) && checker.point_free(map.goal().unwrap())
        );
        assert!(!checker.segment_free(map.start().unwrap(), map.goal().unwrap()));
    }
}

#[test]
fn gaps_of_the_three_obstacle_u_leave_three_free_cells() {
    let map = Map::load(maps("ch2-three-obstacles.toml")).unwrap();
    let row: Vec<bool> = (0..50)
        .map(|x| map.grid().is_free(Cell::new(x, 67)))
        .collect();
    let free: Vec<i32> = (0..50).filter(|&x| row[x as usize]).collect();
    // Gaps x in (14, 22) and (28, 36), minus 2 m each side (closed): 17..=19 and 31..=33,
    // and the strips outside the arms: 0..=7 and 43..=49.
    let expect: Vec<i32> = (0..=7)
        .chain(17..=19)
        .chain(31..=33)
        .chain(43..=49)
        .collect();
    assert_eq!(free, expect);
}

#[test]
fn u_shape_cup_is_a_dead_end() {
    let map = Map::load(maps("ch2-u-shape.toml")).unwrap();
    // Inside the cup, free; north of the closed end through it, blocked.
    assert!(map.grid().is_free(Cell::new(25, 60)));
    assert!(!map.grid().is_free(Cell::new(25, 64)));
    assert!(!map.grid().is_free(Cell::new(25, 70)));
    assert!(map.grid().is_free(Cell::new(25, 72)));
    let checker = map.shape_checker().unwrap();
    assert!(!checker.segment_free(Point::new(25.0, 50.0), Point::new(25.0, 80.0)));
}

#[test]
fn toml_round_trip() {
    for file in [
        "ch2-two-obstacles.toml",
        "ch2-u-shape.toml",
        "ch2-three-obstacles.toml",
    ] {
        let map = Map::load(maps(file)).unwrap();
        let text = map.to_toml_string().unwrap();
        let back = Map::from_toml_str(&text, "round trip").unwrap();
        assert_eq!(back, map, "{text}");
    }
    let ascii = Map::from_ascii("S.#\n..G", Point::origin(), 1.0).unwrap();
    assert!(
        ascii.is_raster() && ascii.to_toml_string().is_none() && ascii.shape_checker().is_none()
    );
}

fn toml_error(text: &str) -> GridError {
    Map::from_toml_str(text, "test.toml").unwrap_err()
}

#[test]
fn toml_errors_are_located() {
    let head = "width = 10\nheight = 10\n";
    // Syntax error on line 3.
    match toml_error(&format!("{head}buffer = = 2\n")) {
        GridError::Toml {
            line: 3,
            source_name,
            ..
        } => assert_eq!(source_name, "test.toml"),
        e => panic!("{e:?}"),
    }
    // Unknown top-level field.
    let e = toml_error(&format!("{head}bufer = 2.0\n"));
    assert!(matches!(e, GridError::Toml { line: 3, .. }), "{e:?}");
    assert!(e.to_string().contains("bufer"), "{e}");
    // Unknown shape kind, located at the obstacle's [[obstacles]] header.
    let e = toml_error(&format!(
        "{head}\n[[obstacles]]\nkind = \"hexagon\"\ncenter = [1.0, 1.0]\n"
    ));
    match &e {
        GridError::UnknownShapeKind { line, kind, .. } => {
            assert_eq!((*line, kind.as_str()), (4, "hexagon"));
        }
        e => panic!("{e:?}"),
    }
    assert!(
        e.to_string()
            .starts_with("test.toml:4:1: unknown obstacle kind \"hexagon\""),
        "{e}"
    );
    // NaN coordinates are a located invalid obstacle whose source says why.
    let e = toml_error(&format!(
        "{head}[[obstacles]]\nkind = \"circle\"\ncenter = [nan, 1.0]\nradius = 1.0\n"
    ));
    match &e {
        GridError::InvalidObstacle {
            line: 3,
            index: 0,
            source,
            ..
        } => {
            assert!(matches!(**source, GridError::NonFinite { .. }));
        }
        e => panic!("{e:?}"),
    }
    // A field of the wrong shape inside an obstacle.
    let e = toml_error(&format!(
        "{head}[[obstacles]]\nkind = \"circle\"\ncenter = [1.0]\nradius = 1.0\n"
    ));
    assert!(matches!(e, GridError::Toml { line: 3, .. }), "{e:?}");
    // Start outside the map, buffer negative, size and width both given, no size at all.
    let e = toml_error(&format!("{head}start = [20.0, 1.0]\n"));
    assert!(
        matches!(
            e,
            GridError::InvalidMapField {
                field: "start",
                line: 3,
                column: 9,
                ..
            }
        ),
        "{e:?}"
    );
    let e = toml_error(&format!("{head}buffer = -1.0\n"));
    assert!(
        matches!(
            e,
            GridError::InvalidMapField {
                field: "buffer",
                ..
            }
        ),
        "{e:?}"
    );
    let e = toml_error("size = [10.0, 10.0]\nwidth = 10\nheight = 10\n");
    assert!(
        matches!(
            e,
            GridError::InvalidMapField {
                field: "size",
                line: 1,
                ..
            }
        ),
        "{e:?}"
    );
    let e = toml_error("buffer = 1.0\n");
    assert!(matches!(e, GridError::InvalidMapField { .. }), "{e:?}");
    let e = toml_error("size = [10.5, 10.0]\n");
    assert!(
        matches!(e, GridError::InvalidMapField { field: "size", .. }),
        "{e:?}"
    );
    // Limits: resolution <= 0 and the cell bound.
    let e = toml_error("resolution = 0.0\nwidth = 1\nheight = 1\n");
    assert!(
        matches!(
            e,
            GridError::InvalidMapField {
                field: "resolution",
                ..
            }
        ),
        "{e:?}"
    );
    let e = toml_error("width = 1000\nheight = 1000\nmax_cells = 1000\n");
    assert!(matches!(e, GridError::TooManyCells { .. }), "{e:?}");
    // A size in metres.
    let ok = Map::from_toml_str("resolution = 0.5\nsize = [10.0, 5.0]\n", "t").unwrap();
    assert_eq!((ok.geometry().width(), ok.geometry().height()), (20, 10));
}

#[test]
fn minkowski_not_square_dilation() {
    let g = GridGeometry::new(Point::new(-0.5, -0.5), 1.0, 20, 20).unwrap();
    let r = Obstacle::Rectangle {
        min: [5.0, 5.0],
        max: [10.0, 8.0],
    };
    let cells: BTreeSet<Cell> = raster::inflated_cells(&g, &r, 2.0)
        .unwrap()
        .into_iter()
        .collect();
    // Corner (10, 8): offsets (1, 1) is sqrt 2 <= 2 blocked; (2, 0) exactly 2 blocked;
    // (2, 1) and (2, 2) are sqrt 5 and 2 sqrt 2 away: free (a square dilation blocks them).
    assert!(cells.contains(&Cell::new(11, 9)));
    assert!(cells.contains(&Cell::new(12, 8)));
    assert!(!cells.contains(&Cell::new(12, 9)));
    assert!(!cells.contains(&Cell::new(12, 10)));
    // Exactly (5 + 4 + 1) x (3 + 4 + 1) minus 3 per corner.
    assert_eq!(cells.len(), 10 * 8 - 4 * 3);
}

#[test]
fn synthetic_asv_map_equals_its_rectangles() {
    // SOURCE.md: grid node (i, j) is world (i, j); blocked when inside or on the edge of an
    // inflated rectangle (square inflation by 2 m).
    let from_map = movingai::load_map_placed(
        data("synthetic/asv_rect_50x100.map"),
        Point::new(-0.5, -0.5),
        1.0,
    )
    .unwrap();
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(data("synthetic/asv_rect_50x100.json")).unwrap(),
    )
    .unwrap();
    let rects = |key: &str| -> Vec<Obstacle> {
        json[key]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| {
                let v: Vec<f64> = r
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect();
                Obstacle::Rectangle {
                    min: [v[0], v[1]],
                    max: [v[2], v[3]],
                }
            })
            .collect()
    };
    let geometry = *from_map.geometry();
    // 1. The inflated rectangles, rasterised with no further inflation (centre in the closed
    //    box), give exactly the .map file.
    let mut square = OccupancyGrid::new(geometry, CellState::Free).unwrap();
    square
        .rasterise(&rects("obstacles_inflated_xyxy"), 0.0)
        .unwrap();
    assert_eq!(square, from_map);
    // 2. The raw rectangles under a true 2 m Minkowski inflation block a subset: the square
    //    inflation's extra cells are exactly those at offsets (1, 2), (2, 1) and (2, 2)
    //    outward from each raw corner (sqrt 5 and 2 sqrt 2 > 2), where on the grid and not
    //    covered by another rectangle.
    let map = Map::new(geometry, rects("obstacles_raw_xyxy"), 2.0, 0.0).unwrap();
    let blocked = |g: &OccupancyGrid| -> BTreeSet<Cell> {
        (0..g.geometry().len())
            .filter(|&i| g.states()[i] == CellState::Occupied)
            .map(|i| g.geometry().cell(i))
            .collect()
    };
    let (mink, sq) = (blocked(map.grid()), blocked(&from_map));
    assert!(mink.is_subset(&sq));
    let mut predicted = BTreeSet::new();
    for o in rects("obstacles_raw_xyxy") {
        let Obstacle::Rectangle { min, max } = o else {
            unreachable!()
        };
        for (cx, sx) in [(min[0], -1), (max[0], 1)] {
            for (cy, sy) in [(min[1], -1), (max[1], 1)] {
                for (dx, dy) in [(1, 2), (2, 1), (2, 2)] {
                    let c = Cell::new(cx as i32 + sx * dx, cy as i32 + sy * dy);
                    if geometry.contains(c) && !mink.contains(&c) {
                        predicted.insert(c);
                    }
                }
            }
        }
    }
    let diff: BTreeSet<Cell> = sq.difference(&mink).copied().collect();
    assert_eq!(diff, predicted);
    // 16 corners x 3 cells, less the 12 that fall off the grid (rectangles 2 and 3 touch the
    // west and east edges).
    assert_eq!(diff.len(), 36, "{diff:?}");
}

fn obstacle() -> impl Strategy<Value = Obstacle> {
    let c = 0.0..20.0f64;
    prop_oneof![
        (c.clone(), c.clone(), 0.1..6.0f64, 0.1..6.0f64).prop_map(|(x, y, w, h)| {
            Obstacle::Rectangle {
                min: [x, y],
                max: [x + w, y + h],
            }
        }),
        (c.clone(), c.clone(), 0.1..6.0f64, 0.1..6.0f64, -3.2..3.2f64).prop_map(
            |(x, y, w, h, a)| Obstacle::RotatedRectangle {
                center: [x, y],
                size: [w, h],
                angle: a
            }
        ),
        (c.clone(), c.clone(), 0.05..4.0f64).prop_map(|(x, y, r)| Obstacle::Circle {
            center: [x, y],
            radius: r
        }),
        (c.clone(), c, 0.5..4.0f64).prop_map(|(x, y, s)| Obstacle::Polygon {
            // An L shape: non-convex.
            points: vec![
                [x, y],
                [x + 2.0 * s, y],
                [x + 2.0 * s, y + s],
                [x + s, y + s],
                [x + s, y + 2.0 * s],
                [x, y + 2.0 * s]
            ],
        }),
    ]
}

proptest! {
    /// Inflation by r keeps every free cell more than r from every shape, and every blocked
    /// cell within r of one, by parry's own distance queries.
    #[test]
    fn inflation_matches_parry_distances(obs in proptest::collection::vec(obstacle(), 1..4),
                                         r in 0.0..3.0f64,
                                         res in prop_oneof![Just(1.0), Just(0.5), Just(0.3), Just(2.0)]) {
        let n = (24.0 / res) as u32;
        let g = GridGeometry::new(Point::new(-2.0, -2.0), res, n, n).unwrap();
        let mut grid = OccupancyGrid::new(g, CellState::Free).unwrap();
        grid.rasterise(&obs, r).unwrap();
        let parry: Vec<_> = obs.iter().map(|o| o.to_parry().unwrap()).collect();
        for i in 0..g.len() {
            let p = g.cell_center(g.cell(i));
            let d = parry.iter().map(|(iso, s)| s.distance_to_point(iso, &p, true)).fold(f64::INFINITY, f64::min);
            if grid.states()[i] == CellState::Free {
                prop_assert!(d > r - 1e-9, "free cell {:?} at {} <= {}", g.cell(i), d, r);
            } else {
                prop_assert!(d <= r + 1e-9, "blocked cell {:?} at {} > {}", g.cell(i), d, r);
            }
        }
    }

    /// Raster inflation of occupied cells equals rasterising each cell square as a shape.
    #[test]
    fn raster_inflation_equals_square_shapes(bits in proptest::collection::vec(proptest::bool::weighted(0.1), 15 * 12),
                                             r in 0.0..3.5f64) {
        let g = GridGeometry::new(Point::new(1.0, -3.0), 0.5, 15, 12).unwrap();
        let states: Vec<CellState> = bits.iter().map(|&b| if b { CellState::Occupied } else { CellState::Free }).collect();
        let base = OccupancyGrid::from_states(g, states, None).unwrap();
        let squares: Vec<Obstacle> = (0..g.len()).filter(|&i| bits[i]).map(|i| {
            let (lo, hi) = g.cell_bounds(g.cell(i));
            Obstacle::Rectangle { min: [lo.x, lo.y], max: [hi.x, hi.y] }
        }).collect();
        let mut shapes = OccupancyGrid::new(g, CellState::Free).unwrap();
        shapes.rasterise(&squares, r).unwrap();
        prop_assert_eq!(base.inflated(r).unwrap(), shapes);
    }
}

#[test]
fn raster_maps_and_ascii() {
    let map = Map::from_ascii(
        "
S...#
.....
....G",
        Point::origin(),
        1.0,
    )
    .unwrap();
    assert_eq!(map.start_cell(), Some(Cell::new(0, 2)));
    assert_eq!(map.goal_cell(), Some(Cell::new(4, 0)));
    assert_eq!(map.grid().count(CellState::Occupied), 1);
    let inflated = Map::from_raster(map.base_grid().clone(), 1.0, 0.0).unwrap();
    // The cell (4, 2) inflated by 1 m: its neighbours (3, 2) and (4, 1), and the diagonal
    // (3, 1) whose centre is sqrt 0.5 m from the corner; (2, 2) is 1.5 m away.
    assert_eq!(inflated.grid().count(CellState::Occupied), 4);
    assert!(!inflated.grid().is_free(Cell::new(3, 1)));
    assert!(inflated.grid().is_free(Cell::new(2, 2)));
    assert!(matches!(
        Map::from_ascii("S.S", Point::origin(), 1.0),
        Err(GridError::AsciiParse {
            line: 1,
            column: 3,
            ..
        })
    ));
    assert!(matches!(
        Map::load("nowhere.png"),
        Err(GridError::UnknownMapFormat { .. })
    ));
    assert!(matches!(
        Map::load("nowhere.toml"),
        Err(GridError::Io { .. })
    ));
    let moving = Map::load(data("movingai/arena2.map")).unwrap();
    assert!(moving.is_raster());
    assert_eq!(moving.grid(), moving.base_grid());
}
