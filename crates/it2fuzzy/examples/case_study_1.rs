//! Case Study I (5 sets): the scores of Table 7.8's three paths, next to Table 7.9.
#![allow(clippy::print_stdout)]

use it2fuzzy::{Options, TypeReduction};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let system = it2fuzzy::studies::case_study_1()?;
    let rows = [
        ("PFM/A*", 19.28, 1.50, 8.24),
        ("PRM", 21.52, 2.48, 7.43),
        ("generic", 31.92, 1.00, 3.30),
    ];
    for tr in [TypeReduction::Km, TypeReduction::Exact] {
        let s = system.with_options(Options {
            type_reduction: tr,
            ..Options::default()
        })?;
        for (name, d, c, paper) in rows {
            let y = s.evaluate(&[d, c])?.first()?;
            println!(
                "{tr:?} {name:8} {:.3} [{:.3}, {:.3}] (Table 7.9: {paper})",
                y.crisp, y.lower, y.upper
            );
        }
    }
    let y = system.evaluate(&[19.28, 1.5])?.first()?;
    assert!(y.lower <= y.crisp && y.crisp <= y.upper);
    Ok(())
}
