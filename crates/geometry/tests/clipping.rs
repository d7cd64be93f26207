//! Invariants of exact convex clipping.

use gvcover_geometry::{
    ConvexRegion, Coord, CurveId, CurvedPolygon, Ellipse, Tolerance, clip_convex, point_in_convex,
};
use proptest::prelude::*;

fn c(x: f64, y: f64) -> Coord<f64> {
    Coord { x, y }
}

fn ellipse() -> impl Strategy<Value = Ellipse> {
    (
        -2.0..2.0f64,
        -2.0..2.0f64,
        0.05..2.0f64,
        0.05..2.0f64,
        -3.2..3.2f64,
    )
        .prop_map(|(x, y, a, b, t)| Ellipse::new(c(x, y), a, b, t))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn clipped_polygon_is_inside_both_and_convex(e1 in ellipse(), e2 in ellipse()) {
        let tol = Tolerance::for_extent(4.0);
        let p1 = CurvedPolygon::from_region(&e1, CurveId(0), &tol);
        let out = clip_convex(&p1, &e2, CurveId(1), &tol);
        let n = out.points.len();
        for k in 0..n {
            let p = out.points[k];
            // Vertices lie in both sets (up to rounding).
            prop_assert!(e1.level(p) <= 1e-9 && e2.level(p) <= 1e-9, "{p:?}");
            // Convex, counter-clockwise.
            let (a, b, d) = (out.points[k], out.points[(k + 1) % n], out.points[(k + 2) % n]);
            prop_assert!(gvcover_geometry::orient2d(a, b, d) >= -1e-12, "not convex at {k}");
        }
        // Symmetric: clipping the other way gives the same area to the flattening accuracy.
        let p2 = CurvedPolygon::from_region(&e2, CurveId(1), &tol);
        let back = clip_convex(&p2, &e1, CurveId(0), &tol);
        let scale = e1.area().min(e2.area());
        prop_assert!((out.area() - back.area()).abs() <= 2e-4 * scale, "{} vs {}", out.area(), back.area());
    }

    #[test]
    fn clipping_agrees_with_exact_membership(e1 in ellipse(), e2 in ellipse(), pts in proptest::collection::vec((-4.0..4.0f64, -4.0..4.0f64), 200)) {
        let tol = Tolerance::for_extent(4.0);
        let p1 = CurvedPolygon::from_region(&e1, CurveId(0), &tol);
        let out = clip_convex(&p1, &e2, CurveId(1), &tol);
        for (x, y) in pts {
            let p = c(x, y);
            let exact = e1.level(p) <= 0.0 && e2.level(p) <= 0.0;
            let poly = point_in_convex(&out.points, p);
            // Inscribed flattening: the polygon never holds points outside the true set, and misses
            // only points within the chord tolerance of a boundary.
            prop_assert!(!poly || exact || e1.level(p).max(e2.level(p)) < 1e-9);
            if exact && !poly {
                let depth = -(e1.level(p).max(e2.level(p)));
                let scale = e1.a.min(e1.b).min(e2.a).min(e2.b);
                prop_assert!(depth * scale <= 2.0 * tol.chord_m, "missed a point {depth} deep");
            }
        }
    }
}

#[test]
fn region_inside_the_polygon_is_returned_whole() {
    let tol = Tolerance::for_extent(1.0);
    let big = CurvedPolygon::rectangle(c(-10.0, -10.0), c(10.0, 10.0));
    let e = Ellipse::new(c(1.0, 1.0), 1.0, 0.5, 0.3);
    let out = clip_convex(&big, &e, CurveId(2), &tol);
    assert_eq!(out, CurvedPolygon::from_region(&e, CurveId(2), &tol));
}

#[test]
fn disjoint_and_empty_inputs_give_empty() {
    let tol = Tolerance::for_extent(1.0);
    let square = CurvedPolygon::rectangle(c(0.0, 0.0), c(1.0, 1.0));
    assert!(
        clip_convex(
            &square,
            &Ellipse::circle(c(5.0, 5.0), 1.0),
            CurveId(0),
            &tol
        )
        .is_empty()
    );
    assert!(
        clip_convex(
            &square,
            &Ellipse::circle(c(0.5, 0.5), 0.0),
            CurveId(0),
            &tol
        )
        .is_empty()
    );
    assert!(
        clip_convex(
            &CurvedPolygon::empty(),
            &Ellipse::circle(c(0.5, 0.5), 1.0),
            CurveId(0),
            &tol
        )
        .is_empty()
    );
    // A NaN region never panics.
    assert!(
        clip_convex(
            &square,
            &Ellipse::circle(c(f64::NAN, 0.5), 1.0),
            CurveId(0),
            &tol
        )
        .is_empty()
    );
}

#[test]
fn tangent_disks_meet_in_nothing() {
    let tol = Tolerance::for_extent(1.0);
    let a = CurvedPolygon::from_region(&Ellipse::circle(c(0.0, 0.0), 1.0), CurveId(0), &tol);
    let out = clip_convex(&a, &Ellipse::circle(c(2.0, 0.0), 1.0), CurveId(1), &tol);
    assert!(out.area() <= 1e-12);
}

#[test]
fn clipping_in_place_with_reused_buffers_equals_clipping_afresh() {
    // A square clipped by a sequence of GV half-planes and disks, some of which do not cut and
    // one of which empties it, then reused for a second sequence: every step equals clip_convex.
    use gvcover_geometry::{ClipScratch, Ellipse, HyperbolicHalfPlane, clip_convex_in_place};
    let tol = Tolerance::for_extent(4.0);
    let q = Coord { x: 2.0, y: 2.0 };
    let square = CurvedPolygon::rectangle(Coord { x: 0.0, y: 0.0 }, Coord { x: 4.0, y: 4.0 });
    let mut scratch = ClipScratch::default();
    for round in 0..2 {
        let mut fast = square.clone();
        let mut slow = square.clone();
        for k in 0..12 {
            let angle = 0.7 * k as f64 + 0.3 * round as f64;
            let other = Coord {
                x: q.x + (0.8 + 0.1 * k as f64) * angle.cos(),
                y: q.y + (0.8 + 0.1 * k as f64) * angle.sin(),
            };
            let changed = if k % 4 == 3 {
                let disk = Ellipse::circle(other, 1.5);
                slow = clip_convex(&slow, &disk, CurveId(100 + k), &tol);
                clip_convex_in_place(&mut fast, &disk, CurveId(100 + k), &tol, &mut scratch)
            } else {
                let h = HyperbolicHalfPlane::new(q, 0.05, other, 0.1);
                slow = clip_convex(&slow, &h, CurveId(k), &tol);
                clip_convex_in_place(&mut fast, &h, CurveId(k), &tol, &mut scratch)
            };
            assert_eq!(fast, slow, "round {round}, clip {k}");
            if !changed {
                assert!(!fast.is_empty());
            }
        }
        // A half-plane far from the cell empties it.
        let away = HyperbolicHalfPlane::new(Coord { x: 9.0, y: 9.0 }, 0.0, q, 0.0);
        assert!(clip_convex_in_place(
            &mut fast,
            &away,
            CurveId(99),
            &tol,
            &mut scratch
        ));
        assert!(fast.is_empty());
    }
}
