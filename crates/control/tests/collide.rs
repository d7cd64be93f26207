//! avoid_collisions and overlap = "separate" in the stepper: crowded starts of disk sensors and
//! PTZ cameras, every pair checked at every step with a closed-form distance (not parry), the
//! monotone mode, and that the swarm still covers more.

use gvcover_control::{
    ControlError, Gains, OverlapPolicy, Stepper, StepperConfig, Swarm, law_by_name,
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
    let (b, a) = (disks(before), disks(after));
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
