//! `keep_in_region`: after every step, each agent's horizontal uncertainty disk lies within `Ω`
//! and outside its holes (the no-fly zones), and so did the straight path of the step.
//!
//! For an agent that moved from `q_old` (whose disk of radius `r` is allowed) to `q_new`:
//!
//! 1. **Projection.** While `q` is closer than `r` to the boundary of `Ω` (outer ring or a hole)
//!    or outside `Ω`, it is moved to `b + r·n`, `b` the nearest boundary point and `n` the unit
//!    vector from `b` toward the allowed side (a few passes resolve concave corners; if they do
//!    not, the agent stays at `q_old`).
//! 2. **The path.** The segment from `q_old` to the projected point must keep the distance `r`
//!    from every boundary edge; if it does not (a step across a hole's corner), the largest
//!    allowed fraction of the segment is found by bisection (the clearance of a growing segment
//!    only shrinks, so the allowed fractions form an interval).
//!
//! An agent whose start is not allowed (a scenario's start inside a hole) is projected without
//! the path check, so it enters the allowed set at its first step. Only the ground position is
//! changed; altitude and camera angles are the stepper's. All comparisons carry the slack of the
//! tolerance's `merge_m`.

use gvcover_geometry::{Coord, Region, Tolerance, segments_intersect};

/// The allowed set of [`keep_in_region`](self) for one region (module docs).
///
/// ```
/// use gvcover_control::KeepIn;
/// use gvcover_control::prelude::*;
/// // A 10 m square with a no-fly square [4, 6]² in the middle.
/// let region = Region::from_rings(
///     &[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]],
///     &[&[[4.0, 4.0], [6.0, 4.0], [6.0, 6.0], [4.0, 6.0]]],
/// ).unwrap();
/// let keep_in = KeepIn::new(&region, &Tolerance::for_region(&region));
/// assert!(keep_in.allows(Coord { x: 3.0, y: 5.0 }, 0.5));
/// assert!(!keep_in.allows(Coord { x: 3.6, y: 5.0 }, 0.5)); // the disk reaches into the hole
/// assert!(!keep_in.allows(Coord { x: 5.0, y: 5.0 }, 0.0));
/// // A step into the hole ends with the disk touching its side.
/// let end = keep_in.constrain(Coord { x: 2.0, y: 5.0 }, Coord { x: 4.5, y: 5.2 }, 0.5);
/// assert!((end.x - 3.5).abs() < 1e-6 && (end.y - 5.2).abs() < 1e-12, "{end:?}");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct KeepIn {
    region: Region,
    /// Every edge of the outer ring and the holes.
    edges: Vec<(Coord<f64>, Coord<f64>)>,
    slack_m: f64,
}

/// How many projection passes resolve a concave corner.
const PASSES: usize = 8;
/// Bisection steps on the path (a fraction of 2⁻⁴⁰ of the step).
const BISECTIONS: usize = 40;

fn sub(a: Coord<f64>, b: Coord<f64>) -> Coord<f64> {
    Coord {
        x: a.x - b.x,
        y: a.y - b.y,
    }
}

/// The nearest point of segment `ab` to `p`.
fn nearest_on_segment(p: Coord<f64>, a: Coord<f64>, b: Coord<f64>) -> Coord<f64> {
    let v = sub(b, a);
    let vv = v.x * v.x + v.y * v.y;
    let s = if vv > 0.0 {
        (((p.x - a.x) * v.x + (p.y - a.y) * v.y) / vv).clamp(0.0, 1.0)
    } else {
        0.0
    };
    Coord {
        x: a.x + s * v.x,
        y: a.y + s * v.y,
    }
}

fn dist(a: Coord<f64>, b: Coord<f64>) -> f64 {
    (a.x - b.x).hypot(a.y - b.y)
}

fn segment_distance(a: Coord<f64>, b: Coord<f64>, c: Coord<f64>, d: Coord<f64>) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    dist(a, nearest_on_segment(a, c, d))
        .min(dist(b, nearest_on_segment(b, c, d)))
        .min(dist(c, nearest_on_segment(c, a, b)))
        .min(dist(d, nearest_on_segment(d, a, b)))
}

impl KeepIn {
    /// The allowed set of `region` (its outer ring and holes), with the slack of `tol.merge_m`.
    pub fn new(region: &Region, tol: &Tolerance) -> Self {
        let p = region.polygon();
        let mut edges = Vec::new();
        for ring in std::iter::once(p.exterior()).chain(p.interiors()) {
            for w in ring.0.windows(2) {
                edges.push((w[0], w[1]));
            }
        }
        Self {
            region: region.clone(),
            edges,
            slack_m: tol.merge_m,
        }
    }

    /// The nearest boundary point to `p` and its distance.
    fn nearest(&self, p: Coord<f64>) -> (Coord<f64>, f64) {
        let mut best = (p, f64::INFINITY);
        for &(a, b) in &self.edges {
            let q = nearest_on_segment(p, a, b);
            let d = dist(p, q);
            if d < best.1 {
                best = (q, d);
            }
        }
        best
    }

    /// Whether the disk of radius `r` at `p` lies in `Ω` and outside its holes.
    pub fn allows(&self, p: Coord<f64>, r: f64) -> bool {
        self.region.contains(p) && self.nearest(p).1 >= r - self.slack_m
    }

    /// Whether the disk of radius `r` moving straight from `a` to `b` stays allowed (`a` allowed).
    fn path_allowed(&self, a: Coord<f64>, b: Coord<f64>, r: f64) -> bool {
        self.allows(b, r)
            && self
                .edges
                .iter()
                .all(|&(c, d)| segment_distance(a, b, c, d) >= r - self.slack_m)
    }

    /// `p` moved onto the allowed set (step 1 of the module docs), or `None`.
    fn project(&self, p: Coord<f64>, r: f64) -> Option<Coord<f64>> {
        let mut q = p;
        for _ in 0..PASSES {
            if self.allows(q, r) {
                return Some(q);
            }
            let (b, d) = self.nearest(q);
            if !(d > 0.0) {
                return None;
            }
            let inside = self.region.contains(q);
            let toward = if inside { sub(q, b) } else { sub(b, q) };
            // A little beyond r, so that rounding leaves the point allowed.
            let reach = r + 2.0 * self.slack_m;
            q = Coord {
                x: b.x + toward.x / d * reach,
                y: b.y + toward.y / d * reach,
            };
        }
        self.allows(q, r).then_some(q)
    }

    /// Where an agent of horizontal uncertainty `r` that moved from `old` to `new` ends up
    /// (module docs).
    pub fn constrain(&self, old: Coord<f64>, new: Coord<f64>, r: f64) -> Coord<f64> {
        if !self.allows(old, r) {
            return self.project(new, r).unwrap_or(new);
        }
        let Some(target) = self.project(new, r) else {
            return old;
        };
        self.shorten(old, target, r)
    }

    /// The farthest point of the straight move from `old` to `target` up to which the disk of
    /// radius `r` stays allowed (step 2 of the module docs, without the projection): `target`
    /// when the whole path is allowed, and when `old` itself is not (there is no allowed start
    /// to keep).
    pub fn shorten(&self, old: Coord<f64>, target: Coord<f64>, r: f64) -> Coord<f64> {
        if !self.allows(old, r) {
            return target;
        }
        if self.path_allowed(old, target, r) {
            return target;
        }
        let at = |s: f64| Coord {
            x: old.x + s * (target.x - old.x),
            y: old.y + s * (target.y - old.y),
        };
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if self.path_allowed(old, at(mid), r) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        at(lo)
    }
}
