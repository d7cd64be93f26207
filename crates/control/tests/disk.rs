//! Disk-sensor gradients against central finite differences of `H` from `evaluate_disk`, and the
//! centroidal direction against a brute-force centroid.

use gvcover_control::{centroid_direction, disk_gradient};
use gvcover_geometry::{Density, Gaussian, Region, Tolerance};
use gvcover_partition::DiskPartitionKind;
use gvcover_sensing::DiskAgent;

use crate::common::{c, concave, disk, disk_fd, fine, square};

/// Finite-difference step, metres (see the PTZ tests for the choice).
const STEP: f64 = 1e-3;
/// `|g − fd| ≤ REL · max(|fd|, FLOOR · max_i ‖fd_i‖∞)` per component.
pub(crate) const REL: f64 = 1e-4;
/// See [`REL`].
const FLOOR: f64 = 1e-2;

pub(crate) fn check(
    region: &Region,
    density: &Density,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
    rel: f64,
) {
    check_step(region, density, agents, kind, tol, rel, STEP);
}

/// [`check`] with the finite-difference step given.
fn check_step(
    region: &Region,
    density: &Density,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
    rel: f64,
    step: f64,
) {
    let start = std::time::Instant::now();
    let g = disk_gradient(region, density, agents, kind, tol).unwrap();
    let fd: Vec<_> = (0..agents.len())
        .map(|i| disk_fd(region, density, agents, kind, i, step, tol))
        .collect();
    let scale = fd
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.x.abs()).max(v.y.abs()));
    assert!(scale > 1e-3, "nothing to compare: {fd:?}");
    let mut worst = 0.0_f64;
    for i in 0..agents.len() {
        for (name, gv, fv) in [("x", g[i].x, fd[i].x), ("y", g[i].y, fd[i].y)] {
            let err = (gv - fv).abs() / fv.abs().max(FLOOR * scale);
            eprintln!(
                "{kind:?} agent {i} {name}: gradient {gv:+.9e} fd {fv:+.9e} scaled error {err:.2e}"
            );
            worst = worst.max(err);
            assert!(
                err <= rel,
                "{kind:?} agent {i} {name}: gradient {gv} vs finite difference {fv} ({err:.3e})"
            );
        }
    }
    eprintln!(
        "worst scaled error {worst:.2e} ({:.2} s)",
        start.elapsed().as_secs_f64()
    );
}

/// Three agents with unequal uncertainties whose GV boundaries cross each other's guaranteed
/// disks, and a fourth near the region's corner.
fn agents() -> Vec<DiskAgent> {
    vec![
        disk(1.0, 1.0, 0.6, 0.1),
        disk(1.8, 1.2, 0.5, 0.05),
        disk(1.3, 1.9, 0.7, 0.15),
        disk(0.2, 2.7, 0.45, 0.08),
    ]
}

#[test]
fn gv_gradient_with_unequal_radii() {
    let region = square(3.0);
    check(
        &region,
        &Density::Uniform,
        &agents(),
        DiskPartitionKind::Gv,
        &fine(&region),
        REL,
    );
}

#[test]
fn voronoi_gradient() {
    let region = square(3.0);
    check(
        &region,
        &Density::Uniform,
        &agents(),
        DiskPartitionKind::Voronoi,
        &fine(&region),
        REL,
    );
}

/// Voronoi cells of the scale benchmark's swarm (300 agents at one per square metre, SplitMix64
/// seed 42, x then y), uniform density, at the agents whose gradients a rounding-dependent branch
/// test on bisector crossings once got wrong by up to 4 % (133, 295, 125 and 174), and at two
/// others. Gradient and finite differences over 0.2 mm are both taken with the flattening a
/// hundred times finer than the default (over so many cells the flattening's own error in `H`
/// moves a difference by up to 2e-4 relative at the default).
///
/// Agent 58 is left out: it lies within about 3e-5 m of a kink of `H`, so that differences only
/// settle at steps of 1e-5 m; there the gradient agrees with them (0.61347 against 0.61348 in x).
/// At the default tolerance and at a tenth of it, its gradient and `H` follow flattened cells
/// whose slope differs from the exact one by 0.7 %.
#[test]
fn voronoi_gradient_of_the_benchmark_swarm_matches_finite_differences() {
    let n = 300;
    let side = (n as f64).sqrt();
    let mut state: u64 = 42;
    let mut next = || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let agents: Vec<DiskAgent> = (0..n)
        .map(|_| {
            let (x, y) = (side * next(), side * next());
            disk(x, y, 0.5, 0.05)
        })
        .collect();
    let region = square(side);
    let finer = Tolerance::for_extent(region.extent()).refined(0.01);
    let (density, kind) = (Density::Uniform, DiskPartitionKind::Voronoi);
    let g = disk_gradient(&region, &density, &agents, kind, &finer).unwrap();
    for i in [133, 295, 125, 174, 0, 1, 2] {
        let fd = disk_fd(&region, &density, &agents, kind, i, 0.2 * STEP, &finer);
        for (name, gv, fv) in [("x", g[i].x, fd.x), ("y", g[i].y, fd.y)] {
            let err = (gv - fv).abs() / fv.abs().max(FLOOR);
            eprintln!("agent {i} {name}: gradient {gv:+.9e} fd {fv:+.9e} scaled error {err:.2e}");
            assert!(
                err <= REL,
                "agent {i} {name}: gradient {gv} vs finite difference {fv} ({err:.3e})"
            );
        }
    }
}

/// Agents around the concave region's notch corner (2.5, 1.5), whose disks cross its edges.
fn notch_agents() -> Vec<DiskAgent> {
    vec![
        disk(2.3, 1.2, 0.6, 0.1),
        disk(3.0, 1.0, 0.5, 0.05),
        disk(2.0, 1.9, 0.55, 0.12),
    ]
}

#[test]
fn gv_gradient_in_the_concave_region_with_a_gaussian() {
    // Agents around the notch corner (2.5, 1.5); the disks cross the notch's edges.
    let region = concave();
    let agents = notch_agents();
    let g = Gaussian::new(c(2.6, 1.6), [[1.5, 0.2], [0.2, 1.0]]).unwrap();
    // With the flattening of `fine` the difference quotient of `H` at this state is off by
    // 4.6e-4 (scaled) for agent 2's x component, its hyperbolic arcs' flattening jumping within
    // the step (at 3 mm and 0.1 mm it is within 3e-5 and 1e-4 of the gradient, which the
    // covered cells built from the disks left unchanged to 1e-16); ten times finer it settles.
    check(
        &region,
        &Density::Gaussian(g),
        &agents,
        DiskPartitionKind::Gv,
        &fine(&region).refined(0.1),
        REL,
    );
    check(
        &region,
        &Density::Uniform,
        &agents,
        DiskPartitionKind::Voronoi,
        &fine(&region),
        REL,
    );
}

#[test]
fn overlapping_uncertainty_gives_a_finite_gradient() {
    // Agents 0 and 1 have overlapping uncertainty disks: both GV cells are empty, so their own
    // terms vanish, and the third agent's gradient is its plain disk term.
    let region = square(3.0);
    let agents = vec![
        disk(1.0, 1.0, 0.5, 0.1),
        disk(1.15, 1.0, 0.5, 0.1),
        disk(2.2, 2.2, 0.4, 0.05),
    ];
    let tol = Tolerance::for_extent(region.extent());
    let g = disk_gradient(
        &region,
        &Density::Uniform,
        &agents,
        DiskPartitionKind::Gv,
        &tol,
    )
    .unwrap();
    assert_eq!((g[0].x, g[0].y, g[1].x, g[1].y), (0.0, 0.0, 0.0, 0.0));
    assert!(g[2].x.abs() < 1e-9 && g[2].y.abs() < 1e-9, "{:?}", g[2]);
    // Coincident agents without uncertainty (Voronoi): finite.
    let same = vec![disk(1.0, 1.0, 0.5, 0.0), disk(1.0, 1.0, 0.5, 0.0)];
    let g = disk_gradient(
        &region,
        &Density::Uniform,
        &same,
        DiskPartitionKind::Voronoi,
        &tol,
    )
    .unwrap();
    assert!(
        g.iter().all(|v| v.x.is_finite() && v.y.is_finite()),
        "{g:?}"
    );
}

#[test]
fn centroid_direction_matches_brute_force() {
    let region = concave();
    let agents = vec![
        disk(1.0, 1.0, 0.6, 0.1),
        disk(3.5, 1.0, 0.5, 0.05),
        disk(1.5, 3.0, 0.7, 0.15),
    ];
    let tol = Tolerance::for_extent(region.extent());
    let gauss = Density::Gaussian(Gaussian::new(c(2.0, 2.0), [[1.0, 0.3], [0.3, 2.0]]).unwrap());
    for density in [Density::Uniform, gauss, test_raster(5.0), test_mixture()] {
        for kind in [DiskPartitionKind::Gv, DiskPartitionKind::Voronoi] {
            let dir = centroid_direction(&region, &density, &agents, kind, &tol).unwrap();
            let r: Vec<f64> = agents
                .iter()
                .map(|a| {
                    if kind == DiskPartitionKind::Gv {
                        a.uncertainty_m
                    } else {
                        0.0
                    }
                })
                .collect();
            // Midpoint rule on a 1000 × 1000 grid over the region's box (spacing h = 5 mm), with
            // the cells' exact definition (not their polygons): `p ∈ Ω` and
            // `‖p − q_i‖ + r_i ≤ ‖p − q_j‖ − r_j`. Cell edges along grid lines (the notch) bias it
            // by O(h): it converges to the computed centroid as 1/n (1.4e-3 at n = 1000, 4.4e-4
            // at n = 3000 for the worst cell), hence the bound 2e-3.
            let n = 1000;
            let (min, max) = region.bounds();
            let mut m = vec![[0.0; 3]; agents.len()];
            for a in 0..n {
                for b in 0..n {
                    let p = c(
                        min.x + (max.x - min.x) * (a as f64 + 0.5) / n as f64,
                        min.y + (max.y - min.y) * (b as f64 + 0.5) / n as f64,
                    );
                    if !region.contains(p) {
                        continue;
                    }
                    let d: Vec<f64> = agents
                        .iter()
                        .map(|g| (p - g.q).x.hypot((p - g.q).y))
                        .collect();
                    for i in 0..agents.len() {
                        if (0..agents.len()).all(|j| j == i || d[i] + r[i] <= d[j] - r[j]) {
                            let w = density.value(p);
                            m[i][0] += w;
                            m[i][1] += w * p.x;
                            m[i][2] += w * p.y;
                        }
                    }
                }
            }
            for i in 0..agents.len() {
                let want = c(
                    m[i][1] / m[i][0] - agents[i].q.x,
                    m[i][2] / m[i][0] - agents[i].q.y,
                );
                assert!(
                    (dir[i].x - want.x).abs() < 2e-3 && (dir[i].y - want.y).abs() < 2e-3,
                    "{kind:?} agent {i}: {:?} vs brute force {want:?}",
                    dir[i]
                );
            }
        }
    }
    // An empty cell gives a zero direction.
    let overlapping = vec![disk(1.0, 1.0, 0.5, 0.1), disk(1.1, 1.0, 0.5, 0.1)];
    let dir = centroid_direction(
        &region,
        &Density::Uniform,
        &overlapping,
        DiskPartitionKind::Gv,
        &tol,
    )
    .unwrap();
    assert_eq!(
        (dir[0].x, dir[0].y, dir[1].x, dir[1].y),
        (0.0, 0.0, 0.0, 0.0)
    );
}

/// The gradient and centroid laws reuse the cells of the evaluation they are handed: the same
/// velocities as partitioning afresh, for GV and Voronoi cells, in a convex and a concave region.
#[test]
fn the_law_reuses_the_evaluations_cells_with_the_same_result() {
    use gvcover_control::{CentroidLaw, ControlLaw, GradientLaw, Swarm, Velocities};
    let laws: [&dyn ControlLaw; 2] = [&GradientLaw, &CentroidLaw];
    for region in [square(3.0), concave()] {
        let tol = Tolerance::for_extent(region.extent());
        for kind in [DiskPartitionKind::Gv, DiskPartitionKind::Voronoi] {
            let swarm = Swarm::Disk {
                partition: kind,
                agents: agents(),
            };
            let evaluation =
                gvcover_control::evaluate_swarm(&region, &Density::Uniform, &swarm, &tol).unwrap();
            assert_eq!(evaluation.gv_cells.len(), agents().len());
            for law in laws {
                let reused = law
                    .velocities_evaluated(&region, &Density::Uniform, &swarm, &evaluation, &tol)
                    .unwrap();
                let fresh = law
                    .velocities(&region, &Density::Uniform, &swarm, &tol)
                    .unwrap();
                let (Velocities::Disk(a), Velocities::Disk(b)) = (&reused, &fresh) else {
                    panic!("disk velocities expected");
                };
                assert!(a.iter().any(|v| v.x != 0.0 || v.y != 0.0));
                assert_eq!(a, b, "{} {kind:?}", law.name());
            }
        }
    }
}

/// A 3 m × 3 m raster of 0.25 m cells whose values jump from cell to cell (some zero), shifted
/// off the region's corner so that grid lines and region edges differ.
pub(crate) fn test_raster(side: f64) -> Density {
    let cell = 0.25;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let n = (side / cell).ceil() as usize + 2;
    let values = (0..n * n).map(|k| ((k * 7 + 3) % 5) as f64 * 0.5).collect();
    Density::raster(
        gvcover_geometry::Raster::new(c(-0.1, -0.15), [cell, cell], n, n, values).unwrap(),
    )
}

/// A mixture of two Gaussians over the concave region.
pub(crate) fn test_mixture() -> Density {
    let g1 = Gaussian::new(c(2.6, 1.6), [[1.5, 0.2], [0.2, 1.0]]).unwrap();
    let g2 = Gaussian::new(c(1.2, 2.6), [[0.3, 0.0], [0.0, 0.5]]).unwrap();
    Density::mixture(gvcover_geometry::Mixture::new(vec![(0.7, g1), (0.4, g2)]).unwrap())
}

#[test]
fn gv_and_voronoi_gradients_with_a_raster_density_match_finite_differences() {
    // The disks and GV boundaries cross many grid lines where the value jumps: the gradient's
    // boundary integrals must switch there exactly.
    let region = concave();
    let agents = notch_agents();
    // `H` is only piecewise smooth in the agents' positions (its second derivative jumps where
    // a corner of a cell crosses a grid line), so the central difference's error is first order
    // in the step at such states; with the default step (1 mm) and flattening it was 3e-4
    // (scaled) for agent 1's y component, against 2e-6 at 0.1 mm with a flattening ten times
    // finer, where the difference settles on the gradient.
    let density = test_raster(5.0);
    let tol = fine(&region).refined(0.1);
    for kind in [DiskPartitionKind::Gv, DiskPartitionKind::Voronoi] {
        check_step(&region, &density, &agents, kind, &tol, REL, 0.1 * STEP);
    }
}

#[test]
fn gv_gradient_with_a_mixture_density_matches_finite_differences() {
    let region = concave();
    let agents = notch_agents();
    // As for the Gaussian above: at `fine` the difference quotient of `H` is off by 2.1e-4
    // (scaled) for agent 1's y component, the flattening of the arcs jumping within the step
    // (the gradient from the covered cells equals the one from the whole cells bit for bit);
    // ten times finer the quotients at 3, 1 and 0.3 mm agree with it within 1e-5.
    check(
        &region,
        &test_mixture(),
        &agents,
        DiskPartitionKind::Gv,
        &fine(&region).refined(0.1),
        REL,
    );
}
