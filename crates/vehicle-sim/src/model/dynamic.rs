//! The 3-DOF dynamic model: its coefficients and the RK4 step.

use super::{ThrustCommand, VehicleState};
use crate::current::Current;
use crate::error::{SimError, in_range, non_negative, positive};
use grid::{Point, Real, Vector, wrap_angle};
use serde::{Deserialize, Serialize};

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
/// [`PerformanceSpec::default`](crate::PerformanceSpec::default); see
/// [`VehicleConfig::tupps`](crate::VehicleConfig::tupps) for the sources.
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

impl DynamicParams {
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
    pub(super) fn step_with_power<P: Fn(Real, Real) -> Real>(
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
}
