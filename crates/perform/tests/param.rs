//! Scenario parameters: values or ranges, sampled reproducibly.

use perform::{Param, ParamSampler, derive_seed};
use serde::Deserialize;

#[derive(Debug, Deserialize)]
struct P {
    p: Param,
}

#[test]
fn parameters_parse_as_number_or_range() {
    assert_eq!(toml::from_str::<P>("p = 2").unwrap().p, Param::Value(2.0));
    assert_eq!(toml::from_str::<P>("p = 0.5").unwrap().p, Param::Value(0.5));
    assert_eq!(
        toml::from_str::<P>("p = { range = [0.5, 1.0] }").unwrap().p,
        Param::Range { min: 0.5, max: 1.0 }
    );
    let e = toml::from_str::<P>("p = { range = [1.0, 0.5] }")
        .unwrap_err()
        .to_string();
    assert!(e.contains("min <= max"), "{e}");
    let e = toml::from_str::<P>("p = { rnage = [0.0, 1.0] }")
        .unwrap_err()
        .to_string();
    assert!(e.contains("rnage") && e.contains("range"), "{e}");
    let e = toml::from_str::<P>("p = \"high\"").unwrap_err().to_string();
    assert!(e.contains("a number or a table"), "{e}");
    // line and column are in toml's message
    assert!(e.contains("line 1"), "{e}");
}

#[test]
fn same_seed_same_draws_and_draws_stay_in_range() {
    let p = Param::Range {
        min: -2.0,
        max: 3.0,
    };
    let draw = |seed| {
        let mut s = ParamSampler::new(seed);
        (0..100)
            .map(|i| s.sample(&format!("p{i}"), &p))
            .collect::<Vec<_>>()
    };
    let a = draw(42);
    assert_eq!(a, draw(42));
    assert_ne!(a, draw(43));
    assert!(a.iter().all(|v| (-2.0..=3.0).contains(v)));
    // Uniform: the mean of 100 draws is near the middle.
    let mean = a.iter().sum::<f64>() / 100.0;
    assert!((mean - 0.5).abs() < 0.5, "{mean}");
}

#[test]
fn fixed_values_are_not_recorded_ranges_are() {
    let mut s = ParamSampler::new(1);
    assert_eq!(s.sample("a", &Param::Value(3.0)), 3.0);
    let [x, y] = s.sample_point(
        "start",
        &[Param::Range { min: 0.0, max: 1.0 }, Param::Value(5.0)],
    );
    assert!((0.0..=1.0).contains(&x));
    assert_eq!(y, 5.0);
    assert_eq!(s.drawn().keys().collect::<Vec<_>>(), vec!["start.x"]);
    assert_eq!(Param::Range { min: 1.0, max: 1.0 }.nominal(), 1.0);
    assert!(!Param::Range { min: 1.0, max: 1.0 }.is_range());
    assert!(Param::Range { min: 1.0, max: 0.0 }.validate("b").is_err());
}

#[test]
fn derived_seeds_differ_per_index_and_are_stable() {
    let s: Vec<u64> = (0..5).map(|i| derive_seed(7, i)).collect();
    let mut u = s.clone();
    u.sort();
    u.dedup();
    assert_eq!(u.len(), 5);
    assert_eq!(derive_seed(7, 3), s[3]);
}
