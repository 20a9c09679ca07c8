//! Vehicle configurations and the documented parameter sets: the TUPPS tank vehicle, a
//! larger survey ASV and a REMUS-100-like AUV held at depth. Each preset's docs give its
//! sources.

use crate::battery::BatteryParams;
use crate::control::{AutopilotParams, PidParams};
use crate::error::{SimError, positive};
use crate::model::{DynamicParams, ModelParams, PerformanceSpec};
use crate::sensors::{
    LidarParams, NavSensorParams, NoiseModel, PositionSensorParams, UltrasonicParams,
};
use grid::Real;
use serde::{Deserialize, Serialize};

/// Everything about one vehicle: model, autopilot, battery and sensors. The default is TUPPS
/// 3.0 ([`VehicleConfig::tupps`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VehicleConfig {
    /// A name for reports. Default: "TUPPS".
    pub name: String,
    /// Hull length, m. Default: 0.9.
    pub length: Real,
    /// Hull beam, m. Default: 0.6.
    pub beam: Real,
    /// Radius of the circular footprint used for collision events, m. Default: 0.45.
    pub footprint_radius: Real,
    /// The vehicle model. Default: the TUPPS dynamic model.
    pub model: ModelParams,
    /// The autopilot. Default: [`AutopilotParams::default`].
    pub autopilot: AutopilotParams,
    /// The battery. Default: [`BatteryParams::default`] (TUPPS).
    pub battery: BatteryParams,
    /// Navigation sensors. Default: indoor positioning, IMU heading.
    pub nav: NavSensorParams,
    /// A lidar, if fitted. Default: the VLP-16-like [`LidarParams::default`].
    pub lidar: Option<LidarParams>,
    /// Ultrasonic range finders, if fitted. Default: none.
    pub ultrasonic: Option<UltrasonicParams>,
}

impl Default for VehicleConfig {
    fn default() -> Self {
        Self::tupps()
    }
}

impl VehicleConfig {
    /// TUPPS 3.0: the 0.9 m x 0.6 m tank vehicle with indoor positioning and a 360 degree
    /// lidar.
    ///
    /// # Sources and Froude scaling
    ///
    /// TUPPS has no published hydrodynamic model, so its figures are scaled from public models of
    /// similar twin-hull, twin-thruster vehicles. Under Froude similarity (same Froude number
    /// `U / sqrt(g L)`), speeds scale with `sqrt(L)`, times with `sqrt(L)`, rates with
    /// `1 / sqrt(L)`, lengths with `L` and masses with `L^3`:
    ///
    /// | source | L | top speed | scaled to 0.9 m | yaw figure | scaled |
    /// | --- | --- | --- | --- | --- | --- |
    /// | Fossen's Otter USV (PythonVehicleSimulator `otter.py`) | 2.0 m | 6 kn = 3.09 m/s | 2.07 m/s | T_yaw = 1 s; 21.5 deg/s at full differential (from its Nr, 10 Nr quadratic, 119.7 N / 66.7 N thrust, arm 0.395 m) | 0.67 s; 32 deg/s |
    /// | Clearpath Heron | 1.35 m | 1.7 m/s | 1.39 m/s | 33.6 N forward / 19.9 N reverse per thruster, arm 0.378 m | arm 0.25 m |
    /// | MOOS-IvP uSimMarine | - | - | - | 36 deg/s in differential mode; 0.5 m/s^2 deceleration limit | - |
    ///
    /// TUPPS is a low-cost tank platform with hobby thrusters, slower than either hull scales
    /// to; we take a top speed of 1.0 m/s (range 0.5-1.5), surge time constant 1 s, yaw time
    /// constant 0.5 s, 35 deg/s at full differential thrust (within the scaled 32 and uSimMarine's
    /// 36), reverse/forward thrust 0.58 (Otter 0.56, Heron 0.59), thruster lag 0.08 s (0.05-0.1)
    /// and a thruster arm of 0.22 m (Otter 0.18 and Heron 0.25 scaled, inside the 0.6 m beam).
    /// Mass is 15 kg (hull, electronics box, VLP-16, laptop, one battery) plus 10 % surge added
    /// mass as in the Otter model. [`DynamicParams::from_performance`] turns these into drag,
    /// thrust and inertia coefficients (4.85 N per thruster, 2.35 kg m^2).
    ///
    /// Battery: a 12 V 10 Ah pack (120 Wh; TUPPS 3.0 runs everything from one battery), 20 W
    /// hotel load (laptop, VLP-16 at about 8 W, Arduino, beacons) and 25 W per thruster at full
    /// thrust: about 1.7 h at full power. Positioning: Marvelmind indoor beacons, +/-0.02 m.
    /// Sensing: a VLP-16-like 360 degree lidar 0.2 m to port of the reference point (eq. 3.9), or
    /// for TUPPS 2.0 the three ultrasonic range finders.
    pub fn tupps() -> Self {
        Self {
            name: "TUPPS".into(),
            length: 0.9,
            beam: 0.6,
            footprint_radius: 0.45,
            model: ModelParams::Dynamic(DynamicParams::default()),
            autopilot: AutopilotParams::default(),
            battery: BatteryParams::default(),
            nav: NavSensorParams::default(),
            lidar: Some(LidarParams::default()),
            ultrasonic: None,
        }
    }

    /// TUPPS 2.0: as [`VehicleConfig::tupps`] with the three ultrasonic range finders
    /// instead of the lidar.
    pub fn tupps_v2() -> Self {
        Self {
            name: "TUPPS 2.0".into(),
            lidar: None,
            ultrasonic: Some(UltrasonicParams::default()),
            ..Self::tupps()
        }
    }

    /// A larger survey ASV: Fossen's Otter model.
    ///
    /// # Sources
    ///
    /// Fossen's Otter USV as modelled in PythonVehicleSimulator (`otter.py`, Fossen 2021): 2.0 m x
    /// 1.08 m, 55 kg hull + 25 kg payload, surge added mass 0.1 m (so 85.5 kg), yaw inertia with
    /// added inertia 41.4 kg m^2, linear surge drag `24.4 g / Umax = 77.5 N s/m` (purely linear
    /// in that model), yaw drag `Nr = 41.4 N m s` plus `10 Nr |r| r`, thrust 119.7 N forward and
    /// 66.7 N reverse per propeller at arm 0.395 m. The propeller shaft time constant of 1 s is
    /// taken as a 0.5 s thrust lag (thrust ~ n^2). Sway uses the Otter's 1.5 m sway added mass
    /// and a cross-flow drag of about 200 N per (m/s)^2 (off by default). Battery (assumed, not
    /// from the model): 1.8 kWh, 40 W hotel, 300 W per thruster at full thrust. GPS positioning.
    pub fn survey_asv() -> Self {
        let mass = 85.5;
        let dynamic = DynamicParams {
            mass,
            sway_mass: 80.0 + 1.5 * 55.0,
            yaw_inertia: 41.4,
            surge_drag_linear: 24.4 * 9.81 / (6.0 * 0.5144),
            surge_drag_quadratic: 0.0,
            sway_drag_linear: 20.0,
            sway_drag_quadratic: 200.0,
            yaw_drag_linear: 41.4,
            yaw_drag_quadratic: 414.0,
            max_thrust: 0.5 * 24.4 * 9.81,
            reverse_ratio: 13.6 / 24.4,
            thruster_time_constant: 0.5,
            thruster_arm: 0.395,
            sway: false,
        };
        Self {
            name: "Survey ASV (Otter)".into(),
            length: 2.0,
            beam: 1.08,
            footprint_radius: 1.0,
            model: ModelParams::Dynamic(dynamic),
            autopilot: AutopilotParams {
                speed: PidParams {
                    kp: 0.5,
                    ki: 0.1,
                    ..AutopilotParams::default().speed
                },
                ..AutopilotParams::default()
            },
            battery: BatteryParams {
                capacity_wh: 1800.0,
                hotel_power_w: 40.0,
                thruster_power_w: 300.0,
                ..BatteryParams::default()
            },
            nav: NavSensorParams {
                position: PositionSensorParams::gps(),
                ..NavSensorParams::default()
            },
            lidar: None,
            ultrasonic: None,
        }
    }

    /// A REMUS-100-like AUV held at depth, planar.
    ///
    /// # Sources
    ///
    /// From Fossen's `remus100.py` (after Allen et al. 2000, "Propulsion system performance
    /// enhancements on REMUS AUVs"): 1.6 m long, 0.19 m diameter, 31.9 kg, top speed 2.5 m/s at
    /// 1525 rpm, drag coefficient 0.42 on the frontal area, so about 38 N at 2.5 m/s (quadratic
    /// drag 6.1 N per (m/s)^2). The REMUS steers with a rudder; here a virtual thrust difference
    /// stands in for it, scaled to 12 deg/s at full rudder, yaw time constant 2 s. Battery: 1 kWh
    /// (REMUS 100 specification), 25 W hotel (navigation, sonar payload), 135 W per virtual
    /// thruster at full thrust, so about 42 W at the 1 m/s survey speed of case study V and an
    /// endurance of about 24 h, the figure the dissertation assumes (section 8.3).
    pub fn remus100() -> Self {
        let spec = PerformanceSpec {
            mass: 31.9 * 1.03,
            top_speed: 2.5,
            surge_time_constant: 32.9 / (2.0 * 6.11 * 2.5),
            max_yaw_rate: 12.0_f64.to_radians(),
            yaw_time_constant: 2.0,
            reverse_ratio: 0.5,
            thruster_time_constant: 0.5,
            thruster_arm: 0.1,
            linear_drag_fraction: 0.0,
            sway_mass_ratio: 2.0,
            sway_drag_ratio: 10.0,
        };
        let dynamic =
            DynamicParams::from_performance(&spec).expect("cannot fail: the REMUS spec is valid");
        Self {
            name: "REMUS 100 (planar)".into(),
            length: 1.6,
            beam: 0.19,
            footprint_radius: 0.8,
            model: ModelParams::Dynamic(dynamic),
            autopilot: AutopilotParams::default(),
            battery: BatteryParams {
                capacity_wh: 1000.0,
                hotel_power_w: 25.0,
                thruster_power_w: 135.0,
                power_exponent: 1.5,
                warning_fraction: 0.2,
                initial_charge: 1.0,
            },
            nav: NavSensorParams {
                // DVL-aided inertial navigation at depth: about 1 m error.
                position: PositionSensorParams {
                    noise: NoiseModel::Gaussian { sigma: 0.7 },
                    rate_hz: 5.0,
                },
                ..NavSensorParams::default()
            },
            lidar: None,
            ultrasonic: None,
        }
    }

    /// Checks every part of the configuration.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), SimError> {
        positive("vehicle.length", self.length)?;
        positive("vehicle.beam", self.beam)?;
        crate::error::non_negative("vehicle.footprint_radius", self.footprint_radius)?;
        crate::model::VehicleModel::new(&self.model)?;
        self.autopilot.validate()?;
        self.battery.validate()?;
        self.nav.validate()?;
        if let Some(l) = &self.lidar {
            crate::sensors::RangeSensor::lidar(l)?;
        }
        if let Some(u) = &self.ultrasonic {
            crate::sensors::RangeSensor::ultrasonic(u)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::VehicleModel;

    #[test]
    fn presets_are_valid_and_match_their_sources() {
        for v in [
            VehicleConfig::tupps(),
            VehicleConfig::tupps_v2(),
            VehicleConfig::survey_asv(),
            VehicleConfig::remus100(),
        ] {
            v.validate().unwrap();
        }
        let otter = VehicleModel::new(&VehicleConfig::survey_asv().model).unwrap();
        // All thrust balanced by linear drag at 6 knots.
        assert!((otter.top_speed() - 6.0 * 0.5144).abs() < 1e-9);
        let remus = VehicleModel::new(&VehicleConfig::remus100().model).unwrap();
        assert!((remus.top_speed() - 2.5).abs() < 1e-9);
        if let VehicleModel::Dynamic(m) = &remus {
            // Drag 0.5 rho Cd A U^2 = 0.5 * 1026 * 0.42 * pi 0.095^2 * 2.5^2 = 38.2 N.
            let drag = 2.0 * m.params().max_thrust;
            assert!((drag - 38.2).abs() < 0.5, "{drag}");
        }
    }
}
