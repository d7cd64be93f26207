//! Integrals along boundary arcs whose weight is piecewise constant.
//!
//! The boundary terms of both gradients are integrals `∫ w(γ(t)) F(t) dt` along a smooth curve
//! `γ`, where the weight `w` (a quality difference, or an indicator of lying in `Ω` and in a cell)
//! is constant except where `γ` crosses another boundary: another agent's guaranteed footprint,
//! a cell boundary, an edge of `Ω`. The integral is computed in three stages:
//!
//! 1. **Knots.** The caller gives a subdivision of the parameter range on which every piece lies
//!    within [`Tolerance::chord_m`] of its chord and turns by at most [`Tolerance::max_turn_rad`]
//!    or, for the closed curves, `QUADRATURE_TURN_RAD` if that is coarser (`ellipse_knots`:
//!    uniform in the ellipse parameter, which costs no curve evaluations).
//! 2. **Separation** (`refine_knots`). On each chord the crossings with every `Cutter` are
//!    solved (closed forms for conics and segments); where a chord crosses two or more boundaries
//!    a knot is inserted between consecutive crossings, so that no piece holds two weight changes
//!    that would cancel at its ends. Only a boundary that crosses the arc twice within one
//!    chord's sagitta of it (a near-tangency) can still be missed. `weighted_knots` does the
//!    same, but first tests runs of several pieces against every boundary's box (and, for an
//!    ellipse, whether the run's box is strictly inside or outside it); a run no boundary can
//!    meet keeps its knots unrefined with one weight, and is a single piece when that weight is
//!    zero.
//! 3. **Splitting and quadrature** (`integrate_weighted`, `for_each_piece`). Where the weight
//!    differs at the two ends of a piece, the switch is found on the exact weight to adjacent
//!    floating point numbers, so crossings are exact whatever the flattening: from a caller's
//!    guess (`side_change_root`, regula falsi on the one boundary that changes side), accepted
//!    only if the weight changes within a few ulps of it, else by bisection. Integrands with a
//!    closed-form antiderivative are summed over the pieces of constant weight
//!    (`integrate_closed`); the others are integrated with Gauss–Legendre: three points (`GAUSS3`, exact for degree 5) on
//!    the pieces of footprint and disk boundaries, five (`GAUSS5`, degree 9) on the pieces of GV
//!    boundaries. The `n`-point rule's error on a piece of length `L` of an integrand varying on
//!    the scale `R` is about `c_n (L/R)^(2n+1) R f`, `c_3 ≈ 5e-7`, `c_5 ≈ 4e-13`: with the
//!    turning bound `L/R ≤ 0.1` on closed conics (`c_3 · 0.1⁷ ≈ 5e-14`), and pieces of GV boundaries cut to at
//!    most `extent/256` (their integrand varies on the scale of the distance to the foci), it is
//!    far below the flattening error of the objective itself. A whole group of pieces from
//!    `weighted_knots` (smooth, constant weight, no boundary near) may take `GAUSS5` over the
//!    group instead: eight pieces of a footprint curve turn by at most `0.8` rad, where that error
//!    is about `4e-13 · 0.8^11 ≈ 3e-14` relative.
//!
//! [`Tolerance::max_turn_rad`]: gvcover_geometry::Tolerance::max_turn_rad
//! [`Tolerance::chord_m`]: gvcover_geometry::Tolerance::chord_m

pub(crate) use gvcover_geometry::density::GAUSS5;
use gvcover_geometry::region::{fast_hypot, lerp};
use gvcover_geometry::{
    ConvexRegion, Coord, Density, Ellipse, GridLines, HyperbolicHalfPlane, Region, Tolerance,
};

/// Gauss–Legendre nodes and weights on `[0, 1]`, three points (exact for degree 5).
pub(crate) const GAUSS3: [(f64, f64); 3] = [
    (0.112_701_665_379_258_31, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.887_298_334_620_741_7, 5.0 / 18.0),
];

/// The turn of one quadrature piece of a closed curve, radians, when the tolerance's own turning
/// bound is finer. That bound exists for the *area* of flattened small curves; a piece of the
/// boundary integral needs only the chord bound (its sagitta is what separates crossings,
/// [`refine_knots`]) and a turn small enough for Gauss–Legendre: three points on a piece turning
/// by `0.1` err by about `c_3 · 0.1⁷ ≈ 5e-14` relative (module docs).
pub(crate) const QUADRATURE_TURN_RAD: f64 = 0.1;

/// Most pieces of one closed curve; reached only for degenerate, needle-like ellipses.
const MAX_CURVE_PIECES: f64 = 65_536.0;

/// Uniform knots over `[0, 2π]` for a closed curve driven by the ellipse parameter of `e`
/// (the ellipse itself, or its inner offset curve, or that curve with its swallowtails trimmed):
/// fine enough that every piece turns by at most `tol.max_turn_rad` and deviates from its chord by
/// at most `tol.chord_m`, and a multiple of four pieces, so that the quarter points (the corners of
/// a trimmed offset curve) are knots.
///
/// With `A ≥ B` the semi-axes, the tangent of `(A cos t, B sin t)` turns at most at the rate
/// `A/B` per unit `t`, and the sagitta of a piece `Δt` is at most `(A²/B) Δt²/8`; an inner offset
/// curve turns at the same rate and its sagitta obeys the same bound.
pub(crate) fn ellipse_knots(e: &Ellipse, tol: &Tolerance) -> Vec<f64> {
    let tau = std::f64::consts::TAU;
    let (big, small) = (e.a.abs().max(e.b.abs()), e.a.abs().min(e.b.abs()));
    let mut n = 16.0_f64;
    if small > 0.0 && big.is_finite() {
        let by_turn = tau * (big / small) / tol.max_turn_rad.max(QUADRATURE_TURN_RAD);
        let by_chord = tau * big / (8.0 * tol.chord_m * small).sqrt();
        n = n.max(by_turn).max(by_chord);
    }
    let n = (n.min(MAX_CURVE_PIECES) / 4.0).ceil() * 4.0;
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
    let count = n as usize;
    (0..=count).map(|k| tau * k as f64 / n).collect()
}

/// A boundary along which an arc's weight may change, with what is needed to find where a chord
/// crosses it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Cutter {
    /// An ellipse (a guaranteed footprint, a disk, or the shrunk-axes stand-in of an exact erosion),
    /// with a bounding box outside which no chord can cross it.
    Ellipse(Ellipse, Aabb),
    /// A GV boundary.
    Hyperbola(HyperbolicHalfPlane),
    /// An edge of `Ω`.
    Segment(Coord<f64>, Coord<f64>),
    /// The lines of a raster density, where `φ` jumps (its value is part of the weight:
    /// [`Density::step_factor`](gvcover_geometry::Density::step_factor)).
    Grid(GridLines),
}

/// An axis-aligned box `(min, max)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Aabb {
    pub(crate) min: Coord<f64>,
    pub(crate) max: Coord<f64>,
}

impl Aabb {
    /// The empty box, which [`Aabb::union`] with any box leaves that box.
    pub(crate) fn empty() -> Self {
        Self {
            min: Coord {
                x: f64::INFINITY,
                y: f64::INFINITY,
            },
            max: Coord {
                x: f64::NEG_INFINITY,
                y: f64::NEG_INFINITY,
            },
        }
    }

    /// The centre and the radius of the smallest disk holding the box.
    pub(crate) fn circumscribed(&self) -> (Coord<f64>, f64) {
        (
            Coord {
                x: 0.5 * (self.min.x + self.max.x),
                y: 0.5 * (self.min.y + self.max.y),
            },
            0.5 * fast_hypot(self.max.x - self.min.x, self.max.y - self.min.y),
        )
    }

    /// The smallest box holding both.
    pub(crate) fn union(&self, o: &Aabb) -> Self {
        Self {
            min: Coord {
                x: self.min.x.min(o.min.x),
                y: self.min.y.min(o.min.y),
            },
            max: Coord {
                x: self.max.x.max(o.max.x),
                y: self.max.y.max(o.max.y),
            },
        }
    }

    /// The box of two points, grown by `pad` on every side.
    pub(crate) fn of_segment(a: Coord<f64>, b: Coord<f64>, pad: f64) -> Self {
        Self {
            min: Coord {
                x: a.x.min(b.x) - pad,
                y: a.y.min(b.y) - pad,
            },
            max: Coord {
                x: a.x.max(b.x) + pad,
                y: a.y.max(b.y) + pad,
            },
        }
    }

    /// The box of an ellipse, grown by `pad`.
    pub(crate) fn of_ellipse(e: &Ellipse, pad: f64) -> Self {
        let (s, c) = e.angle_rad.sin_cos();
        let hx = (e.a * c).hypot(e.b * s) + pad;
        let hy = (e.a * s).hypot(e.b * c) + pad;
        Self {
            min: Coord {
                x: e.center.x - hx,
                y: e.center.y - hy,
            },
            max: Coord {
                x: e.center.x + hx,
                y: e.center.y + hy,
            },
        }
    }

    /// Whether the boxes overlap (closed).
    pub(crate) fn overlaps(&self, o: &Aabb) -> bool {
        self.min.x <= o.max.x
            && o.min.x <= self.max.x
            && self.min.y <= o.max.y
            && o.min.y <= self.max.y
    }

    /// Whether the closed box holds `p`.
    pub(crate) fn contains(&self, p: Coord<f64>) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }
}

impl Cutter {
    /// Appends the fractions `s ∈ [0, 1]` where the chord `a → b` (with bounding box `chord`)
    /// crosses this boundary.
    fn crossings(&self, a: Coord<f64>, b: Coord<f64>, chord: &Aabb, out: &mut Vec<f64>) {
        match self {
            Cutter::Ellipse(e, bbox) => {
                if bbox.overlaps(chord) && !e.is_empty() {
                    // Closed form: `|u₀ + s Δu|² = 1` in the ellipse's normalised frame. Only
                    // approximate positions are needed (the exact switch is bisected later).
                    let [qa, qb, qc] = e.segment_quadratic(a, b);
                    let disc = qb * qb - 4.0 * qa * qc;
                    if qa > 0.0 && disc > 0.0 {
                        let root = disc.sqrt();
                        for s in [(-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa)] {
                            if (0.0..=1.0).contains(&s) {
                                out.push(s);
                            }
                        }
                    }
                }
            }
            Cutter::Hyperbola(h) => {
                if h.is_empty() {
                    return;
                }
                // Closed form in the pair frame, approximate like the ellipse's: the line meets
                // `b² x² − a² y² = a² b²` (both branches) where a quadratic in `s` vanishes; the
                // roots on the region's branch (`x < 0`) are kept. No level values and no
                // polishing: the exact switch is bisected later.
                let (pa, pb) = (h.to_local(a), h.to_local(b));
                let (dx, dy) = (pb.x - pa.x, pb.y - pa.y);
                let (a2, b2) = (h.alpha().powi(2), h.beta().powi(2));
                let (qa, qb, qc) = (
                    b2 * dx * dx - a2 * dy * dy,
                    2.0 * (b2 * pa.x * dx - a2 * pa.y * dy),
                    b2 * pa.x * pa.x - a2 * pa.y * pa.y - a2 * b2,
                );
                let mut keep = |s: f64| {
                    if (0.0..=1.0).contains(&s) && pa.x + s * dx <= 0.0 {
                        out.push(s);
                    }
                };
                if h.alpha() == 0.0 {
                    // The bisector `x = 0`, all of it the boundary: the branch test would reject
                    // the crossing whenever `pa.x + s dx` rounds above zero.
                    if dx != 0.0 {
                        let s = -pa.x / dx;
                        if (0.0..=1.0).contains(&s) {
                            out.push(s);
                        }
                    }
                } else if qa.abs() <= 1e-12 * (b2 * dx * dx + a2 * dy * dy) {
                    // Along an asymptote: one crossing at most.
                    if qb != 0.0 {
                        keep(-qc / qb);
                    }
                } else {
                    let disc = qb * qb - 4.0 * qa * qc;
                    if disc >= 0.0 {
                        let root = disc.sqrt();
                        keep((-qb - root) / (2.0 * qa));
                        keep((-qb + root) / (2.0 * qa));
                    }
                }
            }
            Cutter::Segment(u, v) => {
                if !Aabb::of_segment(*u, *v, 0.0).overlaps(chord) {
                    return;
                }
                let d = b - a;
                let e = *v - *u;
                let denom = d.x * e.y - d.y * e.x;
                if denom == 0.0 || !denom.is_finite() {
                    return;
                }
                let w = *u - a;
                let s = (w.x * e.y - w.y * e.x) / denom;
                let r = (w.x * d.y - w.y * d.x) / denom;
                if (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&r) {
                    out.push(s);
                }
            }
            Cutter::Grid(g) => {
                if g.may_meet(chord.min, chord.max) {
                    g.crossings(a, b, out);
                }
            }
        }
    }
}

/// The density's jump lines as a cutter, for a raster density.
pub(crate) fn density_cutter(density: &Density) -> Option<Cutter> {
    density.grid_lines().map(Cutter::Grid)
}

/// The edges of every ring of `Ω` as segment cutters, those whose box meets `near` only.
pub(crate) fn region_cutters(region: &Region, near: &Aabb) -> Vec<Cutter> {
    let poly = region.polygon();
    std::iter::once(poly.exterior())
        .chain(poly.interiors().iter())
        .flat_map(|ring| ring.0.windows(2).map(|w| (w[0], w[1])))
        .filter(|&(u, v)| Aabb::of_segment(u, v, 0.0).overlaps(near))
        .map(|(u, v)| Cutter::Segment(u, v))
        .collect()
}

/// The knots with, on every chord that crosses two or more cutters, a knot inserted between
/// consecutive crossings (module docs, stage 2). `pad` grows each chord's box to cover its arc
/// (the sagitta bound of the flattening).
#[cfg(test)]
pub(crate) fn refine_knots(
    point: impl Fn(f64) -> Coord<f64>,
    knots: &[f64],
    cutters: &[Cutter],
    pad: f64,
) -> Vec<f64> {
    let knots: Vec<(f64, Coord<f64>)> = knots.iter().map(|&t| (t, point(t))).collect();
    refine_knots_with_points(point, |_| f64::NAN, &knots, cutters, pad)
        .into_iter()
        .map(|(t, _)| t)
        .collect()
}

/// [`refine_knots`] for knots given with their curve points (`(t, point(t))`), returning the
/// refined knots with theirs (`point` is evaluated at inserted knots only), so that the weights at
/// the knots need no second evaluation of the curve.
///
/// A knot inserted between two crossings of a chord goes to `param` of the chord's point midway
/// between them: the parameter of the curve point nearest it, or any parameter whose point lies
/// between the crossings along the curve (for a hyperbola the one with the same ordinate in the
/// pair frame). Pieces of a straight GV boundary can be long, and along them the parameter is far
/// from proportional to the chord. When `param` gives nothing strictly inside the piece (it may
/// give `NaN` for curves whose parameter is proportional to the arc), the proportional parameter
/// is used.
pub(crate) fn refine_knots_with_points(
    point: impl Fn(f64) -> Coord<f64>,
    param: impl Fn(Coord<f64>) -> f64,
    knots: &[(f64, Coord<f64>)],
    cutters: &[Cutter],
    pad: f64,
) -> Vec<(f64, Coord<f64>)> {
    let mut out = Vec::with_capacity(knots.len() + 8);
    let mut cross = Vec::new();
    let Some(&(first, start)) = knots.first() else {
        return out;
    };
    out.push((first, start));
    // Hyperbolas: the level at each knot, shared by the two chords that meet there, and the
    // level's Lipschitz bound. A chord with both ends inside cannot cross (the region is convex);
    // one with both ends farther outside than the bound allows over half its length cannot
    // either. Only the rest need the closed form.
    let lipschitz: Vec<f64> = cutters
        .iter()
        .map(|c| match c {
            Cutter::Hyperbola(h) => h.level_lipschitz(),
            _ => 0.0,
        })
        .collect();
    let mut level_prev: Vec<f64> = cutters
        .iter()
        .map(|c| match c {
            Cutter::Hyperbola(h) => h.level(start),
            _ => 0.0,
        })
        .collect();
    for w in knots.windows(2) {
        let ((t0, a), (t1, b)) = (w[0], w[1]);
        if !cutters.is_empty() {
            let chord = Aabb::of_segment(a, b, pad);
            let half_len = 0.5 * fast_hypot((b - a).x, (b - a).y);
            cross.clear();
            for (k, c) in cutters.iter().enumerate() {
                if let Cutter::Hyperbola(h) = c {
                    let (la, lb) = (level_prev[k], h.level(b));
                    level_prev[k] = lb;
                    if (la <= 0.0 && lb <= 0.0) || la.min(lb) > lipschitz[k] * half_len {
                        continue;
                    }
                }
                c.crossings(a, b, &chord, &mut cross);
            }
            if cross.len() >= 2 {
                cross.sort_by(f64::total_cmp);
                for pair in cross.windows(2) {
                    let s = 0.5 * (pair[0] + pair[1]);
                    let mapped = param(lerp(a, b, s));
                    let t = if mapped > t0 && mapped < t1 {
                        mapped
                    } else {
                        t0 + s * (t1 - t0)
                    };
                    if t > t0 && t < t1 && out.last().is_some_and(|&(l, _)| t > l) {
                        out.push((t, point(t)));
                    }
                }
            }
        }
        out.push((t1, b));
    }
    out
}

/// Safety margin, relative to the normalised radius `1`, by which a box must clear an ellipse for
/// [`Cutter::may_meet`] to rule the ellipse out; it only has to exceed the rounding of the
/// normalised coordinates (about `1e-16`), and a larger one only makes the test more cautious.
const CLEARANCE: f64 = 1e-9;

impl Cutter {
    /// Whether this boundary may pass through the closed box `b`: `false` only when it provably
    /// does not (for an ellipse: the box lies strictly inside it or strictly outside it).
    fn may_meet(&self, b: &Aabb) -> bool {
        match self {
            Cutter::Ellipse(e, bbox) => bbox.overlaps(b) && !ellipse_clears_box(e, b),
            // Over the box's circumscribed disk.
            Cutter::Hyperbola(h) => {
                let (centre, r) = b.circumscribed();
                hyperbola_may_meet(h, centre, r)
            }
            Cutter::Segment(u, v) => Aabb::of_segment(*u, *v, 0.0).overlaps(b),
            Cutter::Grid(g) => g.may_meet(b.min, b.max),
        }
    }
}

/// Whether the box lies strictly inside or strictly outside the ellipse (by [`CLEARANCE`] in the
/// ellipse's normalised frame, where it is the unit disk and the box a parallelogram).
fn ellipse_clears_box(e: &Ellipse, b: &Aabb) -> bool {
    if !(e.a > 0.0 && e.b > 0.0) || e.is_empty() {
        return false;
    }
    let corners = [
        b.min,
        Coord {
            x: b.max.x,
            y: b.min.y,
        },
        b.max,
        Coord {
            x: b.min.x,
            y: b.max.y,
        },
    ]
    .map(|c| {
        let l = e.to_local(c);
        Coord {
            x: l.x / e.a,
            y: l.y / e.b,
        }
    });
    let r2 = |p: Coord<f64>| p.x * p.x + p.y * p.y;
    let inner = (1.0 - CLEARANCE) * (1.0 - CLEARANCE);
    if corners.iter().all(|&c| r2(c) < inner) {
        // The disk is convex and the parallelogram is the hull of its corners.
        return true;
    }
    let outer = (1.0 + CLEARANCE) * (1.0 + CLEARANCE);
    let mut origin_inside = true;
    for k in 0..4 {
        let (p, q) = (corners[k], corners[(k + 1) % 4]);
        let d = q - p;
        // The map to the normalised frame keeps the orientation: the corners run
        // counter-clockwise, and the origin is inside when it is left of every edge.
        if d.x * (-p.y) - d.y * (-p.x) < 0.0 {
            origin_inside = false;
        }
        let len2 = r2(d);
        let t = if len2 > 0.0 {
            (-(p.x * d.x + p.y * d.y) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let nearest = Coord {
            x: p.x + t * d.x,
            y: p.y + t * d.y,
        };
        if !(r2(nearest) > outer) {
            return false;
        }
    }
    !origin_inside
}

/// The knots of stage 2 ([`refine_knots`]) with the weight at every knot, `weight_at` applied to
/// the curve point there, skipping the work that cannot matter.
///
/// The uniform `knots` are taken `group` pieces at a time; `arc_pad` bounds how far the curve
/// strays from the chord of such a group of pieces. When no cutter can meet the box of that
/// chord grown by `arc_pad + pad` ([`Cutter::may_meet`]), the curve crosses no boundary there,
/// so the weight is the same at every point of the group and refinement would insert no knot:
/// with weight zero the group becomes one piece, which integrates to nothing as its pieces would;
/// otherwise, unless `keep_fine`, too, marked `true` in the third list (a *whole* group, smooth and
/// of constant weight, for a higher-order rule: [`integrate_weighted_pieces`]), and with
/// `keep_fine` its knots are kept with that weight, without evaluating the curve at them.
/// Other groups are refined knot by knot as [`refine_knots`] does, their pieces marked `false`.
/// Every knot returned is one [`refine_knots`] would return, with its weight; `group = 1` skips
/// nothing.
#[allow(clippy::too_many_arguments)]
pub(crate) fn weighted_knots(
    point: impl Fn(f64) -> Coord<f64>,
    knots: &[f64],
    group: usize,
    arc_pad: f64,
    cutters: &[Cutter],
    pad: f64,
    keep_fine: bool,
    weight_at: impl Fn(Coord<f64>) -> f64,
) -> (Vec<f64>, Vec<f64>, Vec<bool>) {
    let mut ts = Vec::with_capacity(knots.len() + 8);
    let mut ws = Vec::with_capacity(knots.len() + 8);
    let mut whole = Vec::with_capacity(knots.len() + 8);
    let mut cross = Vec::new();
    let Some(&first) = knots.first() else {
        return (ts, ws, whole);
    };
    let group = group.max(1);
    let mut pa = point(first);
    let mut wa = weight_at(pa);
    ts.push(first);
    ws.push(wa);
    // The cutters that may meet the current group: a chord of the group lies in the group's box,
    // so a cutter that provably misses that box (outside its bounding box, or with the box
    // strictly inside or outside it) has no crossing on any of its chords, and the refinement
    // below needs only the rest. With `group = 1` the group is the chord itself.
    let mut near: Vec<&Cutter> = Vec::with_capacity(cutters.len());
    let mut k0 = 0;
    while k0 + 1 < knots.len() {
        let k1 = (k0 + group).min(knots.len() - 1);
        let pb = point(knots[k1]);
        near.clear();
        if group > 1 {
            let arc = Aabb::of_segment(pa, pb, arc_pad + pad);
            near.extend(cutters.iter().filter(|c| c.may_meet(&arc)));
        } else {
            near.extend(cutters.iter());
        }
        let clean = group > 1 && near.is_empty();
        if clean && (wa == 0.0 || !keep_fine) {
            ts.push(knots[k1]);
            ws.push(wa);
            whole.push(wa != 0.0);
        } else if clean {
            for &t in &knots[k0 + 1..=k1] {
                ts.push(t);
                ws.push(wa);
                whole.push(false);
            }
        } else {
            let mut prev = pa;
            for k in k0..k1 {
                let (t0, t1) = (knots[k], knots[k + 1]);
                let b = if k + 1 == k1 { pb } else { point(t1) };
                if !near.is_empty() {
                    let chord = Aabb::of_segment(prev, b, pad);
                    cross.clear();
                    for c in &near {
                        c.crossings(prev, b, &chord, &mut cross);
                    }
                    if cross.len() >= 2 {
                        cross.sort_by(f64::total_cmp);
                        for pair in cross.windows(2) {
                            let s = 0.5 * (pair[0] + pair[1]);
                            let t = t0 + s * (t1 - t0);
                            if t > t0 && t < t1 && ts.last().is_some_and(|&l| t > l) {
                                ts.push(t);
                                ws.push(weight_at(point(t)));
                                whole.push(false);
                            }
                        }
                    }
                }
                ts.push(t1);
                ws.push(weight_at(b));
                whole.push(false);
                prev = b;
            }
            wa = ws.last().copied().unwrap_or(0.0);
        }
        pa = pb;
        k0 = k1;
    }
    (ts, ws, whole)
}

/// Splits every piece longer than `max_len` (measured by the chord between the knots' points)
/// into equal parameter steps, for curves whose flattening has no interior points (straight GV
/// boundaries), so that the quadrature sees short pieces. Knots come and go with their curve
/// points, `(t, point(t))`; `point` is evaluated at the inserted knots only.
pub(crate) fn subdivide_long(
    point: impl Fn(f64) -> Coord<f64>,
    knots: &[(f64, Coord<f64>)],
    max_len: f64,
) -> Vec<(f64, Coord<f64>)> {
    let mut out = Vec::with_capacity(knots.len());
    for w in knots.windows(2) {
        let ((t0, a), (t1, b)) = (w[0], w[1]);
        let len = fast_hypot((b - a).x, (b - a).y);
        out.push(w[0]);
        if max_len > 0.0 && len > max_len && len.is_finite() {
            // At most a few thousand pieces; the bound keeps a huge segment cheap.
            let n = (len / max_len).ceil().min(4096.0);
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let n_int = n as usize;
            for k in 1..n_int {
                let t = t0 + (t1 - t0) * k as f64 / n;
                out.push((t, point(t)));
            }
        }
    }
    if let Some(&last) = knots.last() {
        out.push(last);
    }
    out
}

/// Most weight changes searched for within one piece; beyond it the rest of the piece keeps the
/// last weight found (only reachable on pathological input).
const MAX_SWITCHES_PER_PIECE: usize = 8;

/// `∫ w(t) F(t) dt` over the knot range, `w` piecewise constant (module docs, stage 3).
///
/// `weight` must be a deterministic function of `t` (the bisection compares its values exactly);
/// pieces of weight zero are not integrated.
#[cfg(test)]
pub(crate) fn integrate_weighted<const K: usize>(
    knots: &[f64],
    rule: &[(f64, f64)],
    weight: impl Fn(f64) -> f64,
    integrand: impl FnMut(f64) -> [f64; K],
) -> [f64; K] {
    let knot_weights: Vec<f64> = knots.iter().map(|&t| weight(t)).collect();
    integrate_weighted_with(knots, &knot_weights, rule, weight, integrand)
}

/// [`integrate_weighted`] with the weights at the knots given (`knot_weights[k]` must equal
/// `weight(knots[k])`).
#[cfg(test)]
pub(crate) fn integrate_weighted_with<const K: usize>(
    knots: &[f64],
    knot_weights: &[f64],
    rule: &[(f64, f64)],
    weight: impl Fn(f64) -> f64,
    integrand: impl FnMut(f64) -> [f64; K],
) -> [f64; K] {
    integrate_weighted_pieces(
        knots,
        knot_weights,
        &[],
        rule,
        rule,
        weight,
        |_, _| None,
        integrand,
    )
}

/// [`integrate_weighted`] with a guess of where the weight switches: `locate(a, b)` may return a
/// parameter in `(a, b)` where it believes the first switch after `a` is (for example the root of
/// the one boundary function that changes sign between `a` and `b`, by [`illinois_root`]). The
/// guess is used only if the weight is `w(a)` just before it and differs just after it (a few
/// ulps either side); otherwise, or on `None`, the switch is bisected as usual. Either way the
/// switch is located on the exact weight.
#[cfg(test)]
pub(crate) fn integrate_weighted_located<const K: usize>(
    knots: &[f64],
    rule: &[(f64, f64)],
    weight: impl Fn(f64) -> f64,
    locate: impl Fn(f64, f64) -> Option<f64>,
    integrand: impl FnMut(f64) -> [f64; K],
) -> [f64; K] {
    let knot_weights: Vec<f64> = knots.iter().map(|&t| weight(t)).collect();
    integrate_weighted_pieces(
        knots,
        &knot_weights,
        &[],
        rule,
        rule,
        weight,
        locate,
        integrand,
    )
}

/// [`integrate_weighted_with`], with the pieces marked in `whole` (from [`weighted_knots`]: whole
/// groups of pieces of constant weight on which the curve meets no other boundary) integrated
/// with `whole_rule` instead of `rule`, and switches located as in
/// [`integrate_weighted_located`]. Such a piece spans `group` quadrature pieces, so its integrand
/// is as smooth on it as on `group` of them; the caller chooses a rule whose error there is as far
/// below the tolerances (module docs, stage 3).
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate_weighted_pieces<const K: usize>(
    knots: &[f64],
    knot_weights: &[f64],
    whole: &[bool],
    rule: &[(f64, f64)],
    whole_rule: &[(f64, f64)],
    weight: impl Fn(f64) -> f64,
    locate: impl Fn(f64, f64) -> Option<f64>,
    mut integrand: impl FnMut(f64) -> [f64; K],
) -> [f64; K] {
    let mut total = [0.0; K];
    for_each_piece(knots, knot_weights, weight, locate, |k, a, b, w| {
        let rule = if whole.get(k).copied().unwrap_or(false) {
            whole_rule
        } else {
            rule
        };
        let len = b - a;
        for &(s, wt) in rule {
            let f = integrand(a + s * len);
            for c in 0..K {
                total[c] += w * wt * len * f[c];
            }
        }
    });
    total
}

/// `Σ w (F(b) − F(a))` over the pieces `[a, b]` of constant weight `w` ([`for_each_piece`]): the
/// weighted integral of an integrand whose antiderivative `F` has a closed form. Consecutive
/// pieces share an end, where `F` is evaluated once.
pub(crate) fn integrate_closed<const K: usize>(
    knots: &[f64],
    knot_weights: &[f64],
    weight: impl Fn(f64) -> f64,
    locate: impl Fn(f64, f64) -> Option<f64>,
    antiderivative: impl Fn(f64) -> [f64; K],
) -> [f64; K] {
    let mut last: Option<(f64, [f64; K])> = None;
    let mut sum = [0.0; K];
    for_each_piece(knots, knot_weights, weight, locate, |_, a, b, w| {
        let fa = match last {
            Some((t, f)) if t == a => f,
            _ => antiderivative(a),
        };
        let fb = antiderivative(b);
        last = Some((b, fb));
        for k in 0..K {
            sum[k] += w * (fb[k] - fa[k]);
        }
    });
    sum
}

/// The pieces of constant weight of [`integrate_weighted_pieces`], in order, switches located as
/// there: `piece(k, a, b, w)` for each subinterval `[a, b]` of the knot piece `k` on which the
/// weight is `w`, skipping empty pieces and those of weight zero (or not finite). For integrands
/// with a closed form, such as `∫ φ γ' dt = φ Δγ` along any curve for a constant density.
pub(crate) fn for_each_piece(
    knots: &[f64],
    knot_weights: &[f64],
    weight: impl Fn(f64) -> f64,
    locate: impl Fn(f64, f64) -> Option<f64>,
    mut piece: impl FnMut(usize, f64, f64, f64),
) {
    let mut emit = |k: usize, a: f64, b: f64, w: f64| {
        if b > a && w != 0.0 && w.is_finite() {
            piece(k, a, b, w);
        }
    };
    let Some(&w_first) = knot_weights.first() else {
        return;
    };
    let mut w_prev = w_first;
    for (k, (pair, &wb)) in knots.windows(2).zip(&knot_weights[1..]).enumerate() {
        let (ta, tb) = (pair[0], pair[1]);
        let (mut left, mut wl) = (ta, w_prev);
        for _ in 0..MAX_SWITCHES_PER_PIECE {
            if wl == wb {
                break;
            }
            let guessed = locate(left, tb).and_then(|r| {
                let w = 4.0 * f64::EPSILON * r.abs().max(f64::MIN_POSITIVE);
                let (lo, hi) = (r - w, r + w);
                (lo > left && hi < tb && weight(lo) == wl && weight(hi) != wl).then_some((lo, hi))
            });
            let (lo, hi) = guessed.unwrap_or_else(|| bisect_switch(&weight, left, tb, wl));
            emit(k, left, lo, wl);
            left = hi;
            wl = weight(hi);
        }
        emit(k, left, tb, wl);
        w_prev = wb;
    }
}

/// Whether the boundary of `h` can meet the closed disk of radius `r` about `centre`: not when the
/// level there exceeds its Lipschitz bound times `r` in magnitude (the level keeps its sign over
/// the disk).
pub(crate) fn hyperbola_may_meet(h: &HyperbolicHalfPlane, centre: Coord<f64>, r: f64) -> bool {
    !(h.level(centre).abs() > h.level_lipschitz() * r)
}

/// Where a curve crosses a boundary between parameters `a` and `b` (points `pa`, `pb`), for a
/// `locate` guess of [`for_each_piece`]: the [`illinois_root`] of `level ∘ point` when the level
/// is on opposite sides of zero at the two ends, `None` otherwise.
// Inlined: out of line, its closures' level functions were not, and the two gradients took 1 %
// (disk) and 2.4 % (PTZ) more instructions.
#[inline]
pub(crate) fn side_change_root(
    level: impl Fn(Coord<f64>) -> f64,
    point: impl Fn(f64) -> Coord<f64>,
    (a, pa): (f64, Coord<f64>),
    (b, pb): (f64, Coord<f64>),
) -> Option<f64> {
    let (la, lb) = (level(pa), level(pb));
    ((la <= 0.0) != (lb <= 0.0)).then(|| illinois_root(|t| level(point(t)), a, b, la, lb))
}

/// The root in `[a, b]` of a continuous `f` with `f(a) = fa`, `f(b) = fb` on opposite sides of
/// `0` (inside `≤ 0`, outside `> 0`), by the Illinois variant of regula falsi: superlinear on the
/// smooth boundary functions of the gradients, a few evaluations where bisection takes fifty.
/// Returns the middle of the final bracket (a few ulps wide, or after 64 steps).
pub(crate) fn illinois_root(f: impl Fn(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    let (mut lo, mut hi, mut flo, mut fhi) = (a, b, fa, fb);
    // `side` remembers which end moved last, to halve the other end's value when it repeats.
    let mut side = 0;
    for _ in 0..64 {
        if (hi - lo).abs() <= 4.0 * f64::EPSILON * lo.abs().max(hi.abs()).max(f64::MIN_POSITIVE) {
            break;
        }
        let mut t = (lo * fhi - hi * flo) / (fhi - flo);
        if !(t > lo.min(hi) && t < lo.max(hi)) {
            t = 0.5 * (lo + hi);
        }
        let ft = f(t);
        if !ft.is_finite() {
            break;
        }
        if (ft <= 0.0) == (flo <= 0.0) {
            lo = t;
            flo = ft;
            if side == -1 {
                fhi *= 0.5;
            }
            side = -1;
        } else {
            hi = t;
            fhi = ft;
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        }
    }
    0.5 * (lo + hi)
}

/// Adjacent parameters `lo < hi` in `[left, right]` with `weight(lo) = w_left ≠ weight(hi)`
/// (assuming `weight(right) ≠ w_left`).
fn bisect_switch(weight: &impl Fn(f64) -> f64, left: f64, right: f64, w_left: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (left, right);
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if weight(mid) == w_left {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_weight_is_split_exactly() {
        // ∫_0^1 w(t) dt with w = 1 on [0.3, 0.7] and 0 elsewhere, all inside one piece: the knot
        // between the two crossings comes from the segment cutters.
        let point = |t: f64| Coord { x: t, y: 0.0 };
        let cutters = [
            Cutter::Segment(Coord { x: 0.3, y: -1.0 }, Coord { x: 0.3, y: 1.0 }),
            Cutter::Segment(Coord { x: 0.7, y: -1.0 }, Coord { x: 0.7, y: 1.0 }),
        ];
        let knots = refine_knots(point, &[0.0, 1.0], &cutters, 0.0);
        assert_eq!(knots, vec![0.0, 0.5, 1.0]);
        let w = |t: f64| if (0.3..=0.7).contains(&t) { 1.0 } else { 0.0 };
        let [v] = integrate_weighted(&knots, &GAUSS5, w, |t| [2.0 * t]);
        // ∫_0.3^0.7 2t dt = 0.49 − 0.09.
        assert!((v - 0.4).abs() < 1e-14, "{v}");
        // Without the separating knot both ends have weight 0 and the piece is skipped.
        let [missed] = integrate_weighted(&[0.0, 1.0], &GAUSS5, w, |t| [2.0 * t]);
        assert_eq!(missed, 0.0);
    }

    #[test]
    fn several_switches_in_one_piece_are_all_found() {
        let w = |t: f64| {
            if t < 0.25 {
                1.0
            } else if t < 0.5 {
                3.0
            } else {
                2.0
            }
        };
        let [v] = integrate_weighted(&[0.0, 1.0], &GAUSS3, w, |_| [1.0]);
        assert!((v - (0.25 + 0.75 + 1.0)).abs() < 1e-14, "{v}");
    }

    /// Grouped knots skip work but not knots or weights: on random ellipse arcs among random
    /// ellipses (some tiny, which a group's box can hold whole) and the edges of a square, with a
    /// weight that depends on membership in each of them, `weighted_knots` with groups of 8 keeps
    /// only knots of groups of 1 with their weights, leaves out only knots inside groups of one
    /// weight, and integrates to the same value: exactly when the groups keep their pieces, to
    /// rounding with whole groups under the five-point rule. A box test that missed a crossing
    /// would change a weight or leave out a knot where the weight changes.
    #[test]
    fn grouping_keeps_every_knot_and_weight() {
        use gvcover_geometry::Region;
        let tol = Tolerance::for_extent(4.0);
        let region = Region::new(
            vec![
                Coord { x: 0.0, y: 0.0 },
                Coord { x: 3.0, y: 0.0 },
                Coord { x: 3.0, y: 3.0 },
                Coord { x: 0.0, y: 3.0 },
            ],
            vec![],
        )
        .unwrap_or_else(|_| unreachable!());
        let mut state = 0x1234_5678_9abc_def1_u64;
        let mut u = |lo: f64, hi: f64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            lo + (hi - lo) * (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut skipped = 0;
        for case in 0..60 {
            let e = Ellipse::new(
                Coord {
                    x: u(0.2, 2.8),
                    y: u(0.2, 2.8),
                },
                u(0.2, 0.6),
                u(0.1, 0.6),
                u(0.0, 3.2),
            );
            // Four ellipses of the footprints' sizes, and two tiny ones on the curve, which a
            // group's box can hold whole.
            let mut others: Vec<Ellipse> = (0..2)
                .map(|_| {
                    let t = u(0.0, 6.3);
                    let r = u(0.002, 0.02);
                    Ellipse::new(e.point(t), r, 0.5 * r, u(0.0, 3.2))
                })
                .collect();
            others.extend((0..4).map(|_| {
                Ellipse::new(
                    Coord {
                        x: e.center.x + u(-0.8, 0.8),
                        y: e.center.y + u(-0.8, 0.8),
                    },
                    u(0.1, 0.7),
                    u(0.1, 0.7),
                    u(0.0, 3.2),
                )
            }));
            let pad = 2.0 * tol.chord_m;
            let mut cutters: Vec<Cutter> = others
                .iter()
                .map(|o| Cutter::Ellipse(*o, Aabb::of_ellipse(o, pad)))
                .collect();
            cutters.extend(region_cutters(&region, &Aabb::of_ellipse(&e, pad)));
            let weight_at = |p: Coord<f64>| {
                let mut w = if region.contains(p) { 1.0 } else { 0.0 };
                for (k, o) in others.iter().enumerate() {
                    let l = o.to_local(p);
                    if (l.x / o.a).powi(2) + (l.y / o.b).powi(2) <= 1.0 {
                        w *= 0.5 + k as f64;
                    }
                }
                w
            };
            let knots = ellipse_knots(&e, &tol);
            let dt = 8.0 * (knots[1] - knots[0]);
            let arc_pad = e.a.max(e.b) * dt * dt / 8.0;
            let point = |t: f64| e.point(t);
            let f = |s: f64| [s.sin() + 2.0 + (3.0 * s).cos()];
            let weight = |s: f64| weight_at(point(s));
            let fine = weighted_knots(point, &knots, 1, 0.0, &cutters, pad, true, weight_at);
            assert!(fine.2.iter().all(|w| !w));
            let reference = integrate_weighted_with(&fine.0, &fine.1, &GAUSS3, weight, f);
            for keep_fine in [true, false] {
                let grouped = weighted_knots(
                    point, &knots, 8, arc_pad, &cutters, pad, keep_fine, weight_at,
                );
                let [v] = integrate_weighted_pieces(
                    &grouped.0,
                    &grouped.1,
                    &grouped.2,
                    &GAUSS3,
                    &GAUSS5,
                    weight,
                    |_, _| None,
                    f,
                );
                if keep_fine {
                    assert_eq!(v, reference[0], "case {case}");
                } else {
                    assert!(
                        (v - reference[0]).abs() <= 1e-13 * reference[0].abs(),
                        "case {case}"
                    );
                }
                let mut j = 0;
                for (t, w) in grouped.0.iter().zip(&grouped.1) {
                    while j < fine.0.len() && fine.0[j] < *t {
                        assert_eq!(
                            fine.1[j], *w,
                            "case {case}: the weight changes inside a group"
                        );
                        j += 1;
                    }
                    assert_eq!(fine.0.get(j), Some(t), "case {case}");
                    assert_eq!(fine.1.get(j), Some(w), "case {case} at {t}");
                    j += 1;
                }
                skipped += fine.0.len() - grouped.0.len();
            }
        }
        assert!(skipped > 1000, "only {skipped} knots skipped");
    }

    #[test]
    fn a_hyperbola_crossing_one_chord_twice_still_separates_its_crossings() {
        // The GV boundary of q_i = (0, 0) against q_j = (2, 0), radii 0.4: vertex at x = 0.6,
        // the region `x ≤ 1 − 0.4 sqrt(1 + y²/β²)` (β² = 0.84) on q_i's side. The vertical chord
        // x = 0.55 from y = −1 to 1 has both ends outside and crosses the branch twice
        // (y = ±0.472); a chord at x = −3 lies inside and one at x = 5 far outside: neither
        // crosses.
        let h =
            HyperbolicHalfPlane::new(Coord { x: 0.0, y: 0.0 }, 0.4, Coord { x: 2.0, y: 0.0 }, 0.4);
        let cutters = [Cutter::Hyperbola(h)];
        let vertical = |x: f64| move |t: f64| Coord { x, y: t };
        let knots = refine_knots(vertical(0.55), &[-1.0, 1.0], &cutters, 0.0);
        assert_eq!(knots.len(), 3, "{knots:?}");
        assert!(knots[1].abs() < 0.05, "{knots:?}");
        for x in [-3.0, 5.0] {
            assert_eq!(
                refine_knots(vertical(x), &[-1.0, 1.0], &cutters, 0.0),
                vec![-1.0, 1.0]
            );
        }
    }

    #[test]
    fn illinois_finds_roots_to_a_few_ulps() {
        let f = |t: f64| t.cos() - 0.3; // root acos(0.3), inside (≤ 0) beyond it
        let (a, b) = (0.0, 2.0);
        let r = illinois_root(f, a, b, f(a), f(b));
        assert!((r - 0.3_f64.acos()).abs() < 1e-15, "{r}");
        // Either orientation of the bracket.
        let r = illinois_root(f, b, a, f(b), f(a));
        assert!((r - 0.3_f64.acos()).abs() < 1e-15, "{r}");
    }

    #[test]
    fn a_located_switch_matches_the_bisected_one_and_a_wrong_guess_is_ignored() {
        let w = |t: f64| if t < 0.3 { 1.0 } else { 0.0 };
        let f = |t: f64| t * t * t;
        let [exact] = integrate_weighted(&[0.0, 1.0], &GAUSS3, w, |t| [f(t)]);
        let [good] =
            integrate_weighted_located(&[0.0, 1.0], &GAUSS3, w, |_, _| Some(0.3), |t| [f(t)]);
        let [wrong] =
            integrate_weighted_located(&[0.0, 1.0], &GAUSS3, w, |_, _| Some(0.6), |t| [f(t)]);
        let truth = 0.3_f64.powi(4) / 4.0;
        for v in [exact, good, wrong] {
            assert!((v - truth).abs() < 1e-15, "{v} vs {truth}");
        }
    }

    /// Every chord whose ends lie on either side of a Voronoi bisector crosses it once, whatever
    /// the rounding of the crossing point's distance from it (a branch test meant for hyperbolas
    /// once rejected about half of them).
    #[test]
    fn chords_across_a_bisector_cross_it_once() {
        let h = HyperbolicHalfPlane::new(
            Coord { x: 0.3, y: 1.7 },
            0.0,
            Coord { x: 2.9, y: -0.4 },
            0.0,
        );
        let mut state = 11_u64;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut crossed = 0;
        for _ in 0..2000 {
            let a = Coord {
                x: 4.0 * next() - 1.0,
                y: 4.0 * next() - 1.0,
            };
            let b = Coord {
                x: 4.0 * next() - 1.0,
                y: 4.0 * next() - 1.0,
            };
            let (la, lb) = (h.level(a), h.level(b));
            if (la <= 0.0) == (lb <= 0.0) || la.abs() < 1e-9 || lb.abs() < 1e-9 {
                continue;
            }
            let mut out = Vec::new();
            Cutter::Hyperbola(h).crossings(a, b, &Aabb::of_segment(a, b, 0.0), &mut out);
            assert_eq!(out.len(), 1, "{a:?} -> {b:?}: {out:?}");
            crossed += 1;
        }
        assert!(crossed > 500, "{crossed}");
    }

    #[test]
    fn long_pieces_are_subdivided() {
        let point = |t: f64| Coord { x: 3.0 * t, y: 0.0 };
        let k = subdivide_long(point, &[(0.0, point(0.0)), (1.0, point(1.0))], 1.0);
        let ts: Vec<f64> = k.iter().map(|&(t, _)| t).collect();
        assert_eq!(ts, vec![0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0]);
        assert!(k.iter().all(|&(t, p)| p == point(t)));
    }
}
