//! The gradient check of the control issue: over random swarms (2 to 8 agents, random poses in
//! the valid ranges, convex and non-convex regions, uniform and Gaussian density, both footprint
//! and erosion models), every analytic component agrees with a central finite difference of `H`
//! within `max(1e-3 · |FD|, 1e-6)`.
//!
//! **Skip rule.** `H` is not differentiable at exact tangencies and where qualities are equal at a
//! perturbed boundary. A component is skipped when the differences with steps `ε` and `2ε`
//! disagree by more than the tolerance: the function is not smooth at the step's scale (a kink
//! inside the step, off centre). An exact tie is not skipped: the central difference of a kink is
//! the mean of the one-sided derivatives for every step, which is the gradient's convention, so
//! they must agree. The rule is tested on all three cases; the skip rate over the random swarms is
//! printed and must stay below 15 %.
//!
//! The swarms come from a seeded generator (not proptest) so that the skip rate and the error
//! distribution are over a fixed, reported set.

use gvcover_control::ptz_gradient;
use gvcover_geometry::{Coord, Density, Gaussian, Region, Tolerance};
use gvcover_partition::PtzAgent;
use gvcover_sensing::{ErosionMode, FootprintModel, PtzCamera, PtzPose, Uncertainty};

use crate::common::{c, camera, concave, ptz_fd, square};

/// SplitMix64, `u = (x >> 11) · 2^-53`.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

const STEP: f64 = 1e-3;

fn tolerance(fd: f64) -> f64 {
    (1e-3 * fd.abs()).max(1e-6)
}

/// What one component's check found.
enum Check {
    Agrees(f64),
    Skipped,
    Disagrees(f64, f64),
}

#[allow(clippy::too_many_arguments)]
fn check(
    g: f64,
    region: &Region,
    density: &Density,
    cam: &PtzCamera,
    agents: &[PtzAgent],
    i: usize,
    k: usize,
    tol: &Tolerance,
) -> Check {
    let fd = ptz_fd(region, density, cam, agents, i, k, STEP, tol);
    let fd2 = ptz_fd(region, density, cam, agents, i, k, 2.0 * STEP, tol);
    if (fd - fd2).abs() > tolerance(fd) {
        return Check::Skipped;
    }
    // Richardson: the O(ε²) error of the central difference removed.
    let fd = (4.0 * fd - fd2) / 3.0;
    if (g - fd).abs() <= tolerance(fd) {
        Check::Agrees((g - fd).abs() / fd.abs().max(1e-3))
    } else {
        Check::Disagrees(g, fd)
    }
}

fn random_swarm(rng: &mut Rng, region: &Region) -> Vec<PtzAgent> {
    let n = 2 + (rng.next() * 7.0) as usize; // 2 to 8
    let (min, max) = region.bounds();
    (0..n)
        .map(|_| {
            let fov = rng.range(16f64, 34.0).to_radians();
            let tilt_max = (30f64.to_radians()).min(89f64.to_radians() - fov);
            PtzAgent {
                pose: PtzPose {
                    q: c(rng.range(min.x, max.x), rng.range(min.y, max.y)),
                    z_m: rng.range(0.5, 1.8),
                    pan_rad: rng.range(-3.1, 3.1),
                    tilt_rad: rng.range(-tilt_max, tilt_max) * 0.95,
                    half_fov_rad: fov,
                },
                uncertainty: Uncertainty {
                    horizontal_m: rng.range(0.0, 0.08),
                    vertical_m: rng.range(0.0, 0.1),
                },
            }
        })
        .collect()
}

#[test]
fn every_component_matches_a_central_difference_over_random_swarms() {
    let mut rng = Rng(20_261_214);
    let regions = [square(5.0), concave()];
    let gaussian = Density::Gaussian(
        Gaussian::new(Coord { x: 2.4, y: 2.2 }, [[1.5, 0.3], [0.3, 1.0]]).unwrap(),
    );
    let (mut checked, mut skipped, mut errors) = (0usize, 0usize, Vec::new());
    let mut failures = Vec::new();
    for case in 0..8 {
        let region = &regions[case % 2];
        let density = if case % 3 == 0 {
            gaussian.clone()
        } else {
            Density::Uniform
        };
        let cam = camera(
            if case % 4 < 2 {
                FootprintModel::Paper
            } else {
                FootprintModel::Exact
            },
            if case % 5 < 3 {
                ErosionMode::Paper
            } else {
                ErosionMode::Exact
            },
        );
        let agents = random_swarm(&mut rng, region);
        let tol = Tolerance::for_extent(region.extent()).refined(1e-2);
        let g = ptz_gradient(region, &density, &cam, &agents, &tol).unwrap();
        // The first and the last agent, all six components.
        for i in [0, agents.len() - 1] {
            let gi = g[i].to_array();
            for (k, &gk) in gi.iter().enumerate() {
                checked += 1;
                match check(gk, region, &density, &cam, &agents, i, k, &tol) {
                    Check::Agrees(e) => errors.push(e),
                    Check::Skipped => skipped += 1,
                    Check::Disagrees(a, fd) => failures.push(format!(
                        "case {case}, agent {i}, component {k}: {a} vs {fd}"
                    )),
                }
            }
        }
    }
    errors.sort_by(f64::total_cmp);
    let rate = skipped as f64 / checked as f64;
    eprintln!(
        "gradient check: {checked} components, {skipped} skipped ({:.1} %), scaled error median {:.2e}, 90th percentile {:.2e}, max {:.2e}",
        100.0 * rate,
        errors[errors.len() / 2],
        errors[errors.len() * 9 / 10],
        errors[errors.len() - 1]
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(rate < 0.15, "skip rate {rate}");
}

#[test]
fn the_skip_rule_skips_a_kink_within_the_step_and_keeps_ties_and_generic_configurations() {
    let region = square(5.0);
    let tol = Tolerance::for_extent(5.0).refined(1e-2);
    let cam = camera(FootprintModel::Paper, ErosionMode::Paper);
    let agent = |x: f64, z: f64| PtzAgent {
        pose: PtzPose {
            q: c(x, 2.0),
            z_m: z,
            pan_rad: 0.0,
            tilt_rad: 0.0,
            half_fov_rad: 0.4,
        },
        uncertainty: Uncertainty {
            horizontal_m: 0.05,
            vertical_m: 0.05,
        },
    };
    let at = |agents: &[PtzAgent]| {
        let g = ptz_gradient(&region, &Density::Uniform, &cam, agents, &tol).unwrap();
        check(g[0].z, &region, &Density::Uniform, &cam, agents, 0, 2, &tol)
    };
    // An exact tie: H has a kink in z there, but a central difference of a kink is the mean of the
    // one-sided derivatives for every step, which is the convention of the gradient: they agree.
    assert!(matches!(
        at(&[agent(2.0, 1.0), agent(2.3, 1.0)]),
        Check::Agrees(_)
    ));
    // The kink half a step away: the two steps straddle it differently, so the rule skips.
    assert!(matches!(
        at(&[agent(2.0, 1.0), agent(2.3, 1.0 + 0.5 * STEP)]),
        Check::Skipped
    ));
    // Far from any kink: checked, and agreeing.
    assert!(matches!(
        at(&[agent(2.0, 1.0), agent(2.3, 1.2)]),
        Check::Agrees(_)
    ));
}
