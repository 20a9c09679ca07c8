//! Inference behaviour: T1 as the special case, FOU shrinking, IRC vs URC, rule forms,
//! operators, errors.

use approx::assert_abs_diff_eq;
use it2fuzzy::{
    Aggregation, Antecedent, Error, EvalError, Implication, It2Set, Mf, Options, OutputGrid, Rule,
    SNorm, System, TNorm, TypeReduction, Variable,
};

use crate::common::{five, siso, table_6_example};

/// An ordinary (type-1) Mamdani centroid computed independently: sample, clip, max, centroid.
fn mamdani_t1(sets: &[(Mf, f64)], lo: f64, hi: f64, n: usize) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..n {
        let x = lo + (hi - lo) * i as f64 / (n - 1) as f64;
        let mu = sets
            .iter()
            .map(|(m, f)| m.eval(x).min(*f))
            .fold(0.0, f64::max);
        num += x * mu;
        den += mu;
    }
    num / den
}

#[test]
fn type1_system_is_ordinary_mamdani_with_cl_equal_cr() {
    let s = siso(Options::default(), 1.0);
    for x in [0.0, 1.3, 2.5, 4.99, 6.2, 7.5, 10.0] {
        let y = s.evaluate(&[x]).unwrap().first().unwrap();
        assert_eq!(y.lower, y.upper, "x = {x}");
        let f = |m: Mf| m.eval(x);
        let reference = mamdani_t1(
            &[
                (Mf::triangle(0.0, 2.0, 5.0), f(Mf::triangle(0.0, 0.0, 5.0))),
                (Mf::triangle(2.0, 5.0, 9.0), f(Mf::triangle(0.0, 5.0, 10.0))),
                (
                    Mf::triangle(6.0, 9.0, 10.0),
                    f(Mf::triangle(5.0, 10.0, 10.0)),
                ),
            ],
            0.0,
            10.0,
            101,
        );
        assert_abs_diff_eq!(y.crisp, reference, epsilon = 1e-12);
    }
}

#[test]
fn interval_shrinks_to_a_point_as_the_fou_vanishes() {
    for reducer in [TypeReduction::Km, TypeReduction::Exact] {
        let mut last = f64::INFINITY;
        for d in [0.2, 0.1, 0.05, 0.01, 0.001, 0.0] {
            let s = table_6_example(false, d)
                .with_options(Options {
                    type_reduction: reducer,
                    ..Options::default()
                })
                .unwrap();
            let y = s.evaluate(&[3.1, 6.7]).unwrap().first().unwrap();
            let width = y.upper - y.lower;
            assert!(
                width <= last + 1e-12,
                "{reducer:?} d {d}: width {width} after {last}"
            );
            last = width;
        }
        assert!(last.abs() < 1e-12, "{reducer:?}: width {last} with no FOU");
    }
    // Lower-height FOU (mu_bw) shrinking to T1.
    let widths: Vec<f64> = [0.5, 0.8, 0.95, 1.0]
        .iter()
        .map(|&h| {
            let y = siso(Options::default(), h)
                .evaluate(&[3.0])
                .unwrap()
                .first()
                .unwrap();
            y.upper - y.lower
        })
        .collect();
    assert!(widths.windows(2).all(|w| w[1] < w[0]), "{widths:?}");
    assert_eq!(widths[3], 0.0);
}

#[test]
fn irc_and_urc_of_tables_6_3_and_6_4() {
    let irc = table_6_example(false, 0.1);
    let urc = table_6_example(true, 0.1);
    // URC: linear rule count (n * p = 10) instead of n^p = 25.
    assert_eq!(irc.rules().len(), 25);
    assert_eq!(urc.rules().len(), 10);
    let score = |s: &System, a: f64, b: f64| s.evaluate(&[a, b]).unwrap().first().unwrap().crisp;
    for s in [&irc, &urc] {
        // Very fast and very accurate is the best corner, very slow and very inaccurate the
        // worst; the diagonal decreases.
        let diag: Vec<f64> = [0.0, 2.5, 5.0, 7.5, 10.0]
            .iter()
            .map(|&v| score(s, v, v))
            .collect();
        assert!(diag.windows(2).all(|w| w[1] < w[0]), "{diag:?}");
        assert!(diag[0] > 8.0 && diag[4] < 2.0, "{diag:?}");
    }
    // Off-diagonal corners: IRC says "satisfactory" (Table 6.3); the URC unites very good and
    // very poor, whose centroid is also mid-scale.
    for (a, b) in [(0.0, 10.0), (10.0, 0.0)] {
        assert_abs_diff_eq!(score(&irc, a, b), 5.0, epsilon = 0.05);
        assert_abs_diff_eq!(score(&urc, a, b), 5.0, epsilon = 0.05);
    }
    // Where the tables agree on single-input behaviour (the other input at its best), the two
    // configurations order the inputs the same way.
    let row = |s: &System| -> Vec<f64> {
        [0.0, 2.5, 5.0, 7.5, 10.0]
            .iter()
            .map(|&v| score(s, v, 0.0))
            .collect()
    };
    assert!(
        row(&irc).windows(2).all(|w| w[1] <= w[0] + 1e-9),
        "{:?}",
        row(&irc)
    );
    // The URC's union of the two inputs' conclusions compensates (very good united with poor
    // is not above very good united with very poor), which is why it needs additive
    // separability (section 6.4).
    let u = row(&urc);
    assert!(u[0] > u[1] && u[1] > u[2] && u[2] > u[3], "{u:?}");
}

fn two_input(options: Options, rules: Vec<Rule>) -> Result<System, Error> {
    let a = Variable::new("a", 0.0, 1.0)?
        .with_weight(0.25)
        .with_set(It2Set::scaled("lo", Mf::triangle(0.0, 0.0, 1.0), 0.5)?)?
        .with_set(It2Set::scaled("hi", Mf::triangle(0.0, 1.0, 1.0), 0.5)?)?;
    let b = Variable::new("b", 0.0, 1.0)?
        .with_weight(0.75)
        .with_set(It2Set::type1("lo", Mf::triangle(0.0, 0.0, 1.0))?)?
        .with_set(It2Set::type1("hi", Mf::triangle(0.0, 1.0, 1.0))?)?;
    let y = Variable::new("y", 0.0, 10.0)?
        .with_set(It2Set::type1("bad", Mf::triangle(0.0, 0.0, 10.0))?)?
        .with_set(It2Set::type1("good", Mf::triangle(0.0, 10.0, 10.0))?)?;
    let z = Variable::new("z", -1.0, 1.0)?
        .with_set(It2Set::type1("any", Mf::trapezoid(-1.0, -1.0, 1.0, 1.0))?)?;
    System::builder("two")
        .options(options)
        .input(a)
        .input(b)
        .output(y)
        .output(z)
        .rules(rules)
        .build()
}

#[test]
fn firing_intervals_for_every_rule_form() {
    let rules = vec![
        Rule::when([("a", "hi"), ("b", "hi")]).then([("y", "good")]),
        Rule::when_any([("a", "hi"), ("b", "hi")]).then([("y", "good")]),
        Rule::when([("a", "not hi")]).then([("y", "bad")]),
        Rule::when([("b", "lo")])
            .then([("y", "bad"), ("z", "any")])
            .with_weight(0.5),
    ];
    let s = two_input(Options::default(), rules.clone()).unwrap();
    // a = 0.6: hi = [0.3, 0.6], lo = [0.2, 0.4]; b = 0.2: hi = 0.2, lo = 0.8.
    let e = s.evaluate(&[0.6, 0.2]).unwrap();
    let f = e.firing();
    let close = |i: usize, l: f64, u: f64| {
        assert_abs_diff_eq!(f[i].lower, l, epsilon = 1e-12);
        assert_abs_diff_eq!(f[i].upper, u, epsilon = 1e-12);
    };
    close(0, 0.2, 0.2); // min
    close(1, 0.3, 0.6); // max
    close(2, 0.4, 0.7); // not: [1 - upper, 1 - lower]
    close(3, 0.4, 0.4); // weight 0.5
    assert!(e.output("z").is_ok());

    let p = two_input(
        Options {
            t_norm: TNorm::Product,
            s_norm: SNorm::ProbabilisticSum,
            ..Options::default()
        },
        rules.clone(),
    )
    .unwrap();
    let f = p.evaluate(&[0.6, 0.2]).unwrap().firing().to_vec();
    assert_abs_diff_eq!(f[0].lower, 0.06, epsilon = 1e-12);
    assert_abs_diff_eq!(f[0].upper, 0.12, epsilon = 1e-12);
    assert_abs_diff_eq!(f[1].lower, 0.3 + 0.2 - 0.06, epsilon = 1e-12);
    assert_abs_diff_eq!(f[1].upper, 0.6 + 0.2 - 0.12, epsilon = 1e-12);

    // Eq 6.4: a = 0.25 mu_a + 0.75 mu_b on lower and upper.
    let w = two_input(
        Options {
            antecedent: Antecedent::WeightedSum,
            ..Options::default()
        },
        rules,
    )
    .unwrap();
    let f = w.evaluate(&[0.6, 0.2]).unwrap().firing().to_vec();
    assert_abs_diff_eq!(f[0].lower, 0.25 * 0.3 + 0.75 * 0.2, epsilon = 1e-12);
    assert_abs_diff_eq!(f[0].upper, 0.25 * 0.6 + 0.75 * 0.2, epsilon = 1e-12);
    // A rule naming only `a` renormalises its weight to 1.
    assert_abs_diff_eq!(f[2].lower, 0.4, epsilon = 1e-12);
}

#[test]
fn implication_and_aggregation_variants_all_reduce_consistently() {
    for implication in [Implication::Min, Implication::Product] {
        for aggregation in [Aggregation::Max, Aggregation::BoundedSum] {
            let km = table_6_example(false, 0.2);
            let opts = Options {
                implication,
                aggregation,
                ..Options::default()
            };
            let km = km.with_options(opts).unwrap();
            let exact = km
                .with_options(Options {
                    type_reduction: TypeReduction::Exact,
                    points: 4001,
                    ..opts
                })
                .unwrap();
            let fine = km
                .with_options(Options {
                    points: 4001,
                    ..opts
                })
                .unwrap();
            for x in [[1.0, 2.0], [3.7, 6.1], [9.0, 4.4]] {
                let e = exact.evaluate(&x).unwrap().first().unwrap();
                let k = fine.evaluate(&x).unwrap().first().unwrap();
                assert!(
                    (e.lower - k.lower).abs() < 1e-2 && (e.upper - k.upper).abs() < 1e-2,
                    "{implication:?} {aggregation:?} {x:?}: exact {e:?} km {k:?}"
                );
            }
        }
    }
    // Product implication scales: for a single fired T1 triangle the centroid is unchanged.
    let s = siso(
        Options {
            implication: Implication::Product,
            ..Options::default()
        },
        1.0,
    );
    let y = s.evaluate(&[0.0]).unwrap().first().unwrap();
    assert_abs_diff_eq!(
        y.crisp,
        mamdani_t1(&[(Mf::triangle(0.0, 2.0, 5.0), 1.0)], 0.0, 10.0, 101),
        epsilon = 1e-12
    );
}

#[test]
fn outputs_are_saturated_and_nan_is_an_error() {
    let s = it2fuzzy::studies::case_study_1().unwrap();
    let at_max = s.evaluate(&[32.0, 1.0]).unwrap().first().unwrap();
    let beyond = s.evaluate(&[45.0, 1.0]).unwrap().first().unwrap();
    assert_eq!(at_max, beyond);
    let e = s.evaluate(&[f64::NAN, 1.0]).unwrap_err();
    assert!(
        matches!(e, EvalError::NonFiniteInput { ref input, value } if input == "distance" && value.is_nan()),
        "{e}"
    );
    assert!(matches!(
        s.evaluate(&[f64::INFINITY, 1.0]),
        Err(EvalError::NonFiniteInput { .. })
    ));
    assert!(matches!(
        s.evaluate(&[1.0]),
        Err(EvalError::InputCount {
            expected: 2,
            got: 1
        })
    ));
    assert!(matches!(
        s.evaluate_named([("distance", 20.0)]),
        Err(EvalError::MissingInput { .. })
    ));
    assert!(matches!(
        s.evaluate_named([("distance", 20.0), ("speed", 1.0)]),
        Err(EvalError::UnknownInput { .. })
    ));
}

#[test]
fn no_rule_fired_is_a_typed_outcome() {
    let x = Variable::new("x", 0.0, 10.0)
        .unwrap()
        .with_set(It2Set::type1("low", Mf::triangle(0.0, 0.0, 3.0)).unwrap())
        .unwrap();
    let y = Variable::new("y", 0.0, 1.0)
        .unwrap()
        .with_set(It2Set::type1("one", Mf::triangle(0.0, 1.0, 1.0)).unwrap())
        .unwrap();
    for tr in [
        TypeReduction::Km,
        TypeReduction::Ekm,
        TypeReduction::Eiasc,
        TypeReduction::NieTan,
        TypeReduction::Exact,
    ] {
        let s = System::builder("gap")
            .options(Options {
                type_reduction: tr,
                ..Options::default()
            })
            .input(x.clone())
            .output(y.clone())
            .rule(Rule::when([("x", "low")]).then([("y", "one")]))
            .build()
            .unwrap();
        let e = s.evaluate(&[5.0]).unwrap();
        assert_eq!(e.outputs(), &[None]);
        assert_eq!(
            e.output("y"),
            Err(EvalError::NoRuleFired { output: "y".into() })
        );
        assert!(e.output_at(0).is_err());
        // And a fresh value after it, not a stale one.
        let mut scratch = s.scratch();
        assert!(
            s.evaluate_into(&[1.0], &mut scratch)
                .unwrap()
                .first()
                .is_ok()
        );
        assert!(
            s.evaluate_into(&[5.0], &mut scratch)
                .unwrap()
                .first()
                .is_err()
        );
    }
}

#[test]
fn invalid_systems_give_their_specific_error() {
    let ok_in = || five("x", 0.0, 10.0, ["a", "b", "c", "d", "e"], 0.1);
    let ok_out = || five("y", 0.0, 10.0, ["a", "b", "c", "d", "e"], 0.1);
    let rule = || Rule::when([("x", "a")]).then([("y", "b")]);
    let build = |r: Rule, o: Options| {
        System::builder("s")
            .options(o)
            .input(ok_in())
            .output(ok_out())
            .rule(r)
            .build()
    };

    assert!(matches!(
        Variable::new("v", 1.0, 1.0),
        Err(Error::EmptyDomain { .. })
    ));
    assert!(matches!(
        Variable::new("v", 2.0, 1.0),
        Err(Error::EmptyDomain { .. })
    ));
    let e = build(
        Rule::when([("x", "zz")]).then([("y", "b")]),
        Options::default(),
    )
    .unwrap_err();
    match &e {
        Error::UnknownSet {
            rule: 1,
            variable,
            set,
            known,
        } => {
            assert_eq!((variable.as_str(), set.as_str()), ("x", "zz"));
            assert_eq!(known, "\"a\", \"b\", \"c\", \"d\", \"e\"");
        }
        other => panic!("unexpected {other}"),
    }
    assert!(e.to_string().contains("its sets are \"a\", \"b\""), "{e}");
    assert!(matches!(
        build(
            Rule::when([("q", "a")]).then([("y", "b")]),
            Options::default()
        ),
        Err(Error::UnknownVariable { kind: "input", .. })
    ));
    assert!(matches!(
        build(
            Rule::when([("x", "a")]).then([("q", "b")]),
            Options::default()
        ),
        Err(Error::UnknownVariable { kind: "output", .. })
    ));
    assert!(matches!(
        build(Rule::when([("x", "a")]), Options::default()),
        Err(Error::EmptyRulePart { part: "then", .. })
    ));
    assert!(matches!(
        build(rule().with_weight(1.5), Options::default()),
        Err(Error::InvalidRuleWeight { .. })
    ));
    assert!(matches!(
        build(
            rule(),
            Options {
                points: 1,
                ..Options::default()
            }
        ),
        Err(Error::InvalidPoints { points: 1 })
    ));
    assert!(matches!(
        build(
            rule(),
            Options {
                antecedent: Antecedent::WeightedSum,
                ..Options::default()
            }
        ),
        Err(Error::InvalidInputWeight { .. })
    ));
    assert!(matches!(
        build(
            Rule::when([("x", "a"), ("x", "b")]).then([("y", "b")]),
            Options::default()
        ),
        Err(Error::RepeatedVariable { .. })
    ));
    let g = Variable::new("y", 0.0, 1.0)
        .unwrap()
        .with_set(It2Set::type1("g", Mf::gaussian(0.5, 0.1)).unwrap())
        .unwrap();
    let e = System::builder("s")
        .options(Options {
            type_reduction: TypeReduction::Exact,
            ..Options::default()
        })
        .input(ok_in())
        .output(g)
        .rule(Rule::when([("x", "a")]).then([("y", "g")]))
        .build()
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::ExactNeedsPiecewiseLinear {
                shape: "gaussian",
                ..
            }
        ),
        "{e}"
    );
    assert!(matches!(
        System::builder("s").output(ok_out()).rule(rule()).build(),
        Err(Error::Empty { what: "inputs" })
    ));
    assert!(matches!(
        ok_in().with_set(It2Set::type1("a", Mf::crisp(0.0, 1.0)).unwrap()),
        Err(Error::DuplicateName { kind: "set", .. })
    ));
}

#[test]
fn aggregated_sets_and_output_grid_conventions() {
    let s = it2fuzzy::studies::case_study_1().unwrap();
    let e = s.evaluate_detailed(&[19.28, 1.5]).unwrap();
    let a = e.aggregated(0).unwrap();
    assert_eq!(a.x.len(), 101);
    assert_eq!((a.x[0], a.x[100]), (0.0, 10.0));
    assert!(a.lower.iter().zip(&a.upper).all(|(l, u)| l <= u));
    let peak = a.upper.iter().cloned().fold(0.0, f64::max);
    let max_fire = e.firing().iter().map(|f| f.upper).fold(0.0, f64::max);
    assert_abs_diff_eq!(peak, max_fire, epsilon = 1e-12);

    // Juzzy's convention samples only the fired consequents' supports: good and very good,
    // and fair (19.28 m touches the blurred upper MF of "medium" by 0.0075), so from 2.5.
    let j = s
        .with_options(Options {
            output_grid: OutputGrid::FiredSupport,
            ..Options::default()
        })
        .unwrap();
    let ej = j.evaluate_detailed(&[19.28, 1.5]).unwrap();
    let aj = ej.aggregated(0).unwrap();
    assert_eq!((aj.x[0], aj.x[100]), (2.5, 10.0));
    let (d, f) = (e.first().unwrap(), ej.first().unwrap());
    // A finer grid on the same sets: close to the domain grid's answer, and nearer the exact one.
    let exact = s
        .with_options(Options {
            type_reduction: TypeReduction::Exact,
            ..Options::default()
        })
        .unwrap();
    let x = exact.evaluate(&[19.28, 1.5]).unwrap().first().unwrap();
    assert!((f.crisp - d.crisp).abs() < 0.05, "{f:?} {d:?}");
    assert!(
        (f.crisp - x.crisp).abs() < (d.crisp - x.crisp).abs(),
        "{f:?} {d:?} {x:?}"
    );
}

#[test]
fn surfaces_and_sweeps_match_pointwise_evaluation() {
    let s = it2fuzzy::studies::case_study_1().unwrap();
    let surf = s.surface("score", "distance", "cpa", 7, None).unwrap();
    assert_eq!((surf.x.len(), surf.y.len(), surf.values.len()), (7, 7, 49));
    for (iy, &y) in surf.y.iter().enumerate() {
        for (ix, &x) in surf.x.iter().enumerate() {
            assert_eq!(surf.get(ix, iy), s.evaluate(&[x, y]).unwrap().outputs()[0]);
        }
    }
    let sweep = s.sweep("score", "cpa", 11, Some(&[18.0, 0.0])).unwrap();
    assert_eq!(sweep.x[0], 0.0);
    assert_eq!(sweep.x[10], 4.0);
    assert_eq!(
        sweep.values[5],
        s.evaluate(&[18.0, 2.0]).unwrap().outputs()[0]
    );
    assert!(matches!(
        s.surface("score", "distance", "nope", 3, None),
        Err(EvalError::UnknownInput { .. })
    ));
    assert!(matches!(
        s.sweep("nope", "cpa", 3, None),
        Err(EvalError::UnknownOutput { .. })
    ));
}

#[test]
fn reducers_agree_on_the_case_study() {
    let s = it2fuzzy::studies::case_study_1().unwrap();
    let km = s.evaluate(&[21.52, 2.48]).unwrap().first().unwrap();
    for tr in [TypeReduction::Ekm, TypeReduction::Eiasc] {
        let o = s
            .with_options(Options {
                type_reduction: tr,
                ..Options::default()
            })
            .unwrap();
        let y = o.evaluate(&[21.52, 2.48]).unwrap().first().unwrap();
        assert_abs_diff_eq!(y.lower, km.lower, epsilon = 1e-9);
        assert_abs_diff_eq!(y.upper, km.upper, epsilon = 1e-9);
    }
    let nt = s
        .with_options(Options {
            type_reduction: TypeReduction::NieTan,
            ..Options::default()
        })
        .unwrap();
    let y = nt.evaluate(&[21.52, 2.48]).unwrap().first().unwrap();
    assert!(y.crisp >= km.lower && y.crisp <= km.upper);
    assert_eq!((y.lower, y.upper), (y.crisp, y.crisp));
}
