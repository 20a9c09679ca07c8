//! IT2 sets: construction checks and the FOU builders.

use approx::assert_abs_diff_eq;
use it2fuzzy::{Error, It2Set, Mf};

#[test]
fn lower_above_upper_is_an_error() {
    let e = It2Set::new(
        "bad",
        Mf::triangle(5.5, 7.5, 9.5),
        Mf::triangle(5.0, 7.5, 10.0),
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::LowerAboveUpper { ref set, .. } if set == "bad"),
        "{e}"
    );
    let e = It2Set::new(
        "tall",
        Mf::gaussian(0.0, 1.0).with_height(0.5),
        Mf::gaussian(0.0, 0.5),
    )
    .unwrap_err();
    assert!(matches!(e, Error::LowerAboveUpper { .. }), "{e}");
    // Gaussians whose tails cross (lower wider than upper) are caught too.
    let e = It2Set::new(
        "tails",
        Mf::gaussian(0.0, 1.0),
        Mf::gaussian(0.0, 2.0).with_height(0.5),
    )
    .unwrap_err();
    assert!(matches!(e, Error::LowerAboveUpper { .. }), "{e}");
}

#[test]
fn invalid_shape_is_an_error() {
    let e = It2Set::new(
        "s",
        Mf::triangle(3.0, 2.0, 4.0),
        Mf::triangle(2.0, 3.0, 4.0),
    )
    .unwrap_err();
    assert!(
        matches!(e, Error::InvalidMembership { bound: "upper", .. }),
        "{e}"
    );
}

#[test]
fn blur_widens_upper_and_narrows_lower() {
    // Case Study I, "short" distance, +/- 0.75 m.
    let s = It2Set::blurred("short", Mf::triangle(16.0, 20.0, 24.0), 0.75).unwrap();
    assert_eq!(s.upper(), &Mf::trapezoid(15.25, 19.25, 20.75, 24.75));
    assert_eq!(
        s.lower(),
        &Mf::triangle(16.75, 20.0, 23.25).with_height(0.8125)
    );
    let m = s.membership(15.5);
    assert_abs_diff_eq!(m.upper, 0.0625, epsilon = 1e-15);
    assert_eq!(m.lower, 0.0);
    // Upper(x) = max of the principal MF over [x - d, x + d], lower(x) = min: check on a grid.
    let p = Mf::triangle(16.0, 20.0, 24.0);
    for k in 0..=200 {
        let x = 14.0 + 0.06 * f64::from(k);
        let window: Vec<f64> = (0..=300)
            .map(|j| p.eval(x - 0.75 + 1.5 * f64::from(j) / 300.0))
            .collect();
        let (mx, mn) = window
            .iter()
            .fold((0.0f64, 1.0f64), |(a, b), &v| (a.max(v), b.min(v)));
        let m = s.membership(x);
        assert_abs_diff_eq!(m.upper, mx, epsilon = 1e-2);
        assert_abs_diff_eq!(m.lower, mn, epsilon = 1e-2);
        assert!(m.lower <= m.upper);
    }
}

#[test]
fn blurred_shoulder_keeps_the_edge() {
    // The schema example: very-short on [16, 32].
    let s = It2Set::blurred("very-short", Mf::triangle(16.0, 16.0, 20.0), 0.75).unwrap();
    assert_eq!(s.upper(), &Mf::trapezoid(16.0, 16.0, 16.75, 20.75));
    assert_eq!(s.lower(), &Mf::trapezoid(16.0, 16.0, 16.0, 19.25));
    assert_eq!(s.membership(16.0).lower, 1.0);
}

#[test]
fn other_fou_builders() {
    let g = It2Set::gaussian_uncertain_mean("g", 4.0, 6.0, 1.0).unwrap();
    let m = g.membership(5.0);
    assert_eq!(m.upper, 1.0);
    assert_abs_diff_eq!(m.lower, (-0.5f64).exp(), epsilon = 1e-15);
    let m = g.membership(8.0);
    assert_abs_diff_eq!(m.upper, (-2.0f64).exp(), epsilon = 1e-15);
    assert_abs_diff_eq!(m.lower, (-8.0f64).exp(), epsilon = 1e-15);
    let blurred = It2Set::blurred("g", Mf::gaussian(5.0, 1.0), 1.0).unwrap();
    for x in [0.0, 3.3, 5.0, 6.1, 9.0] {
        assert_eq!(blurred.membership(x), g.membership(x));
    }
    let s = It2Set::gaussian_uncertain_sigma("s", 0.0, 1.0, 2.0).unwrap();
    let m = s.membership(2.0);
    assert_abs_diff_eq!(m.upper, (-0.5f64).exp(), epsilon = 1e-15);
    assert_abs_diff_eq!(m.lower, (-2.0f64).exp(), epsilon = 1e-15);
    let sc = It2Set::scaled("sc", Mf::triangle(0.0, 1.0, 2.0), 0.4).unwrap();
    assert_eq!(sc.membership(1.0).lower, 0.4);
    assert_eq!(sc.membership(0.5).lower, 0.2);
    let t1 = It2Set::type1("t1", Mf::crisp(0.0, 10.0)).unwrap();
    assert!(t1.is_type1());
    assert_eq!(t1.membership(5.0).lower, 1.0);
    let c = It2Set::blurred("c", Mf::crisp(2.0, 6.0), 1.0).unwrap();
    assert_eq!(c.membership(1.5).upper, 1.0);
    assert_eq!(c.membership(2.5).lower, 0.0);
    assert_eq!(c.membership(3.0).lower, 1.0);
}

#[test]
fn fou_builder_errors() {
    assert!(matches!(
        It2Set::blurred("b", Mf::bell(1.0, 2.0, 0.0), 0.1),
        Err(Error::InvalidFou { .. })
    ));
    assert!(matches!(
        It2Set::blurred("n", Mf::triangle(0.0, 1.0, 2.0), -0.1),
        Err(Error::InvalidFou { .. })
    ));
    assert!(matches!(
        It2Set::blurred("w", Mf::triangle(0.0, 1.0, 2.0), 1.0),
        Err(Error::InvalidFou { .. })
    ));
    assert!(matches!(
        It2Set::gaussian_uncertain_sigma("s", 0.0, 2.0, 1.0),
        Err(Error::LowerAboveUpper { .. })
    ));
}
