//! Battery: capacity, hotel load and thrust power.

use crate::error::{SimError, in_range, non_negative, positive};
use grid::Real;
use serde::{Deserialize, Serialize};

/// Battery and power-draw parameters. The default is the TUPPS tank vehicle (see
/// [`VehicleConfig::tupps`](crate::VehicleConfig::tupps)).
///
/// The electrical load is `hotel_power + thruster_power (|Tp|^k + |Ts|^k)` watts for actual
/// normalised thrusts `Tp`, `Ts` and exponent `k`. Momentum theory gives shaft power
/// proportional to thrust^1.5 for a propeller at rest (bollard pull), hence the default
/// `k = 1.5`; `k = 1` models a load linear in thrust. The simulation integrates the load with
/// the same RK4 stages as the vehicle, so a constant command gives the analytic energy.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BatteryParams {
    /// Usable capacity, Wh. Default: 120 (a 12 V, 10 Ah pack).
    pub capacity_wh: Real,
    /// Charge at launch as a fraction of capacity, 0-1. Default: 1.
    pub initial_charge: Real,
    /// Constant load of computers and sensors, W. Default: 20.
    pub hotel_power_w: Real,
    /// Electrical power of one thruster at full thrust (forward or reverse), W. Default: 25.
    pub thruster_power_w: Real,
    /// Exponent `k` of the thrust-power law. Default: 1.5.
    pub power_exponent: Real,
    /// Remaining-charge fraction at which a battery-warning event fires, 0-1. Default: 0.2.
    pub warning_fraction: Real,
}

impl Default for BatteryParams {
    fn default() -> Self {
        Self {
            capacity_wh: 120.0,
            initial_charge: 1.0,
            hotel_power_w: 20.0,
            thruster_power_w: 25.0,
            power_exponent: 1.5,
            warning_fraction: 0.2,
        }
    }
}

impl BatteryParams {
    /// Checks every field is in range.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), SimError> {
        positive("battery.capacity_wh", self.capacity_wh)?;
        in_range("battery.initial_charge", self.initial_charge, 0.0, 1.0)?;
        non_negative("battery.hotel_power_w", self.hotel_power_w)?;
        non_negative("battery.thruster_power_w", self.thruster_power_w)?;
        in_range("battery.power_exponent", self.power_exponent, 0.5, 4.0)?;
        in_range("battery.warning_fraction", self.warning_fraction, 0.0, 1.0)
    }

    /// Electrical load at actual thrusts `(tp, ts)`, W.
    #[inline]
    pub fn power(&self, tp: Real, ts: Real) -> Real {
        let k = self.power_exponent;
        let law = |t: Real| {
            let a = t.abs();
            if k == 1.5 {
                a * a.sqrt()
            } else if k == 1.0 {
                a
            } else {
                a.powf(k)
            }
        };
        self.hotel_power_w + self.thruster_power_w * (law(tp) + law(ts))
    }

    /// Energy stored at launch, J.
    pub fn initial_energy_j(&self) -> Real {
        self.capacity_wh * self.initial_charge * 3600.0
    }
}

/// Battery state during a run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Battery {
    params: BatteryParams,
    used_j: Real,
    warned: bool,
}

/// What changed in the battery over a step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BatteryTransition {
    /// Nothing notable.
    None,
    /// The charge fell to the warning threshold.
    Warning,
    /// The battery ran out.
    Empty,
}

impl Battery {
    /// A battery at its initial charge.
    ///
    /// # Errors
    /// As [`BatteryParams::validate`].
    pub fn new(params: BatteryParams) -> Result<Self, SimError> {
        params.validate()?;
        Ok(Self {
            params,
            used_j: 0.0,
            warned: params.initial_charge <= params.warning_fraction,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &BatteryParams {
        &self.params
    }

    /// Energy drawn since launch, J.
    pub fn used_j(&self) -> Real {
        self.used_j
    }

    /// Energy drawn since launch, Wh.
    pub fn used_wh(&self) -> Real {
        self.used_j / 3600.0
    }

    /// Remaining charge as a fraction of capacity, 0-1.
    pub fn remaining_fraction(&self) -> Real {
        let left = self.params.initial_energy_j() - self.used_j;
        (left / (self.params.capacity_wh * 3600.0)).max(0.0)
    }

    /// Whether the battery is empty.
    pub fn is_empty(&self) -> bool {
        self.used_j >= self.params.initial_energy_j()
    }

    /// Draws `energy_j` and reports a threshold crossing. Energy beyond the stored charge is
    /// not drawn.
    pub fn draw(&mut self, energy_j: Real) -> BatteryTransition {
        if self.is_empty() {
            return BatteryTransition::None;
        }
        self.used_j = (self.used_j + energy_j.max(0.0)).min(self.params.initial_energy_j());
        if self.is_empty() {
            self.warned = true;
            BatteryTransition::Empty
        } else if !self.warned && self.remaining_fraction() <= self.params.warning_fraction {
            self.warned = true;
            BatteryTransition::Warning
        } else {
            BatteryTransition::None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn power_law_and_thresholds() {
        let p = BatteryParams {
            capacity_wh: 1.0,
            hotel_power_w: 10.0,
            thruster_power_w: 100.0,
            ..BatteryParams::default()
        };
        // 10 + 100 (0.25^1.5 + 1) = 10 + 100 (0.125 + 1)
        assert!((p.power(0.25, -1.0) - 122.5).abs() < 1e-12);
        let mut b = Battery::new(p).unwrap();
        assert_eq!(b.draw(0.5 * 3600.0), BatteryTransition::None);
        assert_eq!(b.draw(0.31 * 3600.0), BatteryTransition::Warning);
        assert_eq!(b.draw(0.01 * 3600.0), BatteryTransition::None);
        assert_eq!(b.draw(10.0 * 3600.0), BatteryTransition::Empty);
        assert!(b.is_empty() && b.remaining_fraction() == 0.0);
        assert!((b.used_wh() - 1.0).abs() < 1e-12);
    }
}
