//! How deep a set of points lies inside an ellipse: the exact containment test behind
//! `gvcover verify`, which checks that every guaranteed footprint lies inside the footprint the
//! camera has at a sampled true position.
//!
//! The margin of a point `p` in an ellipse `E` is its signed distance to the boundary, positive
//! inside: `dist(p, ∂E)` when `p ∈ E`, `−dist(p, E)` otherwise. The margin of a set of points is
//! the smallest of theirs. For the vertices of a convex polygon it is exact: the polygon lies in
//! `E` if and only if every vertex does (an ellipse is convex), and the deepest violation of a
//! convex polygon is at a vertex too (the distance to a convex set is a convex function).
//!
//! Computing the exact distance for every vertex of a finely flattened footprint would cost one
//! root-finding per vertex. Instead each vertex is first bracketed in closed form: with `s` the
//! normalised radius of `p` in the ellipse's frame (`s = 1` on the boundary, `p = s u` for a
//! boundary point `u`), its margin lies between `(1 − s)·min(a, b)` and `(1 − s)·max(a, b)`
//! (inside, the disk of radius `(1 − s) b_min` around `p` lies in `s E + (1 − s) E = E`, and `u`
//! is a boundary point at distance `(1 − s)|u|`; outside, symmetrically, `E` plus a disk of radius
//! `(s − 1) b_min` lies in `s E`). Only the vertices whose lower bound does not exceed the
//! smallest upper bound can hold the minimum, and only those get the exact distance
//! ([`nearest_on_ellipse`]).

use gvcover_geometry::{ConvexRegion, Coord, Ellipse};

use crate::nearest_on_ellipse;

/// The smallest margin of a set of points in an ellipse, and where it is reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Margin {
    /// The smallest signed distance to the boundary, metres: positive when every point lies
    /// strictly inside, negative by the largest distance of a point outside.
    pub margin_m: f64,
    /// The index of the point that reaches it.
    pub index: usize,
}

/// The smallest margin of `points` in `ellipse` (see the module documentation), or `None` for no
/// points. An empty ellipse gives an infinite negative margin at the first point.
///
/// ```
/// use gvcover_geometry::{Coord, Ellipse};
/// use gvcover_sensing::margin_in_ellipse;
/// let e = Ellipse::new(Coord { x: 0.0, y: 0.0 }, 2.0, 1.0, 0.0);
/// let pts = [Coord { x: 0.0, y: 0.5 }, Coord { x: 1.5, y: 0.0 }, Coord { x: 0.0, y: -0.2 }];
/// let m = margin_in_ellipse(&e, &pts).unwrap();
/// assert_eq!(m.index, 0);
/// assert!((m.margin_m - 0.5).abs() < 1e-12);
/// // A point 0.25 outside the end of the major axis.
/// let m = margin_in_ellipse(&e, &[Coord { x: 2.25, y: 0.0 }]).unwrap();
/// assert!((m.margin_m + 0.25).abs() < 1e-12);
/// ```
pub fn margin_in_ellipse(ellipse: &Ellipse, points: &[Coord<f64>]) -> Option<Margin> {
    if points.is_empty() {
        return None;
    }
    if ellipse.is_empty() {
        return Some(Margin {
            margin_m: f64::NEG_INFINITY,
            index: 0,
        });
    }
    let (lo_axis, hi_axis) = (ellipse.a.min(ellipse.b), ellipse.a.max(ellipse.b));
    // Bracket every point's margin in closed form.
    let bounds = |p: Coord<f64>| {
        let l = ellipse.to_local(p);
        let s = (l.x / ellipse.a).hypot(l.y / ellipse.b);
        let t = 1.0 - s;
        if t >= 0.0 {
            (t * lo_axis, t * hi_axis)
        } else {
            (t * hi_axis, t * lo_axis)
        }
    };
    let best_upper = points
        .iter()
        .map(|&p| bounds(p).1)
        .fold(f64::INFINITY, f64::min);
    let mut best: Option<Margin> = None;
    for (index, &p) in points.iter().enumerate() {
        let (lower, _) = bounds(p);
        // `lower` is not NaN for finite input; a NaN point is examined too, and its NaN distance
        // is kept only if nothing else is found (it then shows as a non-finite margin).
        if lower > best_upper {
            continue;
        }
        let margin_m = -nearest_on_ellipse(ellipse, p).signed_distance_m();
        if best.is_none_or(|b| margin_m < b.margin_m) {
            best = Some(Margin { margin_m, index });
        }
    }
    best.or(Some(Margin {
        margin_m: f64::NAN,
        index: 0,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(e: &Ellipse, pts: &[Coord<f64>]) -> f64 {
        pts.iter()
            .map(|&p| -nearest_on_ellipse(e, p).signed_distance_m())
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn the_bracket_finds_the_same_minimum_as_every_exact_distance() {
        let e = Ellipse::new(Coord { x: 0.3, y: -0.2 }, 1.7, 0.4, 0.7);
        // A ring of points around the centre at several radii, some outside.
        for scale in [0.2, 0.9, 0.999, 1.0001, 1.3] {
            let pts: Vec<_> = (0..97)
                .map(|k| {
                    let t = k as f64 * 0.0648;
                    e.to_world(Coord {
                        x: scale * e.a * t.cos() * (1.0 - 0.1 * (3.0 * t).sin()),
                        y: scale * e.b * t.sin(),
                    })
                })
                .collect();
            let m = margin_in_ellipse(&e, &pts).unwrap();
            assert_eq!(m.margin_m, brute(&e, &pts), "scale {scale}");
        }
    }
}
