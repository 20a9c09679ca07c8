//! Geodetic to world frame (issue 17): the tangent plane against GeographicLib's geodesics,
//! UTM against PROJ. The reference numbers were computed once with GeographicLib 2 and
//! pyproj 3.7 (PROJ, EPSG:32619) by the script in the comment below.
//
// from geographiclib.geodesic import Geodesic; from pyproj import Transformer, Proj
// g = Geodesic.WGS84; r = g.Direct(43.8253, -70.3304, az, s)  -> lat2, lon2
// tr = Transformer.from_crs("EPSG:4326", "EPSG:32619", always_xy=True)
// E, N = tr.transform(lon, lat); x, y = E - E0, N - N0 (E0, N0 of the origin)
// Proj("EPSG:32619").get_factors(lon, lat).meridian_convergence

use grid::geo::{GeoError, GeoFrame, Projection};

const LAT0: f64 = 43.8253;
const LON0: f64 = -70.3304;

/// (azimuth deg, geodesic distance m, lat2, lon2) from the origin, by GeographicLib.
const GEODESICS: [(f64, f64, f64, f64); 5] = [
    (0.0, 1000.0, 43.834300177531, -70.330400000000),
    (45.0, 1000.0, 43.831663749935, -70.321608705898),
    (135.0, 5000.0, 43.793471007801, -70.286471533340),
    (270.0, 10000.0, 43.825232389219, -70.454714371593),
    (200.0, 250.0, 43.823185642890, -70.331462913764),
];

/// (lat, lon, x, y, PROJ meridian convergence deg) in UTM zone 19 relative to the origin.
const UTM: [(f64, f64, f64, f64, f64); 5] = [
    (43.82512, -70.3304, -0.321503, -19.991820, -0.921335273),
    (43.824, -70.3285, 150.460200, -146.840545, -0.920000493),
    (43.9, -70.1, 18636.795177, 8024.496386, -0.762791180),
    (43.5, -69.2, 90807.657582, -36968.897896, -0.137671213),
    (44.5, -71.9, -123568.801987, 78170.684575, -2.033529234),
];

#[test]
fn tangent_plane_matches_geodesics_within_the_stated_error() {
    let frame = GeoFrame::new(LAT0, LON0, Projection::Tangent).unwrap();
    for (az, s, lat, lon) in GEODESICS {
        let p = frame.to_local(lat, lon).unwrap();
        let (ex, ey) = (s * az.to_radians().sin(), s * az.to_radians().cos());
        let err = (p.x - ex).hypot(p.y - ey);
        // The 12 printed decimals of the reference put 1e-7 m of noise on it.
        let bound = frame.max_error(s) + 1e-6;
        assert!(err <= bound, "az {az} s {s}: error {err} m > {bound} m");
    }
    // s^3 / (6 R^2): 4.15 mm at 10 km, and the error there is of that size (it is the
    // tangent plane's real error, not slack).
    assert!((frame.max_error(10_000.0) - 0.004152).abs() < 1e-5);
    let p = frame.to_local(GEODESICS[3].2, GEODESICS[3].3).unwrap();
    assert!(((p.x + 10_000.0).hypot(p.y) - 0.0041).abs() < 0.0002);
}

#[test]
fn utm_matches_proj_to_a_millimetre() {
    let frame = GeoFrame::new(LAT0, LON0, Projection::Utm).unwrap();
    assert_eq!(frame.utm_zone(), Some(19));
    for (lat, lon, x, y, conv_deg) in UTM {
        let p = frame.to_local(lat, lon).unwrap();
        assert!((p.x - x).abs() < 1e-3, "{lat} {lon}: x {} vs {x}", p.x);
        assert!((p.y - y).abs() < 1e-3, "{lat} {lon}: y {} vs {y}", p.y);
        let c = frame.convergence(lat, lon).unwrap().to_degrees();
        assert!(
            (c - conv_deg).abs() < 1e-6,
            "{lat} {lon}: convergence {c} vs {conv_deg}"
        );
    }
}

#[test]
fn convergence_is_the_angle_from_grid_north_to_true_north() {
    // True north at a point, seen in the frame: a small step north in latitude.
    let frame = GeoFrame::new(LAT0, LON0, Projection::Utm).unwrap();
    let (lat, lon) = (44.5, -71.9);
    let a = frame.to_local(lat, lon).unwrap();
    let b = frame.to_local(lat + 1e-4, lon).unwrap();
    let ccw_from_y = (-(b.x - a.x)).atan2(b.y - a.y);
    let c = frame.convergence(lat, lon).unwrap();
    assert!((ccw_from_y - c).abs() < 1e-6, "{ccw_from_y} vs {c}");
    // A vessel heading true north has world yaw pi/2 + convergence.
    let yaw = frame
        .true_to_grid_yaw(std::f64::consts::FRAC_PI_2, lat, lon)
        .unwrap();
    assert!((yaw - (ccw_from_y + std::f64::consts::FRAC_PI_2)).abs() < 1e-6);
    let tangent = GeoFrame::new(LAT0, LON0, Projection::Tangent).unwrap();
    assert_eq!(tangent.convergence(lat, lon).unwrap(), 0.0);
}

#[test]
fn bad_coordinates_are_errors() {
    assert!(matches!(
        GeoFrame::new(91.0, 0.0, Projection::Tangent),
        Err(GeoError::InvalidLatitude { .. })
    ));
    assert!(matches!(
        GeoFrame::new(85.0, 0.0, Projection::Utm),
        Err(GeoError::InvalidLatitude { .. })
    ));
    assert!(matches!(
        GeoFrame::new(0.0, f64::NAN, Projection::Tangent),
        Err(GeoError::InvalidLongitude { .. })
    ));
    let frame = GeoFrame::new(LAT0, LON0, Projection::Tangent).unwrap();
    let e = frame.to_local(f64::INFINITY, 0.0).unwrap_err();
    assert_eq!(e.to_string(), "latitude inf degrees is outside [-90, 90]");
}

// The inverse, world frame to latitude and longitude (issue 17, GeoJSON out). Reference
// values by pyproj 3.7.2 (PROJ 9.5.1), script:
//
// from pyproj import Transformer
// fwd = Transformer.from_crs("EPSG:4326", "EPSG:32619", always_xy=True)
// inv = Transformer.from_crs("EPSG:32619", "EPSG:4326", always_xy=True)
// E0, N0 = fwd.transform(-70.3304, 43.8253); lon, lat = inv.transform(E0 + x, N0 + y)
// enu = Transformer.from_pipeline("+proj=pipeline +step +proj=cart +ellps=WGS84 "
//     "+step +proj=topocentric +ellps=WGS84 +lat_0=43.8253 +lon_0=-70.3304 +h_0=0")
// e, n, up = enu.transform(lon, lat, 0.0)

/// (x, y, lat, lon): PROJ's inverse UTM (EPSG:32619) of the origin's easting and
/// northing plus (x, y).
const UTM_INVERSE: [(f64, f64, f64, f64); 5] = [
    (0.0, 0.0, 43.825300000000, -70.330400000000),
    (100.0, -50.0, 43.824864401039, -70.329146705455),
    (-2500.0, 3000.0, 43.851937533316, -70.362096632295),
    (40000.0, 25000.0, 44.055074384487, -69.836161262527),
    (-150000.0, -90000.0, 42.979235812826, -72.151587667726),
];

/// (lat, lon, east, north): PROJ's geocentric (`cart`) then `topocentric` conversion of a
/// point at height 0 to the origin's tangent plane (its up component, dropped, is
/// -0.001 to -1497 m).
const TANGENT_FORWARD: [(f64, f64, f64, f64); 5] = [
    (43.8263, -70.3304, 0.0, 111.108841),
    (43.82, -70.34, -772.303469, -588.831730),
    (43.87, -70.25, 6462.639327, 4969.723621),
    (43.6, -70.9, -45990.498191, -24873.958475),
    (44.7, -69.1, 97510.563619, 97915.622847),
];

#[test]
fn utm_inverse_matches_proj() {
    let frame = GeoFrame::new(LAT0, LON0, Projection::Utm).unwrap();
    for (x, y, lat, lon) in UTM_INVERSE {
        let (la, lo) = frame.to_geodetic(grid::Point::new(x, y)).unwrap();
        // 1e-8 degrees is 1.1 mm of latitude: the forward series' stated millimetre.
        assert!((la - lat).abs() < 1e-8, "({x}, {y}): lat {la} vs {lat}");
        assert!((lo - lon).abs() < 1e-8, "({x}, {y}): lon {lo} vs {lon}");
    }
}

#[test]
fn tangent_inverse_recovers_the_points_proj_projected() {
    let frame = GeoFrame::new(LAT0, LON0, Projection::Tangent).unwrap();
    for (lat, lon, e, n) in TANGENT_FORWARD {
        let (la, lo) = frame.to_geodetic(grid::Point::new(e, n)).unwrap();
        // PROJ's east and north are printed to 1e-6 m; 1e-10 degrees is 11 um.
        assert!((la - lat).abs() < 1e-10, "{lat} {lon}: lat {la}");
        assert!((lo - lon).abs() < 1e-10, "{lat} {lon}: lon {lo}");
    }
}

#[test]
fn positions_beyond_the_extent_are_errors() {
    let frame = GeoFrame::new(LAT0, LON0, Projection::Tangent).unwrap();
    let e = frame.to_geodetic(grid::Point::new(0.0, 1.5e6)).unwrap_err();
    assert_eq!(
        e.to_string(),
        "world position (0, 1500000) m is not within 1000000 m of the geodetic origin"
    );
    assert!(matches!(
        frame.to_geodetic(grid::Point::new(f64::NAN, 0.0)),
        Err(GeoError::OutOfExtent { .. })
    ));
    // UTM stops at 84 N: 500 km north of 80 N is beyond it.
    let utm = GeoFrame::new(80.0, 10.0, Projection::Utm).unwrap();
    assert!(matches!(
        utm.to_geodetic(grid::Point::new(0.0, 5.0e5)),
        Err(GeoError::InvalidLatitude { .. })
    ));
}

proptest::proptest! {
    /// world -> geodetic -> world within 1e-6 m for every position within
    /// `MAX_GEODETIC_EXTENT` of an origin anywhere (UTM: origins whose 1000 km disc stays
    /// inside UTM's latitudes, 70 S to 74 N).
    #[test]
    fn world_geodetic_world_round_trips(
        lat0 in -89.9..89.9f64,
        lon0 in -180.0..180.0f64,
        r in 0.0..grid::geo::MAX_GEODETIC_EXTENT,
        az in 0.0..std::f64::consts::TAU,
        utm in proptest::bool::ANY,
    ) {
        let (lat0, projection) = if utm {
            (lat0 * 72.0 / 89.9 + 2.0, Projection::Utm)
        } else {
            (lat0, Projection::Tangent)
        };
        let frame = GeoFrame::new(lat0, lon0, projection).unwrap();
        let p = grid::Point::new(r * az.sin(), r * az.cos());
        let (lat, lon) = frame.to_geodetic(p).unwrap();
        let q = frame.to_local(lat, lon).unwrap();
        let err = (q.x - p.x).hypot(q.y - p.y);
        proptest::prop_assert!(err < 1e-6, "{projection:?} origin ({lat0}, {lon0}) p {p:?}: {err} m");
    }
}
