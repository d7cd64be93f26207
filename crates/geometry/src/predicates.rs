//! Robust orientation predicates (Shewchuk's adaptive arithmetic, from the `robust` crate).

use geo::Coord;

/// Twice the signed area of the triangle `a, b, c`, with the sign computed exactly: positive when
/// the turn `a → b → c` is counter-clockwise, zero only when the points are exactly collinear.
pub fn orient2d(a: Coord<f64>, b: Coord<f64>, c: Coord<f64>) -> f64 {
    robust::orient2d(
        robust::Coord { x: a.x, y: a.y },
        robust::Coord { x: b.x, y: b.y },
        robust::Coord { x: c.x, y: c.y },
    )
}

/// Whether the closed segments `p1 p2` and `q1 q2` share a point, decided exactly.
pub fn segments_intersect(p1: Coord<f64>, p2: Coord<f64>, q1: Coord<f64>, q2: Coord<f64>) -> bool {
    let d1 = orient2d(q1, q2, p1);
    let d2 = orient2d(q1, q2, p2);
    let d3 = orient2d(p1, p2, q1);
    let d4 = orient2d(p1, p2, q2);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    (d1 == 0.0 && on_segment(q1, q2, p1))
        || (d2 == 0.0 && on_segment(q1, q2, p2))
        || (d3 == 0.0 && on_segment(p1, p2, q1))
        || (d4 == 0.0 && on_segment(p1, p2, q2))
}

/// For a point `p` collinear with `a b`: whether it lies within the segment's bounding box.
fn on_segment(a: Coord<f64>, b: Coord<f64>, p: Coord<f64>) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientation_of_nearly_collinear_points_is_exact() {
        // A classic failure of naive evaluation: the three points are exactly collinear.
        let a = Coord { x: 0.5, y: 0.5 };
        let b = Coord { x: 12.0, y: 12.0 };
        let c = Coord { x: 24.0, y: 24.0 };
        assert_eq!(orient2d(a, b, c), 0.0);
        let c2 = Coord {
            x: 24.0,
            y: 24.000000000000004,
        };
        assert!(orient2d(a, b, c2) > 0.0);
    }

    #[test]
    fn touching_segments_intersect_and_parallel_ones_do_not() {
        let o = Coord { x: 0.0, y: 0.0 };
        let x = Coord { x: 1.0, y: 0.0 };
        let y = Coord { x: 0.0, y: 1.0 };
        assert!(segments_intersect(o, x, o, y));
        assert!(!segments_intersect(o, x, y, Coord { x: 1.0, y: 1.0 }));
    }
}
