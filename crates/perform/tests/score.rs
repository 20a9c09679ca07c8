//! The scoring tree against the dissertation's roll-up arithmetic (eqs 8.2-8.3, 8.9-8.12).

use perform::{PerformError, RollUpWarning, Score, ScoreNode, WeightPolicy};

fn leaves(names_scores: &[(&str, f64)], w: f64) -> Vec<ScoreNode> {
    names_scores
        .iter()
        .map(|&(n, s)| ScoreNode::leaf(n, w, Score::exact(s).unwrap()))
        .collect()
}

/// Case Study VI with Table 8.9's task scores and the text's weights.
fn case_study_6(asv_w: f64, auv_w: f64) -> ScoreNode {
    ScoreNode::group(
        "case-study-6",
        1.0,
        vec![
            ScoreNode::group(
                "asv",
                0.5,
                leaves(
                    &[
                        ("transit-to-search-region", 8.5),
                        ("search-region", 7.5),
                        ("deploy-auv", 10.0),
                        ("transit-to-recovery-location", 8.5),
                        ("station-keep-recover-auv", 7.0),
                        ("transit-home", 8.5),
                    ],
                    asv_w,
                ),
            ),
            ScoreNode::group(
                "auv",
                0.5,
                leaves(
                    &[
                        ("transit-to-object-location", 8.2),
                        ("image-object", 6.3),
                        ("transit-to-recovery-point", 8.2),
                        ("dock-with-asv", 7.6),
                    ],
                    auv_w,
                ),
            ),
        ],
    )
}

/// The text prints two decimals; its values are within half a unit of the last digit of the
/// exact arithmetic when it rounds, a whole unit when it truncates (eq 8.2).
fn close_to_text(value: f64, text: f64, digit: f64) -> bool {
    (value - text).abs() <= digit + 1e-9
}

#[test]
fn case_study_6_reproduces_eqs_8_10_to_8_12_with_the_text_weights() {
    let r = case_study_6(0.167, 0.25)
        .roll_up(WeightPolicy::AsGiven)
        .unwrap();
    let asv = r.root.find(&["asv"]).unwrap().score;
    let auv = r.root.find(&["auv"]).unwrap().score;
    // eq 8.10: 0.167 x (8.5 + 7.5 + 10 + 8.5 + 7.0 + 8.5) = 0.167 x 50 = 8.35
    assert!((asv.crisp - 8.35).abs() < 1e-12, "{asv:?}");
    // eq 8.11: 0.25 x 30.3 = 7.575, printed 7.58
    assert!((auv.crisp - 7.575).abs() < 1e-12);
    assert!(close_to_text(auv.crisp, 7.58, 0.005));
    // eq 8.12: 0.5 x 8.35 + 0.5 x 7.575 = 7.9625, printed 7.96
    assert!((r.root.score.crisp - 7.9625).abs() < 1e-12);
    assert!(close_to_text(r.root.score.crisp, 7.96, 0.005));
    // Exact scores carry a zero-width interval up the tree.
    assert_eq!(r.root.score.lower, r.root.score.crisp);
    assert_eq!(r.root.score.upper, r.root.score.crisp);
    // 6 x 0.167 = 1.002 is reported, applied as given.
    assert_eq!(r.warnings.len(), 1);
    match &r.warnings[0] {
        RollUpWarning::WeightsDoNotSumToOne {
            group,
            sum,
            normalised,
        } => {
            assert_eq!(group, "case-study-6/asv");
            assert!((sum - 1.002).abs() < 1e-12);
            assert!(!normalised);
        }
        other => panic!("unexpected warning {other:?}"),
    }
}

#[test]
fn case_study_6_normalised_is_the_true_equal_weight_mean() {
    let r = case_study_6(0.167, 0.25)
        .roll_up(WeightPolicy::Normalise)
        .unwrap();
    let asv = r.root.find(&["asv"]).unwrap();
    assert!((asv.score.crisp - 50.0 / 6.0).abs() < 1e-12);
    assert!((asv.children[0].applied_weight - 0.167 / 1.002).abs() < 1e-15);
    assert!((r.root.score.crisp - 0.5 * (50.0 / 6.0 + 7.575)).abs() < 1e-12);
    // Exact equal weights give the same and no warning.
    let exact = case_study_6(1.0 / 6.0, 0.25)
        .roll_up(WeightPolicy::Normalise)
        .unwrap();
    assert!(exact.warnings.is_empty(), "{:?}", exact.warnings);
    assert!((exact.root.score.crisp - r.root.score.crisp).abs() < 1e-12);
}

#[test]
fn case_study_6_search_region_nested_subtasks_eq_8_9() {
    // eq 8.9: search region = w1 accuracy + w2 time; accuracy = w1 location + w2 false
    // positives. Equal weights at each level.
    let search = ScoreNode::group(
        "search-region",
        1.0 / 6.0,
        vec![
            ScoreNode::group(
                "detection-accuracy",
                0.5,
                vec![
                    ScoreNode::leaf(
                        "detection-location",
                        0.5,
                        Score::new(7.0, 8.4, 7.7).unwrap(),
                    ),
                    ScoreNode::leaf("false-positives", 0.5, Score::new(6.1, 7.1, 6.6).unwrap()),
                ],
            ),
            ScoreNode::leaf("detection-time", 0.5, Score::new(7.2, 8.6, 7.9).unwrap()),
        ],
    );
    let r = search.roll_up(WeightPolicy::Normalise).unwrap();
    let acc = r.root.find(&["detection-accuracy"]).unwrap().score;
    assert!((acc.crisp - 7.15).abs() < 1e-12);
    assert!((acc.lower - 6.55).abs() < 1e-12);
    assert!((acc.upper - 7.75).abs() < 1e-12);
    assert!((r.root.score.crisp - 7.525).abs() < 1e-12);
    assert!((r.root.score.lower - 6.875).abs() < 1e-12);
    assert!((r.root.score.upper - 8.175).abs() < 1e-12);
    assert!(r.root.score.lower <= r.root.score.crisp && r.root.score.crisp <= r.root.score.upper);
}

#[test]
fn case_study_4_reproduces_eqs_8_2_and_8_3_from_table_8_4() {
    let mission = |t1: f64, t2: f64, t3: f64| {
        ScoreNode::group(
            "case-study-4",
            1.0,
            leaves(&[("task-1", t1), ("task-2", t2), ("task-3", t3)], 0.33),
        )
    };
    // Table 8.4, Chapter 8 mission columns.
    let pfm = mission(7.72, 6.94, 7.72)
        .roll_up(WeightPolicy::AsGiven)
        .unwrap();
    let prm = mission(9.28, 1.14, 8.23)
        .roll_up(WeightPolicy::AsGiven)
        .unwrap();
    // 0.33 x 22.38 = 7.3854; the text prints 7.38 (truncated).
    assert!((pfm.root.score.crisp - 0.33 * 22.38).abs() < 1e-12);
    assert!(close_to_text(pfm.root.score.crisp, 7.38, 0.01));
    // 0.33 x 18.65 = 6.1545, printed 6.15.
    assert!((prm.root.score.crisp - 0.33 * 18.65).abs() < 1e-12);
    assert!(close_to_text(prm.root.score.crisp, 6.15, 0.005));
    assert_eq!(pfm.warnings.len(), 1);
    // Table 8.5's Chapter 7 combined scores: Case Study I twice plus Case Study III.
    let ch7_pfm = mission(8.24, 6.94, 8.24)
        .roll_up(WeightPolicy::AsGiven)
        .unwrap();
    let ch7_prm = mission(7.43, 2.78, 7.43)
        .roll_up(WeightPolicy::AsGiven)
        .unwrap();
    assert!(close_to_text(ch7_pfm.root.score.crisp, 7.73, 0.005)); // 7.7286
    assert!(close_to_text(ch7_prm.root.score.crisp, 5.82, 0.005)); // 5.8212
    // Normalised (the default) gives the true equal-weight means.
    let pfm_n = mission(7.72, 6.94, 7.72)
        .roll_up(WeightPolicy::Normalise)
        .unwrap();
    assert!((pfm_n.root.score.crisp - 22.38 / 3.0).abs() < 1e-12);
    assert!(matches!(
        pfm_n.warnings[0],
        RollUpWarning::WeightsDoNotSumToOne {
            normalised: true,
            ..
        }
    ));
}

#[test]
fn negative_and_non_finite_weights_are_errors_naming_the_node() {
    for bad in [-0.1, f64::NAN, f64::INFINITY] {
        let t = ScoreNode::group(
            "m",
            1.0,
            vec![
                ScoreNode::leaf("a", 0.5, Score::PASS),
                ScoreNode::leaf("b", bad, Score::FAIL),
            ],
        );
        let e = t.roll_up(WeightPolicy::Normalise).unwrap_err();
        match &e {
            PerformError::InvalidWeight { node, .. } => assert_eq!(node, "m/b"),
            other => panic!("expected InvalidWeight, got {other:?}"),
        }
        assert!(e.to_string().contains("\"m/b\""), "{e}");
    }
}

#[test]
fn empty_and_all_zero_groups_are_errors() {
    let empty = ScoreNode::group("m", 1.0, vec![]);
    assert!(matches!(
        empty.roll_up(WeightPolicy::Normalise),
        Err(PerformError::EmptyGroup { .. })
    ));
    let zero = ScoreNode::group("m", 1.0, vec![ScoreNode::leaf("a", 0.0, Score::PASS)]);
    assert!(matches!(
        zero.roll_up(WeightPolicy::Normalise),
        Err(PerformError::EmptyGroup { .. })
    ));
}

#[test]
fn binary_scores_are_zero_or_ten() {
    assert_eq!(Score::binary(true), Score::new(10.0, 10.0, 10.0).unwrap());
    assert_eq!(Score::binary(false), Score::new(0.0, 0.0, 0.0).unwrap());
}

#[test]
fn invalid_scores_are_rejected() {
    assert!(Score::new(5.0, 4.0, 4.5).is_err());
    assert!(Score::new(4.0, 5.0, 6.0).is_err());
    assert!(Score::new(f64::NAN, 5.0, 4.0).is_err());
    assert!(Score::from_centroid(6.0, 7.0).unwrap().crisp == 6.5);
    let leaf = ScoreNode::leaf(
        "bad",
        1.0,
        Score {
            lower: 3.0,
            upper: 2.0,
            crisp: 2.5,
        },
    );
    let e = ScoreNode::group("m", 1.0, vec![leaf])
        .roll_up(WeightPolicy::Normalise)
        .unwrap_err();
    assert!(e.to_string().contains("m/bad"), "{e}");
}

#[test]
fn score_serialises_as_lower_upper_crisp() {
    let s = Score::new(7.5, 8.5, 8.0).unwrap();
    let j = serde_json::to_value(s).unwrap();
    assert_eq!(
        j,
        serde_json::json!({"lower": 7.5, "upper": 8.5, "crisp": 8.0})
    );
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    fn arb_score() -> impl Strategy<Value = Score> {
        (0.0..10.0f64, 0.0..3.0f64, 0.0..1.0f64).prop_map(|(lo, w, f)| {
            let up = lo + w;
            Score::new(lo, up, lo + f * w).unwrap()
        })
    }

    proptest! {
        #[test]
        fn rolled_interval_brackets_crisp_and_stays_in_children_hull(
            scores in prop::collection::vec(arb_score(), 1..8),
            weights in prop::collection::vec(0.01..5.0f64, 8),
        ) {
            let children: Vec<ScoreNode> = scores.iter().zip(&weights)
                .enumerate()
                .map(|(i, (s, w))| ScoreNode::leaf(format!("t{i}"), *w, *s))
                .collect();
            let r = ScoreNode::group("m", 1.0, children).roll_up(WeightPolicy::Normalise).unwrap();
            let s = r.root.score;
            prop_assert!(s.lower <= s.crisp + 1e-9 && s.crisp <= s.upper + 1e-9);
            let min_lo = scores.iter().map(|s| s.lower).fold(f64::INFINITY, f64::min);
            let max_up = scores.iter().map(|s| s.upper).fold(f64::NEG_INFINITY, f64::max);
            prop_assert!(s.lower >= min_lo - 1e-9 && s.upper <= max_up + 1e-9);
            let applied: f64 = r.root.children.iter().map(|c| c.applied_weight).sum();
            prop_assert!((applied - 1.0).abs() < 1e-9);
        }
    }
}
