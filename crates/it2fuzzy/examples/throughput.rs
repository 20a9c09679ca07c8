//! Times evaluations of a FIS file over deterministic inputs and prints evaluations/s; used
//! by `bench/fuzzy_compare.py` to compare with ferrifuzz in one run.
//!
//! `cargo run --release -p it2fuzzy --example throughput -- FILE [REDUCER] [POINTS] [SECONDS]`
#![allow(clippy::print_stdout)]

use std::time::{Duration, Instant};

use it2fuzzy::{Options, System, TypeReduction};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let file = args
        .get(1)
        .map_or("fixtures/fis/case-study-1-5set.toml", String::as_str);
    let reducer = match args.get(2).map_or("km", String::as_str) {
        "ekm" => TypeReduction::Ekm,
        "eiasc" => TypeReduction::Eiasc,
        "exact" => TypeReduction::Exact,
        "nie-tan" => TypeReduction::NieTan,
        _ => TypeReduction::Km,
    };
    let points: usize = args.get(3).map_or(Ok(101), |s| s.parse())?;
    let seconds: f64 = args.get(4).map_or(Ok(2.0), |s| s.parse())?;
    let base = System::from_path(file)?;
    let system = base.with_options(Options {
        type_reduction: reducer,
        points,
        ..*base.options()
    })?;
    let xs: Vec<[f64; 2]> = (0..1000)
        .map(|i| {
            let d = 16.0 + 16.0 * ((i * 37) % 1000) as f64 / 999.0;
            let c = 4.0 * ((i * 91) % 1000) as f64 / 999.0;
            [d, c]
        })
        .collect();
    let mut scratch = system.scratch();
    let mut checksum = 0.0;
    let mut count = 0u64;
    let start = Instant::now();
    // At least one pass over the inputs (SECONDS = 0 gives exactly 1000 evaluations, handy
    // under callgrind).
    loop {
        for x in &xs {
            let e = system.evaluate_into(std::hint::black_box(x), &mut scratch)?;
            checksum += e.outputs()[0].map_or(0.0, |y| y.crisp);
        }
        count += xs.len() as u64;
        if start.elapsed() >= Duration::from_secs_f64(seconds) {
            break;
        }
    }
    let rate = count as f64 / start.elapsed().as_secs_f64();
    let first: Vec<String> = xs[..5]
        .iter()
        .map(|x| {
            system
                .evaluate(x)
                .map(|e| format!("{:.6}", e.outputs()[0].map_or(f64::NAN, |y| y.crisp)))
        })
        .collect::<Result<_, _>>()?;
    println!("evals_per_s {rate:.0}");
    println!("checksum {:.6}", checksum / count as f64);
    println!("first {}", first.join(" "));
    Ok(())
}
