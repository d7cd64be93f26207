//! Boolean operations on polygons, through `geo`'s `BooleanOps` (i_overlay), made safe.
//!
//! i_overlay panics on non-finite coordinates and on coordinates beyond `2^500`, and can return
//! zero-area parts; every call here guards the first two and drops the third.

use geo::{BooleanOps, MultiPolygon, Polygon};

use crate::clip::signed_area;

/// The largest coordinate magnitude, in metres, that the boolean operations take. i_overlay
/// panics beyond `2^500 ≈ 3.3e150`; areas of polygons this large still fit in an `f64`. Polygons
/// beyond it are treated like non-finite ones: such sizes only arise from degenerate states (a
/// sensing radius of `1e174` m), where `f64` has no precision left at the scale of any region.
pub const MAX_COORDINATE: f64 = 1e100;

/// Whether every coordinate of the polygon is finite and at most [`MAX_COORDINATE`] in magnitude.
pub fn is_finite(p: &Polygon<f64>) -> bool {
    p.exterior()
        .0
        .iter()
        .chain(p.interiors().iter().flat_map(|r| r.0.iter()))
        .all(|c| c.x.abs() <= MAX_COORDINATE && c.y.abs() <= MAX_COORDINATE)
}

/// Drops parts whose outer ring has (numerically) no area.
pub fn sanitize(mp: MultiPolygon<f64>) -> MultiPolygon<f64> {
    MultiPolygon::new(
        mp.0.into_iter()
            .filter(|p| {
                let r = &p.exterior().0;
                r.len() >= 4 && signed_area(&r[..r.len() - 1]).abs() > 0.0
            })
            .collect(),
    )
}

/// `a ∩ b`; empty when either has a non-finite coordinate (or one beyond [`MAX_COORDINATE`]).
pub fn intersection(a: &MultiPolygon<f64>, b: &MultiPolygon<f64>) -> MultiPolygon<f64> {
    if a.0.is_empty() || b.0.is_empty() || !a.0.iter().all(is_finite) || !b.0.iter().all(is_finite)
    {
        return MultiPolygon::new(vec![]);
    }
    sanitize(a.intersection(b))
}

/// `a \ b`; `a` itself when `b` is empty, empty when `a` has a non-finite coordinate.
pub fn difference(a: &MultiPolygon<f64>, b: &MultiPolygon<f64>) -> MultiPolygon<f64> {
    if a.0.is_empty() || !a.0.iter().all(is_finite) {
        return MultiPolygon::new(vec![]);
    }
    if b.0.is_empty() || !b.0.iter().all(is_finite) {
        return a.clone();
    }
    sanitize(a.difference(b))
}

/// The union of many polygons (non-finite ones are skipped).
pub fn union_all<'a>(parts: impl IntoIterator<Item = &'a Polygon<f64>>) -> MultiPolygon<f64> {
    let polys: Vec<Polygon<f64>> = parts
        .into_iter()
        .filter(|p| is_finite(p) && p.exterior().0.len() >= 4)
        .cloned()
        .collect();
    if polys.is_empty() {
        return MultiPolygon::new(vec![]);
    }
    sanitize(geo::unary_union(&polys))
}

/// Area of a multipolygon (outer rings minus holes), orientation-independent.
pub fn multi_area(mp: &MultiPolygon<f64>) -> f64 {
    mp.0.iter()
        .map(|p| {
            let ring_area = |r: &geo::LineString<f64>| {
                let c = &r.0;
                if c.len() < 4 {
                    0.0
                } else {
                    signed_area(&c[..c.len() - 1]).abs()
                }
            };
            ring_area(p.exterior()) - p.interiors().iter().map(ring_area).fold(0.0, |a, b| a + b)
        })
        .fold(0.0, |a, b| a + b)
}

/// Whether `p` lies in the closed multipolygon (boundary included).
pub fn contains_point(mp: &MultiPolygon<f64>, p: geo::Coord<f64>) -> bool {
    use geo::Intersects;
    mp.intersects(&p)
}
