//! Type-1 membership functions: the building blocks of the upper and lower bounds of a set.

/// A type-1 membership function mu(x) in [0, height].
///
/// Variants are plain data; [`Mf::validate`] (called by every [`It2Set`](crate::It2Set)
/// constructor) checks the parameters, so a set built from an invalid shape is an error, not
/// a panic. `height` is the peak value, in (0, 1]; the constructors use 1.
///
/// Edges: a vertical edge (`a == b` for a triangle or trapezoid, or the ends of a crisp
/// interval) belongs to the set, so `triangle(16, 16, 20)` is 1 at x = 16: that is how a
/// *shoulder* at the edge of a domain is written. Values never exceed `height`, also at the
/// trap `x == b == c` of a triangular trapezoid.
#[derive(Clone, Debug, PartialEq)]
pub enum Mf {
    /// Triangle with feet `a`, `c` and peak `b` (a <= b <= c).
    Triangle {
        /// Left foot.
        a: f64,
        /// Peak.
        b: f64,
        /// Right foot.
        c: f64,
        /// Peak value, in (0, 1].
        height: f64,
    },
    /// Trapezoid rising on a..b, flat (= height) on b..c, falling on c..d (a <= b <= c <= d).
    Trapezoid {
        /// Left foot.
        a: f64,
        /// Left shoulder.
        b: f64,
        /// Right shoulder.
        c: f64,
        /// Right foot.
        d: f64,
        /// Plateau value, in (0, 1].
        height: f64,
    },
    /// Gaussian `height * exp(-(x - mean)^2 / (2 sigma^2))`, sigma > 0.
    Gaussian {
        /// Centre.
        mean: f64,
        /// Standard deviation, > 0.
        sigma: f64,
        /// Peak value, in (0, 1].
        height: f64,
    },
    /// Two-sided Gaussian: `height * min(L(x), R(x))` with L the left flank of a Gaussian
    /// (m1, s1) (1 right of m1) and R the right flank of a Gaussian (m2, s2) (1 left of m2).
    /// For m1 <= m2 this is MATLAB's `gauss2mf` (plateau on [m1, m2]); for m1 > m2 it is the
    /// minimum of the two Gaussians, the lower MF of a Gaussian with uncertain mean (Table
    /// 6.1). (MATLAB multiplies the flanks when m1 > m2; the minimum is what Table 6.1 uses.)
    Gaussian2 {
        /// Left centre.
        m1: f64,
        /// Left standard deviation, > 0.
        s1: f64,
        /// Right centre.
        m2: f64,
        /// Right standard deviation, > 0.
        s2: f64,
        /// Plateau value, in (0, 1].
        height: f64,
    },
    /// Generalized bell `height / (1 + |(x - c) / a|^(2 b))`, a != 0, b > 0.
    Bell {
        /// Half width (where mu = height / 2).
        a: f64,
        /// Slope exponent, > 0.
        b: f64,
        /// Centre.
        c: f64,
        /// Peak value, in (0, 1].
        height: f64,
    },
    /// Sigmoid `height / (1 + exp(-a (x - c)))`: rising for a > 0, falling for a < 0.
    Sigmoid {
        /// Slope at the crossover, != 0.
        a: f64,
        /// Crossover point (mu = height / 2).
        c: f64,
        /// Limit value, in (0, 1].
        height: f64,
    },
    /// Piecewise-linear through `points` (x non-decreasing, mu in [0, 1]); held constant at
    /// the end values outside the first and last x. Two points at the same x make a jump;
    /// at the jump the larger value counts (like the closed ends of a crisp interval).
    Piecewise {
        /// Breakpoints `(x, mu)`, at least two, x non-decreasing.
        points: Vec<(f64, f64)>,
    },
    /// Crisp interval: `height` on [lo, hi], 0 elsewhere. A hard threshold such as Case
    /// Study V's "battery below 10%" (a type-1 set with no FOU).
    Crisp {
        /// Lower end (included).
        lo: f64,
        /// Upper end (included).
        hi: f64,
        /// Value inside, in (0, 1].
        height: f64,
    },
}

impl Mf {
    /// Triangle [a, b, c] with height 1.
    pub fn triangle(a: f64, b: f64, c: f64) -> Self {
        Mf::Triangle {
            a,
            b,
            c,
            height: 1.0,
        }
    }
    /// Trapezoid [a, b, c, d] with height 1.
    pub fn trapezoid(a: f64, b: f64, c: f64, d: f64) -> Self {
        Mf::Trapezoid {
            a,
            b,
            c,
            d,
            height: 1.0,
        }
    }
    /// Gaussian with height 1.
    pub fn gaussian(mean: f64, sigma: f64) -> Self {
        Mf::Gaussian {
            mean,
            sigma,
            height: 1.0,
        }
    }
    /// Two-sided Gaussian with height 1.
    pub fn gaussian2(m1: f64, s1: f64, m2: f64, s2: f64) -> Self {
        Mf::Gaussian2 {
            m1,
            s1,
            m2,
            s2,
            height: 1.0,
        }
    }
    /// Generalized bell [a, b, c] with height 1.
    pub fn bell(a: f64, b: f64, c: f64) -> Self {
        Mf::Bell {
            a,
            b,
            c,
            height: 1.0,
        }
    }
    /// Sigmoid [a, c] with height 1.
    pub fn sigmoid(a: f64, c: f64) -> Self {
        Mf::Sigmoid { a, c, height: 1.0 }
    }
    /// Piecewise-linear through `points`.
    pub fn piecewise(points: impl Into<Vec<(f64, f64)>>) -> Self {
        Mf::Piecewise {
            points: points.into(),
        }
    }
    /// Crisp interval [lo, hi] with height 1.
    pub fn crisp(lo: f64, hi: f64) -> Self {
        Mf::Crisp {
            lo,
            hi,
            height: 1.0,
        }
    }

    /// The same shape with its peak value set to `height` (the `mu_bw` kind of FOU: a lower
    /// MF that is a lower copy of the upper one). A piecewise MF is scaled so its largest
    /// value becomes `height`.
    pub fn with_height(mut self, new_height: f64) -> Self {
        match &mut self {
            Mf::Triangle { height, .. }
            | Mf::Trapezoid { height, .. }
            | Mf::Gaussian { height, .. }
            | Mf::Gaussian2 { height, .. }
            | Mf::Bell { height, .. }
            | Mf::Sigmoid { height, .. }
            | Mf::Crisp { height, .. } => *height = new_height,
            Mf::Piecewise { points } => {
                let peak = points.iter().fold(0.0_f64, |m, p| m.max(p.1));
                if peak > 0.0 {
                    for p in points.iter_mut() {
                        p.1 *= new_height / peak;
                    }
                }
            }
        }
        self
    }

    /// The shape's name as used in TOML files (`"triangle"`, `"trapezoid"`, ...).
    pub fn shape_name(&self) -> &'static str {
        match self {
            Mf::Triangle { .. } => "triangle",
            Mf::Trapezoid { .. } => "trapezoid",
            Mf::Gaussian { .. } => "gaussian",
            Mf::Gaussian2 { .. } => "gaussian2",
            Mf::Bell { .. } => "bell",
            Mf::Sigmoid { .. } => "sigmoid",
            Mf::Piecewise { .. } => "piecewise",
            Mf::Crisp { .. } => "crisp",
        }
    }

    /// The peak value: `height`, or the largest breakpoint value of a piecewise MF.
    pub fn height(&self) -> f64 {
        match self {
            Mf::Triangle { height, .. }
            | Mf::Trapezoid { height, .. }
            | Mf::Gaussian { height, .. }
            | Mf::Gaussian2 { height, .. }
            | Mf::Bell { height, .. }
            | Mf::Sigmoid { height, .. }
            | Mf::Crisp { height, .. } => *height,
            Mf::Piecewise { points } => points.iter().fold(0.0_f64, |m, p| m.max(p.1)),
        }
    }

    /// Checks the parameters; returns a lowercase reason quoting the bad value.
    ///
    /// Per shape, the parameters are checked for finiteness (in declaration order), then
    /// the height, then the shape's own constraints; the first problem is returned.
    pub fn validate(&self) -> Result<(), String> {
        match *self {
            Mf::Triangle { a, b, c, height } => {
                finite(&[("a", a), ("b", b), ("c", c)])?;
                height_in_range(height)?;
                if !(a <= b && b <= c) {
                    return Err(format!("triangle needs a <= b <= c, got [{a}, {b}, {c}]"));
                }
                if a == c {
                    return Err(format!("triangle has zero width, got [{a}, {b}, {c}]"));
                }
            }
            Mf::Trapezoid { a, b, c, d, height } => {
                finite(&[("a", a), ("b", b), ("c", c), ("d", d)])?;
                height_in_range(height)?;
                if !(a <= b && b <= c && c <= d) {
                    return Err(format!(
                        "trapezoid needs a <= b <= c <= d, got [{a}, {b}, {c}, {d}]"
                    ));
                }
                if a == d {
                    return Err(format!(
                        "trapezoid has zero width, got [{a}, {b}, {c}, {d}]"
                    ));
                }
            }
            Mf::Gaussian {
                mean,
                sigma,
                height,
            } => {
                finite(&[("mean", mean), ("sigma", sigma)])?;
                height_in_range(height)?;
                if sigma <= 0.0 {
                    return Err(format!("gaussian sigma must be > 0, got {sigma}"));
                }
            }
            Mf::Gaussian2 {
                m1,
                s1,
                m2,
                s2,
                height,
            } => {
                finite(&[("m1", m1), ("s1", s1), ("m2", m2), ("s2", s2)])?;
                height_in_range(height)?;
                if s1 <= 0.0 || s2 <= 0.0 {
                    return Err(format!("gaussian2 sigmas must be > 0, got {s1} and {s2}"));
                }
            }
            Mf::Bell { a, b, c, height } => {
                finite(&[("a", a), ("b", b), ("c", c)])?;
                height_in_range(height)?;
                if a == 0.0 {
                    return Err("bell width a must be non-zero, got 0".to_string());
                }
                if b <= 0.0 {
                    return Err(format!("bell slope b must be > 0, got {b}"));
                }
            }
            Mf::Sigmoid { a, c, height } => {
                finite(&[("a", a), ("c", c)])?;
                height_in_range(height)?;
                if a == 0.0 {
                    return Err("sigmoid slope a must be non-zero, got 0".to_string());
                }
            }
            Mf::Piecewise { ref points } => validate_piecewise(points)?,
            Mf::Crisp { lo, hi, height } => {
                finite(&[("lo", lo), ("hi", hi)])?;
                height_in_range(height)?;
                if lo > hi {
                    return Err(format!("crisp interval needs lo <= hi, got [{lo}, {hi}]"));
                }
            }
        }
        Ok(())
    }

    /// Membership of `x`.
    ///
    /// ```
    /// use it2fuzzy::Mf;
    /// assert_eq!(Mf::triangle(0.0, 5.0, 10.0).eval(2.5), 0.5);
    /// assert_eq!(Mf::trapezoid(0.0, 4.0, 4.0, 8.0).with_height(0.8).eval(4.0), 0.8);
    /// ```
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        match *self {
            Mf::Triangle { a, b, c, height } => {
                if x < a || x > c {
                    0.0
                } else if x == b {
                    height
                } else if x < b {
                    height * (x - a) / (b - a)
                } else {
                    height * (c - x) / (c - b)
                }
            }
            Mf::Trapezoid { a, b, c, d, height } => {
                // The plateau test comes first so that x == b == c (and vertical edges) give
                // exactly `height`, never a ratio that rounds above it.
                if x >= b && x <= c {
                    height
                } else if x < a || x > d {
                    0.0
                } else if x < b {
                    height * (x - a) / (b - a)
                } else {
                    height * (d - x) / (d - c)
                }
            }
            Mf::Gaussian {
                mean,
                sigma,
                height,
            } => {
                let z = (x - mean) / sigma;
                height * (-0.5 * z * z).exp()
            }
            Mf::Gaussian2 {
                m1,
                s1,
                m2,
                s2,
                height,
            } => {
                let left = if x < m1 {
                    let z = (x - m1) / s1;
                    (-0.5 * z * z).exp()
                } else {
                    1.0
                };
                let right = if x > m2 {
                    let z = (x - m2) / s2;
                    (-0.5 * z * z).exp()
                } else {
                    1.0
                };
                height * left.min(right)
            }
            Mf::Bell { a, b, c, height } => height / (1.0 + ((x - c) / a).abs().powf(2.0 * b)),
            Mf::Sigmoid { a, c, height } => height / (1.0 + (-a * (x - c)).exp()),
            Mf::Piecewise { ref points } => piecewise_eval(points, x),
            Mf::Crisp { lo, hi, height } => {
                if x >= lo && x <= hi {
                    height
                } else {
                    0.0
                }
            }
        }
    }

    /// True for shapes that are piecewise linear (triangle, trapezoid, piecewise, crisp): the
    /// shapes the exact type reducer handles.
    pub fn is_piecewise_linear(&self) -> bool {
        matches!(
            self,
            Mf::Triangle { .. } | Mf::Trapezoid { .. } | Mf::Piecewise { .. } | Mf::Crisp { .. }
        )
    }

    /// The closed interval outside which mu is (numerically) zero, clipped to `[lo, hi]`.
    /// Gaussian, bell and sigmoid tails reach the whole domain.
    pub fn support_within(&self, lo: f64, hi: f64) -> (f64, f64) {
        let (s, e) = match *self {
            Mf::Triangle { a, c, .. } => (a, c),
            Mf::Trapezoid { a, d, .. } => (a, d),
            Mf::Crisp { lo, hi, .. } => (lo, hi),
            Mf::Piecewise { ref points } => {
                let first = points[0];
                let last = points[points.len() - 1];
                let s = if first.1 > 0.0 {
                    f64::NEG_INFINITY
                } else {
                    points.iter().find(|p| p.1 > 0.0).map_or(first.0, |_| {
                        // Last zero point before the first positive one.
                        let i = points.iter().position(|p| p.1 > 0.0).unwrap_or(0);
                        points[i.saturating_sub(1)].0
                    })
                };
                let e = if last.1 > 0.0 {
                    f64::INFINITY
                } else {
                    let j = points
                        .iter()
                        .rposition(|p| p.1 > 0.0)
                        .unwrap_or(points.len() - 1);
                    points[(j + 1).min(points.len() - 1)].0
                };
                (s, e)
            }
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        };
        (s.max(lo).min(hi), e.min(hi).max(lo))
    }

    /// Breakpoints of a piecewise-linear shape over `[lo, hi]`, as `(x, mu)` with x
    /// non-decreasing, starting at `lo` and ending at `hi`; a jump is two points with the same
    /// x (left value first). `None` for curved shapes.
    pub fn linear_pieces(&self, lo: f64, hi: f64) -> Option<Vec<(f64, f64)>> {
        let raw: Vec<(f64, f64)> = match *self {
            Mf::Triangle { a, b, c, height } => {
                let mut v = Vec::with_capacity(4);
                if a == b {
                    v.push((a, 0.0));
                    v.push((a, height));
                } else {
                    v.push((a, 0.0));
                    v.push((b, height));
                }
                if b == c {
                    v.push((c, height));
                    v.push((c, 0.0));
                } else {
                    v.push((c, 0.0));
                }
                v
            }
            Mf::Trapezoid { a, b, c, d, height } => {
                vec![(a, 0.0), (b, height), (c, height), (d, 0.0)]
            }
            Mf::Crisp {
                lo: l,
                hi: h,
                height,
            } => vec![(l, 0.0), (l, height), (h, height), (h, 0.0)],
            Mf::Piecewise { ref points } => points.clone(),
            _ => return None,
        };
        Some(clip_pieces(
            &raw,
            lo,
            hi,
            |x| self.eval_left(x),
            |x| self.eval_right(x),
        ))
    }

    /// Left limit of mu at x (differs from [`Mf::eval`] only at jumps).
    fn eval_left(&self, x: f64) -> f64 {
        match *self {
            Mf::Triangle { a, b, .. } if a == b && x == a => 0.0,
            Mf::Trapezoid { a, b, .. } if a == b && x == a => 0.0,
            Mf::Crisp { lo, .. } if x == lo => 0.0,
            Mf::Piecewise { ref points } => piecewise_side(points, x, true),
            _ => self.eval(x),
        }
    }

    /// Right limit of mu at x.
    fn eval_right(&self, x: f64) -> f64 {
        match *self {
            Mf::Triangle { b, c, .. } if b == c && x == c => 0.0,
            Mf::Trapezoid { c, d, .. } if c == d && x == c => 0.0,
            Mf::Crisp { hi, .. } if x == hi => 0.0,
            Mf::Piecewise { ref points } => piecewise_side(points, x, false),
            _ => self.eval(x),
        }
    }
}

/// Each named parameter is finite; the first that is not is reported.
fn finite(params: &[(&str, f64)]) -> Result<(), String> {
    for &(name, v) in params {
        if !v.is_finite() {
            return Err(format!("{name} must be finite, got {v}"));
        }
    }
    Ok(())
}

/// The peak value is in (0, 1].
fn height_in_range(h: f64) -> Result<(), String> {
    if h > 0.0 && h <= 1.0 {
        Ok(())
    } else {
        Err(format!("height must be in (0, 1], got {h}"))
    }
}

/// The checks of [`Mf::Piecewise`]: at least two points, each x finite and mu in [0, 1]
/// (point by point), x non-decreasing, not zero everywhere.
fn validate_piecewise(points: &[(f64, f64)]) -> Result<(), String> {
    if points.len() < 2 {
        return Err(format!(
            "piecewise needs at least 2 points, got {}",
            points.len()
        ));
    }
    for &(x, mu) in points {
        finite(&[("x", x)])?;
        if !(0.0..=1.0).contains(&mu) {
            return Err(format!(
                "piecewise mu must be in [0, 1], got {mu} at x = {x}"
            ));
        }
    }
    for w in points.windows(2) {
        if w[1].0 < w[0].0 {
            return Err(format!(
                "piecewise x must be non-decreasing, got {} after {}",
                w[1].0, w[0].0
            ));
        }
    }
    if points.iter().all(|p| p.1 == 0.0) {
        return Err("piecewise is zero everywhere".to_string());
    }
    Ok(())
}

/// Evaluates a piecewise-linear function (upper semicontinuous at jumps).
fn piecewise_eval(points: &[(f64, f64)], x: f64) -> f64 {
    let n = points.len();
    if x <= points[0].0 {
        // At x == first x several points may share it: take the largest.
        if x < points[0].0 {
            return points[0].1;
        }
    }
    if x >= points[n - 1].0 && x > points[n - 1].0 {
        return points[n - 1].1;
    }
    // First index with points[i].0 > x.
    let i = points.partition_point(|p| p.0 <= x);
    // Points with x exactly equal: indices j with points[j].0 == x.
    let mut best: Option<f64> = None;
    let mut j = i;
    while j > 0 && points[j - 1].0 == x {
        best = Some(best.map_or(points[j - 1].1, |b: f64| b.max(points[j - 1].1)));
        j -= 1;
    }
    if let Some(b) = best {
        return b;
    }
    let (x0, y0) = points[i - 1];
    let (x1, y1) = points[i];
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// One-sided limit of a piecewise-linear function at x.
pub(crate) fn piecewise_side(points: &[(f64, f64)], x: f64, left: bool) -> f64 {
    let n = points.len();
    if x < points[0].0 || (left && x == points[0].0) {
        return points[0].1;
    }
    if x > points[n - 1].0 || (!left && x == points[n - 1].0) {
        return points[n - 1].1;
    }
    let first_eq = points.partition_point(|p| p.0 < x);
    let after = points.partition_point(|p| p.0 <= x);
    if first_eq < after {
        // x is a breakpoint: left limit is the first point's value, right the last's.
        return if left {
            points[first_eq].1
        } else {
            points[after - 1].1
        };
    }
    let (x0, y0) = points[after - 1];
    let (x1, y1) = points[after];
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// Clips breakpoint list `raw` (already describing the function on its own span, with
/// constant extension outside) to `[lo, hi]`.
fn clip_pieces(
    raw: &[(f64, f64)],
    lo: f64,
    hi: f64,
    left: impl Fn(f64) -> f64,
    right: impl Fn(f64) -> f64,
) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(raw.len() + 2);
    out.push((lo, right(lo)));
    for &(x, y) in raw {
        if x > lo && x < hi {
            out.push((x, y));
        }
    }
    out.push((hi, left(hi)));
    // A jump exactly at lo or hi is invisible inside the domain; interior jumps keep both
    // points. Make sure the values at interior points with equal x are (left, right).
    let mut k = 1;
    while k + 1 < out.len() {
        if out[k].0 == out[k + 1].0 {
            let x = out[k].0;
            out[k].1 = left(x);
            // Drop middle duplicates (more than two points at one x).
            let mut m = k + 1;
            while m + 1 < out.len() - 1 && out[m + 1].0 == x {
                m += 1;
            }
            out[m].1 = right(x);
            out.drain(k + 1..m);
            k += 2;
        } else {
            k += 1;
        }
    }
    out
}
