//! The complete gradient of `H` with additively weighted GV cells (the free arcs of each
//! guaranteed disk, and the integrals over the hyperbolic boundaries of both cells of every pair,
//! on either branch), the centroid law on those cells, and the monotone mode.

use gvcover_control::{
    Gains, Stepper, StepperConfig, Swarm, centroid_direction, disk_gradient, law_by_name,
};
use gvcover_geometry::{Density, Gaussian, Tolerance};
use gvcover_partition::{
    DiskPartitionKind, PairBoundary, PairConstraint, pair_constraint, pair_weights,
};
use gvcover_sensing::DiskAgent;

use crate::common::{c, concave, disk, fine, square};
use crate::disk::{REL, check};

/// A large sensor among small ones: against agents 1 and 2 its offset is negative, so its cell is
/// bounded by the branches around them (and theirs by branches around themselves, pushed
/// towards them), and those boundaries cross the guaranteed disks.
fn agents() -> Vec<DiskAgent> {
    vec![
        disk(1.0, 1.0, 1.0, 0.1),
        disk(1.8, 1.2, 0.4, 0.05),
        disk(1.2, 1.85, 0.5, 0.1),
        disk(0.25, 2.6, 0.45, 0.08),
    ]
}

/// The swarm has outer boundaries that meet guaranteed disks, so the test exercises them.
fn assert_outer_pairs(agents: &[DiskAgent]) {
    let w = pair_weights(agents, DiskPartitionKind::Awgv);
    for j in [1, 2] {
        let PairConstraint::Bounded(PairBoundary::Outer(k)) =
            pair_constraint(agents[0].q, w[0], agents[j].q, w[j])
        else {
            panic!("agent 0 against {j}: an outer boundary expected");
        };
        // The branch's vertex lies inside agent 0's guaranteed disk.
        let vertex = k.to_world(c(-k.alpha(), 0.0));
        let rho = agents[0].radius_m - agents[0].uncertainty_m;
        assert!((vertex - agents[0].q).x.hypot((vertex - agents[0].q).y) < rho);
    }
}

#[test]
fn awgv_gradient_matches_finite_differences() {
    let region = square(3.0);
    assert_outer_pairs(&agents());
    check(
        &region,
        &Density::Uniform,
        &agents(),
        DiskPartitionKind::Awgv,
        &fine(&region),
        REL,
    );
}

#[test]
fn awgv_gradient_with_a_gaussian_density_in_a_concave_region() {
    let region = concave();
    let shifted: Vec<DiskAgent> = agents()
        .into_iter()
        .map(|a| DiskAgent {
            q: c(a.q.x + 0.2, a.q.y + 1.6),
            ..a
        })
        .collect();
    assert_outer_pairs(&shifted);
    let gauss = Density::Gaussian(Gaussian::new(c(1.5, 2.5), [[1.0, 0.2], [0.2, 1.5]]).unwrap());
    check(
        &region,
        &gauss,
        &shifted,
        DiskPartitionKind::Awgv,
        &fine(&region),
        REL,
    );
}

/// Equal sensing radii: the AWGV gradient is the GV gradient, bit for bit.
#[test]
fn equal_sensing_radii_give_the_gv_gradient() {
    let region = square(3.0);
    let tol = Tolerance::for_extent(region.extent());
    let equal: Vec<DiskAgent> = agents()
        .into_iter()
        .map(|a| DiskAgent { radius_m: 0.6, ..a })
        .collect();
    let gv = disk_gradient(
        &region,
        &Density::Uniform,
        &equal,
        DiskPartitionKind::Gv,
        &tol,
    )
    .unwrap();
    let aw = disk_gradient(
        &region,
        &Density::Uniform,
        &equal,
        DiskPartitionKind::Awgv,
        &tol,
    )
    .unwrap();
    assert_eq!(gv, aw);
}

/// The centroid law on AWGV cells, against a midpoint rule with the cells' exact definition.
#[test]
fn awgv_centroid_direction_matches_brute_force() {
    let region = square(3.0);
    let tol = Tolerance::for_extent(region.extent());
    let agents = agents();
    let dir = centroid_direction(
        &region,
        &Density::Uniform,
        &agents,
        DiskPartitionKind::Awgv,
        &tol,
    )
    .unwrap();
    let w = pair_weights(&agents, DiskPartitionKind::Awgv);
    let n = 1000;
    let mut m = vec![[0.0; 3]; agents.len()];
    for a in 0..n {
        for b in 0..n {
            let p = c(
                3.0 * (a as f64 + 0.5) / n as f64,
                3.0 * (b as f64 + 0.5) / n as f64,
            );
            let d: Vec<f64> = agents
                .iter()
                .map(|g| (p - g.q).x.hypot((p - g.q).y))
                .collect();
            for i in 0..agents.len() {
                let inside = (0..agents.len()).all(|j| {
                    j == i || d[j] - d[i] >= 2.0 * gvcover_partition::awgv::pair_offset(w[i], w[j])
                });
                if inside {
                    m[i][0] += 1.0;
                    m[i][1] += p.x;
                    m[i][2] += p.y;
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
            "agent {i}: {:?} vs brute force {want:?}",
            dir[i]
        );
    }
}

fn awgv_stepper(law: &str, xy: f64, monotone: bool) -> Stepper {
    let region = square(3.0);
    let tol = Tolerance::for_extent(region.extent());
    Stepper::new(
        region,
        Density::Uniform,
        Swarm::Disk {
            partition: DiskPartitionKind::Awgv,
            agents: agents(),
        },
        law_by_name(law).unwrap(),
        StepperConfig {
            dt_s: 0.5,
            gains: Gains {
                xy,
                ..Gains::default()
            },
            monotone,
            ..StepperConfig::default()
        },
        tol,
    )
    .unwrap()
}

/// Both laws raise `H` on AWGV cells at a moderate gain; at a gain that overshoots, the monotone
/// mode halves the step until `H` no longer falls.
#[test]
fn awgv_laws_step_and_the_monotone_mode_holds_h() {
    for law in ["gradient", "centroid"] {
        let mut s = awgv_stepper(law, 0.5, false);
        let h0 = s.evaluation().h;
        let r = s.step().unwrap();
        assert!(r.h > h0, "{law}: {r:?}");
    }
    let mut plain = awgv_stepper("gradient", 200.0, false);
    let r = plain.step().unwrap();
    assert!(r.h_change < 0.0, "the large gain overshoots: {r:?}");
    let mut mono = awgv_stepper("gradient", 200.0, true);
    let h0 = mono.evaluation().h;
    let r = mono.step().unwrap();
    assert!(r.halvings >= 1, "{r:?}");
    assert!(r.h >= h0, "{r:?}");
}
