//! Convex polygons that remember which curve each edge came from, and their exact clipping by
//! convex curved regions.
//!
//! Written by hand: no well-kept crate clips by a *curve*. Boolean-operation crates (geo's
//! i_overlay) only take polygons, so a hyperbola or an ellipse would have to be sampled into a long
//! polygon first (over the whole window, snapped to an integer grid). Here the crossings of every
//! polygon edge with the curve are solved exactly, and only the arcs between crossings are
//! flattened, to the chord tolerance. The output keeps, for every edge, the curve and the curve
//! parameters it approximates, which the coverage gradients need.

use geo::{Coord, LineString, Polygon};

use crate::Tolerance;
use crate::region::{ConvexRegion, Crossings, lerp};

/// Identifies the curve an edge approximates; [`CurveId::NONE`] for edges that are exactly straight
/// parts of the input polygon.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct CurveId(pub u32);

impl CurveId {
    /// Not on any tagged curve.
    pub const NONE: Self = Self(u32::MAX);
}

/// Where an edge of a [`CurvedPolygon`] comes from: a chord of curve `curve` between parameters
/// `t0` and `t1` (or a straight edge, `curve == CurveId::NONE`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EdgeTag {
    /// The curve the edge approximates.
    pub curve: CurveId,
    /// Curve parameter at the edge's start.
    pub t0: f64,
    /// Curve parameter at the edge's end.
    pub t1: f64,
}

impl EdgeTag {
    /// A straight edge.
    pub const STRAIGHT: Self = Self {
        curve: CurveId::NONE,
        t0: 0.0,
        t1: 0.0,
    };

    pub(crate) fn sub(self, s0: f64, s1: f64) -> Self {
        let dt = self.t1 - self.t0;
        Self {
            curve: self.curve,
            t0: self.t0 + s0 * dt,
            t1: self.t0 + s1 * dt,
        }
    }
}

/// A convex polygon, counter-clockwise, whose edge `k` runs from `points[k]` to `points[k + 1]`
/// (cyclically) and approximates the part of curve `edges[k].curve` described by `edges[k]`.
///
/// An empty polygon (no points) is the empty set.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CurvedPolygon {
    /// Vertices, counter-clockwise, without a repeated closing vertex.
    pub points: Vec<Coord<f64>>,
    /// One tag per edge.
    pub edges: Vec<EdgeTag>,
}

impl CurvedPolygon {
    /// The empty set.
    pub fn empty() -> Self {
        Self::default()
    }

    /// Whether the polygon is empty.
    pub fn is_empty(&self) -> bool {
        self.points.len() < 3
    }

    /// A convex polygon from counter-clockwise vertices, all edges straight.
    ///
    /// Clockwise input is reversed; the caller promises convexity.
    pub fn from_convex_ring(points: &[Coord<f64>]) -> Self {
        let mut pts: Vec<Coord<f64>> = points.to_vec();
        if pts.len() > 1 && pts.first() == pts.last() {
            pts.pop();
        }
        if signed_area(&pts) < 0.0 {
            pts.reverse();
        }
        let edges = vec![EdgeTag::STRAIGHT; pts.len()];
        let mut poly = Self { points: pts, edges };
        if poly.points.len() < 3 {
            poly = Self::empty();
        }
        poly
    }

    /// An axis-aligned rectangle.
    pub fn rectangle(min: Coord<f64>, max: Coord<f64>) -> Self {
        let mut poly = Self::empty();
        poly.set_rectangle(min, max);
        poly
    }

    /// Makes this polygon [`CurvedPolygon::rectangle`]`(min, max)`, reusing its buffers.
    pub fn set_rectangle(&mut self, min: Coord<f64>, max: Coord<f64>) {
        self.points.clear();
        self.points.extend_from_slice(&[
            min,
            Coord { x: max.x, y: min.y },
            max,
            Coord { x: min.x, y: max.y },
        ]);
        if signed_area(&self.points) < 0.0 {
            self.points.reverse();
        }
        self.edges.clear();
        self.edges.resize(4, EdgeTag::STRAIGHT);
    }

    /// Makes this polygon the empty set, keeping its buffers.
    pub fn clear(&mut self) {
        self.points.clear();
        self.edges.clear();
    }

    /// Makes this polygon a copy of `other`, reusing its buffers.
    pub fn set_from(&mut self, other: &CurvedPolygon) {
        self.points.clone_from(&other.points);
        self.edges.clone_from(&other.edges);
    }

    /// The whole boundary of a bounded region, flattened to `tol`, with every edge tagged `id`.
    ///
    /// Unbounded or empty regions give the empty polygon.
    pub fn from_region<R: ConvexRegion + ?Sized>(region: &R, id: CurveId, tol: &Tolerance) -> Self {
        let Some((arc, period)) = boundary_knots(region, tol) else {
            return Self::empty();
        };
        // Two exact-size collections rather than pushes: this runs for every footprint of every
        // evaluation, and the pushes' capacity checks cost more than the copies.
        let points = arc.iter().map(|&(p, _)| p).collect();
        let ends = arc[1..]
            .iter()
            .map(|&(_, t)| t)
            .chain(std::iter::once(period));
        let edges = arc
            .iter()
            .zip(ends)
            .map(|(&(_, t0), t1)| EdgeTag { curve: id, t0, t1 })
            .collect();
        Self { points, edges }
    }

    /// The area (the polygon is counter-clockwise, so it is non-negative).
    pub fn area(&self) -> f64 {
        signed_area(&self.points).max(0.0)
    }

    /// As a `geo` polygon (closed ring, counter-clockwise, no holes).
    pub fn to_polygon(&self) -> Polygon<f64> {
        closed_polygon(&self.points)
    }

    /// The axis-aligned bounding box `(min, max)`, or `None` when empty.
    pub fn bounds(&self) -> Option<(Coord<f64>, Coord<f64>)> {
        if self.is_empty() {
            return None;
        }
        ring_bounds(&self.points)
    }
}

/// The vertices of [`CurvedPolygon::from_region`] without its edge tags: the flattened boundary
/// of a bounded region as a counter-clockwise ring without a closing vertex (empty for an
/// unbounded or empty region).
pub fn flattened_ring<R: ConvexRegion + ?Sized>(region: &R, tol: &Tolerance) -> Vec<Coord<f64>> {
    boundary_knots(region, tol).map_or_else(Vec::new, |(arc, _)| {
        arc.into_iter().map(|(p, _)| p).collect()
    })
}

/// Flattening knots: points with their curve parameters.
type Knots = Vec<(Coord<f64>, f64)>;

/// The knots (point, parameter) of a bounded region's whole flattened boundary from parameter
/// `0`, and the period; `None` for an unbounded or empty region.
fn boundary_knots<R: ConvexRegion + ?Sized>(region: &R, tol: &Tolerance) -> Option<(Knots, f64)> {
    let period = region.period()?;
    if region.is_empty() {
        return None;
    }
    let mut arc = vec![(region.point(0.0), 0.0)];
    // At least four pieces, so that the turning bound sees arcs shorter than half a turn.
    for k in 0..4 {
        let (t0, t1) = (period * k as f64 / 4.0, period * (k + 1) as f64 / 4.0);
        region.flatten_arc(t0, t1, tol, &mut arc);
        if k == 0 {
            // The other quarters usually take as many knots (an ellipse's do): room for them at
            // once rather than a reallocation, and a copy, per quarter.
            arc.reserve(3 * arc.len() + 3);
        }
        if k < 3 {
            arc.push((region.point(t1), t1));
        }
    }
    Some((arc, period))
}

/// The axis-aligned bounding box `(min, max)` of some points, `None` for none. Coordinates that
/// are NaN are skipped (as `f64::min` skips them), unless every point has one.
///
/// By comparisons rather than `f64::min`/`f64::max`, whose NaN rules cost a few instructions per
/// coordinate and keep the loop from vectorising: with a pass over every footprint ring in the
/// partition's pair search and convex intersections, the bounds took about 5 % of a PTZ step.
///
/// ```
/// use gvcover_geometry::{Coord, ring_bounds};
/// let pts = [Coord { x: 1.0, y: -2.0 }, Coord { x: f64::NAN, y: 5.0 }, Coord { x: -3.0, y: 0.5 }];
/// assert_eq!(ring_bounds(&pts), Some((Coord { x: -3.0, y: -2.0 }, Coord { x: 1.0, y: 5.0 })));
/// assert_eq!(ring_bounds(&[]), None);
/// ```
pub fn ring_bounds(points: &[Coord<f64>]) -> Option<(Coord<f64>, Coord<f64>)> {
    let first = *points.first()?;
    let (mut lo, mut hi) = (
        Coord {
            x: f64::INFINITY,
            y: f64::INFINITY,
        },
        Coord {
            x: f64::NEG_INFINITY,
            y: f64::NEG_INFINITY,
        },
    );
    for p in points {
        lo.x = if p.x < lo.x { p.x } else { lo.x };
        lo.y = if p.y < lo.y { p.y } else { lo.y };
        hi.x = if p.x > hi.x { p.x } else { hi.x };
        hi.y = if p.y > hi.y { p.y } else { hi.y };
    }
    // A coordinate that is NaN at every point: the first point's, as the `f64::min` fold gives.
    if !(lo.x <= hi.x) {
        (lo.x, hi.x) = (first.x, first.x);
    }
    if !(lo.y <= hi.y) {
        (lo.y, hi.y) = (first.y, first.y);
    }
    Some((lo, hi))
}

/// A ring given without its closing vertex as a `geo` polygon without holes (closed, so that `geo`
/// does not add the vertex itself; empty for an empty ring).
pub fn closed_polygon(ring: &[Coord<f64>]) -> Polygon<f64> {
    // Room for the closing vertex from the start: a copy and a push would copy the ring twice.
    let mut points = Vec::with_capacity(ring.len() + 1);
    points.extend_from_slice(ring);
    if let Some(&first) = ring.first() {
        points.push(first);
    }
    Polygon::new(LineString::new(points), vec![])
}

/// Twice-signed shoelace area of a ring given without its closing vertex, halved.
pub fn signed_area(points: &[Coord<f64>]) -> f64 {
    let n = points.len();
    if n < 3 {
        return 0.0;
    }
    let o = points[0];
    let mut s = 0.0;
    for k in 1..n - 1 {
        let (a, b) = (points[k] - o, points[k + 1] - o);
        s += a.x * b.y - a.y * b.x;
    }
    0.5 * s
}

/// `poly ∩ region`, for a convex `poly` and a convex region, with new boundary arcs tagged `id`.
///
/// The result is convex. Edge crossings are solved exactly; arcs of the region's boundary between
/// an exit and the next entry are flattened to `tol`. When the region lies wholly inside the
/// polygon, the result is the region's whole flattened boundary.
///
/// ```
/// use gvcover_geometry::{clip_convex, CurveId, CurvedPolygon, Ellipse, Tolerance};
/// use geo::Coord;
/// let square = CurvedPolygon::rectangle(Coord { x: 0.0, y: 0.0 }, Coord { x: 2.0, y: 2.0 });
/// let disk = Ellipse::circle(Coord { x: 2.0, y: 2.0 }, 1.0);
/// let quarter = clip_convex(&square, &disk, CurveId(0), &Tolerance::for_extent(2.0));
/// assert!((quarter.area() - std::f64::consts::FRAC_PI_4).abs() < 1e-4);
/// ```
pub fn clip_convex<R: ConvexRegion + ?Sized>(
    poly: &CurvedPolygon,
    region: &R,
    id: CurveId,
    tol: &Tolerance,
) -> CurvedPolygon {
    let mut levels = Vec::new();
    clip_convex_if_cut(poly, region, id, tol, &mut levels).unwrap_or_else(|| poly.clone())
}

/// [`clip_convex`] without the copy when nothing is cut: `None` when `poly` lies wholly in the
/// region (the intersection is `poly` itself), the intersection otherwise. `levels` is scratch
/// space, reused between calls so that the common uncut case does not allocate.
pub fn clip_convex_if_cut<R: ConvexRegion + ?Sized>(
    poly: &CurvedPolygon,
    region: &R,
    id: CurveId,
    tol: &Tolerance,
    levels: &mut Vec<f64>,
) -> Option<CurvedPolygon> {
    if poly.is_empty() || region.is_empty() {
        return Some(CurvedPolygon::empty());
    }
    levels.clear();
    levels.extend(poly.points.iter().map(|&p| region.level(p)));
    if levels.iter().any(|l| l.is_nan()) {
        return Some(CurvedPolygon::empty());
    }
    if levels.iter().all(|&l| l <= 0.0) {
        return None;
    }
    let mut arc = Vec::new();
    Some(cut(
        poly,
        region,
        id,
        tol,
        levels,
        Vec::new(),
        Vec::new(),
        &mut arc,
    ))
}

/// Reusable buffers for [`clip_convex_in_place`]: the vertex levels, the points of a new arc, and
/// the polygon that the next cut is written into (the previous polygon's buffers).
#[derive(Debug, Clone, Default)]
pub struct ClipScratch {
    levels: Vec<f64>,
    arc: Vec<(Coord<f64>, f64)>,
    spare: CurvedPolygon,
}

/// `*poly ∩ region` ([`clip_convex`]) in place, without allocating once the scratch buffers have
/// grown: returns `false` (and leaves `poly` as it is) when `poly` lies wholly in the region,
/// `true` when it was cut (possibly to the empty set). The cut is written into the scratch's spare
/// polygon, which then swaps with `poly`, so a sequence of clips reuses two sets of buffers.
// Out of line: inlined into the GV partition's neighbour loop it took 8 % more instructions there
// (callgrind, 1,000 agents), the loop's own registers and the clip's competing.
#[inline(never)]
pub fn clip_convex_in_place<R: ConvexRegion + ?Sized>(
    poly: &mut CurvedPolygon,
    region: &R,
    id: CurveId,
    tol: &Tolerance,
    scratch: &mut ClipScratch,
) -> bool {
    if poly.is_empty() || region.is_empty() {
        poly.points.clear();
        poly.edges.clear();
        return true;
    }
    let levels = &mut scratch.levels;
    levels.clear();
    levels.extend(poly.points.iter().map(|&p| region.level(p)));
    if levels.iter().any(|l| l.is_nan()) {
        poly.points.clear();
        poly.edges.clear();
        return true;
    }
    if levels.iter().all(|&l| l <= 0.0) {
        return false;
    }
    let spare = std::mem::take(&mut scratch.spare);
    let out = cut(
        poly,
        region,
        id,
        tol,
        &scratch.levels,
        spare.points,
        spare.edges,
        &mut scratch.arc,
    );
    scratch.spare = std::mem::replace(poly, out);
    true
}

/// The cut of [`clip_convex`] once the vertex levels are known and some vertex is outside.
#[allow(clippy::too_many_arguments)]
fn cut<R: ConvexRegion + ?Sized>(
    poly: &CurvedPolygon,
    region: &R,
    id: CurveId,
    tol: &Tolerance,
    levels: &[f64],
    points: Vec<Coord<f64>>,
    edges: Vec<EdgeTag>,
    arc: &mut Vec<(Coord<f64>, f64)>,
) -> CurvedPolygon {
    let n = poly.points.len();
    let mut out = Builder::reusing(n, points, edges, std::mem::take(arc));
    for k in 0..n {
        let (a, b) = (poly.points[k], poly.points[(k + 1) % n]);
        let (la, lb) = (levels[k], levels[(k + 1) % n]);
        let tag = poly.edges[k];
        // A convex region holds the segment between two of its points: no crossing to solve.
        let cross = if la <= 0.0 && lb <= 0.0 {
            Crossings::NONE
        } else {
            region.crossings(a, b, la, lb)
        };
        let cs = cross.as_slice();
        if la <= 0.0 {
            // Inside vertex; the edge from it runs to the first crossing (an exit) or to `b`.
            let s_end = cs.first().copied().unwrap_or(1.0);
            out.push(a, tag.sub(0.0, s_end));
            if let Some(&s) = cs.first() {
                out.exit(lerp(a, b, s), region);
            }
        } else {
            match cs {
                [s] => {
                    let next = 1.0;
                    out.entry(lerp(a, b, *s), tag.sub(*s, next), region, id, tol);
                }
                [s0, s1] => {
                    out.entry(lerp(a, b, *s0), tag.sub(*s0, *s1), region, id, tol);
                    out.exit(lerp(a, b, *s1), region);
                }
                _ => {}
            }
        }
    }
    if out.points.is_empty() {
        *arc = std::mem::take(&mut out.arc);
        // No vertex inside and no crossing: the region is inside the polygon, or disjoint from it.
        return match region.period() {
            Some(_) if point_in_convex(&poly.points, region.point(0.0)) => {
                CurvedPolygon::from_region(region, id, tol)
            }
            _ => CurvedPolygon::empty(),
        };
    }
    let (poly, arc_buffer) = out.finish(region, id, tol);
    *arc = arc_buffer;
    poly
}

/// Whether `p` lies in the closed counter-clockwise convex polygon `ring`.
pub fn point_in_convex(ring: &[Coord<f64>], p: Coord<f64>) -> bool {
    let n = ring.len();
    if n < 3 {
        return false;
    }
    (0..n).all(|k| crate::orient2d(ring[k], ring[(k + 1) % n], p) >= 0.0)
}

/// Accumulates the clipped polygon; an exit leaves an arc pending until the next entry.
struct Builder {
    points: Vec<Coord<f64>>,
    edges: Vec<EdgeTag>,
    /// Scratch for the points of one flattened arc.
    arc: Vec<(Coord<f64>, f64)>,
    /// Index in `points` of the last exit point and its curve parameter, waiting for its arc.
    pending: Option<(usize, f64)>,
    /// Parameter of the first entry seen before any exit (the arc of the last exit wraps to it).
    first_entry: Option<f64>,
}

impl Builder {
    /// A builder writing into `points` and `edges` (cleared), with `arc` as its arc scratch.
    fn reusing(
        n: usize,
        mut points: Vec<Coord<f64>>,
        mut edges: Vec<EdgeTag>,
        arc: Vec<(Coord<f64>, f64)>,
    ) -> Self {
        points.clear();
        edges.clear();
        // Room for the input and a typical new arc without reallocating.
        points.reserve(n + 32);
        edges.reserve(n + 32);
        Self {
            points,
            edges,
            arc,
            pending: None,
            first_entry: None,
        }
    }

    fn push(&mut self, p: Coord<f64>, tag: EdgeTag) {
        self.points.push(p);
        self.edges.push(tag);
    }

    fn exit<R: ConvexRegion + ?Sized>(&mut self, p: Coord<f64>, region: &R) {
        self.points.push(p);
        self.edges.push(EdgeTag::STRAIGHT); // replaced when the arc is known
        self.pending = Some((self.points.len() - 1, region.param(p)));
    }

    fn entry<R: ConvexRegion + ?Sized>(
        &mut self,
        p: Coord<f64>,
        tag: EdgeTag,
        region: &R,
        id: CurveId,
        tol: &Tolerance,
    ) {
        let t_entry = region.param(p);
        match self.pending.take() {
            Some((idx, t_exit)) => self.arc(idx, t_exit, p, t_entry, region, id, tol),
            None => self.first_entry = Some(t_entry),
        }
        self.push(p, tag);
    }

    /// Fills in the arc from the exit point at `idx` to the entry point `to`.
    #[allow(clippy::too_many_arguments)]
    fn arc<R: ConvexRegion + ?Sized>(
        &mut self,
        idx: usize,
        t_exit: f64,
        to: Coord<f64>,
        t_entry: f64,
        region: &R,
        id: CurveId,
        tol: &Tolerance,
    ) {
        let from = self.points[idx];
        let mut t_end = t_entry;
        if let Some(period) = region.period() {
            t_end = t_exit + (t_entry - t_exit).rem_euclid(period);
        }
        let gap = to - from;
        if gap.x * gap.x + gap.y * gap.y <= tol.merge_m * tol.merge_m
            || t_end <= t_exit
            || region.is_straight()
        {
            self.edges[idx] = EdgeTag {
                curve: id,
                t0: t_exit,
                t1: t_end.max(t_exit),
            };
            return;
        }
        let mut arc = std::mem::take(&mut self.arc);
        arc.clear();
        region.flatten_arc(t_exit, t_end, tol, &mut arc);
        self.points.reserve(arc.len());
        self.edges.reserve(arc.len());
        let mut t_prev = t_exit;
        let mut at = idx;
        for &(p, t) in &arc {
            self.edges[at] = EdgeTag {
                curve: id,
                t0: t_prev,
                t1: t,
            };
            self.points.push(p);
            self.edges.push(EdgeTag::STRAIGHT);
            at = self.points.len() - 1;
            t_prev = t;
        }
        self.edges[at] = EdgeTag {
            curve: id,
            t0: t_prev,
            t1: t_end,
        };
        self.arc = arc;
    }

    /// The polygon, and the arc scratch back for reuse.
    fn finish<R: ConvexRegion + ?Sized>(
        mut self,
        region: &R,
        id: CurveId,
        tol: &Tolerance,
    ) -> (CurvedPolygon, Vec<(Coord<f64>, f64)>) {
        if let (Some((idx, t_exit)), Some(t_entry)) = (self.pending.take(), self.first_entry) {
            // The wrapped arc ends at the first entry point, the first point pushed after it.
            let to = first_entry_point(&self);
            self.arc(idx, t_exit, to, t_entry, region, id, tol);
        }
        let mut poly = CurvedPolygon {
            points: self.points,
            edges: self.edges,
        };
        merge_close(&mut poly, tol.merge_m);
        if poly.points.len() < 3 || poly.area() <= tol.sliver_m2 {
            // Empty, keeping the buffers for reuse.
            poly.points.clear();
            poly.edges.clear();
        }
        (poly, self.arc)
    }
}

fn first_entry_point(b: &Builder) -> Coord<f64> {
    // The first entry is pushed before any exit, and every vertex before it would be an inside
    // vertex, which is impossible (an inside vertex precedes its exit): it is the first point.
    b.points[0]
}

/// Removes vertices within `eps` of their successor (the edge leaving the successor is kept).
pub(crate) fn merge_close(poly: &mut CurvedPolygon, eps: f64) {
    let n = poly.points.len();
    if n < 2 {
        return;
    }
    // Usually nothing is close: one read-only pass decides.
    let eps2 = eps * eps;
    let close = |p: Coord<f64>, q: Coord<f64>| {
        let d = q - p;
        d.x * d.x + d.y * d.y <= eps2
    };
    if !poly.points.windows(2).any(|w| close(w[0], w[1]))
        && !close(poly.points[n - 1], poly.points[0])
    {
        return;
    }
    // In place: vertex `k` is compared with its original successor, which is still in place
    // (the write index never passes `k`) except the first, saved before it can be overwritten.
    let first = poly.points[0];
    let mut kept = 0;
    for k in 0..n {
        let p = poly.points[k];
        let q = if k + 1 < n { poly.points[k + 1] } else { first };
        let d = q - p;
        if d.x * d.x + d.y * d.y > eps * eps || (k + 1 == n && kept == 0) {
            poly.points[kept] = p;
            poly.edges[kept] = poly.edges[k];
            kept += 1;
        }
    }
    poly.points.truncate(kept);
    poly.edges.truncate(kept);
}
