//! Path planners on [`grid`] occupancy grids, all behind one [`Planner`] trait.
//!
//! A [`Problem`] (grid, optional exact collision checker, start, goal, goal tolerance) goes
//! in; a [`Plan`] (waypoints in world coordinates, length, [`PlanStats`]) or a typed
//! [`PlanError`] comes out.
//!
//! This crate holds the graph planners (A*, Dijkstra, Theta*, Lazy Theta*, JPS), the sampling
//! planners (RRT, RRT*, RRT-Connect, PRM, PRM*), the potential field method and the hybrid
//! PFM/A* layered vector-field planner of the PERFORM dissertation.
#![deny(missing_docs)]

mod error;
pub mod field;
pub mod graph;
pub mod hybrid;
pub mod path;
pub mod pfm;
mod problem;
pub mod registry;
pub mod sampling;

pub use error::PlanError;
pub use problem::{Plan, PlanStats, Planner, Problem, path_length};
