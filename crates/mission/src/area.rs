//! A mission area from GeoJSON (RFC 7946: WGS84, longitude then latitude).
//!
//! The input is a FeatureCollection, a Feature or a bare geometry. Exactly one Polygon (or
//! MultiPolygon of one polygon) feature is the area; its holes are no-fly zones. Further Polygon
//! or MultiPolygon features with the property `"gvcover": "no-fly"` are no-fly zones too, and are
//! subtracted from the area as holes (they must lie inside it). Anything else (points, lines, a
//! second area, an unknown `gvcover` value) is an error naming the feature's index. Rings must be
//! closed (RFC 7946 §3.1.6); the closing position is dropped here.
//!
//! Validity in the plane (self-intersection, holes inside the exterior, holes apart) is checked
//! once the rings are in metres, by `gvcover_geometry::Region::problems`; a [`LocalArea`] keeps
//! where every ring came from so that those problems can name the feature and the ring.

use geojson::{GeoJson, Geometry, GeometryValue};
use gvcover_geometry::Coord;

use crate::MissionError;
use crate::frame::{LocalFrame, MAX_ORIGIN_DISTANCE_M, check_lonlat};

/// Where a ring of the area came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RingSource {
    /// The feature's index in the collection (0 for a lone feature or geometry).
    pub feature: usize,
    /// The polygon's index in a MultiPolygon (0 for a Polygon).
    pub polygon: usize,
    /// The ring's index in its polygon (0 the exterior).
    pub ring: usize,
    /// Whether the ring is a `"gvcover": "no-fly"` feature's exterior.
    pub no_fly: bool,
}

/// A ring in degrees, `[lon, lat]` without the closing position, and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct GeoRing {
    /// The positions, `[lon, lat]` in degrees.
    pub lonlat: Vec<[f64; 2]>,
    /// Its source.
    pub source: RingSource,
}

/// The area in WGS84: the exterior, and the no-fly rings (holes of the area and no-fly features).
#[derive(Debug, Clone, PartialEq)]
pub struct GeoArea {
    /// The exterior ring.
    pub exterior: GeoRing,
    /// Holes of the area, then no-fly features, in file order.
    pub no_fly: Vec<GeoRing>,
}

/// The area in a local frame, metres, ring by ring in the order of [`GeoArea`].
#[derive(Debug, Clone, PartialEq)]
pub struct LocalArea {
    /// The frame.
    pub frame: LocalFrame,
    /// The exterior ring.
    pub exterior: Vec<Coord<f64>>,
    /// The no-fly rings (holes of the region).
    pub holes: Vec<Vec<Coord<f64>>>,
    /// Where each hole came from, index for index.
    pub hole_sources: Vec<RingSource>,
}

fn feature_error(feature: usize, message: impl Into<String>) -> MissionError {
    MissionError::Feature {
        feature,
        message: message.into(),
    }
}

/// The rings of one polygon, checked: closed, at least 4 positions, WGS84 ranges.
fn rings(
    feature: usize,
    polygon: usize,
    no_fly: bool,
    coordinates: &[Vec<geojson::Position>],
) -> Result<Vec<GeoRing>, MissionError> {
    if coordinates.is_empty() {
        return Err(feature_error(feature, "a polygon without rings"));
    }
    let mut out = Vec::with_capacity(coordinates.len());
    for (ring, positions) in coordinates.iter().enumerate() {
        let mut lonlat = Vec::with_capacity(positions.len());
        for (position, p) in positions.iter().enumerate() {
            let s = p.as_slice();
            if s.len() < 2 {
                return Err(feature_error(
                    feature,
                    format!(
                        "ring {ring}, position {position} has {} values, a position needs [lon, lat]",
                        s.len()
                    ),
                ));
            }
            let (lon_deg, lat_deg) = (s[0], s[1]);
            if check_lonlat(lon_deg, lat_deg).is_err() {
                return Err(MissionError::Position {
                    feature,
                    ring,
                    position,
                    lon_deg,
                    lat_deg,
                });
            }
            lonlat.push([lon_deg, lat_deg]);
        }
        if lonlat.len() < 4 || lonlat.first() != lonlat.last() {
            return Err(feature_error(
                feature,
                format!(
                    "ring {ring} is not a closed ring of at least 4 positions whose last equals its first (RFC 7946 §3.1.6); it has {}",
                    lonlat.len()
                ),
            ));
        }
        lonlat.pop();
        out.push(GeoRing {
            lonlat,
            source: RingSource {
                feature,
                polygon,
                ring,
                no_fly,
            },
        });
    }
    Ok(out)
}

/// The polygons of one geometry: a Polygon, or a MultiPolygon.
fn polygons(
    feature: usize,
    no_fly: bool,
    geometry: Option<&Geometry>,
) -> Result<Vec<Vec<GeoRing>>, MissionError> {
    let Some(g) = geometry else {
        return Err(feature_error(
            feature,
            "has no geometry; the area is a Polygon or MultiPolygon",
        ));
    };
    match &g.value {
        GeometryValue::Polygon { coordinates } => Ok(vec![rings(feature, 0, no_fly, coordinates)?]),
        GeometryValue::MultiPolygon { coordinates } => coordinates
            .iter()
            .enumerate()
            .map(|(k, c)| rings(feature, k, no_fly, c))
            .collect(),
        other => Err(feature_error(
            feature,
            format!(
                "is a {}; the area and the no-fly zones are Polygon or MultiPolygon features",
                other.type_name()
            ),
        )),
    }
}

/// Parses a GeoJSON area (module docs).
///
/// ```
/// use gvcover_mission::parse_area;
/// let text = r#"{"type": "Polygon", "coordinates": [[[8.0, 47.0], [8.001, 47.0], [8.001, 47.001], [8.0, 47.0]]]}"#;
/// let area = parse_area(text).unwrap();
/// assert_eq!(area.exterior.lonlat.len(), 3);
/// assert!(parse_area(r#"{"type": "Point", "coordinates": [8.0, 47.0]}"#).is_err());
/// ```
pub fn parse_area(text: &str) -> Result<GeoArea, MissionError> {
    let json: GeoJson = text
        .parse()
        .map_err(|e: geojson::Error| MissionError::Parse(e.to_string()))?;
    // (feature index, gvcover property, geometry)
    let mut items: Vec<(usize, Option<serde_json::Value>, Option<Geometry>)> = Vec::new();
    match json {
        GeoJson::Geometry(g) => items.push((0, None, Some(g))),
        GeoJson::Feature(f) => {
            let tag = f
                .properties
                .as_ref()
                .and_then(|p| p.get("gvcover").cloned());
            items.push((0, tag, f.geometry));
        }
        GeoJson::FeatureCollection(fc) => {
            for (k, f) in fc.features.into_iter().enumerate() {
                let tag = f
                    .properties
                    .as_ref()
                    .and_then(|p| p.get("gvcover").cloned());
                items.push((k, tag, f.geometry));
            }
        }
    }
    let mut area: Option<(usize, Vec<GeoRing>)> = None;
    let mut no_fly_features = Vec::new();
    for (feature, tag, geometry) in items {
        let no_fly = match &tag {
            None => false,
            Some(serde_json::Value::String(s)) if s == "no-fly" => true,
            Some(other) => {
                return Err(feature_error(
                    feature,
                    format!("has \"gvcover\": {other}; the only value gvcover reads is \"no-fly\""),
                ));
            }
        };
        let polys = polygons(feature, no_fly, geometry.as_ref())?;
        if no_fly {
            for rings in polys {
                // A no-fly polygon's own holes would be flyable islands inside a no-fly zone.
                if rings.len() > 1 {
                    return Err(feature_error(
                        feature,
                        "a no-fly polygon with holes: give the flyable parts as separate areas",
                    ));
                }
                no_fly_features.extend(rings);
            }
            continue;
        }
        if let Some((first, _)) = &area {
            return Err(feature_error(
                feature,
                format!(
                    "is a second area (feature {first} is the area); mark no-fly zones with \"gvcover\": \"no-fly\""
                ),
            ));
        }
        if polys.len() != 1 {
            return Err(feature_error(
                feature,
                format!(
                    "is a MultiPolygon of {} polygons; gvcover plans over one connected area",
                    polys.len()
                ),
            ));
        }
        let rings = polys.into_iter().next().unwrap_or_default();
        area = Some((feature, rings));
    }
    let Some((_, mut rings)) = area else {
        return Err(feature_error(
            0,
            "no area: the file has no Polygon feature without \"gvcover\": \"no-fly\"",
        ));
    };
    let exterior = rings.remove(0);
    rings.extend(no_fly_features);
    Ok(GeoArea {
        exterior,
        no_fly: rings,
    })
}

/// The signed area and the centroid of a ring, shoelace formula.
fn ring_moments(ring: &[Coord<f64>]) -> (f64, Coord<f64>) {
    let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for (k, p) in ring.iter().enumerate() {
        let q = ring[(k + 1) % ring.len()];
        let w = p.x * q.y - q.x * p.y;
        a += w;
        cx += (p.x + q.x) * w;
        cy += (p.y + q.y) * w;
    }
    (
        0.5 * a,
        Coord {
            x: cx / 6.0,
            y: cy / 6.0,
        },
    )
}

impl GeoArea {
    /// The area's centroid `[lon, lat]` (holes and no-fly zones taken out), computed in the
    /// tangent plane at the exterior's first position.
    pub fn centroid_lonlat(&self) -> Result<[f64; 2], MissionError> {
        let [lon, lat] = self.exterior.lonlat[0];
        let f = LocalFrame::new(lon, lat)?;
        let local = |r: &GeoRing| -> Vec<Coord<f64>> {
            r.lonlat.iter().map(|p| f.to_local(p[0], p[1])).collect()
        };
        let (a0, m0) = ring_moments(&local(&self.exterior));
        let s0 = a0.signum();
        let (mut a, mut mx, mut my) = (a0.abs(), m0.x * s0, m0.y * s0);
        for h in &self.no_fly {
            let (ah, mh) = ring_moments(&local(h));
            let sh = ah.signum();
            a -= ah.abs();
            mx -= mh.x * sh;
            my -= mh.y * sh;
        }
        if !(a > 0.0) {
            return Ok([lon, lat]);
        }
        Ok(f.to_lonlat(Coord {
            x: mx / a,
            y: my / a,
        }))
    }

    /// The area in the frame at `origin` (`[lon, lat]`, default: [`GeoArea::centroid_lonlat`]).
    /// Errors for an invalid origin or an area reaching farther than
    /// [`MAX_ORIGIN_DISTANCE_M`] from it.
    pub fn to_local(&self, origin: Option<[f64; 2]>) -> Result<LocalArea, MissionError> {
        let [lon, lat] = match origin {
            Some(o) => o,
            None => self.centroid_lonlat()?,
        };
        let frame = LocalFrame::new(lon, lat)?;
        let mut farthest = 0.0f64;
        let mut local = |r: &GeoRing| -> Vec<Coord<f64>> {
            r.lonlat
                .iter()
                .map(|p| {
                    let q = frame.to_local(p[0], p[1]);
                    farthest = farthest.max(q.x.hypot(q.y));
                    q
                })
                .collect()
        };
        let exterior = local(&self.exterior);
        let holes: Vec<Vec<Coord<f64>>> = self.no_fly.iter().map(&mut local).collect();
        if !(farthest <= MAX_ORIGIN_DISTANCE_M) {
            return Err(MissionError::OriginTooFar {
                distance_m: farthest,
                limit_m: MAX_ORIGIN_DISTANCE_M,
            });
        }
        Ok(LocalArea {
            frame,
            exterior,
            holes,
            hole_sources: self.no_fly.iter().map(|r| r.source).collect(),
        })
    }
}
