//! State carried from one PTZ evaluation to the next: agents move little between control steps,
//! so the neighbour structure of one step still answers the next.
//!
//! The quality partition finds the pairs of overlapping guaranteed footprints from their bounding
//! boxes (then confirms each by exact convex intersection). A [`PtzReuse`] keeps, for every
//! agent, a *reference box*: its footprint's box grown by [`GROWTH`] times its larger side, and
//! the pairs whose reference boxes meet (from an R-tree built once). As long as every footprint's
//! box stays within its reference box, the pairs whose boxes meet are among those candidates
//! (two boxes that meet lie in two reference boxes that meet), so the candidates filtered by the
//! boxes' own overlap are exactly the pairs a fresh R-tree would give, in the same order; when
//! some box has left its reference box, the references are rebuilt from the current boxes.
//!
//! **Invariant:** the cache changes no result. An evaluation with a [`PtzReuse`] in any state
//! (fresh, carried from an unrelated swarm, of another size) is bit for bit the evaluation
//! without one ([`evaluate_ptz`](crate::evaluate_ptz)); only the work differs. The stepper of the
//! control crate carries one from step to step.

use gvcover_geometry::{Density, Region, Tolerance};
use gvcover_sensing::PtzCamera;
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{AABB, RTree};

use crate::{Evaluation, PartitionError, PtzAgent};

/// How far a reference box reaches beyond the footprint's box on every side, as a fraction of
/// the box's larger side.
pub const GROWTH: f64 = 0.25;

/// The candidate pairs of overlapping footprints carried between evaluations (module docs).
///
/// ```
/// use gvcover_partition::prelude::*;
/// use gvcover_partition::{PtzReuse, evaluate_ptz_reusing};
/// let region = Region::rect([0.0, 0.0], [6.0, 6.0]).unwrap();
/// let tol = Tolerance::for_region(&region);
/// let camera = PtzCamera::new(PtzLimits::paper());
/// let agent = |x: f64| PtzAgent::new(PtzPose::from_degrees([x, 3.0, 1.0], 0.0, 0.0, 20.0), Uncertainty::new(0.05, 0.05));
/// let mut reuse = PtzReuse::default();
/// let first = evaluate_ptz_reusing(&region, &Density::Uniform, &camera, &[agent(2.8), agent(3.2)], &tol, &mut reuse).unwrap();
/// // Moved a little: the pairs of the first evaluation answer the second.
/// let moved = [agent(2.81), agent(3.2)];
/// let second = evaluate_ptz_reusing(&region, &Density::Uniform, &camera, &moved, &tol, &mut reuse).unwrap();
/// assert_eq!((reuse.rebuilds(), reuse.reuses()), (1, 1));
/// assert_eq!(second, evaluate_ptz(&region, &Density::Uniform, &camera, &moved, &tol).unwrap());
/// assert!(first.h > 0.0);
/// ```
#[derive(Debug, Clone)]
pub struct PtzReuse {
    pairs: PairCache,
}

impl PtzReuse {
    /// How many evaluations rebuilt the candidate pairs (the first one, and every one after which
    /// a footprint's box had left its reference box).
    pub fn rebuilds(&self) -> u64 {
        self.pairs.rebuilds
    }

    /// How many evaluations took their candidate pairs from an earlier one.
    pub fn reuses(&self) -> u64 {
        self.pairs.reuses
    }
}

/// [`evaluate_ptz`](crate::evaluate_ptz) with the state `reuse` carried from earlier evaluations
/// (of any swarm), which it updates: the same result bit for bit, with less work when the
/// footprints have moved little since.
pub fn evaluate_ptz_reusing(
    region: &Region,
    density: &Density,
    camera: &PtzCamera,
    agents: &[PtzAgent],
    tol: &Tolerance,
    reuse: &mut PtzReuse,
) -> Result<Evaluation, PartitionError> {
    crate::evaluate::evaluate_ptz_with_pairs(region, density, camera, agents, tol, &mut reuse.pairs)
}

/// Reference boxes and the candidate pairs among them.
#[derive(Debug, Clone, Default)]
pub(crate) struct PairCache {
    /// Each agent's reference box (`None` for an agent that had no box when it was built).
    reference: Vec<Option<AABB<[f64; 2]>>>,
    /// For each agent `i`, the agents `j > i` whose reference boxes meet its own, increasing.
    candidates: Vec<Vec<usize>>,
    /// How far the reference boxes reach beyond the boxes ([`GROWTH`]; `0` for one evaluation).
    growth: f64,
    rebuilds: u64,
    reuses: u64,
}

impl PairCache {
    /// A cache for one evaluation: reference boxes equal to the boxes (no growth).
    pub(crate) fn one_shot() -> Self {
        Self::default()
    }

    /// A cache meant to be carried: reference boxes grown by [`GROWTH`].
    fn carried() -> Self {
        Self {
            growth: GROWTH,
            ..Self::default()
        }
    }

    /// For every agent `i`, the agents `j > i` whose boxes meet `boxes[i]` (closed boxes, as the
    /// R-tree's `locate_in_envelope_intersecting` tests them), increasing.
    pub(crate) fn pairs(&mut self, boxes: &[Option<AABB<[f64; 2]>>]) -> Vec<Vec<usize>> {
        if self.holds(boxes) {
            self.reuses += 1;
        } else {
            self.rebuild(boxes);
        }
        boxes
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let Some(b) = b else { return Vec::new() };
                self.candidates[i]
                    .iter()
                    .copied()
                    .filter(|&j| boxes[j].is_some_and(|o| meet(b, &o)))
                    .collect()
            })
            .collect()
    }

    /// Whether every box lies in its agent's reference box.
    fn holds(&self, boxes: &[Option<AABB<[f64; 2]>>]) -> bool {
        self.reference.len() == boxes.len()
            && self.reference.iter().zip(boxes).all(|(r, b)| match (r, b) {
                (_, None) => true,
                (Some(r), Some(b)) => inside(b, r),
                (None, Some(_)) => false,
            })
    }

    fn rebuild(&mut self, boxes: &[Option<AABB<[f64; 2]>>]) {
        let growth = self.growth;
        self.reference = boxes.iter().map(|b| b.map(|b| grown(&b, growth))).collect();
        let tree = RTree::bulk_load(
            self.reference
                .iter()
                .enumerate()
                .filter_map(|(i, b)| b.map(|b| GeomWithData::new(Rectangle::from_aabb(b), i)))
                .collect(),
        );
        self.candidates = self
            .reference
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let Some(r) = r else { return Vec::new() };
                let mut js: Vec<usize> = tree
                    .locate_in_envelope_intersecting(*r)
                    .map(|e| e.data)
                    .filter(|&j| j > i)
                    .collect();
                js.sort_unstable();
                js
            })
            .collect();
        self.rebuilds += 1;
    }
}

impl Default for PtzReuse {
    fn default() -> Self {
        Self {
            pairs: PairCache::carried(),
        }
    }
}

/// Whether two closed boxes meet.
fn meet(a: &AABB<[f64; 2]>, b: &AABB<[f64; 2]>) -> bool {
    let (al, au, bl, bu) = (a.lower(), a.upper(), b.lower(), b.upper());
    al[0] <= bu[0] && bl[0] <= au[0] && al[1] <= bu[1] && bl[1] <= au[1]
}

/// Whether box `a` lies in box `r`.
fn inside(a: &AABB<[f64; 2]>, r: &AABB<[f64; 2]>) -> bool {
    let (al, au, rl, ru) = (a.lower(), a.upper(), r.lower(), r.upper());
    rl[0] <= al[0] && rl[1] <= al[1] && au[0] <= ru[0] && au[1] <= ru[1]
}

/// `b` grown by `growth` times its larger side on every side (`b` itself for no growth).
fn grown(b: &AABB<[f64; 2]>, growth: f64) -> AABB<[f64; 2]> {
    if growth == 0.0 {
        return *b;
    }
    let (l, u) = (b.lower(), b.upper());
    let d = growth * (u[0] - l[0]).max(u[1] - l[1]);
    AABB::from_corners([l[0] - d, l[1] - d], [u[0] + d, u[1] + d])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b(x0: f64, y0: f64, x1: f64, y1: f64) -> Option<AABB<[f64; 2]>> {
        Some(AABB::from_corners([x0, y0], [x1, y1]))
    }

    /// The pairs from carried references are the pairs of a fresh build, before and after the
    /// boxes move within and beyond their references.
    #[test]
    fn carried_pairs_are_the_fresh_pairs() {
        let mut boxes: Vec<Option<AABB<[f64; 2]>>> = (0..40)
            .map(|k| {
                let x = (k % 8) as f64 * 0.9;
                let y = (k / 8) as f64 * 0.9;
                if k == 13 {
                    None
                } else {
                    b(x, y, x + 1.0, y + 1.0)
                }
            })
            .collect();
        let mut carried = PtzReuse::default();
        for step in 0..12 {
            let fresh = PairCache::one_shot().pairs(&boxes);
            assert_eq!(carried.pairs.pairs(&boxes), fresh, "step {step}");
            assert!(fresh.iter().map(Vec::len).sum::<usize>() > 40);
            // Small moves, then one jump beyond the reference box.
            for (k, bx) in boxes.iter_mut().enumerate() {
                if let Some(r) = bx {
                    let dx = if step == 6 && k == 5 {
                        3.0
                    } else {
                        0.02 * (k % 3) as f64
                    };
                    *r = AABB::from_corners(
                        [r.lower()[0] + dx, r.lower()[1]],
                        [r.upper()[0] + dx, r.upper()[1] + 0.01],
                    );
                }
            }
        }
        assert!(
            carried.reuses() >= 8 && carried.rebuilds() >= 2,
            "{carried:?}"
        );
    }
}
