//! World frame back to latitude and longitude: the inverse of [`GeoFrame::to_local`].

use super::{
    GeoError, GeoFrame, MAX_GEODETIC_EXTENT, UtmZone, WGS84_A, WGS84_F, ecef, transverse_mercator,
    wrap_pi,
};
use crate::{Point, Real};

/// The UTM inverse stops refining once the forward image is this close to the target, m.
const UTM_TOLERANCE: Real = 1e-10;
/// At most this many refinements (each shrinks the error by the scale factor's distance
/// from 0.9996, under 3% within [`MAX_GEODETIC_EXTENT`]; two usually suffice).
const UTM_MAX_REFINEMENTS: usize = 12;

impl GeoFrame {
    /// The latitude and longitude (degrees, WGS 84) of world position `p` (metres east and
    /// north of the origin): the inverse of [`GeoFrame::to_local`], so that
    /// `to_local(to_geodetic(p))` gives `p` back to well under a micrometre.
    ///
    /// - [`Projection::Tangent`](super::Projection::Tangent): the point of the ellipsoid
    ///   (height 0) whose east and north components in the origin's tangent plane are `p`,
    ///   on the origin's side of the Earth: the line through `p` along the origin's normal
    ///   meets the ellipsoid at a root of a quadratic, solved in closed form, and the
    ///   geodetic latitude of a point on the ellipsoid is `atan(z / ((1 - e²) r))`.
    /// - [`Projection::Utm`](super::Projection::Utm): Krüger's inverse series (third order
    ///   in n, Karney 2011 eqs 11 and 19-21) for a first estimate, then refined against the
    ///   forward series until the two agree to 1e-10 m, so the pair is consistent even
    ///   where the truncated series differ (by up to about 10 µm).
    ///
    /// ```
    /// use grid::Point;
    /// use grid::geo::{GeoFrame, Projection};
    /// let frame = GeoFrame::new(43.8253, -70.3304, Projection::Tangent)?;
    /// let (lat, lon) = frame.to_geodetic(Point::new(0.0, 111.108841))?;
    /// assert!((lat - 43.8263).abs() < 1e-9 && (lon + 70.3304).abs() < 1e-9);
    /// # Ok::<(), grid::geo::GeoError>(())
    /// ```
    ///
    /// # Errors
    /// [`GeoError::OutOfExtent`] for a position that is not finite or farther than
    /// [`MAX_GEODETIC_EXTENT`] from the origin; [`GeoError::InvalidLatitude`] when the
    /// position lies beyond UTM's latitude limits (84 N, 80 S).
    pub fn to_geodetic(&self, p: Point) -> Result<(Real, Real), GeoError> {
        let distance = p.x.hypot(p.y);
        if !(distance.is_finite() && distance <= MAX_GEODETIC_EXTENT) {
            return Err(GeoError::OutOfExtent {
                x: p.x,
                y: p.y,
                max: MAX_GEODETIC_EXTENT,
            });
        }
        let (lat, lon) = match self.utm {
            None => tangent_inverse(self.lat_deg.to_radians(), self.lon_deg.to_radians(), p)?,
            Some(u) => utm_inverse(&u, p)?,
        };
        let (lat_deg, lon_deg) = (lat.to_degrees(), wrap_pi(lon).to_degrees());
        super::check(lat_deg, lon_deg, self.projection)?;
        Ok((lat_deg, lon_deg))
    }
}

/// The tangent plane's inverse (see [`GeoFrame::to_geodetic`]), radians in and out.
fn tangent_inverse(lat0: Real, lon0: Real, p: Point) -> Result<(Real, Real), GeoError> {
    let e2 = WGS84_F * (2.0 - WGS84_F);
    let (a2, b2) = (WGS84_A * WGS84_A, WGS84_A * WGS84_A * (1.0 - e2));
    let o = ecef(lat0, lon0);
    let east = [-lon0.sin(), lon0.cos(), 0.0];
    let north = [
        -lat0.sin() * lon0.cos(),
        -lat0.sin() * lon0.sin(),
        lat0.cos(),
    ];
    let up = [lat0.cos() * lon0.cos(), lat0.cos() * lon0.sin(), lat0.sin()];
    // d: the offset from the origin within the tangent plane; the point sits at
    // o + d + u * up on the ellipsoid x²/a² + y²/a² + z²/b² = 1.
    let d: [Real; 3] = std::array::from_fn(|i| p.x * east[i] + p.y * north[i]);
    let q: [Real; 3] = std::array::from_fn(|i| o[i] + d[i]);
    let w = [1.0 / a2, 1.0 / a2, 1.0 / b2];
    let dot = |x: &[Real; 3], y: &[Real; 3]| (0..3).map(|i| w[i] * x[i] * y[i]).sum::<Real>();
    let qa = dot(&up, &up);
    let qb = 2.0 * dot(&q, &up);
    // o is on the ellipsoid and d is tangent to it there: q's level is 1 + |d|² in the
    // ellipsoid's metric, computed from d so that no cancellation of 1 - 1 enters.
    let qc = dot(&d, &d) + 2.0 * dot(&o, &d) + (dot(&o, &o) - 1.0);
    let disc = qb * qb - 4.0 * qa * qc;
    if !(disc >= 0.0 && qb > 0.0) {
        return Err(GeoError::OutOfExtent {
            x: p.x,
            y: p.y,
            max: MAX_GEODETIC_EXTENT,
        });
    }
    // The root nearer the plane (u = 0 at the origin), in the form without cancellation.
    let u = -2.0 * qc / (qb + disc.sqrt());
    let s: [Real; 3] = std::array::from_fn(|i| q[i] + u * up[i]);
    let r = s[0].hypot(s[1]);
    Ok((s[2].atan2((1.0 - e2) * r), s[1].atan2(s[0])))
}

/// The UTM inverse (see [`GeoFrame::to_geodetic`]), radians out.
fn utm_inverse(u: &UtmZone, p: Point) -> Result<(Real, Real), GeoError> {
    let target = (p.x + u.origin.0, p.y + u.origin.1);
    let (mut lat, mut dlon) = kruger_inverse(target.0, target.1);
    let e2 = WGS84_F * (2.0 - WGS84_F);
    for _ in 0..UTM_MAX_REFINEMENTS {
        let t = transverse_mercator(lat, dlon);
        let (de, dn) = (target.0 - t.easting, target.1 - t.northing);
        if de.hypot(dn) <= UTM_TOLERANCE {
            break;
        }
        // The projection is conformal: a small grid step is a true (east, north) step
        // rotated by the convergence and scaled by about 0.9996.
        let (sg, cg) = t.convergence.sin_cos();
        let (true_e, true_n) = (de * cg + dn * sg, -de * sg + dn * cg);
        let w = 1.0 - e2 * lat.sin().powi(2);
        let rho = WGS84_A * (1.0 - e2) / w.powf(1.5);
        let nu = WGS84_A / w.sqrt();
        lat += true_n / (super::UTM_K0 * rho);
        dlon += true_e / (super::UTM_K0 * nu * lat.cos());
    }
    if !(lat.is_finite() && dlon.is_finite()) {
        return Err(GeoError::OutOfExtent {
            x: p.x,
            y: p.y,
            max: MAX_GEODETIC_EXTENT,
        });
    }
    Ok((lat, u.lon0 + dlon))
}

/// Krüger's inverse series to third order in n (Karney 2011, eq 36's β and eqs 19-21 for
/// the latitude): easting (with false easting) and northing, m, to latitude and the
/// longitude from the central meridian, radians.
fn kruger_inverse(easting: Real, northing: Real) -> (Real, Real) {
    let f = WGS84_F;
    let n = f / (2.0 - f);
    let big_a = WGS84_A / (1.0 + n) * (1.0 + n * n / 4.0 + n.powi(4) / 64.0);
    let beta = [
        n / 2.0 - 2.0 * n * n / 3.0 + 37.0 * n.powi(3) / 96.0,
        n * n / 48.0 + n.powi(3) / 15.0,
        17.0 * n.powi(3) / 480.0,
    ];
    let xi = northing / (super::UTM_K0 * big_a);
    let eta = (easting - super::UTM_E0) / (super::UTM_K0 * big_a);
    let (mut xi_p, mut eta_p) = (xi, eta);
    for (j, b) in beta.iter().enumerate() {
        let k = 2.0 * (j as Real + 1.0);
        xi_p -= b * (k * xi).sin() * (k * eta).cosh();
        eta_p -= b * (k * xi).cos() * (k * eta).sinh();
    }
    // tau' = tan of the conformal latitude; then the geodetic latitude by Newton on
    // tau' = tau sqrt(1 + sigma²) - sigma sqrt(1 + tau²), sigma = sinh(e atanh(e tau /
    // sqrt(1 + tau²))).
    let tau_p = xi_p.sin() / (eta_p.sinh().powi(2) + xi_p.cos().powi(2)).sqrt();
    let dlon = eta_p.sinh().atan2(xi_p.cos());
    let e = (f * (2.0 - f)).sqrt();
    let mut tau = tau_p;
    for _ in 0..8 {
        let s1 = (1.0 + tau * tau).sqrt();
        let sigma = (e * (e * tau / s1).atanh()).sinh();
        let tau_i = tau * (1.0 + sigma * sigma).sqrt() - sigma * s1;
        let dtau = (tau_p - tau_i) / (1.0 + tau_i * tau_i).sqrt()
            * (1.0 + (1.0 - e * e) * tau * tau)
            / ((1.0 - e * e) * s1);
        tau += dtau;
        if dtau.abs() < 1e-14 * tau.abs().max(1.0) {
            break;
        }
    }
    (tau.atan(), dlon)
}
