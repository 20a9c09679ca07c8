//! Performance figures (top speed, time constants, yaw rate) and the dynamic coefficients
//! derived from them.

use super::DynamicParams;
use crate::error::{SimError, in_range, non_negative, positive};
use grid::Real;
use serde::{Deserialize, Serialize};

/// Performance figures from which [`DynamicParams::from_performance`] derives a consistent set of
/// coefficients. The default is the TUPPS tank vehicle (see
/// [`VehicleConfig::tupps`](crate::VehicleConfig::tupps)).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PerformanceSpec {
    /// Mass including surge added mass, kg. Default: 16.5 (15 kg + 10 % added mass).
    pub mass: Real,
    /// Steady speed with both thrusters at full forward, m/s. Default: 1.0.
    pub top_speed: Real,
    /// Surge time constant at top speed (linearised), s. Default: 1.0.
    pub surge_time_constant: Real,
    /// Steady yaw rate at full differential thrust (port -1, starboard +1), rad/s.
    /// Default: 35 deg/s.
    pub max_yaw_rate: Real,
    /// Yaw time constant at `max_yaw_rate` (linearised), s. Default: 0.5.
    pub yaw_time_constant: Real,
    /// Reverse / forward thrust ratio. Default: 0.58.
    pub reverse_ratio: Real,
    /// Thruster lag, s. Default: 0.08.
    pub thruster_time_constant: Real,
    /// Thruster arm, m. Default: 0.22.
    pub thruster_arm: Real,
    /// Share of the drag at top speed (and at `max_yaw_rate`) that is linear, 0 to 1; the
    /// rest is quadratic. Default: 0.3.
    pub linear_drag_fraction: Real,
    /// Sway mass / surge mass. Default: 2.3 (sway added mass 1.5 x rigid mass, as Fossen's
    /// Otter).
    pub sway_mass_ratio: Real,
    /// Sway drag / surge drag, both coefficients. Default: 5.
    pub sway_drag_ratio: Real,
}

impl Default for PerformanceSpec {
    fn default() -> Self {
        Self {
            mass: 16.5,
            top_speed: 1.0,
            surge_time_constant: 1.0,
            max_yaw_rate: 35.0_f64.to_radians(),
            yaw_time_constant: 0.5,
            reverse_ratio: 0.58,
            thruster_time_constant: 0.08,
            thruster_arm: 0.22,
            linear_drag_fraction: 0.3,
            sway_mass_ratio: 2.3,
            sway_drag_ratio: 5.0,
        }
    }
}

impl DynamicParams {
    /// Coefficients matching the performance figures exactly: with drag `D(u) = Xu u + Xuu
    /// u^2` and linear share `a` at top speed `U`, full thrust balances drag, `2 F = D(U)`,
    /// and the linearised time constant is `m / D'(U)`, which gives `D(U) = m U / (tau (2 -
    /// a))`. The yaw axis is derived the same way from the moment `arm F (1 + reverse_ratio)`
    /// at full differential thrust.
    ///
    /// ```
    /// use vehicle_sim::{DynamicParams, PerformanceSpec};
    /// let p = DynamicParams::from_performance(&PerformanceSpec::default())?;
    /// // Full thrust balances drag at the top speed of 1 m/s.
    /// let drag = p.surge_drag_linear + p.surge_drag_quadratic;
    /// assert!((2.0 * p.max_thrust - drag).abs() < 1e-12);
    /// # Ok::<(), vehicle_sim::SimError>(())
    /// ```
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] for a non-positive figure or a fraction outside [0, 1].
    pub fn from_performance(s: &PerformanceSpec) -> Result<Self, SimError> {
        positive("performance.mass", s.mass)?;
        positive("performance.top_speed", s.top_speed)?;
        positive("performance.surge_time_constant", s.surge_time_constant)?;
        positive("performance.max_yaw_rate", s.max_yaw_rate)?;
        positive("performance.yaw_time_constant", s.yaw_time_constant)?;
        in_range("performance.reverse_ratio", s.reverse_ratio, 0.0, 2.0)?;
        non_negative(
            "performance.thruster_time_constant",
            s.thruster_time_constant,
        )?;
        positive("performance.thruster_arm", s.thruster_arm)?;
        in_range(
            "performance.linear_drag_fraction",
            s.linear_drag_fraction,
            0.0,
            1.0,
        )?;
        positive("performance.sway_mass_ratio", s.sway_mass_ratio)?;
        positive("performance.sway_drag_ratio", s.sway_drag_ratio)?;
        let a = s.linear_drag_fraction;
        let u = s.top_speed;
        let drag = s.mass * u / (s.surge_time_constant * (2.0 - a));
        let thrust = drag / 2.0;
        let moment = s.thruster_arm * thrust * (1.0 + s.reverse_ratio);
        let r = s.max_yaw_rate;
        let p = Self {
            mass: s.mass,
            sway_mass: s.sway_mass_ratio * s.mass,
            yaw_inertia: s.yaw_time_constant * moment * (2.0 - a) / r,
            surge_drag_linear: a * drag / u,
            surge_drag_quadratic: (1.0 - a) * drag / (u * u),
            sway_drag_linear: s.sway_drag_ratio * a * drag / u,
            sway_drag_quadratic: s.sway_drag_ratio * (1.0 - a) * drag / (u * u),
            yaw_drag_linear: a * moment / r,
            yaw_drag_quadratic: (1.0 - a) * moment / (r * r),
            max_thrust: thrust,
            reverse_ratio: s.reverse_ratio,
            thruster_time_constant: s.thruster_time_constant,
            thruster_arm: s.thruster_arm,
            sway: false,
        };
        p.validate()?;
        Ok(p)
    }
}

// The default coefficients are derived from the default figures, so the impl lives here.
impl Default for DynamicParams {
    fn default() -> Self {
        DynamicParams::from_performance(&PerformanceSpec::default())
            .expect("cannot fail: the default performance spec is valid")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::DynamicModel;

    #[test]
    fn performance_figures_are_reproduced() {
        let spec = PerformanceSpec::default();
        let m = DynamicModel::new(DynamicParams::from_performance(&spec).unwrap()).unwrap();
        assert!((m.top_speed() - spec.top_speed).abs() < 1e-12);
        let (_, r) = m.steady_state(-1.0, 1.0);
        assert!((r - spec.max_yaw_rate).abs() < 1e-12);
        // Linearised surge time constant at top speed.
        let p = m.params();
        let tau = p.mass / (p.surge_drag_linear + 2.0 * p.surge_drag_quadratic * spec.top_speed);
        assert!((tau - spec.surge_time_constant).abs() < 1e-12);
        assert!((m.thrust_for_speed(spec.top_speed) - 1.0).abs() < 1e-12);
    }
}
