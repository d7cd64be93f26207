//! Steps that reuse the previous one: the stepper carries the candidate pairs of overlapping
//! footprints from step to step (`gvcover_partition::reuse`); every step's evaluation and
//! velocities must be, bit for bit, those of a fresh evaluation of the same state.

use gvcover_control::{Gains, Stepper, Swarm, evaluate_swarm, evaluate_swarm_reusing};
use gvcover_geometry::{Density, Gaussian, Tolerance};
use gvcover_partition::{PtzAgent, PtzReuse};

use crate::common::{c, gradient_ptz_stepper, paper_camera, paper_gains, ptz, square};

/// `n × n` cameras on a jittered grid 0.45 m apart, footprints overlapping a few neighbours'.
fn grid_swarm(n: usize, seed: u64) -> Vec<PtzAgent> {
    // SplitMix64, as the benchmarks' swarms.
    let mut state = seed;
    let mut u = |lo: f64, hi: f64| {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        lo + (hi - lo) * ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n * n)
        .map(|k| {
            let (i, j) = ((k % n) as f64, (k / n) as f64);
            ptz(
                0.4 + 0.45 * i + u(-0.1, 0.1),
                0.4 + 0.45 * j + u(-0.1, 0.1),
                u(0.5, 1.2),
                u(-180.0, 180.0),
                u(-20.0, 20.0),
                u(16.0, 30.0),
            )
        })
        .collect()
}

fn stepper(agents: Vec<PtzAgent>, density: Density, gains: Gains, monotone: bool) -> Stepper {
    gradient_ptz_stepper(square(4.0), density, agents, gains, monotone)
}

/// Every step's evaluation and velocities against a fresh evaluation and gradient of the state
/// the step reached, compared through their `Debug` text (every number printed with the digits
/// that identify its bits).
fn steps_match_fresh_evaluations(mut s: Stepper, steps: usize) -> (u64, u64) {
    for step in 0..=steps {
        if step > 0 {
            s.step().unwrap();
        }
        let fresh = evaluate_swarm(s.region(), s.density(), s.swarm(), s.tolerance()).unwrap();
        let velocities = s
            .law()
            .velocities_evaluated(s.region(), s.density(), s.swarm(), &fresh, s.tolerance())
            .unwrap();
        assert_eq!(
            format!("{:?}", s.evaluation()),
            format!("{fresh:?}"),
            "evaluation after step {step}"
        );
        assert_eq!(
            format!("{:?}", s.last_velocities()),
            format!("{velocities:?}"),
            "velocities after step {step}"
        );
    }
    s.reuse_counts()
}

#[test]
fn reused_steps_are_fresh_evaluations_bit_for_bit() {
    let s = stepper(grid_swarm(7, 7), Density::Uniform, paper_gains(), false);
    let (rebuilds, reuses) = steps_match_fresh_evaluations(s, 6);
    // The first evaluation builds the pairs; small steps reuse them.
    assert!(
        rebuilds >= 1 && reuses >= 4,
        "{rebuilds} rebuilds, {reuses} reuses"
    );
}

#[test]
fn large_steps_rebuild_and_stay_exact() {
    // Gains large enough that footprints leave their reference boxes, and monotone halvings that
    // evaluate several candidates per step; a Gaussian density for the other integrals.
    let gains = Gains {
        xy: 40.0,
        z: 10.0,
        pan: 0.5,
        tilt: 0.5,
        zoom: 0.5,
    };
    let density = Density::Gaussian(Gaussian::new(c(2.0, 2.0), [[1.0, 0.2], [0.2, 1.5]]).unwrap());
    let (rebuilds, reuses) =
        steps_match_fresh_evaluations(stepper(grid_swarm(5, 11), density, gains, true), 5);
    assert!(rebuilds >= 2, "{rebuilds} rebuilds, {reuses} reuses");
}

/// The cache carried from another swarm (of another size, elsewhere) changes nothing either.
#[test]
fn a_cache_from_another_swarm_changes_nothing() {
    let region = square(4.0);
    let tol = Tolerance::for_extent(region.extent());
    let camera = paper_camera();
    let mut reuse = PtzReuse::default();
    for (n, seed) in [(6, 3), (4, 5), (6, 3), (6, 9)] {
        let swarm = Swarm::Ptz {
            camera,
            agents: grid_swarm(n, seed),
        };
        let fresh = evaluate_swarm(&region, &Density::Uniform, &swarm, &tol).unwrap();
        let carried =
            evaluate_swarm_reusing(&region, &Density::Uniform, &swarm, &tol, &mut reuse).unwrap();
        assert_eq!(
            format!("{carried:?}"),
            format!("{fresh:?}"),
            "{n} × {n}, seed {seed}"
        );
    }
    // The third swarm is the first again, but the second's references stood in between.
    assert_eq!(reuse.rebuilds() + reuse.reuses(), 4);
}
