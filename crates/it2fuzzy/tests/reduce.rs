//! Type reducers: KM against exhaustive and brute-force searches, EKM/EIASC/Nie-Tan against KM,
//! exact against KM as N grows.

use it2fuzzy::reduce::{self, Segment};
use it2fuzzy::{Options, TypeReduction};
use proptest::prelude::*;

/// A random sampled IT2 set: strictly increasing x, 0 <= lower <= upper <= 1, some upper > 0.
fn sampled(max_n: usize) -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    (2..=max_n).prop_flat_map(|n| {
        (
            -5.0..5.0f64,
            prop::collection::vec(0.01..1.0f64, n),
            prop::collection::vec(prop_oneof![1 => Just(0.0), 3 => 0.0..=1.0f64], n),
            prop::collection::vec(prop_oneof![1 => Just(0.0), 3 => 0.0..=1.0f64], n),
            0..n,
        )
            .prop_map(|(x0, steps, up, ratio, forced)| {
                let mut x = Vec::with_capacity(steps.len());
                let mut acc = x0;
                for s in &steps {
                    acc += s;
                    x.push(acc);
                }
                let mut upper = up;
                if upper.iter().all(|&u| u == 0.0) {
                    upper[forced] = 0.5;
                }
                let lower = upper.iter().zip(&ratio).map(|(u, r)| u * r).collect();
                (x, lower, upper)
            })
    })
}

/// min and max of the centroid over all 2^N embedded type-1 sets (vertices of the box).
fn brute_force(x: &[f64], lower: &[f64], upper: &[f64]) -> (f64, f64) {
    let n = x.len();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for mask in 0u32..(1 << n) {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..n {
            let t = if mask & (1 << i) != 0 {
                upper[i]
            } else {
                lower[i]
            };
            num += x[i] * t;
            den += t;
        }
        if den > 0.0 {
            lo = lo.min(num / den);
            hi = hi.max(num / den);
        }
    }
    (lo, hi)
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

proptest! {
    #[test]
    fn km_equals_exhaustive_switch_point_search((x, l, u) in sampled(80)) {
        let (cl, cr) = reduce::karnik_mendel(&x, &l, &u).unwrap();
        let (el, er) = reduce::exhaustive(&x, &l, &u).unwrap();
        prop_assert!(close(cl, el, 1e-12) && close(cr, er, 1e-12), "km ({cl}, {cr}) exhaustive ({el}, {er})");
        prop_assert!(cl <= cr + 1e-12);
        let first = x[u.iter().position(|&v| v > 0.0).unwrap()];
        let last = x[u.iter().rposition(|&v| v > 0.0).unwrap()];
        prop_assert!(cl >= first - 1e-12 && cr <= last + 1e-12);
    }

    #[test]
    fn exhaustive_equals_brute_force_over_embedded_sets((x, l, u) in sampled(10)) {
        let (el, er) = reduce::exhaustive(&x, &l, &u).unwrap();
        let (bl, br) = brute_force(&x, &l, &u);
        prop_assert!(close(el, bl, 1e-12) && close(er, br, 1e-12), "({el}, {er}) vs ({bl}, {br})");
    }

    #[test]
    fn ekm_and_eiasc_equal_km((x, l, u) in sampled(120)) {
        let (cl, cr) = reduce::karnik_mendel(&x, &l, &u).unwrap();
        let (el, er) = reduce::enhanced_karnik_mendel(&x, &l, &u).unwrap();
        let (il, ir) = reduce::eiasc(&x, &l, &u).unwrap();
        prop_assert!((cl - el).abs() < 1e-9 && (cr - er).abs() < 1e-9, "km ({cl}, {cr}) ekm ({el}, {er})");
        prop_assert!((cl - il).abs() < 1e-9 && (cr - ir).abs() < 1e-9, "km ({cl}, {cr}) eiasc ({il}, {ir})");
    }

    #[test]
    fn nie_tan_lies_in_the_interval((x, l, u) in sampled(80)) {
        let (cl, cr) = reduce::karnik_mendel(&x, &l, &u).unwrap();
        let y = reduce::nie_tan(&x, &l, &u).unwrap();
        prop_assert!(y >= cl - 1e-12 && y <= cr + 1e-12, "{y} not in [{cl}, {cr}]");
    }

    #[test]
    fn crisp_output_within_interval_and_domain(d in 16.0..32.0f64, c in 0.0..4.0f64, tr in 0usize..5) {
        let reducers = [TypeReduction::Km, TypeReduction::Ekm, TypeReduction::Eiasc, TypeReduction::NieTan, TypeReduction::Exact];
        let s = it2fuzzy::studies::case_study_1().unwrap()
            .with_options(Options { type_reduction: reducers[tr], ..Options::default() }).unwrap();
        let y = s.evaluate(&[d, c]).unwrap().first().unwrap();
        prop_assert!(y.lower <= y.crisp && y.crisp <= y.upper, "{y:?}");
        prop_assert!(y.lower >= 0.0 && y.upper <= 10.0, "{y:?}");
    }

    #[test]
    fn exact_matches_fine_sampling_of_random_piecewise_sets(
        vals in prop::collection::vec((0.0..=1.0f64, 0.0..=1.0f64, 0.0..=1.0f64, 0.0..=1.0f64), 1..6)
    ) {
        // Contiguous unit segments with random linear upper and lower (lower = upper * r).
        let segs: Vec<Segment> = vals.iter().enumerate().map(|(i, &(u0, u1, r0, r1))| Segment {
            x0: i as f64, x1: i as f64 + 1.0, u0, u1, l0: u0 * r0, l1: u1 * r1,
        }).collect();
        prop_assume!(segs.iter().any(|s| s.u0 + s.u1 > 1e-3));
        let (cl, cr) = reduce::exact_centroid(&segs).unwrap();
        // Midpoint sampling with 20000 points per segment.
        let k = 20000;
        let (mut x, mut l, mut u) = (Vec::new(), Vec::new(), Vec::new());
        for s in &segs {
            for j in 0..k {
                let t = (j as f64 + 0.5) / k as f64;
                x.push(s.x0 + t);
                l.push(s.l0 + (s.l1 - s.l0) * t);
                u.push(s.u0 + (s.u1 - s.u0) * t);
            }
        }
        let (dl, dr) = reduce::exhaustive(&x, &l, &u).unwrap();
        prop_assert!((cl - dl).abs() < 2e-3 && (cr - dr).abs() < 2e-3, "exact ({cl}, {cr}) sampled ({dl}, {dr})");
    }
}

#[test]
fn exact_agrees_with_km_as_n_grows_like_one_over_n() {
    let base = it2fuzzy::studies::case_study_1().unwrap();
    let exact = base
        .with_options(Options {
            type_reduction: TypeReduction::Exact,
            ..Options::default()
        })
        .unwrap();
    for inputs in [[19.28, 1.5], [21.52, 2.48], [31.92, 1.0], [25.0, 3.3]] {
        let e = exact.evaluate(&inputs).unwrap().first().unwrap();
        let mut errors = Vec::new();
        for n in [101, 201, 401, 801, 1601, 3201] {
            let km = base
                .with_options(Options {
                    points: n,
                    ..Options::default()
                })
                .unwrap();
            let k = km.evaluate(&inputs).unwrap().first().unwrap();
            let err = (k.lower - e.lower).abs().max((k.upper - e.upper).abs());
            errors.push((n, err));
            // Grid spacing h = 10 / (n - 1): error at most a few h.
            assert!(
                err <= 5.0 * 10.0 / (n as f64 - 1.0),
                "inputs {inputs:?} n {n}: error {err}"
            );
        }
        // Shrinking roughly like 1/N: 32x the points, at least 8x smaller.
        let (first, last) = (errors[0].1, errors[errors.len() - 1].1);
        assert!(
            last * 8.0 <= first || last < 1e-9,
            "inputs {inputs:?}: {errors:?}"
        );
    }
}

#[test]
fn t1_exact_equals_analytic_centroid() {
    // One triangle clipped at 0.5: a trapezoid [0, 1, 3, 4] of height 0.5: centroid 2.
    let s = [
        Segment {
            x0: 0.0,
            x1: 1.0,
            l0: 0.0,
            l1: 0.5,
            u0: 0.0,
            u1: 0.5,
        },
        Segment {
            x0: 1.0,
            x1: 3.0,
            l0: 0.5,
            l1: 0.5,
            u0: 0.5,
            u1: 0.5,
        },
        Segment {
            x0: 3.0,
            x1: 4.0,
            l0: 0.5,
            l1: 0.0,
            u0: 0.5,
            u1: 0.0,
        },
    ];
    let (cl, cr) = reduce::exact_centroid(&s).unwrap();
    assert!((cl - 2.0).abs() < 1e-12 && (cr - 2.0).abs() < 1e-12);
    // Right triangle 0..1 rising: centroid 2/3.
    let r = [Segment {
        x0: 0.0,
        x1: 1.0,
        l0: 0.0,
        l1: 1.0,
        u0: 0.0,
        u1: 1.0,
    }];
    let (cl, _) = reduce::exact_centroid(&r).unwrap();
    assert!((cl - 2.0 / 3.0).abs() < 1e-12);
}
