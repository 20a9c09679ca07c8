//! Membership functions against hand-computed values, edges and shoulders included.

use approx::assert_abs_diff_eq;
use it2fuzzy::Mf;

#[test]
fn triangle_values_and_feet() {
    let t = Mf::triangle(0.0, 5.0, 10.0);
    for (x, mu) in [
        (-1.0, 0.0),
        (0.0, 0.0),
        (2.5, 0.5),
        (5.0, 1.0),
        (7.5, 0.5),
        (10.0, 0.0),
        (11.0, 0.0),
    ] {
        assert_eq!(t.eval(x), mu, "x = {x}");
    }
    let h = Mf::triangle(0.0, 4.0, 6.0).with_height(0.6);
    assert_abs_diff_eq!(h.eval(1.0), 0.15, epsilon = 1e-15);
    assert_abs_diff_eq!(h.eval(5.0), 0.3, epsilon = 1e-15);
    assert_eq!(h.eval(4.0), 0.6);
}

#[test]
fn shoulders_are_full_at_the_edge() {
    let left = Mf::triangle(0.0, 0.0, 4.0);
    assert_eq!(left.eval(0.0), 1.0);
    assert_eq!(left.eval(1.0), 0.75);
    assert_eq!(left.eval(4.0), 0.0);
    let right = Mf::triangle(6.0, 10.0, 10.0);
    assert_eq!(right.eval(10.0), 1.0);
    assert_eq!(right.eval(8.0), 0.5);
    let trap = Mf::trapezoid(16.0, 16.0, 16.75, 20.75);
    assert_eq!(trap.eval(16.0), 1.0);
    assert_eq!(trap.eval(16.75), 1.0);
    assert_eq!(trap.eval(18.75), 0.5);
}

#[test]
fn trapezoid_values() {
    let t = Mf::trapezoid(1.0, 3.0, 5.0, 9.0).with_height(0.8);
    for (x, mu) in [
        (0.0, 0.0),
        (1.0, 0.0),
        (2.0, 0.4),
        (3.0, 0.8),
        (4.0, 0.8),
        (5.0, 0.8),
        (7.0, 0.4),
        (9.0, 0.0),
    ] {
        assert_abs_diff_eq!(t.eval(x), mu, epsilon = 1e-15);
    }
}

#[test]
fn trapezoid_at_b_equals_c_gives_its_height_not_more() {
    // The peer trap: a triangular trapezoid evaluated exactly at its peak.
    for h in [1.0, 0.9, 0.37, 1e-3] {
        let t = Mf::trapezoid(0.1, 0.3, 0.3, 0.7).with_height(h);
        assert_eq!(t.eval(0.3), h);
        assert!(t.eval(0.3 - 1e-12) <= h && t.eval(0.3 + 1e-12) <= h);
        // Vertical edges with b == c: a spike of height h.
        let spike = Mf::trapezoid(0.3, 0.3, 0.3, 0.3 + 1e-9).with_height(h);
        assert_eq!(spike.eval(0.3), h);
    }
}

#[test]
fn gaussians() {
    let g = Mf::gaussian(5.0, 2.0);
    assert_eq!(g.eval(5.0), 1.0);
    assert_abs_diff_eq!(g.eval(7.0), (-0.5f64).exp(), epsilon = 1e-15);
    assert_abs_diff_eq!(g.eval(1.0), (-2.0f64).exp(), epsilon = 1e-15);
    let g2 = Mf::gaussian2(2.0, 1.0, 4.0, 2.0);
    assert_eq!(g2.eval(3.0), 1.0);
    assert_eq!(g2.eval(2.0), 1.0);
    assert_abs_diff_eq!(g2.eval(1.0), (-0.5f64).exp(), epsilon = 1e-15);
    assert_abs_diff_eq!(g2.eval(8.0), (-2.0f64).exp(), epsilon = 1e-15);
    // Means swapped: the minimum of the two Gaussians (Table 6.1's LMF).
    let min = Mf::gaussian2(4.0, 1.0, 2.0, 1.0);
    assert_abs_diff_eq!(min.eval(3.0), (-0.5f64).exp(), epsilon = 1e-15);
    assert_abs_diff_eq!(min.eval(0.0), (-8.0f64).exp(), epsilon = 1e-15);
    assert_abs_diff_eq!(min.eval(5.0), (-4.5f64).exp(), epsilon = 1e-15);
}

#[test]
fn bell_and_sigmoid() {
    let b = Mf::bell(2.0, 3.0, 5.0);
    assert_eq!(b.eval(5.0), 1.0);
    assert_eq!(b.eval(7.0), 0.5);
    assert_eq!(b.eval(3.0), 0.5);
    assert_abs_diff_eq!(b.eval(9.0), 1.0 / 65.0, epsilon = 1e-15);
    let s = Mf::sigmoid(2.0, 5.0);
    assert_eq!(s.eval(5.0), 0.5);
    assert_abs_diff_eq!(s.eval(6.0), 1.0 / (1.0 + (-2.0f64).exp()), epsilon = 1e-15);
    let falling = Mf::sigmoid(-1.0, 0.0).with_height(0.5);
    assert_abs_diff_eq!(falling.eval(-40.0), 0.5, epsilon = 1e-12);
}

#[test]
fn piecewise_with_jump_and_held_ends() {
    let p = Mf::piecewise([(0.0, 0.0), (2.0, 1.0), (4.0, 1.0), (6.0, 0.5)]);
    for (x, mu) in [
        (-1.0, 0.0),
        (1.0, 0.5),
        (3.0, 1.0),
        (5.0, 0.75),
        (6.0, 0.5),
        (7.0, 0.5),
    ] {
        assert_abs_diff_eq!(p.eval(x), mu, epsilon = 1e-15);
    }
    let jump = Mf::piecewise([(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (2.0, 1.0)]);
    assert_eq!(jump.eval(0.5), 0.0);
    assert_eq!(jump.eval(1.0), 1.0);
    assert_eq!(jump.eval(1.5), 1.0);
}

#[test]
fn crisp_interval_is_closed() {
    let c = Mf::crisp(0.0, 10.0);
    assert_eq!(c.eval(0.0), 1.0);
    assert_eq!(c.eval(10.0), 1.0);
    assert_eq!(c.eval(10.000_001), 0.0);
    assert_eq!(c.eval(-1e-9), 0.0);
}

#[test]
fn validation_rejects_bad_parameters() {
    for bad in [
        Mf::triangle(2.0, 1.0, 3.0),
        Mf::triangle(1.0, 1.0, 1.0),
        Mf::trapezoid(0.0, 2.0, 1.0, 3.0),
        Mf::gaussian(0.0, 0.0),
        Mf::gaussian2(0.0, -1.0, 1.0, 1.0),
        Mf::bell(0.0, 1.0, 0.0),
        Mf::sigmoid(0.0, 1.0),
        Mf::piecewise([(0.0, 0.0)]),
        Mf::piecewise([(1.0, 0.5), (0.0, 0.5)]),
        Mf::crisp(2.0, 1.0),
        Mf::triangle(0.0, 1.0, 2.0).with_height(1.5),
        Mf::triangle(f64::NAN, 1.0, 2.0),
    ] {
        assert!(bad.validate().is_err(), "{bad:?} should be rejected");
    }
}
