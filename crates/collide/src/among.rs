//! The step rules among agents known only up to an error, and among fixed obstacles: the rule of
//! [`limit_moves`](crate::limit_moves) when the planner sees estimated positions (noisy
//! localisation) and when some disks no longer move (failed agents).
//!
//! **The setting.** Each agent `i` is known at a centre `p̂_i` (the planner's estimate) with a
//! bound `e_i` on its distance to the true centre `p_i` (`e_i = 0`: known exactly; with noisy
//! localisation `e_i = r_i`, the estimate lying in the uncertainty set). Every agent moves its
//! true centre by the displacement the rule gives its estimate. What the rule guarantees is about
//! the truth: if no two true disks (radius `r_i` about `p_i`) overlap at the start of a step, none
//! overlap at its end nor at any instant of it (every agent moving straight and uniformly). Fixed
//! obstacles ([`Estimated`] too) do not move and are never moved.
//!
//! **One pair.** Let `R = r_i + r_j`, `E = e_i + e_j`, `ŵ = p̂_j − p̂_i` (length `d̂`, direction
//! `û`), `w = p_j − p_i` the true offset and `δ = Δ_j − Δ_i` the relative displacement. The planner
//! knows `|w − ŵ| ≤ E` and, by induction, `|w| ≥ R`.
//!
//! - *Worst-case gap* `g = d̂ − R − E ≥ 0` (the disks enlarged by the errors are apart). Then
//!   `w · û ≥ d̂ − E`, and `δ · û ≥ −g` gives `|w + δ| ≥ (w + δ) · û ≥ R`: the pair may approach
//!   by `g`, each agent `(Δ_i · û ≤ o`, `Δ_j · û ≥ −o)` by `o = max(g/2 − s, 0)`, or the whole
//!   `max(g − s, 0)` against an obstacle. With `E = 0` this is [`limit_moves`](crate::limit_moves)'s
//!   rule, bit for bit.
//! - *Otherwise* the true offset lies in `L = {w : |w − ŵ| ≤ E, |w| ≥ R}`, whose directions form
//!   an arc of half-angle `α` about `û`. Any `δ` with `δ · n ≥ 0` for every direction `n` of the
//!   arc gives `|w + δ|² = |w|² + 2 w · δ + |δ|² ≥ |w|² ≥ R²`. For `α < 90°` that cone is cut by
//!   the two half-planes of the arc's ends `n_± = rot(û, ±α)`; each agent gets both, with offset
//!   0 (`Δ_i · n_± ≤ 0`, `Δ_j · n_± ≥ 0`), so `0` stays in its cell. `α` is `asin(E/d̂)` when the
//!   tangents from the origin to the disk `|w − ŵ| ≤ E` touch it at `|w| ≥ R`
//!   (`d̂² − E² ≥ R²`), otherwise the angle where the circles `|w| = R` and `|w − ŵ| = E` cross,
//!   `cos α = (R² + d̂² − E²) / (2 R d̂)`. When `cos α ≤ 0` (or `d̂ = 0`) the cone is `{0}`: both
//!   agents stay. When `L` is empty (`d̂ + E < R`: the truth surely overlaps, the start broke the
//!   rule's assumption) the pair only may not approach along `û`, as exact overlapping pairs.
//!
//! Every cell is an intersection of half-planes through or beyond the agent's start, so it is
//! convex and holds the start; a move is projected onto it ([`BufferedCell`]), and every point
//! of the move is in the cell: the guarantee holds along the step.

use gvcover_geometry::Coord;

use crate::step::direction;
use crate::{BufferedCell, Disk, HalfPlane, SEPARATION_MARGIN, disk_gap, overlapping_pairs};

/// A disk known up to an error: its centre as the planner sees it and a bound on the distance
/// from there to the true centre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimated {
    /// The disk about the centre the planner sees.
    pub disk: Disk,
    /// A bound on `|seen centre − true centre|`, metres; 0 when the centre is known exactly.
    pub error_m: f64,
}

impl Estimated {
    /// A disk known exactly.
    pub fn exact(disk: Disk) -> Self {
        Self { disk, error_m: 0.0 }
    }
}

/// `u` turned by the angle whose cosine and sine are `c`, `s`.
fn turn(u: Coord<f64>, c: f64, s: f64) -> Coord<f64> {
    Coord {
        x: c * u.x - s * u.y,
        y: s * u.x + c * u.y,
    }
}

/// The normals `n` (pointing from `i` toward `j`) of the constraints `δ · n ≥ 0` of a pair in the
/// cone case (module docs): `[û]` when the truth surely overlaps, the arc's two ends, or four
/// normals that pin both agents.
fn cone_normals(u: Coord<f64>, d: f64, r: f64, e: f64) -> Vec<Coord<f64>> {
    let pin = || {
        let p = Coord { x: -u.y, y: u.x };
        vec![u, Coord { x: -u.x, y: -u.y }, p, Coord { x: -p.x, y: -p.y }]
    };
    if d + e < r {
        return vec![u];
    }
    if d <= 0.0 {
        return pin();
    }
    let (cos, sin) = if d > e && d * d - e * e >= r * r {
        let s = e / d;
        ((1.0 - s * s).max(0.0).sqrt(), s)
    } else {
        let c = ((r * r + d * d - e * e) / (2.0 * r * d)).clamp(-1.0, 1.0);
        (c, (1.0 - c * c).max(0.0).sqrt())
    };
    if cos <= 0.0 {
        return pin();
    }
    vec![turn(u, cos, sin), turn(u, cos, -sin)]
}

/// Where each agent ends its step: `targets[i]` (a position of its seen centre), or its
/// projection onto the agent's cell among the other agents and the fixed `obstacles` (module
/// docs), with the slack `slack_m` kept on every worst-case gap. `targets` has one entry per agent
/// (missing entries do not move). Apply `result[i] − agents[i].disk.centre` to the true centre.
///
/// ```
/// use gvcover_collide::{Disk, Estimated, limit_moves_among};
/// use gvcover_geometry::Coord;
/// // An agent seen 3 m from a fixed obstacle, both of radius 0.5 and seen within 0.5 m of the
/// // truth: the worst-case gap is 3 − 1 − 1 = 1 m, all of it the agent's.
/// let agent = [Estimated { disk: Disk::new([0.0, 0.0], 0.5), error_m: 0.5 }];
/// let wall = [Estimated { disk: Disk::new([3.0, 0.0], 0.5), error_m: 0.5 }];
/// let moved = limit_moves_among(&agent, &[Coord { x: 2.0, y: 0.0 }], &wall, 1e-12);
/// assert!((moved[0].x - 1.0).abs() < 1e-9);
/// ```
pub fn limit_moves_among(
    agents: &[Estimated],
    targets: &[Coord<f64>],
    obstacles: &[Estimated],
    slack_m: f64,
) -> Vec<Coord<f64>> {
    let n = agents.len();
    let all: Vec<Estimated> = agents.iter().chain(obstacles).copied().collect();
    let target = |i: usize| targets.get(i).copied().unwrap_or(agents[i].disk.centre);
    let reach: Vec<f64> = (0..n)
        .map(|i| {
            let t = target(i);
            let c = agents[i].disk.centre;
            (t.x - c.x).hypot(t.y - c.y)
        })
        .collect();
    let max_reach = reach.iter().copied().fold(0.0, f64::max);
    let mut constraints: Vec<Vec<HalfPlane>> = vec![Vec::new(); n];
    if max_reach > 0.0 {
        // The disks enlarged by the errors: their gap is the worst-case gap.
        let enlarged: Vec<Disk> = all
            .iter()
            .map(|a| Disk {
                centre: a.disk.centre,
                radius_m: a.disk.radius_m + a.error_m,
            })
            .collect();
        for (i, j, gap) in overlapping_pairs(&enlarged, 2.0 * max_reach + 2.0 * slack_m) {
            if i >= n && j >= n {
                continue;
            }
            let (u, d) = direction(all[i].disk.centre, all[j].disk.centre);
            let e = all[i].error_m + all[j].error_m;
            let mut push = |k: usize, h: HalfPlane| {
                if k < n && reach[k] > h.offset_m {
                    constraints[k].push(h);
                }
            };
            let minus = |v: Coord<f64>| Coord { x: -v.x, y: -v.y };
            if e == 0.0 || gap >= 0.0 {
                let share = if i < n && j < n { 0.5 } else { 1.0 };
                let offset_m = (share * gap - slack_m).max(0.0);
                push(
                    i,
                    HalfPlane {
                        normal: u,
                        offset_m,
                    },
                );
                push(
                    j,
                    HalfPlane {
                        normal: minus(u),
                        offset_m,
                    },
                );
            } else {
                let r = all[i].disk.radius_m + all[j].disk.radius_m;
                for normal in cone_normals(u, d, r, e) {
                    push(
                        i,
                        HalfPlane {
                            normal,
                            offset_m: 0.0,
                        },
                    );
                    push(
                        j,
                        HalfPlane {
                            normal: minus(normal),
                            offset_m: 0.0,
                        },
                    );
                }
            }
        }
    }
    constraints
        .into_iter()
        .enumerate()
        .map(|(i, c)| {
            if c.is_empty() {
                return target(i);
            }
            BufferedCell::new(agents[i].disk.centre, c, 2.0 * reach[i] + slack_m).project(target(i))
        })
        .collect()
}

/// The displacement that separates each agent from the disks it overlaps, the other agents' and
/// the fixed `obstacles'`, `None` for an agent that overlaps none: for a pair of agents as
/// [`separation_moves`](crate::separation_moves) (half each), against an obstacle the whole move
/// that leaves a gap of [`SEPARATION_MARGIN`] times the radius sum, the obstacle staying.
///
/// ```
/// use gvcover_collide::{Disk, separation_moves_among};
/// let agent = [Disk::new([0.0, 0.0], 0.5)];
/// let wall = [Disk::new([0.8, 0.0], 0.5)];
/// let m = separation_moves_among(&agent, &wall)[0].unwrap();
/// // The gap −0.2 m becomes 0.1 m: the agent alone moves 0.3 m away.
/// assert!((m.x + 0.3).abs() < 1e-12 && m.y == 0.0);
/// ```
pub fn separation_moves_among(disks: &[Disk], obstacles: &[Disk]) -> Vec<Option<Coord<f64>>> {
    let n = disks.len();
    let all: Vec<Disk> = disks.iter().chain(obstacles).copied().collect();
    let mut moves: Vec<Option<Coord<f64>>> = vec![None; n];
    for (i, j, gap) in overlapping_pairs(&all, 0.0) {
        if i >= n && j >= n {
            continue;
        }
        let (u, _) = direction(all[i].centre, all[j].centre);
        let aim = SEPARATION_MARGIN * (all[i].radius_m + all[j].radius_m);
        let amount = if i < n && j < n {
            0.5 * (aim - gap)
        } else {
            aim - gap
        };
        for (k, sign) in [(i, -1.0), (j, 1.0)] {
            if k < n {
                let m = moves[k].get_or_insert(Coord { x: 0.0, y: 0.0 });
                m.x += sign * amount * u.x;
                m.y += sign * amount * u.y;
            }
        }
    }
    moves
}

/// The signed gap between the true disks of two agents in the worst case their errors allow.
pub fn worst_case_gap(a: &Estimated, b: &Estimated) -> f64 {
    disk_gap(&a.disk, &b.disk) - a.error_m - b.error_m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cone_pair_may_part_but_not_approach() {
        // Seen 1.5 R apart with errors adding up to R: the cone case.
        let a = [
            Estimated {
                disk: Disk::new([0.0, 0.0], 0.5),
                error_m: 0.5,
            },
            Estimated {
                disk: Disk::new([1.5, 0.0], 0.5),
                error_m: 0.5,
            },
        ];
        let apart = [Coord { x: -0.3, y: 0.0 }, Coord { x: 1.8, y: 0.0 }];
        assert_eq!(limit_moves_among(&a, &apart, &[], 1e-12), apart.to_vec());
        let closer = [Coord { x: 0.2, y: 0.0 }, Coord { x: 1.5, y: 0.0 }];
        let m = limit_moves_among(&a, &closer, &[], 1e-12);
        assert!(m[0].x <= 1e-15, "{m:?}");
        // Sideways is not safe either: the truth may lie off the seen line of centres.
        let side = [Coord { x: 0.0, y: 0.3 }, Coord { x: 1.5, y: 0.0 }];
        let m = limit_moves_among(&a, &side, &[], 1e-12);
        assert!(m[0].y < 0.3 && m[0].x <= 1e-15, "{m:?}");
    }

    #[test]
    fn coincident_estimates_pin_both() {
        let a = [
            Estimated {
                disk: Disk::new([1.0, 1.0], 0.5),
                error_m: 0.5,
            },
            Estimated {
                disk: Disk::new([1.0, 1.0], 0.5),
                error_m: 0.5,
            },
        ];
        let t = [Coord { x: 0.0, y: 1.0 }, Coord { x: 2.0, y: 1.5 }];
        let m = limit_moves_among(&a, &t, &[], 1e-12);
        assert_eq!(m, vec![Coord { x: 1.0, y: 1.0 }; 2]);
    }
}
