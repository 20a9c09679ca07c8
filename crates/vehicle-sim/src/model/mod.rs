//! Vehicle models: a 3-DOF differential-thrust dynamic model integrated with fixed-step RK4,
//! and a kinematic model in the manner of MOOS-IvP's uSimMarine, with the thrust command and
//! state they share and the performance figures the dynamic coefficients are derived from.

mod dynamic;
mod kinematic;
mod performance;
mod state;
mod thrust;

pub use dynamic::{DynamicModel, DynamicParams};
pub use kinematic::{KinematicModel, KinematicParams};
pub use performance::PerformanceSpec;
pub use state::VehicleState;
pub use thrust::ThrustCommand;

use crate::current::Current;
use crate::error::SimError;
use grid::Real;
use serde::{Deserialize, Serialize};

/// Which model to build, with its parameters. In TOML: `{ kind = "dynamic", mass = 16.5,
/// ... }` or `{ kind = "kinematic", thrust_map = [[100, 1.0]], ... }`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum ModelParams {
    /// The 3-DOF dynamic model.
    Dynamic(DynamicParams),
    /// The uSimMarine-style kinematic model.
    Kinematic(KinematicParams),
}

impl Default for ModelParams {
    fn default() -> Self {
        ModelParams::Dynamic(DynamicParams::default())
    }
}

/// A validated vehicle model of either kind.
#[derive(Clone, Debug, PartialEq)]
pub enum VehicleModel {
    /// The 3-DOF dynamic model.
    Dynamic(DynamicModel),
    /// The uSimMarine-style kinematic model.
    Kinematic(KinematicModel),
}

impl VehicleModel {
    /// Validates `params` and builds the model.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] naming the bad parameter.
    pub fn new(params: &ModelParams) -> Result<Self, SimError> {
        Ok(match params {
            ModelParams::Dynamic(p) => VehicleModel::Dynamic(DynamicModel::new(*p)?),
            ModelParams::Kinematic(p) => VehicleModel::Kinematic(KinematicModel::new(p.clone())?),
        })
    }

    /// Advances `state` by `dt` seconds under `cmd` (saturated to [-1, 1]) in `current`.
    ///
    /// ```
    /// use vehicle_sim::{Current, ModelParams, ThrustCommand, VehicleModel, VehicleState};
    /// let model = VehicleModel::new(&ModelParams::default())?;
    /// let mut s = VehicleState::at_rest(0.0, 0.0, 0.0);
    /// for _ in 0..3000 {
    ///     model.step(&mut s, ThrustCommand::both(1.0), &Current::None, 0.01)?;
    /// }
    /// assert!((s.surge - model.top_speed()).abs() < 1e-6); // 1 m/s for TUPPS
    /// # Ok::<(), vehicle_sim::SimError>(())
    /// ```
    ///
    /// # Errors
    /// [`SimError::NonFiniteCommand`] for a NaN command, [`SimError::InvalidParameter`] for
    /// a non-positive `dt`, [`SimError::NonFiniteState`] if the state or current is not
    /// finite (the state is then left unchanged).
    #[inline]
    pub fn step(
        &self,
        state: &mut VehicleState,
        cmd: ThrustCommand,
        current: &Current,
        dt: Real,
    ) -> Result<(), SimError> {
        self.step_with_power(state, cmd, current, dt, |_, _| 0.0)
            .map(|_| ())
    }

    /// As [`VehicleModel::step`], also integrating an electrical load `power(thrust_port,
    /// thrust_starboard)` (W) over the step; returns the energy drawn, J.
    ///
    /// # Errors
    /// As [`VehicleModel::step`].
    #[inline]
    pub fn step_with_power<P: Fn(Real, Real) -> Real>(
        &self,
        state: &mut VehicleState,
        cmd: ThrustCommand,
        current: &Current,
        dt: Real,
        power: P,
    ) -> Result<Real, SimError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(SimError::invalid(
                "dt",
                dt,
                "time step must be a positive finite number of seconds",
            ));
        }
        let cmd = cmd.saturated()?;
        let before = *state;
        let energy = match self {
            VehicleModel::Dynamic(m) => m.step_with_power(state, cmd, current, dt, power),
            VehicleModel::Kinematic(m) => {
                let c = current.velocity_at(state.position());
                m.step_differential(state, cmd, c, dt);
                power(cmd.port, cmd.starboard) * dt
            }
        };
        if state.is_finite() && energy.is_finite() {
            Ok(energy)
        } else {
            *state = before;
            Err(SimError::NonFiniteState {
                what: format!("after a step from {before:?}"),
            })
        }
    }

    /// Steady forward speed at full thrust, m/s.
    pub fn top_speed(&self) -> Real {
        match self {
            VehicleModel::Dynamic(m) => m.top_speed(),
            VehicleModel::Kinematic(m) => m.map_speed(100.0),
        }
    }

    /// Common-mode normalised thrust that holds `speed` in a straight line, in [-1, 1]
    /// (the speed controller's feedforward).
    pub fn thrust_for_speed(&self, speed: Real) -> Real {
        match self {
            VehicleModel::Dynamic(m) => m.thrust_for_speed(speed),
            VehicleModel::Kinematic(m) => (m.thrust_for_speed_pct(speed) / 100.0).clamp(-1.0, 1.0),
        }
    }

    /// Reverse / forward thrust ratio the allocator must respect (1 for the kinematic model,
    /// whose map already encodes reverse speeds).
    pub fn reverse_ratio(&self) -> Real {
        match self {
            VehicleModel::Dynamic(m) => m.params().reverse_ratio,
            VehicleModel::Kinematic(_) => 1.0,
        }
    }

    /// The smallest time constant of the model, s (thruster lag, or infinity): the fixed step
    /// should be well below it for accuracy, though the exact thruster solution keeps the
    /// step stable at any size.
    pub fn fastest_time_constant(&self) -> Real {
        match self {
            VehicleModel::Dynamic(m) => {
                let p = m.params();
                let tau_u =
                    p.mass / (p.surge_drag_linear + 2.0 * p.surge_drag_quadratic * m.top_speed());
                let (_, r) = m.steady_state(-1.0, 1.0);
                let tau_r =
                    p.yaw_inertia / (p.yaw_drag_linear + 2.0 * p.yaw_drag_quadratic * r.abs());
                tau_u.min(tau_r)
            }
            VehicleModel::Kinematic(_) => Real::INFINITY,
        }
    }
}
