//! Small systems shared by the tests.

use it2fuzzy::{It2Set, Mf, Options, Rule, System, Variable};

/// Five evenly spaced triangles on [lo, hi] (shoulders at the ends), blurred by `d`.
pub fn five(name: &str, lo: f64, hi: f64, sets: [&str; 5], d: f64) -> Variable {
    it2fuzzy::studies::blurred_partition(name, lo, hi, &sets, d).expect("valid partition")
}

/// The Tables 6.2-6.4 example: p1 (VF..VS), p2 (VA..VI), score (VP..VG), all on [0, 10],
/// with a FOU of +/- `d`.
pub fn table_6_example(urc: bool, d: f64) -> System {
    let p1 = five("p1", 0.0, 10.0, ["vf", "f", "av", "s", "vs"], d);
    let p2 = five("p2", 0.0, 10.0, ["va", "a", "s", "i", "vi"], d);
    let score = five("score", 0.0, 10.0, ["vp", "p", "s", "g", "vg"], d);
    let b = System::builder("table-6").input(p1).input(p2).output(score);
    let rules = if urc {
        // Table 6.4.
        let mut r = Rule::union_of(
            "score",
            [
                ("p1", "vf", "vg"),
                ("p1", "f", "g"),
                ("p1", "av", "s"),
                ("p1", "s", "p"),
                ("p1", "vs", "vp"),
            ],
        );
        r.extend(Rule::union_of(
            "score",
            [
                ("p2", "va", "vg"),
                ("p2", "a", "g"),
                ("p2", "s", "s"),
                ("p2", "i", "p"),
                ("p2", "vi", "vp"),
            ],
        ));
        r
    } else {
        // Table 6.3: rows p2, columns p1.
        let table = [
            ["vg", "vg", "g", "g", "s"],
            ["vg", "g", "g", "s", "p"],
            ["g", "g", "s", "p", "p"],
            ["g", "s", "p", "p", "vp"],
            ["s", "p", "p", "vp", "vp"],
        ];
        let p1s = ["vf", "f", "av", "s", "vs"];
        let p2s = ["va", "a", "s", "i", "vi"];
        let mut r = Vec::new();
        for (b2, row) in p2s.iter().zip(table) {
            for (b1, out) in p1s.iter().zip(row) {
                r.push(Rule::when([("p1", *b1), ("p2", *b2)]).then([("score", out)]));
            }
        }
        r
    };
    b.rules(rules).build().expect("valid system")
}

/// A one-input system with triangles `upper`, lower = same shape with `lower_height`.
pub fn siso(options: Options, lower_height: f64) -> System {
    let tri = |n: &str, a: f64, b: f64, c: f64| {
        It2Set::scaled(n, Mf::triangle(a, b, c), lower_height).expect("valid set")
    };
    let x = Variable::new("x", 0.0, 10.0)
        .and_then(|v| v.with_set(tri("low", 0.0, 0.0, 5.0)))
        .and_then(|v| v.with_set(tri("mid", 0.0, 5.0, 10.0)))
        .and_then(|v| v.with_set(tri("high", 5.0, 10.0, 10.0)))
        .expect("valid variable");
    let y = Variable::new("y", 0.0, 10.0)
        .and_then(|v| v.with_set(tri("low", 0.0, 2.0, 5.0)))
        .and_then(|v| v.with_set(tri("mid", 2.0, 5.0, 9.0)))
        .and_then(|v| v.with_set(tri("high", 6.0, 9.0, 10.0)))
        .expect("valid variable");
    System::builder("siso")
        .options(options)
        .input(x)
        .output(y)
        .rules(Rule::union_of(
            "y",
            [
                ("x", "low", "low"),
                ("x", "mid", "mid"),
                ("x", "high", "high"),
            ],
        ))
        .build()
        .expect("valid system")
}
