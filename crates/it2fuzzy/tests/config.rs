//! TOML/JSON schema: loading, saving, located errors.

use it2fuzzy::{Error, System};

const GOOD: &str = r#"
name = "t"
[options]
type_reduction = "ekm"
points = 51

[[inputs]]
name = "x"
domain = [0.0, 10.0]
[[inputs.sets]]
name = "low"
upper = { shape = "trapezoid", params = [0.0, 0.0, 2.0, 6.0] }
lower = { shape = "trapezoid", params = [0.0, 0.0, 1.0, 5.0], height = 0.8 }
[[inputs.sets]]
name = "high"
mf = { shape = "piecewise", params = [[4.0, 0.0], [10.0, 1.0]] }

[[outputs]]
name = "y"
domain = [0, 1]
[[outputs.sets]]
name = "small"
mf = { shape = "gaussian", params = [0.0, 0.3] }
[[outputs.sets]]
name = "big"
upper = { shape = "gaussian2", params = [0.8, 0.2, 1.2, 0.2] }
lower = { shape = "gaussian2", params = [1.2, 0.2, 0.8, 0.2] }

[[rules]]
if = { x = "low" }
then = { y = "small" }

[[rules]]
if = { x = "not low" }
then = { y = "big" }
weight = 0.9
"#;

#[test]
fn loads_every_schema_feature() {
    let s = System::from_toml_str(GOOD, "good.toml").unwrap();
    assert_eq!(s.options().points, 51);
    assert_eq!(s.inputs()[0].sets().len(), 2);
    assert!(s.rules()[1].antecedents[0].negated);
    assert_eq!(s.rules()[1].weight, 0.9);
    let y = s.evaluate_named([("x", 3.0)]).unwrap().output("y").unwrap();
    assert!(y.lower <= y.crisp && y.crisp <= y.upper);
}

#[test]
fn toml_and_json_round_trips() {
    let s = System::from_toml_str(GOOD, "good.toml").unwrap();
    let t = s.to_toml_string().unwrap();
    let back = System::from_toml_str(&t, "printed.toml").unwrap();
    assert_eq!(back.to_toml_string().unwrap(), t);
    let j = s.to_json_string().unwrap();
    let back_j = System::from_json_str(&j, "printed.json").unwrap();
    for x in [0.0, 2.2, 5.0, 7.7, 10.0] {
        let a = s.evaluate(&[x]).unwrap().first().unwrap();
        assert_eq!(back.evaluate(&[x]).unwrap().first().unwrap(), a);
        assert_eq!(back_j.evaluate(&[x]).unwrap().first().unwrap(), a);
    }
    // The built-in Case Study I survives a round trip too.
    let cs = it2fuzzy::studies::case_study_1().unwrap();
    let again = System::from_toml_str(&cs.to_toml_string().unwrap(), "cs1").unwrap();
    assert_eq!(
        again.evaluate(&[19.28, 1.5]).unwrap().first(),
        cs.evaluate(&[19.28, 1.5]).unwrap().first()
    );
}

fn located(text: &str) -> (usize, usize, String) {
    match System::from_toml_str(text, "f.toml").unwrap_err() {
        Error::Located {
            source_name,
            line,
            column,
            error,
        } => {
            assert_eq!(source_name, "f.toml");
            (line, column, error.to_string())
        }
        other => panic!("not located: {other}"),
    }
}

#[test]
fn unknown_set_in_rule_is_located_and_lists_the_sets() {
    let bad = GOOD.replace("if = { x = \"not low\" }", "if = { x = \"medium\" }");
    let (line, col, msg) = located(&bad);
    let want = bad.lines().position(|l| l.contains("\"medium\"")).unwrap() + 1;
    assert_eq!(line, want);
    assert_eq!(col, "if = { x = ".len() + 1);
    assert_eq!(
        msg,
        "rule 2: \"x\" has no set \"medium\"; its sets are \"low\", \"high\""
    );
}

#[test]
fn bad_sets_are_located() {
    let bad = GOOD.replace(
        "params = [0.0, 0.0, 1.0, 5.0], height = 0.8",
        "params = [0.0, 0.0, 3.0, 7.0]",
    );
    let (line, _, msg) = located(&bad);
    assert_eq!(
        line,
        bad.lines()
            .position(|l| l.contains("[0.0, 0.0, 3.0, 7.0]"))
            .unwrap()
            + 1
    );
    assert!(msg.starts_with("set \"low\": lower membership"), "{msg}");
    let bad = GOOD.replace("[0.0, 0.0, 2.0, 6.0]", "[0.0, 0.0, 2.0]");
    let (_, _, msg) = located(&bad);
    assert!(msg.contains("takes 4 params"), "{msg}");
    let bad = GOOD.replace("shape = \"gaussian\"", "shape = \"gauss\"");
    let (line, _, msg) = located(&bad);
    assert_eq!(
        line,
        bad.lines().position(|l| l.contains("\"gauss\"")).unwrap() + 1
    );
    assert!(msg.contains("unknown variant `gauss`"), "{msg}");
}

#[test]
fn syntax_and_unknown_keys_are_located() {
    let (line, _, _) = located("name = \"x\"\n[options\n");
    assert_eq!(line, 2);
    let bad = GOOD.replace("points = 51", "points = 51\nresolution = 3");
    let (line, _, msg) = located(&bad);
    assert_eq!(
        line,
        bad.lines()
            .position(|l| l.starts_with("resolution"))
            .unwrap()
            + 1
    );
    assert!(msg.contains("unknown field `resolution`"), "{msg}");
    let bad = GOOD.replace("domain = [0, 1]", "domain = [1, 1]");
    let (line, _, msg) = located(&bad);
    assert_eq!(
        line,
        bad.lines().position(|l| l.contains("[1, 1]")).unwrap() + 1
    );
    assert!(msg.contains("domain [1, 1] is empty"), "{msg}");
}

#[test]
fn json_errors_carry_line_and_column() {
    let e = System::from_json_str("{\n  \"name\": 3\n}", "f.json").unwrap_err();
    assert!(matches!(e, Error::Located { line: 2, .. }), "{e}");
}

#[test]
fn missing_file_is_an_io_error() {
    assert!(matches!(
        System::from_path("/nonexistent/x.toml"),
        Err(Error::Io { .. })
    ));
}

mod round_trip {
    use it2fuzzy::studies::blurred_partition;
    use it2fuzzy::{
        Aggregation, Implication, It2Set, Mf, Options, Rule, System, TypeReduction, Variable,
    };
    use proptest::prelude::*;

    fn system(d: f64, h: f64, sigma: f64, tr: usize, points: usize, w: f64, neg: bool) -> System {
        let x = blurred_partition("x", 0.0, 10.0, &["a", "b", "c"], d).unwrap();
        let y = Variable::new("y", -1.0, 1.0)
            .unwrap()
            .with_set(It2Set::scaled("lo", Mf::gaussian(-1.0, sigma), h).unwrap())
            .unwrap()
            .with_set(It2Set::type1("hi", Mf::piecewise([(-0.5, 0.0), (1.0, 1.0)])).unwrap())
            .unwrap();
        let z = Variable::new("z", 0.0, 1.0)
            .unwrap()
            .with_set(It2Set::scaled("mid", Mf::triangle(0.0, 0.5, 1.0), h).unwrap())
            .unwrap()
            .with_set(It2Set::type1("top", Mf::crisp(0.5, 1.0)).unwrap())
            .unwrap();
        let reducers = [
            TypeReduction::Km,
            TypeReduction::Ekm,
            TypeReduction::Eiasc,
            TypeReduction::NieTan,
        ];
        System::builder("rt")
            .options(Options {
                type_reduction: reducers[tr],
                points,
                implication: if neg {
                    Implication::Product
                } else {
                    Implication::Min
                },
                aggregation: if neg {
                    Aggregation::BoundedSum
                } else {
                    Aggregation::Max
                },
                ..Options::default()
            })
            .input(x)
            .input(y)
            .output(z)
            .rule(
                Rule::when([("x", "a"), ("y", if neg { "not lo" } else { "lo" })])
                    .then([("z", "mid")])
                    .with_weight(w),
            )
            .rule(Rule::when_any([("x", "c"), ("y", "hi")]).then([("z", "top")]))
            .rule(Rule::when([("x", "b")]).then([("z", "mid")]))
            .build()
            .unwrap()
    }

    proptest! {
        #[test]
        fn toml_print_parse_round_trip(
            d in 0.0..1.5f64, h in 0.1..=1.0f64, sigma in 0.05..2.0f64, tr in 0usize..4,
            points in 2usize..300, w in 0.0..=1.0f64, neg: bool, x in 0.0..10.0f64, yv in -1.0..1.0f64,
        ) {
            let s = system(d, h, sigma, tr, points, w, neg);
            let text = s.to_toml_string().unwrap();
            let back = System::from_toml_str(&text, "rt.toml").unwrap();
            prop_assert_eq!(back.to_toml_string().unwrap(), text);
            prop_assert_eq!(back.evaluate(&[x, yv]).unwrap().outputs().to_vec(), s.evaluate(&[x, yv]).unwrap().outputs().to_vec());
            let json = System::from_json_str(&s.to_json_string().unwrap(), "rt.json").unwrap();
            prop_assert_eq!(json.evaluate(&[x, yv]).unwrap().outputs().to_vec(), s.evaluate(&[x, yv]).unwrap().outputs().to_vec());
        }
    }
}
