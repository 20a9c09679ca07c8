//! Vehicle models: a 3-DOF differential-thrust dynamic model integrated with fixed-step RK4,
//! and a kinematic model in the manner of MOOS-IvP's uSimMarine.

use crate::current::Current;
use crate::error::{SimError, in_range, non_negative, positive};
use grid::{Point, Real, Vector, wrap_angle};
use serde::{Deserialize, Serialize};

/// Normalised thruster commands, each in [-1, 1] (1 = full forward, -1 = full reverse).
///
/// Values outside [-1, 1] are saturated by the models; NaN is an error.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct ThrustCommand {
    /// Port (left) thruster.
    pub port: Real,
    /// Starboard (right) thruster.
    pub starboard: Real,
}

impl ThrustCommand {
    /// Both thrusters off.
    pub const ZERO: Self = Self {
        port: 0.0,
        starboard: 0.0,
    };

    /// A command `(port, starboard)`.
    pub const fn new(port: Real, starboard: Real) -> Self {
        Self { port, starboard }
    }

    /// Both thrusters at `thrust`.
    pub const fn both(thrust: Real) -> Self {
        Self::new(thrust, thrust)
    }

    /// The command clamped to [-1, 1] (infinities saturate).
    ///
    /// # Errors
    /// [`SimError::NonFiniteCommand`] if either value is NaN.
    pub fn saturated(self) -> Result<Self, SimError> {
        if self.port.is_nan() || self.starboard.is_nan() {
            return Err(SimError::NonFiniteCommand {
                port: self.port,
                starboard: self.starboard,
            });
        }
        Ok(Self::new(
            self.port.clamp(-1.0, 1.0),
            self.starboard.clamp(-1.0, 1.0),
        ))
    }
}

/// The vehicle's true state.
///
/// # Body frame
///
/// x forward, y to port (left), z up; yaw rate positive counter-clockwise, as in the world
/// frame of the [`grid`] crate. The port thruster sits at `y = +arm`, the starboard thruster
/// at `y = -arm`, so more starboard thrust turns the vehicle to port (counter-clockwise).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct VehicleState {
    /// East position, m.
    pub x: Real,
    /// North position, m.
    pub y: Real,
    /// Heading (yaw), radians counter-clockwise from east, in (-pi, pi].
    pub yaw: Real,
    /// Surge speed through the water, m/s (body x, forward).
    pub surge: Real,
    /// Sway speed through the water, m/s (body y, to port). Zero unless sway is enabled.
    pub sway: Real,
    /// Yaw rate, rad/s, counter-clockwise positive.
    pub yaw_rate: Real,
    /// Actual (lagged) normalised port thrust.
    pub thrust_port: Real,
    /// Actual (lagged) normalised starboard thrust.
    pub thrust_starboard: Real,
}

impl VehicleState {
    /// At rest at `(x, y)` heading `yaw`.
    pub fn at_rest(x: Real, y: Real, yaw: Real) -> Self {
        Self {
            x,
            y,
            yaw: wrap_angle(yaw),
            ..Self::default()
        }
    }

    /// Position in the world frame.
    pub fn position(&self) -> Point {
        Point::new(self.x, self.y)
    }

    /// Velocity through the water in world axes, m/s.
    pub fn water_velocity(&self) -> Vector {
        let (s, c) = self.yaw.sin_cos();
        Vector::new(
            self.surge * c - self.sway * s,
            self.surge * s + self.sway * c,
        )
    }

    /// Whether every field is finite.
    pub fn is_finite(&self) -> bool {
        [
            self.x,
            self.y,
            self.yaw,
            self.surge,
            self.sway,
            self.yaw_rate,
            self.thrust_port,
            self.thrust_starboard,
        ]
        .iter()
        .all(|v| v.is_finite())
    }

    fn check(&self) -> Result<(), SimError> {
        if self.is_finite() {
            Ok(())
        } else {
            Err(SimError::NonFiniteState {
                what: format!("{self:?}"),
            })
        }
    }
}

/// Physical coefficients of the 3-DOF dynamic model.
///
/// # Equations
///
/// With surge `u`, sway `v`, yaw rate `r` (through the water), thruster forces `Fp`, `Fs`:
///
/// ```text
/// m  du/dt = Fp + Fs + mv v r - (Xu + Xuu |u|) u
/// mv dv/dt =         - m  u r - (Yv + Yvv |v|) v          (only when sway is enabled)
/// I  dr/dt = arm (Fs - Fp)    - (Nr + Nrr |r|) r
/// dx/dt = u cos(yaw) - v sin(yaw) + current_x(x, y)
/// dy/dt = u sin(yaw) + v cos(yaw) + current_y(x, y)
/// ```
///
/// (Fossen 2021, *Handbook of Marine Craft Hydrodynamics and Motion Control*, eq. 6.116 with a
/// diagonal mass matrix; the Munk moment is neglected as in Fossen's Otter model.) Each
/// thruster force is `F T` for a normalised thrust `T >= 0` and `reverse_ratio F T` for
/// `T < 0`; the thrust follows its command through a first-order lag, solved exactly over each
/// step, while the rigid-body states use classical RK4. Without sway the steady state has the
/// closed forms used in the tests: surge `u` solves `Xu u + Xuu u^2 = Fp + Fs`, yaw rate `r`
/// solves `Nr r + Nrr r^2 = arm (Fs - Fp)`, and the turning radius is `u / r`.
///
/// The default is the TUPPS tank vehicle, derived by [`DynamicParams::from_performance`] from
/// [`PerformanceSpec::default`]; see [`VehicleConfig::tupps`](crate::VehicleConfig::tupps) for the
/// sources.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DynamicParams {
    /// Mass including surge added mass, kg. Default: TUPPS, 16.5 kg.
    pub mass: Real,
    /// Mass including sway added mass, kg (used only with `sway`). Default: 2.3 x `mass`.
    pub sway_mass: Real,
    /// Yaw moment of inertia including added inertia, kg m^2. Default: TUPPS, about 2.35.
    pub yaw_inertia: Real,
    /// Linear surge drag `Xu`, N per m/s. Default: TUPPS, about 2.91.
    pub surge_drag_linear: Real,
    /// Quadratic surge drag `Xuu`, N per (m/s)^2. Default: TUPPS, about 6.79.
    pub surge_drag_quadratic: Real,
    /// Linear sway drag `Yv`, N per m/s. Default: 5 x surge.
    pub sway_drag_linear: Real,
    /// Quadratic sway drag `Yvv`, N per (m/s)^2. Default: 5 x surge.
    pub sway_drag_quadratic: Real,
    /// Linear yaw drag `Nr`, N m per rad/s. Default: TUPPS, about 0.83.
    pub yaw_drag_linear: Real,
    /// Quadratic yaw drag `Nrr`, N m per (rad/s)^2. Default: TUPPS, about 3.16.
    pub yaw_drag_quadratic: Real,
    /// Forward thrust of one thruster at command 1, N. Default: TUPPS, about 4.85.
    pub max_thrust: Real,
    /// Reverse thrust at command -1 as a fraction of forward thrust. Default: 0.58.
    pub reverse_ratio: Real,
    /// First-order thruster time constant, s (0 = instantaneous). Default: 0.08.
    pub thruster_time_constant: Real,
    /// Lateral distance of each thruster from the centreline, m. Default: 0.22.
    pub thruster_arm: Real,
    /// Whether to integrate sway. Default: false (sway stays 0, closed forms hold exactly).
    pub sway: bool,
}

impl Default for DynamicParams {
    fn default() -> Self {
        DynamicParams::from_performance(&PerformanceSpec::default())
            .expect("cannot fail: the default performance spec is valid")
    }
}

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

    /// Checks every coefficient is in range.
    ///
    /// # Errors
    /// [`SimError::InvalidParameter`] naming the first bad field.
    pub fn validate(&self) -> Result<(), SimError> {
        positive("dynamic.mass", self.mass)?;
        positive("dynamic.sway_mass", self.sway_mass)?;
        positive("dynamic.yaw_inertia", self.yaw_inertia)?;
        non_negative("dynamic.surge_drag_linear", self.surge_drag_linear)?;
        non_negative("dynamic.surge_drag_quadratic", self.surge_drag_quadratic)?;
        non_negative("dynamic.sway_drag_linear", self.sway_drag_linear)?;
        non_negative("dynamic.sway_drag_quadratic", self.sway_drag_quadratic)?;
        non_negative("dynamic.yaw_drag_linear", self.yaw_drag_linear)?;
        non_negative("dynamic.yaw_drag_quadratic", self.yaw_drag_quadratic)?;
        if self.surge_drag_linear + self.surge_drag_quadratic <= 0.0 {
            return Err(SimError::invalid(
                "dynamic.surge_drag_linear",
                self.surge_drag_linear,
                "surge drag must not be zero in both terms, or speed grows without bound",
            ));
        }
        if self.yaw_drag_linear + self.yaw_drag_quadratic <= 0.0 {
            return Err(SimError::invalid(
                "dynamic.yaw_drag_linear",
                self.yaw_drag_linear,
                "yaw drag must not be zero in both terms, or yaw rate grows without bound",
            ));
        }
        if self.sway && self.sway_drag_linear + self.sway_drag_quadratic <= 0.0 {
            return Err(SimError::invalid(
                "dynamic.sway_drag_linear",
                self.sway_drag_linear,
                "sway drag must not be zero in both terms when sway is enabled",
            ));
        }
        positive("dynamic.max_thrust", self.max_thrust)?;
        in_range("dynamic.reverse_ratio", self.reverse_ratio, 0.0, 2.0)?;
        non_negative(
            "dynamic.thruster_time_constant",
            self.thruster_time_constant,
        )?;
        positive("dynamic.thruster_arm", self.thruster_arm)
    }
}

/// Positive root of `a x + b x^2 = f` for `a, b >= 0`, `a + b > 0`, `f >= 0`.
fn drag_root(a: Real, b: Real, f: Real) -> Real {
    if b == 0.0 {
        f / a
    } else {
        // Numerically stable form of (-a + sqrt(a^2 + 4 b f)) / (2 b).
        2.0 * f / (a + (a * a + 4.0 * b * f).sqrt())
    }
}

/// Sine and cosine of `d`: Taylor polynomials (error below 1e-20 for `|d| <= 0.1`) for the
/// small angle a yaw changes over one RK4 stage, `sin_cos` otherwise.
#[inline(always)]
fn small_sin_cos(d: Real) -> (Real, Real) {
    if d.abs() > 0.1 {
        return d.sin_cos();
    }
    const S3: Real = -1.0 / 6.0;
    const S5: Real = 1.0 / 120.0;
    const S7: Real = -1.0 / 5040.0;
    const S9: Real = 1.0 / 362_880.0;
    const S11: Real = -1.0 / 39_916_800.0;
    const C2: Real = -1.0 / 2.0;
    const C4: Real = 1.0 / 24.0;
    const C6: Real = -1.0 / 720.0;
    const C8: Real = 1.0 / 40_320.0;
    const C10: Real = -1.0 / 3_628_800.0;
    let d2 = d * d;
    let sin = d * (1.0 + d2 * (S3 + d2 * (S5 + d2 * (S7 + d2 * (S9 + d2 * S11)))));
    let cos = 1.0 + d2 * (C2 + d2 * (C4 + d2 * (C6 + d2 * (C8 + d2 * C10))));
    (sin, cos)
}

/// The validated dynamic model.
#[derive(Clone, Debug, PartialEq)]
pub struct DynamicModel {
    p: DynamicParams,
    inv_mass: Real,
    inv_sway_mass: Real,
    inv_inertia: Real,
}

impl DynamicModel {
    /// Validates `params`.
    ///
    /// # Errors
    /// As [`DynamicParams::validate`].
    pub fn new(params: DynamicParams) -> Result<Self, SimError> {
        params.validate()?;
        Ok(Self {
            p: params,
            inv_mass: 1.0 / params.mass,
            inv_sway_mass: 1.0 / params.sway_mass,
            inv_inertia: 1.0 / params.yaw_inertia,
        })
    }

    /// The coefficients.
    pub fn params(&self) -> &DynamicParams {
        &self.p
    }

    /// Force of one thruster at normalised thrust `t`, N.
    #[inline]
    pub fn thruster_force(&self, t: Real) -> Real {
        if t >= 0.0 {
            self.p.max_thrust * t
        } else {
            self.p.reverse_ratio * self.p.max_thrust * t
        }
    }

    /// Closed-form steady state (surge m/s, yaw rate rad/s) for constant thrusts, without
    /// sway. The turning radius is `surge / yaw_rate`.
    pub fn steady_state(&self, thrust_port: Real, thrust_starboard: Real) -> (Real, Real) {
        let (fp, fs) = (
            self.thruster_force(thrust_port.clamp(-1.0, 1.0)),
            self.thruster_force(thrust_starboard.clamp(-1.0, 1.0)),
        );
        let x = fp + fs;
        let n = self.p.thruster_arm * (fs - fp);
        let u = x.signum()
            * drag_root(
                self.p.surge_drag_linear,
                self.p.surge_drag_quadratic,
                x.abs(),
            );
        let r = n.signum() * drag_root(self.p.yaw_drag_linear, self.p.yaw_drag_quadratic, n.abs());
        (u, r)
    }

    #[inline]
    fn accelerations(&self, u: Real, v: Real, r: Real, tp: Real, ts: Real) -> (Real, Real, Real) {
        let p = &self.p;
        let (fp, fs) = (self.thruster_force(tp), self.thruster_force(ts));
        let drag_u = (p.surge_drag_linear + p.surge_drag_quadratic * u.abs()) * u;
        let drag_r = (p.yaw_drag_linear + p.yaw_drag_quadratic * r.abs()) * r;
        let n = p.thruster_arm * (fs - fp);
        if p.sway {
            let drag_v = (p.sway_drag_linear + p.sway_drag_quadratic * v.abs()) * v;
            (
                (fp + fs + p.sway_mass * v * r - drag_u) * self.inv_mass,
                (-p.mass * u * r - drag_v) * self.inv_sway_mass,
                (n - drag_r) * self.inv_inertia,
            )
        } else {
            (
                (fp + fs - drag_u) * self.inv_mass,
                0.0,
                (n - drag_r) * self.inv_inertia,
            )
        }
    }

    /// Time derivative of `[x, y, yaw, u, v, r]` at thrusts `(tp, ts)`, given the sine and
    /// cosine of the stage's yaw and the current there.
    #[inline(always)]
    fn derivative(
        &self,
        s: &[Real; 6],
        (sin, cos): (Real, Real),
        tp: Real,
        ts: Real,
        c: Vector,
    ) -> [Real; 6] {
        let (du, dv, dr) = self.accelerations(s[3], s[4], s[5], tp, ts);
        [
            s[3] * cos - s[4] * sin + c.x,
            s[3] * sin + s[4] * cos + c.y,
            s[5],
            du,
            dv,
            dr,
        ]
    }

    /// One RK4 step of `dt` seconds (thrusters solved exactly); returns the energy in joules
    /// drawn over the step by a load `power(thrust_port, thrust_starboard)` in watts, by
    /// Simpson's rule on the same stage thrusts (RK4 applied to the energy state).
    fn step_with_power<P: Fn(Real, Real) -> Real>(
        &self,
        st: &mut VehicleState,
        cmd: ThrustCommand,
        current: &Current,
        dt: Real,
        power: P,
    ) -> Real {
        let (tp0, ts0) = (st.thrust_port, st.thrust_starboard);
        let tau = self.p.thruster_time_constant;
        let (a_half, a_full) = if tau > 0.0 {
            let a = (-0.5 * dt / tau).exp();
            (a, a * a)
        } else {
            (0.0, 0.0)
        };
        let lag = |t0: Real, c: Real, a: Real| c + (t0 - c) * a;
        let (tph, tsh) = (lag(tp0, cmd.port, a_half), lag(ts0, cmd.starboard, a_half));
        let (tp1, ts1) = (lag(tp0, cmd.port, a_full), lag(ts0, cmd.starboard, a_full));
        let sway = if self.p.sway { st.sway } else { 0.0 };
        let s0 = [st.x, st.y, st.yaw, st.surge, sway, st.yaw_rate];
        let add = |s: &[Real; 6], k: &[Real; 6], h: Real| {
            [
                s[0] + h * k[0],
                s[1] + h * k[1],
                s[2] + h * k[2],
                s[3] + h * k[3],
                s[4] + h * k[4],
                s[5] + h * k[5],
            ]
        };
        // The stage yaws differ from the start's by a small angle: rotate the start's sine
        // and cosine by it instead of calling sin_cos four times.
        let (s0_sin, s0_cos) = s0[2].sin_cos();
        let trig = |st: &[Real; 6]| {
            let (sd, cd) = small_sin_cos(st[2] - s0[2]);
            (s0_sin * cd + s0_cos * sd, s0_cos * cd - s0_sin * sd)
        };
        let uniform = current.is_uniform();
        let c0 = current.velocity_at(Point::new(s0[0], s0[1]));
        let flow = |st: &[Real; 6]| {
            if uniform {
                c0
            } else {
                current.velocity_at(Point::new(st[0], st[1]))
            }
        };
        let k1 = self.derivative(&s0, (s0_sin, s0_cos), tp0, ts0, c0);
        let s1 = add(&s0, &k1, 0.5 * dt);
        let k2 = self.derivative(&s1, trig(&s1), tph, tsh, flow(&s1));
        let s2 = add(&s0, &k2, 0.5 * dt);
        let k3 = self.derivative(&s2, trig(&s2), tph, tsh, flow(&s2));
        let s3 = add(&s0, &k3, dt);
        let k4 = self.derivative(&s3, trig(&s3), tp1, ts1, flow(&s3));
        let h6 = dt / 6.0;
        let mut s = [0.0; 6];
        for i in 0..6 {
            s[i] = s0[i] + h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
        st.x = s[0];
        st.y = s[1];
        st.yaw = wrap_angle(s[2]);
        st.surge = s[3];
        st.sway = s[4];
        st.yaw_rate = s[5];
        st.thrust_port = tp1;
        st.thrust_starboard = ts1;
        h6 * (power(tp0, ts0) + 4.0 * power(tph, tsh) + power(tp1, ts1))
    }

    /// Steady forward speed with both thrusters at full forward, m/s.
    pub fn top_speed(&self) -> Real {
        self.steady_state(1.0, 1.0).0
    }

    /// The common-mode normalised thrust that holds `speed` (m/s) in steady state, clamped
    /// to [-1, 1].
    pub fn thrust_for_speed(&self, speed: Real) -> Real {
        let p = &self.p;
        let drag = (p.surge_drag_linear + p.surge_drag_quadratic * speed.abs()) * speed;
        let t = if drag >= 0.0 {
            drag / (2.0 * p.max_thrust)
        } else {
            drag / (2.0 * p.max_thrust * p.reverse_ratio.max(Real::EPSILON))
        };
        t.clamp(-1.0, 1.0)
    }
}

/// Parameters of the kinematic model in the manner of MOOS-IvP's uSimMarine (Benjamin et al.,
/// *uSimMarine* documentation, MOOS-IvP release 24.8). The default is uSimMarine's own
/// default configuration.
///
/// The speed through the water jumps to the thrust map's value for the mean thrust, reduced
/// in turns by `turn_speed_loss`, within the acceleration and deceleration limits. In
/// differential mode (what [`VehicleModel::step`] uses) the turn rate is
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

    fn step_differential(&self, st: &mut VehicleState, cmd: ThrustCommand, c: Vector, dt: Real) {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_angle_trig_matches_libm() {
        for i in -120..=120 {
            let d = i as Real * 0.001;
            let (s, c) = small_sin_cos(d);
            assert!(
                (s - d.sin()).abs() < 2e-16 && (c - d.cos()).abs() < 2e-16,
                "{d}"
            );
        }
    }

    #[test]
    fn drag_root_solves_the_quadratic() {
        for (a, b, f) in [
            (1.0, 0.0, 3.0),
            (0.0, 2.0, 8.0),
            (2.9, 6.8, 9.7),
            (1e-3, 1e3, 1e-6),
        ] {
            let x = drag_root(a, b, f);
            assert!(
                (a * x + b * x * x - f).abs() < 1e-12 * f.max(1.0),
                "{a} {b} {f}"
            );
        }
    }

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
