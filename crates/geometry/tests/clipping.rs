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

/// A convex polygon of straight edges: a box around `(x, y)` cut by up to four lines through
/// points near it.
fn straight_polygon(scale: f64) -> impl Strategy<Value = CurvedPolygon> {
    (
        -1.0..1.0f64,
        -1.0..1.0f64,
        0.05..1.5f64,
        0.05..1.5f64,
        proptest::collection::vec((-1.0..1.0f64, -1.0..1.0f64, -3.2..3.2f64), 0..5),
    )
        .prop_map(move |(x, y, w, h, cuts)| {
            let s = |v: f64| scale * v;
            let mut p = CurvedPolygon::rectangle(c(s(x - w), s(y - h)), c(s(x + w), s(y + h)));
            let tol = Tolerance::for_extent(4.0 * scale);
            for (px, py, angle) in cuts {
                let (sin, cos) = f64::sin_cos(angle);
                let a = c(s(px), s(py));
                let h = gvcover_geometry::HalfPlane::left_of(a, c(a.x + cos, a.y + sin)).unwrap();
                let cut = clip_convex(&p, &h, CurveId(7), &tol);
                if !cut.is_empty() {
                    p = cut;
                }
            }
            p
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// The closed-form area of a straight convex polygon ∩ a flattened circle is the area of the
    /// clipped polygon to rounding, at the paper's 6 m scale and at a 400 m field's: the arcs'
    /// chord counts are the flattening's. The circles range from inside the polygon (the whole
    /// flattened ring) through crossing it to holding it or missing it.
    #[test]
    fn closed_form_area_of_a_polygon_in_a_flattened_circle_is_the_clipped_area(
        scale in prop_oneof![Just(1.5f64), Just(100.0f64)],
        poly in prop_oneof![straight_polygon(1.5), straight_polygon(100.0)],
        (x, y, r) in (-2.0..2.0f64, -2.0..2.0f64, 0.02..2.5f64),
    ) {
        // The polygon is drawn at either scale; the circle at `scale`, so some pairs are far apart.
        let tol = Tolerance::for_extent(4.0 * scale);
        let disk = Ellipse::circle(c(scale * x, scale * y), scale * r);
        let clipped = clip_convex(&poly, &disk, CurveId(0), &tol).area();
        let closed = gvcover_geometry::flattened_disk_area_in(&poly.points, &disk, &tol);
        // Unpaired crossings (rounding at a tangency) leave the caller to clip; any other answer
        // must be the clipped area.
        if let Some(closed) = closed {
            let size = poly.area().max(disk.area());
            prop_assert!((closed - clipped).abs() <= 1e-11 * size, "{closed} vs {clipped}");
        }
    }
}

#[test]
fn closed_form_area_covers_the_whole_circle_the_missed_circle_and_the_held_polygon() {
    let tol = Tolerance::for_extent(4.0);
    let area_of = |poly: &CurvedPolygon, disk: &Ellipse| {
        gvcover_geometry::flattened_disk_area_in(&poly.points, disk, &tol).unwrap()
    };
    let square = CurvedPolygon::rectangle(c(-1.0, -1.0), c(1.0, 1.0));
    // Inside: the whole flattened ring.
    let inside = Ellipse::circle(c(0.1, -0.2), 0.5);
    let ring = CurvedPolygon::from_region(&inside, CurveId(0), &tol).area();
    assert!((area_of(&square, &inside) - ring).abs() < 1e-15);
    assert!(ring < inside.area() && ring > inside.area() * (1.0 - 1e-4));
    // Missed: nothing.
    assert_eq!(area_of(&square, &Ellipse::circle(c(3.0, 0.0), 0.5)), 0.0);
    // Holding the square: the square.
    assert!((area_of(&square, &Ellipse::circle(c(0.0, 0.0), 2.0)) - 4.0).abs() < 1e-14);
    // Not a circle: the caller clips.
    let ellipse = Ellipse::new(c(0.0, 0.0), 0.5, 0.4, 0.0);
    assert!(gvcover_geometry::flattened_disk_area_in(&square.points, &ellipse, &tol).is_none());
}
