//! Cell states and the occupancy grid.

use crate::{Cell, GridError, GridGeometry, Point, Real};

/// What is known about a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
#[repr(u8)]
pub enum CellState {
    /// Navigable.
    #[default]
    Free = 0,
    /// Blocked by an obstacle (or its inflation).
    Occupied = 1,
    /// Not observed. Planners treat unknown cells as blocked unless told otherwise.
    Unknown = 2,
}

/// A grid of [`CellState`]s with a `u8` traversal-cost layer.
///
/// The cost layer holds an extra cost per cell, 0 (no extra cost, the default) to 255, for
/// non-uniform cost maps; planners that use it document how (A* multiplies a step's length
/// by `1 + cost / cost_scale`).
#[derive(Clone, Debug, PartialEq)]
pub struct OccupancyGrid {
    geometry: GridGeometry,
    states: Vec<CellState>,
    costs: Vec<u8>,
}

impl OccupancyGrid {
    /// A grid with every cell in `state` and zero cost.
    ///
    /// # Errors
    /// Never for a valid geometry today; returns `Result` so allocation limits can be
    /// enforced here.
    pub fn new(geometry: GridGeometry, state: CellState) -> Result<Self, GridError> {
        Ok(Self {
            geometry,
            states: vec![state; geometry.len()],
            costs: vec![0; geometry.len()],
        })
    }

    /// A grid from row-major states (row 0 south) and an optional cost layer.
    ///
    /// # Errors
    /// [`GridError::GeometryMismatch`] when a layer's length is not `width * height`.
    pub fn from_states(
        geometry: GridGeometry,
        states: Vec<CellState>,
        costs: Option<Vec<u8>>,
    ) -> Result<Self, GridError> {
        let n = geometry.len();
        let costs = costs.unwrap_or_else(|| vec![0; n]);
        if states.len() != n || costs.len() != n {
            return Err(GridError::GeometryMismatch {
                reason: format!(
                    "expected {n} cells, got {} states and {} costs",
                    states.len(),
                    costs.len()
                ),
            });
        }
        Ok(Self {
            geometry,
            states,
            costs,
        })
    }

    /// Parses ASCII art, top line = northernmost row: `.` free, `#` or `@` occupied, `?`
    /// unknown; other characters are errors. Blank leading/trailing lines are ignored and
    /// trailing `\r` is stripped. The south-west corner is at `origin` with cells of side
    /// `resolution`.
    ///
    /// ```
    /// use grid::{Cell, CellState, OccupancyGrid, Point};
    /// let g = OccupancyGrid::from_ascii("..#\n...", Point::origin(), 1.0)?;
    /// assert_eq!(g.state(Cell::new(2, 1)), Some(CellState::Occupied)); // top row is y = 1
    /// assert_eq!(g.state(Cell::new(2, 0)), Some(CellState::Free));
    /// # Ok::<(), grid::GridError>(())
    /// ```
    ///
    /// # Errors
    /// [`GridError::AsciiParse`] for ragged rows or unknown characters, geometry errors for
    /// an empty picture.
    pub fn from_ascii(
        text: &str,
        origin: crate::Point,
        resolution: crate::Real,
    ) -> Result<Self, GridError> {
        let lines: Vec<&str> = text
            .lines()
            .map(|l| l.trim_end_matches('\r'))
            .skip_while(|l| l.trim().is_empty())
            .collect();
        let lines: Vec<&str> = {
            let end = lines
                .iter()
                .rposition(|l| !l.trim().is_empty())
                .map_or(0, |i| i + 1);
            lines[..end].to_vec()
        };
        let height = lines.len();
        let width = lines.first().map_or(0, |l| l.chars().count());
        let geometry = GridGeometry::new(origin, resolution, width as u32, height as u32)?;
        let mut states = vec![CellState::Free; geometry.len()];
        for (row_from_top, line) in lines.iter().enumerate() {
            if line.chars().count() != width {
                return Err(GridError::AsciiParse {
                    line: row_from_top + 1,
                    column: line.chars().count().min(width) + 1,
                    reason: format!("row has {} cells, expected {width}", line.chars().count()),
                });
            }
            let y = height - 1 - row_from_top;
            for (x, ch) in line.chars().enumerate() {
                states[y * width + x] = match ch {
                    '.' => CellState::Free,
                    '#' | '@' => CellState::Occupied,
                    '?' => CellState::Unknown,
                    other => {
                        return Err(GridError::AsciiParse {
                            line: row_from_top + 1,
                            column: x + 1,
                            reason: format!(
                                "unknown character {other:?}, expected '.', '#', '@' or '?'"
                            ),
                        });
                    }
                };
            }
        }
        Self::from_states(geometry, states, None)
    }

    /// Renders the grid as ASCII art in the format [`OccupancyGrid::from_ascii`] reads.
    pub fn to_ascii(&self) -> String {
        let (w, h) = (
            self.geometry.width() as usize,
            self.geometry.height() as usize,
        );
        let mut s = String::with_capacity((w + 1) * h);
        for y in (0..h).rev() {
            for x in 0..w {
                s.push(match self.states[y * w + x] {
                    CellState::Free => '.',
                    CellState::Occupied => '#',
                    CellState::Unknown => '?',
                });
            }
            s.push('\n');
        }
        s
    }

    /// The grid's placement and size.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// State of `cell`, or `None` outside the grid.
    #[inline]
    pub fn state(&self, cell: Cell) -> Option<CellState> {
        self.geometry.index(cell).map(|i| self.states[i])
    }

    /// Whether `cell` is inside the grid and free. Cells outside the grid are not free.
    #[inline]
    pub fn is_free(&self, cell: Cell) -> bool {
        self.geometry
            .index(cell)
            .is_some_and(|i| self.states[i] == CellState::Free)
    }

    /// Sets the state of `cell`; returns false (and changes nothing) outside the grid.
    pub fn set_state(&mut self, cell: Cell, state: CellState) -> bool {
        match self.geometry.index(cell) {
            Some(i) => {
                self.states[i] = state;
                true
            }
            None => false,
        }
    }

    /// Extra traversal cost of `cell` (0 to 255), or `None` outside the grid.
    #[inline]
    pub fn cost(&self, cell: Cell) -> Option<u8> {
        self.geometry.index(cell).map(|i| self.costs[i])
    }

    /// Sets the extra traversal cost of `cell`; returns false outside the grid.
    pub fn set_cost(&mut self, cell: Cell, cost: u8) -> bool {
        match self.geometry.index(cell) {
            Some(i) => {
                self.costs[i] = cost;
                true
            }
            None => false,
        }
    }

    /// All states, row-major from the south-west cell.
    pub fn states(&self) -> &[CellState] {
        &self.states
    }

    /// All states, mutable.
    pub fn states_mut(&mut self) -> &mut [CellState] {
        &mut self.states
    }

    /// The cost layer, row-major.
    pub fn costs(&self) -> &[u8] {
        &self.costs
    }

    /// The cost layer, mutable.
    pub fn costs_mut(&mut self) -> &mut [u8] {
        &mut self.costs
    }

    /// Number of cells in `state`.
    pub fn count(&self, state: CellState) -> usize {
        self.states.iter().filter(|&&s| s == state).count()
    }

    /// The centre of the free cell nearest to `p` (Euclidean), looking at most `max_rings`
    /// cells out from `p`'s cell in each axis; `None` if there is none that close, or if `p`
    /// is not finite. `p` may lie outside the grid. Ties go to the first cell found, scanning
    /// rings outwards and each ring row by row from the south-west.
    ///
    /// Used to start a search when the vehicle sits inside an obstacle's buffer: the centres
    /// on ring `r` (cells `r` steps away in Chebyshev distance) are at least `r - 1/2` cells
    /// from `p`, so the scan stops once that bound passes the best distance found.
    pub fn nearest_free(&self, p: Point, max_rings: u32) -> Option<Point> {
        let g = &self.geometry;
        let c = g.world_to_cell_unbounded(p)?;
        let max_rings = i32::try_from(max_rings).unwrap_or(i32::MAX);
        let mut best: Option<(Real, Point)> = None;
        for r in 0..=max_rings {
            let ring_floor = (Real::from(r) - 0.5) * g.resolution();
            if best.is_some_and(|(d, _)| ring_floor > d) {
                break;
            }
            for dy in -r..=r {
                // Interior rows of the ring hold only its two side cells.
                let step = if dy.abs() == r { 1 } else { (2 * r).max(1) };
                let mut dx = -r;
                while dx <= r {
                    let cell = c.offset(dx, dy);
                    if self.is_free(cell) {
                        let q = g.cell_center(cell);
                        let d = (q - p).norm();
                        if best.is_none_or(|(b, _)| d < b) {
                            best = Some((d, q));
                        }
                    }
                    dx += step;
                }
            }
        }
        best.map(|(_, q)| q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Point;

    #[test]
    fn ascii_round_trip_and_errors() {
        let art = "..#?\n#...\n";
        let g = OccupancyGrid::from_ascii(art, Point::origin(), 0.5).unwrap();
        assert_eq!(g.geometry().width(), 4);
        assert_eq!(g.geometry().height(), 2);
        assert_eq!(g.state(Cell::new(0, 0)), Some(CellState::Occupied));
        assert_eq!(g.state(Cell::new(3, 1)), Some(CellState::Unknown));
        assert_eq!(g.to_ascii(), art);
        assert!(matches!(
            OccupancyGrid::from_ascii("..\n...", Point::origin(), 1.0),
            Err(GridError::AsciiParse { line: 2, .. })
        ));
        assert!(matches!(
            OccupancyGrid::from_ascii("..x", Point::origin(), 1.0),
            Err(GridError::AsciiParse {
                line: 1,
                column: 3,
                ..
            })
        ));
        assert!(!g.is_free(Cell::new(-1, 0)));
    }

    /// Brute force over every free cell of the grid.
    fn nearest_free_brute(g: &OccupancyGrid, p: Point) -> Option<Real> {
        let geo = g.geometry();
        (0..geo.height() as i32)
            .flat_map(|y| (0..geo.width() as i32).map(move |x| Cell::new(x, y)))
            .filter(|&c| g.is_free(c))
            .map(|c| (geo.cell_center(c) - p).norm())
            .min_by(Real::total_cmp)
    }

    #[test]
    fn nearest_free_beats_a_ring_corner_with_the_next_ring_edge() {
        // From the centre of cell (10, 10): the free cell (13, 13) on ring 3 is 4.24 away,
        // (14, 10) on ring 4 is 4.0 away; the nearest is on the outer ring.
        let geo = GridGeometry::new(Point::origin(), 1.0, 21, 21).unwrap();
        let mut g = OccupancyGrid::new(geo, CellState::Occupied).unwrap();
        g.set_state(Cell::new(13, 13), CellState::Free);
        g.set_state(Cell::new(14, 10), CellState::Free);
        let p = Point::new(10.5, 10.5);
        assert_eq!(g.nearest_free(p, 20), Some(Point::new(14.5, 10.5)));
        assert_eq!(g.nearest_free(p, 3), Some(Point::new(13.5, 13.5)));
        assert_eq!(g.nearest_free(p, 2), None);
        // A free own cell is its own answer; a point off the grid still finds the edge.
        g.set_state(Cell::new(10, 10), CellState::Free);
        assert_eq!(g.nearest_free(p, 0), Some(p));
        assert_eq!(
            g.nearest_free(Point::new(-3.2, 10.9), 20),
            Some(Point::new(10.5, 10.5))
        );
        assert_eq!(g.nearest_free(Point::new(Real::NAN, 1.0), 20), None);
    }

    #[test]
    fn nearest_free_matches_brute_force_on_random_grids() {
        // A small xorshift keeps the test deterministic without a dev-dependency.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for _ in 0..200 {
            let geo = GridGeometry::new(Point::new(-2.0, 3.0), 0.5, 17, 11).unwrap();
            let mut g = OccupancyGrid::new(geo, CellState::Occupied).unwrap();
            let free_share = next() % 40;
            for i in 0..geo.len() {
                if next() % 1000 < free_share {
                    g.states_mut()[i] = CellState::Free;
                }
            }
            let u = (next() % 10_000) as Real / 10_000.0;
            let v = (next() % 10_000) as Real / 10_000.0;
            let p = Point::new(-3.0 + 10.5 * u, 2.0 + 7.5 * v);
            let got = g.nearest_free(p, 40).map(|q| (q - p).norm());
            let want = nearest_free_brute(&g, p);
            match (got, want) {
                (Some(a), Some(b)) => assert!((a - b).abs() < 1e-12, "{p:?}: {a} vs {b}"),
                (a, b) => assert_eq!(a, b, "{p:?}"),
            }
        }
    }
}
