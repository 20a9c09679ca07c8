//! Interval type-2 fuzzy sets and the FOU builders the dissertation uses.

use crate::error::Error;
use crate::mf::Mf;

/// An interval type-2 fuzzy set: a name, an upper MF and a lower MF with lower <= upper
/// everywhere (checked at construction). The band between them is the footprint of
/// uncertainty (FOU). A type-1 set is the special case lower == upper ([`It2Set::type1`]).
#[derive(Clone, Debug, PartialEq)]
pub struct It2Set {
    name: String,
    upper: Mf,
    lower: Mf,
}

/// Degree of membership of a crisp value in an IT2 set: the interval [lower, upper].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Interval {
    /// Lower bound (from the lower MF, or the lower firing strength).
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
}

impl Interval {
    /// The interval [lower, upper].
    pub const fn new(lower: f64, upper: f64) -> Self {
        Interval { lower, upper }
    }
}

impl It2Set {
    /// Builds a set from its upper and lower MFs.
    ///
    /// # Errors
    /// [`Error::InvalidMembership`] if either MF has bad parameters,
    /// [`Error::LowerAboveUpper`] if the lower MF rises above the upper one anywhere. The
    /// check is exact for piecewise-linear pairs (it looks at every breakpoint of both) and
    /// for the others samples densely around every characteristic point, with a 1e-9
    /// tolerance.
    ///
    /// ```
    /// use it2fuzzy::{It2Set, Mf};
    /// let good = It2Set::new("good", Mf::triangle(5.0, 7.5, 10.0),
    ///     Mf::triangle(5.5, 7.5, 9.5).with_height(0.9))?;
    /// assert_eq!(good.membership(7.5).upper, 1.0);
    /// assert_eq!(good.membership(7.5).lower, 0.9);
    /// assert!(It2Set::new("bad", Mf::triangle(5.5, 7.5, 9.5), Mf::triangle(5.0, 7.5, 10.0)).is_err());
    /// # Ok::<(), it2fuzzy::Error>(())
    /// ```
    pub fn new(name: impl Into<String>, upper: Mf, lower: Mf) -> Result<Self, Error> {
        let name = name.into();
        upper
            .validate()
            .map_err(|reason| Error::InvalidMembership {
                set: name.clone(),
                bound: "upper",
                reason,
            })?;
        lower
            .validate()
            .map_err(|reason| Error::InvalidMembership {
                set: name.clone(),
                bound: "lower",
                reason,
            })?;
        if upper != lower {
            check_lower_below_upper(&name, &upper, &lower)?;
        }
        Ok(It2Set { name, upper, lower })
    }

    /// A type-1 set (no FOU): lower == upper == `mf`.
    ///
    /// # Errors
    /// [`Error::InvalidMembership`] if `mf` has bad parameters.
    pub fn type1(name: impl Into<String>, mf: Mf) -> Result<Self, Error> {
        let name = name.into();
        mf.validate().map_err(|reason| Error::InvalidMembership {
            set: name.clone(),
            bound: "mf",
            reason,
        })?;
        Ok(It2Set {
            name,
            upper: mf.clone(),
            lower: mf,
        })
    }

    /// Sensor-uncertainty FOU (`x_bw`): the principal MF blurred along x by +/- `d`. The
    /// upper MF is the principal one widened by `d` on each side, the lower one narrowed by
    /// `d` (its peak drops if the flat top is narrower than 2d). Vertical edges (`a == b` or
    /// `c == d`, the shoulders at a domain edge) stay where they are, and there the lower MF
    /// keeps its full height: `triangle(16, 16, 20)` blurred by 0.75 gives upper
    /// `trapezoid(16, 16, 16.75, 20.75)` and lower `trapezoid(16, 16, 16, 19.25)`. Supported for triangle,
    /// trapezoid, Gaussian (giving the uncertain-mean Gaussian [m - d, m + d]), two-sided
    /// Gaussian, sigmoid and crisp shapes.
    ///
    /// # Errors
    /// [`Error::InvalidFou`] if `d` is negative or not finite, if the shape cannot be blurred,
    /// or if the narrowed lower MF would vanish (2d at least the width of the shape).
    ///
    /// ```
    /// use it2fuzzy::{It2Set, Mf};
    /// // Case Study I, distance +/- 0.75 m: "short" around 20 m.
    /// let short = It2Set::blurred("short", Mf::triangle(16.0, 20.0, 24.0), 0.75)?;
    /// assert_eq!(short.upper(), &Mf::trapezoid(16.0 - 0.75, 19.25, 20.75, 24.75));
    /// assert_eq!(short.membership(20.0).lower, 0.8125);
    /// # Ok::<(), it2fuzzy::Error>(())
    /// ```
    pub fn blurred(name: impl Into<String>, mf: Mf, d: f64) -> Result<Self, Error> {
        let name = name.into();
        let fou = |reason: String| Error::InvalidFou {
            set: name.clone(),
            reason,
        };
        if !(d.is_finite() && d >= 0.0) {
            return Err(fou(format!("blur width must be finite and >= 0, got {d}")));
        }
        mf.validate().map_err(|reason| Error::InvalidMembership {
            set: name.clone(),
            bound: "mf",
            reason,
        })?;
        if d == 0.0 {
            return It2Set::type1(name, mf);
        }
        let (upper, lower) = match mf {
            Mf::Triangle { a, b, c, height } => {
                blur_trapezoid(a, b, b, c, height, d).map_err(fou)?
            }
            Mf::Trapezoid {
                a,
                b,
                c,
                d: dd,
                height,
            } => blur_trapezoid(a, b, c, dd, height, d).map_err(fou)?,
            Mf::Gaussian {
                mean,
                sigma,
                height,
            } => (
                Mf::Gaussian2 {
                    m1: mean - d,
                    s1: sigma,
                    m2: mean + d,
                    s2: sigma,
                    height,
                },
                Mf::Gaussian2 {
                    m1: mean + d,
                    s1: sigma,
                    m2: mean - d,
                    s2: sigma,
                    height,
                },
            ),
            Mf::Gaussian2 {
                m1,
                s1,
                m2,
                s2,
                height,
            } => (
                Mf::Gaussian2 {
                    m1: m1 - d,
                    s1,
                    m2: m2 + d,
                    s2,
                    height,
                },
                // With m1 + d > m2 - d this is the minimum of the flanks: still exact.
                Mf::Gaussian2 {
                    m1: m1 + d,
                    s1,
                    m2: m2 - d,
                    s2,
                    height,
                },
            ),
            Mf::Sigmoid { a, c, height } => {
                let shift = if a > 0.0 { d } else { -d };
                (
                    Mf::Sigmoid {
                        a,
                        c: c - shift,
                        height,
                    },
                    Mf::Sigmoid {
                        a,
                        c: c + shift,
                        height,
                    },
                )
            }
            Mf::Crisp { lo, hi, height } => {
                if hi - lo <= 2.0 * d {
                    return Err(fou(format!(
                        "crisp interval [{lo}, {hi}] is not wider than 2 * {d}"
                    )));
                }
                (
                    Mf::Crisp {
                        lo: lo - d,
                        hi: hi + d,
                        height,
                    },
                    Mf::Crisp {
                        lo: lo + d,
                        hi: hi - d,
                        height,
                    },
                )
            }
            other => {
                return Err(fou(format!(
                    "blur is not defined for shape {}; give upper and lower explicitly",
                    other.shape_name()
                )));
            }
        };
        It2Set::new(name, upper, lower)
    }

    /// Linguistic-uncertainty FOU (`mu_bw`): upper = `mf`, lower = the same shape with peak
    /// `lower_height` (< the upper height).
    ///
    /// # Errors
    /// As [`It2Set::new`].
    pub fn scaled(name: impl Into<String>, mf: Mf, lower_height: f64) -> Result<Self, Error> {
        let lower = mf.clone().with_height(lower_height);
        It2Set::new(name, mf, lower)
    }

    /// Gaussian with uncertain mean in [m1, m2] and fixed sigma (Table 6.1): upper is 1 on
    /// [m1, m2] with Gaussian flanks, lower is min(g(m1), g(m2)).
    ///
    /// The lower MF is stored as `Mf::Gaussian2 { m1: m2, m2: m1, .. }` (means swapped),
    /// which [`Mf::Gaussian2`] defines as the minimum of the two Gaussians.
    ///
    /// # Errors
    /// [`Error::InvalidMembership`] if m1 > m2 or sigma <= 0.
    pub fn gaussian_uncertain_mean(
        name: impl Into<String>,
        m1: f64,
        m2: f64,
        sigma: f64,
    ) -> Result<Self, Error> {
        let name = name.into();
        let upper = Mf::gaussian2(m1, sigma, m2, sigma);
        upper
            .validate()
            .map_err(|reason| Error::InvalidMembership {
                set: name.clone(),
                bound: "upper",
                reason,
            })?;
        let lower = Mf::gaussian2(m2, sigma, m1, sigma);
        It2Set::new(name, upper, lower)
    }

    /// Gaussian with fixed mean and uncertain sigma in [s1, s2] (s1 <= s2): upper uses s2,
    /// lower uses s1.
    ///
    /// # Errors
    /// [`Error::InvalidMembership`] if a sigma is not > 0, [`Error::LowerAboveUpper`] if
    /// s1 > s2.
    pub fn gaussian_uncertain_sigma(
        name: impl Into<String>,
        mean: f64,
        s1: f64,
        s2: f64,
    ) -> Result<Self, Error> {
        It2Set::new(name, Mf::gaussian(mean, s2), Mf::gaussian(mean, s1))
    }

    /// Returns the set with its lower MF's peak scaled to `lower_height` (combine with
    /// [`It2Set::blurred`] to get both kinds of FOU).
    ///
    /// # Errors
    /// As [`It2Set::new`].
    pub fn with_lower_height(self, lower_height: f64) -> Result<Self, Error> {
        let scale = lower_height / self.lower.height();
        let lower = self.lower.clone().with_height(self.lower.height() * scale);
        It2Set::new(self.name, self.upper, lower)
    }

    /// The set's name (a linguistic term such as `"close"`).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The upper membership function.
    pub fn upper(&self) -> &Mf {
        &self.upper
    }
    /// The lower membership function.
    pub fn lower(&self) -> &Mf {
        &self.lower
    }
    /// True if lower == upper (a type-1 set).
    pub fn is_type1(&self) -> bool {
        self.upper == self.lower
    }

    /// Membership interval of `x`.
    #[inline]
    pub fn membership(&self, x: f64) -> Interval {
        Interval {
            lower: self.lower.eval(x),
            upper: self.upper.eval(x),
        }
    }

    /// Samples the set on `n` evenly spaced points of `[lo, hi]` for plotting: returns
    /// `(x, lower, upper)`.
    pub fn sample(&self, lo: f64, hi: f64, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let n = n.max(2);
        let xs: Vec<f64> = (0..n).map(|i| grid_point(lo, hi, n, i)).collect();
        let mut lower = Vec::with_capacity(n);
        let mut upper = Vec::with_capacity(n);
        for &x in &xs {
            let m = self.membership(x);
            lower.push(m.lower);
            upper.push(m.upper);
        }
        (xs, lower, upper)
    }
}

/// The i-th of n evenly spaced points on [lo, hi], exact at both ends.
#[inline]
pub(crate) fn grid_point(lo: f64, hi: f64, n: usize, i: usize) -> f64 {
    if i + 1 == n {
        hi
    } else {
        lo + (hi - lo) * (i as f64) / ((n - 1) as f64)
    }
}

/// Blurs a trapezoid [a, b, c, d] (a triangle when b == c) by +/- w along x.
fn blur_trapezoid(a: f64, b: f64, c: f64, d: f64, h: f64, w: f64) -> Result<(Mf, Mf), String> {
    // Vertical edges are shoulders: they stay put in both bounds.
    let left_vertical = a == b;
    let right_vertical = c == d;
    if left_vertical && right_vertical {
        let box_ = Mf::Trapezoid {
            a,
            b,
            c,
            d,
            height: h,
        };
        return Ok((box_.clone(), box_));
    }
    let (ua, ub) = if left_vertical {
        (a, b)
    } else {
        (a - w, b - w)
    };
    let (uc, ud) = if right_vertical {
        (c, d)
    } else {
        (c + w, d + w)
    };
    let upper = Mf::Trapezoid {
        a: ua,
        b: ub,
        c: uc,
        d: ud,
        height: h,
    };
    // At a shoulder the lower MF keeps its full height at the edge (no uncertainty at the
    // decisive end point, section 6.5) and only the sloped side moves in.
    let (la, lb, lc, ld) = if left_vertical {
        (a, b, (c - w).max(b), d - w)
    } else if right_vertical {
        (a + w, (b + w).min(c), c, d)
    } else {
        (a + w, b + w, c - w, d - w)
    };
    if la >= ld {
        return Err(format!(
            "blurring [{a}, {b}, {c}, {d}] by {w} leaves no lower membership function"
        ));
    }
    let lower = if lb <= lc {
        Mf::Trapezoid {
            a: la,
            b: lb,
            c: lc,
            d: ld,
            height: h,
        }
    } else {
        // The shifted flanks cross below the top: a triangle with a lower peak.
        // Rising: h (x - la) / (lb - la); falling: h (ld - x) / (ld - lc).
        let rise = lb - la;
        let fall = ld - lc;
        let x = if rise == 0.0 {
            la
        } else if fall == 0.0 {
            ld
        } else {
            (la * fall + ld * rise) / (rise + fall)
        };
        let peak = if rise == 0.0 {
            h * (ld - x) / fall
        } else {
            h * (x - la) / rise
        };
        Mf::Triangle {
            a: la,
            b: x,
            c: ld,
            height: peak.min(h),
        }
    };
    Ok((upper, lower))
}

/// Checks lower <= upper (with a 1e-9 tolerance) over the characteristic range of both MFs.
fn check_lower_below_upper(name: &str, upper: &Mf, lower: &Mf) -> Result<(), Error> {
    let mut probes: Vec<f64> = Vec::new();
    key_points(upper, &mut probes);
    key_points(lower, &mut probes);
    probes.retain(|x| x.is_finite());
    probes.sort_by(f64::total_cmp);
    probes.dedup();
    let piecewise = upper.is_piecewise_linear() && lower.is_piecewise_linear();
    let mut xs = probes.clone();
    let (Some(&first), Some(&last)) = (probes.first(), probes.last()) else {
        return Ok(());
    };
    // Between and around the key points: midpoints for piecewise-linear pairs (they are
    // linear there), a dense sweep otherwise.
    for w in probes.windows(2) {
        if piecewise {
            xs.push(0.5 * (w[0] + w[1]));
        } else {
            for k in 1..64 {
                xs.push(w[0] + (w[1] - w[0]) * f64::from(k) / 64.0);
            }
        }
    }
    let span = (last - first).max(1.0);
    xs.push(first - span);
    xs.push(last + span);
    for x in xs {
        let (l, u) = (lower.eval(x), upper.eval(x));
        if l > u + 1e-9 {
            return Err(Error::LowerAboveUpper {
                set: name.to_string(),
                x,
                lower: l,
                upper: u,
            });
        }
    }
    Ok(())
}

/// Characteristic abscissae of an MF (breakpoints, centres, +/- several widths).
fn key_points(mf: &Mf, out: &mut Vec<f64>) {
    match *mf {
        Mf::Triangle { a, b, c, .. } => out.extend([a, b, c]),
        Mf::Trapezoid { a, b, c, d, .. } => out.extend([a, b, c, d]),
        Mf::Crisp { lo, hi, .. } => out.extend([lo, hi]),
        Mf::Piecewise { ref points } => out.extend(points.iter().map(|p| p.0)),
        Mf::Gaussian { mean, sigma, .. } => {
            out.extend((-8..=8).map(|k| mean + f64::from(k) * sigma));
        }
        Mf::Gaussian2 { m1, s1, m2, s2, .. } => {
            out.extend((0..=8).map(|k| m1 - f64::from(k) * s1));
            out.extend((0..=8).map(|k| m2 + f64::from(k) * s2));
            out.extend([m1, m2]);
        }
        Mf::Bell { a, c, .. } => out.extend((-10..=10).map(|k| c + f64::from(k) * a.abs())),
        Mf::Sigmoid { a, c, .. } => out.extend((-40..=40).map(|k| c + f64::from(k) / a.abs())),
    }
}
