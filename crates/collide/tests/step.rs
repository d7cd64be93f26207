//! limit_moves and separation_moves against closed-form distances (no parry).

use gvcover_collide::{Disk, limit_moves, separation_moves};
use gvcover_geometry::Coord;
use proptest::prelude::*;

/// The smallest distance between two points moving uniformly from `a0` to `a1` and from `b0` to
/// `b1` over the same interval (the time of closest approach, clamped).
pub(crate) fn closest_approach(
    a0: Coord<f64>,
    a1: Coord<f64>,
    b0: Coord<f64>,
    b1: Coord<f64>,
) -> f64 {
    let (d0x, d0y) = (b0.x - a0.x, b0.y - a0.y);
    let (vx, vy) = (b1.x - a1.x - d0x, b1.y - a1.y - d0y);
    let vv = vx * vx + vy * vy;
    let s = if vv > 0.0 {
        (-(d0x * vx + d0y * vy) / vv).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (d0x + s * vx).hypot(d0y + s * vy)
}

/// A crowded start: a jittered grid whose disks nearly touch (gaps of `gap_fraction · 2r`).
fn crowd(n_side: usize, r: f64, gap_fraction: f64, jitter: &[f64]) -> Vec<Disk> {
    let pitch = 2.0 * r * (1.0 + gap_fraction);
    let mut out = Vec::new();
    for i in 0..n_side {
        for j in 0..n_side {
            let k = i * n_side + j;
            let (jx, jy) = (
                jitter[2 * k % jitter.len()],
                jitter[(2 * k + 1) % jitter.len()],
            );
            // The jitter keeps each centre within a quarter of the gap of its grid point.
            let slack = 0.25 * (pitch - 2.0 * r);
            out.push(Disk::new(
                [i as f64 * pitch + jx * slack, j as f64 * pitch + jy * slack],
                r,
            ));
        }
    }
    out
}

fn check_pairs(disks: &[Disk], moved: &[Coord<f64>], tol: f64) -> Result<(), TestCaseError> {
    for i in 0..disks.len() {
        for j in i + 1..disks.len() {
            let need = disks[i].radius_m + disks[j].radius_m;
            let end = (moved[i].x - moved[j].x).hypot(moved[i].y - moved[j].y);
            let along = closest_approach(disks[i].centre, moved[i], disks[j].centre, moved[j]);
            prop_assert!(
                end >= need - tol,
                "pair {i}, {j} ends {end} apart, needs {need}"
            );
            prop_assert!(
                along >= need - tol,
                "pair {i}, {j} comes {along} close, needs {need}"
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Random moves of up to three radii from a crowded start, at a 6 m and a 400 m scale: no pair
    /// overlaps at the end of the step nor on the way (closed-form closest approach).
    #[test]
    fn limited_moves_never_overlap(
        scale in prop_oneof![Just(1.0), Just(400.0 / 6.0)],
        gap in 1e-9f64..0.2,
        jitter in proptest::collection::vec(-1.0f64..1.0, 72),
        dirs in proptest::collection::vec((-3.0f64..3.0, -3.0f64..3.0), 36),
    ) {
        let r = 0.1 * scale;
        let disks = crowd(6, r, gap, &jitter);
        let targets: Vec<Coord<f64>> = disks
            .iter()
            .zip(&dirs)
            .map(|(d, &(dx, dy))| Coord { x: d.centre.x + dx * r, y: d.centre.y + dy * r })
            .collect();
        let slack = 1e-12 * 6.0 * scale;
        let moved = limit_moves(&disks, &targets, slack);
        check_pairs(&disks, &moved, slack)?;
        // Nothing moves farther than asked.
        for ((d, t), m) in disks.iter().zip(&targets).zip(&moved) {
            let asked = (t.x - d.centre.x).hypot(t.y - d.centre.y);
            let went = (m.x - d.centre.x).hypot(m.y - d.centre.y);
            prop_assert!(went <= asked * (1.0 + 1e-12) + slack);
        }
    }
}

#[test]
fn agents_moving_apart_or_sideways_are_not_slowed() {
    let disks = [Disk::new([0.0, 0.0], 0.5), Disk::new([1.0, 0.0], 0.5)];
    let t = [Coord { x: -0.3, y: 0.2 }, Coord { x: 1.0, y: 0.7 }];
    assert_eq!(limit_moves(&disks, &t, 1e-12), t.to_vec());
}

#[test]
fn a_head_on_move_stops_at_half_the_gap() {
    let disks = [Disk::new([0.0, 0.0], 0.5), Disk::new([1.4, 0.0], 0.5)];
    let t = [Coord { x: 1.0, y: 0.0 }, Coord { x: 1.4, y: 0.0 }];
    let m = limit_moves(&disks, &t, 1e-12);
    assert!((m[0].x - 0.2).abs() < 1e-9, "{m:?}");
    assert_eq!(m[1], t[1]);
}

#[test]
fn separation_moves_part_a_cluster_within_a_few_rounds() {
    // Five coincident or nearly coincident disks.
    let mut disks: Vec<Disk> = (0..5)
        .map(|k| {
            Disk::new(
                [2.0 + 0.01 * f64::from(k % 2), 3.0 + 0.013 * f64::from(k)],
                0.2,
            )
        })
        .collect();
    let mut rounds = 0;
    while separation_moves(&disks).iter().any(Option::is_some) {
        let moves = separation_moves(&disks);
        for (d, m) in disks.iter_mut().zip(moves) {
            if let Some(m) = m {
                d.centre.x += m.x;
                d.centre.y += m.y;
            }
        }
        rounds += 1;
        assert!(rounds < 50, "still overlapping after 50 rounds: {disks:?}");
    }
    for i in 0..disks.len() {
        for j in i + 1..disks.len() {
            let d = (disks[i].centre.x - disks[j].centre.x)
                .hypot(disks[i].centre.y - disks[j].centre.y);
            assert!(d >= 0.4, "{i}, {j}: {d}");
        }
    }
}
