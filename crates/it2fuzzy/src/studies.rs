//! The dissertation's fuzzy systems built in code, for examples, tests and benchmarks.
//!
//! These are reconstructions: the dissertation's figures (the MF plots) are lost, so the
//! sets follow the text's ranges and uncertainties with five (or three) evenly spaced
//! triangular sets, shoulders at the domain edges, 50% overlap. The TOML fixtures in the
//! PERFORM repository (`fixtures/fis/`) hold the same systems with comments on what comes
//! from the text.

use crate::{Error, It2Set, Mf, Rule, System, Variable};

/// Evenly spaced triangles over `[lo, hi]` (shoulders at the ends), blurred by +/- `d`.
///
/// # Errors
/// If a set cannot be built (e.g. `d` too large for the spacing).
pub fn blurred_partition(
    name: &str,
    lo: f64,
    hi: f64,
    sets: &[&str],
    d: f64,
) -> Result<Variable, Error> {
    let mut v = Variable::new(name, lo, hi)?;
    let step = (hi - lo) / (sets.len() - 1) as f64;
    for (i, s) in sets.iter().enumerate() {
        let c = lo + step * i as f64;
        let a = if i == 0 { lo } else { c - step };
        let b = if i + 1 == sets.len() { hi } else { c + step };
        v.add_set(It2Set::blurred(*s, Mf::triangle(a, c, b), d)?)?;
    }
    Ok(v)
}

/// The performance-score output of Chapter 7 (reconstructed): `sets` evenly spaced
/// triangles on [0, 10], lower MFs 0.5 narrower on each side with height 0.9 (the
/// linguistic uncertainty of the poll, section 7.1.3).
///
/// # Errors
/// If a set cannot be built.
pub fn score_output(sets: &[&str]) -> Result<Variable, Error> {
    let (lo, hi) = (0.0, 10.0);
    let mut v = Variable::new("score", lo, hi)?;
    let step = (hi - lo) / (sets.len() - 1) as f64;
    for (i, s) in sets.iter().enumerate() {
        let c = lo + step * i as f64;
        let (a, b) = (
            if i == 0 { lo } else { c - step },
            if i + 1 == sets.len() { hi } else { c + step },
        );
        let (la, lb) = (
            if i == 0 { lo } else { a + 0.5 },
            if i + 1 == sets.len() { hi } else { b - 0.5 },
        );
        v.add_set(It2Set::new(
            *s,
            Mf::triangle(a, c, b),
            Mf::triangle(la, c, lb).with_height(0.9),
        )?)?;
    }
    Ok(v)
}

/// Case Study I, five sets per variable (Tables 7.4 and 7.7): total distance on
/// [16, 32] m (+/- 0.75 m), CPA on [0, 4] m (+/- 0.02 m), 25 rules.
///
/// # Errors
/// Never for these parameters; the `Result` keeps the builder's contract visible.
pub fn case_study_1() -> Result<System, Error> {
    let distance = blurred_partition(
        "distance",
        16.0,
        32.0,
        &["very-short", "short", "medium", "long", "very-long"],
        0.75,
    )?;
    let cpa = blurred_partition(
        "cpa",
        0.0,
        4.0,
        &["very-close", "close", "adequate", "far", "very-far"],
        0.02,
    )?;
    let score = score_output(&["very-poor", "poor", "fair", "good", "very-good"])?;
    // Table 7.7: rows distance, columns CPA.
    let table = [
        ("very-short", ["fair", "good", "very-good", "good", "fair"]),
        ("short", ["fair", "good", "very-good", "good", "fair"]),
        ("medium", ["poor", "fair", "good", "fair", "poor"]),
        ("long", ["very-poor", "poor", "fair", "poor", "very-poor"]),
        (
            "very-long",
            ["very-poor", "poor", "fair", "poor", "very-poor"],
        ),
    ];
    let cpa_sets = ["very-close", "close", "adequate", "far", "very-far"];
    let mut b = System::builder("case-study-1-5set")
        .input(distance)
        .input(cpa)
        .output(score);
    for (d, row) in table {
        for (c, out) in cpa_sets.iter().zip(row) {
            b = b.rule(Rule::when([("distance", d), ("cpa", *c)]).then([("score", out)]));
        }
    }
    b.build()
}
