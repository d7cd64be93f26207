//! The local east-north-up frame of a mission: WGS84 longitude and latitude to metres and back.
//!
//! A [`LocalFrame`] is the tangent plane of the WGS84 ellipsoid at an origin (longitude, latitude,
//! ellipsoidal height 0). A ground point (on the ellipsoid) maps to the east and north components
//! of its ECEF offset from the origin, rotated into the origin's ENU axes (`map_3d`'s
//! `geodetic2enu`); the up component (the drop of the ellipsoid below the tangent plane, about
//! `d² / 2R`: 3 mm at 200 m, 7.8 m at 10 km) is left out, so planning happens in the plane. The
//! inverse finds the point of the ellipsoid whose east and north components are the given ones
//! (a fixed-point iteration on the up component, converged to well below a micrometre).
//!
//! Accuracy (tests against pyproj and an independent ellipsoid formula): the round trip
//! lon/lat → metres → lon/lat is below 1 mm anywhere within 50 km of the origin, and east-north
//! distances between points within 10 km of the origin match geodesic distances on the ellipsoid
//! to 1e-5 relative (the orthographic projection shortens a distance `s` from the origin by about
//! `s² / 6R²`, 4e-7 at 10 km).

use gvcover_geometry::Coord;
use map_3d::{Ellipsoid, enu2geodetic, geodetic2enu};

use crate::MissionError;

/// The farthest a mission may reach from its frame's origin, metres: the limit of the accuracy
/// stated in the module docs.
pub const MAX_ORIGIN_DISTANCE_M: f64 = 50_000.0;

/// A local east-north frame at an origin on the WGS84 ellipsoid (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LocalFrame {
    lon_deg: f64,
    lat_deg: f64,
}

/// Errors unless `lon` is in `[-180, 180]` and `lat` in `[-90, 90]` (and both finite).
pub fn check_lonlat(lon_deg: f64, lat_deg: f64) -> Result<(), MissionError> {
    if (-180.0..=180.0).contains(&lon_deg) && (-90.0..=90.0).contains(&lat_deg) {
        Ok(())
    } else {
        Err(MissionError::LonLatOutOfRange { lon_deg, lat_deg })
    }
}

impl LocalFrame {
    /// The frame at `(lon, lat)` in degrees. Errors outside `[-180, 180] × [-90, 90]`, and at
    /// latitudes beyond ±89° where east and north are ill-defined over a mission's extent.
    ///
    /// ```
    /// use gvcover_mission::LocalFrame;
    /// let f = LocalFrame::new(8.5417, 47.3769).unwrap();
    /// let p = f.to_local(8.5417, 47.3769);
    /// assert!(p.x.abs() < 1e-9 && p.y.abs() < 1e-9);
    /// let q = f.to_local(8.5417, 47.3779); // 0.001° north: about 111 m
    /// assert!((q.y - 111.2).abs() < 0.1 && q.x.abs() < 1e-6);
    /// ```
    pub fn new(lon_deg: f64, lat_deg: f64) -> Result<Self, MissionError> {
        check_lonlat(lon_deg, lat_deg)?;
        if lat_deg.abs() > 89.0 {
            return Err(MissionError::PolarOrigin { lat_deg });
        }
        Ok(Self { lon_deg, lat_deg })
    }

    /// The origin, `[lon, lat]` in degrees.
    pub fn origin_lonlat(&self) -> [f64; 2] {
        [self.lon_deg, self.lat_deg]
    }

    /// East and north, metres, of the ground point at `(lon, lat)` in degrees.
    pub fn to_local(&self, lon_deg: f64, lat_deg: f64) -> Coord<f64> {
        let (e, n, _) = geodetic2enu(
            lat_deg.to_radians(),
            lon_deg.to_radians(),
            0.0,
            self.lat_deg.to_radians(),
            self.lon_deg.to_radians(),
            0.0,
            Ellipsoid::WGS84,
        );
        Coord { x: e, y: n }
    }

    /// `[lon, lat]` in degrees of the ground point whose east and north are `p` (module docs).
    pub fn to_lonlat(&self, p: Coord<f64>) -> [f64; 2] {
        let (lat0, lon0) = (self.lat_deg.to_radians(), self.lon_deg.to_radians());
        // The tangent plane lies above the ellipsoid; walk down the local up axis until the
        // ellipsoidal height is zero. Each pass removes all but ~(d/R)² of the height.
        let mut u = -(p.x * p.x + p.y * p.y) / (2.0 * 6_371_000.0);
        let mut lonlat = [self.lon_deg, self.lat_deg];
        for _ in 0..6 {
            let (lat, lon, h) = enu2geodetic(p.x, p.y, u, lat0, lon0, 0.0, Ellipsoid::WGS84);
            lonlat = [lon.to_degrees(), lat.to_degrees()];
            if !h.is_finite() || h.abs() < 1e-9 {
                break;
            }
            u -= h;
        }
        lonlat
    }

    /// The distance, metres, from the origin to the ground point at `(lon, lat)` in the plane.
    pub fn distance_from_origin(&self, lon_deg: f64, lat_deg: f64) -> f64 {
        let p = self.to_local(lon_deg, lat_deg);
        p.x.hypot(p.y)
    }
}

/// A compass heading, degrees clockwise from north in `[0, 360)`, of a direction given as an
/// angle counter-clockwise from east in radians (the pan of the planning frame).
///
/// ```
/// use gvcover_mission::frame::compass_deg;
/// assert_eq!(compass_deg(0.0), 90.0); // east
/// assert!((compass_deg(std::f64::consts::FRAC_PI_2)).abs() < 1e-12); // north
/// ```
pub fn compass_deg(angle_from_east_rad: f64) -> f64 {
    let c = (90.0 - angle_from_east_rad.to_degrees()).rem_euclid(360.0);
    if c >= 360.0 { 0.0 } else { c }
}
