//! Control: heading (bang-bang, as TUPPS flew, or PID), speed (PID with model feedforward),
//! and the allocation of (surge, yaw) demands to the two thrusters.

use crate::error::{SimError, in_range, non_negative};
use crate::guidance::{GuidanceInput, Setpoint};
use crate::model::{ThrustCommand, VehicleModel};
use grid::{Real, wrap_angle};
use serde::{Deserialize, Serialize};

/// PID gains and limits.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PidParams {
    /// Proportional gain (output per unit error). Default: 1.
    pub kp: Real,
    /// Integral gain (output per unit error per second). Default: 0.
    pub ki: Real,
    /// Derivative gain (output per unit error rate). Default: 0.
    pub kd: Real,
    /// Bound on the integral term's contribution to the output. Default: 0.3.
    pub integral_limit: Real,
    /// Bound on the output. Default: 1.
    pub output_limit: Real,
    /// Integrate only while `|error|` is below this (integral separation), so large
    /// transients such as a turn or the initial acceleration do not wind the integral up.
    /// Default: none (always integrate).
    pub integral_band: Option<Real>,
}

impl Default for PidParams {
    fn default() -> Self {
        Self {
            kp: 1.0,
            ki: 0.0,
            kd: 0.0,
            integral_limit: 0.3,
            output_limit: 1.0,
            integral_band: None,
        }
    }
}

impl PidParams {
    /// Checks the gains are finite and the limits not negative.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`].
    pub fn validate(&self, name: &str) -> Result<(), SimError> {
        non_negative(&format!("{name}.kp"), self.kp)?;
        non_negative(&format!("{name}.ki"), self.ki)?;
        non_negative(&format!("{name}.kd"), self.kd)?;
        non_negative(&format!("{name}.integral_limit"), self.integral_limit)?;
        non_negative(&format!("{name}.output_limit"), self.output_limit)?;
        if let Some(b) = self.integral_band {
            non_negative(&format!("{name}.integral_band"), b)?;
        }
        Ok(())
    }
}

/// A PID controller with a clamped integral that stops integrating while the output is
/// saturated in the error's direction (anti-windup), and the error rate supplied by the
/// caller (a gyro for heading, so no derivative kick on setpoint changes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pid {
    params: PidParams,
    integral: Real,
}

impl Pid {
    /// A controller with zero integral.
    pub fn new(params: PidParams) -> Self {
        Self {
            params,
            integral: 0.0,
        }
    }

    /// Output for `error`, its rate `error_rate`, over a step of `dt` seconds.
    pub fn update(&mut self, error: Real, error_rate: Real, dt: Real) -> Real {
        let p = &self.params;
        let unclamped = p.kp * error + p.ki * self.integral + p.kd * error_rate;
        // Conditional integration: no integrating further into saturation (anti-windup).
        let saturating = unclamped.abs() >= p.output_limit && error * unclamped > 0.0;
        let outside_band = p.integral_band.is_some_and(|b| error.abs() > b);
        if p.ki > 0.0 && !saturating && !outside_band {
            let limit = p.integral_limit / p.ki;
            self.integral = (self.integral + error * dt).clamp(-limit, limit);
        }
        let out = p.kp * error + p.ki * self.integral + p.kd * error_rate;
        out.clamp(-p.output_limit, p.output_limit)
    }

    /// Clears the integral.
    pub fn reset(&mut self) {
        self.integral = 0.0;
    }
}

/// Bang-bang heading control: full turn effort one way or the other outside a deadband,
/// none inside it. TUPPS 1.0 "output\[s\] a thrust command using bang-bang control to correct
/// the heading error" with "constant magnitude of the thrust" (dissertation 3.4.1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BangBangParams {
    /// Heading errors within this band get no correction, rad. Default: 5 degrees.
    pub deadband: Real,
    /// Yaw demand outside the band, 0-1 of the largest moment. Default: 0.5.
    pub effort: Real,
}

impl Default for BangBangParams {
    fn default() -> Self {
        Self {
            deadband: 5.0_f64.to_radians(),
            effort: 0.5,
        }
    }
}

/// Which heading controller. In TOML: `{ kind = "pid", kp = 2.0, ... }` or
/// `{ kind = "bang-bang", deadband = 0.1, effort = 0.5 }`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum HeadingControl {
    /// PID on the heading error with the measured yaw rate as damping.
    Pid(PidParams),
    /// Bang-bang with a deadband.
    BangBang(BangBangParams),
}

/// Autopilot configuration. The default suits the TUPPS tank vehicle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AutopilotParams {
    /// Heading controller. Default: PID, kp 1.5, ki 0.05, kd 1.0 (per rad and rad/s), integrating within 10
    /// degrees.
    pub heading: HeadingControl,
    /// Speed controller on the speed error (m/s), added to the feedforward. Default: kp 0.5,
    /// ki 0.1, integral limit 0.1, integrating within 0.1 m/s.
    pub speed: PidParams,
    /// Add the model's steady thrust for the desired speed. Default: true.
    pub feedforward: bool,
    /// Scale the desired speed by `max(0, cos(heading error))`, so the vehicle slows to turn
    /// and does not drive away while pointing the wrong way. Default: true.
    pub slow_in_turns: bool,
}

impl Default for AutopilotParams {
    fn default() -> Self {
        Self {
            heading: HeadingControl::Pid(PidParams {
                kp: 1.5,
                ki: 0.05,
                kd: 1.0,
                integral_limit: 0.2,
                output_limit: 1.0,
                integral_band: Some(10.0_f64.to_radians()),
            }),
            speed: PidParams {
                kp: 0.5,
                ki: 0.1,
                kd: 0.0,
                integral_limit: 0.1,
                output_limit: 1.0,
                integral_band: Some(0.1),
            },
            feedforward: true,
            slow_in_turns: true,
        }
    }
}

impl AutopilotParams {
    /// Checks the gains.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`].
    pub fn validate(&self) -> Result<(), SimError> {
        match self.heading {
            HeadingControl::Pid(p) => p.validate("autopilot.heading")?,
            HeadingControl::BangBang(b) => {
                non_negative("autopilot.heading.deadband", b.deadband)?;
                in_range("autopilot.heading.effort", b.effort, 0.0, 1.0)?;
            }
        }
        self.speed.validate("autopilot.speed")
    }
}

/// Thrust allocation: normalised surge demand `surge` (common-mode thrust, [-1, 1]) and yaw
/// demand `yaw` (fraction of the largest yaw moment, [-1, 1], positive = counter-clockwise)
/// to the two thrusters, for reverse/forward ratio `reverse_ratio`.
///
/// Forces are allocated exactly (`Fp + Fs = X`, `arm (Fs - Fp) = N`) and turned into
/// commands through the asymmetric thrust curve. When a thruster would saturate, the yaw
/// moment is kept and the surge force reduced: steering has priority.
///
/// ```
/// use vehicle_sim::allocate;
/// let c = allocate(0.5, 0.0, 0.58);
/// assert_eq!((c.port, c.starboard), (0.5, 0.5));
/// // Full yaw: full forward on starboard, full reverse on port.
/// let c = allocate(0.0, 1.0, 0.58);
/// assert!((c.port + 1.0).abs() < 1e-12 && (c.starboard - 1.0).abs() < 1e-12);
/// ```
pub fn allocate(surge: Real, yaw: Real, reverse_ratio: Real) -> ThrustCommand {
    let rho = reverse_ratio.max(1e-9);
    let surge = if surge.is_nan() {
        0.0
    } else {
        surge.clamp(-1.0, 1.0)
    };
    let yaw = if yaw.is_nan() {
        0.0
    } else {
        yaw.clamp(-1.0, 1.0)
    };
    // Forces per unit forward thrust F.
    let x = if surge >= 0.0 {
        2.0 * surge
    } else {
        2.0 * rho * surge
    };
    // Half the differential force: N / (2 arm F).
    let n = yaw * (1.0 + rho) / 2.0;
    // Each thruster force must lie in [-rho, 1]: x/2 in [-rho + |n|, 1 - |n|].
    let lo = -rho + n.abs();
    let hi = 1.0 - n.abs();
    let half = if lo <= hi {
        (x / 2.0).clamp(lo, hi)
    } else {
        (lo + hi) / 2.0
    };
    let cmd = |f: Real| {
        if f >= 0.0 {
            f.min(1.0)
        } else {
            (f / rho).max(-1.0)
        }
    };
    ThrustCommand::new(cmd(half - n), cmd(half + n))
}

/// Heading and speed autopilot: a [`Setpoint`] and the measured state in, thrusts out.
///
/// Demands are normalised so gains carry over between vehicles: the surge demand is a
/// common-mode thrust in [-1, 1] and the yaw demand a fraction of the largest yaw moment,
/// `arm F (1 + reverse_ratio)`, in [-1, 1].
#[derive(Clone, Debug, PartialEq)]
pub struct Autopilot {
    params: AutopilotParams,
    heading_pid: Pid,
    speed_pid: Pid,
    model: VehicleModel,
}

impl Autopilot {
    /// An autopilot for `model` (used for the speed feedforward and the reverse ratio).
    ///
    /// # Errors
    /// As [`AutopilotParams::validate`].
    pub fn new(params: AutopilotParams, model: VehicleModel) -> Result<Self, SimError> {
        params.validate()?;
        let heading_pid = match params.heading {
            HeadingControl::Pid(p) => Pid::new(p),
            HeadingControl::BangBang(_) => Pid::new(PidParams::default()),
        };
        Ok(Self {
            params,
            heading_pid,
            speed_pid: Pid::new(params.speed),
            model,
        })
    }

    /// Thrusts for `setpoint` given the measured state `nav`, over a control step of `dt`.
    ///
    /// # Errors
    /// [`SimError::NonFiniteCommand`] for a NaN raw thrust setpoint.
    pub fn command(
        &mut self,
        setpoint: &Setpoint,
        nav: &GuidanceInput,
        dt: Real,
    ) -> Result<ThrustCommand, SimError> {
        match *setpoint {
            Setpoint::Idle | Setpoint::Finished => {
                self.heading_pid.reset();
                self.speed_pid.reset();
                Ok(ThrustCommand::ZERO)
            }
            Setpoint::Thrust(c) => c.saturated(),
            Setpoint::HeadingSpeed { yaw, speed } => {
                let error = wrap_angle(yaw - nav.yaw);
                let yaw_demand = match self.params.heading {
                    HeadingControl::Pid(_) => self.heading_pid.update(error, -nav.yaw_rate, dt),
                    HeadingControl::BangBang(b) => {
                        if error.abs() <= b.deadband {
                            0.0
                        } else {
                            b.effort * error.signum()
                        }
                    }
                };
                let speed = if self.params.slow_in_turns {
                    speed * error.cos().max(0.0)
                } else {
                    speed
                };
                let ff = if self.params.feedforward {
                    self.model.thrust_for_speed(speed)
                } else {
                    0.0
                };
                let surge = ff + self.speed_pid.update(speed - nav.speed, 0.0, dt);
                Ok(allocate(surge, yaw_demand, self.model.reverse_ratio()))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn allocation_respects_limits_and_keeps_yaw() {
        let rho = 0.58;
        for &(s, y) in &[(1.0, 0.5), (-1.0, 0.3), (0.2, -0.9), (1.0, 1.0), (0.0, 0.0)] {
            let c = allocate(s, y, rho);
            assert!(c.port.abs() <= 1.0 && c.starboard.abs() <= 1.0);
            let f = |t: Real| if t >= 0.0 { t } else { rho * t };
            // The yaw moment is delivered exactly.
            let n = (f(c.starboard) - f(c.port)) / (1.0 + rho);
            assert!((n - y).abs() < 1e-12, "{s} {y}: {c:?}");
        }
        // Reverse surge uses the reverse curve: -1 surge is full reverse on both.
        let c = allocate(-1.0, 0.0, rho);
        assert!((c.port + 1.0).abs() < 1e-12 && (c.starboard + 1.0).abs() < 1e-12);
    }

    #[test]
    fn pid_integral_is_clamped() {
        let mut pid = Pid::new(PidParams {
            kp: 0.0,
            ki: 1.0,
            kd: 0.0,
            integral_limit: 0.2,
            output_limit: 1.0,
            integral_band: None,
        });
        for _ in 0..100 {
            pid.update(1.0, 0.0, 0.1);
        }
        assert!((pid.update(0.0, 0.0, 0.1) - 0.2).abs() < 1e-12);
    }
}
