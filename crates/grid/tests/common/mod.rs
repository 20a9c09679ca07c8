//! Helpers shared by the test modules: fixture paths and a brute-force octile search.

use grid::{Cell, OccupancyGrid};
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::path::PathBuf;

/// `fixtures/data/<rel>` in the repository.
pub fn data(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/data")
        .join(rel)
}

/// `fixtures/maps/<rel>` in the repository.
#[allow(dead_code)]
pub fn maps(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/maps")
        .join(rel)
}

#[derive(PartialEq)]
struct Entry(f64, usize);
impl Eq for Entry {}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// Octile Dijkstra with no corner cutting (the Moving AI rule), written independently of
/// the crate's line of sight: a reference for the loaders' cell conversion.
#[allow(dead_code)]
pub fn octile_distance(g: &OccupancyGrid, s: Cell, t: Cell) -> Option<f64> {
    let geo = *g.geometry();
    let (w, h) = (geo.width() as i32, geo.height() as i32);
    let idx = |c: Cell| (c.y * w + c.x) as usize;
    let mut dist = vec![f64::INFINITY; (w * h) as usize];
    let mut heap = BinaryHeap::new();
    if !g.is_free(s) || !g.is_free(t) {
        return None;
    }
    dist[idx(s)] = 0.0;
    heap.push(Entry(0.0, idx(s)));
    while let Some(Entry(d, i)) = heap.pop() {
        if d > dist[i] {
            continue;
        }
        let c = Cell::new(i as i32 % w, i as i32 / w);
        if c == t {
            return Some(d);
        }
        for dx in -1..=1 {
            for dy in -1..=1 {
                if dx == 0 && dy == 0 {
                    continue;
                }
                let n = c.offset(dx, dy);
                if !g.is_free(n) {
                    continue;
                }
                if dx != 0 && dy != 0 && !(g.is_free(c.offset(dx, 0)) && g.is_free(c.offset(0, dy)))
                {
                    continue;
                }
                let nd = d + if dx != 0 && dy != 0 {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                };
                if nd < dist[idx(n)] {
                    dist[idx(n)] = nd;
                    heap.push(Entry(nd, idx(n)));
                }
            }
        }
    }
    None
}
