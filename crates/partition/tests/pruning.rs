//! The pruned, windowed, parallel GV partition against a brute-force one: every cell clipped by
//! every other agent's half-plane, starting from a box around the whole region.

use gvcover_geometry::boolean::multi_area;
use gvcover_geometry::{
    ConvexRegion, CurveId, CurvedPolygon, HyperbolicHalfPlane, Region, Tolerance, clip_convex,
};
use gvcover_partition::{DiskPartitionKind, gv_cells};
use gvcover_sensing::DiskAgent;
use proptest::prelude::*;

use crate::common::{c, concave, square};

/// Agent `i`'s cell by brute force, within `region`.
fn brute_force_cell(region: &Region, agents: &[DiskAgent], i: usize, tol: &Tolerance) -> f64 {
    let (min, max) = region.bounds();
    let pad = region.extent();
    let mut cell =
        CurvedPolygon::rectangle(c(min.x - pad, min.y - pad), c(max.x + pad, max.y + pad));
    for (j, other) in agents.iter().enumerate() {
        if j == i {
            continue;
        }
        let h = HyperbolicHalfPlane::new(
            agents[i].q,
            agents[i].uncertainty_m,
            other.q,
            other.uncertainty_m,
        );
        if h.is_empty() {
            return 0.0;
        }
        cell = clip_convex(&cell, &h, CurveId(j as u32), tol);
    }
    multi_area(&region.intersect_convex(&cell, tol))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn pruned_partition_equals_the_brute_force_one(
        points in proptest::collection::vec((0.0..5.0f64, 0.0..5.0f64, 0.0..0.15f64), 2..40),
        spread in 0.05..1.0f64,
        non_convex in any::<bool>(),
    ) {
        // Clustered (small spread) to dense-everywhere swarms, unequal radii (so that the safe
        // pruning bound, not a Delaunay shortcut, is what is tested).
        let region = if non_convex { concave() } else { square(5.0) };
        let agents: Vec<DiskAgent> = points
            .iter()
            .map(|&(x, y, r)| DiskAgent { q: c(2.5 + (x - 2.5) * spread, 2.5 + (y - 2.5) * spread), radius_m: 0.5, uncertainty_m: r })
            .collect();
        let tol = Tolerance::for_extent(region.extent()).refined(1e-3);
        let cells = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol).unwrap();
        for i in 0..agents.len() {
            let fast = multi_area(&cells.cells[i]);
            let slow = brute_force_cell(&region, &agents, i, &tol);
            // Both are inscribed flattenings to the same (refined) tolerance, through different
            // arc subdivisions, and the non-convex case goes through i_overlay's snapping.
            prop_assert!((fast - slow).abs() <= 1e-7 * region.area(), "agent {i}: pruned {fast}, brute force {slow}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    /// Swarms large enough for the bucket grid of first neighbours (64 agents or more), spread
    /// evenly or partly on a coarse lattice (many equal distances), some agents outside `Ω`, and
    /// with a dense patch that may crowd a bucket (the tree is used then): the same cells.
    #[test]
    fn pruned_partition_with_the_neighbour_grid_equals_the_brute_force_one(
        points in proptest::collection::vec((-0.5..5.5f64, -0.5..5.5f64, 0.0..0.08f64), 64..120),
        lattice in any::<bool>(),
        patch in any::<bool>(),
    ) {
        let region = square(5.0);
        let agents: Vec<DiskAgent> = points
            .iter()
            .enumerate()
            .map(|(i, &(x, y, r))| {
                let (x, y) = if lattice && i % 2 == 0 {
                    ((x * 2.0).round() * 0.5, (y * 2.0).round() * 0.5)
                } else if patch && i % 3 == 0 {
                    (1.0 + 0.05 * x, 1.0 + 0.05 * y)
                } else {
                    (x, y)
                };
                DiskAgent { q: c(x, y), radius_m: 0.5, uncertainty_m: r }
            })
            .collect();
        let tol = Tolerance::for_extent(region.extent()).refined(1e-3);
        let cells = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol).unwrap();
        for i in 0..agents.len() {
            let fast = multi_area(&cells.cells[i]);
            let slow = brute_force_cell(&region, &agents, i, &tol);
            prop_assert!((fast - slow).abs() <= 1e-7 * region.area(), "agent {i}: pruned {fast}, brute force {slow}");
        }
    }
}
