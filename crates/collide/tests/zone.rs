//! segment_ring_distance against the closed-form segment–segment distance.

use gvcover_collide::segment_ring_distance;
use gvcover_geometry::Coord;
use proptest::prelude::*;

fn point_segment(p: Coord<f64>, a: Coord<f64>, b: Coord<f64>) -> f64 {
    let (vx, vy) = (b.x - a.x, b.y - a.y);
    let vv = vx * vx + vy * vy;
    let s = if vv > 0.0 {
        (((p.x - a.x) * vx + (p.y - a.y) * vy) / vv).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a.x + s * vx - p.x).hypot(a.y + s * vy - p.y)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A leg that stays outside an L-shaped (non-convex) zone: parry's distance is the smallest
    /// closed-form distance between the leg and the zone's edges.
    #[test]
    fn distance_to_an_l_shaped_zone_matches_the_closed_form(
        y0 in 2.5f64..6.0, y1 in 2.5f64..6.0, x0 in -3.0f64..0.0, x1 in 3.0f64..6.0,
        scale in prop_oneof![Just(1.0), Just(66.0)],
    ) {
        let c = |x: f64, y: f64| Coord { x: x * scale + 1000.0, y: y * scale - 500.0 };
        let ring = [c(0.0, 0.0), c(2.0, 0.0), c(2.0, 1.0), c(1.0, 1.0), c(1.0, 2.0), c(0.0, 2.0)];
        let (a, b) = (c(x0, y0), c(x1, y1));
        let n = ring.len();
        let mut want = f64::INFINITY;
        for k in 0..n {
            let (p, q) = (ring[k], ring[(k + 1) % n]);
            want = want.min(point_segment(p, a, b)).min(point_segment(q, a, b));
            want = want.min(point_segment(a, p, q)).min(point_segment(b, p, q));
        }
        let got = segment_ring_distance(a, b, &ring);
        prop_assert!((got - want).abs() <= 1e-9 * scale, "{got} vs {want}");
    }
}

#[test]
fn a_leg_through_the_notch_of_an_l_is_outside_and_one_across_it_is_inside() {
    let c = |x, y| Coord { x, y };
    let ring = [
        c(0.0, 0.0),
        c(2.0, 0.0),
        c(2.0, 1.0),
        c(1.0, 1.0),
        c(1.0, 2.0),
        c(0.0, 2.0),
    ];
    // Diagonal x + y = 3.7 past the notch: 0.7/√2 from the corners (2, 1) and (1, 2).
    let d = segment_ring_distance(c(1.2, 2.5), c(2.5, 1.2), &ring);
    assert!((d - 0.7 / 2f64.sqrt()).abs() < 1e-9, "{d}");
    assert_eq!(segment_ring_distance(c(-1.0, 0.5), c(3.0, 0.5), &ring), 0.0);
    assert_eq!(segment_ring_distance(c(0.5, 0.5), c(0.6, 0.6), &ring), 0.0);
}
