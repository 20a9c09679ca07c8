//! The exact shape checker: corner rules, and agreement with parry's own distance queries.

use grid::na::Isometry2;
use grid::parry::query;
use grid::parry::shape::{Segment, SharedShape};
use grid::{CollisionChecker, GridError, Obstacle, Point, ShapeChecker};
use proptest::prelude::*;

fn bounds() -> (Point, Point) {
    (Point::new(-10.0, -10.0), Point::new(10.0, 10.0))
}

#[test]
fn raw_shapes_touching_at_a_corner_pinch_the_segment() {
    let a = Obstacle::Rectangle {
        min: [0.0, 0.0],
        max: [1.0, 1.0],
    };
    let b = Obstacle::Rectangle {
        min: [1.0, 1.0],
        max: [2.0, 2.0],
    };
    let c = ShapeChecker::new(&[a, b], 0.0, bounds()).unwrap();
    assert!(!c.segment_free(Point::new(0.0, 2.0), Point::new(2.0, 0.0)));
    // The corner is the only passage, so a hair off it clips b; staying on one side is free.
    let e = 1e-12;
    assert!(!c.segment_free(Point::new(0.0, 2.0 + e), Point::new(2.0 + e, 0.0)));
    assert!(c.segment_free(Point::new(-1.0, 1.5), Point::new(0.5, 1.5 + e)));
    // Touching a single corner is touching.
    assert!(!c.point_free(Point::new(1.0, 0.0)));
    assert!(c.point_free(Point::new(1.0 + e, 0.0)));
}

#[test]
fn inflated_shapes_touching_at_a_point_pinch_the_segment() {
    // Discs of radius 1 at (0,0) and (4,0) inflated by 1 touch at (2, 0).
    let d = |x: f64| Obstacle::Circle {
        center: [x, 0.0],
        radius: 1.0,
    };
    let c = ShapeChecker::new(&[d(0.0), d(4.0)], 1.0, bounds()).unwrap();
    assert!(!c.point_free(Point::new(2.0, 0.0)));
    assert!(!c.segment_free(Point::new(2.0, -5.0), Point::new(2.0, 5.0)));
    assert!(c.point_free(Point::new(2.0, 0.01)));
    // Rectangles [0,1]x[-1,0] and [3,4]x[0,1] inflated by 1 touch only at (2, 0).
    let r1 = Obstacle::Rectangle {
        min: [0.0, -1.0],
        max: [1.0, 0.0],
    };
    let r2 = Obstacle::Rectangle {
        min: [3.0, 0.0],
        max: [4.0, 1.0],
    };
    let c = ShapeChecker::new(&[r1, r2], 1.0, bounds()).unwrap();
    assert!(!c.point_free(Point::new(2.0, 0.0)));
    assert!(!c.point_free(Point::new(2.0, -0.5))); // 1 m from r1's east edge
    assert!(!c.point_free(Point::new(2.0, 0.5))); // 1 m from r2's west edge
    assert!(c.point_free(Point::new(1.9, 0.5)));
    assert!(c.point_free(Point::new(2.0, 1.5)));
}

#[test]
fn bounds_are_the_open_box() {
    let c = ShapeChecker::new(&[], 0.0, bounds()).unwrap();
    assert!(c.point_free(Point::new(0.0, 0.0)));
    assert!(!c.point_free(Point::new(10.0, 0.0)));
    assert!(!c.segment_free(Point::new(0.0, 0.0), Point::new(0.0, 10.5)));
    assert_eq!(c.clearance(Point::new(9.0, 0.0)), Some(1.0));
    assert_eq!(c.distance_to_obstacles(Point::new(0.0, 0.0)), f64::INFINITY);
    assert!(matches!(
        ShapeChecker::new(&[], -1.0, bounds()),
        Err(GridError::InvalidInflation { .. })
    ));
    assert!(matches!(
        ShapeChecker::new(&[], 0.0, (Point::new(0.0, 0.0), Point::new(0.0, 1.0))),
        Err(GridError::InvalidBounds { .. })
    ));
    assert!(matches!(
        ShapeChecker::new(
            &[Obstacle::Circle {
                center: [f64::NAN, 0.0],
                radius: 1.0
            }],
            0.0,
            bounds()
        ),
        Err(GridError::NonFinite { .. })
    ));
}

#[test]
fn non_convex_polygon_notch_is_free() {
    // A U opening north: the notch between the arms is free space.
    let u = Obstacle::Polygon {
        points: vec![
            [0.0, 0.0],
            [6.0, 0.0],
            [6.0, 5.0],
            [4.0, 5.0],
            [4.0, 2.0],
            [2.0, 2.0],
            [2.0, 5.0],
            [0.0, 5.0],
        ],
    };
    let c = ShapeChecker::new(&[u], 0.5, bounds()).unwrap();
    assert!(c.point_free(Point::new(3.0, 4.0)));
    assert!(!c.point_free(Point::new(3.0, 2.5))); // exactly 0.5 above the bottom of the notch
    assert!(c.segment_free(Point::new(3.0, 9.0), Point::new(3.0, 2.6)));
    assert!(c.segment_free(Point::new(1.0, 9.0), Point::new(5.0, 9.0)));
    assert!(!c.segment_free(Point::new(-1.0, 3.0), Point::new(7.0, 3.0)));
    assert!((c.distance_to_obstacles(Point::new(3.0, 4.0)) - 1.0).abs() < 1e-12);
    assert!(
        (c.path_distance_to_obstacles(&[
            Point::new(3.0, 9.0),
            Point::new(3.0, 3.0),
            Point::new(3.0, 8.0)
        ]) - 1.0)
            .abs()
            < 1e-12
    );
}

fn obstacle() -> impl Strategy<Value = Obstacle> {
    let c = -6.0..6.0f64;
    prop_oneof![
        (c.clone(), c.clone(), 0.2..4.0f64, 0.2..4.0f64).prop_map(|(x, y, w, h)| {
            Obstacle::Rectangle {
                min: [x, y],
                max: [x + w, y + h],
            }
        }),
        (c.clone(), c.clone(), 0.2..4.0f64, 0.2..4.0f64, -3.2..3.2f64).prop_map(
            |(x, y, w, h, a)| {
                Obstacle::RotatedRectangle {
                    center: [x, y],
                    size: [w, h],
                    angle: a,
                }
            }
        ),
        (c.clone(), c.clone(), 0.2..3.0f64).prop_map(|(x, y, r)| Obstacle::Circle {
            center: [x, y],
            radius: r
        }),
        (c.clone(), c, 0.5..3.0f64, 0.0..1.0f64).prop_map(|(x, y, r, phase)| {
            // A regular pentagon: convex by construction.
            let points = (0..5)
                .map(|k| {
                    let t = phase + k as f64 * std::f64::consts::TAU / 5.0;
                    [x + r * t.cos(), y + r * t.sin()]
                })
                .collect();
            Obstacle::ConvexPolygon { points }
        }),
    ]
}

fn parry_segment_distance(o: &Obstacle, a: Point, b: Point) -> f64 {
    let (iso, shape): (Isometry2<f64>, SharedShape) = o.to_parry().unwrap();
    let seg = Segment::new(a, b);
    query::distance(&Isometry2::identity(), &seg, &iso, shape.0.as_ref()).unwrap()
}

proptest! {
    /// Away from ties (parry's GJK has a tolerance) the exact checker and parry agree.
    #[test]
    fn segment_decisions_agree_with_parry(obs in proptest::collection::vec(obstacle(), 1..4),
                                          r in 0.0..1.5f64,
                                          ax in -9.0..9.0f64, ay in -9.0..9.0f64, bx in -9.0..9.0f64, by in -9.0..9.0f64) {
        let (a, b) = (Point::new(ax, ay), Point::new(bx, by));
        let checker = ShapeChecker::new(&obs, r, bounds()).unwrap();
        let d: Vec<f64> = obs.iter().map(|o| parry_segment_distance(o, a, b)).collect();
        let dmin = d.iter().copied().fold(f64::INFINITY, f64::min);
        prop_assume!((dmin - r).abs() > 1e-6);
        prop_assert_eq!(checker.segment_free(a, b), dmin > r);
        prop_assert!((checker.segment_distance_to_obstacles(a, b) - dmin).abs() < 1e-6);
        let pd = obs.iter().map(|o| o.distance_to_point(a).unwrap()).fold(f64::INFINITY, f64::min);
        prop_assert!((checker.distance_to_obstacles(a) - pd).abs() < 1e-9);
        if (pd - r).abs() > 1e-9 {
            prop_assert_eq!(checker.point_free(a), pd > r);
        }
    }

    /// The parry constructor builds the same checker as the obstacle one.
    #[test]
    fn from_parry_matches_new(obs in proptest::collection::vec(obstacle(), 1..4),
                              ax in -9.0..9.0f64, ay in -9.0..9.0f64, bx in -9.0..9.0f64, by in -9.0..9.0f64) {
        let shapes: Vec<_> = obs.iter().map(|o| o.to_parry().unwrap()).collect();
        let p = ShapeChecker::from_parry(&shapes, 0.3, bounds()).unwrap();
        let n = ShapeChecker::new(&obs, 0.3, bounds()).unwrap();
        let (a, b) = (Point::new(ax, ay), Point::new(bx, by));
        let (dp, dn) = (p.segment_distance_to_obstacles(a, b), n.segment_distance_to_obstacles(a, b));
        prop_assert!((dp - dn).abs() < 1e-9, "{} vs {}", dp, dn);
    }
}

proptest! {
    /// A checker sharing an obstacle set answers bit for bit as one built from the obstacles.
    #[test]
    fn from_set_matches_new(obs in proptest::collection::vec(obstacle(), 1..4),
                            r in 0.0..1.5f64,
                            ax in -9.0..9.0f64, ay in -9.0..9.0f64, bx in -9.0..9.0f64, by in -9.0..9.0f64) {
        let set = grid::ObstacleSet::new(obs.clone()).unwrap();
        let s = ShapeChecker::from_set(set.clone(), r, bounds()).unwrap();
        let n = ShapeChecker::new(&obs, r, bounds()).unwrap();
        let (a, b) = (Point::new(ax, ay), Point::new(bx, by));
        prop_assert_eq!(s.len(), n.len());
        prop_assert_eq!(s.point_free(a), n.point_free(a));
        prop_assert_eq!(s.segment_free(a, b), n.segment_free(a, b));
        prop_assert_eq!(s.clearance(a).map(f64::to_bits), n.clearance(a).map(f64::to_bits));
        prop_assert_eq!(s.distance_to_obstacles(a).to_bits(), n.distance_to_obstacles(a).to_bits());
        prop_assert_eq!(
            s.path_distance_to_obstacles(&[a, b]).to_bits(),
            n.path_distance_to_obstacles(&[a, b]).to_bits()
        );
        prop_assert_eq!(s.obstacle_set(), Some(&set));
        prop_assert!(n.obstacle_set().is_none());
    }
}
