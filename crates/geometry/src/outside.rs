//! The part of a polygon outside a convex region bounded by a hyperbola branch: the cut that the
//! additively weighted GV partition makes where a neighbour's offset is negative (the cell's
//! boundary is then the branch around the neighbour, and the cell lies outside its convex side).
//!
//! The walk is [`clip_convex_in_place`](crate::clip_convex_in_place)'s with the two sides
//! exchanged: vertices outside the blocker are kept, every run of the polygon's boundary inside it
//! is replaced by the blocker's boundary between the crossings, solved exactly on the edges, and
//! flattened to the chord tolerance. The new edges run with the blocker on their right, so along
//! the branch's parameter backwards. Where two kept vertices straddle the blocker's tip, the edge
//! between them crosses it twice and gets an arc of its own.
//!
//! The result is one polygon, correct when the polygon and its complement of the blocker are
//! star-shaped about a common point outside the blocker (consecutive crossings along the polygon's
//! boundary are then consecutive in angle about it): the additively weighted cells are, about
//! their agent (each constraint `‖q − q_j‖ − ‖q − q_i‖ ≥ 2a` holds on an interval of every ray
//! from `q_i`, because the difference never grows along the ray).

use geo::Coord;

use crate::Tolerance;
use crate::clip::{CurveId, CurvedPolygon, EdgeTag, merge_close};
use crate::hyperbola::HyperbolicHalfPlane;
use crate::region::{ConvexRegion, lerp};

/// Reusable buffers for [`clip_outside_in_place`].
#[derive(Debug, Clone, Default)]
pub struct OutsideScratch {
    levels: Vec<f64>,
    arc: Vec<(Coord<f64>, f64)>,
    spare: CurvedPolygon,
}

/// `*poly \ interior(blocker)` in place, new edges tagged `id`: `false` (and `poly` untouched)
/// when the polygon misses the blocker's interior, `true` when it was cut, possibly to nothing.
///
/// The polygon's vertices must be counter-clockwise and the result star-shaped (module docs). An
/// empty blocker removes nothing.
///
/// ```
/// use gvcover_geometry::{ConvexRegion, CurveId, CurvedPolygon, HyperbolicHalfPlane};
/// use gvcover_geometry::{OutsideScratch, Tolerance};
/// use gvcover_geometry::clip_outside_in_place;
/// use geo::Coord;
/// // The branch around (2, 0) with vertex at x = 1.5; the square keeps what lies left of it.
/// let k = HyperbolicHalfPlane::with_alpha(Coord { x: 2.0, y: 0.0 }, Coord { x: 0.0, y: 0.0 }, 0.5);
/// let mut p = CurvedPolygon::rectangle(Coord { x: -1.0, y: -1.0 }, Coord { x: 1.8, y: 1.0 });
/// let tol = Tolerance::for_extent(3.0);
/// assert!(clip_outside_in_place(&mut p, &k, CurveId(1), &tol, &mut OutsideScratch::default()));
/// assert!(p.points.iter().all(|&q| k.level(q) >= -1e-9));
/// assert!(p.area() < 2.8 * 2.0 && p.area() > 2.5 * 2.0);
/// ```
pub fn clip_outside_in_place(
    poly: &mut CurvedPolygon,
    blocker: &HyperbolicHalfPlane,
    id: CurveId,
    tol: &Tolerance,
    scratch: &mut OutsideScratch,
) -> bool {
    if poly.is_empty() || blocker.is_empty() {
        return false;
    }
    // The blocker lies in the half-plane `x ≤ −α` of its own frame: vertices all beyond it put the
    // whole polygon beyond it.
    let vertex = -blocker.alpha();
    if poly.points.iter().all(|&p| blocker.to_local(p).x > vertex) {
        return false;
    }
    let levels = &mut scratch.levels;
    levels.clear();
    levels.extend(poly.points.iter().map(|&p| blocker.level(p)));
    if levels.iter().any(|l| l.is_nan()) {
        poly.points.clear();
        poly.edges.clear();
        return true;
    }
    let n = poly.points.len();
    let mut spare = std::mem::take(&mut scratch.spare);
    spare.points.clear();
    spare.edges.clear();
    let mut walk = Walk {
        out: spare,
        arc: std::mem::take(&mut scratch.arc),
        pending: None,
        first_entry: None,
        cut: false,
    };
    for k in 0..n {
        let (a, b) = (poly.points[k], poly.points[(k + 1) % n]);
        let (la, lb) = (levels[k], levels[(k + 1) % n]);
        let tag = poly.edges[k];
        let kept_a = la > 0.0;
        let kept_b = lb > 0.0;
        if !kept_a && !kept_b {
            // The blocker is convex: it holds the segment between two of its points.
            walk.cut = true;
            continue;
        }
        let straddles =
            kept_a && kept_b && blocker.to_local(a).x.min(blocker.to_local(b).x) <= vertex;
        let cross = if kept_a != kept_b || straddles {
            blocker.crossings(a, b, la, lb)
        } else {
            crate::region::Crossings::NONE
        };
        match (kept_a, cross.as_slice()) {
            (true, []) => walk.push(a, tag),
            (true, [s]) => {
                walk.push(a, tag.sub(0.0, *s));
                walk.exit(lerp(a, b, *s), blocker);
            }
            (true, [s0, s1]) => {
                walk.push(a, tag.sub(0.0, *s0));
                walk.exit(lerp(a, b, *s0), blocker);
                walk.entry(lerp(a, b, *s1), tag.sub(*s1, 1.0), blocker, id, tol);
            }
            (false, [s]) => walk.entry(lerp(a, b, *s), tag.sub(*s, 1.0), blocker, id, tol),
            _ => {}
        }
    }
    if !walk.cut {
        scratch.spare = walk.out;
        scratch.arc = walk.arc;
        return false;
    }
    if let (Some((idx, t_exit)), Some(t_entry)) = (walk.pending.take(), walk.first_entry) {
        // The last exit's arc wraps to the first entry, the first point pushed.
        let to = walk.out.points[0];
        walk.arc_to(idx, t_exit, to, t_entry, blocker, id, tol);
    }
    let mut out = walk.out;
    merge_close(&mut out, tol.merge_m);
    if out.points.len() < 3 || out.area() <= tol.sliver_m2 {
        out.points.clear();
        out.edges.clear();
    }
    scratch.arc = walk.arc;
    scratch.spare = std::mem::replace(poly, out);
    true
}

/// The polygon being assembled; an exit (into the blocker) waits for its arc until the next entry.
struct Walk {
    out: CurvedPolygon,
    arc: Vec<(Coord<f64>, f64)>,
    pending: Option<(usize, f64)>,
    first_entry: Option<f64>,
    /// Whether anything of the polygon was removed.
    cut: bool,
}

impl Walk {
    fn push(&mut self, p: Coord<f64>, tag: EdgeTag) {
        self.out.points.push(p);
        self.out.edges.push(tag);
    }

    fn exit(&mut self, p: Coord<f64>, blocker: &HyperbolicHalfPlane) {
        self.cut = true;
        self.push(p, EdgeTag::STRAIGHT);
        self.pending = Some((self.out.points.len() - 1, blocker.param(p)));
    }

    fn entry(
        &mut self,
        p: Coord<f64>,
        tag: EdgeTag,
        blocker: &HyperbolicHalfPlane,
        id: CurveId,
        tol: &Tolerance,
    ) {
        self.cut = true;
        let t_entry = blocker.param(p);
        match self.pending.take() {
            Some((idx, t_exit)) => self.arc_to(idx, t_exit, p, t_entry, blocker, id, tol),
            None => self.first_entry = Some(t_entry),
        }
        self.push(p, tag);
    }

    /// The arc from the exit point at `idx` (parameter `t_exit`) back along the branch to the
    /// entry point `to` (parameter `t_entry ≤ t_exit`).
    #[allow(clippy::too_many_arguments)]
    fn arc_to(
        &mut self,
        idx: usize,
        t_exit: f64,
        to: Coord<f64>,
        t_entry: f64,
        blocker: &HyperbolicHalfPlane,
        id: CurveId,
        tol: &Tolerance,
    ) {
        let from = self.out.points[idx];
        let gap = to - from;
        if gap.x * gap.x + gap.y * gap.y <= tol.merge_m * tol.merge_m
            || t_entry >= t_exit
            || blocker.is_straight()
        {
            self.out.edges[idx] = EdgeTag {
                curve: id,
                t0: t_exit,
                t1: t_entry.min(t_exit),
            };
            return;
        }
        let mut arc = std::mem::take(&mut self.arc);
        arc.clear();
        blocker.flatten_arc(t_entry, t_exit, tol, &mut arc);
        // The new points go in after `idx`, which is the last point so far unless this is the
        // arc that wraps to the first entry (then `idx` is still last: nothing follows an exit
        // but its arc).
        let mut t_prev = t_exit;
        let mut at = idx;
        for &(p, t) in arc.iter().rev() {
            self.out.edges[at] = EdgeTag {
                curve: id,
                t0: t_prev,
                t1: t,
            };
            self.out.points.push(p);
            self.out.edges.push(EdgeTag::STRAIGHT);
            at = self.out.points.len() - 1;
            t_prev = t;
        }
        self.out.edges[at] = EdgeTag {
            curve: id,
            t0: t_prev,
            t1: t_entry,
        };
        self.arc = arc;
    }
}
