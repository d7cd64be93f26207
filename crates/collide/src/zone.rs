//! How close a straight leg comes to a no-fly polygon (parry2d's segment–polyline distance).

use gvcover_geometry::Coord;
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::{Polyline, Segment};
use parry2d_f64::utils::point_in_poly2d;

/// The distance from the segment `ab` to the polygon bounded by `ring` (its vertices in order, not
/// closed; any orientation, convex or not): 0 when the segment starts, ends or passes inside it.
/// A ring of fewer than 3 vertices is no zone (`∞`).
///
/// ```
/// use gvcover_collide::segment_ring_distance;
/// use gvcover_geometry::Coord;
/// let c = |x, y| Coord { x, y };
/// let square = [c(0.0, 0.0), c(1.0, 0.0), c(1.0, 1.0), c(0.0, 1.0)];
/// assert!((segment_ring_distance(c(-1.0, 2.0), c(2.0, 2.0), &square) - 1.0).abs() < 1e-12);
/// assert_eq!(segment_ring_distance(c(-1.0, 0.5), c(2.0, 0.5), &square), 0.0);
/// ```
pub fn segment_ring_distance(a: Coord<f64>, b: Coord<f64>, ring: &[Coord<f64>]) -> f64 {
    if ring.len() < 3 {
        return f64::INFINITY;
    }
    // Relative to `a`, so that coordinates far from the origin keep their precision.
    let rel = |p: Coord<f64>| Vector::new(p.x - a.x, p.y - a.y);
    let vertices: Vec<Vector> = ring.iter().map(|&p| rel(p)).collect();
    if point_in_poly2d(Vector::ZERO, &vertices) || point_in_poly2d(rel(b), &vertices) {
        return 0.0;
    }
    let n = vertices.len();
    let Ok(n32) = u32::try_from(n) else {
        return f64::NAN;
    };
    let indices: Vec<[u32; 2]> = (0..n32).map(|k| [k, (k + 1) % n32]).collect();
    let boundary = Polyline::new(vertices, Some(indices));
    let leg = Segment::new(Vector::ZERO, rel(b));
    let id = Pose::IDENTITY;
    query::distance(&id, &leg, &id, &boundary).map_or_else(
        // Unreachable: parry supports segment–polyline distances.
        |_| f64::NAN,
        |d| d.distance,
    )
}
