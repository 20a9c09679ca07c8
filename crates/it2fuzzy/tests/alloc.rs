//! The evaluation path allocates nothing once a scratch buffer exists (counting allocator).

use it2fuzzy::{Options, OutputGrid, TypeReduction};

#[test]
fn evaluate_into_does_not_allocate() {
    let base = it2fuzzy::studies::case_study_1().unwrap();
    let inputs: Vec<[f64; 2]> = (0..200)
        .map(|i| [16.0 + 0.08 * f64::from(i), 4.0 * f64::from(i % 17) / 16.0])
        .collect();
    for tr in [
        TypeReduction::Km,
        TypeReduction::Ekm,
        TypeReduction::Eiasc,
        TypeReduction::NieTan,
        TypeReduction::Exact,
    ] {
        for grid in [OutputGrid::Domain, OutputGrid::FiredSupport] {
            for points in [101, 1001] {
                let s = base
                    .with_options(Options {
                        type_reduction: tr,
                        output_grid: grid,
                        points,
                        ..Options::default()
                    })
                    .unwrap();
                let mut scratch = s.scratch().with_aggregated_sets(tr == TypeReduction::Km);
                let mut sum = 0.0;
                let info = allocation_counter::measure(|| {
                    for x in &inputs {
                        sum += s
                            .evaluate_into(x, &mut scratch)
                            .unwrap()
                            .first()
                            .unwrap()
                            .crisp;
                    }
                });
                assert_eq!(
                    info.count_total, 0,
                    "{tr:?} {grid:?} N = {points}: {info:?}"
                );
                assert!(sum > 0.0);
            }
        }
    }
}
