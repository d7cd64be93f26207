//! Maps of a planned swarm for a GIS: a GeoJSON FeatureCollection (RFC 7946) and a KML document,
//! in WGS84, from shapes in the local frame.
//!
//! GeoJSON rings follow the right-hand rule (exteriors counter-clockwise, holes clockwise) and are
//! closed; positions are `[lon, lat]`, points `[lon, lat, alt]` with the altitude above the
//! take-off point. A feature whose shape is empty (an empty cell or guaranteed footprint) has a
//! `null` geometry, which RFC 7946 allows, so every agent keeps one feature of each kind.

use gvcover_geometry::{Coord, MultiPolygon};
use serde_json::{Map, Value, json};

use crate::LocalFrame;

/// What a map feature is.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// Polygons with holes, metres.
    Polygons(MultiPolygon<f64>),
    /// A point with an altitude above the take-off point, metres.
    Point {
        /// Ground position.
        q: Coord<f64>,
        /// Altitude.
        z_m: f64,
    },
}

/// One feature: its `kind` and `agent` properties, its shape, and further properties.
#[derive(Debug, Clone, PartialEq)]
pub struct MapFeature {
    /// `region`, `hole`, `cell`, `footprint`, `guaranteed_footprint`, `position`, `tie`, `neutral`.
    pub kind: String,
    /// The agent's index, or `None` (the `agent` property is then `null`).
    pub agent: Option<usize>,
    /// The shape.
    pub shape: Shape,
    /// Further properties (figures of the evaluation).
    pub properties: Map<String, Value>,
}

/// Twice the signed area of a closed or open ring (positive counter-clockwise).
fn signed_area2(ring: &[Coord<f64>]) -> f64 {
    let n = ring.len();
    (0..n)
        .map(|k| {
            let (p, q) = (ring[k], ring[(k + 1) % n]);
            p.x * q.y - q.x * p.y
        })
        .sum()
}

/// A ring without its closing vertex, oriented counter-clockwise (`ccw`) or clockwise.
fn oriented(ring: &[Coord<f64>], ccw: bool) -> Vec<Coord<f64>> {
    let mut r: Vec<Coord<f64>> = ring.to_vec();
    if r.len() > 1 && r.first() == r.last() {
        r.pop();
    }
    if (signed_area2(&r) > 0.0) != ccw {
        r.reverse();
    }
    r
}

/// The polygons' rings in `[lon, lat]`, oriented and closed: `[polygon][ring][position]`.
fn lonlat_rings(frame: &LocalFrame, mp: &MultiPolygon<f64>) -> Vec<Vec<Vec<[f64; 2]>>> {
    mp.0.iter()
        .filter(|p| p.exterior().0.len() >= 4)
        .map(|p| {
            std::iter::once(oriented(&p.exterior().0, true))
                .chain(p.interiors().iter().map(|h| oriented(&h.0, false)))
                .filter(|r| r.len() >= 3)
                .map(|r| {
                    let mut ll: Vec<[f64; 2]> = r.iter().map(|c| frame.to_lonlat(*c)).collect();
                    ll.push(ll[0]);
                    ll
                })
                .collect()
        })
        .collect()
}

fn geometry(frame: &LocalFrame, shape: &Shape) -> Value {
    match shape {
        Shape::Point { q, z_m } => {
            let [lon, lat] = frame.to_lonlat(*q);
            json!({"type": "Point", "coordinates": [lon, lat, z_m]})
        }
        Shape::Polygons(mp) => {
            let polys = lonlat_rings(frame, mp);
            match polys.len() {
                0 => Value::Null,
                1 => json!({"type": "Polygon", "coordinates": polys[0]}),
                _ => json!({"type": "MultiPolygon", "coordinates": polys}),
            }
        }
    }
}

/// The FeatureCollection of `features`, with `properties` as the collection's foreign member
/// `properties` (the scenario's figures).
pub fn coverage_geojson(
    frame: &LocalFrame,
    features: &[MapFeature],
    properties: Map<String, Value>,
) -> Value {
    let features: Vec<Value> = features
        .iter()
        .map(|f| {
            let mut props = Map::new();
            props.insert("kind".into(), json!(f.kind));
            props.insert("agent".into(), f.agent.map_or(Value::Null, |a| json!(a)));
            for (k, v) in &f.properties {
                props.insert(k.clone(), v.clone());
            }
            json!({
                "type": "Feature",
                "properties": props,
                "geometry": geometry(frame, &f.shape),
            })
        })
        .collect();
    json!({
        "type": "FeatureCollection",
        "properties": properties,
        "features": features,
    })
}

/// `s` with XML's special characters escaped.
fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn kml_ring(ring: &[[f64; 2]]) -> String {
    let coords: Vec<String> = ring
        .iter()
        .map(|p| format!("{:.10},{:.10},0", p[0], p[1]))
        .collect();
    format!(
        "<LinearRing><coordinates>{}</coordinates></LinearRing>",
        coords.join(" ")
    )
}

/// A KML 2.2 document of `features` for Google Earth: polygons clamped to the ground, positions
/// at their altitude above the take-off point (`relativeToGround`).
///
/// Written by hand rather than with the georust `kml` crate's writer: `kml` 0.15 puts every hole
/// of a polygon in one `innerBoundaryIs`, which the KML schema does not allow (one `LinearRing`
/// each) and which Google Maps and OpenLayers read wrongly; a field with several no-fly zones has
/// several holes. The tests read the document back with that crate's reader.
pub fn coverage_kml(frame: &LocalFrame, name: &str, features: &[MapFeature]) -> String {
    let mut out = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n",
    );
    out.push_str(&format!("<name>{}</name>\n", xml(name)));
    for f in features {
        let label = match f.agent {
            Some(a) => format!("{} {a}", f.kind),
            None => f.kind.clone(),
        };
        let body = match &f.shape {
            Shape::Point { q, z_m } => {
                let [lon, lat] = frame.to_lonlat(*q);
                format!(
                    "<Point><altitudeMode>relativeToGround</altitudeMode><coordinates>{lon:.10},{lat:.10},{z_m}</coordinates></Point>"
                )
            }
            Shape::Polygons(mp) => {
                let polys: Vec<String> = lonlat_rings(frame, mp)
                    .iter()
                    .map(|rings| {
                        let mut s = format!(
                            "<Polygon><outerBoundaryIs>{}</outerBoundaryIs>",
                            kml_ring(&rings[0])
                        );
                        for h in &rings[1..] {
                            s.push_str(&format!(
                                "<innerBoundaryIs>{}</innerBoundaryIs>",
                                kml_ring(h)
                            ));
                        }
                        s.push_str("</Polygon>");
                        s
                    })
                    .collect();
                match polys.len() {
                    0 => continue,
                    1 => polys[0].clone(),
                    _ => format!("<MultiGeometry>{}</MultiGeometry>", polys.join("")),
                }
            }
        };
        out.push_str(&format!(
            "<Placemark><name>{}</name><ExtendedData><Data name=\"kind\"><value>{}</value></Data></ExtendedData>{body}</Placemark>\n",
            xml(&label),
            xml(&f.kind)
        ));
    }
    out.push_str("</Document>\n</kml>\n");
    out
}
