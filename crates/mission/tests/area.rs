//! GeoJSON areas: the area, its holes and no-fly features, and every bad input of issue 16.

use gvcover_mission::{MissionError, parse_area};

/// A 400 m × 300 m field near Zurich with a barn hole, as a FeatureCollection, and a no-fly
/// feature.
pub fn field() -> String {
    // 0.001° of latitude ≈ 111.2 m; of longitude at 47.4° ≈ 75.4 m.
    r#"{"type": "FeatureCollection", "features": [
      {"type": "Feature", "properties": {"name": "field"},
       "geometry": {"type": "Polygon", "coordinates": [
         [[8.5400, 47.3760], [8.5453, 47.3760], [8.5453, 47.3787], [8.5400, 47.3787], [8.5400, 47.3760]],
         [[8.5420, 47.3770], [8.5420, 47.3773], [8.5425, 47.3773], [8.5425, 47.3770], [8.5420, 47.3770]]
       ]}},
      {"type": "Feature", "properties": {"gvcover": "no-fly"},
       "geometry": {"type": "Polygon", "coordinates": [
         [[8.5440, 47.3780], [8.5444, 47.3780], [8.5444, 47.3783], [8.5440, 47.3783], [8.5440, 47.3780]]
       ]}}
    ]}"#
    .to_string()
}

#[test]
fn field_with_a_hole_and_a_no_fly_feature() {
    let area = parse_area(&field()).unwrap();
    assert_eq!(area.exterior.lonlat.len(), 4);
    assert_eq!(area.no_fly.len(), 2);
    assert_eq!(area.no_fly[0].source.feature, 0);
    assert_eq!(area.no_fly[0].source.ring, 1);
    assert!(area.no_fly[1].source.no_fly && area.no_fly[1].source.feature == 1);
    let local = area.to_local(None).unwrap();
    // The origin is the centroid: the exterior's vertices lie around (0, 0).
    let (mut lo, mut hi) = ((f64::MAX, f64::MAX), (f64::MIN, f64::MIN));
    for p in &local.exterior {
        lo = (lo.0.min(p.x), lo.1.min(p.y));
        hi = (hi.0.max(p.x), hi.1.max(p.y));
    }
    let (w, h) = (hi.0 - lo.0, hi.1 - lo.1);
    assert!(
        (w - 399.3).abs() < 1.0 && (h - 300.2).abs() < 1.0,
        "{w} × {h}"
    );
    assert!(lo.0 < -150.0 && hi.0 > 150.0 && lo.1 < -100.0 && hi.1 > 100.0);
    assert_eq!(local.holes.len(), 2);
    // A fixed origin moves the frame.
    let fixed = area.to_local(Some([8.5400, 47.3760])).unwrap();
    assert!(fixed.exterior[0].x.abs() < 1e-9 && fixed.exterior[0].y.abs() < 1e-9);
}

fn feature_error(text: &str) -> (usize, String) {
    match parse_area(text) {
        Err(MissionError::Feature { feature, message }) => (feature, message),
        other => panic!("{other:?}"),
    }
}

#[test]
fn not_a_polygon_names_the_feature() {
    let text = field().replace(
        r#"{"type": "Feature", "properties": {"gvcover": "no-fly"},
       "geometry": {"type": "Polygon", "coordinates": [
         [[8.5440, 47.3780], [8.5444, 47.3780], [8.5444, 47.3783], [8.5440, 47.3783], [8.5440, 47.3780]]
       ]}}"#,
        r#"{"type": "Feature", "properties": {}, "geometry": {"type": "Point", "coordinates": [8.5, 47.3]}}"#,
    );
    let (feature, message) = feature_error(&text);
    assert_eq!(feature, 1);
    assert!(message.contains("Point"), "{message}");
    let (f, m) =
        feature_error(r#"{"type": "LineString", "coordinates": [[8.5, 47.3], [8.6, 47.3]]}"#);
    assert_eq!(f, 0);
    assert!(m.contains("LineString"), "{m}");
}

#[test]
fn coordinates_out_of_range_name_feature_ring_and_position() {
    // Latitude and longitude swapped: 47.37 is a valid longitude, 8.54 a valid latitude, so use
    // a field whose swapped latitude is out of range.
    let text = field().replace("[8.5440, 47.3783]", "[8.5440, 97.3783]");
    match parse_area(&text) {
        Err(MissionError::Position {
            feature: 1,
            ring: 0,
            position: 3,
            lat_deg,
            ..
        }) => assert_eq!(lat_deg, 97.3783),
        other => panic!("{other:?}"),
    }
    let text = field().replace("[8.5453, 47.3760]", "[188.5453, 47.3760]");
    assert!(matches!(
        parse_area(&text),
        Err(MissionError::Position {
            feature: 0,
            ring: 0,
            position: 1,
            ..
        })
    ));
}

#[test]
fn open_rings_second_areas_and_unknown_tags_are_refused() {
    let open = field().replace(
        ", [8.5440, 47.3783], [8.5440, 47.3780]]",
        ", [8.5440, 47.3783], [8.5441, 47.3780]]",
    );
    let (f, m) = feature_error(&open);
    assert_eq!(f, 1);
    assert!(m.contains("closed"), "{m}");
    let second = field().replace(r#""gvcover": "no-fly""#, r#""name": "other""#);
    let (f, m) = feature_error(&second);
    assert_eq!(f, 1);
    assert!(m.contains("second area"), "{m}");
    let tag = field().replace(r#""gvcover": "no-fly""#, r#""gvcover": "keep-out""#);
    let (f, m) = feature_error(&tag);
    assert_eq!(f, 1);
    assert!(m.contains("no-fly"), "{m}");
    assert!(matches!(
        parse_area("{\"type\": \"Polygon\""),
        Err(MissionError::Parse(_))
    ));
    assert!(matches!(parse_area("[1, 2]"), Err(MissionError::Parse(_))));
}

#[test]
fn an_origin_far_from_the_area_is_refused() {
    let area = parse_area(&field()).unwrap();
    // 1° of latitude away: about 111 km.
    match area.to_local(Some([8.54, 48.38])) {
        Err(MissionError::OriginTooFar { distance_m, .. }) => {
            assert!(distance_m > 100_000.0, "{distance_m}")
        }
        other => panic!("{other:?}"),
    }
    assert!(area.to_local(Some([8.54, 47.45])).is_ok());
}
