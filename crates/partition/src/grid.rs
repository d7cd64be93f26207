//! The agents by distance from a point, from a uniform bucket grid: the GV partition's candidate
//! neighbours.
//!
//! Written by hand because the R-tree's best-first iterator (`rstar`, which the partition keeps
//! for swarms the grid declines) allocates and maintains a heap of tree nodes per query: about
//! 13 k instructions for the 16 nearest of one agent, an eighth of a whole GV cell at 1,000
//! agents, and the tree itself must be built. Over a swarm spread through its bounding box, a
//! grid with about two agents per bucket finds the same neighbours in the 5 × 5 buckets around
//! the agent. A clustered swarm would crowd a few buckets, so [`Grid::new`] declines when one
//! bucket holds more than [`MAX_PER_BUCKET`] agents.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use gvcover_geometry::Coord;

/// Agents per bucket that the grid aims at.
const TARGET_PER_BUCKET: f64 = 2.0;

/// The most agents one bucket may hold before the grid is declined.
pub(crate) const MAX_PER_BUCKET: usize = 32;

/// Agents sorted by bucket, with each bucket's range.
#[derive(Debug)]
pub(crate) struct Grid {
    min: Coord<f64>,
    /// Bucket side, metres.
    side: f64,
    nx: usize,
    ny: usize,
    /// `start[b]..start[b + 1]` indexes `items` for bucket `b = y · nx + x`.
    start: Vec<u32>,
    items: Vec<(Coord<f64>, u32)>,
}

impl Grid {
    /// The grid of `points` (`(position, index)`, finite positions), or `None` when it would not
    /// help: too few points, a degenerate extent, or a crowded bucket.
    pub(crate) fn new(points: &[(Coord<f64>, usize)]) -> Option<Self> {
        let n = points.len();
        if n < 64 || n > u32::MAX as usize {
            return None;
        }
        let (mut min, mut max) = (points[0].0, points[0].0);
        for &(p, _) in points {
            min.x = min.x.min(p.x);
            min.y = min.y.min(p.y);
            max.x = max.x.max(p.x);
            max.y = max.y.max(p.y);
        }
        let (w, h) = (max.x - min.x, max.y - min.y);
        if !(w > 0.0 && h > 0.0 && w.is_finite() && h.is_finite()) {
            return None;
        }
        let side = (w * h * TARGET_PER_BUCKET / n as f64).sqrt();
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let (nx, ny) = (
            ((w / side).floor() as usize + 1).min(1 << 15),
            ((h / side).floor() as usize + 1).min(1 << 15),
        );
        let mut grid = Self {
            min,
            side,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            items: Vec::with_capacity(n),
        };
        let buckets: Vec<usize> = points.iter().map(|&(p, _)| grid.bucket(p)).collect();
        for &b in &buckets {
            grid.start[b + 1] += 1;
        }
        if grid.start.iter().any(|&c| c as usize > MAX_PER_BUCKET) {
            return None;
        }
        for b in 0..nx * ny {
            grid.start[b + 1] += grid.start[b];
        }
        let mut fill = grid.start.clone();
        grid.items.resize(n, (Coord { x: 0.0, y: 0.0 }, 0));
        for (&(p, i), &b) in points.iter().zip(&buckets) {
            #[allow(clippy::cast_possible_truncation)]
            {
                grid.items[fill[b] as usize] = (p, i as u32);
            }
            fill[b] += 1;
        }
        Some(grid)
    }

    fn cell(&self, p: Coord<f64>) -> (usize, usize) {
        let f = |v: f64, lo: f64, n: usize| {
            let k = ((v - lo) / self.side).floor();
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            if k > 0.0 { (k as usize).min(n - 1) } else { 0 }
        };
        (f(p.x, self.min.x, self.nx), f(p.y, self.min.y, self.ny))
    }

    fn bucket(&self, p: Coord<f64>) -> usize {
        let (x, y) = self.cell(p);
        y * self.nx + x
    }

    /// The agents by increasing distance from `q` (then by index), as `(distance, index)`.
    /// Exact: an agent is given only when every agent not yet seen is at least as far.
    pub(crate) fn by_distance(&self, q: Coord<f64>) -> ByDistance<'_> {
        let (cx, cy) = self.cell(q);
        ByDistance {
            grid: self,
            q,
            cx,
            cy,
            ring: 0,
            clear2: 0.0,
            exhausted: false,
            pending: BinaryHeap::with_capacity(64),
        }
    }

    /// The `k` agents nearest `q` (all of them if there are fewer), as [`Grid::by_distance`]
    /// gives them, written into `out`.
    #[cfg(test)]
    pub(crate) fn nearest(&self, q: Coord<f64>, k: usize, out: &mut Vec<(f64, usize)>) {
        out.clear();
        out.extend(self.by_distance(q).take(k));
    }
}

/// The iterator of [`Grid::by_distance`]: the buckets are searched in square rings around the
/// query's, and the agents found wait in `pending` until the searched square's clearance shows
/// that no unseen agent is nearer.
pub(crate) struct ByDistance<'a> {
    grid: &'a Grid,
    q: Coord<f64>,
    cx: usize,
    cy: usize,
    /// The next ring to search.
    ring: usize,
    /// The squared distance from `q` within which every agent has been seen (strictly).
    clear2: f64,
    exhausted: bool,
    /// Agents found and not yet given, nearest on top: `(squared distance, index)`, the distance
    /// by its bits (which order non-negative numbers as their values).
    pending: BinaryHeap<Reverse<(u64, usize)>>,
}

impl ByDistance<'_> {
    /// Searches the next ring and updates the clearance.
    fn search_ring(&mut self) {
        let g = self.grid;
        let (cx, cy, ring, q) = (self.cx, self.cy, self.ring, self.q);
        let (x0, x1) = (cx.saturating_sub(ring), (cx + ring).min(g.nx - 1));
        let (y0, y1) = (cy.saturating_sub(ring), (cy + ring).min(g.ny - 1));
        let pending = &mut self.pending;
        let mut visit = |x: usize, y: usize| {
            let b = y * g.nx + x;
            for &(p, i) in &g.items[g.start[b] as usize..g.start[b + 1] as usize] {
                let d = p - q;
                pending.push(Reverse(((d.x * d.x + d.y * d.y).to_bits(), i as usize)));
            }
        };
        // The buckets at Chebyshev distance `ring` from the query's (the others were seen).
        for y in y0..=y1 {
            if y.abs_diff(cy) == ring {
                for x in x0..=x1 {
                    visit(x, y);
                }
            } else {
                if cx >= ring {
                    visit(cx - ring, y);
                }
                if ring > 0 && cx + ring < g.nx {
                    visit(cx + ring, y);
                }
            }
        }
        self.exhausted = x0 == 0 && y0 == 0 && x1 == g.nx - 1 && y1 == g.ny - 1;
        // Every agent not yet seen lies outside the searched square of buckets, at least its
        // distance from `q` away (the grid's outer buckets hold everything beyond them, so a side
        // of the square on the grid's border bounds nothing).
        let clear = [
            (x0 > 0).then_some(q.x - (g.min.x + x0 as f64 * g.side)),
            (x1 + 1 < g.nx).then_some(g.min.x + (x1 + 1) as f64 * g.side - q.x),
            (y0 > 0).then_some(q.y - (g.min.y + y0 as f64 * g.side)),
            (y1 + 1 < g.ny).then_some(g.min.y + (y1 + 1) as f64 * g.side - q.y),
        ]
        .into_iter()
        .flatten()
        .fold(f64::INFINITY, f64::min);
        // Less a margin for the rounding of the bucket indices near a bucket's side.
        let clear = (clear - 1e-9 * g.side).max(0.0);
        self.clear2 = clear * clear;
        self.ring += 1;
    }
}

impl Iterator for ByDistance<'_> {
    type Item = (f64, usize);

    fn next(&mut self) -> Option<(f64, usize)> {
        loop {
            if let Some(&Reverse((bits, i))) = self.pending.peek() {
                let d2 = f64::from_bits(bits);
                if self.exhausted || d2 < self.clear2 {
                    self.pending.pop();
                    return Some((d2.sqrt(), i));
                }
            }
            if self.exhausted {
                return None;
            }
            self.search_ring();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn splitmix(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// The grid's neighbours are the brute-force ones, in the same order, for queries at agents,
    /// between them and outside the swarm, on uniform swarms, swarms with a dense patch and swarms
    /// on a coarse lattice (many equal distances).
    #[test]
    fn nearest_matches_brute_force() {
        let mut state = 7;
        let mut checked = 0;
        for case in 0..6 {
            let n = 200 + 150 * case;
            let points: Vec<(Coord<f64>, usize)> = (0..n)
                .map(|i| {
                    let (u, v) = (splitmix(&mut state), splitmix(&mut state));
                    let p = match case % 3 {
                        0 => Coord {
                            x: 10.0 * u,
                            y: 4.0 * v,
                        },
                        1 if i % 3 == 0 => Coord {
                            x: 2.0 + 0.3 * u,
                            y: 1.0 + 0.3 * v,
                        },
                        1 => Coord {
                            x: 10.0 * u,
                            y: 4.0 * v,
                        },
                        _ => Coord {
                            x: (20.0 * u).floor() * 0.5,
                            y: (8.0 * v).floor() * 0.5,
                        },
                    };
                    (p, i)
                })
                .collect();
            let Some(grid) = Grid::new(&points) else {
                assert_ne!(case % 3, 0, "a uniform swarm crowds no bucket");
                continue;
            };
            let mut out = Vec::new();
            for q in 0..60 {
                let p = if q < 40 {
                    points[q * 3].0
                } else {
                    Coord {
                        x: 14.0 * splitmix(&mut state) - 2.0,
                        y: 8.0 * splitmix(&mut state) - 2.0,
                    }
                };
                for k in [1, 5, 16, 40] {
                    grid.nearest(p, k, &mut out);
                    let mut all: Vec<(f64, usize)> = points
                        .iter()
                        .map(|&(a, i)| {
                            let d = a - p;
                            (d.x * d.x + d.y * d.y, i)
                        })
                        .collect();
                    all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                    let want: Vec<(f64, usize)> =
                        all.iter().take(k).map(|&(d2, i)| (d2.sqrt(), i)).collect();
                    assert_eq!(out, want, "case {case}, query {q}, k {k}");
                    checked += 1;
                }
            }
        }
        assert!(checked >= 2 * 60 * 4, "{checked}");
    }

    #[test]
    fn crowded_or_degenerate_swarms_are_declined() {
        let line: Vec<(Coord<f64>, usize)> = (0..100)
            .map(|i| {
                (
                    Coord {
                        x: i as f64,
                        y: 0.0,
                    },
                    i,
                )
            })
            .collect();
        assert!(Grid::new(&line).is_none());
        let mut crowd: Vec<(Coord<f64>, usize)> = (0..100)
            .map(|i| {
                (
                    Coord {
                        x: 1e-6 * i as f64,
                        y: 1e-6 * (i % 7) as f64,
                    },
                    i,
                )
            })
            .collect();
        crowd.push((
            Coord {
                x: 1000.0,
                y: 1000.0,
            },
            100,
        ));
        assert!(Grid::new(&crowd).is_none());
    }
}
