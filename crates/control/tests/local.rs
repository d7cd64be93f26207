//! Limited communication: the local views against the full-information law.

use gvcover_control::local::{local_views, neighbours, safe_range_m};
use gvcover_control::{ControlLaw, GradientLaw, Swarm, Velocities};
use gvcover_geometry::{Density, Tolerance};
use gvcover_partition::DiskPartitionKind;
use proptest::prelude::*;

use crate::common::{disk, square};

fn disk_directions(v: &Velocities) -> Vec<[f64; 2]> {
    match v {
        Velocities::Disk(v) => v.iter().map(|c| [c.x, c.y]).collect(),
        Velocities::Ptz(_) => panic!("a disk swarm"),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// With the safe range every agent's direction from its own neighbourhood is its
    /// full-information gradient, for GV, Voronoi and AWGV cells and unequal radii, though far
    /// agents drop out of the views; with a range of zero an agent alone moves only to keep its
    /// disk in the region.
    #[test]
    fn the_safe_range_gives_the_full_information_gradient(
        points in proptest::collection::vec(
            (0.0..10.0f64, 0.0..10.0f64, 0.4..0.9f64, 0.0..0.15f64),
            3..14,
        ),
        kind in 0usize..3,
    ) {
        let kind = [DiskPartitionKind::Gv, DiskPartitionKind::Voronoi, DiskPartitionKind::Awgv][kind];
        let region = square(10.0);
        let tol = Tolerance::for_region(&region);
        let swarm = Swarm::disk(kind, points.iter().map(|&(x, y, rs, ru)| disk(x, y, rs, ru)).collect());
        let law = GradientLaw;
        let full = disk_directions(&law.velocities(&region, &Density::Uniform, &swarm, &tol).unwrap());
        let safe = safe_range_m(&swarm).unwrap();
        let views = local_views(&law, &region, &Density::Uniform, &swarm, safe, &tol).unwrap();
        let local = disk_directions(&views.velocities);
        let scale = full.iter().flatten().fold(1.0f64, |m, g| m.max(g.abs()));
        for (i, (f, l)) in full.iter().zip(&local).enumerate() {
            for k in 0..2 {
                prop_assert!(
                    (f[k] - l[k]).abs() <= 1e-6 * scale,
                    "agent {i}: full {f:?}, local {l:?} (range {safe} m, {} neighbours)",
                    neighbours(&swarm, i, safe).len()
                );
            }
        }
        // H_local is H to the flattening of the guaranteed disks.
        let h = gvcover_control::evaluate_swarm(&region, &Density::Uniform, &swarm, &tol).unwrap().h;
        prop_assert!((views.h_local - h).abs() <= 1e-3 * h.max(1.0), "{} vs {h}", views.h_local);
        // Alone, every agent sees the whole region: its H_i is its whole guaranteed disk in Ω.
        let alone = local_views(&law, &region, &Density::Uniform, &swarm, 0.0, &tol).unwrap();
        prop_assert_eq!(alone.fewest_neighbours, 1);
        prop_assert!(alone.h_local >= h - 1e-3 * h.max(1.0));
    }
}
