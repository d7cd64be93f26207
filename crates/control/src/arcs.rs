//! Integrals along boundary arcs whose weight is piecewise constant.
//!
//! The boundary terms of both gradients are integrals `∫ w(γ(t)) F(t) dt` along a smooth curve
//! `γ`, where the weight `w` (a quality difference, or an indicator of lying in `Ω` and in a cell)
//! is constant except where `γ` crosses another boundary: another agent's guaranteed footprint,
//! a cell boundary, an edge of `Ω`. The integral is computed in three stages:
//!
//! 1. **Knots.** The caller gives a subdivision of the parameter range on which every piece turns
//!    by at most [`Tolerance::max_turn_rad`] and lies within [`Tolerance::chord_m`] of its chord
//!    (`ellipse_knots` for the closed curves: uniform in the ellipse parameter, which costs no
//!    curve evaluations).
//! 2. **Separation** (`refine_knots`). On each chord the crossings with every `Cutter` are
//!    solved (closed forms for conics and segments); where a chord crosses two or more boundaries
//!    a knot is inserted between consecutive crossings, so that no piece holds two weight changes
//!    that would cancel at its ends. Only a boundary that crosses the arc twice within one
//!    chord's sagitta of it (a near-tangency) can still be missed.
//! 3. **Splitting and quadrature** (`integrate_weighted`). Where the weight differs at the two
//!    ends of a piece, the switch is found by bisection on the exact weight (to adjacent floating
//!    point numbers, so crossings are exact whatever the flattening), and every piece of constant
//!    weight is integrated with Gauss–Legendre: three points (`GAUSS3`, exact for degree 5) on
//!    the pieces of footprint and disk boundaries, five (`GAUSS5`, degree 9) on the pieces of GV
//!    boundaries. The `n`-point rule's error on a piece of length `L` of an integrand varying on
//!    the scale `R` is about `c_n (L/R)^(2n+1) R f`, `c_3 ≈ 5e-7`, `c_5 ≈ 4e-13`: with the
//!    turning bound `L/R ≤ max_turn = 0.02` on closed conics, and pieces of GV boundaries cut to at
//!    most `extent/256` (their integrand varies on the scale of the distance to the foci), it is
//!    far below the flattening error of the objective itself.
//!
//! [`Tolerance::max_turn_rad`]: gvcover_geometry::Tolerance::max_turn_rad
//! [`Tolerance::chord_m`]: gvcover_geometry::Tolerance::chord_m

pub(crate) use gvcover_geometry::density::GAUSS5;
use gvcover_geometry::{ConvexRegion, Coord, Ellipse, HyperbolicHalfPlane, Region, Tolerance};

/// Gauss–Legendre nodes and weights on `[0, 1]`, three points (exact for degree 5).
pub(crate) const GAUSS3: [(f64, f64); 3] = [
    (0.112_701_665_379_258_31, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.887_298_334_620_741_7, 5.0 / 18.0),
];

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
        let by_turn = tau * (big / small) / tol.max_turn_rad;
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
}

/// An axis-aligned box `(min, max)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Aabb {
    pub(crate) min: Coord<f64>,
    pub(crate) max: Coord<f64>,
}

impl Aabb {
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
                let c = h.crossings(a, b, h.level(a), h.level(b));
                out.extend_from_slice(c.as_slice());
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
        }
    }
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
pub(crate) fn refine_knots(
    point: impl Fn(f64) -> Coord<f64>,
    knots: &[f64],
    cutters: &[Cutter],
    pad: f64,
) -> Vec<f64> {
    refine_knots_with_points(point, knots, cutters, pad)
        .into_iter()
        .map(|(t, _)| t)
        .collect()
}

/// [`refine_knots`], with the curve point at every knot (`point(t)`, evaluated once), so that the
/// weights at the knots need no second evaluation of the curve.
pub(crate) fn refine_knots_with_points(
    point: impl Fn(f64) -> Coord<f64>,
    knots: &[f64],
    cutters: &[Cutter],
    pad: f64,
) -> Vec<(f64, Coord<f64>)> {
    let mut out = Vec::with_capacity(knots.len() + 8);
    let mut cross = Vec::new();
    let Some(&first) = knots.first() else {
        return out;
    };
    let mut prev = point(first);
    out.push((first, prev));
    for w in knots.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        let (a, b) = (prev, point(t1));
        prev = b;
        if !cutters.is_empty() {
            let chord = Aabb::of_segment(a, b, pad);
            cross.clear();
            for c in cutters {
                c.crossings(a, b, &chord, &mut cross);
            }
            if cross.len() >= 2 {
                cross.sort_by(f64::total_cmp);
                for pair in cross.windows(2) {
                    let s = 0.5 * (pair[0] + pair[1]);
                    let t = t0 + s * (t1 - t0);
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

/// Splits every piece of `[t0, t1]` longer than `max_len` (measured by the chord between the
/// knots' points) into equal parameter steps, for curves whose flattening has no interior points
/// (straight GV boundaries), so that the quadrature sees short pieces.
pub(crate) fn subdivide_long(
    point: impl Fn(f64) -> Coord<f64>,
    knots: &[f64],
    max_len: f64,
) -> Vec<f64> {
    let mut out = Vec::with_capacity(knots.len());
    for w in knots.windows(2) {
        let (a, b) = (point(w[0]), point(w[1]));
        let len = (b - a).x.hypot((b - a).y);
        out.push(w[0]);
        if max_len > 0.0 && len > max_len && len.is_finite() {
            // At most a few thousand pieces; the bound keeps a huge segment cheap.
            let n = (len / max_len).ceil().min(4096.0);
            #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
            let n_int = n as usize;
            for k in 1..n_int {
                out.push(w[0] + (w[1] - w[0]) * k as f64 / n);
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
pub(crate) fn integrate_weighted_with<const K: usize>(
    knots: &[f64],
    knot_weights: &[f64],
    rule: &[(f64, f64)],
    weight: impl Fn(f64) -> f64,
    mut integrand: impl FnMut(f64) -> [f64; K],
) -> [f64; K] {
    let mut total = [0.0; K];
    let mut gauss = |a: f64, b: f64, w: f64, total: &mut [f64; K]| {
        if !(b > a) || w == 0.0 || !w.is_finite() {
            return;
        }
        let len = b - a;
        for &(s, wt) in rule {
            let f = integrand(a + s * len);
            for k in 0..K {
                total[k] += w * wt * len * f[k];
            }
        }
    };
    let Some(&w_first) = knot_weights.first() else {
        return total;
    };
    let mut w_prev = w_first;
    for (pair, &wb) in knots.windows(2).zip(&knot_weights[1..]) {
        let (ta, tb) = (pair[0], pair[1]);
        let (mut left, mut wl) = (ta, w_prev);
        for _ in 0..MAX_SWITCHES_PER_PIECE {
            if wl == wb {
                break;
            }
            let (lo, hi) = bisect_switch(&weight, left, tb, wl);
            gauss(left, lo, wl, &mut total);
            left = hi;
            wl = weight(hi);
        }
        gauss(left, tb, wl, &mut total);
        w_prev = wb;
    }
    total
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

    #[test]
    fn long_pieces_are_subdivided() {
        let point = |t: f64| Coord { x: 3.0 * t, y: 0.0 };
        let k = subdivide_long(point, &[0.0, 1.0], 1.0);
        assert_eq!(k, vec![0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0]);
    }
}
