//! Text labels placed beside their anchors without covering one another or leaving the plot.

use super::legend::{CHAR_W, Rect};
use crate::Real;

/// Where a label went: its start-anchored text position (`y` is the baseline) and the box
/// it takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Placed {
    /// The text's left end (`text-anchor` start).
    pub x: Real,
    /// The text's baseline.
    pub y: Real,
    /// The box the label takes.
    pub rect: Rect,
}

/// Greedy label placement: each label takes the first of a list of candidate positions
/// around its anchor whose box lies inside the bounds and overlaps no label placed before
/// (and no reserved box); if none is free, the first candidate moved inside the bounds.
/// Simple and deterministic (no optimisation over all labels), which is enough for the few
/// labels of a run's figures.
///
/// ```
/// use grid::plot::{LabelPlacer, Rect};
/// let mut p = LabelPlacer::new(Rect { x: 0.0, y: 0.0, width: 300.0, height: 200.0 }, 11.0);
/// let a = p.beside(100.0, 100.0, "PRM 8.48");
/// let b = p.beside(100.0, 100.0, "PFM/A* 8.90");
/// assert!(!a.rect.overlaps(&b.rect));
/// ```
#[derive(Clone, Debug)]
pub struct LabelPlacer {
    bounds: Rect,
    font: Real,
    taken: Vec<Rect>,
}

impl LabelPlacer {
    /// A placer for labels of `font` pixels inside `bounds`.
    pub fn new(bounds: Rect, font: Real) -> LabelPlacer {
        LabelPlacer {
            bounds,
            font,
            taken: Vec::new(),
        }
    }

    /// Keeps labels off `r` (a legend, a marker).
    pub fn reserve(&mut self, r: Rect) {
        self.taken.push(r);
    }

    /// The boxes taken so far, reserved ones first.
    pub fn taken(&self) -> &[Rect] {
        &self.taken
    }

    fn width(&self, text: &str) -> Real {
        text.chars().count() as Real * CHAR_W * self.font / 12.0
    }

    /// A label for a point marker at `(ax, ay)`: right of it and above, then below, then
    /// the same on the left, then one row further out each time.
    pub fn beside(&mut self, ax: Real, ay: Real, text: &str) -> Placed {
        let line = self.font + 2.0;
        let candidates = (0..8).flat_map(|row| {
            let out = row as Real * line;
            [
                (8.0, -6.0 - out),
                (8.0, 6.0 + self.font + out),
                (-8.0, -6.0 - out),
                (-8.0, 6.0 + self.font + out),
            ]
        });
        let cs: Vec<(Real, Real)> = candidates.map(|(dx, dy)| (ax + dx, ay + dy)).collect();
        self.first_free(&cs, ax, text)
    }

    /// A label for a vertical line at `ax` whose labels start at baseline `top`: right of
    /// the line, then left of it, one text row further down each time.
    pub fn below(&mut self, ax: Real, top: Real, text: &str) -> Placed {
        let line = self.font + 2.0;
        let cs: Vec<(Real, Real)> = (0..12)
            .flat_map(|row| {
                let y = top + row as Real * line;
                [(ax + 3.0, y), (ax - 3.0, y)]
            })
            .collect();
        self.first_free(&cs, ax, text)
    }

    /// The first candidate baseline position (`x` left of the anchor means end-anchored)
    /// that fits; records its box.
    fn first_free(&mut self, candidates: &[(Real, Real)], ax: Real, text: &str) -> Placed {
        let w = self.width(text);
        let boxed = |(x, y): (Real, Real)| {
            let left = if x >= ax { x } else { x - w };
            Rect {
                x: left,
                y: y - self.font,
                width: w,
                height: self.font + 3.0,
            }
        };
        let fits = |r: &Rect| self.bounds.contains(r) && !self.taken.iter().any(|t| t.overlaps(r));
        let chosen = candidates
            .iter()
            .map(|&c| (c, boxed(c)))
            .find(|(_, r)| fits(r));
        let rect = match chosen {
            Some((_, r)) => r,
            None => {
                // Nothing free: the first candidate, moved inside the bounds.
                let mut r = boxed(candidates.first().copied().unwrap_or((ax, self.bounds.y)));
                r.x = r.x.clamp(
                    self.bounds.x,
                    (self.bounds.right() - r.width).max(self.bounds.x),
                );
                r.y = r.y.clamp(
                    self.bounds.y,
                    (self.bounds.bottom() - r.height).max(self.bounds.y),
                );
                r
            }
        };
        self.taken.push(rect);
        Placed {
            x: rect.x,
            y: rect.y + self.font,
            rect,
        }
    }
}
