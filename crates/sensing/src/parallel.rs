//! The exact erosion of an ellipse by a disk: its inner parallel set (the `exact`
//! erosion mode of [`docs/model.md` §2](https://github.com/gvcover/gvcover/blob/main/docs/model.md#2-guaranteed-footprint-eqs-8-13)).
//!
//! For an ellipse `E` with boundary `γ(t) = c + R(θ) [a cos t, b sin t]` and unit outward normal
//! `n(t)`, the erosion by a disk of radius `r` is `E ⊖ r = {p : dist(p, ∁E) ≥ r}`. It is convex,
//! empty once `r ≥ min(a, b)`, and its boundary is the set of points at distance exactly `r` from
//! `∂E`, which is part of the inner offset curve `P(t) = γ(t) − r n(t)`.
//!
//! While `r` is at most the smallest radius of curvature `ρ_min = min(a, b)² / max(a, b)` the
//! offset curve is the whole boundary. Beyond it, the offset curve grows a swallowtail at each end
//! of the major axis: its parameters `t` within `t*` of a major-axis end trace a loop (through two
//! cusps, where the radius of curvature equals `r`) outside the set, and the true boundary is the
//! rest, with a corner at the self-intersection `P(±t*)`, on the major axis. With `A ≥ B` the
//! semi-axes and `t` measured from the major-axis end, the offset point is
//! `(cos t (A − r B / N), sin t (B − r A / N))`, `N = sqrt(B² cos² t + A² sin² t)`; its minor-axis
//! coordinate vanishes for `t ≠ 0` when `N = r A / B`, that is
//!
//! `tan t* = sqrt(r² A² − B⁴) / (A sqrt(B² − r²))`,
//!
//! and the corners are at `±cos t* (A² − B²) / A` along the major axis.
//!
//! **Parameterisation.** The boundary parameter `s ∈ [0, 2π)` is the ellipse parameter `t` with
//! the two trimmed intervals squeezed out: the ends of the minor axis stay where they are
//! (`s = t` there), and on each of the two arcs between corners, `t` is an affine function of `s`,
//! `t = s_c + k (s − s_c)` with `s_c` the minor-axis end of the arc and `k = 1 − t* / (π/2)`. So
//! the corners sit at the `s` of the major-axis ends (`s = 0, π` when the first semi-axis `a` is
//! the larger, `s = π/2, 3π/2` otherwise), every quarter `[jπ/2, (j+1)π/2]` is one smooth arc, and
//! when nothing is trimmed (`t* = 0`, `k = 1`) `s` is exactly the ellipse parameter. `point` is
//! continuous, periodic and counter-clockwise, [`param`](ConvexRegion::param) inverts it, and
//! [`tangent`](ConvexRegion::tangent) is `dP/ds = k (1 − r / ρ(t)) γ′(t)`, positive multiples of
//! the ellipse's tangent; at a corner it is the tangent of the arc that starts there.
//!
//! **Level function.** `level(p) = r + sd(p)` with `sd` the signed distance to `E` (negative
//! inside): `r − dist(p, ∂E)` inside `E`, `r + dist(p, E)` outside. The signed distance to a convex
//! set is convex, so the level is convex, and it is `≤ 0` exactly on the erosion. Distances come
//! from [`nearest_on_ellipse`].

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use gvcover_geometry::{ConvexRegion, Coord, Ellipse, Tolerance};

use crate::nearest_on_ellipse;

/// `{p : dist(p, ∁E) ≥ r}` for an ellipse `E` and a radius `r ≥ 0`: the exact erosion of `E` by a
/// disk (module docs for the boundary, its parameterisation and the level function).
///
/// Empty when `r ≥ min(a, b)`, and also, rather than silently growing, when `r` is negative or not
/// finite. `r = 0` gives the ellipse itself.
///
/// ```
/// use gvcover_geometry::{ConvexRegion, Coord, Ellipse};
/// use gvcover_sensing::InnerParallelEllipse;
/// let e = Ellipse::new(Coord { x: 0.0, y: 0.0 }, 1.0, 0.3, 0.0);
/// let eroded = InnerParallelEllipse::new(e, 0.2);
/// // r = 0.2 exceeds the smallest radius of curvature b²/a = 0.09: the ends are trimmed, and
/// // the corner on the major axis is at cos t* (a² − b²)/a, short of a − r = 0.8.
/// let corner = eroded.point(0.0);
/// assert!(corner.y.abs() < 1e-12 && corner.x < 0.8);
/// assert!(eroded.level(Coord { x: 0.79, y: 0.0 }) > 0.0);
/// assert!(eroded.level(Coord { x: 0.5, y: 0.0 }) < 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InnerParallelEllipse {
    /// The ellipse being eroded.
    pub ellipse: Ellipse,
    /// The erosion radius, metres.
    pub r: f64,
    /// Half-width `t*` of the trimmed parameter interval around each major-axis end (0 when the
    /// offset curve has no swallowtail, `π/2` when the set is empty).
    trim_rad: f64,
}

impl InnerParallelEllipse {
    /// The erosion of `ellipse` by a disk of radius `r`.
    pub fn new(ellipse: Ellipse, r: f64) -> Self {
        let (big, small) = (ellipse.a.max(ellipse.b), ellipse.a.min(ellipse.b));
        let trim_rad = if !(r >= 0.0 && r < small) {
            FRAC_PI_2
        } else if r * big <= small * small {
            0.0
        } else {
            let sin = ((r * big - small * small) * (r * big + small * small)).sqrt();
            let cos = big * ((small - r) * (small + r)).sqrt();
            sin.atan2(cos)
        };
        Self {
            ellipse,
            r,
            trim_rad,
        }
    }

    /// The half-width `t*` of the ellipse-parameter interval trimmed around each end of the major
    /// axis: `0` when `r ≤ min(a, b)² / max(a, b)` (the offset curve is the whole boundary).
    pub fn trim_rad(&self) -> f64 {
        self.trim_rad
    }

    /// Whether the boundary has corners (the offset curve's swallowtails are trimmed).
    pub fn is_trimmed(&self) -> bool {
        self.trim_rad > 0.0 && !self.is_empty()
    }

    /// The boundary parameters `s` of the two corners on the major axis, when trimmed, ascending in
    /// `[0, 2π)`.
    pub fn corner_params(&self) -> Option<[f64; 2]> {
        self.is_trimmed().then(|| {
            let major = (self.minor_end_rad() + FRAC_PI_2).rem_euclid(PI);
            [major, major + PI]
        })
    }

    /// The ellipse parameter `t` of boundary parameter `s`: the boundary point is
    /// `γ(t) − r n(t)`.
    pub fn ellipse_param(&self, s: f64) -> f64 {
        let centre = self.arc_centre(s);
        centre + self.squeeze() * (s - centre)
    }

    /// The ellipse parameter of a minor-axis end (the other is `π` further).
    fn minor_end_rad(&self) -> f64 {
        if self.ellipse.a >= self.ellipse.b {
            FRAC_PI_2
        } else {
            0.0
        }
    }

    /// `k = 1 − t*/(π/2)`, the slope `dt/ds` on every arc.
    fn squeeze(&self) -> f64 {
        1.0 - self.trim_rad / FRAC_PI_2
    }

    /// The minor-axis end `s_c` (`= t_c`) of the arc holding `s`; a corner belongs to the arc
    /// that starts there.
    fn arc_centre(&self, s: f64) -> f64 {
        let m = self.minor_end_rad();
        m + PI * ((s - m) / PI + 0.5).floor()
    }

    /// The offset point `γ(t) − r n(t)`.
    fn offset_point(&self, t: f64) -> Coord<f64> {
        let (p, n) = (self.ellipse.point(t), self.ellipse.normal(t));
        Coord {
            x: p.x - self.r * n.x,
            y: p.y - self.r * n.y,
        }
    }

    /// `dP/dt = (1 − r/ρ(t)) γ′(t)`, with `ρ = N³/(ab)` the radius of curvature.
    fn offset_tangent(&self, t: f64) -> Coord<f64> {
        let (a, b) = (self.ellipse.a, self.ellipse.b);
        let (s, c) = t.sin_cos();
        let speed = (a * s).hypot(b * c);
        let factor = 1.0 - self.r * a * b / (speed * speed * speed);
        let d = self.ellipse.tangent(t);
        Coord {
            x: factor * d.x,
            y: factor * d.y,
        }
    }
}

impl ConvexRegion for InnerParallelEllipse {
    /// `r + sd(p)`, `sd` the signed distance to the ellipse (module docs).
    fn level(&self, p: Coord<f64>) -> f64 {
        if self.is_empty() {
            return f64::INFINITY;
        }
        self.r + nearest_on_ellipse(&self.ellipse, p).signed_distance_m()
    }

    fn point(&self, s: f64) -> Coord<f64> {
        self.offset_point(self.ellipse_param(s))
    }

    fn tangent(&self, s: f64) -> Coord<f64> {
        let d = self.offset_tangent(self.ellipse_param(s));
        let k = self.squeeze();
        Coord {
            x: k * d.x,
            y: k * d.y,
        }
    }

    /// The parameter of the nearest ellipse point (an inner offset point's nearest ellipse point is
    /// the one it was offset from), mapped to `s`; ellipse parameters in a trimmed interval map to
    /// its corner.
    fn param(&self, p: Coord<f64>) -> f64 {
        let k = self.squeeze();
        if !(k > 0.0) {
            return 0.0;
        }
        let t = nearest_on_ellipse(&self.ellipse, p).param_rad;
        let centre = self.arc_centre(t);
        let kept = FRAC_PI_2 - self.trim_rad;
        let s = centre + (t - centre).clamp(-kept, kept) / k;
        s.rem_euclid(TAU)
    }

    fn period(&self) -> Option<f64> {
        Some(TAU)
    }

    fn is_empty(&self) -> bool {
        let small = self.ellipse.a.min(self.ellipse.b);
        self.ellipse.is_empty() || !(self.r >= 0.0 && self.r < small)
    }

    /// Flattens each smooth arc between corners separately (with the trait's default bisection,
    /// on the arc's own one-sided tangents), and keeps the corners as vertices.
    fn flatten_arc(&self, t0: f64, t1: f64, tol: &Tolerance, out: &mut Vec<(Coord<f64>, f64)>) {
        if !(t0 < t1) || !t1.is_finite() || !t0.is_finite() {
            return;
        }
        let mut start = t0;
        if self.is_trimmed() {
            // Corners sit halfway between consecutive minor-axis ends.
            let first_corner = self.arc_centre(t0) + FRAC_PI_2;
            // `t1 − t0` is at most a period or two in every caller; the bound keeps a huge interval
            // from looping for long.
            for j in 0..8 {
                let corner = first_corner + PI * f64::from(j);
                if corner >= t1 {
                    break;
                }
                if corner > start {
                    Arc {
                        set: self,
                        centre: corner - FRAC_PI_2,
                    }
                    .flatten_arc(start, corner, tol, out);
                    out.push((self.point(corner), corner));
                    start = corner;
                }
            }
        }
        let centre = self.arc_centre(0.5 * (start + t1));
        Arc { set: self, centre }.flatten_arc(start, t1, tol, out);
    }
}

/// One smooth arc of the boundary, between two corners (or the whole boundary when untrimmed),
/// parameterised like the set but without switching arcs: its `tangent` at a corner is the limit
/// from inside the arc, so the default flattening's turning test does not see the corner.
///
/// Only [`point`](ConvexRegion::point), [`tangent`](ConvexRegion::tangent) and the default
/// [`flatten_arc`](ConvexRegion::flatten_arc) are used; the rest delegates to the set.
struct Arc<'a> {
    set: &'a InnerParallelEllipse,
    /// The minor-axis end `s_c` of the arc.
    centre: f64,
}

impl Arc<'_> {
    fn ellipse_param(&self, s: f64) -> f64 {
        self.centre + self.set.squeeze() * (s - self.centre)
    }
}

impl ConvexRegion for Arc<'_> {
    fn level(&self, p: Coord<f64>) -> f64 {
        self.set.level(p)
    }

    fn point(&self, s: f64) -> Coord<f64> {
        self.set.offset_point(self.ellipse_param(s))
    }

    fn tangent(&self, s: f64) -> Coord<f64> {
        let d = self.set.offset_tangent(self.ellipse_param(s));
        let k = self.set.squeeze();
        Coord {
            x: k * d.x,
            y: k * d.y,
        }
    }

    fn param(&self, p: Coord<f64>) -> f64 {
        self.set.param(p)
    }

    fn period(&self) -> Option<f64> {
        None
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_abs_diff_eq;

    use super::*;

    fn ellipse(a: f64, b: f64, angle: f64) -> Ellipse {
        Ellipse::new(Coord { x: 0.4, y: -1.0 }, a, b, angle)
    }

    #[test]
    fn trim_is_zero_up_to_the_smallest_radius_of_curvature() {
        assert_eq!(
            InnerParallelEllipse::new(ellipse(1.0, 0.5, 0.0), 0.25).trim_rad(),
            0.0
        );
        assert!(InnerParallelEllipse::new(ellipse(1.0, 0.5, 0.0), 0.2500001).trim_rad() > 0.0);
        assert_eq!(
            InnerParallelEllipse::new(ellipse(0.7, 0.7, 0.0), 0.69).trim_rad(),
            0.0
        );
    }

    #[test]
    fn corner_lies_on_the_major_axis_where_the_offset_curve_crosses_it() {
        for (a, b) in [(1.0, 0.3), (0.3, 1.0)] {
            let set = InnerParallelEllipse::new(ellipse(a, b, 0.6), 0.2);
            let t = set.trim_rad();
            // Offset point at t* in the canonical frame: its minor-axis coordinate is zero.
            let (big, small) = (1.0_f64, 0.3_f64);
            let n = (small * t.cos()).hypot(big * t.sin());
            assert_abs_diff_eq!(t.sin() * (small - 0.2 * big / n), 0.0, epsilon = 1e-15);
            let [c0, c1] = set.corner_params().unwrap_or([f64::NAN; 2]);
            for (c, sign) in [(c0, 1.0), (c1, -1.0)] {
                let local = set.ellipse.to_local(set.point(c));
                let (along, across) = if a > b {
                    (local.x, local.y)
                } else {
                    (local.y, local.x)
                };
                assert_abs_diff_eq!(across, 0.0, epsilon = 1e-12);
                assert_abs_diff_eq!(
                    along,
                    sign * t.cos() * (big * big - small * small) / big,
                    epsilon = 1e-12
                );
            }
        }
    }

    #[test]
    fn point_is_continuous_and_param_inverts_it() {
        for (a, b, r) in [
            (1.0, 0.3, 0.2),
            (0.3, 1.0, 0.2),
            (1.0, 0.5, 0.1),
            (0.5, 0.5, 0.2),
            (1.0, 0.3, 0.0),
        ] {
            let set = InnerParallelEllipse::new(ellipse(a, b, -0.4), r);
            let n = 4000;
            for k in 0..n {
                let s = TAU * k as f64 / n as f64;
                let (p, q) = (set.point(s), set.point(s + TAU / n as f64));
                // Arc length per step is at most (max speed) · 2π/n < 2e-3 here.
                assert!((q.x - p.x).hypot(q.y - p.y) < 2e-3, "jump at s = {s}");
                let back = set.param(p);
                let ds = (back - s + PI).rem_euclid(TAU) - PI;
                assert_abs_diff_eq!(ds, 0.0, epsilon = 1e-9);
            }
            // Periodic.
            let (p0, p1) = (set.point(0.0), set.point(TAU));
            assert_abs_diff_eq!((p0.x - p1.x).hypot(p0.y - p1.y), 0.0, epsilon = 1e-12);
        }
    }

    #[test]
    fn tangent_is_the_derivative_of_point() {
        let set = InnerParallelEllipse::new(ellipse(1.0, 0.3, 0.9), 0.2);
        let h = 1e-6;
        for k in 0..97 {
            let s = TAU * (k as f64 + 0.3) / 97.0;
            let (p, q, d) = (set.point(s - h), set.point(s + h), set.tangent(s));
            assert_abs_diff_eq!((q.x - p.x) / (2.0 * h), d.x, epsilon = 1e-6);
            assert_abs_diff_eq!((q.y - p.y) / (2.0 * h), d.y, epsilon = 1e-6);
        }
    }

    #[test]
    fn boundary_is_counter_clockwise() {
        let set = InnerParallelEllipse::new(ellipse(1.0, 0.3, 0.0), 0.2);
        let c = set.ellipse.center;
        for k in 0..64 {
            let s = TAU * (k as f64 + 0.5) / 64.0;
            let (p, d) = (set.point(s), set.tangent(s));
            assert!((p.x - c.x) * d.y - (p.y - c.y) * d.x > 0.0);
        }
    }

    #[test]
    fn zero_radius_is_the_ellipse() {
        let e = ellipse(0.8, 0.5, 0.3);
        let set = InnerParallelEllipse::new(e, 0.0);
        for k in 0..16 {
            let t = TAU * k as f64 / 16.0;
            let (p, q) = (set.point(t), e.point(t));
            assert_abs_diff_eq!((p.x - q.x).hypot(p.y - q.y), 0.0, epsilon = 1e-15);
        }
        assert!(set.level(e.center) < 0.0 && set.level(Coord { x: 5.0, y: 5.0 }) > 0.0);
    }

    #[test]
    fn empty_from_the_minor_semi_axis_on_and_for_invalid_radii() {
        let e = ellipse(0.8, 0.5, 0.3);
        assert!(!InnerParallelEllipse::new(e, 0.4999).is_empty());
        for r in [0.5, 0.6, -0.1, f64::NAN, f64::INFINITY] {
            let set = InnerParallelEllipse::new(e, r);
            assert!(set.is_empty(), "r = {r}");
            assert_eq!(set.level(e.center), f64::INFINITY);
        }
    }
}
