//! avoid_collisions and overlap = "separate" in the stepper: crowded starts of disk sensors and
//! PTZ cameras, every pair checked at every step with a closed-form distance (not parry), the
//! monotone mode, and that the swarm still covers more.

use gvcover_control::{
    ControlError, Gains, Localisation, OverlapPolicy, Stepper, StepperConfig, Swarm, Velocities,
    law_by_name,
};
use gvcover_geometry::{Coord, Density, Gaussian, Tolerance};
use gvcover_partition::DiskPartitionKind;
use gvcover_partition::PtzAgent;
use gvcover_sensing::{DiskAgent, PtzCamera, PtzLimits, PtzPose, Uncertainty};

use crate::common::{c, square};

/// Ground positions and horizontal uncertainty radii.
fn disks(s: &Swarm) -> Vec<(Coord<f64>, f64)> {
    match s {
        Swarm::Disk { agents, .. } => agents.iter().map(|a| (a.q, a.uncertainty_m)).collect(),
        Swarm::Ptz { agents, .. } => agents
            .iter()
            .map(|a| (a.pose.q, a.uncertainty.horizontal_m))
            .collect(),
    }
}

/// The smallest distance between two points in uniform motion over one step, minus the radius
/// sum, over every pair: negative when two disks overlap at some instant of the step.
fn worst_clearance(before: &Swarm, after: &Swarm) -> (f64, usize, usize) {
    worst_clearance_of(&disks(before), &disks(after))
}

/// [`worst_clearance`] of disks given as (centre, radius), before and after a step.
fn worst_clearance_of(b: &[(Coord<f64>, f64)], a: &[(Coord<f64>, f64)]) -> (f64, usize, usize) {
    let mut worst = (f64::INFINITY, 0, 0);
    for i in 0..b.len() {
        for j in i + 1..b.len() {
            let d0 = c(b[j].0.x - b[i].0.x, b[j].0.y - b[i].0.y);
            let d1 = c(a[j].0.x - a[i].0.x, a[j].0.y - a[i].0.y);
            let v = c(d1.x - d0.x, d1.y - d0.y);
            let vv = v.x * v.x + v.y * v.y;
            let s = if vv > 0.0 {
                (-(d0.x * v.x + d0.y * v.y) / vv).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let d = (d0.x + s * v.x).hypot(d0.y + s * v.y) - b[i].1 - b[j].1;
            if d < worst.0 {
                worst = (d, i, j);
            }
        }
    }
    worst
}

fn config(dt_s: f64, gains: Gains, monotone: bool) -> StepperConfig {
    StepperConfig {
        dt_s,
        gains,
        monotone,
        max_halvings: 10,
    }
}

/// 16 disk sensors on a 4 × 4 grid whose uncertainty disks are 0.2 % of their diameter apart,
/// with Voronoi cells (which ignore the uncertainty, so nothing in the partition keeps them apart).
fn crowded_disks() -> Swarm {
    let r = 0.25;
    let pitch = 2.0 * r * 1.002;
    let agents = (0..16)
        .map(|k| {
            let (i, j) = (f64::from(k % 4), f64::from(k / 4));
            DiskAgent::new([0.5 + i * pitch, 0.5 + j * pitch], 0.6, r)
        })
        .collect();
    Swarm::disk(DiskPartitionKind::Voronoi, agents)
}

/// A narrow peak at (4, 4): the centroidal law gathers the agents around it, closer than their
/// uncertainty disks allow.
fn peak() -> Density {
    Density::Gaussian(Gaussian::new(c(4.0, 4.0), [[0.3, 0.0], [0.0, 0.3]]).unwrap())
}

/// 9 PTZ cameras on a 3 × 3 grid, uncertainty disks 2 % of their diameter apart.
fn crowded_ptz() -> Swarm {
    let r = 0.05;
    let pitch = 2.0 * r * 1.02;
    let agents = (0..9)
        .map(|k| {
            let (i, j) = (f64::from(k % 3), f64::from(k / 3));
            PtzAgent::new(
                PtzPose::from_degrees([1.0 + i * pitch, 1.0 + j * pitch, 1.0], 0.0, 0.0, 20.0),
                Uncertainty::new(r, 0.05),
            )
        })
        .collect();
    Swarm::ptz(PtzCamera::new(PtzLimits::paper()), agents)
}

fn stepper(swarm: Swarm, law: &str, cfg: StepperConfig) -> Stepper {
    stepper_with(swarm, Density::Uniform, law, cfg)
}

fn stepper_with(swarm: Swarm, density: Density, law: &str, cfg: StepperConfig) -> Stepper {
    let region = square(6.0);
    let tol = Tolerance::for_extent(region.extent());
    Stepper::new(region, density, swarm, law_by_name(law).unwrap(), cfg, tol).unwrap()
}

/// Runs `steps` steps, checking every pair at every step; the worst clearance over the run and
/// the coverage at the start and the end.
fn run(s: &mut Stepper, steps: usize) -> (f64, f64, f64) {
    let tol = s.tolerance().merge_m;
    let start = s.evaluation().coverage;
    let mut worst = f64::INFINITY;
    for k in 0..steps {
        let before = s.swarm().clone();
        let report = s.step().unwrap();
        let (d, i, j) = worst_clearance(&before, s.swarm());
        worst = worst.min(d);
        if s.collisions().is_some_and(|c| c.avoid) {
            assert!(d >= -tol, "step {k}: agents {i} and {j} overlap by {}", -d);
            if s.config().monotone {
                assert!(
                    report.h_change >= -1e-12 * report.h.abs() || report.halvings == 10,
                    "step {k}: H fell by {} after {} halvings",
                    -report.h_change,
                    report.halvings
                );
            }
        }
    }
    (worst, start, s.evaluation().coverage)
}

#[test]
fn crowded_disk_sensors_never_overlap_and_still_gather() {
    let gains = Gains {
        xy: 1.0,
        ..Gains::default()
    };
    let cfg = config(0.2, gains, false);
    let mut free = stepper_with(crowded_disks(), peak(), "centroid", cfg);
    let (worst_free, _, end_free) = run(&mut free, 40);
    // Without the rule the law drives disks into each other, so the check below bites.
    assert!(
        worst_free < -1e-3,
        "the free run never overlapped ({worst_free}): a weak test"
    );
    let mut s = stepper_with(crowded_disks(), peak(), "centroid", cfg)
        .with_collisions(true, OverlapPolicy::Paper)
        .unwrap();
    let (worst, start, end) = run(&mut s, 40);
    assert!(worst >= -1e-11, "{worst}");
    assert!(
        end > 2.0 * start && end > 0.8 * end_free,
        "the swarm froze: coverage {start} → {end} (without the rule {end_free})"
    );
}

#[test]
fn crowded_ptz_cameras_never_overlap_in_monotone_mode_and_coverage_rises() {
    // A large ground gain, so that the cameras move by centimetres per step.
    let gains = Gains {
        xy: 2.0,
        z: 0.25,
        pan: 5e-4,
        tilt: 5e-4,
        zoom: 5e-4,
    };
    let mut s = stepper(crowded_ptz(), "gradient", config(0.2, gains, true))
        .with_collisions(true, OverlapPolicy::Paper)
        .unwrap();
    let start_q = disks(s.swarm());
    let (worst, start, end) = run(&mut s, 25);
    assert!(worst >= -1e-11, "{worst}");
    assert!(end > start, "the swarm froze: coverage {start} → {end}");
    let moved = disks(s.swarm())
        .iter()
        .zip(&start_q)
        .map(|(a, b)| (a.0.x - b.0.x).hypot(a.0.y - b.0.y))
        .fold(0.0, f64::max);
    assert!(
        moved > 0.05,
        "the cameras barely moved ({moved} m): a weak test"
    );
}

/// Section 5.1 case 4's far start: three disks 0.1 m apart with r^u = 0.2 overlap.
fn far_start() -> Swarm {
    let agents = [(5.0, 0.45), (5.1, 0.37), (5.2, 0.49)]
        .iter()
        .map(|&(x, rs)| DiskAgent::new([x, 4.0], rs, 0.2))
        .collect();
    Swarm::disk(DiskPartitionKind::Gv, agents)
}

#[test]
fn avoiding_collisions_from_an_overlapping_start_names_the_pair() {
    let gains = Gains {
        xy: 1.0,
        ..Gains::default()
    };
    let err = stepper(far_start(), "centroid", config(0.1, gains, false))
        .with_collisions(true, OverlapPolicy::Paper)
        .unwrap_err();
    match err {
        ControlError::OverlappingStart {
            a,
            b,
            distance_m,
            needed_m,
        } => {
            assert_eq!((a, b), (0, 1));
            assert!((distance_m - 0.1).abs() < 1e-9 && (needed_m - 0.4).abs() < 1e-12);
        }
        e => panic!("{e}"),
    }
}

#[test]
fn the_far_start_separates_then_covers_and_the_paper_policy_stays_at_zero() {
    let gains = Gains {
        xy: 1.0,
        ..Gains::default()
    };
    let mut paper = stepper(far_start(), "centroid", config(0.1, gains, false));
    for _ in 0..20 {
        paper.step().unwrap();
    }
    assert_eq!(paper.evaluation().h, 0.0);
    for avoid in [false, true] {
        let mut s = stepper(far_start(), "centroid", config(0.1, gains, false))
            .with_collisions(avoid, OverlapPolicy::Separate)
            .unwrap();
        let mut separated_at = None;
        for k in 0..60 {
            s.step().unwrap();
            if separated_at.is_none() && gvcover_control::first_overlap(s.swarm()).is_none() {
                separated_at = Some(k);
            }
        }
        let at = separated_at.expect("the disks never separated");
        assert!(at <= 3, "separated only after {at} steps");
        assert!(gvcover_control::first_overlap(s.swarm()).is_none());
        assert!(
            s.evaluation().quality_ratio > 0.99,
            "{}",
            s.evaluation().quality_ratio
        );
    }
}

/// The crowded disk sensors gathering on the peak with the centroidal law, `K_xy = 1`.
fn gathering() -> Stepper {
    let gains = Gains {
        xy: 1.0,
        ..Gains::default()
    };
    stepper_with(
        crowded_disks(),
        peak(),
        "centroid",
        config(0.2, gains, false),
    )
}

/// Estimates drawn uniformly in each agent's uncertainty disk about the truth (SplitMix64 on the
/// seed, the step and the agent): what the runner's `[noise]` does, without the runner.
struct UniformNoise(u64);

fn splitmix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

fn unit(x: u64) -> f64 {
    (x >> 11) as f64 / (1u64 << 53) as f64
}

impl Localisation for UniformNoise {
    fn estimate(&self, step: u64, truth: &Swarm) -> Swarm {
        let mut out = truth.clone();
        if let Swarm::Disk { agents, .. } = &mut out {
            for (k, a) in agents.iter_mut().enumerate() {
                let h = splitmix(self.0 ^ splitmix(step ^ splitmix(k as u64)));
                let rho = a.uncertainty_m * unit(h).sqrt();
                let theta = std::f64::consts::TAU * unit(splitmix(h));
                a.q = c(a.q.x + rho * theta.cos(), a.q.y + rho * theta.sin());
            }
        }
        out
    }
}

/// How a crowded run loses agents: `Stepper::fail` (obstacles), or the swarm replaced by the
/// survivors (the failed agents vanish for the rule, as before issue 17's obstacles).
#[derive(Clone, Copy, PartialEq)]
enum Failing {
    Obstacles,
    Vanish,
}

/// The crowded 16 disk sensors gathering on the peak, avoiding collisions, optionally with noisy
/// estimates; the four agents nearest the peak (10, 11, 14, 15) fail at step 8. Every pair of the
/// 16 true disks (live–live and live–failed, the failed where they stopped) is checked along every
/// step. Returns the worst clearance over the run, the coverage just after the failure and at the
/// end.
fn crowded_run_with_failures(noise: Option<u64>, failing: Failing) -> (f64, f64, f64) {
    let mut s = gathering()
        .with_collisions(true, OverlapPolicy::Paper)
        .unwrap();
    if let Some(seed) = noise {
        s = s.with_localisation(Box::new(UniformNoise(seed))).unwrap();
    }
    let tol = s.tolerance().merge_m;
    let mut all = disks(s.swarm());
    let mut alive: Vec<usize> = (0..16).collect();
    let mut worst = f64::INFINITY;
    let mut after_failure = 0.0;
    for k in 0..40 {
        if k == 8 {
            let fail = [10, 11, 14, 15];
            match failing {
                Failing::Obstacles => s.fail(&fail).unwrap(),
                Failing::Vanish => {
                    let keep: Vec<usize> = (0..16).filter(|i| !fail.contains(i)).collect();
                    s.set_swarm(s.swarm().subset(&keep)).unwrap();
                }
            }
            alive.retain(|i| !fail.contains(i));
            after_failure = s.evaluation().coverage;
            if failing == Failing::Obstacles {
                assert_eq!(s.obstacles().len(), 4);
            }
        }
        s.step().unwrap();
        let mut next = all.clone();
        for (&i, d) in alive.iter().zip(disks(s.swarm())) {
            next[i] = d;
        }
        if let Some(seed) = noise {
            let seen = disks(s.estimate());
            let truth = disks(s.swarm());
            assert!(
                seen.iter()
                    .zip(&truth)
                    .all(|(e, t)| { (e.0.x - t.0.x).hypot(e.0.y - t.0.y) <= t.1 * (1.0 + 1e-12) }),
                "seed {seed}: an estimate left its uncertainty set"
            );
        }
        let (d, i, j) = worst_clearance_of(&all, &next);
        worst = worst.min(d);
        if failing == Failing::Obstacles {
            assert!(
                d >= -tol,
                "step {k}: true disks {i} and {j} overlap by {}",
                -d
            );
        }
        all = next;
    }
    (worst, after_failure, s.evaluation().coverage)
}

#[test]
fn failed_agents_are_obstacles_and_the_others_re_cover() {
    let (worst, after, end) = crowded_run_with_failures(None, Failing::Obstacles);
    assert!(worst >= -1e-11, "{worst}");
    assert!(end > 1.2 * after, "no re-cover: coverage {after} → {end}");
    // Where the failed agents vanish for the rule, the survivors fly into them: the check bites.
    let (vanish, _, _) = crowded_run_with_failures(None, Failing::Vanish);
    assert!(
        vanish < -1e-3,
        "the survivors never met a failed disk ({vanish}): a weak test"
    );
}

#[test]
fn true_disks_never_overlap_with_noisy_estimates_and_failures() {
    for seed in [1, 7] {
        let (worst, after, end) = crowded_run_with_failures(Some(seed), Failing::Obstacles);
        assert!(worst >= -1e-11, "seed {seed}: {worst}");
        assert!(
            end > 1.2 * after,
            "seed {seed}: no re-cover: coverage {after} → {end}"
        );
    }
}

#[test]
fn noisy_crowd_overlaps_without_the_rule() {
    // The same noisy gathering without avoid_collisions: the true disks do overlap, so the check
    // of the test above bites.
    let mut s = gathering()
        .with_localisation(Box::new(UniformNoise(7)))
        .unwrap();
    let (worst, _, _) = run(&mut s, 40);
    assert!(worst < -1e-3, "{worst}");
}

#[test]
fn step_with_keeps_the_scenarios_collision_rule() {
    // The caller drives agents 0 and 1 (neighbours on the grid, disks 1 mm apart) head on.
    let cfg = config(0.2, Gains::default(), false);
    for avoid in [false, true] {
        let mut s = stepper(crowded_disks(), "centroid", cfg)
            .with_collisions(avoid, OverlapPolicy::Paper)
            .unwrap();
        let mut v = vec![c(0.0, 0.0); 16];
        v[0] = c(1.0, 0.0);
        v[1] = c(-1.0, 0.0);
        let before = s.swarm().clone();
        s.step_with(&Velocities::Disk(v)).unwrap();
        let (d, i, j) = worst_clearance(&before, s.swarm());
        if avoid {
            assert!(
                d >= -s.tolerance().merge_m,
                "agents {i} and {j} overlap by {}",
                -d
            );
            // Each used its half of the 1 mm gap.
            let q = disks(s.swarm());
            assert!((q[0].0.x - 0.5 - 0.0005).abs() < 1e-9, "{:?}", q[0]);
        } else {
            assert!(d < -0.1, "{d}");
        }
    }
}
