//! Bad input gets an error, never a panic: every loader fed garbage and mutated files.

use grid::{Map, Obstacle, OccupancyGrid, Point, ShapeChecker, movingai, ros};
use proptest::prelude::*;
use std::path::Path;

const MAP: &str = "type octile\nheight 3\nwidth 4\nmap\n..@.\n.T..\n....\n";
const SCEN: &str = "version 1\n0\tm.map\t4\t3\t0\t0\t3\t2\t3.82842712\n";
const TOML: &str = "name = \"x\"\nresolution = 0.5\norigin = [0.0, 0.0]\nwidth = 8\nheight = 6\nbuffer = 0.5\nstart = [0.5, 0.5]\ngoal = [3.0, 2.0]\n\n[[obstacles]]\nkind = \"polygon\"\npoints = [[1.0, 1.0], [2.0, 1.0], [2.0, 2.0]]\n\n[[obstacles]]\nkind = \"circle\"\ncenter = [3.0, 1.0]\nradius = 0.4\n\n[planners.astar]\nconnection_distance = 2\n";
const YAML: &str = "image: m.pgm\nresolution: 0.5\norigin: [-2.0, 3.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";

/// A valid text with a few bytes replaced, inserted or deleted.
fn mutated(base: &'static str) -> impl Strategy<Value = String> {
    proptest::collection::vec((0..base.len(), 0u8..4, any::<u8>()), 1..6).prop_map(move |edits| {
        let mut bytes = base.as_bytes().to_vec();
        for (at, kind, b) in edits {
            let at = at.min(bytes.len().saturating_sub(1));
            match kind {
                0 if !bytes.is_empty() => bytes[at] = b,
                1 => bytes.insert(at, b),
                2 if !bytes.is_empty() => {
                    bytes.remove(at);
                }
                _ => bytes.insert(at, b"-.9e#[]=\"\n\t"[b as usize % 11]),
            }
        }
        String::from_utf8_lossy(&bytes).into_owned()
    })
}

proptest! {
    #[test]
    fn moving_ai_garbage(text in mutated(MAP), scen in mutated(SCEN), raw in ".{0,200}") {
        let _ = movingai::parse_map(&text);
        let _ = movingai::parse_map(&raw);
        let _ = movingai::parse_scenarios(&scen);
        let _ = movingai::parse_scenarios(&raw);
    }

    #[test]
    fn map_toml_garbage(text in mutated(TOML), raw in ".{0,200}") {
        if let Ok(map) = Map::from_toml_str(&text, "m.toml") {
            // Whatever loads must be usable.
            let _ = map.shape_checker();
            let _ = map.to_toml_string();
        }
        let _ = Map::from_toml_str(&raw, "raw.toml");
    }

    #[test]
    fn ascii_garbage(text in "[.#@?SG\n\r x]{0,60}") {
        let _ = OccupancyGrid::from_ascii(&text, Point::origin(), 1.0);
        let _ = Map::from_ascii(&text, Point::origin(), 1.0);
    }

    #[test]
    fn ros_garbage(yaml in mutated(YAML), image in proptest::collection::vec(any::<u8>(), 0..64), header_w in 0u32..5, header_h in 0u32..5) {
        let _ = ros::parse_yaml(&yaml, "m.yaml", Path::new("/tmp"));
        let meta = ros::parse_yaml(YAML, "m.yaml", Path::new("/tmp")).unwrap();
        let _ = ros::from_image_bytes(&image, &meta);
        // A PGM header followed by too few or too many pixels.
        let mut pgm = format!("P5\n{header_w} {header_h}\n255\n").into_bytes();
        pgm.extend_from_slice(&image);
        let _ = ros::from_image_bytes(&pgm, &meta);
    }

    #[test]
    fn extreme_shapes(x in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(1e308), Just(-1e300), -10.0..10.0f64],
                      r in prop_oneof![Just(f64::NAN), Just(-1.0), Just(0.0), Just(1e300), 0.0..3.0f64]) {
        let shapes = [
            Obstacle::Circle { center: [x, 1.0], radius: r },
            Obstacle::Rectangle { min: [x, 0.0], max: [x + r, 2.0] },
            Obstacle::RotatedRectangle { center: [x, x], size: [r, 1.0], angle: x },
            Obstacle::ConvexPolygon { points: vec![[x, 0.0], [1.0, r], [0.0, 1.0]] },
            Obstacle::Polygon { points: vec![[x, 0.0], [1.0, r], [0.0, 1.0], [x, r]] },
        ];
        let mut grid = OccupancyGrid::from_ascii("....\n....", Point::origin(), 1.0).unwrap();
        for s in &shapes {
            let _ = grid.rasterise(std::slice::from_ref(s), r.abs());
            let _ = ShapeChecker::new(std::slice::from_ref(s), 0.5, (Point::new(-5.0, -5.0), Point::new(5.0, 5.0)));
        }
        let _ = ShapeChecker::new(&[], r, (Point::new(x, 0.0), Point::new(1.0, 1.0)));
        let _ = grid.inflated(r);
    }
}
