//! What the sampling planners share: uniform samples in a box, the seeded random
//! generator, steering, tracing a tree back to its root, and the [`Reach`] bitmap that
//! lets RRT and RRT-Connect skip blocked samples without a nearest query.

use grid::{Point, Real};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

/// Uniform samples in an axis-aligned box.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BoxSampler {
    lo: Point,
    size: grid::Vector,
}

impl BoxSampler {
    pub(crate) fn new((lo, hi): (Point, Point)) -> Self {
        Self { lo, size: hi - lo }
    }

    /// Area of the box, square metres.
    pub(crate) fn area(&self) -> Real {
        self.size.x * self.size.y
    }

    #[inline]
    pub(crate) fn sample(&self, rng: &mut ChaCha8Rng) -> Point {
        let u: Real = rng.random();
        let v: Real = rng.random();
        Point::new(self.lo.x + u * self.size.x, self.lo.y + v * self.size.y)
    }
}

/// Where a tree has a node within one step: a bitmap over the sampling box in square cells
/// of side `step / 3`, where a cell is marked once a node lies in it or in one of its eight
/// neighbours. Every point of a marked cell is then within `2·√2/3·step ≈ 0.94·step` of
/// that node, so the tree's nearest node is within one step of it.
///
/// RRT and RRT-Connect use it to skip a blocked sample without a nearest query: when the
/// nearest node is within one step the extension would end at the sample itself, and a
/// segment ending in a blocked point is never free. The outcome is the one the full
/// extension would have (a trapped step), so plans do not change; only the k-d tree query
/// and the segment check are saved (a quarter of the samples on Moving AI arena2). A finer
/// disc-shaped stencil covered more but cost more to mark than it saved there.
#[derive(Clone, Debug)]
pub(crate) struct Reach {
    lo: Point,
    inv_cell: Real,
    width: usize,
    height: usize,
    marked: Vec<bool>,
}

impl Reach {
    /// Largest bitmap kept; a finer one (a tiny step on a big map) is not worth its memory,
    /// and [`Reach::new`] returns `None`.
    const MAX_CELLS: usize = 1 << 20;

    pub(crate) fn new((lo, hi): (Point, Point), step: Real) -> Option<Self> {
        let inv_cell = 3.0 / step;
        let cells = |extent: Real| ((extent * inv_cell).ceil() as usize).max(1);
        let (width, height) = (cells(hi.x - lo.x), cells(hi.y - lo.y));
        let len = width.checked_mul(height)?;
        (len <= Self::MAX_CELLS).then(|| Self {
            lo,
            inv_cell,
            width,
            height,
            marked: vec![false; len],
        })
    }

    #[inline]
    fn cell(&self, p: Point) -> (usize, usize) {
        // Clamped: points on the far edge of the box belong to the last cell.
        let ix = ((p.x - self.lo.x) * self.inv_cell).floor().max(0.0) as usize;
        let iy = ((p.y - self.lo.y) * self.inv_cell).floor().max(0.0) as usize;
        (ix.min(self.width - 1), iy.min(self.height - 1))
    }

    /// Records a node at `p`.
    pub(crate) fn mark(&mut self, p: Point) {
        let (ix, iy) = self.cell(p);
        for y in iy.saturating_sub(1)..=(iy + 1).min(self.height - 1) {
            let row = y * self.width;
            for x in ix.saturating_sub(1)..=(ix + 1).min(self.width - 1) {
                self.marked[row + x] = true;
            }
        }
    }

    /// Whether some recorded node is certainly within one step of `p`.
    #[inline]
    pub(crate) fn within_step(&self, p: Point) -> bool {
        let (ix, iy) = self.cell(p);
        self.marked[iy * self.width + ix]
    }
}

pub(crate) fn rng_from_seed(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// The point `step` metres from `from` towards `to`, or `to` itself when closer.
#[inline]
pub(crate) fn steer(from: Point, to: Point, distance: Real, step: Real) -> Point {
    if distance <= step {
        to
    } else {
        from + (to - from) * (step / distance)
    }
}

/// Waypoints from the root to `leaf` by following `parent` links (the root is its own
/// parent).
pub(crate) fn trace_to_root(nodes: &[Point], parent: &[u32], leaf: u32) -> Vec<Point> {
    let mut path = vec![nodes[leaf as usize]];
    let mut i = leaf;
    while parent[i as usize] != i {
        i = parent[i as usize];
        path.push(nodes[i as usize]);
    }
    path.reverse();
    path
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reach_marks_only_points_within_one_step_of_a_node() {
        let bounds = (Point::new(-3.0, 2.0), Point::new(97.0, 62.0));
        let step = 7.5;
        let mut reach = Reach::new(bounds, step).expect("small bitmap");
        let sampler = BoxSampler::new(bounds);
        let mut rng = rng_from_seed(11);
        let mut nodes = Vec::new();
        let mut covered = 0;
        for round in 0..40 {
            let p = sampler.sample(&mut rng);
            reach.mark(p);
            nodes.push(p);
            for _ in 0..500 {
                let q = sampler.sample(&mut rng);
                let d = nodes
                    .iter()
                    .map(|n| (n - q).norm())
                    .fold(Real::INFINITY, Real::min);
                if reach.within_step(q) {
                    assert!(
                        d <= step,
                        "round {round}: marked {q} is {d} m from the tree"
                    );
                    covered += 1;
                } else {
                    // No node in the 3 x 3 cells around q: each is a whole cell away.
                    assert!(
                        d >= step / 3.0 - 1e-9,
                        "unmarked {q} is {d} m from the tree"
                    );
                }
            }
        }
        assert!(covered > 2000, "the test exercises marked cells: {covered}");
        // Points on the far edges of the box map into the last cells.
        reach.mark(bounds.1);
        assert!(reach.within_step(bounds.1));
        // A bitmap past the size limit is not built.
        assert!(Reach::new((Point::origin(), Point::new(1e4, 1e4)), 0.01).is_none());
    }
}
