//! The exact intersection of two convex polygons, the exact difference of a convex polygon and
//! convex blockers, and the measure of a union of convex polygons by inclusion–exclusion.
//!
//! Written by hand: geo's boolean operations (i_overlay) would do the intersection, but they snap
//! to an integer grid and cost a sweep over both rings, and [`clip_convex`](crate::clip_convex) by each of the second
//! polygon's edges costs a pass over the first polygon per edge: about `n · m` for two flattened
//! footprints of several hundred vertices, which dominated the quality partition. The convex case
//! needs neither. Here the second polygon's edges are taken in order; their outward normals turn
//! counter-clockwise, so the vertex of the first polygon farthest along the normal moves forward
//! around it (rotating calipers) and is found by walking on from the previous one. An edge whose
//! half-plane holds that vertex holds the whole polygon and costs nothing; an edge that cuts it
//! removes the run of vertices outside (contiguous, by convexity) and puts in the two crossings,
//! solved on the edges themselves as [`clip_convex`](crate::clip_convex) solves them. The work is about `n + m`. The
//! difference ([`convex_difference`]) is assembled from the pieces' boundaries and the polygon's
//! own, so it needs no boolean operation either.

#[cfg(test)]
use std::collections::VecDeque;

use geo::{Coord, LineString, MultiPolygon, Polygon};

use crate::{CurvedPolygon, EdgeTag, Tolerance, point_in_convex, ring_bounds, signed_area};

/// `p ∩ q` for two convex counter-clockwise rings (no repeated closing vertex), as a polygon with
/// straight edges (no curve tags).
///
/// Exact in the sense of [`clip_convex`](crate::clip_convex): every crossing is solved on the
/// edges themselves; vertices closer than [`Tolerance::merge_m`] are merged, and the result is
/// empty when it has no more area than [`Tolerance::sliver_m2`].
///
/// ```
/// use gvcover_geometry::{CurvedPolygon, Tolerance, convex_intersection};
/// use geo::Coord;
/// let a = CurvedPolygon::rectangle(Coord { x: 0.0, y: 0.0 }, Coord { x: 2.0, y: 2.0 });
/// let b = CurvedPolygon::rectangle(Coord { x: 1.0, y: 1.5 }, Coord { x: 3.0, y: 3.0 });
/// let both = convex_intersection(&a.points, &b.points, &Tolerance::for_extent(3.0));
/// assert!((both.area() - 0.5).abs() < 1e-15);
/// ```
pub fn convex_intersection(p: &[Coord<f64>], q: &[Coord<f64>], tol: &Tolerance) -> CurvedPolygon {
    match intersect_labelled(p, q, false, tol) {
        Some((points, _)) => {
            let edges = vec![EdgeTag::STRAIGHT; points.len()];
            CurvedPolygon { points, edges }
        }
        None => CurvedPolygon::empty(),
    }
}

/// Which boundary the edge from a vertex of `p ∩ q` to the next lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    /// On edge `i` of `p` (from `p[i]` to `p[i + 1]`).
    P(usize),
    /// On edge `k` of `q`.
    Q(usize),
}

impl Side {
    /// The edge of the operand `owner` this side lies on, if it lies on that operand.
    fn on(self, owner: PieceOwner) -> Option<usize> {
        match (self, owner) {
            (Side::P(i), PieceOwner::First) | (Side::Q(i), PieceOwner::Second) => Some(i),
            _ => None,
        }
    }
}

/// The intersection `p ∩ q` of two convex rings ([`convex_piece`]), with the boundary each of its
/// edges lies on, so that it can serve [`difference_by_pieces`] for either operand.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexPiece {
    polygon: CurvedPolygon,
    sides: Vec<Side>,
}

impl ConvexPiece {
    /// The intersection, counter-clockwise, with straight edges.
    pub fn polygon(&self) -> &CurvedPolygon {
        &self.polygon
    }
}

/// Which operand of a [`ConvexPiece`] a difference is taken from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PieceOwner {
    /// `p` of [`convex_piece`]`(p, q, …)`.
    First,
    /// `q` of [`convex_piece`]`(p, q, …)`.
    Second,
}

/// [`convex_intersection`] of `p` and `q` with its edge labels; `None` when empty.
pub fn convex_piece(p: &[Coord<f64>], q: &[Coord<f64>], tol: &Tolerance) -> Option<ConvexPiece> {
    let (points, sides) = intersect_labelled(p, q, true, tol)?;
    let edges = vec![EdgeTag::STRAIGHT; points.len()];
    Some(ConvexPiece {
        polygon: CurvedPolygon { points, edges },
        sides,
    })
}

/// [`convex_intersection`] with, if `labels`, for every vertex the boundary its outgoing edge lies
/// on (otherwise the second list is empty); `None` when empty.
fn intersect_labelled(
    p: &[Coord<f64>],
    q: &[Coord<f64>],
    labels: bool,
    tol: &Tolerance,
) -> Option<(Vec<Coord<f64>>, Vec<Side>)> {
    let ((pmin, pmax), (qmin, qmax)) = (ring_bounds(p)?, ring_bounds(q)?);
    if p.len() < 3
        || q.len() < 3
        || pmax.x < qmin.x
        || qmax.x < pmin.x
        || pmax.y < qmin.y
        || qmax.y < pmin.y
        || apart(p, q, (pmin, pmax), (qmin, qmax), tol)
    {
        return None;
    }
    let merge2 = tol.merge_m * tol.merge_m;
    let close = |a: Coord<f64>, b: Coord<f64>| {
        let d = b - a;
        d.x * d.x + d.y * d.y <= merge2
    };
    // A cyclic ring stored from an offset ([`Ring`]): a cut removes a run of vertices and
    // appends the two crossings at the back, and the next cut is near the back (or wraps to the
    // front), so removing the run mostly moves the offset or the end. It starts as a copy of `p`
    // (the result, should nothing cut), so that the levels read one slice without a branch.
    let m = q.len();
    let mut ring: Ring<Coord<f64>> = Ring::from_slice(p, 2 * m);
    let mut side: Ring<Side> = if labels {
        Ring::from_iter((0..p.len()).map(Side::P), p.len() + 2 * m)
    } else {
        Ring::default()
    };
    // Index of the vertex farthest along the current normal; `None` until the first edge.
    let mut far: Option<usize> = None;
    for k in 0..m {
        // The half-plane left of the edge, `ν · x ≤ ν · a` with the edge's right normal `ν`, not
        // normalised: only the signs of the levels and their ratios (the crossings) are used.
        let (a, b) = (q[k], q[if k + 1 == m { 0 } else { k + 1 }]);
        let normal = Coord {
            x: b.y - a.y,
            y: a.x - b.x,
        };
        if !(normal.x != 0.0 || normal.y != 0.0) {
            continue;
        }
        let offset = normal.x * a.x + normal.y * a.y;
        let pts = ring.as_slice();
        let n = pts.len();
        let level = |i: usize| {
            let c = pts[i];
            normal.x * c.x + normal.y * c.y - offset
        };
        let next = |i: usize| if i + 1 == n { 0 } else { i + 1 };
        let prev = |i: usize| if i == 0 { n - 1 } else { i - 1 };
        let mut f = match far {
            Some(f) => f,
            None => {
                // The last of the vertices farthest along the normal (as `max_by` would choose),
                // each level evaluated once.
                let mut best = (0, f64::NEG_INFINITY);
                for (i, c) in pts.iter().enumerate() {
                    let l = normal.x * c.x + normal.y * c.y - offset;
                    if l.total_cmp(&best.1) != std::cmp::Ordering::Less {
                        best = (i, l);
                    }
                }
                best.0
            }
        };
        let mut lf = level(f);
        for _ in 0..n {
            let g = next(f);
            let lg = level(g);
            if lg > lf {
                (f, lf) = (g, lg);
            } else {
                break;
            }
        }
        far = Some(f);
        if !(lf > 0.0) {
            if lf.is_nan() {
                return None;
            }
            continue;
        }
        // The run of outside vertices around `f`, from `s` to `e` (cyclic).
        // The levels at the run's ends and just outside it are kept for the crossings (the same
        // values evaluating them again would give).
        let (mut s, mut e, mut run) = (f, f, 1);
        let (mut l_s, mut l_e) = (lf, lf);
        let mut l_before = f64::NAN;
        while run < n {
            let l = level(prev(s));
            if !(l > 0.0) {
                l_before = l;
                break;
            }
            s = prev(s);
            l_s = l;
            run += 1;
        }
        let mut l_after = f64::NAN;
        while run < n {
            let l = level(next(e));
            if !(l > 0.0) {
                l_after = l;
                break;
            }
            e = next(e);
            l_e = l;
            run += 1;
        }
        if run == n {
            return None;
        }
        let crossing = |a: Coord<f64>, b: Coord<f64>, la: f64, lb: f64| {
            let t = (la / (la - lb)).clamp(0.0, 1.0);
            Coord {
                x: a.x + t * (b.x - a.x),
                y: a.y + t * (b.y - a.y),
            }
        };
        let entry_out = crossing(pts[prev(s)], pts[s], l_before, l_s);
        let exit_out = crossing(pts[e], pts[next(e)], l_e, l_after);
        let exit_side = if labels { side.get(e) } else { Side::Q(k) };
        // The inside vertices from `after` to `before`, then the two crossings: the edge from the
        // entry runs along `q`'s edge `k`, the edge from the exit on along the edge it cut.
        ring.remove_run(s, e);
        if labels {
            side.remove_run(s, e);
        }
        match ring.back() {
            Some(l) if close(l, entry_out) => {
                if let Some(last) = side.back_mut() {
                    *last = Side::Q(k);
                }
            }
            _ => {
                ring.push(entry_out);
                if labels {
                    side.push(Side::Q(k));
                }
            }
        }
        match ring.back() {
            Some(l) if close(l, exit_out) => {
                if let Some(last) = side.back_mut() {
                    *last = exit_side;
                }
            }
            _ if ring.front().is_some_and(|f| close(f, exit_out)) => {}
            _ => {
                ring.push(exit_out);
                if labels {
                    side.push(exit_side);
                }
            }
        }
        if ring.len() < 3 {
            return None;
        }
        // The farthest vertex along the next normal is the exit crossing or after it.
        far = Some(ring.len() - 1);
    }
    let (ring, side) = (ring.into_vec(), side.into_vec());
    if ring.len() < 3 || signed_area(&ring) <= tol.sliver_m2 {
        return None;
    }
    Some((ring, side))
}

/// Whether the convex rings `p` and `q` (with their bounding boxes) are proven apart along
/// the axis joining their boxes' centres: every vertex of `q` lies beyond every vertex of `p` by
/// more than [`Tolerance::merge_m`]. Then `p ∩ q` is empty and the clipping would keep no vertex
/// (each would lie within rounding of both rings); the test costs a pass over `p` and, for rings
/// that are not apart, usually a few vertices of `q`, against a clip by every edge of `q`.
fn apart(
    p: &[Coord<f64>],
    q: &[Coord<f64>],
    (p0, p1): (Coord<f64>, Coord<f64>),
    (q0, q1): (Coord<f64>, Coord<f64>),
    tol: &Tolerance,
) -> bool {
    let d = Coord {
        x: 0.5 * ((q0.x + q1.x) - (p0.x + p1.x)),
        y: 0.5 * ((q0.y + q1.y) - (p0.y + p1.y)),
    };
    let len = d.x.hypot(d.y);
    if !(len > 0.0 && len.is_finite()) {
        return false;
    }
    let reach = p
        .iter()
        .map(|v| d.x * v.x + d.y * v.y)
        .fold(f64::NEG_INFINITY, |a, b| if b > a { b } else { a });
    let gap = reach + tol.merge_m * len;
    gap.is_finite() && q.iter().all(|v| d.x * v.x + d.y * v.y > gap)
}

/// A cyclic sequence stored as `buf[head..]`, for [`intersect_labelled`]: removing a run of
/// elements and making the one after it the first only moves `head` or the end when the run
/// touches either (the usual case there), and otherwise moves the shorter of the two parts that
/// remain. The logical sequence is the one a `VecDeque` rotated to the run and popped gives.
#[derive(Debug)]
struct Ring<T> {
    buf: Vec<T>,
    head: usize,
}

impl<T> Default for Ring<T> {
    fn default() -> Self {
        Self {
            buf: Vec::new(),
            head: 0,
        }
    }
}

impl<T: Copy> Ring<T> {
    fn from_slice(items: &[T], spare: usize) -> Self {
        let mut buf = Vec::with_capacity(items.len() + spare);
        buf.extend_from_slice(items);
        Self { buf, head: 0 }
    }

    fn from_iter(items: impl Iterator<Item = T>, capacity: usize) -> Self {
        let mut buf = Vec::with_capacity(capacity);
        buf.extend(items);
        Self { buf, head: 0 }
    }

    fn len(&self) -> usize {
        self.buf.len() - self.head
    }

    fn get(&self, i: usize) -> T {
        self.buf[self.head + i]
    }

    fn as_slice(&self) -> &[T] {
        &self.buf[self.head..]
    }

    fn front(&self) -> Option<T> {
        self.buf.get(self.head).copied()
    }

    fn back(&self) -> Option<T> {
        if self.len() == 0 {
            None
        } else {
            self.buf.last().copied()
        }
    }

    fn back_mut(&mut self) -> Option<&mut T> {
        if self.len() == 0 {
            None
        } else {
            self.buf.last_mut()
        }
    }

    fn push(&mut self, item: T) {
        self.buf.push(item);
    }

    /// Removes the cyclic run `s, s + 1, …, e` (not the whole sequence) and makes the element
    /// after `e` the first.
    fn remove_run(&mut self, s: usize, e: usize) {
        let n = self.len();
        let h = self.head;
        if s > e {
            // The run wraps: what is left is contiguous.
            self.buf.truncate(h + s);
            self.head = h + e + 1;
        } else if s == 0 {
            self.head = h + e + 1;
        } else if e + 1 == n {
            self.buf.truncate(h + s);
        } else {
            // Left: the tail after `e`, then the prefix before `s`.
            let tail = n - 1 - e;
            if tail < s && h >= tail {
                self.buf.copy_within(h + e + 1..h + n, h - tail);
                self.buf.truncate(h + s);
                self.head = h - tail;
            } else {
                self.buf.extend_from_within(h..h + s);
                self.head = h + e + 1;
            }
        }
    }

    fn into_vec(mut self) -> Vec<T> {
        self.buf.drain(..self.head);
        self.buf
    }
}

/// `c \ ∪_j b_j` for a convex counter-clockwise ring `c` and convex counter-clockwise rings `b_j`,
/// exactly. In the few configurations the construction does not handle (a walk that does not
/// close, or a result whose area disagrees with `|c|` minus the area of the pieces' union, as
/// where crossings are degenerate or a part of the difference touches no `∂c`) the error holds
/// the non-empty pieces `c ∩ b_j`, so that the caller can take the boolean difference of `c` and
/// their union, which equals `c \ ∪_j b_j` and costs less than one with the whole blockers.
///
/// Each piece `L = c ∩ b` is [`convex_intersection`], with every edge labelled by the boundary it
/// lies on. A maximal chain of `L`'s edges on `∂b` runs inside `c` from a point `u` to a point `v`
/// of `∂c`; walking `∂c` counter-clockwise from `u` one meets next the end `v'` of some chain,
/// follows that chain backwards to its start, and walks on, until the walk is back at `u`: that
/// loop bounds one component of the difference. When the pieces are pairwise disjoint, the
/// crossings are the ones [`convex_intersection`] solved, so no new rounding enters and nothing
/// is snapped. When they overlap one another, or some lie inside `c`, the walk backwards along a
/// chain turns onto another piece's chain where the two cross (each crossing of two chains'
/// segments solved once, shared by both), and a piece inside `c` that crosses no other is a hole
/// of the part that holds it; the result's area is checked against `|c|` minus the pieces' union
/// by inclusion–exclusion of their exact intersections.
///
/// ```
/// use gvcover_geometry::{CurvedPolygon, Tolerance, convex_difference};
/// use geo::Coord;
/// let c = CurvedPolygon::rectangle(Coord { x: 0.0, y: 0.0 }, Coord { x: 3.0, y: 1.0 });
/// let b = CurvedPolygon::rectangle(Coord { x: 1.0, y: -1.0 }, Coord { x: 2.0, y: 2.0 });
/// let rest = convex_difference(&c.points, &[&b.points], &Tolerance::for_extent(3.0));
/// let rest = rest.unwrap_or_else(|_| unreachable!("one blocker"));
/// assert_eq!(rest.0.len(), 2);
/// assert!((gvcover_geometry::boolean::multi_area(&rest) - 2.0).abs() < 1e-15);
/// ```
pub fn convex_difference(
    c: &[Coord<f64>],
    blockers: &[&[Coord<f64>]],
    tol: &Tolerance,
) -> Result<MultiPolygon<f64>, Vec<Polygon<f64>>> {
    let c_area = signed_area(c);
    if c.len() < 3 || !(c_area > tol.sliver_m2) {
        return Ok(MultiPolygon::new(vec![]));
    }
    let pieces: Vec<ConvexPiece> = blockers
        .iter()
        .filter_map(|b| convex_piece(c, b, tol))
        .collect();
    let refs: Vec<(&ConvexPiece, PieceOwner)> =
        pieces.iter().map(|p| (p, PieceOwner::First)).collect();
    difference_by_pieces(c, &refs, tol)
}

/// [`convex_difference`] from pieces already computed: `c \ ∪ L` for the non-empty pieces
/// `L = c ∩ b` given as [`convex_piece`]s of `c` (with `owner` saying whether `c` was their first
/// or their second operand; `c` must be that operand's ring, exactly). Answers, and errs with the
/// pieces' polygons, as [`convex_difference`] does.
pub fn difference_by_pieces(
    c: &[Coord<f64>],
    pieces: &[(&ConvexPiece, PieceOwner)],
    tol: &Tolerance,
) -> Result<MultiPolygon<f64>, Vec<Polygon<f64>>> {
    let c_area = signed_area(c);
    if c.len() < 3 || !(c_area > tol.sliver_m2) {
        return Ok(MultiPolygon::new(vec![]));
    }
    assemble_difference(c, c_area, pieces, tol)
        .ok_or_else(|| pieces.iter().map(|(p, _)| p.polygon.to_polygon()).collect())
}

/// [`difference_by_pieces`]; `None` where it does not answer.
fn assemble_difference(
    c: &[Coord<f64>],
    c_area: f64,
    lenses: &[(&ConvexPiece, PieceOwner)],
    tol: &Tolerance,
) -> Option<MultiPolygon<f64>> {
    let n = c.len();
    let whole = || Polygon::new(LineString::new(closed(c.to_vec())), vec![]);
    if lenses.is_empty() {
        return Some(MultiPolygon::new(vec![whole()]));
    }
    let overlapping = lenses.iter().enumerate().any(|(a, la)| {
        lenses[a + 1..].iter().any(|lb| {
            intersect_labelled(&la.0.polygon.points, &lb.0.polygon.points, false, tol).is_some()
        })
    });
    let lens_area: f64 = if overlapping {
        // The measure of the pieces' union, by inclusion–exclusion of exact convex intersections:
        // the area the assembled difference must have.
        let polygons: Vec<&CurvedPolygon> = lenses.iter().map(|l| &l.0.polygon).collect();
        union_measure_convex(&polygons, &CurvedPolygon::area, MAX_CHECK_TERMS, tol)?
    } else {
        lenses
            .iter()
            .map(|l| l.0.polygon.area())
            .fold(0.0, |a, b| a + b)
    };
    let expected = c_area - lens_area;
    if expected <= 1e-12 * c_area {
        // The pieces fill `c` to rounding (a blocker that equals `c`, whose crossings are
        // rounding noise): what is left is below any accuracy the result is used at.
        return Some(MultiPolygon::new(vec![]));
    }
    let mut chains: Vec<Chain> = Vec::new();
    let mut interior = false;
    for (owner_index, &(piece, owner)) in lenses.iter().enumerate() {
        let (points, side) = (&piece.polygon.points, &piece.sides);
        let on_c = side.iter().filter(|s| s.on(owner).is_some()).count();
        if on_c == side.len() {
            // `c ⊂ b`: nothing is left.
            return Some(MultiPolygon::new(vec![]));
        }
        if on_c == 0 {
            // `b` inside `c`: a hole when it is the only piece; among others, a closed chain that
            // the walk over overlapping pieces takes in.
            if lenses.len() > 1 {
                interior = true;
                chains.push(Chain {
                    u: f64::NAN,
                    v: f64::NAN,
                    path: points.clone(),
                    piece: owner_index,
                    closed: true,
                });
                continue;
            }
            let mut hole = points.clone();
            hole.reverse();
            return Some(MultiPolygon::new(vec![Polygon::new(
                LineString::new(closed(c.to_vec())),
                vec![LineString::new(closed(hole))],
            )]));
        }
        let m = points.len();
        for s in 0..m {
            let prev = side[(s + m - 1) % m];
            let Some(edge_u) = prev.on(owner) else {
                continue;
            };
            if side[s].on(owner).is_some() {
                continue;
            }
            // The chain starts at `s` and runs while the edges are on `b`: counted first, so that
            // the path is allocated once.
            let mut len = 1;
            let mut k = s;
            while side[k].on(owner).is_none() {
                k = (k + 1) % m;
                len += 1;
                if len > m + 1 {
                    return None;
                }
            }
            let mut path = Vec::with_capacity(len);
            path.extend((0..len).map(|j| points[(s + j) % m]));
            let edge_v = side[k].on(owner)?;
            let u = position(c, edge_u, points[s]);
            let v = position(c, edge_v, points[k]);
            chains.push(Chain {
                u,
                v,
                path,
                piece: owner_index,
                closed: false,
            });
        }
    }
    if overlapping || interior {
        return assemble_overlapping(c, expected, c_area, &chains, lenses, tol);
    }
    let nf = n as f64;
    let ahead = |from: f64, to: f64| (to - from).rem_euclid(nf);
    let mut visited = vec![false; chains.len()];
    let mut parts = Vec::new();
    // A part's ring holds at most the vertices of `c` and of the pieces once each (a longer walk
    // fails below), and the closing vertex: room for them at once.
    let room = n
        + lenses
            .iter()
            .map(|l| l.0.polygon.points.len())
            .sum::<usize>()
        + 1;
    for first in 0..chains.len() {
        if visited[first] {
            continue;
        }
        let mut ring: Vec<Coord<f64>> = Vec::with_capacity(room);
        let mut cur = first;
        loop {
            visited[cur] = true;
            let from = chains[cur].u;
            // The next chain end along `∂c`; no chain may start before it.
            let (b, dist) = chains
                .iter()
                .enumerate()
                .map(|(j, ch)| (j, ahead(from, ch.v)))
                .min_by(|x, y| x.1.total_cmp(&y.1))?;
            if chains
                .iter()
                .enumerate()
                .any(|(j, ch)| j != cur && ahead(from, ch.u) > 0.0 && ahead(from, ch.u) < dist)
            {
                return None;
            }
            ring.push(chains[cur].path[0]);
            // The vertices of `c` strictly after `from` and up to `from + dist`.
            let first_vertex = from.floor() + 1.0;
            let mut k = first_vertex;
            while k <= from + dist {
                #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                let idx = (k as usize) % n;
                ring.push(c[idx]);
                k += 1.0;
            }
            // The chain's end, then the chain backwards to its start (excluded: it starts the next
            // stretch of `∂c`).
            let path = &chains[b].path;
            ring.extend(path[1..].iter().rev());
            if b == first {
                break;
            }
            if visited[b] || ring.len() > 4 * (room - 1) {
                return None;
            }
            cur = b;
        }
        ring.dedup();
        while ring.len() > 1 && ring.first() == ring.last() {
            ring.pop();
        }
        if ring.len() < 3 {
            continue;
        }
        let area = signed_area(&ring);
        if !(area >= 0.0) {
            return None;
        }
        if area > tol.sliver_m2 {
            parts.push((area, ring));
        }
    }
    let got: f64 = parts.iter().map(|(a, _)| a).sum();
    if !((got - expected).abs() <= 1e-9 * c_area + tol.sliver_m2 * (parts.len() + 1) as f64) {
        return None;
    }
    Some(MultiPolygon::new(
        parts
            .into_iter()
            .map(|(_, r)| Polygon::new(LineString::new(closed(r)), vec![]))
            .collect(),
    ))
}

/// A chain of a piece's boundary on a blocker's boundary, from `u` to `v` on `∂c`, with `u` and
/// `v` as positions along `∂c` (edge index plus the fraction along the edge), and the index of
/// the piece it bounds. A *closed* chain is the whole boundary of a piece inside `c` (touching
/// `∂c` nowhere; `u` and `v` are NaN), its last vertex joined to its first.
struct Chain {
    u: f64,
    v: f64,
    path: Vec<Coord<f64>>,
    piece: usize,
    closed: bool,
}

impl Chain {
    /// The number of segments.
    fn segments(&self) -> usize {
        if self.closed {
            self.path.len()
        } else {
            self.path.len().saturating_sub(1)
        }
    }

    /// Segment `k`.
    fn segment(&self, k: usize) -> (Coord<f64>, Coord<f64>) {
        let next = if k + 1 == self.path.len() { 0 } else { k + 1 };
        (self.path[k], self.path[next])
    }
}

/// Most inclusion–exclusion terms for the area that [`assemble_overlapping`] checks its result
/// against; beyond it (very many mutually overlapping pieces) the difference is not assembled.
const MAX_CHECK_TERMS: usize = 4096;

/// Where chain `a` crosses chain `b` of another piece: at position `pos` along `a` (segment index
/// plus the fraction along it), at position `other_pos` along `b`, at `point` (solved once, so
/// both chains share it).
#[derive(Debug, Clone, Copy)]
struct Crossing {
    pos: f64,
    other: usize,
    other_pos: f64,
    point: Coord<f64>,
}

/// The axis-aligned box of a segment.
fn segment_box(p: Coord<f64>, q: Coord<f64>) -> (Coord<f64>, Coord<f64>) {
    (
        Coord {
            x: p.x.min(q.x),
            y: p.y.min(q.y),
        },
        Coord {
            x: p.x.max(q.x),
            y: p.y.max(q.y),
        },
    )
}

/// Whether two closed boxes meet.
fn boxes_meet(a: (Coord<f64>, Coord<f64>), b: (Coord<f64>, Coord<f64>)) -> bool {
    a.0.x <= b.1.x && b.0.x <= a.1.x && a.0.y <= b.1.y && b.0.y <= a.1.y
}

/// The crossings of every chain with the chains of the other pieces, each chain's sorted by
/// position. A crossing at a shared vertex of two consecutive segments is counted on the first
/// segment only (fractions in `[0, 1)` on both), so no crossing is seen twice.
fn chain_crossings(chains: &[Chain]) -> Vec<Vec<Crossing>> {
    let boxes: Vec<Option<(Coord<f64>, Coord<f64>)>> =
        chains.iter().map(|ch| ring_bounds(&ch.path)).collect();
    let mut out: Vec<Vec<Crossing>> = vec![Vec::new(); chains.len()];
    for a in 0..chains.len() {
        for b in a + 1..chains.len() {
            if chains[a].piece == chains[b].piece {
                continue;
            }
            let (Some(ba), Some(bb)) = (boxes[a], boxes[b]) else {
                continue;
            };
            if !boxes_meet(ba, bb) {
                continue;
            }
            // Only the segments of each chain that meet the other chain's box can cross it.
            let near = |ch: &Chain, other: (Coord<f64>, Coord<f64>)| -> Vec<usize> {
                (0..ch.segments())
                    .filter(|&k| {
                        let (p, q) = ch.segment(k);
                        boxes_meet(segment_box(p, q), other)
                    })
                    .collect()
            };
            let (sa, sb) = (near(&chains[a], bb), near(&chains[b], ba));
            // `b`'s segments by the left edge of their boxes: those whose boxes can meet a
            // segment's box start at most the widest box's width left of it, so each segment of
            // `a` is tested against a few, taken in increasing index as a scan of all would.
            let mut by_left: Vec<(f64, usize)> = sb
                .iter()
                .map(|&k| {
                    let (q0, q1) = chains[b].segment(k);
                    (q0.x.min(q1.x), k)
                })
                .collect();
            by_left.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
            let widest = sb
                .iter()
                .map(|&k| {
                    let (q0, q1) = chains[b].segment(k);
                    (q0.x - q1.x).abs()
                })
                .fold(0.0, f64::max);
            let mut candidates: Vec<usize> = Vec::new();
            for &i in &sa {
                let (p0, p1) = chains[a].segment(i);
                let pbox = segment_box(p0, p1);
                let d = p1 - p0;
                // A margin of `1e-9` relative over the rounding of the widths and the difference.
                let reach = pbox.0.x - widest - 1e-9 * (pbox.0.x.abs() + widest);
                let from = by_left.partition_point(|&(x, _)| x < reach);
                candidates.clear();
                candidates.extend(
                    by_left[from..]
                        .iter()
                        .take_while(|&&(x, _)| x <= pbox.1.x)
                        .map(|&(_, k)| k)
                        .filter(|&k| {
                            let (q0, q1) = chains[b].segment(k);
                            boxes_meet(pbox, segment_box(q0, q1))
                        }),
                );
                candidates.sort_unstable();
                for &k in &candidates {
                    let (q0, q1) = chains[b].segment(k);
                    let e = q1 - q0;
                    let denom = d.x * e.y - d.y * e.x;
                    if denom == 0.0 || !denom.is_finite() {
                        continue;
                    }
                    let w = q0 - p0;
                    let s = (w.x * e.y - w.y * e.x) / denom;
                    let r = (w.x * d.y - w.y * d.x) / denom;
                    if !((0.0..1.0).contains(&s) && (0.0..1.0).contains(&r)) {
                        continue;
                    }
                    let point = Coord {
                        x: p0.x + s * d.x,
                        y: p0.y + s * d.y,
                    };
                    #[allow(clippy::cast_precision_loss)]
                    let (ia, kb) = (i as f64, k as f64);
                    out[a].push(Crossing {
                        pos: ia + s,
                        other: b,
                        other_pos: kb + r,
                        point,
                    });
                    out[b].push(Crossing {
                        pos: kb + r,
                        other: a,
                        other_pos: ia + s,
                        point,
                    });
                }
            }
        }
    }
    for list in &mut out {
        list.sort_by(|x, y| x.pos.total_cmp(&y.pos));
    }
    out
}

/// [`chain_crossings`] testing every pair of segments of every two chains of different pieces,
/// as it did before its segments were sorted by their boxes: the reference it is tested against.
#[cfg(test)]
fn chain_crossings_every_pair(chains: &[Chain]) -> Vec<Vec<Crossing>> {
    let mut out: Vec<Vec<Crossing>> = vec![Vec::new(); chains.len()];
    for a in 0..chains.len() {
        for b in a + 1..chains.len() {
            if chains[a].piece == chains[b].piece {
                continue;
            }
            for i in 0..chains[a].segments() {
                let (p0, p1) = chains[a].segment(i);
                let d = p1 - p0;
                for k in 0..chains[b].segments() {
                    let (q0, q1) = chains[b].segment(k);
                    if !boxes_meet(segment_box(p0, p1), segment_box(q0, q1)) {
                        continue;
                    }
                    let e = q1 - q0;
                    let denom = d.x * e.y - d.y * e.x;
                    if denom == 0.0 || !denom.is_finite() {
                        continue;
                    }
                    let w = q0 - p0;
                    let s = (w.x * e.y - w.y * e.x) / denom;
                    let r = (w.x * d.y - w.y * d.x) / denom;
                    if !((0.0..1.0).contains(&s) && (0.0..1.0).contains(&r)) {
                        continue;
                    }
                    let point = Coord {
                        x: p0.x + s * d.x,
                        y: p0.y + s * d.y,
                    };
                    let (ia, kb) = (i as f64, k as f64);
                    out[a].push(Crossing {
                        pos: ia + s,
                        other: b,
                        other_pos: kb + r,
                        point,
                    });
                    out[b].push(Crossing {
                        pos: kb + r,
                        other: a,
                        other_pos: ia + s,
                        point,
                    });
                }
            }
        }
    }
    for list in &mut out {
        list.sort_by(|x, y| x.pos.total_cmp(&y.pos));
    }
    out
}

/// Calls `f` with the vertex indices of a chain of `m` vertices strictly between the positions
/// `to` and `from`, walking backwards from `from`; with `wrap` (a closed chain, `to ≥ from`) the
/// walk passes vertex `0` and goes on from `m − 1`.
fn vertices_back(from: f64, to: f64, m: usize, wrap: bool, mut f: impl FnMut(usize)) {
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let top = (from.ceil() as usize).min(m);
    for v in (0..top).rev() {
        #[allow(clippy::cast_precision_loss)]
        let vf = v as f64;
        if vf >= from {
            continue;
        }
        if !wrap && vf <= to {
            return;
        }
        f(v);
    }
    if wrap {
        for v in (0..m).rev() {
            #[allow(clippy::cast_precision_loss)]
            let vf = v as f64;
            if vf <= to {
                return;
            }
            f(v);
        }
    }
}

/// Whether `p` lies inside the ring (non-zero winding number; the ring need not be convex).
fn in_ring(ring: &[Coord<f64>], p: Coord<f64>) -> bool {
    let n = ring.len();
    let mut winding = 0_i32;
    for k in 0..n {
        let (a, b) = (ring[k], ring[(k + 1) % n]);
        if a.y <= p.y {
            if b.y > p.y && crate::orient2d(a, b, p) > 0.0 {
                winding += 1;
            }
        } else if b.y <= p.y && crate::orient2d(a, b, p) < 0.0 {
            winding -= 1;
        }
    }
    winding != 0
}

/// `c \ ∪ L` for pieces `L` that overlap one another or lie inside `c`, from their chains: the
/// boundary of the difference is walked with the difference on the left, along `∂c`
/// counter-clockwise up to the next chain end `v` (where a piece begins), then backwards along
/// that chain (the piece on the right) up to its first crossing with another piece's chain, where
/// the walk turns onto that chain, backwards again (around a closed chain, cyclically), and so on
/// until a chain's start `u` returns it to `∂c`. Every crossing is solved once on the two segments
/// and shared by both chains, so the rings close exactly. A walk starts at each chain start that
/// no other piece covers. A piece inside `c` that crosses no other is a hole of the part holding
/// it, unless another piece holds it. `None` when a walk does not close, or when the area of what
/// the rings bound is not `expected` (the area of `c` minus that of the pieces' union, by
/// inclusion–exclusion), as where crossings are degenerate or a part of the difference touches no
/// `∂c` (both rare): the caller then takes the boolean difference.
fn assemble_overlapping(
    c: &[Coord<f64>],
    expected: f64,
    c_area: f64,
    chains: &[Chain],
    lenses: &[(&ConvexPiece, PieceOwner)],
    tol: &Tolerance,
) -> Option<MultiPolygon<f64>> {
    let n = c.len();
    #[allow(clippy::cast_precision_loss)]
    let nf = n as f64;
    let ahead = |from: f64, to: f64| (to - from).rem_euclid(nf);
    let crossings = chain_crossings(chains);
    // A point at position `x` of `∂c` is left uncovered by a piece that reaches `∂c` when it lies
    // strictly inside the stretch `(u, v)` of one of the piece's chains (elsewhere the piece runs
    // along `∂c`); a piece inside `c` covers no point of `∂c`.
    let covered_by_other = |x: f64, own: usize| {
        (0..lenses.len()).filter(|&m| m != own).any(|m| {
            let mut open = chains.iter().filter(|ch| ch.piece == m && !ch.closed);
            let mut any = false;
            let uncovered = open.any(|ch| {
                any = true;
                ahead(ch.u, x) > 0.0 && ahead(ch.u, x) < ahead(ch.u, ch.v)
            });
            any && !uncovered
        })
    };
    let limit = 4 * (n + chains.iter().map(|ch| ch.path.len()).sum::<usize>());
    let mut started = vec![false; chains.len()];
    let mut parts: Vec<(f64, Vec<Coord<f64>>)> = Vec::new();
    for first in 0..chains.len() {
        if chains[first].closed
            || started[first]
            || covered_by_other(chains[first].u, chains[first].piece)
        {
            continue;
        }
        // Room for the vertices of `c` and of the chains once each, and the closing vertex.
        let mut ring: Vec<Coord<f64>> = Vec::with_capacity(limit / 4 + 1);
        let mut cur = first;
        'ring: loop {
            started[cur] = true;
            let from = chains[cur].u;
            // Along `∂c` to the nearest chain end ahead.
            let (mut b, dist) = chains
                .iter()
                .enumerate()
                .filter(|(_, ch)| !ch.closed)
                .map(|(j, ch)| (j, ahead(from, ch.v)))
                .min_by(|x, y| x.1.total_cmp(&y.1))?;
            ring.push(chains[cur].path[0]);
            let mut k = from.floor() + 1.0;
            while k <= from + dist {
                #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                let idx = (k as usize) % n;
                ring.push(c[idx]);
                k += 1.0;
            }
            // Backwards along chain `b` from its end, turning at crossings.
            let end = chains[b].path.len() - 1;
            #[allow(clippy::cast_precision_loss)]
            let mut pos = end as f64;
            ring.push(chains[b].path[end]);
            loop {
                if ring.len() > limit {
                    return None;
                }
                let ch = &chains[b];
                let mut next = crossings[b].iter().rev().find(|x| x.pos < pos);
                let mut wrap = false;
                if next.is_none() && ch.closed {
                    // Around the closed chain, past its first vertex.
                    next = crossings[b].last();
                    wrap = true;
                }
                let stop = next.map_or(0.0, |x| x.pos);
                vertices_back(pos, stop, ch.path.len(), wrap, |v| ring.push(ch.path[v]));
                match next {
                    Some(x) => {
                        ring.push(x.point);
                        b = x.other;
                        pos = x.other_pos;
                    }
                    None => {
                        // Back on `∂c` at the chain's start (pushed by the next stretch).
                        if b == first {
                            break 'ring;
                        }
                        if started[b] {
                            return None;
                        }
                        cur = b;
                        continue 'ring;
                    }
                }
            }
        }
        ring.dedup();
        while ring.len() > 1 && ring.first() == ring.last() {
            ring.pop();
        }
        if ring.len() < 3 {
            continue;
        }
        let area = signed_area(&ring);
        if !(area >= 0.0) {
            return None;
        }
        if area > tol.sliver_m2 {
            parts.push((area, ring));
        }
    }
    // Pieces inside `c` that cross no other: holes, unless another piece holds them.
    let mut holes: Vec<Vec<Vec<Coord<f64>>>> = vec![Vec::new(); parts.len()];
    let mut hole_area = 0.0;
    for (j, ch) in chains.iter().enumerate() {
        if !ch.closed || !crossings[j].is_empty() {
            continue;
        }
        let p = ch.path[0];
        let held = lenses
            .iter()
            .enumerate()
            .any(|(m, l)| m != ch.piece && point_in_convex(&l.0.polygon.points, p));
        if held {
            continue;
        }
        let part = parts.iter().position(|(_, r)| in_ring(r, p))?;
        let mut hole = ch.path.clone();
        hole_area += signed_area(&hole);
        hole.reverse();
        holes[part].push(hole);
    }
    let got: f64 = parts.iter().map(|(a, _)| a).sum::<f64>() - hole_area;
    if !((got - expected).abs() <= 1e-9 * c_area + tol.sliver_m2 * (parts.len() + 1) as f64) {
        return None;
    }
    Some(MultiPolygon::new(
        parts
            .into_iter()
            .zip(holes)
            .map(|((_, r), hs)| {
                Polygon::new(
                    LineString::new(closed(r)),
                    hs.into_iter().map(|h| LineString::new(closed(h))).collect(),
                )
            })
            .collect(),
    ))
}

/// The position along the ring `c` of a point on its edge `edge`: `edge + t`, `t ∈ [0, 1]`.
fn position(c: &[Coord<f64>], edge: usize, p: Coord<f64>) -> f64 {
    let n = c.len();
    let (a, b) = (c[edge % n], c[(edge + 1) % n]);
    let d = b - a;
    let len2 = d.x * d.x + d.y * d.y;
    let t = if len2 > 0.0 {
        (((p - a).x * d.x + (p - a).y * d.y) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    #[allow(clippy::cast_precision_loss)]
    let e = edge as f64;
    e + t
}

/// The ring with its first point repeated at the end.
fn closed(mut ring: Vec<Coord<f64>>) -> Vec<Coord<f64>> {
    if let Some(&first) = ring.first() {
        ring.push(first);
    }
    ring
}

/// `∫ φ` over the union of convex polygons, by inclusion–exclusion: `Σ μ(P_a) − Σ μ(P_a ∩ P_b) +
/// …`, every intersection computed exactly with [`convex_intersection`] and measured by `measure`.
/// A branch stops at the first empty intersection (its supersets are empty too), so sparse
/// overlaps cost few terms. `None` when more than `max_terms` non-empty terms would be needed (the
/// caller then takes another method).
pub fn union_measure_convex(
    pieces: &[&CurvedPolygon],
    measure: &impl Fn(&CurvedPolygon) -> f64,
    max_terms: usize,
    tol: &Tolerance,
) -> Option<f64> {
    union_measure_convex_among(pieces, &|_, _| true, measure, max_terms, tol)
}

/// [`union_measure_convex`] where the caller knows pairs of pieces that do not overlap:
/// `may_meet(a, b)` (for `a < b`) false says that `pieces[a] ∩ pieces[b]` is empty or a sliver
/// (as where the two are parts of footprints found not to overlap), and no intersection of a
/// set holding both is computed. With `may_meet` always true it is [`union_measure_convex`].
pub fn union_measure_convex_among(
    pieces: &[&CurvedPolygon],
    may_meet: &impl Fn(usize, usize) -> bool,
    measure: &impl Fn(&CurvedPolygon) -> f64,
    max_terms: usize,
    tol: &Tolerance,
) -> Option<f64> {
    struct Search<'a, F, M> {
        pieces: &'a [&'a CurvedPolygon],
        may_meet: &'a M,
        measure: &'a F,
        tol: &'a Tolerance,
        terms: usize,
        max_terms: usize,
        /// The pieces whose intersection is the current one, increasing.
        chain: Vec<usize>,
    }
    impl<F: Fn(&CurvedPolygon) -> f64, M: Fn(usize, usize) -> bool> Search<'_, F, M> {
        /// `Σ` over the non-empty intersections of `current` with subsets of `pieces[start..]`
        /// (at least one), each with the sign `sign` times `(−1)^(size − 1)`.
        fn below(&mut self, current: &CurvedPolygon, start: usize, sign: f64) -> Option<f64> {
            let mut total = 0.0;
            for k in start..self.pieces.len() {
                if !self.chain.iter().all(|&c| (self.may_meet)(c, k)) {
                    continue;
                }
                let next = convex_intersection(&current.points, &self.pieces[k].points, self.tol);
                if next.is_empty() {
                    continue;
                }
                self.terms += 1;
                if self.terms > self.max_terms {
                    return None;
                }
                total += sign * (self.measure)(&next);
                self.chain.push(k);
                let deeper = self.below(&next, k + 1, -sign);
                self.chain.pop();
                total += deeper?;
            }
            Some(total)
        }
    }
    let mut search = Search {
        pieces,
        may_meet,
        measure,
        tol,
        terms: 0,
        max_terms,
        chain: Vec::new(),
    };
    let mut total = 0.0;
    for (k, p) in pieces.iter().enumerate() {
        if p.is_empty() {
            continue;
        }
        search.terms += 1;
        if search.terms > max_terms {
            return None;
        }
        total += measure(p);
        search.chain.push(k);
        let deeper = search.below(p, k + 1, -1.0);
        search.chain.pop();
        total += deeper?;
    }
    Some(total)
}

/// The implementation with a `VecDeque` that [`intersect_labelled`] replaced, kept to test that
/// the two agree bit for bit.
#[cfg(test)]
fn intersect_labelled_deque(
    p: &[Coord<f64>],
    q: &[Coord<f64>],
    labels: bool,
    tol: &Tolerance,
) -> Option<(Vec<Coord<f64>>, Vec<Side>)> {
    let ((pmin, pmax), (qmin, qmax)) = (ring_bounds(p)?, ring_bounds(q)?);
    if p.len() < 3
        || q.len() < 3
        || pmax.x < qmin.x
        || qmax.x < pmin.x
        || pmax.y < qmin.y
        || qmax.y < pmin.y
    {
        return None;
    }
    let merge2 = tol.merge_m * tol.merge_m;
    let close = |a: Coord<f64>, b: Coord<f64>| {
        let d = b - a;
        d.x * d.x + d.y * d.y <= merge2
    };
    // A double-ended ring: a cut removes a run of vertices and appends the two crossings at the
    // back, and the next cut is near the back (or wraps to the front), so rotating the run to the
    // front costs little. It is made at the first cut; until then `p` itself is read.
    let mut ring: VecDeque<Coord<f64>> = VecDeque::new();
    let mut side: VecDeque<Side> = VecDeque::new();
    let mut cut = false;
    let m = q.len();
    // Index of the vertex farthest along the current normal; `None` until the first edge.
    let mut far: Option<usize> = None;
    for k in 0..m {
        // The half-plane left of the edge, `ν · x ≤ ν · a` with the edge's right normal `ν`, not
        // normalised: only the signs of the levels and their ratios (the crossings) are used.
        let (a, b) = (q[k], q[if k + 1 == m { 0 } else { k + 1 }]);
        let normal = Coord {
            x: b.y - a.y,
            y: a.x - b.x,
        };
        if !(normal.x != 0.0 || normal.y != 0.0) {
            continue;
        }
        let offset = normal.x * a.x + normal.y * a.y;
        let n = if cut { ring.len() } else { p.len() };
        let level = |i: usize| {
            let c = if cut { ring[i] } else { p[i] };
            normal.x * c.x + normal.y * c.y - offset
        };
        let next = |i: usize| if i + 1 == n { 0 } else { i + 1 };
        let prev = |i: usize| if i == 0 { n - 1 } else { i - 1 };
        let mut f = match far {
            Some(f) => f,
            None => (0..n)
                .max_by(|&a, &b| level(a).total_cmp(&level(b)))
                .unwrap_or(0),
        };
        let mut lf = level(f);
        for _ in 0..n {
            let g = next(f);
            let lg = level(g);
            if lg > lf {
                (f, lf) = (g, lg);
            } else {
                break;
            }
        }
        far = Some(f);
        if !(lf > 0.0) {
            if lf.is_nan() {
                return None;
            }
            continue;
        }
        // The run of outside vertices around `f`, from `s` to `e` (cyclic).
        let (mut s, mut e, mut run) = (f, f, 1);
        while run < n && level(prev(s)) > 0.0 {
            s = prev(s);
            run += 1;
        }
        while run < n && level(next(e)) > 0.0 {
            e = next(e);
            run += 1;
        }
        if run == n {
            return None;
        }
        if !cut {
            ring = p.iter().copied().collect();
            if labels {
                side = (0..n).map(Side::P).collect();
            }
            cut = true;
        }
        let level = |c: Coord<f64>| normal.x * c.x + normal.y * c.y - offset;
        let (before, after) = (ring[prev(s)], ring[next(e)]);
        let crossing = |a: Coord<f64>, b: Coord<f64>| {
            let (la, lb) = (level(a), level(b));
            let t = (la / (la - lb)).clamp(0.0, 1.0);
            Coord {
                x: a.x + t * (b.x - a.x),
                y: a.y + t * (b.y - a.y),
            }
        };
        let entry_out = crossing(before, ring[s]);
        let exit_out = crossing(ring[e], after);
        let exit_side = if labels { side[e] } else { Side::Q(k) };
        // The inside vertices from `after` to `before`, then the two crossings: the edge from the
        // entry runs along `q`'s edge `k`, the edge from the exit on along the edge it cut.
        if s <= n - s {
            ring.rotate_left(s);
            if labels {
                side.rotate_left(s);
            }
        } else {
            ring.rotate_right(n - s);
            if labels {
                side.rotate_right(n - s);
            }
        }
        for _ in 0..run {
            ring.pop_front();
        }
        if labels {
            for _ in 0..run {
                side.pop_front();
            }
        }
        match ring.back() {
            Some(&l) if close(l, entry_out) => {
                if let Some(last) = side.back_mut() {
                    *last = Side::Q(k);
                }
            }
            _ => {
                ring.push_back(entry_out);
                if labels {
                    side.push_back(Side::Q(k));
                }
            }
        }
        match ring.back() {
            Some(&l) if close(l, exit_out) => {
                if let Some(last) = side.back_mut() {
                    *last = exit_side;
                }
            }
            _ if ring.front().is_some_and(|&f| close(f, exit_out)) => {}
            _ => {
                ring.push_back(exit_out);
                if labels {
                    side.push_back(exit_side);
                }
            }
        }
        if ring.len() < 3 {
            return None;
        }
        // The farthest vertex along the next normal is the exit crossing or after it.
        far = Some(ring.len() - 1);
    }
    let (ring, side): (Vec<Coord<f64>>, Vec<Side>) = if cut {
        (ring.into(), side.into())
    } else {
        let side = if labels {
            (0..p.len()).map(Side::P).collect()
        } else {
            Vec::new()
        };
        (p.to_vec(), side)
    };
    if ring.len() < 3 || signed_area(&ring) <= tol.sliver_m2 {
        return None;
    }
    Some((ring, side))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::boolean::{intersection, multi_area, union_all};
    use crate::{CurveId, Ellipse, HalfPlane, clip_convex};
    use geo::MultiPolygon;

    fn ellipse(x: f64, y: f64, a: f64, b: f64, angle: f64, tol: &Tolerance) -> CurvedPolygon {
        CurvedPolygon::from_region(&Ellipse::new(Coord { x, y }, a, b, angle), CurveId(0), tol)
    }

    /// The walk gives the polygon that clipping by every edge gives, and its area agrees with the boolean
    /// intersection.
    #[test]
    fn matches_clipping_by_every_edge_and_the_boolean_intersection() {
        let tol = Tolerance::for_extent(4.0);
        let a = ellipse(0.0, 0.0, 1.0, 0.6, 0.3, &tol);
        for (x, y, angle) in [
            (1.2, 0.3, 1.0),
            (0.1, 0.0, 0.0),
            (-1.5, 0.5, 2.0),
            (3.0, 0.0, 0.0),
        ] {
            let b = ellipse(x, y, 0.8, 0.5, angle, &tol);
            let got = convex_intersection(&a.points, &b.points, &tol);
            let mut full = a.clone();
            let n = b.points.len();
            for k in 0..n {
                if let Some(h) = HalfPlane::left_of(b.points[k], b.points[(k + 1) % n]) {
                    full = clip_convex(&full, &h, CurveId(1), &tol);
                }
            }
            assert_eq!(got.is_empty(), full.is_empty(), "at ({x}, {y})");
            assert!(
                (got.area() - full.area()).abs() <= 1e-12 * a.area(),
                "at ({x}, {y}): {} vs {}",
                got.area(),
                full.area()
            );
            let reference = multi_area(&intersection(
                &MultiPolygon::new(vec![a.to_polygon()]),
                &MultiPolygon::new(vec![b.to_polygon()]),
            ));
            assert!(
                (got.area() - reference).abs() <= 1e-8 * a.area(),
                "{} vs {reference}",
                got.area()
            );
        }
    }

    /// The crossings found through segments sorted by their boxes are the ones every pair of
    /// segments gives, in the same order, on random open and closed polylines (zigzags that cross
    /// one another many times, with segments of very different lengths).
    #[test]
    fn chain_crossings_match_every_pair() {
        let mut state = 0x0bad_5eed_1234_5678_u64;
        let mut u = |lo: f64, hi: f64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut total = 0;
        for case in 0..200 {
            let chains: Vec<Chain> = (0..2 + case % 4)
                .map(|c| {
                    let len = 2 + (case * 7 + c * 3) % 40;
                    let step = if c % 2 == 0 { 0.05 } else { 0.6 };
                    let mut p = Coord {
                        x: u(-1.0, 1.0),
                        y: u(-1.0, 1.0),
                    };
                    let path = (0..len)
                        .map(|_| {
                            p = Coord {
                                x: p.x + u(-step, step),
                                y: p.y + u(-step, step),
                            };
                            p
                        })
                        .collect();
                    Chain {
                        u: 0.0,
                        v: 0.0,
                        path,
                        piece: c / 2 + c % 2,
                        closed: c % 3 == 0,
                    }
                })
                .collect();
            let (got, want) = (
                chain_crossings(&chains),
                chain_crossings_every_pair(&chains),
            );
            for (g, w) in got.iter().zip(&want) {
                total += w.len();
                assert_eq!(g.len(), w.len(), "case {case}");
                for (x, y) in g.iter().zip(w) {
                    assert!(
                        x.pos.to_bits() == y.pos.to_bits()
                            && x.other == y.other
                            && x.other_pos.to_bits() == y.other_pos.to_bits()
                            && x.point == y.point,
                        "case {case}: {x:?} vs {y:?}"
                    );
                }
            }
        }
        assert!(total > 1000, "only {total} crossings");
    }

    /// Every run of every short ring, from rings with and without an offset: `remove_run` leaves
    /// what a `VecDeque` rotated to the run and popped leaves, in the same order.
    #[test]
    fn ring_run_removal_matches_the_deque() {
        for n in 2..9 {
            for offset in 0..4 {
                for s in 0..n {
                    for run in 1..n {
                        let e = (s + run - 1) % n;
                        // A ring whose stored prefix is `offset` elements removed before.
                        let mut ring =
                            Ring::from_slice(&(0..n + offset).collect::<Vec<usize>>(), 4);
                        if offset > 0 {
                            ring.remove_run(0, offset - 1);
                        }
                        let start: Vec<usize> = (0..ring.len()).map(|i| ring.get(i)).collect();
                        let mut deque: VecDeque<usize> = start.iter().copied().collect();
                        if s <= n - s {
                            deque.rotate_left(s);
                        } else {
                            deque.rotate_right(n - s);
                        }
                        for _ in 0..run {
                            deque.pop_front();
                        }
                        ring.remove_run(s, e);
                        let got: Vec<usize> = (0..ring.len()).map(|i| ring.get(i)).collect();
                        let want: Vec<usize> = deque.into_iter().collect();
                        assert_eq!(got, want, "n {n} offset {offset} s {s} run {run}");
                        assert_eq!(ring.into_vec(), want);
                    }
                }
            }
        }
    }

    /// The ring stored from an offset gives, bit for bit, what the `VecDeque` it replaced gave:
    /// the same vertices in the same order from the same first one, and the same labels, on
    /// random pairs of flattened ellipses (overlapping, nested, identical, disjoint) and
    /// rectangles, and on footprint-sized pairs as the quality partition meets them.
    #[test]
    fn offset_ring_matches_the_deque_bit_for_bit() {
        let tol = Tolerance::for_extent(4.0);
        let mut state = 0x1234_5678_9abc_def1_u64;
        let mut u = |lo: f64, hi: f64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut cut = 0;
        for case in 0..600 {
            let a = ellipse(
                u(-0.5, 0.5),
                u(-0.5, 0.5),
                u(0.1, 1.0),
                u(0.05, 1.0),
                u(0.0, 3.2),
                &tol,
            );
            let b = match case % 5 {
                0 => a.clone(),
                1 => ellipse(
                    u(-0.5, 0.5),
                    u(-0.5, 0.5),
                    u(0.01, 0.3),
                    u(0.01, 0.3),
                    u(0.0, 3.2),
                    &tol,
                ),
                2 => CurvedPolygon::rectangle(
                    Coord {
                        x: u(-1.5, 0.0),
                        y: u(-1.5, 0.0),
                    },
                    Coord {
                        x: u(0.0, 1.5),
                        y: u(0.0, 1.5),
                    },
                ),
                3 => {
                    // Nearly the same footprint: many short runs.
                    ellipse(
                        u(-0.5, 0.5),
                        u(-0.5, 0.5),
                        u(0.1, 1.0),
                        u(0.05, 1.0),
                        u(0.0, 3.2),
                        &tol,
                    )
                }
                _ => ellipse(
                    u(-1.5, 1.5),
                    u(-1.5, 1.5),
                    u(0.1, 1.0),
                    u(0.05, 1.0),
                    u(0.0, 3.2),
                    &tol,
                ),
            };
            for (p, q) in [(&a, &b), (&b, &a)] {
                for labels in [false, true] {
                    let got = intersect_labelled(&p.points, &q.points, labels, &tol);
                    let want = intersect_labelled_deque(&p.points, &q.points, labels, &tol);
                    cut += usize::from(got.as_ref().is_some_and(|g| g.0 != p.points));
                    assert_eq!(got, want, "case {case}, labels {labels}");
                }
            }
        }
        assert!(cut > 500, "only {cut} intersections cut anything");
    }

    /// Random pairs of flattened ellipses and polygons, including identical, nested, disjoint and
    /// nearly tangent ones: the walk and clipping by every edge give the same area.
    #[test]
    fn random_pairs_match_clipping_by_every_edge() {
        let tol = Tolerance::for_extent(4.0);
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut u = |lo: f64, hi: f64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for case in 0..400 {
            let a = ellipse(
                u(-0.5, 0.5),
                u(-0.5, 0.5),
                u(0.1, 1.0),
                u(0.05, 1.0),
                u(0.0, 3.2),
                &tol,
            );
            let b = match case % 4 {
                0 => a.clone(),
                1 => ellipse(
                    u(-0.5, 0.5),
                    u(-0.5, 0.5),
                    u(0.01, 0.3),
                    u(0.01, 0.3),
                    u(0.0, 3.2),
                    &tol,
                ),
                2 => CurvedPolygon::rectangle(
                    Coord {
                        x: u(-1.5, 0.0),
                        y: u(-1.5, 0.0),
                    },
                    Coord {
                        x: u(0.0, 1.5),
                        y: u(0.0, 1.5),
                    },
                ),
                _ => ellipse(
                    u(-1.5, 1.5),
                    u(-1.5, 1.5),
                    u(0.1, 1.0),
                    u(0.05, 1.0),
                    u(0.0, 3.2),
                    &tol,
                ),
            };
            for (p, q) in [(&a, &b), (&b, &a)] {
                let got = convex_intersection(&p.points, &q.points, &tol);
                let mut full = p.clone();
                let n = q.points.len();
                for k in 0..n {
                    if let Some(h) = HalfPlane::left_of(q.points[k], q.points[(k + 1) % n]) {
                        full = clip_convex(&full, &h, CurveId(1), &tol);
                    }
                }
                let scale = p.area().min(q.area());
                assert!(
                    (got.area() - full.area()).abs() <= 1e-12 * scale,
                    "case {case}: {} vs {}",
                    got.area(),
                    full.area()
                );
                assert!(signed_area(&got.points) >= 0.0, "case {case}: clockwise");
                // Each labelled edge lies on the edge it names.
                if let Some((ring, sides)) = intersect_labelled(&p.points, &q.points, true, &tol) {
                    assert_eq!(ring, got.points, "case {case}");
                    let n = ring.len();
                    for (k, side) in sides.iter().enumerate() {
                        let (owner, i) = match *side {
                            Side::P(i) => (&p.points, i),
                            Side::Q(i) => (&q.points, i),
                        };
                        let (a, b) = (owner[i], owner[(i + 1) % owner.len()]);
                        let off = |x: Coord<f64>| {
                            ((b - a).x * (x - a).y - (b - a).y * (x - a).x)
                                / (b - a).x.hypot((b - a).y)
                        };
                        for x in [ring[k], ring[(k + 1) % n]] {
                            assert!(
                                off(x).abs() < 1e-9,
                                "case {case}: edge {k} off {side:?} by {}",
                                off(x)
                            );
                        }
                    }
                }
            }
        }
    }

    /// The exact difference against the boolean one, on random convex polygons and one to four
    /// random blockers (ellipses crossing `c` in two or four points, nested ones, rectangles, a
    /// copy of `c`): whenever it answers, the symmetric difference is below the boolean
    /// operations' snapping, and it answers whenever there is a single blocker.
    #[test]
    fn difference_matches_the_boolean_difference() {
        use crate::boolean::difference;
        let tol = Tolerance::for_extent(4.0);
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut u = |lo: f64, hi: f64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut answered, mut multi) = (0, 0);
        for case in 0..300 {
            let (ca, cb) = (u(0.3, 1.0), u(0.2, 1.0));
            let c = ellipse(0.0, 0.0, ca, cb, 0.0, &tol);
            let count = 1 + case % 4;
            let spread = case % 3 == 0;
            let blockers: Vec<CurvedPolygon> = (0..count)
                .map(|k| match (case / 4 + k) % 5 {
                    // Small blockers astride `∂c` at separate angles: disjoint pieces.
                    _ if spread => {
                        let t = std::f64::consts::TAU * (k as f64 + u(0.0, 0.3)) / count as f64;
                        let r = 0.15 * cb;
                        ellipse(
                            ca * t.cos(),
                            cb * t.sin(),
                            u(0.5, 1.0) * r,
                            u(0.5, 1.0) * r,
                            u(0.0, 3.2),
                            &tol,
                        )
                    }
                    0 => c.clone(),
                    1 => ellipse(
                        u(-0.3, 0.3),
                        u(-0.3, 0.3),
                        u(0.02, 0.2),
                        u(0.02, 0.2),
                        u(0.0, 3.2),
                        &tol,
                    ),
                    2 => ellipse(0.0, 0.0, u(0.05, 1.5), u(0.05, 1.5), u(0.0, 3.2), &tol),
                    3 => CurvedPolygon::rectangle(
                        Coord {
                            x: u(-1.5, 0.5),
                            y: u(-1.5, 0.5),
                        },
                        Coord {
                            x: u(0.5, 1.5),
                            y: u(0.5, 1.5),
                        },
                    ),
                    _ => ellipse(
                        u(-1.2, 1.2),
                        u(-1.2, 1.2),
                        u(0.1, 0.8),
                        u(0.05, 0.6),
                        u(0.0, 3.2),
                        &tol,
                    ),
                })
                .collect();
            let rings: Vec<&[Coord<f64>]> = blockers.iter().map(|b| &b.points[..]).collect();
            let got = convex_difference(&c.points, &rings, &tol);
            if count == 1 {
                assert!(got.is_ok(), "case {case}: no answer for one blocker");
                // The same piece computed with `c` second serves as well.
                if let Some(piece) = convex_piece(&blockers[0].points, &c.points, &tol) {
                    let other =
                        difference_by_pieces(&c.points, &[(&piece, PieceOwner::Second)], &tol);
                    let (Ok(a), Ok(b)) = (&got, &other) else {
                        panic!("case {case}: no answer with the piece's second operand");
                    };
                    let apart = multi_area(&difference(a, b)) + multi_area(&difference(b, a));
                    assert!(
                        apart <= 1e-8 * c.area(),
                        "case {case}: owners apart {apart}"
                    );
                }
            }
            let got = match got {
                Ok(got) => got,
                Err(pieces) => {
                    // The pieces' union is what the blockers take from `c`.
                    let reference = difference(
                        &MultiPolygon::new(vec![c.to_polygon()]),
                        &union_all(
                            blockers
                                .iter()
                                .map(CurvedPolygon::to_polygon)
                                .collect::<Vec<_>>()
                                .iter(),
                        ),
                    );
                    let via_pieces = difference(
                        &MultiPolygon::new(vec![c.to_polygon()]),
                        &union_all(pieces.iter()),
                    );
                    let apart = multi_area(&difference(&via_pieces, &reference))
                        + multi_area(&difference(&reference, &via_pieces));
                    assert!(
                        apart <= 1e-8 * c.area(),
                        "case {case}: pieces apart {apart}"
                    );
                    continue;
                }
            };
            answered += 1;
            multi += usize::from(count > 1);
            let polys: Vec<_> = blockers.iter().map(CurvedPolygon::to_polygon).collect();
            let reference = difference(
                &MultiPolygon::new(vec![c.to_polygon()]),
                &union_all(polys.iter()),
            );
            let apart = multi_area(&difference(&got, &reference))
                + multi_area(&difference(&reference, &got));
            assert!(
                apart <= 1e-8 * c.area(),
                "case {case}: {} vs {} (apart {apart})",
                multi_area(&got),
                multi_area(&reference)
            );
        }
        assert!(
            answered > 140 && multi > 70,
            "{answered} answered, {multi} with several blockers"
        );
    }

    /// Blockers whose pieces overlap one another, or lie inside `c` (alone, overlapping others,
    /// or inside another blocker): the walk over crossing chains answers almost all of them, and
    /// every answer equals the boolean difference to below its snapping.
    #[test]
    fn overlapping_and_inner_blockers_match_the_boolean_difference() {
        use crate::boolean::difference;
        let tol = Tolerance::for_extent(4.0);
        let mut state = 0x51_7cc1_b727_220a_u64;
        let mut u = |lo: f64, hi: f64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut answered, mut with_holes, cases) = (0, 0, 300);
        for case in 0..cases {
            let (ca, cb) = (u(0.5, 1.0), u(0.4, 1.0));
            let c = ellipse(0.0, 0.0, ca, cb, u(0.0, 3.2), &tol);
            let count = 2 + case % 4;
            let mut blockers: Vec<CurvedPolygon> = Vec::new();
            // A cluster around a point near `∂c`, so that the pieces overlap one another.
            let t = u(0.0, std::f64::consts::TAU);
            let (x0, y0) = (0.9 * ca * t.cos(), 0.9 * cb * t.sin());
            for k in 0..count {
                let b = match (case + k) % 4 {
                    // Small, and inside `c` for most draws.
                    0 => ellipse(
                        u(-0.3, 0.3),
                        u(-0.3, 0.3),
                        u(0.03, 0.15),
                        u(0.03, 0.15),
                        u(0.0, 3.2),
                        &tol,
                    ),
                    _ => ellipse(
                        x0 + u(-0.3, 0.3),
                        y0 + u(-0.3, 0.3),
                        u(0.2, 0.6),
                        u(0.1, 0.5),
                        u(0.0, 3.2),
                        &tol,
                    ),
                };
                blockers.push(b);
            }
            let rings: Vec<&[Coord<f64>]> = blockers.iter().map(|b| &b.points[..]).collect();
            let polys: Vec<_> = blockers.iter().map(CurvedPolygon::to_polygon).collect();
            let reference = difference(
                &MultiPolygon::new(vec![c.to_polygon()]),
                &union_all(polys.iter()),
            );
            let Ok(got) = convex_difference(&c.points, &rings, &tol) else {
                continue;
            };
            answered += 1;
            with_holes += usize::from(got.0.iter().any(|p| !p.interiors().is_empty()));
            let apart = multi_area(&difference(&got, &reference))
                + multi_area(&difference(&reference, &got));
            assert!(
                apart <= 1e-8 * c.area(),
                "case {case}: {} vs {} (apart {apart})",
                multi_area(&got),
                multi_area(&reference)
            );
        }
        assert!(
            answered >= cases * 9 / 10 && with_holes > 10,
            "{answered} of {cases} answered, {with_holes} with holes"
        );
    }

    /// Inclusion–exclusion agrees with the boolean union, and gives up beyond its term budget.
    #[test]
    fn union_measure_matches_the_boolean_union() {
        let tol = Tolerance::for_extent(4.0);
        let pieces = [
            ellipse(0.0, 0.0, 1.0, 0.6, 0.3, &tol),
            ellipse(0.8, 0.2, 0.7, 0.5, 1.2, &tol),
            ellipse(0.3, -0.4, 0.6, 0.6, 0.0, &tol),
            ellipse(0.0, 0.0, 1.0, 0.6, 0.3, &tol), // a duplicate
            ellipse(3.0, 3.0, 0.5, 0.2, 0.0, &tol), // disjoint
        ];
        let refs: Vec<&CurvedPolygon> = pieces.iter().collect();
        let got = union_measure_convex(&refs, &|p: &CurvedPolygon| p.area(), 1000, &tol)
            .unwrap_or(f64::NAN);
        let polys: Vec<_> = pieces.iter().map(CurvedPolygon::to_polygon).collect();
        let reference = multi_area(&union_all(polys.iter()));
        assert!(
            (got - reference).abs() <= 1e-8 * reference,
            "{got} vs {reference}"
        );
        assert_eq!(
            union_measure_convex(&refs, &|p: &CurvedPolygon| p.area(), 5, &tol),
            None
        );
    }

    /// Told which pieces do not overlap, inclusion–exclusion skips their sets and gives the same
    /// measure bit for bit; told wrongly, it leaves out real overlaps (so the hint is used).
    #[test]
    fn union_measure_among_skips_pairs_known_apart() {
        let tol = Tolerance::for_extent(4.0);
        let pieces = [
            ellipse(0.0, 0.0, 1.0, 0.6, 0.3, &tol),
            ellipse(0.8, 0.2, 0.7, 0.5, 1.2, &tol),
            ellipse(-1.4, 0.0, 0.6, 0.6, 0.0, &tol),
            ellipse(3.0, 3.0, 0.5, 0.2, 0.0, &tol),
        ];
        let refs: Vec<&CurvedPolygon> = pieces.iter().collect();
        let area = |p: &CurvedPolygon| p.area();
        let meets = |a: usize, b: usize| {
            intersect_labelled(&pieces[a].points, &pieces[b].points, false, &tol).is_some()
        };
        assert!(meets(0, 1) && meets(0, 2) && !meets(1, 2) && !meets(0, 3));
        let all = union_measure_convex(&refs, &area, 1000, &tol);
        let among = union_measure_convex_among(&refs, &meets, &area, 1000, &tol);
        assert!(all.is_some());
        assert_eq!(among.map(f64::to_bits), all.map(f64::to_bits));
        let wrong = union_measure_convex_among(&refs, &|a, b| (a, b) != (0, 1), &area, 1000, &tol);
        let (all, wrong) = (all.unwrap_or(f64::NAN), wrong.unwrap_or(f64::NAN));
        assert!(wrong > all + 0.01, "{wrong} vs {all}");
    }
}
