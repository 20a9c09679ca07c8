//! Round tick positions, their labels, numbers as SVG text, and the series cap.

use crate::Real;

/// The most series one chart draws; figures with more are split into panels ([`chunks`]).
pub const MAX_SERIES: usize = 8;

/// A coordinate or size as SVG text: two decimals at most, no trailing zeros, no `-0`.
///
/// ```
/// use grid::plot::num;
/// assert_eq!(num(1.005_1), "1.01");
/// assert_eq!(num(2.50), "2.5");
/// assert_eq!(num(-0.001), "0");
/// ```
pub fn num(v: Real) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.').to_string();
    if s == "-0" { "0".into() } else { s }
}

/// Whether `step` is 1, 2 or 5 times a power of ten (to a relative 1e-9).
///
/// ```
/// use grid::plot::is_round_step;
/// assert!(is_round_step(0.05) && is_round_step(200.0) && !is_round_step(29.2));
/// ```
pub fn is_round_step(step: Real) -> bool {
    if !(step.is_finite() && step > 0.0) {
        return false;
    }
    let mag = 10f64.powf(step.log10().floor());
    let m = step / mag;
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .any(|r| (m - r).abs() < 1e-9 * r)
}

/// Tick positions covering `[lo, hi]` at a round step: 1, 2 or 5 times a power of ten, the
/// smallest such step giving at most six intervals, so between two and seven ticks lie
/// inside the range and no end of it is more than one step from a tick. Each tick is a whole
/// multiple of the step. `[lo]` alone if the span is not positive and finite.
///
/// ```
/// use grid::plot::ticks;
/// assert_eq!(ticks(0.0, 10.0), vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
/// assert_eq!(ticks(100.0, 1000.0), vec![200.0, 400.0, 600.0, 800.0, 1000.0]);
/// ```
pub fn ticks(lo: Real, hi: Real) -> Vec<Real> {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0 && lo.is_finite()) {
        return vec![lo];
    }
    let mag = 10f64.powf((span / 6.0).log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| span / s <= 6.0 + 1e-9)
        .unwrap_or(10.0 * mag);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    // Multiples rounded to the step's decimals, without binary noise (1.2000000000000002).
    let scale = 10f64.powi((-step.log10().floor()).max(0.0) as i32);
    (first..=last)
        .map(|k| {
            let v = (k as Real * step * scale).round() / scale;
            if v == 0.0 { 0.0 } else { v }
        })
        .collect()
}

/// Tick labels with as many decimals as the step needs (at most six), the same for all:
/// `0.0, 2.5, 5.0`; `0.001, 0.002`; `-0` printed as `0`.
///
/// ```
/// use grid::plot::tick_labels;
/// assert_eq!(tick_labels(&[0.0, 0.5, 1.0]), ["0.0", "0.5", "1.0"]);
/// assert_eq!(tick_labels(&[0.0, 20.0, 40.0]), ["0", "20", "40"]);
/// ```
pub fn tick_labels(ts: &[Real]) -> Vec<String> {
    let step = match ts {
        [a, b, ..] => (b - a).abs(),
        [a] => a.abs().max(1.0),
        [] => 1.0,
    };
    let decimals = (0..6)
        .find(|&d| {
            let s = step * 10f64.powi(d);
            (s - s.round()).abs() < 1e-6 * s.max(1.0)
        })
        .unwrap_or(6) as usize;
    ts.iter()
        .map(|t| {
            let s = format!("{t:.decimals$}");
            if s.trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.')
            {
                s.trim_start_matches('-').to_string()
            } else {
                s
            }
        })
        .collect()
}

/// `0..n` cut into the fewest runs of at most `max` (at least 1) items, as even as can be:
/// the panels of a figure with more series than [`MAX_SERIES`].
///
/// ```
/// use grid::plot::chunks;
/// assert_eq!(chunks(10, 8), vec![0..5, 5..10]);
/// assert_eq!(chunks(3, 8), vec![0..3]);
/// assert!(chunks(0, 8).is_empty());
/// ```
pub fn chunks(n: usize, max: usize) -> Vec<std::ops::Range<usize>> {
    let max = max.max(1);
    let parts = n.div_ceil(max);
    (0..parts)
        .map(|p| (p * n / parts)..((p + 1) * n / parts))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_issue_16_axis_gets_round_ticks() {
        // The compare length chart's y range, 0 to 146.1 m, was ticked 29.2, 58.5, 87.7.
        assert_eq!(ticks(0.0, 146.1), vec![0.0, 50.0, 100.0]);
        // Its x axis, 100 to 1000 nodes, was ticked 280, 460, 640, 820.
        assert_eq!(
            ticks(100.0, 1000.0),
            vec![200.0, 400.0, 600.0, 800.0, 1000.0]
        );
        assert_eq!(ticks(0.0, 1.05), vec![0.0, 0.2, 0.4, 0.6, 0.8, 1.0]);
        assert_eq!(ticks(-3.0, 3.0), vec![-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0]);
    }

    #[test]
    fn degenerate_ranges_give_one_tick() {
        assert_eq!(ticks(2.0, 2.0), vec![2.0]);
        assert_eq!(ticks(3.0, 1.0), vec![3.0]);
        assert_eq!(ticks(0.0, f64::INFINITY), vec![0.0]);
    }

    #[test]
    fn chunks_are_even_and_capped() {
        assert_eq!(chunks(40, 8), vec![0..8, 8..16, 16..24, 24..32, 32..40]);
        assert_eq!(chunks(9, 8), vec![0..4, 4..9]);
        assert_eq!(chunks(5, 0), vec![0..1, 1..2, 2..3, 3..4, 4..5]);
    }
}
