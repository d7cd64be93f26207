//! Random states through the partition and the gradient (issue 5): PTZ poses anywhere within the
//! camera limits with any uncertainty (empty guaranteed footprints included), disk swarms with
//! repeated positions, over random convex, star-shaped and holed regions with uniform or Gaussian
//! density. Nothing may panic or error; every figure is finite, `H ≥ 0`, coverage and quality
//! ratio lie in `[0, 1]` (to the boolean operations' snapping, `1e-6`), and there is one gradient
//! per agent.

use gvcover_control::{disk_gradient, ptz_gradient};
use gvcover_geometry::{Coord, Density, Gaussian, Region, Tolerance};
use gvcover_partition::{DiskPartitionKind, Evaluation, PtzAgent, evaluate_disk, evaluate_ptz};
use gvcover_sensing::{DiskAgent, ErosionMode, FootprintModel, PtzPose, Uncertainty};
use proptest::prelude::*;

use crate::common::{c, camera};

/// Convex polygons, star-shaped (generally non-convex) ones, and squares with a square hole,
/// in `[0, 10]²`.
fn region() -> impl Strategy<Value = Region> {
    (
        0..3u8,
        proptest::collection::vec((0.0..1.0f64, 0.2..1.0f64), 3..10),
        (3.0..6.0f64, 3.0..6.0f64, 0.3..2.5f64),
    )
        .prop_map(|(kind, spokes, (hx, hy, hs))| {
            if kind == 2 {
                let ring = |x0: f64, y0: f64, s: f64| {
                    vec![c(x0, y0), c(x0 + s, y0), c(x0 + s, y0 + s), c(x0, y0 + s)]
                };
                return Region::new(ring(0.0, 0.0, 10.0), vec![ring(hx, hy, hs)]).unwrap();
            }
            let n = spokes.len();
            let pts: Vec<Coord<f64>> = spokes
                .iter()
                .enumerate()
                .map(|(k, &(jitter, r))| {
                    let angle = std::f64::consts::TAU * (k as f64 + 0.8 * jitter) / n as f64;
                    let radius = if kind == 0 { 5.0 } else { 5.0 * r };
                    c(5.0 + radius * angle.cos(), 5.0 + radius * angle.sin())
                })
                .collect();
            Region::new(pts, vec![]).unwrap()
        })
}

fn density() -> impl Strategy<Value = Density> {
    prop_oneof![
        Just(Density::Uniform),
        (
            -2.0..12.0f64,
            -2.0..12.0f64,
            0.05..10.0f64,
            -0.9..0.9f64,
            0.05..10.0f64
        )
            .prop_map(|(mx, my, a, rho, b)| {
                let off = rho * (a * b).sqrt();
                Density::Gaussian(Gaussian::new(c(mx, my), [[a, off], [off, b]]).unwrap())
            }),
    ]
}

/// Poses anywhere within the Section 5.2 limits (the limits included), ground positions up to
/// 2 m outside the region's box, uncertainties up to well beyond the footprints' size.
fn ptz_swarm() -> impl Strategy<Value = Vec<PtzAgent>> {
    let l = camera(FootprintModel::Paper, ErosionMode::Paper).limits;
    proptest::collection::vec(
        (
            (-2.0..12.0f64, -2.0..12.0f64),
            l.z_min_m..=l.z_max_m,
            -7.0..7.0f64,
            -l.tilt_max_rad..=l.tilt_max_rad,
            l.half_fov_min_rad..=l.half_fov_max_rad,
            0.0..0.6f64,
            0.0..0.4f64,
        ),
        1..7,
    )
    .prop_map(|v| {
        v.into_iter()
            .map(|((x, y), z, pan, tilt, fov, rq, rz)| PtzAgent {
                pose: PtzPose {
                    q: c(x, y),
                    z_m: z,
                    pan_rad: pan,
                    tilt_rad: tilt,
                    half_fov_rad: fov,
                },
                uncertainty: Uncertainty {
                    horizontal_m: rq,
                    vertical_m: rz,
                },
            })
            .collect()
    })
}

/// Disk swarms whose positions repeat (a pool of four points) or are anywhere near the region.
fn disk_swarm() -> impl Strategy<Value = Vec<DiskAgent>> {
    (
        proptest::collection::vec((-2.0..12.0f64, -2.0..12.0f64), 4),
        proptest::collection::vec(
            (
                0..8usize,
                (-2.0..12.0f64, -2.0..12.0f64),
                0.0..4.0f64,
                0.0..1.0f64,
            ),
            1..9,
        ),
    )
        .prop_map(|(pool, v)| {
            v.into_iter()
                .map(|(k, (x, y), rs, ru)| DiskAgent {
                    q: if k < 4 {
                        c(pool[k].0, pool[k].1)
                    } else {
                        c(x, y)
                    },
                    radius_m: rs,
                    uncertainty_m: ru,
                })
                .collect()
        })
}

fn check(e: &Evaluation, n: usize) -> Result<(), TestCaseError> {
    let slack = 1e-6;
    prop_assert_eq!(e.agents.len(), n);
    prop_assert!(e.h.is_finite() && e.h >= 0.0, "H = {}", e.h);
    prop_assert!(
        (0.0..=1.0 + slack).contains(&e.coverage),
        "coverage {}",
        e.coverage
    );
    prop_assert!(
        (0.0..=1.0 + slack).contains(&e.quality_ratio),
        "quality ratio {}",
        e.quality_ratio
    );
    prop_assert!(e.neutral_measure.is_finite() && e.neutral_measure >= 0.0);
    prop_assert!(e.region_measure.is_finite() && e.region_measure > 0.0);
    for a in &e.agents {
        prop_assert!(a.cell_measure.is_finite() && a.cell_measure >= 0.0);
        prop_assert!(a.covered_measure.is_finite() && a.covered_measure >= 0.0);
    }
    Ok(())
}

proptest! {
    // 32 cases each keep the pair under a second in the test profile.
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn random_ptz_states_give_finite_evaluations_and_gradients(
        region in region(),
        density in density(),
        agents in ptz_swarm(),
        exact_fp in any::<bool>(),
        exact_er in any::<bool>(),
    ) {
        let cam = camera(
            if exact_fp { FootprintModel::Exact } else { FootprintModel::Paper },
            if exact_er { ErosionMode::Exact } else { ErosionMode::Paper },
        );
        let tol = Tolerance::for_extent(region.extent());
        let e = evaluate_ptz(&region, &density, &cam, &agents, &tol).unwrap();
        check(&e, agents.len())?;
        let g = ptz_gradient(&region, &density, &cam, &agents, &tol).unwrap();
        prop_assert_eq!(g.len(), agents.len());
        prop_assert!(g.iter().all(|v| v.is_finite()), "{:?}", g);
    }

    #[test]
    fn random_disk_states_give_finite_evaluations_and_gradients(
        region in region(),
        density in density(),
        agents in disk_swarm(),
        voronoi in any::<bool>(),
    ) {
        let kind = if voronoi { DiskPartitionKind::Voronoi } else { DiskPartitionKind::Gv };
        let tol = Tolerance::for_extent(region.extent());
        let e = evaluate_disk(&region, &density, &agents, kind, &tol).unwrap();
        check(&e, agents.len())?;
        let g = disk_gradient(&region, &density, &agents, kind, &tol).unwrap();
        prop_assert_eq!(g.len(), agents.len());
        prop_assert!(g.iter().all(|v| v.x.is_finite() && v.y.is_finite()), "{:?}", g);
    }
}
