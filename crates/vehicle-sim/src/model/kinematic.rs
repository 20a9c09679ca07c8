//! The kinematic model in the manner of MOOS-IvP's uSimMarine.

use super::{ThrustCommand, VehicleState};
use crate::error::{SimError, in_range, non_negative, positive};
use grid::{Real, Vector, wrap_angle};
use serde::{Deserialize, Serialize};

/// Parameters of the kinematic model in the manner of MOOS-IvP's uSimMarine (Benjamin et al.,
/// *uSimMarine* documentation, MOOS-IvP release 24.8). The default is uSimMarine's own
/// default configuration.
///
/// The speed through the water jumps to the thrust map's value for the mean thrust, reduced
/// in turns by `turn_speed_loss`, within the acceleration and deceleration limits. In
/// differential mode (what [`VehicleModel::step`](crate::VehicleModel::step) uses) the turn rate is
/// `differential_turn_rate_deg x (port - starboard) / 2` for commands in [-1, 1];
/// [`KinematicModel::step_rudder`] reproduces the rudder mode used with pMarinePID.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KinematicParams {
    /// `[thrust percent, speed m/s]` pairs for forward thrust, thrust in (0, 100] increasing, speed
    /// non-decreasing; `(0, 0)` is implied (and may be written first). Default: `[[100, 5]]`
    /// (uSimMarine's thrust factor 20).
    pub thrust_map: Vec<[Real; 2]>,
    /// `[thrust percent, speed m/s]` pairs for reverse thrust, thrust in [-100, 0), speed <= 0.
    /// Empty: reverse thrust gives `-speed(|thrust|)` if `thrust_reflect`, else 0. Default:
    /// empty.
    pub reverse_map: Vec<[Real; 2]>,
    /// Mirror the forward map for reverse thrust when `reverse_map` is empty. Default: false.
    pub thrust_reflect: bool,
    /// Acceleration limit, m/s^2 (0 = none). Default: 0.
    pub max_acceleration: Real,
    /// Deceleration limit, m/s^2 (0 = none). Default: 0.5.
    pub max_deceleration: Real,
    /// Rudder-mode turn rate, percent (0-100): degrees per second at full rudder and thrust
    /// 50 %. Default: 70.
    pub turn_rate: Real,
    /// Fraction of speed lost at full rudder (or full differential), 0-1. Default: 0.85.
    pub turn_speed_loss: Real,
    /// Differential-mode yaw rate at full differential thrust, deg/s. Default: 36.
    pub differential_turn_rate_deg: Real,
    /// Rudder mode only: if set, the turn rate is also scaled by `speed / reference` (m/s).
    /// Fitting the bundled uSimMarineV22 log gives 5 m/s, the top of its thrust map; unset
    /// reproduces the older documented formula. Default: unset.
    pub turn_speed_reference: Option<Real>,
}

impl Default for KinematicParams {
    fn default() -> Self {
        Self {
            thrust_map: vec![[100.0, 5.0]],
            reverse_map: Vec::new(),
            thrust_reflect: false,
            max_acceleration: 0.0,
            max_deceleration: 0.5,
            turn_rate: 70.0,
            turn_speed_loss: 0.85,
            differential_turn_rate_deg: 36.0,
            turn_speed_reference: None,
        }
    }
}

impl KinematicParams {
    /// The uSimMarineV22 settings of the bundled MOOS-IvP transit run
    /// (`/shared/data/moos/SOURCE.md`): thrust map 20:1 ... 100:5, turn rate 95, speed loss
    /// 0.4, deceleration 0.5 m/s^2, and the fitted turn-speed reference of 5 m/s.
    pub fn moos_transit() -> Self {
        Self {
            thrust_map: vec![
                [20.0, 1.0],
                [40.0, 2.0],
                [60.0, 3.0],
                [80.0, 4.0],
                [100.0, 5.0],
            ],
            turn_rate: 95.0,
            turn_speed_loss: 0.4,
            turn_speed_reference: Some(5.0),
            ..Self::default()
        }
    }

    /// TUPPS in kinematic form: 1 m/s at full thrust, 0.58 m/s full astern, 1 m/s^2
    /// acceleration (the dynamic model's 1 s surge time constant), uSimMarine's 0.5 m/s^2
    /// deceleration and 0.85 turn speed loss, 35 deg/s at full differential thrust.
    pub fn tupps() -> Self {
        Self {
            thrust_map: vec![[100.0, 1.0]],
            reverse_map: vec![[-100.0, -0.58]],
            max_acceleration: 1.0,
            differential_turn_rate_deg: 35.0,
            ..Self::default()
        }
    }

    /// Checks the maps and limits.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), SimError> {
        if self.thrust_map.is_empty() {
            return Err(SimError::invalid(
                "kinematic.thrust_map",
                "[]",
                "needs at least one [thrust, speed] pair",
            ));
        }
        let mut prev = [0.0, 0.0];
        for (i, &[t, s]) in self.thrust_map.iter().enumerate() {
            if i == 0 && t == 0.0 && s == 0.0 {
                // An explicit 0:0 entry, as MOOS configurations often write it.
                continue;
            }
            if !(t.is_finite() && s.is_finite() && t > prev[0] && t <= 100.0 && s >= prev[1]) {
                return Err(SimError::invalid(
                    &format!("kinematic.thrust_map[{i}]"),
                    format!("[{t}, {s}]"),
                    "thrust must increase within (0, 100] and speed must not decrease",
                ));
            }
            prev = [t, s];
        }
        let mut prev = [0.0, 0.0];
        for (i, &[t, s]) in self.reverse_map.iter().enumerate() {
            if !(t.is_finite() && s.is_finite() && t < prev[0] && t >= -100.0 && s <= prev[1]) {
                return Err(SimError::invalid(
                    &format!("kinematic.reverse_map[{i}]"),
                    format!("[{t}, {s}]"),
                    "thrust must decrease within [-100, 0) and speed must not increase",
                ));
            }
            prev = [t, s];
        }
        non_negative("kinematic.max_acceleration", self.max_acceleration)?;
        non_negative("kinematic.max_deceleration", self.max_deceleration)?;
        in_range("kinematic.turn_rate", self.turn_rate, 0.0, 100.0)?;
        in_range("kinematic.turn_speed_loss", self.turn_speed_loss, 0.0, 1.0)?;
        positive(
            "kinematic.differential_turn_rate_deg",
            self.differential_turn_rate_deg,
        )?;
        if let Some(v) = self.turn_speed_reference {
            positive("kinematic.turn_speed_reference", v)?;
        }
        Ok(())
    }
}

/// The validated kinematic model.
#[derive(Clone, Debug, PartialEq)]
pub struct KinematicModel {
    p: KinematicParams,
    /// Forward map with (0, 0) prepended.
    forward: Vec<[Real; 2]>,
    /// Reverse map (thrust decreasing from 0) with (0, 0) prepended, or empty.
    reverse: Vec<[Real; 2]>,
}

/// Linear interpolation in a map whose first column increases in magnitude from 0.
fn interpolate(map: &[[Real; 2]], t: Real) -> Real {
    let ta = t.abs();
    for w in map.windows(2) {
        let (a, b) = (w[0], w[1]);
        if ta <= b[0].abs() {
            let f = (ta - a[0].abs()) / (b[0].abs() - a[0].abs());
            return a[1] + f * (b[1] - a[1]);
        }
    }
    map.last().map_or(0.0, |p| p[1])
}

impl KinematicModel {
    /// Validates `params`.
    ///
    /// # Errors
    /// As [`KinematicParams::validate`].
    pub fn new(params: KinematicParams) -> Result<Self, SimError> {
        params.validate()?;
        let mut forward = vec![[0.0, 0.0]];
        forward.extend(
            params
                .thrust_map
                .iter()
                .copied()
                .filter(|p| *p != [0.0, 0.0]),
        );
        let reverse = if !params.reverse_map.is_empty() {
            let mut r = vec![[0.0, 0.0]];
            r.extend(params.reverse_map.iter().copied());
            r
        } else if params.thrust_reflect {
            forward.iter().map(|&[t, s]| [-t, -s]).collect()
        } else {
            Vec::new()
        };
        Ok(Self {
            p: params,
            forward,
            reverse,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &KinematicParams {
        &self.p
    }

    /// Speed (m/s) the thrust map gives for `thrust` percent in [-100, 100].
    pub fn map_speed(&self, thrust: Real) -> Real {
        let t = thrust.clamp(-100.0, 100.0);
        if t >= 0.0 {
            interpolate(&self.forward, t)
        } else if self.reverse.is_empty() {
            0.0
        } else {
            interpolate(&self.reverse, t)
        }
    }

    /// Thrust percent that gives `speed` in a straight line (the inverse map), in
    /// [-100, 100].
    pub fn thrust_for_speed_pct(&self, speed: Real) -> Real {
        let map = if speed >= 0.0 {
            &self.forward
        } else if self.reverse.is_empty() {
            return 0.0;
        } else {
            &self.reverse
        };
        let target = speed.abs();
        for w in map.windows(2) {
            let (a, b) = (w[0], w[1]);
            if target <= b[1].abs() && b[1].abs() > a[1].abs() {
                let f = (target - a[1].abs()) / (b[1].abs() - a[1].abs());
                return a[0] + f * (b[0] - a[0]);
            }
        }
        map.last().map_or(0.0, |p| p[0])
    }

    /// Speed update shared by both modes: map, turn loss, acceleration limits.
    fn next_speed(&self, prev: Real, thrust: Real, rudder: Real, dt: Real) -> Real {
        let loss = (rudder.abs().min(100.0) / 100.0) * self.p.turn_speed_loss;
        let mut next = self.map_speed(thrust) * (1.0 - loss);
        if next > prev && self.p.max_acceleration > 0.0 {
            next = next.min(prev + self.p.max_acceleration * dt);
        }
        if next < prev && self.p.max_deceleration > 0.0 {
            next = next.max(prev - self.p.max_deceleration * dt);
        }
        next
    }

    /// Position update as uSimMarine: mean of the old and new speed along the circular mean
    /// of the old and new heading, plus drift.
    fn propagate(st: &mut VehicleState, prev_speed: Real, prev_yaw: Real, c: Vector, dt: Real) {
        // The circular mean's direction is the normalised sum of the two unit vectors.
        let (s0, c0) = prev_yaw.sin_cos();
        let (s1, c1) = st.yaw.sin_cos();
        let (sx, cx) = (s0 + s1, c0 + c1);
        let norm = sx.hypot(cx);
        let (s, co) = if norm > 1e-12 {
            (sx / norm, cx / norm)
        } else {
            (s1, c1)
        };
        let speed = 0.5 * (prev_speed + st.surge);
        st.x += (speed * co + c.x) * dt;
        st.y += (speed * s + c.y) * dt;
    }

    pub(super) fn step_differential(
        &self,
        st: &mut VehicleState,
        cmd: ThrustCommand,
        c: Vector,
        dt: Real,
    ) {
        let (l, r) = (cmd.port * 100.0, cmd.starboard * 100.0);
        let (prev_speed, prev_yaw) = (st.surge, st.yaw);
        st.surge = self.next_speed(prev_speed, 0.5 * (l + r), 0.5 * (l - r), dt);
        // More port thrust turns to starboard: compass heading up, yaw down.
        let rate = -(self.p.differential_turn_rate_deg * (l - r) / 200.0).to_radians();
        st.yaw_rate = rate;
        st.yaw = wrap_angle(prev_yaw + rate * dt);
        st.sway = 0.0;
        st.thrust_port = cmd.port;
        st.thrust_starboard = cmd.starboard;
        Self::propagate(st, prev_speed, prev_yaw, c, dt);
    }

    /// One step in rudder mode, as uSimMarine with pMarinePID: `thrust` percent in
    /// [-100, 100], `rudder` percent in [-100, 100] (positive turns to starboard, i.e.
    /// clockwise, as MOOS's DESIRED_RUDDER). Non-finite inputs are errors.
    ///
    /// # Errors
    /// [`SimError::NonFiniteCommand`] for NaN inputs, [`SimError::InvalidParameter`] for a
    /// bad `dt`.
    pub fn step_rudder(
        &self,
        st: &mut VehicleState,
        thrust: Real,
        rudder: Real,
        current: Vector,
        dt: Real,
    ) -> Result<(), SimError> {
        positive("dt", dt)?;
        if thrust.is_nan() || rudder.is_nan() {
            return Err(SimError::NonFiniteCommand {
                port: thrust,
                starboard: rudder,
            });
        }
        let (thrust, rudder) = (thrust.clamp(-100.0, 100.0), rudder.clamp(-100.0, 100.0));
        let (prev_speed, prev_yaw) = (st.surge, st.yaw);
        st.surge = self.next_speed(prev_speed, thrust, rudder, dt);
        let rudder = if st.surge == 0.0 { 0.0 } else { rudder };
        let mut deg_per_s = rudder * (self.p.turn_rate / 100.0) * (1.0 + (thrust - 50.0) / 50.0);
        if let Some(v) = self.p.turn_speed_reference {
            deg_per_s *= st.surge / v;
        }
        let rate = -deg_per_s.to_radians();
        st.yaw_rate = rate;
        st.yaw = wrap_angle(prev_yaw + rate * dt);
        st.sway = 0.0;
        Self::propagate(st, prev_speed, prev_yaw, current, dt);
        st.check()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinematic_map_and_inverse() {
        let m = KinematicModel::new(KinematicParams::moos_transit()).unwrap();
        assert_eq!(m.map_speed(40.0), 2.0);
        assert_eq!(m.map_speed(10.0), 0.5);
        assert_eq!(m.map_speed(-50.0), 0.0);
        assert!((m.thrust_for_speed_pct(2.5) - 50.0).abs() < 1e-12);
        let bad = KinematicParams {
            thrust_map: vec![[50.0, 2.0], [40.0, 3.0]],
            ..KinematicParams::default()
        };
        assert!(KinematicModel::new(bad).is_err());
    }
}
