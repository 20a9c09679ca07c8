//! Cross-crate checks of the dissertation's case studies: the fixtures' fuzzy systems
//! through perform's scoring, and the fixtures' scoring trees through the roll-up.

use perform::evaluate::{Entry, ItemScore, Metrics, roll_up_entries, score_item};
use perform::{MetricValue, Scenario, Score, WeightPolicy};
use std::path::PathBuf;

fn fixture(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../fixtures")
        .join(rel)
}

fn metrics(pairs: &[(&str, f64)]) -> Metrics {
    pairs
        .iter()
        .map(|&(k, v)| (k.to_string(), MetricValue::Number(v)))
        .collect()
}

/// Table 7.8's inputs (total distance, CPA) per planner and Table 7.9's scores (3 sets, 5 sets).
const TABLE_7_8: [(&str, f64, f64, f64, f64); 3] = [
    ("PFM/A*", 19.28, 1.50, 7.79, 8.24),
    ("PRM", 21.52, 2.48, 7.82, 7.43),
    ("generic", 31.92, 1.00, 3.67, 3.30),
];

/// Scores Table 7.8's inputs with the Case Study I fixture's task (5 sets) and objective
/// (3 sets).
fn table_7_9() -> Vec<(Score, Score)> {
    let s = Scenario::load(fixture("case-study-1.toml")).unwrap();
    let five = &s.tasks[0].item;
    let three = &s.objectives[0].item;
    TABLE_7_8
        .iter()
        .map(|&(_, d, cpa, _, _)| {
            let m = metrics(&[("total_distance", d), ("cpa", cpa)]);
            (
                score_item(five, &m, WeightPolicy::Normalise).unwrap().score,
                score_item(three, &m, WeightPolicy::Normalise)
                    .unwrap()
                    .score,
            )
        })
        .collect()
}

#[test]
fn table_7_8_inputs_order_the_planners_as_table_7_9_with_five_sets() {
    let scores = table_7_9();
    let five: Vec<f64> = scores.iter().map(|s| s.0.crisp).collect();
    // Table 7.9, 5 sets: PFM/A* 8.24 > PRM 7.43 > generic 3.30.
    assert!(five[0] > five[1] && five[1] > five[2], "{five:?}");
    // The values of the reconstructed system (recorded in fixtures/fis/case-study-1-5set.toml).
    for (got, want) in five.iter().zip([7.903, 6.924, 2.539]) {
        assert!((got - want).abs() < 5e-4, "{five:?}");
    }
    for (s, _) in &scores {
        assert!(s.lower <= s.crisp && s.crisp <= s.upper);
    }
}

#[test]
fn table_7_8_inputs_with_three_sets_separate_the_generic_path() {
    // Table 7.9, 3 sets: PFM/A* 7.79 and PRM 7.82 nearly equal, generic 3.67 far below.
    let three: Vec<f64> = table_7_9().iter().map(|s| s.1.crisp).collect();
    assert!(
        three[2] < three[0] - 2.0 && three[2] < three[1] - 2.0,
        "{three:?}"
    );
}

fn prior(name: &str, s: f64) -> ItemScore {
    ItemScore {
        name: name.into(),
        weight: None,
        method: "prior".into(),
        score: Score::exact(s).unwrap(),
        inputs: Vec::new(),
        subtasks: Vec::new(),
        output_set: None,
    }
}

/// The fixture's scoring layout with every task's score replaced by `scores[task]`.
fn layout(s: &Scenario, scores: &[(&str, f64)], group: Option<&str>) -> Vec<Entry> {
    let mut out = Vec::new();
    for g in s.groups.iter().filter(|g| g.parent.as_deref() == group) {
        out.push(Entry::Group {
            name: g.name.clone(),
            weight: g.weight,
            children: layout(s, scores, Some(&g.name)),
        });
    }
    for (t, spec) in s.mission.tasks().iter().zip(&s.tasks) {
        if spec.group.as_deref() == group {
            let v = scores
                .iter()
                .find(|(n, _)| *n == t.name)
                .unwrap_or_else(|| panic!("no score for {}", t.name))
                .1;
            out.push(Entry::Item {
                weight: spec.item.weight,
                result: prior(&t.name, v),
            });
        }
    }
    out
}

#[test]
fn case_study_6_fixture_with_table_8_9_scores_gives_eqs_8_10_to_8_12() {
    let s = Scenario::load(fixture("case-study-6.toml")).unwrap();
    assert_eq!(s.weight_policy, WeightPolicy::AsGiven);
    let table_8_9 = [
        ("transit-to-search-region", 8.5),
        ("search-region", 7.5),
        ("deploy-auv", 10.0),
        ("transit-to-recovery-location", 8.5),
        ("station-keep-recover-auv", 7.0),
        ("transit-home", 8.5),
        ("transit-to-object-location", 8.2),
        ("image-object", 6.3),
        ("transit-to-recovery-point", 8.2),
        ("dock-with-asv", 7.6),
    ];
    let r = roll_up_entries(
        s.mission.name(),
        &layout(&s, &table_8_9, None),
        s.weight_policy,
    )
    .unwrap();
    let asv = r.root.find(&["asv"]).unwrap().score.crisp;
    let auv = r.root.find(&["auv"]).unwrap().score.crisp;
    assert!((asv - 8.35).abs() < 1e-9, "{asv}"); // eq 8.10
    assert!((auv - 7.575).abs() < 1e-9, "{auv}"); // eq 8.11, printed 7.58
    assert!((r.root.score.crisp - 7.9625).abs() < 1e-9); // eq 8.12, printed 7.96
    assert_eq!(r.warnings.len(), 1, "6 x 0.167 = 1.002 is reported");
}

#[test]
fn case_study_4_fixture_with_table_8_4_scores_gives_eqs_8_2_and_8_3() {
    let s = Scenario::load(fixture("case-study-4.toml")).unwrap();
    let roll = |t1: f64, t2: f64, t3: f64, policy| {
        let scores = [("transit-1", t1), ("survey", t2), ("transit-2", t3)];
        roll_up_entries(s.mission.name(), &layout(&s, &scores, None), policy)
            .unwrap()
            .root
            .score
            .crisp
    };
    // The text applies 0.33 literally: eq 8.2 0.33 x 22.38 = 7.3854 (printed 7.38), eq 8.3
    // 0.33 x 18.65 = 6.1545 (printed 6.15).
    assert!((roll(7.72, 6.94, 7.72, WeightPolicy::AsGiven) - 7.3854).abs() < 1e-9);
    assert!((roll(9.28, 1.14, 8.23, WeightPolicy::AsGiven) - 6.1545).abs() < 1e-9);
    // The fixture's default normalises: the equal-weight means.
    assert_eq!(s.weight_policy, WeightPolicy::Normalise);
    assert!((roll(7.72, 6.94, 7.72, WeightPolicy::Normalise) - 22.38 / 3.0).abs() < 1e-9);
}

#[test]
fn case_study_4_transit_systems_are_case_study_1_rescaled() {
    // The same relative inputs score the same: Table 8.1's PFM/A* transit (98.95 m) on the
    // re-scaled domain [87.46, 174.92] equals Case Study I's system at the proportional
    // distance on [16, 32].
    let s4 = Scenario::load(fixture("case-study-4.toml")).unwrap();
    let s1 = Scenario::load(fixture("case-study-1.toml")).unwrap();
    let d4 = 98.95;
    let d1 = 16.0 + (d4 - 87.46) * 16.0 / 87.46;
    let a = score_item(
        &s4.tasks[0].item,
        &metrics(&[("total_distance", d4), ("cpa", 1.05)]),
        WeightPolicy::Normalise,
    )
    .unwrap();
    let b = score_item(
        &s1.tasks[0].item,
        &metrics(&[("total_distance", d1), ("cpa", 1.05)]),
        WeightPolicy::Normalise,
    )
    .unwrap();
    assert!((a.score.crisp - b.score.crisp).abs() < 1e-9);
    assert!((a.inputs[0].crisp - d1).abs() < 1e-9);
}

#[test]
fn case_study_5_urc_system_rewards_using_the_battery_but_not_below_ten_percent() {
    let s = Scenario::load(fixture("case-study-5.toml")).unwrap();
    let item = &s.objectives[0].item;
    let score = |battery: f64, completion: f64| {
        score_item(
            item,
            &metrics(&[
                ("battery_remaining", battery),
                ("survey_completion", completion),
            ]),
            WeightPolicy::Normalise,
        )
        .unwrap()
        .score
        .crisp
    };
    // All surveys done and home with 10-30 % left scores best; below the 10 % rule, poorly;
    // a high battery with little surveyed suggests a premature end (section 8.3.1).
    assert!(score(20.0, 100.0) > score(5.0, 100.0) + 1.0);
    assert!(score(20.0, 100.0) > score(90.0, 30.0) + 2.0);
    assert!(score(20.0, 100.0) > score(20.0, 50.0));
}
