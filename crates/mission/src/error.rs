//! Errors of geographic input and mission export.

use thiserror::Error;

/// What is wrong with a geographic input or an export.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MissionError {
    /// A longitude or latitude outside `[-180, 180] × [-90, 90]` (or not finite). Remedy: give
    /// WGS84 degrees, longitude first (RFC 7946).
    #[error(
        "({lon_deg}, {lat_deg}) is not a WGS84 position: longitude must lie in [-180, 180] and latitude in [-90, 90] (longitude first)"
    )]
    LonLatOutOfRange {
        /// The longitude, degrees.
        lon_deg: f64,
        /// The latitude, degrees.
        lat_deg: f64,
    },
    /// A frame origin too close to a pole for east and north to mean anything over a field.
    /// Remedy: plan polar missions in a local frame of your own.
    #[error("an origin at latitude {lat_deg}° is too close to a pole (at most ±89°)")]
    PolarOrigin {
        /// The latitude, degrees.
        lat_deg: f64,
    },
    /// The text is not GeoJSON. Remedy: export the area from the GIS as GeoJSON (RFC 7946).
    #[error("not valid GeoJSON: {0}")]
    Parse(String),
    /// A feature (or the top-level geometry) of the wrong kind. Remedy: give the area as a
    /// Polygon or MultiPolygon feature.
    #[error("feature {feature}: {message}")]
    Feature {
        /// The feature's index in the collection (0 for a lone feature or geometry).
        feature: usize,
        /// What is wrong.
        message: String,
    },
    /// A position of a feature is not a WGS84 longitude and latitude.
    #[error(
        "feature {feature}, ring {ring}, position {position}: ({lon_deg}, {lat_deg}) is not a WGS84 position (longitude in [-180, 180], latitude in [-90, 90], longitude first)"
    )]
    Position {
        /// The feature's index.
        feature: usize,
        /// The ring's index in its polygon (0 the exterior).
        ring: usize,
        /// The position's index in the ring.
        position: usize,
        /// The longitude, degrees.
        lon_deg: f64,
        /// The latitude, degrees.
        lat_deg: f64,
    },
    /// Part of the area lies too far from the frame's origin for the stated accuracy. Remedy:
    /// leave `origin_lonlat` out (the area's centroid) or move it into the area.
    #[error(
        "the area reaches {distance_m:.0} m from the origin; every point must lie within {limit_m:.0} m of it (leave origin_lonlat out to use the area's centroid)"
    )]
    OriginTooFar {
        /// The distance, metres.
        distance_m: f64,
        /// The limit, metres.
        limit_m: f64,
    },
}
