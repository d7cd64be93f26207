//! The step rules: moves limited so that no two uncertainty disks overlap, and moves that separate
//! disks that already overlap.
//!
//! **Limiting a step** ([`limit_moves`]). For two agents `i`, `j` at the start of the step, with
//! centres `p_i`, `p_j`, distance `d`, unit vector `u` from `p_i` to `p_j` and signed gap
//! `g = d − r_i − r_j` ([`disk_gap`]), agent `i` may move its centre at most `o = max(g/2 − s, 0)`
//! along `u`, and `j` at most `o` along `−u` (`s` the slack): `(x_i − p_i) · u ≤ o` and
//! `(x_j − p_j) · u ≥ −o`. Together they give `(x_j − x_i) · u ≥ d − 2o ≥ r_i + r_j` for any
//! positions of the two within their half-planes, so the disks cannot overlap. Each agent's
//! half-planes, one per neighbour, form its buffered cell (the Voronoi cell shrunk by the
//! uncertainties, as the reference code of the GV method does), which is convex and holds `p_i`;
//! the agent's target is replaced by its projection onto the cell ([`BufferedCell`](crate::BufferedCell)). As both
//! ends of the move lie in the convex cell, so does every point between them: the disks stay
//! apart at every instant of a step in which every agent moves straight and uniformly, not just
//! at its end. Only neighbours that a move of the step could reach (`g < 2 max |Δ|`) give
//! constraints, and an agent whose target satisfies them all keeps it bit for bit.
//!
//! Pairs that already overlap (`g < 0`) get `o = 0`: neither may approach the other along their
//! line of centres, so the overlap does not deepen, but it does not heal either
//! ([`separation_moves`] does that).
//!
//! **Separating** ([`separation_moves`]). Every agent of an overlapping pair is moved along the
//! pair's line of centres, away from the other, by half of what would leave a gap of
//! [`SEPARATION_MARGIN`] times `r_i + r_j`; an agent in several overlapping pairs adds the moves.
//! Coincident centres separate along `x` (the lower index toward `−x`).

use gvcover_geometry::Coord;

use crate::{Disk, Estimated, disk_gap, limit_moves_among, separation_moves_among};

/// The gap separating disks aim for, as a fraction of the sum of the two radii.
pub const SEPARATION_MARGIN: f64 = 0.1;

/// The unit vector from `a` to `b` and their distance; `(1, 0)` for coincident points.
pub(crate) fn direction(a: Coord<f64>, b: Coord<f64>) -> (Coord<f64>, f64) {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let d = dx.hypot(dy);
    if d > 0.0 {
        (
            Coord {
                x: dx / d,
                y: dy / d,
            },
            d,
        )
    } else {
        (Coord { x: 1.0, y: 0.0 }, 0.0)
    }
}

/// Every pair `(i, j)`, `i < j`, whose signed gap is below `within_m`, in index order, with the
/// gap. A sweep over the centres sorted by `x`: pairs farther apart in `x` than the largest
/// radius sum plus `within_m` are never compared.
pub fn overlapping_pairs(disks: &[Disk], within_m: f64) -> Vec<(usize, usize, f64)> {
    let mut order: Vec<usize> = (0..disks.len()).collect();
    order.sort_by(|&a, &b| {
        disks[a]
            .centre
            .x
            .total_cmp(&disks[b].centre.x)
            .then(a.cmp(&b))
    });
    let r_max = disks.iter().map(|d| d.radius_m).fold(0.0, f64::max);
    let mut pairs = Vec::new();
    for (k, &i) in order.iter().enumerate() {
        let reach = disks[i].radius_m + r_max + within_m.max(0.0);
        for &j in &order[k + 1..] {
            if disks[j].centre.x - disks[i].centre.x > reach {
                break;
            }
            let gap = disk_gap(&disks[i], &disks[j]);
            if gap < within_m {
                pairs.push((i.min(j), i.max(j), gap));
            }
        }
    }
    pairs.sort_by_key(|a| (a.0, a.1));
    pairs
}

/// Where each agent ends its step: `targets[i]`, or its projection onto the agent's buffered cell
/// (module docs), with the slack `slack_m` kept on every gap. `targets` has one entry per disk
/// (missing entries do not move). The agents' centres are known exactly: this is
/// [`limit_moves_among`] without errors or obstacles.
pub fn limit_moves(disks: &[Disk], targets: &[Coord<f64>], slack_m: f64) -> Vec<Coord<f64>> {
    let agents: Vec<Estimated> = disks.iter().copied().map(Estimated::exact).collect();
    limit_moves_among(&agents, targets, &[], slack_m)
}

/// The displacement that separates each agent from the disks it overlaps (module docs), `None`
/// for an agent that overlaps none. Disks that only touch (`g = 0`) do not overlap. This is
/// [`separation_moves_among`] without obstacles.
pub fn separation_moves(disks: &[Disk]) -> Vec<Option<Coord<f64>>> {
    separation_moves_among(disks, &[])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_overlapping_disks_on_a_line_separate_in_two_rounds() {
        let mut disks = vec![
            Disk::new([5.0, 4.0], 0.2),
            Disk::new([5.1, 4.0], 0.2),
            Disk::new([5.2, 4.0], 0.2),
        ];
        for _ in 0..2 {
            let moves = separation_moves(&disks);
            for (d, m) in disks.iter_mut().zip(moves) {
                if let Some(m) = m {
                    d.centre.x += m.x;
                    d.centre.y += m.y;
                }
            }
        }
        assert!(overlapping_pairs(&disks, 0.0).is_empty(), "{disks:?}");
        // The middle one never moved: its two pushes cancel.
        assert_eq!(disks[1].centre.x, 5.1);
    }

    #[test]
    fn coincident_disks_separate_along_x() {
        let disks = [Disk::new([1.0, 1.0], 0.5), Disk::new([1.0, 1.0], 0.5)];
        let m = separation_moves(&disks);
        let (a, b) = (m[0].unwrap_or_default(), m[1].unwrap_or_default());
        assert!(a.x < 0.0 && b.x > 0.0 && a.y == 0.0 && b.y == 0.0);
        assert!((b.x - a.x - 1.1).abs() < 1e-12);
    }

    #[test]
    fn a_move_that_reaches_no_neighbour_is_kept_bit_for_bit() {
        let disks = [Disk::new([0.0, 0.0], 0.1), Disk::new([5.0, 0.0], 0.1)];
        let t = [Coord { x: 0.3, y: 0.1 }, Coord { x: 4.9, y: 0.0 }];
        assert_eq!(limit_moves(&disks, &t, 1e-12), t.to_vec());
    }
}
