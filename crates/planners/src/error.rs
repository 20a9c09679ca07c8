//! The planners' error type.

use grid::{Point, Real};

/// Why a planner returned no plan.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// A node count, neighbour count or iteration budget is over the [`grid::Limits`] in
    /// force. Lower the parameter, or raise the limit with the flag the message names.
    #[error("planner budget: {0}")]
    Limit(#[from] grid::LimitError),
    /// The start is outside the map or in a blocked cell. Move the start or reduce the
    /// obstacle buffer.
    #[error("start ({x:.3}, {y:.3}) is blocked or outside the map", x = start.x, y = start.y)]
    StartBlocked {
        /// The rejected start.
        start: Point,
    },
    /// The goal is outside the map or in a blocked cell.
    #[error("goal ({x:.3}, {y:.3}) is blocked or outside the map", x = goal.x, y = goal.y)]
    GoalBlocked {
        /// The rejected goal.
        goal: Point,
    },
    /// A coordinate or tolerance is NaN or infinite.
    #[error("{what} must be finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// The planner searched the whole reachable space and the goal is not in it. Only
    /// complete planners return this.
    #[error("no path exists from start to goal (searched {explored} states)")]
    NoPath {
        /// States expanded before giving up.
        explored: u64,
    },
    /// The planner stopped at its iteration, sample, node or step budget without a path.
    /// Raise the parameter named: a larger budget may succeed.
    #[error(
        "no path found within the budget of {budget} {unit} (parameter {parameter} = {budget}; raise it)"
    )]
    BudgetExhausted {
        /// The budget that ran out.
        budget: u64,
        /// What the budget counts ("iterations", "roadmap nodes", "steps").
        unit: &'static str,
        /// The parameter that set it, as in TOML and on the command line.
        parameter: &'static str,
    },
    /// The potential-field descent stopped where the net force vanishes short of the goal.
    #[error("trapped in a local minimum at ({x:.3}, {y:.3}), {distance:.3} m from the goal", x = point.x, y = point.y)]
    LocalMinimum {
        /// Where the vehicle got stuck.
        point: Point,
        /// Remaining straight-line distance to the goal, metres.
        distance: Real,
    },
    /// The potential-field descent keeps revisiting the same region without progress.
    #[error("oscillating around ({x:.3}, {y:.3}) without reaching the goal", x = point.x, y = point.y)]
    Oscillation {
        /// Centre of the oscillation.
        point: Point,
    },
    /// The start or goal lies outside the grid. Give a point inside the map bounds.
    #[error("{what} ({x:.3}, {y:.3}) is outside the map [{min_x:.3}, {max_x:.3}] x [{min_y:.3}, {max_y:.3}]", x = point.x, y = point.y, min_x = min.x, min_y = min.y, max_x = max.x, max_y = max.y)]
    OutsideMap {
        /// `"start"` or `"goal"`.
        what: &'static str,
        /// The rejected point.
        point: Point,
        /// South-west corner of the map.
        min: Point,
        /// North-east corner of the map.
        max: Point,
    },
    /// The grid has more cells than a planner's 32-bit node indices can address. Coarsen
    /// the resolution or plan on a sub-map.
    #[error(
        "grid of {width} x {height} cells is too large for graph search (at most {max} cells including a one-cell border)"
    )]
    GridTooLarge {
        /// Grid columns.
        width: u32,
        /// Grid rows.
        height: u32,
        /// The limit.
        max: u64,
    },
    /// A planner parameter is out of its range.
    #[error("parameter {name} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Parameter name as in TOML and on the command line.
        name: &'static str,
        /// The rejected value, printed.
        value: String,
        /// The accepted range or rule.
        reason: &'static str,
    },
}
