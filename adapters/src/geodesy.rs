//! From the planner's local frame (x east, y north, metres; docs/model.md "Local planar frame") to
//! WGS84 latitude and longitude, and back.
//!
//! The local frame is read as the azimuthal equidistant projection about the home point: a
//! point at `(east_m, north_m)` lies on the WGS84 ellipsoid at geodesic distance
//! `hypot(east_m, north_m)` from home, at azimuth `atan2(east_m, north_m)` (clockwise from
//! north). Both directions are solved with Karney's geodesic algorithms (the
//! `geographiclib-rs` crate, accurate to 15 nm). Distances from home and bearings from home are
//! therefore exact; compared with the tangent-plane ENU frame (the other common reading,
//! `map_3d::enu2geodetic`) the ground position differs by about `d^3 / (3 R^2)`, 8 mm at
//! `d = 10 km` (measured by the test `differs_from_tangent_plane_enu_by_millimetres_at_10_km`
//! and stated in docs/mavlink.md).

use crate::error::AdapterError;
use geographiclib_rs::{DirectGeodesic, Geodesic, InverseGeodesic};
use serde::{Deserialize, Serialize};

/// A WGS84 position: latitude and longitude in degrees, altitude in metres (above mean sea
/// level for a home point, above home for mission items in a relative-altitude frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GeoPoint {
    /// Latitude, degrees north, in `[-90, 90]`.
    pub lat_deg: f64,
    /// Longitude, degrees east, in `[-180, 180]`.
    pub lon_deg: f64,
    /// Altitude, metres.
    pub alt_m: f64,
}

impl GeoPoint {
    /// A checked point.
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] naming `field` when a coordinate is not finite or the
    /// latitude or longitude is out of range.
    pub fn new(lat_deg: f64, lon_deg: f64, alt_m: f64, field: &str) -> Result<Self, AdapterError> {
        if !lat_deg.is_finite() || lat_deg.abs() > 90.0 {
            return Err(AdapterError::invalid(
                format!("{field}.lat_deg"),
                lat_deg,
                "must be finite and in [-90, 90]",
            ));
        }
        if !lon_deg.is_finite() || lon_deg.abs() > 180.0 {
            return Err(AdapterError::invalid(
                format!("{field}.lon_deg"),
                lon_deg,
                "must be finite and in [-180, 180]",
            ));
        }
        if !alt_m.is_finite() {
            return Err(AdapterError::invalid(
                format!("{field}.alt_m"),
                alt_m,
                "must be finite",
            ));
        }
        Ok(GeoPoint {
            lat_deg,
            lon_deg,
            alt_m,
        })
    }

    /// Parses `LAT,LON,ALT` (degrees, degrees, metres), as the CLI's `--home` takes it.
    ///
    /// # Errors
    /// [`AdapterError::InvalidParameter`] naming `field` when the text is not three numbers or
    /// they are out of range.
    pub fn parse(text: &str, field: &str) -> Result<Self, AdapterError> {
        let parts: Vec<&str> = text.split(',').map(str::trim).collect();
        if parts.len() != 3 {
            return Err(AdapterError::invalid(
                field,
                text,
                "expected LAT,LON,ALT (degrees, degrees, metres)",
            ));
        }
        let mut v = [0.0; 3];
        for (k, p) in parts.iter().enumerate() {
            v[k] = p
                .parse::<f64>()
                .map_err(|_| AdapterError::invalid(field, text, "expected three numbers"))?;
        }
        GeoPoint::new(v[0], v[1], v[2], field)
    }
}

/// The local frame anchored at a home point (its origin).
#[derive(Debug, Clone)]
pub struct LocalFrame {
    home: GeoPoint,
    geodesic: Geodesic,
}

impl LocalFrame {
    /// The frame whose origin is `home`.
    pub fn new(home: GeoPoint) -> Self {
        LocalFrame {
            home,
            geodesic: Geodesic::wgs84(),
        }
    }

    /// The origin.
    pub fn home(&self) -> GeoPoint {
        self.home
    }

    /// Latitude and longitude, degrees, of the local point `(east_m, north_m)`.
    pub fn to_geodetic(&self, east_m: f64, north_m: f64) -> (f64, f64) {
        let distance_m = east_m.hypot(north_m);
        if distance_m == 0.0 {
            return (self.home.lat_deg, self.home.lon_deg);
        }
        let azimuth_deg = east_m.atan2(north_m).to_degrees();
        self.geodesic
            .direct(self.home.lat_deg, self.home.lon_deg, azimuth_deg, distance_m)
    }

    /// The local point `(east_m, north_m)` of a latitude and longitude in degrees; the inverse
    /// of [`LocalFrame::to_geodetic`].
    pub fn to_local(&self, lat_deg: f64, lon_deg: f64) -> (f64, f64) {
        let (distance_m, azimuth_deg, _, _): (f64, f64, f64, f64) =
            self.geodesic
                .inverse(self.home.lat_deg, self.home.lon_deg, lat_deg, lon_deg);
        let a = azimuth_deg.to_radians();
        (distance_m * a.sin(), distance_m * a.cos())
    }

    /// Geodesic distance between two points on the ellipsoid, metres.
    pub fn distance_m(&self, a: (f64, f64), b: (f64, f64)) -> f64 {
        self.geodesic.inverse(a.0, a.1, b.0, b.1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-trip tolerance, metres: Karney's direct and inverse solutions are each accurate
    /// to 15 nm, so a micrometre leaves a wide margin while catching any frame mix-up.
    const ROUND_TRIP_TOL_M: f64 = 1e-6;

    fn home() -> GeoPoint {
        GeoPoint::new(47.397742, 8.545594, 488.0, "home").unwrap()
    }

    #[test]
    fn round_trips_local_points() {
        let f = LocalFrame::new(home());
        for &(e, n) in &[(0.0, 0.0), (300.0, -200.0), (-9_000.0, 4_000.0), (10_000.0, 0.0)] {
            let (lat, lon) = f.to_geodetic(e, n);
            let (e2, n2) = f.to_local(lat, lon);
            assert!((e - e2).abs() < ROUND_TRIP_TOL_M && (n - n2).abs() < ROUND_TRIP_TOL_M);
        }
    }

    #[test]
    fn distance_from_home_is_preserved_and_north_is_north() {
        let f = LocalFrame::new(home());
        let (lat, lon) = f.to_geodetic(0.0, 1_000.0);
        assert!((lon - home().lon_deg).abs() < 1e-12);
        assert!(lat > home().lat_deg);
        let d = f.distance_m((home().lat_deg, home().lon_deg), (lat, lon));
        assert!((d - 1_000.0).abs() < ROUND_TRIP_TOL_M);
        // East raises longitude.
        let (_, lon_e) = f.to_geodetic(1_000.0, 0.0);
        assert!(lon_e > home().lon_deg);
    }

    /// Independent truth: the meridian arc length. 1 km north of the equator is
    /// `1000 / M(0)` radians with the meridional radius `M(0) = a (1 - e^2)`.
    #[test]
    fn matches_meridian_radius_at_equator() {
        let a = 6_378_137.0_f64;
        let f_flat = 1.0 / 298.257_223_563;
        let e2 = f_flat * (2.0 - f_flat);
        let m0 = a * (1.0 - e2);
        let f = LocalFrame::new(GeoPoint::new(0.0, 0.0, 0.0, "home").unwrap());
        let (lat, _) = f.to_geodetic(0.0, 1_000.0);
        let expected_deg = (1_000.0 / m0).to_degrees();
        // M varies as (1 + 3/2 e^2 sin^2 lat) over 1 km: below 1e-12 relative, so 1e-11 deg.
        assert!((lat - expected_deg).abs() < 1e-11, "{lat} vs {expected_deg}");
    }

    /// Independent computation: the tangent-plane ENU conversion of `map_3d`. The two frames
    /// agree to `d^3 / (3 R^2)` (8 mm at 10 km) on the ground.
    #[test]
    fn differs_from_tangent_plane_enu_by_millimetres_at_10_km() {
        let h = home();
        let f = LocalFrame::new(h);
        let d = 10_000.0_f64;
        let mut worst_m = 0.0_f64;
        for k in 0..8 {
            let a = k as f64 * std::f64::consts::FRAC_PI_4;
            let (e, n) = (d * a.sin(), d * a.cos());
            let ours = f.to_geodetic(e, n);
            let (lat_r, lon_r, _alt) = map_3d::enu2geodetic(
                e,
                n,
                0.0,
                h.lat_deg.to_radians(),
                h.lon_deg.to_radians(),
                // On the ellipsoid: a tangent plane at the home altitude h would scale ground
                // distances by R / (R + h) (0.77 m over 10 km at h = 488 m), a different effect.
                0.0,
                map_3d::Ellipsoid::WGS84,
            );
            let theirs = (lat_r.to_degrees(), lon_r.to_degrees());
            worst_m = worst_m.max(f.distance_m(ours, theirs));
        }
        let r_mean_m = 6_371_000.0;
        let predicted_m = d.powi(3) / (3.0 * r_mean_m * r_mean_m);
        // Within 50 % of the closed form: the ellipsoid's radii differ from the mean by 0.3 %,
        // and the tangent point is lifted along a normal that is not the geodesic's.
        assert!(
            worst_m < 1.5 * predicted_m && worst_m > 0.5 * predicted_m,
            "worst {worst_m} m, predicted {predicted_m} m"
        );
    }
}
