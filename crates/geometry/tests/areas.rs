//! Curved areas against closed forms at the default tolerance.

use std::f64::consts::PI;

use gvcover_geometry::{
    ConvexRegion, Coord, CurveId, CurvedPolygon, Ellipse, HyperbolicHalfPlane, Tolerance,
    clip_convex,
};

fn c(x: f64, y: f64) -> Coord<f64> {
    Coord { x, y }
}

#[test]
fn disk_area_within_1e4_relative_at_every_scale() {
    for (r, extent) in [
        (0.01, 1.0),
        (0.1, 6.0),
        (1.0, 6.0),
        (3.0, 6.0),
        (100.0, 1000.0),
        (1e4, 1e5),
    ] {
        let tol = Tolerance::for_extent(extent);
        let disk = CurvedPolygon::from_region(&Ellipse::circle(c(1.0, -2.0), r), CurveId(0), &tol);
        let exact = PI * r * r;
        let rel = (disk.area() - exact).abs() / exact;
        assert!(rel < 1e-4, "r {r}: relative error {rel}");
        // Inscribed: never larger than the disk.
        assert!(disk.area() <= exact);
    }
}

#[test]
fn ellipse_area_within_1e4_relative() {
    let tol = Tolerance::for_extent(6.0);
    for (a, b, angle) in [
        (1.0, 0.2, 0.0),
        (0.3, 1.5, 0.7),
        (2.0, 1.9, -2.0),
        (0.05, 0.02, 1.0),
    ] {
        let e = Ellipse::new(c(3.0, 3.0), a, b, angle);
        let poly = CurvedPolygon::from_region(&e, CurveId(0), &tol);
        let rel = (poly.area() - PI * a * b).abs() / (PI * a * b);
        assert!(rel < 1e-4, "({a}, {b}): relative error {rel}");
    }
}

#[test]
fn flattened_ellipse_stays_within_the_chord_tolerance() {
    let tol = Tolerance::for_extent(6.0);
    let e = Ellipse::new(c(0.5, 0.5), 2.0, 0.3, 0.4);
    let poly = CurvedPolygon::from_region(&e, CurveId(7), &tol);
    let n = poly.points.len();
    for k in 0..n {
        let tag = poly.edges[k];
        assert_eq!(tag.curve, CurveId(7));
        // Vertices are on the curve at the tagged parameters.
        let p = e.point(tag.t0);
        assert!((p - poly.points[k]).x.hypot((p - poly.points[k]).y) < 1e-12);
        // The curve between the ends of each edge stays within chord_m of the chord.
        let (a, b) = (poly.points[k], poly.points[(k + 1) % n]);
        for s in 1..10 {
            let q = e.point(tag.t0 + (tag.t1 - tag.t0) * s as f64 / 10.0);
            let d =
                ((b - a).x * (q - a).y - (b - a).y * (q - a).x).abs() / (b - a).x.hypot((b - a).y);
            assert!(
                d <= tol.chord_m * (1.0 + 1e-9),
                "edge {k}: deviation {d} > {}",
                tol.chord_m
            );
        }
    }
}

#[test]
fn flattened_ellipse_vertices_lie_on_the_curve_at_their_parameters() {
    // The knots come from a rotation recurrence; at any scale each stays within a few ulps of the
    // exact point of its tagged parameter.
    for (a, b, extent) in [(2.0, 0.3, 6.0), (1e4, 3e3, 1e5), (1e-3, 5e-4, 1e-2)] {
        let tol = Tolerance::for_extent(extent);
        let e = Ellipse::new(c(0.5 * a, -0.25 * a), a, b, 0.4);
        let poly = CurvedPolygon::from_region(&e, CurveId(1), &tol);
        assert!(poly.points.len() > 100);
        for (p, tag) in poly.points.iter().zip(&poly.edges) {
            let q = e.point(tag.t0);
            let err = (q - *p).x.hypot((q - *p).y);
            assert!(err <= 1e-14 * a, "a = {a}: vertex {err} from its point");
        }
    }
}

#[test]
fn lens_of_two_equal_disks() {
    let tol = Tolerance::for_extent(6.0);
    let (r, d) = (1.0, 1.2);
    let a = CurvedPolygon::from_region(&Ellipse::circle(c(0.0, 0.0), r), CurveId(0), &tol);
    let lens = clip_convex(&a, &Ellipse::circle(c(d, 0.0), r), CurveId(1), &tol);
    let exact = 2.0 * r * r * (d / (2.0 * r)).acos() - 0.5 * d * (4.0 * r * r - d * d).sqrt();
    let rel = (lens.area() - exact).abs() / exact;
    assert!(rel < 1e-4, "lens relative error {rel}");
    // The two arcs carry their own curve ids.
    assert!(lens.edges.iter().any(|e| e.curve == CurveId(0)));
    assert!(lens.edges.iter().any(|e| e.curve == CurveId(1)));
}

#[test]
fn hyperbolic_cut_of_a_square_matches_the_closed_form() {
    // The region x ≤ −α sqrt(1 + y²/β²) inside [−L, L]², foci at (∓c, 0).
    let (alpha, cc, l): (f64, f64, f64) = (0.4, 1.0, 3.0);
    let beta = (cc * cc - alpha * alpha).sqrt();
    let prim = |y: f64| y * (1.0 + y * y / (beta * beta)).sqrt() + beta * (y / beta).asinh();
    let exact = 2.0 * l * l - alpha * prim(l);
    let tol = Tolerance::for_extent(2.0 * l);
    let square = CurvedPolygon::rectangle(c(-l, -l), c(l, l));
    let h = HyperbolicHalfPlane::new(c(-cc, 0.0), 0.3, c(cc, 0.0), 0.5);
    let cell = clip_convex(&square, &h, CurveId(3), &tol);
    let rel = (cell.area() - exact).abs() / exact;
    assert!(rel < 1e-4, "relative error {rel}");
    // Tightening the tolerance a hundredfold shrinks the error about a hundredfold.
    let fine = clip_convex(&square, &h, CurveId(3), &tol.refined(0.01));
    let rel_fine = (fine.area() - exact).abs() / exact;
    assert!(rel_fine < 0.03 * rel, "refined error {rel_fine} vs {rel}");
    // Points of the branch are on the hyperbola: ‖p − q_i‖ − ‖p − q_j‖ = −(r_i + r_j).
    for (p, tag) in cell.points.iter().zip(&cell.edges) {
        if tag.curve == CurveId(3) {
            let di = (p.x + cc).hypot(p.y);
            let dj = (p.x - cc).hypot(p.y);
            assert!((di - dj + 0.8).abs() < 1e-9, "{p:?}");
        }
    }
}

#[test]
fn zero_radius_pair_cuts_along_the_bisector() {
    let tol = Tolerance::for_extent(1.0);
    let square = CurvedPolygon::rectangle(c(0.0, 0.0), c(4.0, 4.0));
    let h = HyperbolicHalfPlane::new(c(1.0, 1.0), 0.0, c(3.0, 3.0), 0.0);
    let cell = clip_convex(&square, &h, CurveId(0), &tol);
    assert!((cell.area() - 8.0).abs() < 1e-12);
    assert_eq!(
        cell.points.len(),
        3,
        "a straight cut adds no flattening points"
    );
}

#[test]
fn flattened_hyperbola_keeps_both_bounds_with_few_chords() {
    // Sharp (α/β = 20), moderate and nearly straight branches, arcs through and beside the vertex,
    // at a tolerance where the turn binds and one where the chord does.
    let shapes = [(0.05, 0.5), (0.4, 1.0), (0.999, 1.0), (1e-4, 2.0)];
    let arcs = [(-3.0, 3.0), (-0.2, 0.05), (1.0, 6.0), (-9.0, -8.5)];
    let turn_only = Tolerance {
        chord_m: 1e9,
        ..Tolerance::for_extent(6.0)
    };
    for tol in [
        Tolerance::for_extent(6.0),
        Tolerance::for_extent(6000.0),
        turn_only,
    ] {
        for &(alpha, cc) in &shapes {
            let h = HyperbolicHalfPlane::new(c(-cc, 0.3), alpha, c(cc, 0.3), alpha);
            for &(t0, t1) in &arcs {
                let mut knots = vec![(h.point(t0), t0)];
                h.flatten_arc(t0, t1, &tol, &mut knots);
                knots.push((h.point(t1), t1));
                let mut turn_total = 0.0;
                for w in knots.windows(2) {
                    let ((a, ta), (b, tb)) = (w[0], w[1]);
                    assert!(tb > ta, "knots out of order: {ta} then {tb}");
                    assert!((h.point(ta) - a).x.hypot((h.point(ta) - a).y) < 1e-12);
                    let (d0, d1) = (h.tangent(ta), h.tangent(tb));
                    let turn = (d0.x * d1.y - d0.y * d1.x).atan2(d0.x * d1.x + d0.y * d1.y);
                    assert!(
                        turn.abs() <= tol.max_turn_rad * (1.0 + 1e-9),
                        "({alpha}, {cc}) [{t0}, {t1}]: chord turns {turn}"
                    );
                    turn_total += turn.abs();
                    let len = (b - a).x.hypot((b - a).y);
                    for s in 1..16 {
                        let q = h.point(ta + (tb - ta) * s as f64 / 16.0);
                        let d = ((b - a).x * (q - a).y - (b - a).y * (q - a).x).abs() / len;
                        assert!(
                            d <= tol.chord_m * (1.0 + 1e-9),
                            "({alpha}, {cc}) [{t0}, {t1}]: deviation {d} > {}",
                            tol.chord_m
                        );
                    }
                }
                // Where only the turn binds, the chords are as few as it allows.
                let chords = knots.len() - 1;
                if tol == turn_only {
                    let fewest = (turn_total / tol.max_turn_rad).ceil().max(1.0) as usize;
                    assert_eq!(chords, fewest, "({alpha}, {cc}) [{t0}, {t1}]");
                }
            }
        }
    }
}
