//! Guidance: the [`Guidance`] trait through which planners and behaviours drive the vehicle,
//! and the behaviours built in (waypoints, line-of-sight track following, station keeping,
//! sequences). Field following is in `field.rs`, the lawnmower generator in `survey.rs`.

use crate::error::{SimError, non_negative, positive};
use crate::events::EventKind;
use crate::model::ThrustCommand;
use grid::{Point, Real, Vector, wrap_angle};
use serde::{Deserialize, Serialize};

/// What guidance sees at each control step: the measured (noisy, possibly stale) navigation
/// state.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub struct GuidanceInput {
    /// Simulation time, s.
    pub t: Real,
    /// Measured position, m (the last fix during a positioning dropout).
    pub position: Point,
    /// Measured heading, radians CCW from east.
    pub yaw: Real,
    /// Measured speed over ground, m/s.
    pub speed: Real,
    /// Measured yaw rate, rad/s.
    pub yaw_rate: Real,
    /// False while the positioning system is out (the position is then stale).
    pub position_valid: bool,
}

impl GuidanceInput {
    /// An input with valid positioning and zero yaw rate (for tests and external drivers).
    pub fn new(t: Real, position: Point, yaw: Real, speed: Real) -> Self {
        Self {
            t,
            position,
            yaw,
            speed,
            yaw_rate: 0.0,
            position_valid: true,
        }
    }

    /// The same input with `yaw_rate` and `position_valid` set.
    pub fn with_rate_and_validity(mut self, yaw_rate: Real, position_valid: bool) -> Self {
        self.yaw_rate = yaw_rate;
        self.position_valid = position_valid;
        self
    }
}

/// What guidance asks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Setpoint {
    /// Steer to `yaw` (radians CCW from east) at `speed` (m/s; negative = astern); the
    /// autopilot closes the loop.
    HeadingSpeed {
        /// Desired heading, radians CCW from east.
        yaw: Real,
        /// Desired speed, m/s.
        speed: Real,
    },
    /// Raw thruster commands, bypassing the autopilot.
    Thrust(ThrustCommand),
    /// Thrusters off (drift).
    Idle,
    /// The task is complete; the run ends with an arrival event.
    Finished,
}

impl Setpoint {
    /// Whether every number in the setpoint is finite (NaN thrusts are caught later by the
    /// model; infinite thrusts saturate).
    pub fn is_finite(&self) -> bool {
        match *self {
            Setpoint::HeadingSpeed { yaw, speed } => yaw.is_finite() && speed.is_finite(),
            Setpoint::Thrust(c) => !c.port.is_nan() && !c.starboard.is_nan(),
            Setpoint::Idle | Setpoint::Finished => true,
        }
    }
}

/// A guidance law: called at every control step with the measured state.
///
/// Guidance sees only the *measured* navigation state ([`GuidanceInput`]) and answers with a
/// [`Setpoint`]: a desired heading and speed for the autopilot, raw thrusts, idle, or
/// finished.
///
/// Planners plug in from outside by implementing this trait (or by producing a waypoint
/// list, or a [`crate::HeadingField`]). Implementations push events such as
/// [`EventKind::WaypointReached`] into `events`.
///
/// ```
/// use vehicle_sim::{EventKind, Guidance, GuidanceInput, Setpoint};
/// /// Head north at 0.5 m/s forever.
/// struct North;
/// impl Guidance for North {
///     fn name(&self) -> &str { "north" }
///     fn update(&mut self, _: &GuidanceInput, _: &mut Vec<EventKind>) -> Setpoint {
///         Setpoint::HeadingSpeed { yaw: std::f64::consts::FRAC_PI_2, speed: 0.5 }
///     }
/// }
/// let mut g = North;
/// let input = GuidanceInput::new(0.0, grid::Point::origin(), 0.0, 0.0);
/// assert!(matches!(g.update(&input, &mut vec![]), Setpoint::HeadingSpeed { .. }));
/// ```
pub trait Guidance {
    /// A short name for logs and events.
    fn name(&self) -> &str;

    /// The setpoint for this control step.
    fn update(&mut self, input: &GuidanceInput, events: &mut Vec<EventKind>) -> Setpoint;
}

impl<G: Guidance + ?Sized> Guidance for Box<G> {
    fn name(&self) -> &str {
        (**self).name()
    }
    fn update(&mut self, input: &GuidanceInput, events: &mut Vec<EventKind>) -> Setpoint {
        (**self).update(input, events)
    }
}

fn heading_to(from: Point, to: Point) -> Real {
    let d = to - from;
    d.y.atan2(d.x)
}

/// Parameters of [`WaypointGuidance`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WaypointParams {
    /// Radius of the circle of acceptance, m. Default: 1.0.
    pub acceptance_radius: Real,
    /// Transit speed, m/s. Default: 0.5.
    pub speed: Real,
    /// Like MOOS's slip radius: a waypoint also counts as reached when the vehicle came
    /// within this distance and is now moving away from it, m. Default: none.
    pub slip_radius: Option<Real>,
    /// Within this distance of the final waypoint the speed falls linearly (to a tenth at
    /// the acceptance circle), m; 0 = no slow-down. Default: 0.
    pub slow_down_radius: Real,
}

impl Default for WaypointParams {
    fn default() -> Self {
        Self {
            acceptance_radius: 1.0,
            speed: 0.5,
            slip_radius: None,
            slow_down_radius: 0.0,
        }
    }
}

impl WaypointParams {
    /// Checks the radii and speed.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`].
    pub fn validate(&self) -> Result<(), SimError> {
        positive("waypoints.acceptance_radius", self.acceptance_radius)?;
        crate::error::finite("waypoints.speed", self.speed)?;
        if let Some(s) = self.slip_radius {
            positive("waypoints.slip_radius", s)?;
        }
        non_negative("waypoints.slow_down_radius", self.slow_down_radius)
    }
}

fn check_points(name: &str, points: &[Point], min: usize) -> Result<(), SimError> {
    if points.len() < min {
        return Err(SimError::invalid(
            name,
            format!("{} points", points.len()),
            &format!("needs at least {min}"),
        ));
    }
    for (i, p) in points.iter().enumerate() {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return Err(SimError::invalid(
                &format!("{name}[{i}]"),
                format!("({}, {})", p.x, p.y),
                "must be finite",
            ));
        }
    }
    Ok(())
}

/// Steers straight at each waypoint in turn (pure pursuit) until inside its circle of
/// acceptance, then finishes.
#[derive(Clone, Debug, PartialEq)]
pub struct WaypointGuidance {
    waypoints: Vec<Point>,
    params: WaypointParams,
    next: usize,
    closest: Real,
}

impl WaypointGuidance {
    /// Guidance through `waypoints` in order.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for no waypoints, a non-finite waypoint or bad
    /// parameters.
    pub fn new(waypoints: Vec<Point>, params: WaypointParams) -> Result<Self, SimError> {
        check_points("waypoints", &waypoints, 1)?;
        params.validate()?;
        Ok(Self {
            waypoints,
            params,
            next: 0,
            closest: Real::INFINITY,
        })
    }

    /// Index of the waypoint being steered to (= number reached so far).
    pub fn next_index(&self) -> usize {
        self.next
    }

    /// The waypoints.
    pub fn waypoints(&self) -> &[Point] {
        &self.waypoints
    }
}

impl Guidance for WaypointGuidance {
    fn name(&self) -> &str {
        "waypoints"
    }

    fn update(&mut self, input: &GuidanceInput, events: &mut Vec<EventKind>) -> Setpoint {
        let p = input.position;
        while let Some(&wp) = self.waypoints.get(self.next) {
            let d = (wp - p).norm();
            let slipped = self
                .params
                .slip_radius
                .is_some_and(|s| self.closest <= s && d > self.closest + 1e-9);
            self.closest = self.closest.min(d);
            if d <= self.params.acceptance_radius || slipped {
                events.push(EventKind::WaypointReached {
                    index: self.next,
                    x: wp.x,
                    y: wp.y,
                });
                self.next += 1;
                self.closest = Real::INFINITY;
            } else {
                let mut speed = self.params.speed;
                let last = self.next + 1 == self.waypoints.len();
                if last && self.params.slow_down_radius > 0.0 {
                    let r = self.params.acceptance_radius;
                    let f = ((d - r) / self.params.slow_down_radius).clamp(0.0, 1.0);
                    speed *= 0.1 + 0.9 * f;
                }
                return Setpoint::HeadingSpeed {
                    yaw: heading_to(p, wp),
                    speed,
                };
            }
        }
        Setpoint::Finished
    }
}

/// Parameters of [`LineOfSight`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LosParams {
    /// Lookahead distance `Delta`, m: smaller converges faster to the line but overshoots
    /// more. Default: 2.0 (about twice the TUPPS length).
    pub lookahead: Real,
    /// A segment ends when the vehicle is within this distance of its end point, or this
    /// close to passing it along the track, m. Default: 1.0.
    pub acceptance_radius: Real,
    /// Speed along the track, m/s. Default: 0.5.
    pub speed: Real,
    /// Integral gain `sigma` of integral LOS (0 = plain LOS), which removes the steady
    /// cross-track offset a side current causes. Default: 0.
    pub integral_gain: Real,
    /// If the vehicle starts farther than `acceptance_radius` from the first point, first
    /// track a segment from the start position to it. Default: true.
    pub lead_to_start: bool,
}

impl Default for LosParams {
    fn default() -> Self {
        Self {
            lookahead: 2.0,
            acceptance_radius: 1.0,
            speed: 0.5,
            integral_gain: 0.0,
            lead_to_start: true,
        }
    }
}

impl LosParams {
    /// Checks every field.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`].
    pub fn validate(&self) -> Result<(), SimError> {
        positive("los.lookahead", self.lookahead)?;
        positive("los.acceptance_radius", self.acceptance_radius)?;
        crate::error::finite("los.speed", self.speed)?;
        non_negative("los.integral_gain", self.integral_gain)
    }
}

/// Lookahead-based line-of-sight track following along a polyline (Fossen 2021, section
/// 12.4.2), with the integral extension of Borhaug, Pavlov and Pettersen (2008, "Integral
/// LOS control for path following of underactuated marine surface vessels in the presence
/// of constant ocean currents"):
///
/// `yaw_d = alpha - atan((e + sigma y_int) / Delta)`, `dy_int/dt = Delta e / ((e + sigma
/// y_int)^2 + Delta^2)`, with `alpha` the segment direction and `e` the cross-track error
/// (positive to the left of the track).
#[derive(Clone, Debug, PartialEq)]
pub struct LineOfSight {
    path: Vec<Point>,
    params: LosParams,
    /// Start of the current segment (the path point, or the launch position when leading to
    /// the start).
    from: Option<Point>,
    /// Index in `path` of the current segment's end point.
    to: usize,
    integral: Real,
    last_t: Option<Real>,
    cross_track: Real,
}

impl LineOfSight {
    /// Track following along `path` (at least two points).
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for fewer than two points, a non-finite point or bad
    /// parameters.
    pub fn new(path: Vec<Point>, params: LosParams) -> Result<Self, SimError> {
        check_points("los.path", &path, 2)?;
        params.validate()?;
        Ok(Self {
            path,
            params,
            from: None,
            to: 0,
            integral: 0.0,
            last_t: None,
            cross_track: 0.0,
        })
    }

    /// The signed cross-track error at the last update, m (positive = left of the track).
    pub fn cross_track_error(&self) -> Real {
        self.cross_track
    }

    /// Index in the path of the point being tracked towards.
    pub fn target_index(&self) -> usize {
        self.to
    }

    /// The path.
    pub fn path(&self) -> &[Point] {
        &self.path
    }
}

/// Signed distance of `p` from the line through `a` along unit `t` (positive to the left)
/// and distance along it.
fn track_coordinates(a: Point, t: Vector, p: Point) -> (Real, Real) {
    let d = p - a;
    (t.x * d.y - t.y * d.x, t.dot(&d))
}

impl Guidance for LineOfSight {
    fn name(&self) -> &str {
        "line_of_sight"
    }

    fn update(&mut self, input: &GuidanceInput, events: &mut Vec<EventKind>) -> Setpoint {
        let p = input.position;
        let r = self.params.acceptance_radius;
        if self.from.is_none() {
            if self.params.lead_to_start && (self.path[0] - p).norm() > r {
                self.from = Some(p);
                self.to = 0;
            } else {
                events.push(EventKind::WaypointReached {
                    index: 0,
                    x: self.path[0].x,
                    y: self.path[0].y,
                });
                self.from = Some(self.path[0]);
                self.to = 1;
            }
        }
        let dt = self.last_t.map_or(0.0, |t0| (input.t - t0).max(0.0));
        self.last_t = Some(input.t);
        loop {
            let Some(&b) = self.path.get(self.to) else {
                return Setpoint::Finished;
            };
            let a = self.from.unwrap_or(b);
            let seg = b - a;
            let len = seg.norm();
            let done = if len <= Real::EPSILON {
                true
            } else {
                let (_, along) = track_coordinates(a, seg / len, p);
                (b - p).norm() <= r || along >= len - r
            };
            if !done {
                break;
            }
            events.push(EventKind::WaypointReached {
                index: self.to,
                x: b.x,
                y: b.y,
            });
            self.from = Some(b);
            self.to += 1;
            self.integral = 0.0;
        }
        let b = self.path[self.to];
        let a = self.from.unwrap_or(b);
        let seg = b - a;
        let t = seg / seg.norm();
        let alpha = t.y.atan2(t.x);
        let (e, _) = track_coordinates(a, t, p);
        self.cross_track = e;
        let delta = self.params.lookahead;
        let sigma = self.params.integral_gain;
        if sigma > 0.0 {
            let ei = e + sigma * self.integral;
            self.integral += dt * delta * e / (ei * ei + delta * delta);
        }
        let yaw = wrap_angle(alpha - ((e + sigma * self.integral) / delta).atan());
        Setpoint::HeadingSpeed {
            yaw,
            speed: self.params.speed,
        }
    }
}

/// Parameters of [`StationKeeping`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StationKeepingParams {
    /// Outside this distance from the station the vehicle drives back; inside half of it
    /// the thrusters stop (hysteresis), m. Default: 1.0.
    pub radius: Real,
    /// Highest speed when returning, m/s. Default: 0.5.
    pub max_speed: Real,
    /// Return speed per metre of distance, 1/s. Default: 0.5.
    pub gain: Real,
    /// Finish after this long (s) since the station was first reached; `None` = hold until
    /// the run ends. Default: none.
    pub hold_time: Option<Real>,
}

impl Default for StationKeepingParams {
    fn default() -> Self {
        Self {
            radius: 1.0,
            max_speed: 0.5,
            gain: 0.5,
            hold_time: None,
        }
    }
}

/// Holds position on a station: drives back when drifted outside `radius`, drifts when
/// inside half of it (the ASV's "station keep / recover AUV" task of case study VI).
#[derive(Clone, Debug, PartialEq)]
pub struct StationKeeping {
    station: Point,
    params: StationKeepingParams,
    holding: bool,
    reached_at: Option<Real>,
}

impl StationKeeping {
    /// Station keeping on `station`.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-finite station or bad parameters.
    pub fn new(station: Point, params: StationKeepingParams) -> Result<Self, SimError> {
        check_points("station", &[station], 1)?;
        positive("station_keeping.radius", params.radius)?;
        positive("station_keeping.max_speed", params.max_speed)?;
        positive("station_keeping.gain", params.gain)?;
        if let Some(h) = params.hold_time {
            non_negative("station_keeping.hold_time", h)?;
        }
        Ok(Self {
            station,
            params,
            holding: false,
            reached_at: None,
        })
    }

    /// The station.
    pub fn station(&self) -> Point {
        self.station
    }
}

impl Guidance for StationKeeping {
    fn name(&self) -> &str {
        "station_keeping"
    }

    fn update(&mut self, input: &GuidanceInput, events: &mut Vec<EventKind>) -> Setpoint {
        let d = (self.station - input.position).norm();
        let r = self.params.radius;
        if self.reached_at.is_none() && d <= r {
            self.reached_at = Some(input.t);
            events.push(EventKind::WaypointReached {
                index: 0,
                x: self.station.x,
                y: self.station.y,
            });
        }
        if let (Some(t0), Some(h)) = (self.reached_at, self.params.hold_time)
            && input.t - t0 >= h
        {
            return Setpoint::Finished;
        }
        if self.holding && d > r {
            self.holding = false;
        } else if !self.holding && d <= 0.5 * r {
            self.holding = true;
        }
        if self.holding {
            Setpoint::Idle
        } else {
            Setpoint::HeadingSpeed {
                yaw: heading_to(input.position, self.station),
                speed: (self.params.gain * d).min(self.params.max_speed),
            }
        }
    }
}

/// Runs guidances one after another: when one finishes, the next starts (transit, survey,
/// transit home...). Finishes after the last.
pub struct GuidanceSequence {
    parts: Vec<Box<dyn Guidance>>,
    current: usize,
}

impl std::fmt::Debug for GuidanceSequence {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GuidanceSequence")
            .field(
                "parts",
                &self
                    .parts
                    .iter()
                    .map(|g| g.name().to_string())
                    .collect::<Vec<_>>(),
            )
            .field("current", &self.current)
            .finish()
    }
}

impl GuidanceSequence {
    /// A sequence of `parts`.
    pub fn new(parts: Vec<Box<dyn Guidance>>) -> Self {
        Self { parts, current: 0 }
    }

    /// Index of the running part.
    pub fn current_index(&self) -> usize {
        self.current
    }
}

impl Guidance for GuidanceSequence {
    fn name(&self) -> &str {
        self.parts
            .get(self.current)
            .map_or("sequence", |g| g.name())
    }

    fn update(&mut self, input: &GuidanceInput, events: &mut Vec<EventKind>) -> Setpoint {
        while let Some(g) = self.parts.get_mut(self.current) {
            match g.update(input, events) {
                Setpoint::Finished => self.current += 1,
                s => return s,
            }
        }
        Setpoint::Finished
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(x: Real, y: Real, t: Real) -> GuidanceInput {
        GuidanceInput::new(t, Point::new(x, y), 0.0, 0.5)
    }

    #[test]
    fn waypoints_advance_inside_the_circle() {
        let mut g = WaypointGuidance::new(
            vec![Point::new(10.0, 0.0), Point::new(10.0, 10.0)],
            WaypointParams::default(),
        )
        .unwrap();
        let mut ev = vec![];
        match g.update(&at(0.0, 0.0, 0.0), &mut ev) {
            Setpoint::HeadingSpeed { yaw, speed } => {
                assert!(yaw.abs() < 1e-12 && speed == 0.5);
            }
            s => panic!("{s:?}"),
        }
        match g.update(&at(9.5, 0.0, 1.0), &mut ev) {
            Setpoint::HeadingSpeed { yaw, .. } => {
                assert!((yaw - std::f64::consts::FRAC_PI_2).abs() < 0.06)
            }
            s => panic!("{s:?}"),
        }
        assert_eq!(ev.len(), 1);
        assert_eq!(g.update(&at(10.0, 9.2, 2.0), &mut ev), Setpoint::Finished);
        assert_eq!(ev.len(), 2);
    }

    #[test]
    fn los_steers_back_to_the_line() {
        let mut g = LineOfSight::new(
            vec![Point::new(0.0, 0.0), Point::new(100.0, 0.0)],
            LosParams {
                lead_to_start: false,
                ..LosParams::default()
            },
        )
        .unwrap();
        let mut ev = vec![];
        // 2 m left of the track with a 2 m lookahead: steer 45 degrees to the right.
        match g.update(&at(10.0, 2.0, 0.0), &mut ev) {
            Setpoint::HeadingSpeed { yaw, .. } => {
                assert!((yaw + std::f64::consts::FRAC_PI_4).abs() < 1e-12)
            }
            s => panic!("{s:?}"),
        }
        assert!((g.cross_track_error() - 2.0).abs() < 1e-12);
        assert_eq!(g.update(&at(99.5, 0.0, 1.0), &mut ev), Setpoint::Finished);
        assert_eq!(ev.len(), 2);
    }

    #[test]
    fn station_keeping_hysteresis() {
        let mut g = StationKeeping::new(Point::origin(), StationKeepingParams::default()).unwrap();
        let mut ev = vec![];
        assert!(matches!(
            g.update(&at(3.0, 0.0, 0.0), &mut ev),
            Setpoint::HeadingSpeed { .. }
        ));
        // Inside the radius but not yet inside half of it: keep driving.
        assert!(matches!(
            g.update(&at(0.8, 0.0, 1.0), &mut ev),
            Setpoint::HeadingSpeed { .. }
        ));
        assert_eq!(g.update(&at(0.4, 0.0, 2.0), &mut ev), Setpoint::Idle);
        assert_eq!(g.update(&at(0.9, 0.0, 3.0), &mut ev), Setpoint::Idle);
        assert!(matches!(
            g.update(&at(1.1, 0.0, 4.0), &mut ev),
            Setpoint::HeadingSpeed { .. }
        ));
    }
}
