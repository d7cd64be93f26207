//! `coverage_kml` read back by an independent parser, the georust `kml` crate's reader: every
//! feature a Placemark, polygons with one `innerBoundaryIs` per hole, coordinates within 1e-9°.

use gvcover_geometry::{Coord, LineString, MultiPolygon, Polygon};
use gvcover_mission::{LocalFrame, MapFeature, Shape, coverage_kml};
use kml::Kml;
use kml::types::Geometry;

fn square(x0: f64, y0: f64, side: f64) -> LineString<f64> {
    LineString::from(vec![
        (x0, y0),
        (x0 + side, y0),
        (x0 + side, y0 + side),
        (x0, y0 + side),
        (x0, y0),
    ])
}

fn placemarks(k: &Kml) -> Vec<&kml::types::Placemark> {
    match k {
        Kml::KmlDocument(d) => d.elements.iter().flat_map(placemarks).collect(),
        Kml::Document { elements, .. } => elements.iter().flat_map(placemarks).collect(),
        Kml::Placemark(p) => vec![p],
        _ => Vec::new(),
    }
}

#[test]
fn kml_reads_back_with_every_hole_and_position() {
    let frame = LocalFrame::new(-58.38, -34.6).unwrap();
    // A field with two no-fly holes, and a position 80 m up.
    let field = Polygon::new(
        square(-200.0, -150.0, 400.0),
        vec![square(-10.0, -10.0, 20.0), square(100.0, 50.0, 30.0)],
    );
    let features = vec![
        MapFeature {
            kind: "region".into(),
            agent: None,
            shape: Shape::Polygons(MultiPolygon::new(vec![field.clone()])),
            properties: Default::default(),
        },
        MapFeature {
            kind: "position".into(),
            agent: Some(3),
            shape: Shape::Point {
                q: Coord { x: 120.0, y: -40.0 },
                z_m: 80.0,
            },
            properties: Default::default(),
        },
    ];
    let text = coverage_kml(&frame, "field <&> test", &features);
    let doc: Kml = text.parse().unwrap();
    let marks = placemarks(&doc);
    assert_eq!(marks.len(), 2);
    assert_eq!(marks[0].name.as_deref(), Some("region"));
    assert_eq!(marks[1].name.as_deref(), Some("position 3"));

    let Some(Geometry::Polygon(p)) = &marks[0].geometry else {
        panic!("the region is not a Polygon: {:?}", marks[0].geometry);
    };
    assert_eq!(p.inner.len(), 2, "both holes read back");
    let rings = std::iter::once(&p.outer).chain(&p.inner);
    let want = std::iter::once(field.exterior()).chain(field.interiors());
    for (got, want) in rings.zip(want) {
        assert_eq!(got.coords.len(), want.0.len());
        // Rings may be written in either orientation: compare as sets of vertices.
        for w in &want.0 {
            let [lon, lat] = frame.to_lonlat(*w);
            assert!(
                got.coords
                    .iter()
                    .any(|c| (c.x - lon).abs() < 1e-9 && (c.y - lat).abs() < 1e-9),
                "vertex {w:?} ({lon}, {lat}) not in the ring read back"
            );
        }
    }

    let Some(Geometry::Point(pt)) = &marks[1].geometry else {
        panic!("the position is not a Point");
    };
    let [lon, lat] = frame.to_lonlat(Coord { x: 120.0, y: -40.0 });
    assert!((pt.coord.x - lon).abs() < 1e-9 && (pt.coord.y - lat).abs() < 1e-9);
    assert_eq!(pt.coord.z, Some(80.0));
    assert_eq!(pt.altitude_mode, kml::types::AltitudeMode::RelativeToGround);
}
