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

/// A disk swarm's directions, as bits.
fn bits(v: &Velocities) -> Vec<[u64; 2]> {
    disk_directions(v)
        .iter()
        .map(|g| [g[0].to_bits(), g[1].to_bits()])
        .collect()
}

/// The state of every agent of a disk swarm, as bits.
fn disk_state_bits(swarm: &Swarm) -> Vec<[u64; 2]> {
    swarm
        .disk_agents()
        .unwrap()
        .iter()
        .map(|a| [a.q.x.to_bits(), a.q.y.to_bits()])
        .collect()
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

    /// GV and Voronoi disks: with a range at least the safe range, every agent's direction from
    /// its own neighbourhood is its full-information gradient bit for bit (its covered cell and
    /// its neighbours' are built from the disks, so the far agents that drop out of the views
    /// change no operation on them), whether the full law partitions again or reuses an
    /// evaluation's cells, and `Σ H_i` is `H` bit for bit. Swarms large enough that the range
    /// prunes, and a whole short run of the stepper ends in the same state bit for bit.
    #[test]
    fn the_safe_range_gives_the_full_information_gradient_bit_for_bit(
        points in proptest::collection::vec(
            (0.0..12.0f64, 0.0..12.0f64, 0.3..0.8f64, 0.0..0.12f64),
            8..40,
        ),
        kind in 0usize..2,
        extra in 0.0..1.0f64,
    ) {
        use gvcover_control::{LocalLaw, Stepper, StepperConfig, evaluate_swarm};
        let kind = [DiskPartitionKind::Gv, DiskPartitionKind::Voronoi][kind];
        let region = square(12.0);
        let tol = Tolerance::for_region(&region);
        let swarm = Swarm::disk(kind, points.iter().map(|&(x, y, rs, ru)| disk(x, y, rs, ru)).collect());
        let law = GradientLaw;
        let full = law.velocities(&region, &Density::Uniform, &swarm, &tol).unwrap();
        let e = evaluate_swarm(&region, &Density::Uniform, &swarm, &tol).unwrap();
        let reused = law.velocities_evaluated(&region, &Density::Uniform, &swarm, &e, &tol).unwrap();
        prop_assert_eq!(bits(&full), bits(&reused));
        let range = safe_range_m(&swarm).unwrap() + extra;
        let views = local_views(&law, &region, &Density::Uniform, &swarm, range, &tol).unwrap();
        prop_assert_eq!(bits(&views.velocities), bits(&full), "range {} m", range);
        prop_assert!(views.fewest_neighbours < swarm.len() || swarm.len() < 12, "the range prunes");
        prop_assert_eq!(views.h_local.to_bits(), e.h.to_bits(), "{} vs {}", views.h_local, e.h);
        let local = LocalLaw::new(Box::new(GradientLaw), range);
        prop_assert_eq!(bits(&local.velocities(&region, &Density::Uniform, &swarm, &tol).unwrap()), bits(&full));
        // A short run: the local law's agents fly where the full-information ones do.
        let run = |law: Box<dyn ControlLaw>| {
            let mut stepper = Stepper::new(
                region.clone(),
                Density::Uniform,
                swarm.clone(),
                law,
                StepperConfig::default(),
                tol,
            )
            .unwrap();
            for _ in 0..3 {
                stepper.step().unwrap();
            }
            disk_state_bits(stepper.swarm())
        };
        // A disk swarm's safe range depends on the radii only: it holds at every step.
        prop_assert_eq!(run(Box::new(GradientLaw)), run(Box::new(LocalLaw::new(Box::new(GradientLaw), range))));
    }
}

/// The shipped `communication-square` scenario's swarm (nine GV disks of radius 1 m and
/// uncertainty 0.1 m on a 0.8 m lattice in an 8 m square, gain 1, steps of 0.1 s): with the
/// safe range, 2.2 m, thirty steps of the local law end where the full-information law's do, bit
/// for bit, though the range prunes (the lattice's corners are 2.26 m apart) and the disks
/// overlap their neighbours' cells everywhere.
#[test]
fn the_lattice_of_communication_square_flies_the_full_information_run_bit_for_bit() {
    use gvcover_control::{Gains, LocalLaw, Stepper, StepperConfig};
    let region = square(8.0);
    let tol = Tolerance::for_region(&region);
    let agents: Vec<_> = (0..9)
        .map(|k| {
            disk(
                1.0 + 0.8 * (k / 3) as f64,
                1.0 + 0.8 * (k % 3) as f64,
                1.0,
                0.1,
            )
        })
        .collect();
    let swarm = Swarm::disk(DiskPartitionKind::Gv, agents);
    let safe = safe_range_m(&swarm).unwrap();
    assert!((safe - 2.2).abs() < 1e-12, "{safe}");
    assert!(neighbours(&swarm, 0, safe).len() < 9, "the range prunes");
    let config = StepperConfig {
        dt_s: 0.1,
        gains: Gains {
            xy: 1.0,
            ..Gains::default()
        },
        ..StepperConfig::default()
    };
    let run = |law: Box<dyn ControlLaw>| {
        let mut stepper = Stepper::new(
            region.clone(),
            Density::Uniform,
            swarm.clone(),
            law,
            config,
            tol,
        )
        .unwrap();
        (0..30)
            .map(|_| {
                stepper.step().unwrap();
                disk_state_bits(stepper.swarm())
            })
            .collect::<Vec<_>>()
    };
    let full = run(Box::new(GradientLaw));
    let local = run(Box::new(LocalLaw::new(Box::new(GradientLaw), safe)));
    for (k, (f, l)) in full.iter().zip(&local).enumerate() {
        assert_eq!(f, l, "step {}", k + 1);
    }
    assert_ne!(full[0], full[29], "the agents move");
}

/// A swarm a random seed of the bit-for-bit proptest above found (CI's seed misses it): agent
/// 2's neighbour 0 hears agent 1, which agent 2 does not and which clips the box around agent
/// 0's disk first (it is agent 0's nearest), so the boundaries clipped after it are flattened
/// across another polygon, and the vertices where agent 0's covered cell's run on agent 2's
/// boundary ends sit differently in the two evaluations (`1e-5` in the hyperbola's parameter).
/// The integral along that run must not follow them: it took its knots from the run's ends,
/// and agent 2's local `y` direction was 4 ulps off the full-information one.
/// (Agents 3 and 4, coincident without uncertainty, far from both, play no part.)
#[test]
fn a_neighbours_neighbour_out_of_range_leaves_the_gradient_bit_for_bit() {
    let points = [
        (
            6.899837293263499,
            6.402522175730791,
            0.7664093130992146,
            0.10252936712879357,
        ),
        (6.388302557888298, 6.852806914092198, 0.3, 0.0),
        (7.8082444137832105, 5.626010554293412, 0.3, 0.0),
        (0.0, 0.0, 0.3, 0.0),
        (0.0, 0.0, 0.3, 0.0),
        (
            7.884181393903529,
            6.976682413460357,
            0.3,
            0.05568596168331676,
        ),
        (
            11.657757580268726,
            8.821217294698878,
            0.6492317941736471,
            0.027952306251763814,
        ),
        (
            1.613799955789893,
            5.706130718595096,
            0.5514532679469318,
            0.01655195445721943,
        ),
    ];
    let region = square(12.0);
    let tol = Tolerance::for_region(&region);
    let agents = points
        .iter()
        .map(|&(x, y, rs, ru)| disk(x, y, rs, ru))
        .collect();
    let swarm = Swarm::disk(DiskPartitionKind::Gv, agents);
    let law = GradientLaw;
    let full = law
        .velocities(&region, &Density::Uniform, &swarm, &tol)
        .unwrap();
    let range = safe_range_m(&swarm).unwrap() + 0.030898281078231553;
    assert_eq!(neighbours(&swarm, 2, range), vec![0, 2, 5]);
    assert_eq!(neighbours(&swarm, 0, range), vec![0, 1, 2, 5]);
    let views = local_views(&law, &region, &Density::Uniform, &swarm, range, &tol).unwrap();
    assert_eq!(bits(&views.velocities), bits(&full), "range {range} m");
    let e = gvcover_control::evaluate_swarm(&region, &Density::Uniform, &swarm, &tol).unwrap();
    assert_eq!(views.h_local.to_bits(), e.h.to_bits());
}
