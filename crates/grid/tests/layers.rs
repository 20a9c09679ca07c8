//! Static + dynamic layers against a from-scratch recomputation.

use grid::{
    Cell, CellState, ChangeSet, GridGeometry, LayeredGrid, Map, Obstacle, OccupancyGrid, Point,
};
use proptest::prelude::*;
use std::collections::BTreeSet;

const W: u32 = 14;
const H: u32 = 11;

#[derive(Clone, Debug)]
enum Op {
    Mark(i32, i32),
    Clear(i32, i32),
    Reset,
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        6 => (-1..=W as i32, -1..=H as i32).prop_map(|(x, y)| Op::Mark(x, y)),
        4 => (-1..=W as i32, -1..=H as i32).prop_map(|(x, y)| Op::Clear(x, y)),
        1 => Just(Op::Reset),
    ]
}

/// The combined grid recomputed from the static layer and the set of marked and cleared cells.
fn reference(
    stat: &OccupancyGrid,
    marked: &BTreeSet<Cell>,
    cleared: &BTreeSet<Cell>,
    r: f64,
) -> OccupancyGrid {
    let g = *stat.geometry();
    let mut marks = OccupancyGrid::new(g, CellState::Free).unwrap();
    for &c in marked {
        marks.set_state(c, CellState::Occupied);
    }
    let cover = marks.inflated(r).unwrap();
    let mut out = stat.clone();
    for i in 0..g.len() {
        let c = g.cell(i);
        let s = stat.states()[i];
        out.states_mut()[i] =
            if s == CellState::Occupied || cover.states()[i] == CellState::Occupied {
                CellState::Occupied
            } else if s == CellState::Unknown && cleared.contains(&c) {
                CellState::Free
            } else {
                s
            };
    }
    out
}

proptest! {
    #[test]
    fn layers_match_recomputation(bits in proptest::collection::vec(0u8..10, (W * H) as usize),
                                  ops in proptest::collection::vec(op(), 1..30),
                                  r in prop_oneof![Just(0.0), Just(0.5), Just(1.0), Just(1.6)]) {
        let g = GridGeometry::new(Point::new(3.0, -2.0), 0.5, W, H).unwrap();
        let states = bits.iter().map(|&b| match b { 0 => CellState::Occupied, 1 => CellState::Unknown, _ => CellState::Free }).collect();
        let stat = OccupancyGrid::from_states(g, states, None).unwrap();
        let mut layers = LayeredGrid::new(stat.clone(), r).unwrap();
        let (mut marked, mut cleared) = (BTreeSet::new(), BTreeSet::new());
        let mut history = vec![layers.combined().clone()];
        for op in ops {
            let before = layers.revision();
            let changed = match op {
                Op::Mark(x, y) => {
                    let c = Cell::new(x, y);
                    if g.contains(c) { marked.insert(c); cleared.remove(&c); }
                    layers.mark(c)
                }
                Op::Clear(x, y) => {
                    let c = Cell::new(x, y);
                    if g.contains(c) { marked.remove(&c); cleared.insert(c); }
                    layers.clear(c)
                }
                Op::Reset => { marked.clear(); cleared.clear(); layers.reset_dynamic() }
            };
            let expect = reference(&stat, &marked, &cleared, r);
            prop_assert_eq!(layers.combined(), &expect);
            prop_assert_eq!(changed, history.last().unwrap() != &expect);
            prop_assert_eq!(layers.revision(), before + changed as u64);
            if changed { history.push(expect); }
        }
        // For every past revision, the change set covers every cell that differs now.
        for (rev, snapshot) in history.iter().enumerate() {
            let ChangeSet::Cells { cells, region } = layers.changes_since(rev as u64) else {
                return Err(TestCaseError::fail("history should be complete"));
            };
            let reported: BTreeSet<Cell> = cells.iter().copied().collect();
            for i in 0..g.len() {
                if snapshot.states()[i] != layers.combined().states()[i] {
                    prop_assert!(reported.contains(&g.cell(i)));
                }
            }
            if let Some((lo, hi)) = region {
                prop_assert!(cells.iter().all(|c| c.x >= lo.x && c.y >= lo.y && c.x <= hi.x && c.y <= hi.y));
            } else {
                prop_assert!(cells.is_empty());
            }
        }
    }
}

#[test]
fn a_priori_obstacles_survive_clearing_and_unknown_can_be_resolved() {
    let stat = OccupancyGrid::from_ascii("#??\n...", Point::origin(), 1.0).unwrap();
    let mut layers = LayeredGrid::new(stat, 0.0).unwrap();
    assert!(!layers.clear(Cell::new(0, 1))); // a wall stays a wall
    assert_eq!(
        layers.combined().state(Cell::new(0, 1)),
        Some(CellState::Occupied)
    );
    assert!(layers.clear(Cell::new(1, 1)));
    assert_eq!(
        layers.combined().state(Cell::new(1, 1)),
        Some(CellState::Free)
    );
    assert_eq!(layers.dynamic_state(Cell::new(1, 1)), Some(CellState::Free));
    assert!(layers.mark_point(Point::new(2.5, 0.5)));
    assert_eq!(
        layers.combined().state(Cell::new(2, 0)),
        Some(CellState::Occupied)
    );
    assert!(!layers.mark_point(Point::new(20.0, 0.5)));
    assert_eq!(layers.revision(), 2);
}

#[test]
fn replanning_on_a_chapter_two_map() {
    // A newly detected 2 m disc on the straight line of the two-obstacle map, inflated by
    // the map's 2 m buffer.
    let map = Map::load(crate::common::maps("ch2-two-obstacles.toml")).unwrap();
    let mut layers = LayeredGrid::from_map(&map).unwrap();
    let before = layers.revision();
    let rock = Obstacle::Circle {
        center: [5.0, 10.0],
        radius: 2.0,
    };
    assert!(layers.mark_obstacle(&rock).unwrap());
    let ChangeSet::Cells { cells, region } = layers.changes_since(before) else {
        panic!()
    };
    let (lo, hi) = region.unwrap();
    // Centres within 2 m of the disc are the detected cells (|d| <= 2); inflating their
    // squares by 2 m reaches centres up to 4.5 m out along the axes.
    assert_eq!((lo, hi), (Cell::new(1, 6), Cell::new(9, 14)));
    assert!(cells.contains(&Cell::new(5, 10)));
    assert!(!layers.combined().is_free(Cell::new(5, 14)));
    assert!(layers.combined().is_free(Cell::new(5, 15)));
    // Every cell the shape blocks under a true 2 m inflation is blocked here too (marking the
    // shape's cells and inflating their squares over-approximates it).
    for c in grid::raster::inflated_cells(map.geometry(), &rock, 2.0).unwrap() {
        assert!(!layers.combined().is_free(c), "{c:?}");
    }
    // Replacing the static layer invalidates older revisions.
    layers.set_static(map.grid().clone()).unwrap();
    assert_eq!(layers.changes_since(before), ChangeSet::Everything);
    let mut small = LayeredGrid::from_map(&map).unwrap();
    small.set_max_log(4);
    small.mark(Cell::new(20, 80));
    small.mark(Cell::new(30, 80));
    assert_eq!(small.changes_since(0), ChangeSet::Everything);
    assert!(
        matches!(small.changes_since(small.revision()), ChangeSet::Cells { ref cells, .. } if cells.is_empty())
    );
}
