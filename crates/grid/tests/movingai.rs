//! Moving AI `.map` / `.scen` loading against the benchmark files in `fixtures/data`.

use crate::common::{data, octile_distance};
use grid::{Cell, CellState, GridError, Point, movingai};

const MAPS: [(&str, u32, u32, usize); 5] = [
    ("arena2", 281, 209, 910),
    ("maze512-1-0", 512, 512, 12_120),
    ("random512-10-0", 512, 512, 1_780),
    ("8room_000", 512, 512, 2_140),
    ("Berlin_0_512", 512, 512, 1_870),
];

#[test]
fn benchmark_maps_load_with_their_scenarios() {
    for (name, w, h, count) in MAPS {
        let g = movingai::load_map(data(&format!("movingai/{name}.map"))).unwrap();
        assert_eq!(
            (g.geometry().width(), g.geometry().height()),
            (w, h),
            "{name}"
        );
        let scen = movingai::load_scenarios(data(&format!("movingai/{name}.map.scen"))).unwrap();
        assert_eq!(scen.len(), count, "{name}");
        for s in &scen {
            assert_eq!((s.map_width, s.map_height), (w, h));
            assert_eq!(s.map, format!("{name}.map"));
            assert!(g.is_free(s.start), "{name}: start {:?} blocked", s.start);
            assert!(g.is_free(s.goal), "{name}: goal {:?} blocked", s.goal);
            assert_eq!(s.bucket, (s.optimal_length / 4.0).floor() as u32);
        }
    }
}

#[test]
fn rows_are_flipped_so_row_zero_is_south() {
    // Compare a lattice of cells with the text, where row 0 is the northernmost.
    let text = std::fs::read_to_string(data("movingai/arena2.map")).unwrap();
    let rows: Vec<&str> = text.lines().skip(4).collect();
    let g = movingai::parse_map(&text).unwrap();
    for (y_top, row) in rows.iter().enumerate().step_by(17) {
        for (x, ch) in row.chars().enumerate().step_by(13) {
            let c = movingai::to_cell(x as u32, y_top as u32, 209);
            let expected = if ch == '.' {
                CellState::Free
            } else {
                CellState::Occupied
            };
            assert_eq!(g.state(c), Some(expected), "({x}, {y_top})");
            assert_eq!(movingai::from_cell(c, 209), Some((x as u32, y_top as u32)));
        }
    }
    // Cell centres are at half metres: Moving AI (0, 0) is the north-west cell.
    assert_eq!(
        g.geometry().cell_center(movingai::to_cell(0, 0, 209)),
        Point::new(0.5, 208.5)
    );
}

#[test]
fn scenario_lengths_match_an_independent_octile_search() {
    // A handful per map, spread over the buckets: confirms start/goal conversion end to end.
    for (name, ..) in MAPS {
        let g = movingai::load_map(data(&format!("movingai/{name}.map"))).unwrap();
        let scen = movingai::load_scenarios(data(&format!("movingai/{name}.map.scen"))).unwrap();
        let step = scen.len() / 4;
        for s in scen.iter().step_by(step).take(4) {
            let d = octile_distance(&g, s.start, s.goal).expect("benchmark query has a path");
            assert!(
                (d - s.optimal_length).abs() <= 1e-6 * s.optimal_length.max(1.0),
                "{name}: {d} vs {}",
                s.optimal_length
            );
        }
    }
}

#[test]
fn berlin_has_crlf_and_loads_like_lf() {
    let raw = std::fs::read(data("movingai/Berlin_0_512.map")).unwrap();
    assert!(
        raw.windows(2).any(|w| w == b"\r\n"),
        "fixture should keep its CRLF"
    );
    let text = String::from_utf8(raw).unwrap();
    let crlf = movingai::parse_map(&text).unwrap();
    let lf = movingai::parse_map(&text.replace("\r\n", "\n")).unwrap();
    assert_eq!(crlf, lf);
}

#[test]
fn synthetic_random_map_and_queries() {
    let g = movingai::load_map(data("synthetic/random1000_20.map")).unwrap();
    assert_eq!(g.geometry().len(), 1_000_000);
    // SOURCE.md: 80.0 % free, corners forced free.
    let free = g.count(CellState::Free) as f64 / 1e6;
    assert!((free - 0.80).abs() < 0.005, "{free}");
    assert!(g.is_free(Cell::new(0, 0)) && g.is_free(Cell::new(999, 999)));
    let scen = movingai::load_scenarios(data("synthetic/random1000_20.map.scen")).unwrap();
    assert_eq!(scen.len(), 20);
    assert_eq!(scen[0].start, Cell::new(0, 999));
    assert_eq!(scen[0].goal, Cell::new(999, 0));
    assert!((scen[0].optimal_length - 1585.02056121).abs() < 1e-9);
}

#[test]
fn malformed_maps_are_located_errors() {
    let cases: [(&str, usize); 7] = [
        ("", 1),
        ("type octile\nheight x\nwidth 2\nmap\n..\n", 2),
        ("type octile\nheight 2\nmap\n..\n..\n", 3),
        ("type octile\nheight 2\nwidth 2\nmap\n..\n.\n", 6),
        ("type octile\nheight 2\nwidth 2\nmap\n..\n.%\n", 6),
        ("type octile\nheight 3\nwidth 2\nmap\n..\n..\n", 7),
        ("type octile\nheight 1\nwidth 2\nmap\n..\n..\n", 6),
    ];
    for (text, line) in cases {
        match movingai::parse_map(text) {
            Err(GridError::MovingAiMap { line: l, .. }) => assert_eq!(l, line, "{text:?}"),
            other => panic!("{text:?}: {other:?}"),
        }
    }
    let e = movingai::parse_map("type octile\nheight 1\nwidth 2\nmap\n.x\n").unwrap_err();
    assert!(e.to_string().contains("unknown terrain 'x'"), "{e}");
    assert!(matches!(
        movingai::load_map(data("movingai/missing.map")),
        Err(GridError::Io { .. })
    ));
}

#[test]
fn malformed_scenarios_are_located_errors() {
    let cases: [(&str, usize); 5] = [
        ("", 1),
        ("0\tm.map\t3\t2\t0\t0\t2\t1\t2.4\n", 1),
        ("version 1\n0\tm.map\t3\t2\t0\t0\t2\t1\n", 2),
        ("version 1\n\n0\tm.map\t3\t2\t0\t0\t2\tone\t2.4\n", 3),
        ("version 1\n0\tm.map\t3\t2\t0\t0\t3\t1\t2.4\n", 2),
    ];
    for (text, line) in cases {
        match movingai::parse_scenarios(text) {
            Err(GridError::MovingAiScenario { line: l, .. }) => assert_eq!(l, line, "{text:?}"),
            other => panic!("{text:?}: {other:?}"),
        }
    }
    let nan = movingai::parse_scenarios("version 1\n0\tm.map\t3\t2\t0\t0\t2\t1\tNaN\n");
    assert!(matches!(nan, Err(GridError::MovingAiScenario { .. })));
}
