//! The figures' shared parts (issue 16, item 3): round ticks covering the range, labels that
//! do not collide, the series cap.

use grid::plot::{
    LabelPlacer, Legend, MAX_SERIES, Rect, Swatch, chunks, is_round_step, tick_labels, ticks,
};
use proptest::prelude::*;

proptest! {
    /// For any range: the step is 1, 2 or 5 times a power of ten, every tick lies in the
    /// range, there are 2 to 7 of them, and neither end is a step or more from a tick.
    #[test]
    fn ticks_are_round_and_cover_the_range(lo in -1e6f64..1e6, span in 1e-3f64..1e6) {
        let hi = lo + span;
        let t = ticks(lo, hi);
        prop_assert!((2..=7).contains(&t.len()), "{lo}..{hi}: {t:?}");
        let step = t[1] - t[0];
        prop_assert!(is_round_step(step) || is_round_step(step * (1.0 + 1e-12)), "step {step}");
        for w in t.windows(2) {
            prop_assert!(((w[1] - w[0]) - step).abs() <= 1e-6 * step);
        }
        let tol = 1e-9 * span.max(lo.abs());
        prop_assert!(t[0] >= lo - tol && *t.last().unwrap() <= hi + tol);
        prop_assert!(t[0] - lo < step + tol && hi - t.last().unwrap() < step + tol);
        // Each tick is a whole multiple of the step.
        for v in &t {
            let k = v / step;
            prop_assert!((k - k.round()).abs() < 1e-6, "{v} / {step}");
        }
        // The labels are distinct: the decimals suffice.
        let labels = tick_labels(&t);
        let mut sorted = labels.clone();
        sorted.dedup();
        prop_assert_eq!(sorted.len(), labels.len());
    }

    /// Labels placed around the same few anchors never overlap while room is left, and
    /// stay inside the bounds.
    #[test]
    fn placed_labels_do_not_collide(anchors in prop::collection::vec((50f64..350.0, 50f64..250.0), 1..6)) {
        let bounds = Rect { x: 0.0, y: 0.0, width: 400.0, height: 300.0 };
        let mut p = LabelPlacer::new(bounds, 11.0);
        let placed: Vec<Rect> = anchors.iter().map(|&(x, y)| p.beside(x, y, "PFM/A* 8.90").rect).collect();
        for (i, a) in placed.iter().enumerate() {
            prop_assert!(bounds.contains(a));
            for b in &placed[i + 1..] {
                prop_assert!(!a.overlaps(b), "{a:?} {b:?}");
            }
        }
    }
}

#[test]
fn ticks_of_the_reported_axes() {
    // Issue 16: the compare chart's axes were cut in fifths (29.2, 58.5, 87.7; 280, 460).
    // Worked by hand: 146.1 / 6 = 24.4, so the step is the first of 10, 20, 50 giving at
    // most six intervals, 50.
    assert_eq!(ticks(0.0, 146.1), [0.0, 50.0, 100.0]);
    assert_eq!(ticks(100.0, 1000.0), [200.0, 400.0, 600.0, 800.0, 1000.0]);
    assert_eq!(ticks(0.0, 10.0), [0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
    assert_eq!(ticks(0.0, 0.5), [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]);
    assert_eq!(
        tick_labels(&ticks(0.0, 1.05)),
        ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]
    );
}

#[test]
fn a_label_at_the_right_edge_turns_left() {
    let bounds = Rect {
        x: 0.0,
        y: 0.0,
        width: 200.0,
        height: 100.0,
    };
    let mut p = LabelPlacer::new(bounds, 11.0);
    // 10 characters of 11 px text are 64 px wide: right of x = 190 they would be clipped.
    let a = p.beside(190.0, 50.0, "0123456789");
    assert!(a.rect.right() <= 182.0 + 1e-9, "{a:?}");
    assert!(bounds.contains(&a.rect));
}

#[test]
fn the_legend_frame_is_outside_the_plot() {
    let plot = Rect {
        x: 64.0,
        y: 40.0,
        width: 500.0,
        height: 300.0,
    };
    let mut legend = Legend::default();
    legend.push(Swatch::line("#000", true), "planned path (dashed)");
    legend.push(Swatch::line("#000", false), "planned path (dashed)");
    assert_eq!(legend.entries.len(), 1, "a label is kept once");
    let at = legend.frame_right_of(&plot).unwrap();
    assert!(!at.overlaps(&plot) && at.x >= plot.right());
    // 21 characters at 7 px, the 24 px swatch and 16 px of gaps.
    assert_eq!(at.width, 24.0 + 8.0 + 7.0 * 21.0 + 8.0);
}

#[test]
fn series_beyond_the_cap_are_split_evenly() {
    assert_eq!(MAX_SERIES, 8);
    for n in 0..50 {
        let c = chunks(n, MAX_SERIES);
        assert_eq!(c.iter().map(|r| r.len()).sum::<usize>(), n);
        assert!(c.iter().all(|r| (1..=MAX_SERIES).contains(&r.len())));
        assert_eq!(c.len(), n.div_ceil(MAX_SERIES));
        assert!(c.windows(2).all(|w| w[0].end == w[1].start));
    }
}
