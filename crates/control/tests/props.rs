//! Property tests on random small swarms: gradients are finite, never panic, and match finite
//! differences where the configuration is generic.

use gvcover_control::{disk_gradient, ptz_gradient};
use gvcover_geometry::{Density, Tolerance};
use gvcover_partition::{DiskPartitionKind, PtzAgent};
use gvcover_sensing::{DiskAgent, ErosionMode, FootprintModel, PtzPose, Uncertainty};
use proptest::prelude::*;

use crate::common::{c, camera, disk_fd, ptz_fd, square};

fn ptz_swarm() -> impl Strategy<Value = Vec<PtzAgent>> {
    proptest::collection::vec(
        (
            0.5..3.5f64,
            0.5..3.5f64,
            0.45..1.6f64,
            -3.1..3.1f64,
            -0.5..0.5f64,
            0.27..0.6f64,
            0.0..0.08f64,
            0.0..0.1f64,
        ),
        1..4,
    )
    .prop_map(|v| {
        v.into_iter()
            .map(|(x, y, z, pan, tilt, fov, rq, rz)| PtzAgent {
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

fn disk_swarm() -> impl Strategy<Value = Vec<DiskAgent>> {
    proptest::collection::vec((0.0..3.0f64, 0.0..3.0f64, 0.2..0.8f64, 0.0..0.15f64), 1..5).prop_map(
        |v| {
            v.into_iter()
                .map(|(x, y, rs, ru)| crate::common::disk(x, y, rs, ru))
                .collect()
        },
    )
}

/// Finite-difference step. `H` is only piecewise smooth as evaluated: its flattened polygons gain or
/// lose a vertex between nearby states, a jump of up to `chord_m ·` (piece length) in `H`. Along
/// nearly straight GV boundaries the pieces are long, and at the default tolerance such a jump
/// (2.4e-5 seen while writing this test) spoils a difference quotient by 1 %; the tolerances below
/// are refined until the jumps are a thousand times smaller (they scale as `chord_m^1.5`).
const STEP: f64 = 1e-3;

/// The evaluation tolerance of the PTZ property (curved pieces are short: jumps are small).
fn ptz_tol(region: &gvcover_geometry::Region) -> Tolerance {
    Tolerance::for_extent(region.extent()).refined(1e-1)
}

/// The evaluation tolerance of the disk property (see [`STEP`]).
fn disk_tol(region: &gvcover_geometry::Region) -> Tolerance {
    Tolerance::for_extent(region.extent()).refined(1e-2)
}

/// `|g − fd|` within `1e-2 · |fd|` plus `1e-3` of the agent's largest finite difference: loose,
/// because random configurations can come close to tangencies (where `H` is not smooth at the
/// scale of the finite-difference step).
fn close(g: f64, fd: f64, scale: f64) -> bool {
    (g - fd).abs() <= 1e-2 * fd.abs() + 1e-3 * scale + 1e-9
}

proptest! {
    // 600 cases of each were run while writing these, without failure (a handful are skipped as
    // not smooth); a few per run keep the suite fast.
    #![proptest_config(ProptestConfig::with_cases(16))]

    #[test]
    fn ptz_gradients_are_finite_and_match_finite_differences(
        agents in ptz_swarm(),
        exact_fp in any::<bool>(),
        exact_er in any::<bool>(),
    ) {
        let region = square(4.0);
        let tol = ptz_tol(&region);
        let cam = camera(
            if exact_fp { FootprintModel::Exact } else { FootprintModel::Paper },
            if exact_er { ErosionMode::Exact } else { ErosionMode::Paper },
        );
        let g = ptz_gradient(&region, &Density::Uniform, &cam, &agents, &tol).unwrap();
        prop_assert_eq!(g.len(), agents.len());
        prop_assert!(g.iter().all(|v| v.is_finite()), "{:?}", g);
        // Agent 0, position and altitude: the components most exposed to overlaps and ∂Ω.
        let g0 = g[0].to_array();
        let fd: Vec<f64> = [0, 1, 2].iter().map(|&k| ptz_fd(&region, &Density::Uniform, &cam, &agents, 0, k, STEP, &tol)).collect();
        let scale = fd.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        // A configuration that is not smooth at the scale of the step (a near-tangency with ∂Ω or
        // another footprint, a tie threshold) shows as steps disagreeing: only finiteness is
        // checked there. Twice and half the step: a kink inside both the step and its double can
        // leave those two in agreement.
        let smooth = [0, 1, 2].iter().all(|&k| {
            [2.0 * STEP, 0.5 * STEP].iter().all(|&e| {
                close(fd[k], ptz_fd(&region, &Density::Uniform, &cam, &agents, 0, k, e, &tol), scale)
            })
        });
        if !smooth {
            return Ok(());
        }
        for k in 0..3 {
            prop_assert!(close(g0[k], fd[k], scale), "component {}: {} vs {}", k, g0[k], fd[k]);
        }
    }

    #[test]
    fn disk_gradients_are_finite_and_match_finite_differences(agents in disk_swarm(), voronoi in any::<bool>()) {
        let region = square(3.0);
        let tol = disk_tol(&region);
        let kind = if voronoi { DiskPartitionKind::Voronoi } else { DiskPartitionKind::Gv };
        let g = disk_gradient(&region, &Density::Uniform, &agents, kind, &tol).unwrap();
        prop_assert!(g.iter().all(|v| v.x.is_finite() && v.y.is_finite()), "{:?}", g);
        let fd = disk_fd(&region, &Density::Uniform, &agents, kind, 0, STEP, &tol);
        let scale = fd.x.abs().max(fd.y.abs());
        // See the PTZ property: skip configurations that are not smooth at the step's scale (one
        // seen: a corner of Ω 0.7 mm inside the guaranteed disk, where the differences over 1 and
        // 2 mm agree with each other and differ from the gradient by 12 %, and those over 0.5 mm
        // and less approach it).
        for e in [2.0 * STEP, 0.5 * STEP] {
            let other = disk_fd(&region, &Density::Uniform, &agents, kind, 0, e, &tol);
            if !(close(fd.x, other.x, scale) && close(fd.y, other.y, scale)) {
                return Ok(());
            }
        }
        prop_assert!(close(g[0].x, fd.x, scale) && close(g[0].y, fd.y, scale), "{:?} vs {:?}", g[0], fd);
    }

    #[test]
    fn degenerate_swarms_give_finite_gradients(
        xs in proptest::collection::vec((-2.0..6.0f64, -2.0..6.0f64), 1..5),
        same in any::<bool>(),
    ) {
        // Agents anywhere, possibly all at one point, with empty guaranteed footprints allowed
        // (z − r^z tiny, r^q larger than the footprint).
        let region = square(4.0);
        let tol = Tolerance::for_extent(region.extent());
        let pts: Vec<_> = xs.iter().map(|&(x, y)| if same { c(1.0, 1.0) } else { c(x, y) }).collect();
        let ptz: Vec<PtzAgent> = pts.iter().enumerate().map(|(k, &q)| PtzAgent {
            pose: PtzPose { q, z_m: 0.3 + 0.2 * k as f64, pan_rad: 0.0, tilt_rad: 0.0, half_fov_rad: 0.3 },
            uncertainty: Uncertainty { horizontal_m: 0.1 * k as f64, vertical_m: 0.25 },
        }).collect();
        let g = ptz_gradient(&region, &Density::Uniform, &camera(FootprintModel::Paper, ErosionMode::Exact), &ptz, &tol).unwrap();
        prop_assert!(g.iter().all(|v| v.is_finite()));
        let disks: Vec<DiskAgent> = pts.iter().enumerate().map(|(k, &q)| crate::common::disk(q.x, q.y, 0.4, 0.1 * (k % 2) as f64)).collect();
        for kind in [DiskPartitionKind::Gv, DiskPartitionKind::Voronoi] {
            let g = disk_gradient(&region, &Density::Uniform, &disks, kind, &tol).unwrap();
            prop_assert!(g.iter().all(|v| v.x.is_finite() && v.y.is_finite()));
        }
    }
}
