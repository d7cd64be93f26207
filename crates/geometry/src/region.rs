//! Convex regions bounded by a smooth curve (or a line), the shapes everything else is cut from.
//!
//! Every curved set in the model is convex: an ellipse footprint, its erosion by a disk, the
//! guaranteed half-plane of a GV pair (bounded by one hyperbola branch), a disk. A convex region
//! is described by a convex *level function* (negative inside, zero on the boundary) and a
//! parameterisation of its boundary, traversed with the region on the left. That is all
//! [`clip_convex`](crate::clip_convex) needs to cut a convex polygon by it exactly: boundary
//! crossings are solved for, and only the arcs between crossings are flattened.

use geo::Coord;

use crate::Tolerance;

/// Up to two crossing parameters `s ∈ [0, 1]` of a segment `a + s (b − a)` with a region boundary.
///
/// A convex level function restricted to a segment is convex, so it has at most two roots.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Crossings {
    len: usize,
    s: [f64; 2],
}

impl Crossings {
    /// No crossing.
    pub const NONE: Self = Self {
        len: 0,
        s: [0.0; 2],
    };

    /// One crossing at `s`.
    pub fn one(s: f64) -> Self {
        Self {
            len: 1,
            s: [s, 0.0],
        }
    }

    /// Two crossings, stored in increasing order.
    pub fn two(s0: f64, s1: f64) -> Self {
        Self {
            len: 2,
            s: [s0.min(s1), s0.max(s1)],
        }
    }

    /// The crossing parameters in increasing order.
    pub fn as_slice(&self) -> &[f64] {
        &self.s[..self.len]
    }
}

/// A closed convex region of the plane with a parameterised boundary.
///
/// Contract for implementors:
/// - [`level`](Self::level) is continuous and convex, `≤ 0` exactly on the region;
/// - [`point`](Self::point) traverses the boundary with the region on the left (counter-clockwise
///   for a bounded region) as `t` increases; [`period`](Self::period) says whether `t` wraps;
/// - [`param`](Self::param) inverts [`point`](Self::point) for points on the boundary.
pub trait ConvexRegion {
    /// A convex function that is negative inside, zero on the boundary and positive outside.
    fn level(&self, p: Coord<f64>) -> f64;

    /// The boundary point at parameter `t`.
    fn point(&self, t: f64) -> Coord<f64>;

    /// The derivative `dγ/dt` of the boundary at `t` (its direction gives the tangent).
    fn tangent(&self, t: f64) -> Coord<f64>;

    /// The parameter of a boundary point (for a point off the boundary: of a nearby boundary point).
    fn param(&self, p: Coord<f64>) -> f64;

    /// `Some(period)` for a closed boundary (`2π` for conics), `None` for an unbounded one.
    fn period(&self) -> Option<f64>;

    /// Whether the region is empty (for example an ellipse eroded by more than its minor semi-axis).
    fn is_empty(&self) -> bool {
        false
    }

    /// Whether the boundary between two parameters is straight (no flattening points needed).
    fn is_straight(&self) -> bool {
        false
    }

    /// The crossings of the segment `a → b` with the boundary, given the level values at its ends.
    ///
    /// The default solves on the convex restriction `s ↦ level(a + s (b − a))` numerically
    /// (bracketed bisection, golden-section search for the minimum when both ends are outside).
    /// Conics override it with closed forms.
    fn crossings(&self, a: Coord<f64>, b: Coord<f64>, la: f64, lb: f64) -> Crossings {
        generic_crossings(|s| self.level(lerp(a, b, s)), la, lb)
    }

    /// Appends to `out` the points strictly between parameters `t0 < t1` of a polyline that follows
    /// the boundary from `point(t0)` to `point(t1)` within `tol`.
    ///
    /// The default bisects the parameter interval until, on every piece, the curve point at the
    /// middle parameter lies within `tol.chord_m` of the chord and the tangent turns by at most
    /// `tol.max_turn_rad`. For conics parameterised as here (`(a cos t, b sin t)`,
    /// `(−α cosh t, β sinh t)`) the middle parameter is exactly where the curve is farthest from
    /// the chord, so the bound is rigorous; for other curves it is the usual estimate.
    fn flatten_arc(&self, t0: f64, t1: f64, tol: &Tolerance, out: &mut Vec<(Coord<f64>, f64)>) {
        if self.is_straight() || t1 <= t0 {
            return;
        }
        flatten_bisect(self, t0, t1, tol, out);
    }
}

/// Deepest bisection of one arc; `2^24` pieces are far beyond any sensible tolerance, and the
/// bound keeps a non-finite curve from recursing forever.
const MAX_FLATTEN_DEPTH: u32 = 24;

/// A parameter with its boundary point and tangent, computed once and shared by the two pieces
/// that meet there.
#[derive(Clone, Copy)]
struct Knot {
    t: f64,
    p: Coord<f64>,
    d: Coord<f64>,
}

impl Knot {
    fn at<R: ConvexRegion + ?Sized>(region: &R, t: f64) -> Self {
        Self {
            t,
            p: region.point(t),
            d: region.tangent(t),
        }
    }
}

/// The default [`ConvexRegion::flatten_arc`]: bisection with each knot's point and tangent
/// evaluated once.
fn flatten_bisect<R: ConvexRegion + ?Sized>(
    region: &R,
    t0: f64,
    t1: f64,
    tol: &Tolerance,
    out: &mut Vec<(Coord<f64>, f64)>,
) {
    let tan_turn = tol.max_turn_rad.min(1.5).tan();
    let (a, b) = (Knot::at(region, t0), Knot::at(region, t1));
    bisect(region, a, b, tol.chord_m, tan_turn, 0, out);
}

fn bisect<R: ConvexRegion + ?Sized>(
    region: &R,
    a: Knot,
    b: Knot,
    chord_m: f64,
    tan_turn: f64,
    depth: u32,
    out: &mut Vec<(Coord<f64>, f64)>,
) {
    if depth >= MAX_FLATTEN_DEPTH {
        return;
    }
    let tm = 0.5 * (a.t + b.t);
    let pm = region.point(tm);
    if needs_split(a, b, pm, chord_m, tan_turn) {
        let m = Knot {
            t: tm,
            p: pm,
            d: region.tangent(tm),
        };
        bisect(region, a, m, chord_m, tan_turn, depth + 1, out);
        out.push((pm, tm));
        bisect(region, m, b, chord_m, tan_turn, depth + 1, out);
    }
}

/// Whether the piece from `a` to `b`, whose middle-parameter point is `pm`, is too far from its
/// chord (sagitta above `chord_m`) or turns too much (tangent turning above `atan(tan_turn)`).
/// Squared and cross-product forms: no square root, no arctangent.
fn needs_split(a: Knot, b: Knot, pm: Coord<f64>, chord_m: f64, tan_turn: f64) -> bool {
    let chord = b.p - a.p;
    let len2 = chord.x * chord.x + chord.y * chord.y;
    let rel = pm - a.p;
    let cross = chord.x * rel.y - chord.y * rel.x;
    // sagitta = |cross| / len, or |rel| for a closed piece.
    let too_far = if len2 > 0.0 {
        cross * cross > chord_m * chord_m * len2
    } else {
        rel.x * rel.x + rel.y * rel.y > chord_m * chord_m
    };
    if !(cross.is_finite() && len2.is_finite()) {
        return false;
    }
    if too_far {
        return true;
    }
    // The turn exceeds θ when the tangents point apart by more than θ: dot < 0, or
    // |cross| > tan θ · dot.
    let (d0, d1) = (a.d, b.d);
    let dot = d0.x * d1.x + d0.y * d1.y;
    let turn_cross = d0.x * d1.y - d0.y * d1.x;
    dot < 0.0 || turn_cross.abs() > tan_turn * dot
}

/// `sqrt(x² + y²)` without `hypot`'s care for overflow, which costs several times as much and is
/// not needed here: the lengths it sees are bounded by the scenario's coordinates (at most `1e6`
/// m, see the runner's validation) over lengths of the same order, far from `f64`'s range. Falls
/// back to `hypot` when the squares would overflow.
#[inline]
pub fn fast_hypot(x: f64, y: f64) -> f64 {
    let s = x * x + y * y;
    if s.is_finite() { s.sqrt() } else { x.hypot(y) }
}

/// `a + s (b − a)`.
pub fn lerp(a: Coord<f64>, b: Coord<f64>, s: f64) -> Coord<f64> {
    Coord {
        x: a.x + s * (b.x - a.x),
        y: a.y + s * (b.y - a.y),
    }
}

/// Roots in `[0, 1]` of a convex function `g` on `[0, 1]` with `g(0) = g0`, `g(1) = g1`.
pub fn generic_crossings(g: impl Fn(f64) -> f64, g0: f64, g1: f64) -> Crossings {
    let inside0 = g0 <= 0.0;
    let inside1 = g1 <= 0.0;
    match (inside0, inside1) {
        (true, true) => Crossings::NONE,
        (true, false) => Crossings::one(bisect_root(&g, 0.0, 1.0)),
        (false, true) => Crossings::one(bisect_root(&g, 1.0, 0.0)),
        (false, false) => {
            let (s_min, g_min) = golden_min(&g);
            if g_min < 0.0 {
                Crossings::two(bisect_root(&g, s_min, 0.0), bisect_root(&g, s_min, 1.0))
            } else {
                Crossings::NONE
            }
        }
    }
}

/// The root between `inside` (where `g ≤ 0`) and `outside` (where `g > 0`), by bisection to the
/// resolution of `f64`.
pub fn bisect_root(g: &impl Fn(f64) -> f64, inside: f64, outside: f64) -> f64 {
    let (mut lo, mut hi) = (inside, outside);
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if g(mid) <= 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn golden_min(g: &impl Fn(f64) -> f64) -> (f64, f64) {
    let inv_phi = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (0.0f64, 1.0f64);
    let mut c = b - inv_phi * (b - a);
    let mut d = a + inv_phi * (b - a);
    let (mut gc, mut gd) = (g(c), g(d));
    for _ in 0..80 {
        if gc < 0.0 {
            return (c, gc);
        }
        if gd < 0.0 {
            return (d, gd);
        }
        if gc < gd {
            b = d;
            d = c;
            gd = gc;
            c = b - inv_phi * (b - a);
            gc = g(c);
        } else {
            a = c;
            c = d;
            gc = gd;
            d = a + inv_phi * (b - a);
            gd = g(d);
        }
    }
    let s = 0.5 * (a + b);
    (s, g(s))
}

/// Real roots of `A s² + B s + C = 0`, computed without cancellation.
pub(crate) fn quadratic_roots(a: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    if a == 0.0 {
        if b == 0.0 {
            return None;
        }
        let s = -c / b;
        return Some((s, s));
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 || !disc.is_finite() {
        return None;
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    if q == 0.0 {
        return Some((0.0, 0.0));
    }
    let (r0, r1) = (q / a, c / q);
    Some((r0.min(r1), r0.max(r1)))
}

/// Crossings from candidate roots of a closed form, checked against the end classification and
/// polished by bisection on the level function so that they agree with [`ConvexRegion::level`].
pub(crate) fn crossings_from_candidates(
    g: impl Fn(f64) -> f64,
    g0: f64,
    g1: f64,
    candidates: Option<(f64, f64)>,
) -> Crossings {
    let inside0 = g0 <= 0.0;
    let inside1 = g1 <= 0.0;
    match (inside0, inside1) {
        (true, true) => Crossings::NONE,
        (true, false) => Crossings::one(polish(&g, candidates, 0.0, 1.0)),
        (false, true) => Crossings::one(polish(&g, candidates, 1.0, 0.0)),
        (false, false) => match candidates {
            Some((r0, r1)) if r0 > 0.0 && r1 < 1.0 && r0 < r1 => {
                let mid = 0.5 * (r0 + r1);
                if g(mid) < 0.0 {
                    Crossings::two(
                        polish(&g, candidates, mid, 0.0),
                        polish(&g, candidates, mid, 1.0),
                    )
                } else {
                    Crossings::NONE
                }
            }
            _ => Crossings::NONE,
        },
    }
}

fn polish(
    g: &impl Fn(f64) -> f64,
    candidates: Option<(f64, f64)>,
    inside: f64,
    outside: f64,
) -> f64 {
    // Narrow the bracket with the closed-form candidate when it lies inside it: accept the
    // candidate when `g` changes sign within a few ulps of it (the usual case: one pair of
    // evaluations), else bisect the few remaining bits of a bracket 1e-9 wide; either way the
    // result is consistent with `g` whatever the candidate's rounding.
    let (lo, hi) = (inside.min(outside), inside.max(outside));
    if let Some((r0, r1)) = candidates {
        for r in [r0, r1] {
            if r.is_finite() && r > lo && r < hi {
                let ulps = 8.0 * f64::EPSILON;
                let toward_inside = if inside < outside { -1.0 } else { 1.0 };
                let (si, so) = (
                    (r + toward_inside * ulps).clamp(lo, hi),
                    (r - toward_inside * ulps).clamp(lo, hi),
                );
                if g(si) <= 0.0 && g(so) > 0.0 {
                    return r;
                }
                // Then a bracket 1e-12 wide (a dozen bisection steps), then 1e-9 wide.
                let (si, so) = (
                    (r + toward_inside * 1e-12).clamp(lo, hi),
                    (r - toward_inside * 1e-12).clamp(lo, hi),
                );
                if g(si) <= 0.0 && g(so) > 0.0 {
                    return bisect_root(g, si, so);
                }
                let w = 1e-9_f64.max(4.0 * f64::EPSILON);
                let a = (r - w).max(lo);
                let b = (r + w).min(hi);
                let (ga, gb) = (g(a), g(b));
                let (ia, ib) = if inside < outside { (a, b) } else { (b, a) };
                let (gi, go) = if inside < outside { (ga, gb) } else { (gb, ga) };
                if gi <= 0.0 && go > 0.0 {
                    return bisect_root(g, ia, ib);
                }
            }
        }
    }
    bisect_root(g, inside, outside)
}
