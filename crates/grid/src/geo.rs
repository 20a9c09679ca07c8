//! Geodetic positions (WGS 84 latitude and longitude) to the world frame and back.
//!
//! A [`GeoFrame`] places the world frame on the Earth: its origin (0, 0) is a geodetic
//! [`GeoFrame::origin`], x points east and y north as everywhere in the workspace (see the
//! crate docs' frame section). Field logs (NMEA, a MOOS-IvP log's `NAV_LAT`/`NAV_LONG`)
//! carry latitude and longitude; [`GeoFrame::to_local`] turns them into world metres, and
//! [`GeoFrame::to_geodetic`] turns world metres back into latitude and longitude (for
//! GeoJSON and other outputs GIS tools read), exactly inverse within
//! [`MAX_GEODETIC_EXTENT`].
//!
//! # Projections
//!
//! - [`Projection::Tangent`] (the default): the local tangent plane (ENU) at the origin on
//!   the WGS 84 ellipsoid, height 0: a point's Earth-centred coordinates minus the origin's,
//!   rotated into east and north. y is true north at the origin. Against the exact
//!   geodesic (the azimuthal equidistant projection at the origin: a point at geodesic
//!   distance `s` and azimuth `az` sits at `(s sin az, s cos az)`) a point's position is off
//!   by at most [`GeoFrame::max_error`]`(s)` = `s³ / (6 R²)`, with `R = a (1 - e²)` the
//!   ellipsoid's smallest radius of curvature (6 335 439 m): 4 µm at 1 km, 4 mm at 10 km,
//!   4 m at 100 km (checked against GeographicLib in the grid tests).
//! - [`Projection::Utm`]: Universal Transverse Mercator in the origin's zone (zone from the
//!   longitude alone, `floor((lon + 180) / 6) + 1`, without the Norway and Svalbard
//!   exceptions), minus the origin's easting and northing. This is MOOS-IvP's local grid
//!   (`CMOOSGeodesy::LatLong2LocalUTM`, which `uSimMarine` uses to publish `NAV_LAT` and
//!   `NAV_LONG` from `NAV_X` and `NAV_Y`) and ROS `navsat_transform`'s. y is *grid* north,
//!   which differs from true north by the meridian convergence [`GeoFrame::convergence`]
//!   (about 0.9 degrees at the shipped MOOS log's origin), and distances carry the UTM
//!   scale factor (0.9996 on the central meridian). The series is Krüger's to third order
//!   in n (as in Karney 2011, "Transverse Mercator with an accuracy of a few nanometers"),
//!   good to about a millimetre within 3000 km of the central meridian; [`max_error`] is
//!   that millimetre.
//!
//! [`max_error`]: GeoFrame::max_error

use crate::{Point, Real};
use serde::{Deserialize, Serialize};

mod inverse;

/// How far from the origin [`GeoFrame::to_geodetic`] accepts a world position, m: 1000 km,
/// far beyond any scenario. Both projections invert exactly (to well under a micrometre)
/// within it; the tangent plane's own error against the geodesic there is `s³ / (6 R²)`
/// = 4.2 km, so a position that far out means something only as the image of
/// [`GeoFrame::to_local`].
pub const MAX_GEODETIC_EXTENT: Real = 1.0e6;

/// WGS 84 semi-major axis, m.
pub const WGS84_A: Real = 6_378_137.0;
/// WGS 84 flattening.
pub const WGS84_F: Real = 1.0 / 298.257_223_563;
/// UTM central scale factor.
const UTM_K0: Real = 0.9996;
/// UTM false easting, m.
const UTM_E0: Real = 500_000.0;

/// How latitude and longitude map to the world frame (see the [module docs](self)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Projection {
    /// The local tangent plane (east, north, up) at the origin; true north. The default.
    #[default]
    Tangent,
    /// UTM in the origin's zone minus the origin's easting and northing (MOOS-IvP's local
    /// grid); grid north.
    Utm,
}

/// A bad geodetic value.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GeoError {
    /// A latitude outside [-90, 90] degrees or not finite. UTM also refuses the poles'
    /// caps beyond 84 N and 80 S, where UPS takes over. Fix: give degrees, north positive.
    #[error("latitude {lat_deg} degrees is outside [{min}, {max}]")]
    InvalidLatitude {
        /// The latitude, degrees.
        lat_deg: Real,
        /// The smallest latitude allowed, degrees.
        min: Real,
        /// The largest latitude allowed, degrees.
        max: Real,
    },
    /// A longitude outside [-180, 180] degrees or not finite. Fix: give degrees, east
    /// positive.
    #[error("longitude {lon_deg} degrees is outside [-180, 180]")]
    InvalidLongitude {
        /// The longitude, degrees.
        lon_deg: Real,
    },
    /// A world position that is not finite or lies farther than
    /// [`MAX_GEODETIC_EXTENT`] from the origin, given to [`GeoFrame::to_geodetic`]. Fix:
    /// keep the scenario's positions within 1000 km of its `[origin]`.
    #[error("world position ({x}, {y}) m is not within {max} m of the geodetic origin")]
    OutOfExtent {
        /// East, m.
        x: Real,
        /// North, m.
        y: Real,
        /// The largest distance allowed, m.
        max: Real,
    },
}

/// The world frame placed on the Earth: a geodetic origin and a projection.
///
/// ```
/// use grid::geo::{GeoFrame, Projection};
/// let frame = GeoFrame::new(43.8253, -70.3304, Projection::Tangent)?;
/// let p = frame.to_local(43.8253, -70.3304)?;
/// assert!(p.x.abs() < 1e-9 && p.y.abs() < 1e-9);
/// // 0.001 degrees of latitude north of the origin: 111.1 m north, no east offset.
/// let q = frame.to_local(43.8263, -70.3304)?;
/// assert!((q.y - 111.10).abs() < 0.01 && q.x.abs() < 1e-6);
/// # Ok::<(), grid::geo::GeoError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeoFrame {
    lat_deg: Real,
    lon_deg: Real,
    projection: Projection,
    /// UTM: the zone's central meridian, radians, and the origin's easting and northing.
    utm: Option<UtmZone>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct UtmZone {
    zone: u8,
    lon0: Real,
    origin: (Real, Real),
}

/// A UTM easting, northing (without false northing) and meridian convergence.
#[derive(Clone, Copy, Debug)]
struct Tm {
    easting: Real,
    northing: Real,
    convergence: Real,
}

impl GeoFrame {
    /// The frame with origin (`lat_deg`, `lon_deg`), degrees north and east on WGS 84.
    ///
    /// # Errors
    /// [`GeoError::InvalidLatitude`] or [`GeoError::InvalidLongitude`] for a value out of
    /// range or not finite (UTM: latitudes beyond 84 N or 80 S).
    pub fn new(lat_deg: Real, lon_deg: Real, projection: Projection) -> Result<GeoFrame, GeoError> {
        check(lat_deg, lon_deg, projection)?;
        let utm = match projection {
            Projection::Tangent => None,
            Projection::Utm => {
                let zone = (((lon_deg + 180.0) / 6.0).floor() as i32).clamp(0, 59) as u8 + 1;
                let lon0 = (Real::from(zone) * 6.0 - 183.0).to_radians();
                let t = transverse_mercator(lat_deg.to_radians(), lon_deg.to_radians() - lon0);
                Some(UtmZone {
                    zone,
                    lon0,
                    origin: (t.easting, t.northing),
                })
            }
        };
        Ok(GeoFrame {
            lat_deg,
            lon_deg,
            projection,
            utm,
        })
    }

    /// The origin's latitude and longitude, degrees.
    pub fn origin(&self) -> (Real, Real) {
        (self.lat_deg, self.lon_deg)
    }

    /// The projection.
    pub fn projection(&self) -> Projection {
        self.projection
    }

    /// The UTM zone number (1-60) of a [`Projection::Utm`] frame.
    pub fn utm_zone(&self) -> Option<u8> {
        self.utm.map(|u| u.zone)
    }

    /// The world position of (`lat_deg`, `lon_deg`), metres east and north of the origin.
    ///
    /// # Errors
    /// As [`GeoFrame::new`], for the point.
    pub fn to_local(&self, lat_deg: Real, lon_deg: Real) -> Result<Point, GeoError> {
        check(lat_deg, lon_deg, self.projection)?;
        let (lat, lon) = (lat_deg.to_radians(), lon_deg.to_radians());
        match self.utm {
            None => Ok(enu(
                self.lat_deg.to_radians(),
                self.lon_deg.to_radians(),
                lat,
                lon,
            )),
            Some(u) => {
                let t = transverse_mercator(lat, wrap_pi(lon - u.lon0));
                Ok(Point::new(t.easting - u.origin.0, t.northing - u.origin.1))
            }
        }
    }

    /// The meridian convergence at (`lat_deg`, `lon_deg`): the angle from the frame's y
    /// axis to true north, radians counter-clockwise. A true yaw (from true east) is the
    /// world yaw minus it ([`GeoFrame::true_to_grid_yaw`]). Zero for [`Projection::Tangent`]
    /// (exact at the origin; elsewhere the tangent plane's north tilts by less than `s / R`
    /// radians at distance `s`, which is neglected).
    ///
    /// # Errors
    /// As [`GeoFrame::to_local`].
    pub fn convergence(&self, lat_deg: Real, lon_deg: Real) -> Result<Real, GeoError> {
        check(lat_deg, lon_deg, self.projection)?;
        Ok(match self.utm {
            None => 0.0,
            Some(u) => {
                transverse_mercator(lat_deg.to_radians(), wrap_pi(lon_deg.to_radians() - u.lon0))
                    .convergence
            }
        })
    }

    /// The world-frame yaw (radians CCW from the frame's +x) of a true yaw (radians CCW
    /// from true east) at (`lat_deg`, `lon_deg`): `yaw_true + convergence`, wrapped.
    ///
    /// # Errors
    /// As [`GeoFrame::to_local`].
    pub fn true_to_grid_yaw(
        &self,
        yaw_true: Real,
        lat_deg: Real,
        lon_deg: Real,
    ) -> Result<Real, GeoError> {
        Ok(crate::wrap_angle(
            yaw_true + self.convergence(lat_deg, lon_deg)?,
        ))
    }

    /// The largest position error of [`GeoFrame::to_local`] for points within `extent`
    /// metres of the origin, metres (see the [module docs](self)): `s³ / (6 R²)` for the
    /// tangent plane, 0.001 m for UTM.
    pub fn max_error(&self, extent: Real) -> Real {
        match self.projection {
            Projection::Tangent => {
                let e2 = WGS84_F * (2.0 - WGS84_F);
                let r = WGS84_A * (1.0 - e2);
                extent.abs().powi(3) / (6.0 * r * r)
            }
            Projection::Utm => 0.001,
        }
    }
}

fn check(lat_deg: Real, lon_deg: Real, projection: Projection) -> Result<(), GeoError> {
    let (min, max) = match projection {
        Projection::Tangent => (-90.0, 90.0),
        Projection::Utm => (-80.0, 84.0),
    };
    if !(lat_deg.is_finite() && (min..=max).contains(&lat_deg)) {
        return Err(GeoError::InvalidLatitude { lat_deg, min, max });
    }
    if !(lon_deg.is_finite() && (-180.0..=180.0).contains(&lon_deg)) {
        return Err(GeoError::InvalidLongitude { lon_deg });
    }
    Ok(())
}

fn wrap_pi(a: Real) -> Real {
    crate::wrap_angle(a)
}

/// Earth-centred, Earth-fixed coordinates of a point at height 0, m.
fn ecef(lat: Real, lon: Real) -> [Real; 3] {
    let e2 = WGS84_F * (2.0 - WGS84_F);
    let n = WGS84_A / (1.0 - e2 * lat.sin().powi(2)).sqrt();
    [
        n * lat.cos() * lon.cos(),
        n * lat.cos() * lon.sin(),
        n * (1.0 - e2) * lat.sin(),
    ]
}

/// East and north of (`lat`, `lon`) in the tangent plane at (`lat0`, `lon0`), radians in.
fn enu(lat0: Real, lon0: Real, lat: Real, lon: Real) -> Point {
    let (p, o) = (ecef(lat, lon), ecef(lat0, lon0));
    let d = [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
    let east = -lon0.sin() * d[0] + lon0.cos() * d[1];
    let north =
        -lat0.sin() * lon0.cos() * d[0] - lat0.sin() * lon0.sin() * d[1] + lat0.cos() * d[2];
    Point::new(east, north)
}

/// Krüger's series (third order in n) for the transverse Mercator projection with the UTM
/// scale and false easting, `dlon` radians from the central meridian.
fn transverse_mercator(lat: Real, dlon: Real) -> Tm {
    let f = WGS84_F;
    let n = f / (2.0 - f);
    let big_a = WGS84_A / (1.0 + n) * (1.0 + n * n / 4.0 + n.powi(4) / 64.0);
    let alpha = [
        n / 2.0 - 2.0 * n * n / 3.0 + 5.0 * n.powi(3) / 16.0,
        13.0 * n * n / 48.0 - 3.0 * n.powi(3) / 5.0,
        61.0 * n.powi(3) / 240.0,
    ];
    let c = 2.0 * n.sqrt() / (1.0 + n);
    let t = (lat.sin().atanh() - c * (c * lat.sin()).atanh()).sinh();
    let xi = t.atan2(dlon.cos());
    let eta = (dlon.sin() / (1.0 + t * t).sqrt()).atanh();
    let (mut e, mut nn, mut sigma, mut tau) = (eta, xi, 1.0, 0.0);
    for (j, a) in alpha.iter().enumerate() {
        let k = 2.0 * (j as Real + 1.0);
        e += a * (k * xi).cos() * (k * eta).sinh();
        nn += a * (k * xi).sin() * (k * eta).cosh();
        sigma += k * a * (k * xi).cos() * (k * eta).cosh();
        tau += k * a * (k * xi).sin() * (k * eta).sinh();
    }
    let s = (1.0 + t * t).sqrt();
    let convergence = (tau * s + sigma * t * dlon.tan()).atan2(sigma * s - tau * t * dlon.tan());
    Tm {
        easting: UTM_E0 + UTM_K0 * big_a * e,
        northing: UTM_K0 * big_a * nn,
        convergence,
    }
}
