//! Where detections go: the [`DetectionLayer`] interface and its implementations.

use grid::{CellState, LayeredGrid, OccupancyGrid, Point};

/// A map layer that range detections are marked into.
///
/// Implemented for the grid crate's [`LayeredGrid`] (static a-priori layer plus dynamic detection
/// layer, with revisions; a detection changes it only where it blocks a cell that was free, so
/// known obstacles do not trigger replans) and for a plain [`OccupancyGrid`] (for example a dynamic
/// layer the caller owns, seeded with the a-priori map for the same reason).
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

impl DetectionLayer for LayeredGrid {
    /// [`LayeredGrid::mark_point`]: marks the cell holding `p` as detected; true when the
    /// combined (inflated) grid changed.
    fn mark_detection(&mut self, p: Point) -> bool {
        self.mark_point(p)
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

    #[test]
    fn layered_grid_changes_only_for_new_blocking() {
        let static_layer = OccupancyGrid::from_ascii("#....\n.....", Point::origin(), 1.0).unwrap();
        let mut layers = LayeredGrid::new(static_layer, 0.0).unwrap();
        // A return on the known obstacle changes nothing; one in open water does.
        assert!(!layers.mark_detection(Point::new(0.5, 1.5)));
        assert!(layers.mark_detection(Point::new(3.5, 0.5)));
        assert!(!layers.mark_detection(Point::new(3.2, 0.7)));
        assert_eq!(layers.revision(), 1);
    }
}
