//! The lawnmower (boustrophedon) survey generator.

use crate::error::{SimError, finite, positive};
use crate::guidance::{LineOfSight, LosParams};
use grid::{Point, Real, Vector};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// How the vehicle turns from the end of one survey line to the start of the next.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum TurnStyle {
    /// Straight from a line's end to the next line's start.
    #[default]
    Direct,
    /// Each line is extended by `distance` metres at both ends, so turns happen outside the
    /// box and the vehicle enters each line already on it.
    RunOut {
        /// Extension at each end, m.
        distance: Real,
    },
    /// A semicircle of diameter `spacing` joins consecutive lines, bulging outside the box,
    /// drawn with `points` intermediate waypoints.
    Arc {
        /// Intermediate waypoints per turn.
        points: usize,
    },
}

/// A lawnmower survey over a rotated box.
///
/// Lines run along `heading`; `n = ceil(width / spacing)` lines are spaced `spacing` apart
/// and centred across the box, so their swaths of width `spacing` cover it. The first line
/// lies on the right-hand side (looking along `heading`) unless `start_left`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LawnmowerParams {
    /// Centre of the box, m.
    pub center: [Real; 2],
    /// Extent along the lines, m.
    pub length: Real,
    /// Extent across the lines, m.
    pub width: Real,
    /// Direction of the first line, radians CCW from east.
    pub heading: Real,
    /// Distance between lines, m.
    pub spacing: Real,
    /// Turn style between lines. Default: direct.
    #[serde(default)]
    pub turn: TurnStyle,
    /// Start on the left-hand side. Default: false.
    #[serde(default)]
    pub start_left: bool,
}

impl LawnmowerParams {
    /// Checks the box, spacing and turn style.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`].
    pub fn validate(&self) -> Result<(), SimError> {
        finite("lawnmower.center[0]", self.center[0])?;
        finite("lawnmower.center[1]", self.center[1])?;
        positive("lawnmower.length", self.length)?;
        positive("lawnmower.width", self.width)?;
        finite("lawnmower.heading", self.heading)?;
        positive("lawnmower.spacing", self.spacing)?;
        if self.width / self.spacing > 1e6 {
            return Err(SimError::invalid(
                "lawnmower.spacing",
                self.spacing,
                "gives more than a million lines; widen the spacing",
            ));
        }
        match self.turn {
            TurnStyle::Direct => Ok(()),
            TurnStyle::RunOut { distance } => positive("lawnmower.turn.distance", distance),
            TurnStyle::Arc { points } if points > 1000 => Err(SimError::invalid(
                "lawnmower.turn.points",
                points,
                "must be at most 1000",
            )),
            TurnStyle::Arc { .. } => Ok(()),
        }
    }
}

/// A generated survey.
#[derive(Clone, Debug, PartialEq)]
pub struct Survey {
    /// The survey lines `[start, end]` in the order flown (each within the box).
    pub lines: Vec<[Point; 2]>,
    /// Every waypoint to fly, turns included.
    pub waypoints: Vec<Point>,
    /// For each line, the indices in `waypoints` of the points that begin and end it (with
    /// run-outs these are the extended ends). A line is complete when guidance has reached
    /// both.
    pub line_waypoints: Vec<[usize; 2]>,
}

impl Survey {
    /// Line-of-sight guidance over the survey's waypoints.
    ///
    /// # Errors
    /// As [`LineOfSight::new`].
    pub fn line_of_sight(&self, params: LosParams) -> Result<LineOfSight, SimError> {
        LineOfSight::new(self.waypoints.clone(), params)
    }

    /// Total length of the survey lines (not the turns), m.
    pub fn line_length(&self) -> Real {
        // Not `sum()`: an empty f64 sum is -0.0.
        self.lines
            .iter()
            .map(|[a, b]| (b - a).norm())
            .fold(0.0, |total, l| total + l)
    }
}

/// Generates a lawnmower survey.
///
/// ```
/// use vehicle_sim::{LawnmowerParams, TurnStyle, lawnmower};
/// let s = lawnmower(&LawnmowerParams {
///     center: [0.0, 0.0], length: 100.0, width: 40.0, heading: 0.0, spacing: 10.0,
///     turn: TurnStyle::Direct, start_left: false,
/// })?;
/// assert_eq!(s.lines.len(), 4);
/// assert_eq!(s.waypoints.len(), 8);
/// // First line on the right (south) side, flown east.
/// assert_eq!(s.lines[0][0], grid::Point::new(-50.0, -15.0));
/// # Ok::<(), vehicle_sim::SimError>(())
/// ```
///
/// # Errors
/// As [`LawnmowerParams::validate`].
pub fn lawnmower(p: &LawnmowerParams) -> Result<Survey, SimError> {
    p.validate()?;
    let along = Vector::new(p.heading.cos(), p.heading.sin());
    let left = Vector::new(-along.y, along.x);
    let side = if p.start_left { -left } else { left };
    let n = ((p.width / p.spacing) - 1e-9).ceil().max(1.0) as usize;
    let c = Point::new(p.center[0], p.center[1]);
    let half = p.length / 2.0;
    let mut lines = Vec::with_capacity(n);
    for i in 0..n {
        let offset = (i as Real - (n as Real - 1.0) / 2.0) * p.spacing;
        let mid = c + side * offset;
        let dir = if i % 2 == 0 { along } else { -along };
        lines.push([mid - dir * half, mid + dir * half]);
    }
    let mut waypoints = Vec::new();
    let mut line_waypoints = Vec::with_capacity(n);
    for (i, &[a, b]) in lines.iter().enumerate() {
        let dir = (b - a) / (b - a).norm();
        let (a, b) = match p.turn {
            TurnStyle::RunOut { distance } => (a - dir * distance, b + dir * distance),
            _ => (a, b),
        };
        line_waypoints.push([waypoints.len(), waypoints.len() + 1]);
        waypoints.push(a);
        waypoints.push(b);
        if let (TurnStyle::Arc { points }, Some(next)) = (p.turn, lines.get(i + 1)) {
            let s = next[0];
            let centre = Point::from((b.coords + s.coords) / 2.0);
            let v0 = b - centre;
            // Turn through the side the vehicle is heading to, so the arc bulges out.
            let sign = if Vector::new(-v0.y, v0.x).dot(&dir) > 0.0 {
                1.0
            } else {
                -1.0
            };
            for k in 1..=points {
                let th = sign * PI * k as Real / (points + 1) as Real;
                let (sn, cs) = th.sin_cos();
                waypoints.push(centre + Vector::new(cs * v0.x - sn * v0.y, sn * v0.x + cs * v0.y));
            }
        }
    }
    Ok(Survey {
        lines,
        waypoints,
        line_waypoints,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turn_styles() {
        let base = LawnmowerParams {
            center: [0.0, 0.0],
            length: 20.0,
            width: 10.0,
            heading: std::f64::consts::FRAC_PI_2,
            spacing: 5.0,
            turn: TurnStyle::Arc { points: 3 },
            start_left: false,
        };
        let s = lawnmower(&base).unwrap();
        // Heading north: right-hand side is east, so the first line is at x = +2.5.
        assert_eq!(s.lines.len(), 2);
        assert!((s.lines[0][0] - Point::new(2.5, -10.0)).norm() < 1e-12);
        assert!((s.lines[1][1] - Point::new(-2.5, -10.0)).norm() < 1e-12);
        assert_eq!(s.waypoints.len(), 4 + 3);
        // The middle arc point bulges north of the box by the turn radius.
        assert!((s.waypoints[3] - Point::new(0.0, 12.5)).norm() < 1e-12);
        let r = lawnmower(&LawnmowerParams {
            turn: TurnStyle::RunOut { distance: 2.0 },
            ..base
        })
        .unwrap();
        assert!((r.waypoints[0] - Point::new(2.5, -12.0)).norm() < 1e-12);
        assert_eq!(r.line_waypoints, vec![[0, 1], [2, 3]]);
        assert!((r.line_length() - 40.0).abs() < 1e-12);
        assert!(
            lawnmower(&LawnmowerParams {
                spacing: 0.0,
                ..base
            })
            .is_err()
        );
    }
}
