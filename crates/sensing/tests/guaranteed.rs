use std::f64::consts::TAU;

use approx::assert_abs_diff_eq;
use gvcover_geometry::{ConvexRegion, Coord, CurvedPolygon, Ellipse, Tolerance, clip_convex};
use gvcover_sensing::guaranteed::{HIGH_CURVE, LOW_CURVE};
use gvcover_sensing::{
    ErosionMode, FootprintModel, InnerParallelEllipse, PtzCamera, PtzLimits, PtzPose, Uncertainty,
    footprint_at, guaranteed_footprint, nearest_on_ellipse,
};
use proptest::prelude::*;

fn camera(footprint: FootprintModel, erosion: ErosionMode) -> PtzCamera {
    let limits = PtzLimits {
        z_min_m: 0.3,
        z_max_m: 2.3,
        tilt_max_rad: 30f64.to_radians(),
        half_fov_min_rad: 15f64.to_radians(),
        half_fov_max_rad: 35f64.to_radians(),
    };
    PtzCamera {
        limits,
        footprint,
        erosion,
    }
}

/// The smallest distance from the boundary of `inner` to the boundary of `outer`.
fn clearance(inner: &dyn ConvexRegion, outer: &Ellipse, samples: u32) -> f64 {
    (0..samples)
        .map(|k| {
            nearest_on_ellipse(outer, inner.point(TAU * f64::from(k) / f64::from(samples)))
                .distance_m
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn paper_erosion_falls_short_of_the_clearance_by_the_amounts_in_the_notes() {
    // `docs/model.md#2-guaranteed-footprint-eqs-8-13`: short by 1.4e-4 at a = 0.508, b = 0.441,
    // r = 0.05, and by 0.016 at a = 1, b = 0.5, r = 0.2.
    for (a, b, r, short) in [(0.508, 0.441, 0.05, 1.4e-4), (1.0, 0.5, 0.2, 0.016)] {
        let outer = Ellipse::new(Coord { x: 0.3, y: 0.1 }, a, b, 0.7);
        let shrunk = Ellipse::new(outer.center, a - r, b - r, 0.7);
        let gap = r - clearance(&shrunk, &outer, 20_000);
        assert!(
            (gap - short).abs() < 0.05 * short,
            "a = {a}, b = {b}: short by {gap}"
        );
        // The exact erosion keeps the whole clearance.
        let exact = InnerParallelEllipse::new(outer, r);
        assert_abs_diff_eq!(clearance(&exact, &outer, 20_000), r, epsilon = 1e-9);
    }
}

fn pose(x: f64, y: f64, z: f64, pan: f64, tilt: f64, fov: f64) -> PtzPose {
    PtzPose {
        q: Coord { x, y },
        z_m: z,
        pan_rad: pan,
        tilt_rad: tilt,
        half_fov_rad: fov,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Every footprint over `[z − r^z, z + r^z]` holds the intersection of the two extremes (and
    /// so the intersection over the interval is the intersection of the extremes), for the nominal
    /// footprints and for their exact erosions.
    #[test]
    fn intersection_over_the_altitude_interval_is_that_of_the_extremes(
        z in 0.4..2.0_f64,
        rz in 0.0..0.3_f64,
        rq in 0.0..0.08_f64,
        pan in -3.2..3.2_f64,
        tilt in -0.5..0.5_f64,
        fov in 0.27..0.6_f64,
        exact_model in any::<bool>(),
        points in prop::collection::vec((-3.0..3.0_f64, -3.0..3.0_f64), 200),
    ) {
        let p = pose(0.2, -0.1, z, pan, tilt, fov);
        let model = if exact_model { FootprintModel::Exact } else { FootprintModel::Paper };
        let (lo, hi) = (z - rz.min(0.35), z + rz);
        let at = |zz: f64| footprint_at(&p, zz, model).unwrap();
        let (e_lo, e_hi) = (at(lo), at(hi));
        let (x_lo, x_hi) = (InnerParallelEllipse::new(e_lo, rq), InnerParallelEllipse::new(e_hi, rq));
        for (x, y) in points {
            let q = Coord { x: 0.2 + x * z, y: -0.1 + y * z };
            let in_both = e_lo.level(q) <= 0.0 && e_hi.level(q) <= 0.0;
            let in_both_eroded = x_lo.level(q) <= 0.0 && x_hi.level(q) <= 0.0;
            for k in 1..8 {
                let zz = lo + (hi - lo) * f64::from(k) / 8.0;
                let e = at(zz);
                if in_both {
                    prop_assert!(e.level(q) <= 1e-12, "nominal at z = {zz}");
                }
                if in_both_eroded {
                    prop_assert!(InnerParallelEllipse::new(e, rq).level(q) <= 1e-9, "eroded at z = {zz}");
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The guaranteed polygon is the lower eroded footprint clipped by the higher one, vertex for
    /// vertex, whether or not the nesting shortcut (`Ellipse::holds`) applies; both cases occur
    /// (tilts beyond the half field of view put the nadir outside the footprint).
    #[test]
    fn guaranteed_polygon_is_the_clip_of_the_flattened_extremes(
        z in 0.4..2.0_f64,
        rz in 0.0..0.3_f64,
        rq in 0.0..0.08_f64,
        pan in -3.2..3.2_f64,
        tilt in -0.5..0.5_f64,
        fov in 0.27..0.6_f64,
        exact_model in any::<bool>(),
    ) {
        let model = if exact_model { FootprintModel::Exact } else { FootprintModel::Paper };
        let p = pose(0.2, -0.1, z, pan, tilt, fov);
        let u = Uncertainty { horizontal_m: rq, vertical_m: rz };
        let tol = Tolerance::for_extent(4.0);
        let g = guaranteed_footprint(&camera(model, ErosionMode::Paper), &p, &u, &tol).unwrap();
        let Some([lo, hi]) = g.shapes else {
            prop_assert!(g.is_empty());
            return Ok(());
        };
        let first = CurvedPolygon::from_region(lo.region(), LOW_CURVE, &tol);
        let clipped = clip_convex(&first, hi.region(), HIGH_CURVE, &tol);
        prop_assert_eq!(g.polygon, clipped);
    }
}

#[test]
fn guaranteed_footprint_is_the_intersection_of_the_eroded_extremes() {
    let tol = Tolerance::for_extent(6.0).refined(1e-3);
    let p = pose(1.0, 2.0, 1.2, 0.6, 0.3, 0.4);
    let u = Uncertainty {
        horizontal_m: 0.07,
        vertical_m: 0.2,
    };
    for model in [FootprintModel::Paper, FootprintModel::Exact] {
        let lo = footprint_at(&p, 1.0, model).unwrap();
        let hi = footprint_at(&p, 1.4, model).unwrap();
        for erosion in [ErosionMode::Paper, ErosionMode::Exact] {
            let g = guaranteed_footprint(&camera(model, erosion), &p, &u, &tol).unwrap();
            assert!(!g.is_empty());
            let inside = |q: Coord<f64>| match erosion {
                ErosionMode::Paper => {
                    let shrink =
                        |e: Ellipse| Ellipse::new(e.center, e.a - 0.07, e.b - 0.07, e.angle_rad);
                    shrink(lo).level(q) <= 0.0 && shrink(hi).level(q) <= 0.0
                }
                ErosionMode::Exact => {
                    InnerParallelEllipse::new(lo, 0.07).level(q) <= 0.0
                        && InnerParallelEllipse::new(hi, 0.07).level(q) <= 0.0
                }
            };
            // Exact membership agrees with the defining sets on a grid.
            for i in 0..40 {
                for j in 0..40 {
                    let q = Coord {
                        x: 0.0 + 3.0 * f64::from(i) / 39.0,
                        y: 1.0 + 3.0 * f64::from(j) / 39.0,
                    };
                    assert_eq!(g.contains(q), inside(q), "{model:?} {erosion:?} at {q:?}");
                }
            }
            // The flattened polygon is inscribed: its vertices lie on the boundary.
            for v in &g.polygon.points {
                let [a, b] = g.shapes.unwrap();
                let level = a.region().level(*v).max(b.region().level(*v));
                assert!(level.abs() < 1e-9, "vertex off the boundary by {level}");
            }
        }
    }
}

#[test]
fn guaranteed_footprint_is_empty_when_the_erosion_removes_everything_or_below_the_ground() {
    let tol = Tolerance::for_extent(6.0);
    let cam = camera(FootprintModel::Paper, ErosionMode::Paper);
    let p = pose(0.0, 0.0, 0.5, 0.0, 0.0, 0.3);
    // b = 0.5 tan 0.3 ≈ 0.1547: uncertainty beyond it leaves nothing.
    let big = Uncertainty {
        horizontal_m: 0.16,
        vertical_m: 0.0,
    };
    assert!(
        guaranteed_footprint(&cam, &p, &big, &tol)
            .unwrap()
            .is_empty()
    );
    let under = Uncertainty {
        horizontal_m: 0.0,
        vertical_m: 0.5,
    };
    assert!(
        guaranteed_footprint(&cam, &p, &under, &tol)
            .unwrap()
            .is_empty()
    );
    let fine = Uncertainty {
        horizontal_m: 0.05,
        vertical_m: 0.05,
    };
    let g = guaranteed_footprint(&cam, &p, &fine, &tol).unwrap();
    assert!(!g.is_empty() && g.contains(p.q));
    // Its area: the smaller extreme footprint, z − r^z = 0.45, shrunk by 0.05 (a circle).
    let r = 0.45 * 0.3_f64.tan() - 0.05;
    let area = g.polygon.area();
    assert!((area - std::f64::consts::PI * r * r).abs() < 1e-4 * area);
}
