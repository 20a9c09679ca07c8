//! `ObstacleSet`: obstacles prepared once, with segment distance, contact and nearest
//! queries checked against distances worked out by hand.

use grid::{GridError, Obstacle, ObstacleSet, Point};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

/// The box [4, 6] x [1, 3] and the unit circle at (0, 10).
fn two() -> ObstacleSet {
    ObstacleSet::new(vec![
        Obstacle::Rectangle {
            min: [4.0, 1.0],
            max: [6.0, 3.0],
        },
        Obstacle::Circle {
            center: [0.0, 10.0],
            radius: 1.0,
        },
    ])
    .unwrap()
}

#[test]
fn prepared_shapes_carry_their_bounding_volumes() {
    let set = two();
    assert_eq!((set.len(), set.is_empty()), (2, false));
    assert_eq!(set.obstacles().len(), set.shapes().len());
    let boxed = &set.shapes()[0];
    assert_eq!(boxed.aabb().mins, Point::new(4.0, 1.0));
    assert_eq!(boxed.aabb().maxs, Point::new(6.0, 3.0));
    // The box's bounding circle: centred at (5, 2) through its corners, radius sqrt 2.
    assert_eq!(*boxed.bounding_sphere().center(), Point::new(5.0, 2.0));
    assert!(close(boxed.bounding_sphere().radius(), 2f64.sqrt()));
    let disc = &set.shapes()[1];
    assert_eq!(disc.aabb().mins, Point::new(-1.0, 9.0));
    assert_eq!(disc.aabb().maxs, Point::new(1.0, 11.0));
    // (3, 6) is 5 m from the circle's centre (0, 10): 4 m from its rim.
    assert!(close(disc.distance_to_point(Point::new(3.0, 6.0)), 4.0));
    assert_eq!(disc.distance_to_point(Point::new(0.5, 10.0)), 0.0);
}

#[test]
fn segment_distance_and_where_it_is_attained() {
    let set = two();
    let p = Point::new;
    // Below the box: 1 m, attained anywhere over x in [4, 6], t in [0.4, 0.6].
    let (d, t) = set.segment_distance(0, p(0.0, 0.0), p(10.0, 0.0));
    assert!(
        close(d, 1.0) && (0.4 - 1e-12..=0.6 + 1e-12).contains(&t),
        "{d} {t}"
    );
    // Through the box at y = 2: enters at x = 4, 40% of the way.
    let (d, t) = set.segment_distance(0, p(0.0, 2.0), p(10.0, 2.0));
    assert_eq!(d, 0.0);
    assert!(close(t, 0.4), "{t}");
    // Ending short of the box: the end (2, 2) is 2 m from the west face, at t = 1.
    let (d, t) = set.segment_distance(0, p(0.0, 2.0), p(2.0, 2.0));
    assert!(close(d, 2.0) && close(t, 1.0), "{d} {t}");
    // Leaving the corner (4, 1) from (1, -3), 5 m away (a 3-4-5 triangle): the segment
    // points away from the box, so its start is the closest point.
    let (d, t) = set.segment_distance(0, p(1.0, -3.0), p(-2.0, -7.0));
    assert!(close(d, 5.0) && close(t, 0.0), "{d} {t}");
    // A zero-length segment: the point distance, t = 0. (3, 6) is 4 m from the circle.
    let (d, t) = set.segment_distance(1, p(3.0, 6.0), p(3.0, 6.0));
    assert!(close(d, 4.0) && t == 0.0);
    // Past the circle at x = 2: 1 m from its rim, at its closest point (2, 10), t = 0.5.
    let (d, t) = set.segment_distance(1, p(2.0, 5.0), p(2.0, 15.0));
    assert!(close(d, 1.0) && close(t, 0.5), "{d} {t}");
}

#[test]
fn contact_and_nearest() {
    let set = two();
    let p = Point::new;
    // (3.5, 2) is 0.5 m west of the box.
    assert_eq!(set.contact(p(3.5, 2.0), 0.5), Some(0)); // touching counts
    assert_eq!(set.contact(p(3.5, 2.0), 0.49), None);
    // (0, 8) is 1 m below the circle and sqrt(4^2 + 5^2) from the box's corner (4, 3).
    let (i, d) = set.nearest(p(0.0, 8.0)).unwrap();
    assert!(i == 1 && close(d, 1.0));
    let (i, d) = set.nearest(p(5.0, 2.0)).unwrap();
    assert!(i == 0 && d == 0.0);
    // Both obstacles within reach: the lowest index is reported.
    assert_eq!(set.contact(p(2.0, 6.0), 20.0), Some(0));
    let empty = ObstacleSet::default();
    assert!(empty.is_empty() && empty.nearest(p(0.0, 0.0)).is_none());
    assert_eq!(empty.contact(p(0.0, 0.0), 1e9), None);
}

#[test]
fn invalid_obstacles_are_named() {
    let bad = ObstacleSet::new(vec![
        Obstacle::Circle {
            center: [0.0, 0.0],
            radius: 1.0,
        },
        Obstacle::Circle {
            center: [0.0, 0.0],
            radius: -1.0,
        },
    ])
    .unwrap_err();
    match &bad {
        GridError::InvalidSetObstacle { index: 1, source } => {
            assert!(
                matches!(**source, GridError::InvalidShape { .. }),
                "{source:?}"
            );
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(bad.to_string(), "obstacle 1 is invalid");
    // push reports the obstacle's own error and leaves the set as it was.
    let mut set = two();
    let e = set.push(Obstacle::Rectangle {
        min: [1.0, 1.0],
        max: [0.0, 2.0],
    });
    assert!(matches!(e, Err(GridError::InvalidShape { .. })));
    assert_eq!(set.len(), 2);
}

#[test]
fn clones_share_until_one_grows() {
    let set = two();
    let mut grown = set.clone();
    assert_eq!(grown, set);
    let index = grown
        .push(Obstacle::Circle {
            center: [20.0, 0.0],
            radius: 2.0,
        })
        .unwrap();
    assert_eq!(index, 2);
    assert_eq!((set.len(), grown.len()), (2, 3));
    assert_ne!(grown, set);
    // The new circle is 3 m from (15, 0); the first two are farther.
    let (i, d) = grown.nearest(Point::new(15.0, 0.0)).unwrap();
    assert!(i == 2 && close(d, 3.0));
    assert_eq!(set.nearest(Point::new(15.0, 0.0)).unwrap().0, 0);
}
