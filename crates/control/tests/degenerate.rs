//! Gradients in degenerate configurations (issue 5): coincident cameras, footprints outside the
//! region or covering all of it, tangent uncertainty disks, a 1 mm sliver, lengths from 1e-3 to
//! 1e4 metres. Each asserts the value the mathematics gives (zero by symmetry, the area term
//! alone, a closed-form boundary term, the scaling law), not only finiteness.

use gvcover_control::{disk_gradient, ptz_gradient};
use gvcover_geometry::{Density, Region, Tolerance};
use gvcover_partition::{DiskPartitionKind, PtzAgent, evaluate_ptz};
use gvcover_sensing::{PtzCamera, PtzLimits, quality_gradient};

use crate::common::{c, disk, paper_camera, ptz, square};

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Region {
    Region::new(vec![c(x0, y0), c(x1, y0), c(x1, y1), c(x0, y1)], vec![]).unwrap()
}

fn default_tol(region: &Region) -> Tolerance {
    Tolerance::for_extent(region.extent())
}

#[test]
fn coincident_cameras_have_finite_gradients_and_nested_footprints_no_horizontal_one() {
    let region = square(4.0);
    let tol = default_tol(&region);
    let cam = paper_camera();
    // Identical and coincident: finite (the exact value is open: see below).
    let a = ptz(2.0, 2.0, 1.0, 0.0, 0.0, 20.0);
    let g = ptz_gradient(&region, &Density::Uniform, &cam, &[a, a], &tol).unwrap();
    assert!(g.iter().all(|v| v.is_finite()), "{g:?}");
    // Coincident with different zooms: the better (narrower) footprint lies inside the other.
    // Translating either changes nothing (the inner one stays inside, the outer one inside Ω), so
    // ∂H/∂x = ∂H/∂y = 0 for both, and the pan of a nadir camera does nothing either.
    let b = ptz(2.0, 2.0, 1.0, 0.0, 0.0, 30.0);
    let g = ptz_gradient(&region, &Density::Uniform, &cam, &[a, b], &tol).unwrap();
    for v in &g {
        let scale = v.z.abs().max(v.zoom.abs());
        assert!(scale > 0.0);
        assert!(
            v.x.abs() <= 1e-9 * scale && v.y.abs() <= 1e-9 * scale,
            "{v:?}"
        );
        assert!(v.pan.abs() <= 1e-9 * scale, "{v:?}");
    }
}

#[test]
fn camera_whose_footprint_misses_the_region_has_zero_gradient() {
    let region = square(4.0);
    let agents = [
        ptz(2.0, 2.0, 1.0, 0.0, 0.0, 20.0),
        ptz(50.0, -30.0, 1.0, 30.0, 10.0, 25.0),
    ];
    let g = ptz_gradient(
        &region,
        &Density::Uniform,
        &paper_camera(),
        &agents,
        &default_tol(&region),
    )
    .unwrap();
    // No boundary inside Ω and an empty cell: every component is exactly zero.
    assert_eq!(g[1].to_array(), [0.0; 6], "{:?}", g[1]);
    assert!(g[0].z.abs() > 0.0);
}

#[test]
fn camera_covering_the_whole_region_has_the_area_term_only() {
    // A 1 m square under a nadir camera at 2.2 m with δ = 35° (guaranteed radius about 1.45 m):
    // ∂C^gs misses Ω, so x, y, pan and the boundary parts of z, tilt, zoom vanish, and
    // ∂H/∂ξ = ∂f/∂ξ · |Ω| for ξ = z, h, δ.
    let region = square(1.0);
    let cam = paper_camera();
    let a = ptz(0.5, 0.5, 2.2, 0.0, 0.0, 35.0);
    let e = evaluate_ptz(
        &region,
        &Density::Uniform,
        &cam,
        &[a],
        &default_tol(&region),
    )
    .unwrap();
    assert!((e.coverage - 1.0).abs() < 1e-12);
    let g = ptz_gradient(
        &region,
        &Density::Uniform,
        &cam,
        &[a],
        &default_tol(&region),
    )
    .unwrap()[0];
    let df = quality_gradient(&cam.limits, &a.pose, &a.uncertainty).unwrap();
    assert_eq!((g.x, g.y, g.pan), (0.0, 0.0, 0.0), "{g:?}");
    assert!(
        (g.z - df.dz).abs() <= 1e-12 * df.dz.abs(),
        "{} vs {}",
        g.z,
        df.dz
    );
    assert!(
        (g.zoom - df.dfov).abs() <= 1e-12 * df.dfov.abs(),
        "{} vs {}",
        g.zoom,
        df.dfov
    );
    assert!(g.tilt.abs() <= 1e-12, "{}", g.tilt);
}

#[test]
fn tangent_uncertainty_disks_give_zero_gradients() {
    // Exactly r_i + r_j apart: both GV cells are empty, so nothing moves H.
    let region = square(4.0);
    let agents = [disk(1.5, 2.0, 0.8, 0.25), disk(2.0, 2.0, 0.8, 0.25)];
    let g = disk_gradient(
        &region,
        &Density::Uniform,
        &agents,
        DiskPartitionKind::Gv,
        &default_tol(&region),
    )
    .unwrap();
    for v in &g {
        assert_eq!((v.x, v.y), (0.0, 0.0), "{g:?}");
    }
}

#[test]
fn disk_at_the_end_of_a_sliver_has_the_closed_form_gradient() {
    // A 10 m × 1 mm strip; a lone disk of radius 1 centred at x = 9.5 covers x ∈ [8.5, 10]:
    // H = ∫_0^w (10 − x0 + sqrt(1 − (y − y0)²)) dy, so ∂H/∂x0 = −w and ∂H/∂y0 ≈ 0.
    let w = 1e-3;
    let region = rect(0.0, 0.0, 10.0, w);
    let g = disk_gradient(
        &region,
        &Density::Uniform,
        &[disk(9.5, w / 2.0, 1.0, 0.0)],
        DiskPartitionKind::Gv,
        &default_tol(&region),
    )
    .unwrap()[0];
    assert!((g.x + w).abs() <= 1e-6 * w, "{} vs {}", g.x, -w);
    // By symmetry about the strip's midline: exactly cancelling contributions, up to rounding.
    assert!(g.y.abs() <= 1e-9 * w, "{}", g.y);
}

#[test]
fn gradients_scale_as_length_from_millimetres_to_kilometres() {
    // H is an area (scales as s²): ∂H/∂(position) scales as s, ∂H/∂(angle) as s², and ∂H/∂z as s
    // when the altitude limits scale too. Relative tolerance 1e-6 (rounding and flattening, which
    // scale exactly with the tolerance).
    let unit_disks = [
        disk(1.0, 1.0, 0.8, 0.1),
        disk(2.2, 1.5, 0.6, 0.05),
        disk(3.5, 3.0, 0.9, 0.2),
    ];
    let unit_ptz = [
        ptz(1.0, 1.0, 1.0, 20.0, 10.0, 25.0),
        ptz(1.4, 1.3, 0.8, -40.0, 15.0, 20.0),
        ptz(3.0, 3.2, 1.5, 90.0, 5.0, 30.0),
    ];
    let disk_g = |s: f64| {
        let region = square(4.0 * s);
        let agents: Vec<_> = unit_disks
            .iter()
            .map(|d| disk(d.q.x * s, d.q.y * s, d.radius_m * s, d.uncertainty_m * s))
            .collect();
        disk_gradient(
            &region,
            &Density::Uniform,
            &agents,
            DiskPartitionKind::Gv,
            &default_tol(&region),
        )
        .unwrap()
    };
    let ptz_g = |s: f64| {
        let region = square(4.0 * s);
        let base = paper_camera();
        let cam = PtzCamera {
            limits: PtzLimits {
                z_min_m: base.limits.z_min_m * s,
                z_max_m: base.limits.z_max_m * s,
                ..base.limits
            },
            ..base
        };
        let agents: Vec<PtzAgent> = unit_ptz
            .iter()
            .map(|a| {
                let mut b = *a;
                b.pose.q = c(a.pose.q.x * s, a.pose.q.y * s);
                b.pose.z_m *= s;
                b.uncertainty.horizontal_m *= s;
                b.uncertainty.vertical_m *= s;
                b
            })
            .collect();
        ptz_gradient(
            &region,
            &Density::Uniform,
            &cam,
            &agents,
            &default_tol(&region),
        )
        .unwrap()
    };
    let d1 = disk_g(1.0);
    let p1 = ptz_g(1.0);
    assert!(d1.iter().any(|v| v.x.abs() > 1e-3));
    let close = |got: f64, want: f64, scale: f64| (got - want).abs() <= 1e-6 * scale;
    for s in [1e-3, 1e3] {
        for (v, u) in disk_g(s).iter().zip(&d1) {
            let scale = u.x.abs().max(u.y.abs()) * s;
            assert!(
                close(v.x, u.x * s, scale) && close(v.y, u.y * s, scale),
                "× {s}: {v:?} vs {u:?}"
            );
        }
        for (v, u) in ptz_g(s).iter().zip(&p1) {
            let (v, u) = (v.to_array(), u.to_array());
            let power = [1, 1, 1, 2, 2, 2];
            let scale = (0..6)
                .map(|k| u[k].abs() * s.powi(power[k]))
                .fold(0.0, f64::max);
            for k in 0..6 {
                let want = u[k] * s.powi(power[k]);
                assert!(
                    close(v[k], want, scale),
                    "× {s}, component {k}: {} vs {want}",
                    v[k]
                );
            }
        }
    }
}
