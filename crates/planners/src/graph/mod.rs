//! Graph search on occupancy grids: A*, Dijkstra (and its cost-to-go field), jump point
//! search, Theta* and Lazy Theta*.
//!
//! Every graph planner searches the cells of the grid, treating each cell as a node at its
//! centre. Free cells are traversable; occupied cells are not; unknown cells are not unless
//! a planner's `unknown_is_free` is set. Blocked cells are closed squares, and one
//! [`CornerRule`] decides for moves and line of sight alike whether a path may touch a
//! blocked cell's corner; the default, [`CornerRule::Strict`], is the Moving AI rule (no
//! corner cutting).
//!
//! Two levels of API:
//! - the [`Planner`](crate::Planner) trait on world points (what the CLI and the registry
//!   use): it prepares the grid, maps start and goal to their cells, searches, and returns
//!   the waypoints start, cell centres, goal;
//! - [`GridSearch::search`] on cells, with a prepared [`SearchGrid`] and a reusable
//!   [`SearchContext`], for repeated queries on one map (benchmarks, the hybrid planner).
//!
//! ```
//! use grid::{Cell, OccupancyGrid, Point};
//! use planners::graph::{AStar, GridSearch, SearchContext, SearchGrid};
//! let grid = OccupancyGrid::from_ascii(
//!     "....\n\
//!      .##.\n\
//!      ....",
//!     Point::origin(),
//!     1.0,
//! )?;
//! let search = SearchGrid::new(&grid, false)?;
//! let mut ctx = SearchContext::new();
//! let path = AStar::default().search(&search, &mut ctx, Cell::new(0, 1), Cell::new(3, 1))?;
//! // Corner cutting is off, so no diagonal may clip the wall: five orthogonal steps.
//! assert_eq!(path.cells.first(), Some(&Cell::new(0, 1)));
//! assert_eq!(path.cells.last(), Some(&Cell::new(3, 1)));
//! assert_eq!(path.cells.len(), 6);
//! assert!((path.cost - 5.0).abs() < 1e-12);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod astar;
mod jps;
mod open;
mod query;
mod space;
mod theta;

pub use astar::{AStar, AStarParams, Connectivity, CostToGo, Dijkstra, DijkstraParams, Heuristic};
pub use jps::{Jps, JpsParams};
pub use query::{CellPath, GridSearch};
pub use space::{CornerRule, DIAGONAL_UNIT, SearchContext, SearchGrid, UNIT};
pub use theta::{LazyThetaStar, LineOfSight, ThetaStar, ThetaStarParams};
