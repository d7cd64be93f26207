//! limit_moves_among and separation_moves_among: the true disks, not the seen ones, checked with
//! closed-form distances (no parry), with noisy estimates and fixed obstacles.

use gvcover_collide::{Disk, Estimated, limit_moves_among, separation_moves_among};
use gvcover_geometry::Coord;
use proptest::prelude::*;

use crate::step::closest_approach;

fn c(x: f64, y: f64) -> Coord<f64> {
    Coord { x, y }
}

/// A point `ρ r` from `p` at angle `θ` (`ρ ≤ 1`: within `r` of `p`).
fn offset(p: Coord<f64>, r: f64, rho: f64, theta: f64) -> Coord<f64> {
    c(p.x + rho * r * theta.cos(), p.y + rho * r * theta.sin())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// A crowded jittered grid of true disks (every fifth one a fixed obstacle), each seen at an
    /// estimate within its radius of the truth; random moves of the estimates are limited, the
    /// displacements applied to the truth: no two true disks overlap at the end of the step nor
    /// on the way, at a 6 m and a 400 m scale, and obstacles never move.
    #[test]
    fn true_disks_never_overlap_when_the_rule_sees_estimates(
        scale in prop_oneof![Just(1.0), Just(400.0 / 6.0)],
        gap in 1e-9f64..0.5,
        jitter in proptest::collection::vec(-1.0f64..1.0, 72),
        noise in proptest::collection::vec((0.0f64..=1.0, 0.0f64..std::f64::consts::TAU), 36),
        dirs in proptest::collection::vec((-3.0f64..3.0, -3.0f64..3.0), 36),
    ) {
        let r = 0.1 * scale;
        let pitch = 2.0 * r * (1.0 + gap);
        let truth: Vec<Coord<f64>> = (0..36)
            .map(|k| {
                let slack = 0.25 * (pitch - 2.0 * r);
                let (i, j) = ((k / 6) as f64, (k % 6) as f64);
                c(i * pitch + jitter[2 * k] * slack, j * pitch + jitter[2 * k + 1] * slack)
            })
            .collect();
        let seen: Vec<Coord<f64>> = truth
            .iter()
            .zip(&noise)
            .map(|(&t, &(rho, theta))| offset(t, r, rho, theta))
            .collect();
        let fixed = |k: usize| k % 5 == 2;
        let est = |k: usize| Estimated { disk: Disk { centre: seen[k], radius_m: r }, error_m: r };
        let moving: Vec<usize> = (0..36).filter(|&k| !fixed(k)).collect();
        let agents: Vec<Estimated> = moving.iter().map(|&k| est(k)).collect();
        let obstacles: Vec<Estimated> = (0..36).filter(|&k| fixed(k)).map(est).collect();
        let targets: Vec<Coord<f64>> = moving
            .iter()
            .map(|&k| c(seen[k].x + dirs[k].0 * r, seen[k].y + dirs[k].1 * r))
            .collect();
        let slack = 1e-12 * 6.0 * scale;
        let moved = limit_moves_among(&agents, &targets, &obstacles, slack);
        prop_assert_eq!(moved.len(), agents.len());
        // Each body's true start and end.
        let mut end = truth.clone();
        for (m, &k) in moved.iter().zip(&moving) {
            end[k] = c(truth[k].x + (m.x - seen[k].x), truth[k].y + (m.y - seen[k].y));
        }
        for i in 0..36 {
            for j in i + 1..36 {
                let along = closest_approach(truth[i], end[i], truth[j], end[j]);
                prop_assert!(
                    along >= 2.0 * r - slack,
                    "true disks {} and {} come {} close, need {}", i, j, along, 2.0 * r
                );
            }
        }
    }
}

/// Two true disks 1 mm apart, each seen `r` farther out: the seen gap is `2r + 1 mm`. Sharing the
/// seen gap (the exact rule on estimates) would let the true disks overlap by almost `2r`; the
/// worst-case gap leaves them 0.5 mm each.
#[test]
fn sharing_the_seen_gap_would_collide_the_truth_and_the_worst_case_gap_does_not() {
    let r = 0.5;
    let truth = [c(0.0, 0.0), c(2.0 * r + 1e-3, 0.0)];
    let seen = [c(-r, 0.0), c(3.0 * r + 1e-3, 0.0)];
    let targets = [c(seen[0].x + 1.0, 0.0), c(seen[1].x - 1.0, 0.0)];
    let end_gap = |error_m: f64| {
        let agents: Vec<Estimated> = seen
            .iter()
            .map(|&p| Estimated {
                disk: Disk {
                    centre: p,
                    radius_m: r,
                },
                error_m,
            })
            .collect();
        let m = limit_moves_among(&agents, &targets, &[], 1e-12);
        let a = truth[0].x + (m[0].x - seen[0].x);
        let b = truth[1].x + (m[1].x - seen[1].x);
        b - a - 2.0 * r
    };
    let naive = end_gap(0.0);
    assert!(
        naive < -0.9,
        "the naive rule kept the truth apart ({naive}): a weak test"
    );
    let gap = end_gap(r);
    assert!((0.0..1e-9).contains(&gap), "{gap}");
}

/// An agent heading into a fixed obstacle may use the whole gap, and one overlapping it
/// separates alone.
#[test]
fn an_obstacle_gives_its_whole_gap_and_is_never_pushed() {
    let agent = [Estimated::exact(Disk::new([0.0, 0.0], 0.5))];
    let wall = [Estimated::exact(Disk::new([1.6, 0.0], 0.5))];
    let m = limit_moves_among(&agent, &[c(1.0, 0.0)], &wall, 1e-12);
    assert!((m[0].x - 0.6).abs() < 1e-9, "{m:?}");
    let m = separation_moves_among(&[Disk::new([0.0, 0.0], 0.5)], &[Disk::new([0.9, 0.0], 0.5)]);
    assert_eq!(m.len(), 1);
    let d = m[0].unwrap_or_default();
    // Gap −0.1 m to +0.1 m: the agent moves 0.2 m away.
    assert!((d.x + 0.2).abs() < 1e-12 && d.y == 0.0, "{d:?}");
}
