//! Type reducers on sampled IT2 sets, and the exact centroid of piecewise-linear ones.
//!
//! Every discrete reducer takes the grid `x` (strictly increasing), the lower memberships
//! and the upper memberships (0 <= lower <= upper), and returns `(cL, cR)`, or `None` when
//! the upper memberships are all zero. Switch points are counts: for cL, the first `k`
//! points take their upper membership and the rest their lower one (eq 5.6); for cR the
//! first `k` take the lower and the rest the upper.

/// Index range `[first, last]` of the points with positive upper membership.
#[inline]
fn support(upper: &[f64]) -> Option<(usize, usize)> {
    let first = upper.iter().position(|&u| u > 0.0)?;
    let last = upper.iter().rposition(|&u| u > 0.0)?;
    Some((first, last))
}

/// Number of grid points with x <= c.
#[inline]
fn count_le(x: &[f64], c: f64) -> usize {
    x.partition_point(|&xi| xi <= c)
}

/// The points with positive upper membership, as sub-slices (outside them lower = upper = 0
/// and the points carry no weight in any centroid).
#[inline]
fn trim<'a>(
    x: &'a [f64],
    lower: &'a [f64],
    upper: &'a [f64],
) -> Option<(&'a [f64], &'a [f64], &'a [f64])> {
    let (first, last) = support(upper)?;
    Some((&x[first..=last], &lower[first..=last], &upper[first..=last]))
}

/// Karnik-Mendel (Karnik & Mendel 2001). Allocates a prefix-sum buffer; see
/// [`karnik_mendel_in`] for the allocation-free form.
pub fn karnik_mendel(x: &[f64], lower: &[f64], upper: &[f64]) -> Option<(f64, f64)> {
    karnik_mendel_in(x, lower, upper, &mut Vec::new())
}

/// Karnik-Mendel with a caller-provided buffer (grown to 4 (N + 1) values if shorter).
///
/// The iteration is the classic one: start from the centroid of (lower + upper) / 2, put the
/// switch point where the centroid lies, recompute, stop when the switch point repeats. Each
/// centroid is read from prefix sums built in one pass, so every iteration costs O(log N)
/// and no stale sum can carry over between iterations (a popular C implementation forgets to
/// reset its sums).
pub fn karnik_mendel_in(
    x: &[f64],
    lower: &[f64],
    upper: &[f64],
    buf: &mut Vec<f64>,
) -> Option<(f64, f64)> {
    let (x, lower, upper) = trim(x, lower, upper)?;
    let n = x.len();
    if buf.len() < 4 * (n + 1) {
        buf.resize(4 * (n + 1), 0.0);
    }
    // Interleaved prefix sums over the first k points: [sum u, sum x u, sum l, sum x l].
    let p = &mut buf[..4 * (n + 1)];
    let (mut su, mut sxu, mut sl, mut sxl) = (0.0, 0.0, 0.0, 0.0);
    p[..4].fill(0.0);
    for i in 0..n {
        su += upper[i];
        sxu += x[i] * upper[i];
        sl += lower[i];
        sxl += x[i] * lower[i];
        p[4 * i + 4..4 * i + 8].copy_from_slice(&[su, sxu, sl, sxl]);
    }
    let p = &*p;
    let pu = |k: usize| p[4 * k];
    let pxu = |k: usize| p[4 * k + 1];
    let pl = |k: usize| p[4 * k + 2];
    let pxl = |k: usize| p[4 * k + 3];
    let (tu, txu, tl, txl) = (su, sxu, sl, sxl);
    let c0 = (txu + txl) / (tu + tl);
    // cL: the first k points take upper. k >= 1 keeps the denominator positive (point 0 has
    // upper > 0 after trimming).
    let left = |k: usize| (pxu(k) + (txl - pxl(k))) / (pu(k) + (tl - pl(k)));
    let mut k = count_le(x, c0).max(1);
    let mut cl = left(k);
    for _ in 0..=n {
        let k2 = count_le(x, cl).max(1);
        if k2 == k {
            break;
        }
        k = k2;
        cl = left(k);
    }
    // cR: the first k points take lower; k <= n - 1 keeps the last point (upper > 0) upper.
    let right = |k: usize| (pxl(k) + (txu - pxu(k))) / (pl(k) + (tu - pu(k)));
    let mut k = count_le(x, c0).min(n - 1);
    let mut cr = right(k);
    for _ in 0..=n {
        let k2 = count_le(x, cr).min(n - 1);
        if k2 == k {
            break;
        }
        k = k2;
        cr = right(k);
    }
    Some((cl, cr))
}

/// Centroid with the first `k` points weighted by `a` and the rest by `b`.
#[cfg(test)]
fn switched(x: &[f64], a: &[f64], b: &[f64], k: usize) -> f64 {
    let mut num = 0.0;
    let mut den = 0.0;
    for i in 0..k {
        num += x[i] * a[i];
        den += a[i];
    }
    for i in k..x.len() {
        num += x[i] * b[i];
        den += b[i];
    }
    num / den
}

/// Enhanced Karnik-Mendel (Wu & Mendel 2009): starts at k = N/2.4 (cL) and N/1.7 (cR) and
/// updates the sums incrementally over the points whose weight switches. One index
/// convention (counts) throughout; pyit2fls mixes two and is off by up to 0.58.
pub fn enhanced_karnik_mendel(x: &[f64], lower: &[f64], upper: &[f64]) -> Option<(f64, f64)> {
    let (x, lower, upper) = trim(x, lower, upper)?;
    let n = x.len();
    let (first, last) = (0, n - 1);
    // cL.
    let mut k = ((n as f64 / 2.4).round() as usize).clamp(first + 1, n);
    let mut a = 0.0;
    let mut b = 0.0;
    for i in 0..k {
        a += x[i] * upper[i];
        b += upper[i];
    }
    for i in k..n {
        a += x[i] * lower[i];
        b += lower[i];
    }
    let mut cl = a / b;
    for _ in 0..=n {
        let k2 = count_le(x, cl).clamp(first + 1, n);
        if k2 == k {
            break;
        }
        let (lo, hi, s) = if k2 > k { (k, k2, 1.0) } else { (k2, k, -1.0) };
        let mut da = 0.0;
        let mut db = 0.0;
        for i in lo..hi {
            let d = upper[i] - lower[i];
            da += x[i] * d;
            db += d;
        }
        a += s * da;
        b += s * db;
        k = k2;
        cl = a / b;
    }
    // cR.
    let mut k = ((n as f64 / 1.7).round() as usize).min(last);
    let mut a = 0.0;
    let mut b = 0.0;
    for i in 0..k {
        a += x[i] * lower[i];
        b += lower[i];
    }
    for i in k..n {
        a += x[i] * upper[i];
        b += upper[i];
    }
    let mut cr = a / b;
    for _ in 0..=n {
        let k2 = count_le(x, cr).min(last);
        if k2 == k {
            break;
        }
        let (lo, hi, s) = if k2 > k { (k, k2, 1.0) } else { (k2, k, -1.0) };
        let mut da = 0.0;
        let mut db = 0.0;
        for i in lo..hi {
            let d = upper[i] - lower[i];
            da += x[i] * d;
            db += d;
        }
        // Moving the switch right turns upper weights into lower ones.
        a -= s * da;
        b -= s * db;
        k = k2;
        cr = a / b;
    }
    Some((cl, cr))
}

/// EIASC (Wu & Nie 2011): starts from the all-lower centroid and switches one point at a
/// time from the end until the stop condition holds.
pub fn eiasc(x: &[f64], lower: &[f64], upper: &[f64]) -> Option<(f64, f64)> {
    let (x, lower, upper) = trim(x, lower, upper)?;
    let n = x.len();
    let mut a0 = 0.0;
    let mut b0 = 0.0;
    for i in 0..n {
        a0 += x[i] * lower[i];
        b0 += lower[i];
    }
    // cL: switch points 0, 1, 2, ... to upper.
    let (mut a, mut b) = (a0, b0);
    let mut cl = f64::NAN;
    let mut k = 0;
    while k < n {
        let d = upper[k] - lower[k];
        a += x[k] * d;
        b += d;
        k += 1;
        if b > 0.0 {
            cl = a / b;
            if k == n || cl <= x[k] {
                break;
            }
        }
    }
    // cR: switch points n-1, n-2, ... to upper.
    let (mut a, mut b) = (a0, b0);
    let mut cr = f64::NAN;
    let mut k = n;
    while k > 0 {
        k -= 1;
        let d = upper[k] - lower[k];
        a += x[k] * d;
        b += d;
        if b > 0.0 {
            cr = a / b;
            if k == 0 || cr >= x[k - 1] {
                break;
            }
        }
    }
    Some((cl, cr))
}

/// Nie-Tan (Nie & Tan 2008): the centroid of the average of lower and upper.
pub fn nie_tan(x: &[f64], lower: &[f64], upper: &[f64]) -> Option<f64> {
    let (x, lower, upper) = trim(x, lower, upper)?;
    let mut num = 0.0;
    let mut den = 0.0;
    for i in 0..x.len() {
        let t = lower[i] + upper[i];
        num += x[i] * t;
        den += t;
    }
    Some(num / den)
}

/// Reference: the minimum and maximum of the centroid over every switch point (eq 5.6),
/// from prefix sums in O(N). KM, EKM and EIASC must agree with it.
pub fn exhaustive(x: &[f64], lower: &[f64], upper: &[f64]) -> Option<(f64, f64)> {
    support(upper)?;
    let n = x.len();
    let (mut txl, mut tl, mut txu, mut tu) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..n {
        txl += x[i] * lower[i];
        tl += lower[i];
        txu += x[i] * upper[i];
        tu += upper[i];
    }
    let mut cl = f64::INFINITY;
    let mut cr = f64::NEG_INFINITY;
    // Prefix sums over the first k points.
    let (mut pxu, mut pu, mut pxl, mut pl) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..=n {
        let den_l = pu + (tl - pl);
        if den_l > 0.0 {
            cl = cl.min((pxu + (txl - pxl)) / den_l);
        }
        let den_r = pl + (tu - pu);
        if den_r > 0.0 {
            cr = cr.max((pxl + (txu - pxu)) / den_r);
        }
        if k < n {
            pxu += x[k] * upper[k];
            pu += upper[k];
            pxl += x[k] * lower[k];
            pl += lower[k];
        }
    }
    Some((cl, cr))
}

/// One segment of a piecewise-linear IT2 set: on `[x0, x1]` the lower membership goes
/// linearly from `l0` to `l1` and the upper from `u0` to `u1`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Segment {
    /// Left end.
    pub x0: f64,
    /// Right end (> x0).
    pub x1: f64,
    /// Lower membership at x0 (right limit).
    pub l0: f64,
    /// Lower membership at x1 (left limit).
    pub l1: f64,
    /// Upper membership at x0 (right limit).
    pub u0: f64,
    /// Upper membership at x1 (left limit).
    pub u1: f64,
}

/// Exact continuous centroid `(cL, cR)` of a piecewise-linear IT2 set given as contiguous
/// segments (left to right). `None` if the upper membership has zero area.
///
/// cL is the root of phi(xi) = integral of (x - xi) times [upper left of xi, lower right of
/// xi]; phi is non-increasing (phi' = -D, D the denominator) and, on each segment, a cubic in
/// xi. The segment where phi changes sign is found from cumulative integrals and the cubic's
/// root there is solved to machine precision (safeguarded Newton). cR likewise.
pub fn exact_centroid(segments: &[Segment]) -> Option<(f64, f64)> {
    let (mut tl, mut txl, mut tu, mut txu) = (0.0, 0.0, 0.0, 0.0);
    for s in segments {
        let (il, ixl) = integrals(s.x0, s.x1, s.l0, s.l1);
        let (iu, ixu) = integrals(s.x0, s.x1, s.u0, s.u1);
        tl += il;
        txl += ixl;
        tu += iu;
        txu += ixu;
    }
    if tu.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let cl = exact_end(segments, tl, txl, true);
    let cr = exact_end(segments, tu, txu, false);
    Some((cl, cr))
}

/// Integral of a linear function from y0 to y1 on [x0, x1], and of x times it.
#[inline]
fn integrals(x0: f64, x1: f64, y0: f64, y1: f64) -> (f64, f64) {
    let w = x1 - x0;
    let i = 0.5 * w * (y0 + y1);
    let ix = x0 * i + w * w * (y0 + 2.0 * y1) / 6.0;
    (i, ix)
}

/// cL (`left == true`: upper weights left of the switch) or cR (lower weights left).
/// `t`, `tx`: total area and first moment of the function used right of the switch.
fn exact_end(segments: &[Segment], t_right: f64, tx_right: f64, left: bool) -> f64 {
    // A(xi) = integral up to xi of the "left" function minus the "right" function, and the
    // same for the first moment; phi(xi) = [Ax(xi) + tx_right] - xi [A(xi) + t_right].
    let mut a = 0.0;
    let mut ax = 0.0;
    for s in segments {
        let (p0, p1, q0, q1) = if left {
            (s.u0, s.u1, s.l0, s.l1)
        } else {
            (s.l0, s.l1, s.u0, s.u1)
        };
        let w = s.x1 - s.x0;
        let phi0 = ax + tx_right - s.x0 * (a + t_right);
        let (ip, ixp) = integrals(s.x0, s.x1, p0, p1);
        let (iq, ixq) = integrals(s.x0, s.x1, q0, q1);
        let a1 = a + ip - iq;
        let ax1 = ax + ixp - ixq;
        let phi1 = ax1 + tx_right - s.x1 * (a1 + t_right);
        if phi1 < 0.0 && phi0 >= 0.0 {
            // On t in [0, w]: phi(t) = phi0 - B t - (e / 2) t^2 - (g / 6) t^3 with
            // B = a + t_right, e = p0 - q0, g = (p1 - p0 - q1 + q0) / w.
            let bb = a + t_right;
            let e = p0 - q0;
            let g = ((p1 - q1) - (p0 - q0)) / w;
            let f = |t: f64| phi0 - bb * t - 0.5 * e * t * t - g * t * t * t / 6.0;
            let df = |t: f64| -(bb + e * t + 0.5 * g * t * t);
            return s.x0 + monotone_root(f, df, 0.0, w, phi0, phi1);
        }
        a = a1;
        ax = ax1;
    }
    // phi never went negative: the whole weight sits at the right end.
    segments.last().map_or(f64::NAN, |s| s.x1)
}

/// Root of a non-increasing function on [lo, hi] with f(lo) >= 0 > f(hi).
fn monotone_root(
    f: impl Fn(f64) -> f64,
    df: impl Fn(f64) -> f64,
    mut lo: f64,
    mut hi: f64,
    f_lo: f64,
    f_hi: f64,
) -> f64 {
    if f_lo == 0.0 {
        return lo;
    }
    // Start from the secant point, then Newton steps kept inside the bracket.
    let mut t = lo + (hi - lo) * f_lo / (f_lo - f_hi);
    for _ in 0..100 {
        let v = f(t);
        if v == 0.0 {
            return t;
        }
        if v > 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        let d = df(t);
        let mut next = if d < 0.0 { t - v / d } else { f64::NAN };
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if (next - t).abs() <= 1e-15 * (1.0 + t.abs()) || hi - lo <= 1e-15 * (1.0 + hi.abs()) {
            return next;
        }
        t = next;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_point_gives_that_point() {
        let x = [0.0, 1.0, 2.0, 3.0];
        let l = [0.0; 4];
        let u = [0.0, 0.0, 0.7, 0.0];
        for r in [karnik_mendel, enhanced_karnik_mendel, eiasc, exhaustive] {
            assert_eq!(r(&x, &l, &u), Some((2.0, 2.0)));
        }
    }

    #[test]
    fn km_fixed_point_is_a_switched_centroid() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let l = [0.1, 0.2, 0.0, 0.3, 0.0];
        let u = [0.5, 0.9, 0.4, 0.8, 0.2];
        let (cl, cr) = karnik_mendel(&x, &l, &u).unwrap();
        let best_l = (0..=5)
            .map(|k| switched(&x, &u, &l, k))
            .fold(f64::INFINITY, f64::min);
        let best_r = (0..=5)
            .map(|k| switched(&x, &l, &u, k))
            .fold(f64::NEG_INFINITY, f64::max);
        assert!((cl - best_l).abs() < 1e-12 && (cr - best_r).abs() < 1e-12);
    }

    #[test]
    fn zero_upper_is_none() {
        let x = [0.0, 1.0];
        let z = [0.0, 0.0];
        assert_eq!(karnik_mendel(&x, &z, &z), None);
        assert_eq!(
            exact_centroid(&[Segment {
                x0: 0.0,
                x1: 1.0,
                ..Segment::default()
            }]),
            None
        );
    }

    #[test]
    fn exact_box_centroid() {
        // Upper = 1 on [0, 1], lower = 0: cL -> 0, cR -> 1 (limits of embedded sets).
        let s = [Segment {
            x0: 0.0,
            x1: 1.0,
            l0: 0.0,
            l1: 0.0,
            u0: 1.0,
            u1: 1.0,
        }];
        let (cl, cr) = exact_centroid(&s).unwrap();
        assert!(cl.abs() < 1e-12 && (cr - 1.0).abs() < 1e-12, "{cl} {cr}");
        // Type-1 triangle 0..1..2 has centroid 1.
        let t = [
            Segment {
                x0: 0.0,
                x1: 1.0,
                l0: 0.0,
                l1: 1.0,
                u0: 0.0,
                u1: 1.0,
            },
            Segment {
                x0: 1.0,
                x1: 2.0,
                l0: 1.0,
                l1: 0.0,
                u0: 1.0,
                u1: 0.0,
            },
        ];
        let (cl, cr) = exact_centroid(&t).unwrap();
        assert!(
            (cl - 1.0).abs() < 1e-12 && (cr - 1.0).abs() < 1e-12,
            "{cl} {cr}"
        );
    }
}
