//! Where detections go: the [`DetectionLayer`] interface, implemented for the grid crate's
//! [`OccupancyGrid`] (for example a dynamic layer the caller owns, seeded with the a-priori
//! static map so that only unknown obstacles change it).

use grid::{CellState, OccupancyGrid, Point};

/// A map layer that range detections are marked into.
pub trait DetectionLayer {
    /// Records an obstacle detection at world point `p`; returns whether the layer changed
    /// (a change is what triggers the replan hook).
    fn mark_detection(&mut self, p: Point) -> bool;
}

impl DetectionLayer for OccupancyGrid {
    /// Marks the cell containing `p` occupied; points outside the grid are ignored.
    fn mark_detection(&mut self, p: Point) -> bool {
        match self.geometry().world_to_cell(p) {
            Some(cell) if self.state(cell) != Some(CellState::Occupied) => {
                self.set_state(cell, CellState::Occupied)
            }
            _ => false,
        }
    }
}

impl<L: DetectionLayer + ?Sized> DetectionLayer for &mut L {
    fn mark_detection(&mut self, p: Point) -> bool {
        (**self).mark_detection(p)
    }
}

/// A layer that ignores detections (for runs without a map).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoLayer;

impl DetectionLayer for NoLayer {
    fn mark_detection(&mut self, _p: Point) -> bool {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn occupancy_grid_marks_once() {
        let mut g = OccupancyGrid::from_ascii("...\n...", Point::origin(), 1.0).unwrap();
        assert!(g.mark_detection(Point::new(1.5, 0.5)));
        assert!(!g.mark_detection(Point::new(1.2, 0.7)));
        assert!(!g.mark_detection(Point::new(-1.0, 0.5)));
        assert_eq!(g.count(CellState::Occupied), 1);
    }
}
