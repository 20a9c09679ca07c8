//! Evaluations per second of the reconstructed Case Study I 5x5 system (2 inputs, 25 rules)
//! with each type reducer at N = 101 and 1001 output points.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use it2fuzzy::{Options, TypeReduction};

/// The same deterministic inputs as `bench/fuzzy_compare.py` uses.
fn inputs(n: usize) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let d = 16.0 + 16.0 * ((i * 37) % 1000) as f64 / 999.0;
            let c = 4.0 * ((i * 91) % 1000) as f64 / 999.0;
            [d, c]
        })
        .collect()
}

fn evaluate(c: &mut Criterion) {
    let base = it2fuzzy::studies::case_study_1().expect("valid system");
    let xs = inputs(1000);
    let mut group = c.benchmark_group("case_study_1");
    group.throughput(Throughput::Elements(xs.len() as u64));
    for (name, tr) in [
        ("km", TypeReduction::Km),
        ("ekm", TypeReduction::Ekm),
        ("eiasc", TypeReduction::Eiasc),
        ("nie-tan", TypeReduction::NieTan),
        ("exact", TypeReduction::Exact),
    ] {
        for points in [101, 1001] {
            if tr == TypeReduction::Exact && points == 1001 {
                continue; // exact ignores N
            }
            let s = base
                .with_options(Options {
                    type_reduction: tr,
                    points,
                    ..Options::default()
                })
                .expect("valid options");
            let mut scratch = s.scratch();
            group.bench_function(format!("{name}/N={points}"), |b| {
                b.iter(|| {
                    let mut acc = 0.0;
                    for x in &xs {
                        let e = s
                            .evaluate_into(black_box(x), &mut scratch)
                            .expect("finite input");
                        acc += e.outputs()[0].map_or(0.0, |y| y.crisp);
                    }
                    black_box(acc)
                });
            });
        }
    }
    group.finish();
}

criterion_group!(benches, evaluate);
criterion_main!(benches);
