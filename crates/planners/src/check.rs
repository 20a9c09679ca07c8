//! The parameter and endpoint validators every planner's `validate` shares, each once.
//!
//! Each returns [`PlanError::InvalidParameter`] naming the parameter, printing the value and
//! stating the accepted range, so a planner's error message reads the same whichever
//! planner raised it.

use crate::{PlanError, Problem};
use grid::{CollisionChecker, Limit, Limits, Real};

/// Largest node count the `u32` node indices of the sampling planners allow (with room for
/// start and goal).
pub(crate) const MAX_NODES: u64 = 4_000_000_000;

/// A finite number >= 0 (gains, distances where 0 means "off", weights).
pub(crate) fn check_non_negative(name: &'static str, value: Real) -> Result<(), PlanError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(PlanError::InvalidParameter {
            name,
            value: value.to_string(),
            reason: "must be a finite number >= 0",
        })
    }
}

/// A finite number > 0 (step lengths, ranges, spacings).
pub(crate) fn check_positive(name: &'static str, value: Real) -> Result<(), PlanError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(PlanError::InvalidParameter {
            name,
            value: value.to_string(),
            reason: "must be a finite number > 0",
        })
    }
}

/// A probability in [0, 1].
pub(crate) fn check_probability(name: &'static str, value: Real) -> Result<(), PlanError> {
    if (0.0..=1.0).contains(&value) {
        Ok(())
    } else {
        Err(PlanError::InvalidParameter {
            name,
            value: value.to_string(),
            reason: "must be a probability in [0, 1]",
        })
    }
}

/// A node or iteration count in `1..=MAX_NODES`.
pub(crate) fn check_count(name: &'static str, value: u64) -> Result<(), PlanError> {
    if (1..=MAX_NODES).contains(&value) {
        Ok(())
    } else {
        Err(PlanError::InvalidParameter {
            name,
            value: value.to_string(),
            reason: "must be at least 1 and at most 4000000000",
        })
    }
}

/// A budget in `0..=MAX_NODES`, where 0 means "derived from the map" ([`crate::budget`]).
pub(crate) fn check_budget(name: &'static str, value: u64) -> Result<(), PlanError> {
    if value <= MAX_NODES {
        Ok(())
    } else {
        Err(PlanError::InvalidParameter {
            name,
            value: value.to_string(),
            reason: "must be 0 (derived from the map) or at most 4000000000",
        })
    }
}

/// A descent step budget in `0..=100_000_000`, where 0 means "derived from the map".
pub(crate) fn check_step_budget(name: &'static str, value: u64) -> Result<(), PlanError> {
    if value <= 100_000_000 {
        Ok(())
    } else {
        Err(PlanError::InvalidParameter {
            name,
            value: value.to_string(),
            reason: "must be 0 (derived from the map) or at most 100000000",
        })
    }
}

/// A descent step count in `1..=100_000_000`.
pub(crate) fn check_steps(name: &'static str, value: u64) -> Result<(), PlanError> {
    if (1..=100_000_000).contains(&value) {
        Ok(())
    } else {
        Err(PlanError::InvalidParameter {
            name,
            value: value.to_string(),
            reason: "must be at least 1 and at most 100000000",
        })
    }
}

/// Validates the problem ([`Problem::validate`]) and that start and goal are free for
/// `checker`.
pub(crate) fn check_endpoints(
    problem: &Problem<'_>,
    checker: &dyn CollisionChecker,
) -> Result<(), PlanError> {
    problem.validate()?;
    if !checker.point_free(problem.start) {
        return Err(PlanError::StartBlocked {
            start: problem.start,
        });
    }
    if !checker.point_free(problem.goal) {
        return Err(PlanError::GoalBlocked { goal: problem.goal });
    }
    Ok(())
}

/// Bytes a sampled node takes with its share of the index and edges: the estimate a node
/// count is checked against [`Limits::max_memory`] with, before anything is allocated.
pub(crate) const BYTES_PER_NODE: u64 = 64;

/// `Ok` if `value` (nodes, neighbours, iterations) is within `limit` and, at
/// [`BYTES_PER_NODE`] each, within the memory limit.
pub(crate) fn check_limit(limits: &Limits, limit: Limit, value: u64) -> Result<(), PlanError> {
    limits.check(limit, value)?;
    limits.check_memory(value, BYTES_PER_NODE)?;
    Ok(())
}

/// A budget parameter resolved within `limits`: `explicit` when non-zero (an error when
/// over `limit` or the memory it would take), else `derive()` capped at what the limits
/// allow, so a huge map cannot derive a budget the machine cannot hold.
pub(crate) fn limited_budget(
    explicit: u64,
    derive: impl FnOnce() -> u64,
    limit: Limit,
    limits: &Limits,
) -> Result<u64, PlanError> {
    if explicit == 0 {
        let cap = limits.max(limit).min(limits.max_memory / BYTES_PER_NODE);
        return Ok(derive().min(cap));
    }
    check_limit(limits, limit, explicit)?;
    Ok(explicit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_inclusive_where_documented() {
        assert!(check_non_negative("x", 0.0).is_ok());
        assert!(check_non_negative("x", -1e-300).is_err());
        assert!(check_non_negative("x", Real::INFINITY).is_err());
        assert!(check_positive("x", 0.0).is_err());
        assert!(check_positive("x", 1e-300).is_ok());
        assert!(check_positive("x", Real::NAN).is_err());
        assert!(check_probability("x", 0.0).is_ok());
        assert!(check_probability("x", 1.0).is_ok());
        assert!(check_probability("x", Real::NAN).is_err());
        assert!(check_count("x", 0).is_err());
        assert!(check_count("x", MAX_NODES).is_ok());
        assert!(check_count("x", MAX_NODES + 1).is_err());
        assert!(check_steps("x", 100_000_000).is_ok());
        assert!(check_steps("x", 100_000_001).is_err());
        assert!(check_budget("x", 0).is_ok());
        assert!(check_budget("x", MAX_NODES + 1).is_err());
        assert!(check_step_budget("x", 0).is_ok());
        assert!(check_step_budget("x", 100_000_001).is_err());
    }

    #[test]
    fn messages_name_the_parameter_and_quote_the_value() {
        let e = check_positive("step_size", -2.5).unwrap_err();
        assert_eq!(
            e.to_string(),
            "parameter step_size = -2.5 is invalid: must be a finite number > 0"
        );
    }
}
