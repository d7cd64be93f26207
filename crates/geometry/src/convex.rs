//! The exact intersection of two convex polygons, the exact difference of a convex polygon and
//! convex blockers whose pieces are disjoint, and the measure of a union of convex polygons by
//! inclusion–exclusion.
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

use std::collections::VecDeque;

use geo::{Coord, LineString, MultiPolygon, Polygon};

use crate::{CurvedPolygon, EdgeTag, Tolerance, signed_area};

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

/// `c \ ∪_j b_j` for a convex counter-clockwise ring `c` and convex counter-clockwise rings `b_j`,
/// exactly, when the pieces `c ∩ b_j` are pairwise disjoint. Otherwise (and in the few
/// configurations the construction does not handle, such as a blocker inside `c` together with
/// others, or a result whose area disagrees with `|c| − Σ |c ∩ b_j|`) the error holds the
/// non-empty pieces `c ∩ b_j`, so that the caller can take the boolean difference of `c` and
/// their union, which equals `c \ ∪_j b_j` and costs less than one with the whole blockers.
///
/// Each piece `L = c ∩ b` is [`convex_intersection`], with every edge labelled by the boundary it
/// lies on. A maximal chain of `L`'s edges on `∂b` runs inside `c` from a point `u` to a point `v`
/// of `∂c`; walking `∂c` counter-clockwise from `u` one meets next the end `v'` of some chain (the
/// pieces being disjoint), follows that chain backwards to its start, and walks on, until the
/// walk is back at `u`: that loop bounds one component of the difference. The crossings are the
/// ones [`convex_intersection`] solved, so no new rounding enters and nothing is snapped.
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
    for (a, la) in lenses.iter().enumerate() {
        for lb in &lenses[a + 1..] {
            if intersect_labelled(&la.0.polygon.points, &lb.0.polygon.points, false, tol).is_some()
            {
                return None;
            }
        }
    }
    let lens_area: f64 = lenses.iter().map(|l| l.0.polygon.area()).sum();
    let expected = c_area - lens_area;
    if expected <= 1e-12 * c_area {
        // The pieces fill `c` to rounding (a blocker that equals `c`, whose crossings are
        // rounding noise): what is left is below any accuracy the result is used at.
        return Some(MultiPolygon::new(vec![]));
    }
    let mut chains: Vec<Chain> = Vec::new();
    for &(piece, owner) in lenses {
        let (points, side) = (&piece.polygon.points, &piece.sides);
        let on_c = side.iter().filter(|s| s.on(owner).is_some()).count();
        if on_c == side.len() {
            // `c ⊂ b`: nothing is left.
            return Some(MultiPolygon::new(vec![]));
        }
        if on_c == 0 {
            // `b` inside `c`: a hole, handled only when it is the only piece.
            if lenses.len() > 1 {
                return None;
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
            // The chain starts at `s` and runs while the edges are on `b`.
            let mut path = vec![points[s]];
            let mut k = s;
            while side[k].on(owner).is_none() {
                k = (k + 1) % m;
                path.push(points[k]);
                if path.len() > m + 1 {
                    return None;
                }
            }
            let edge_v = side[k].on(owner)?;
            let u = position(c, edge_u, points[s]);
            let v = position(c, edge_v, points[k]);
            chains.push(Chain { u, v, path });
        }
    }
    let nf = n as f64;
    let ahead = |from: f64, to: f64| (to - from).rem_euclid(nf);
    let mut visited = vec![false; chains.len()];
    let mut parts = Vec::new();
    for first in 0..chains.len() {
        if visited[first] {
            continue;
        }
        let mut ring: Vec<Coord<f64>> = Vec::new();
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
            if visited[b]
                || ring.len()
                    > 4 * (n + lenses
                        .iter()
                        .map(|l| l.0.polygon.points.len())
                        .sum::<usize>())
            {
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
/// `v` as positions along `∂c` (edge index plus the fraction along the edge).
struct Chain {
    u: f64,
    v: f64,
    path: Vec<Coord<f64>>,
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
    struct Search<'a, F> {
        pieces: &'a [&'a CurvedPolygon],
        measure: &'a F,
        tol: &'a Tolerance,
        terms: usize,
        max_terms: usize,
    }
    impl<F: Fn(&CurvedPolygon) -> f64> Search<'_, F> {
        /// `Σ` over the non-empty intersections of `current` with subsets of `pieces[start..]`
        /// (at least one), each with the sign `sign` times `(−1)^(size − 1)`.
        fn below(&mut self, current: &CurvedPolygon, start: usize, sign: f64) -> Option<f64> {
            let mut total = 0.0;
            for k in start..self.pieces.len() {
                let next = convex_intersection(&current.points, &self.pieces[k].points, self.tol);
                if next.is_empty() {
                    continue;
                }
                self.terms += 1;
                if self.terms > self.max_terms {
                    return None;
                }
                total += sign * (self.measure)(&next);
                total += self.below(&next, k + 1, -sign)?;
            }
            Some(total)
        }
    }
    let mut search = Search {
        pieces,
        measure,
        tol,
        terms: 0,
        max_terms,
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
        total += search.below(p, k + 1, -1.0)?;
    }
    Some(total)
}

fn ring_bounds(ring: &[Coord<f64>]) -> Option<(Coord<f64>, Coord<f64>)> {
    let first = *ring.first()?;
    let (mut lo, mut hi) = (first, first);
    for p in ring {
        lo.x = lo.x.min(p.x);
        lo.y = lo.y.min(p.y);
        hi.x = hi.x.max(p.x);
        hi.y = hi.y.max(p.y);
    }
    Some((lo, hi))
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
}
