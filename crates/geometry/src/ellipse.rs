//! Ellipses (and circles, their special case) as convex regions.

use std::f64::consts::{PI, TAU};

use geo::Coord;

use crate::Tolerance;
use crate::region::{ConvexRegion, Crossings, crossings_from_candidates, lerp, quadratic_roots};

/// The closed ellipse `{c + R(θ) [a u, b v] : u² + v² ≤ 1}`.
///
/// `a` is the semi-axis along the rotated x direction, `b` along the rotated y direction; either may
/// be the larger. The boundary is `γ(t) = c + R(θ) [a cos t, b sin t]`, counter-clockwise.
///
/// ```
/// use gvcover_geometry::{ConvexRegion, Ellipse};
/// use geo::Coord;
/// let e = Ellipse::new(Coord { x: 1.0, y: 2.0 }, 2.0, 1.0, 0.0);
/// assert!(e.level(Coord { x: 2.9, y: 2.0 }) < 0.0);
/// assert!(e.level(Coord { x: 1.0, y: 3.1 }) > 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    /// Centre.
    pub center: Coord<f64>,
    /// Semi-axis along the direction `angle_rad`.
    pub a: f64,
    /// Semi-axis perpendicular to it.
    pub b: f64,
    /// Rotation of the first axis from the x axis, radians.
    pub angle_rad: f64,
    cos: f64,
    sin: f64,
}

impl Ellipse {
    /// An ellipse with centre `center`, semi-axes `a` (along `angle_rad`) and `b`.
    pub fn new(center: Coord<f64>, a: f64, b: f64, angle_rad: f64) -> Self {
        let (sin, cos) = angle_rad.sin_cos();
        Self {
            center,
            a,
            b,
            angle_rad,
            cos,
            sin,
        }
    }

    /// The disk of radius `r` around `center`.
    pub fn circle(center: Coord<f64>, r: f64) -> Self {
        Self::new(center, r, r, 0.0)
    }

    /// How many chords of equal parameter steps [`flatten_arc`](ConvexRegion::flatten_arc) cuts
    /// an arc of parameter span `span` into (see there for the bound), `None` for an empty span
    /// or ellipse, or a tolerance that allows no step. Shared with the closed-form area of a
    /// flattened circle's pieces ([`crate::flattened_disk_area_in`]), which must count the chords
    /// the flattening draws.
    pub fn arc_chords(&self, span: f64, tol: &Tolerance) -> Option<usize> {
        if !(span > 0.0 && span.is_finite()) || self.is_empty() {
            return None;
        }
        let (big, small) = (self.a.max(self.b), self.a.min(self.b));
        let by_chord = if tol.chord_m < big {
            2.0 * (1.0 - tol.chord_m / big).acos()
        } else {
            PI
        };
        let by_turn = tol.max_turn_rad * small / big;
        let step = by_chord.min(by_turn);
        if !(step > 0.0) {
            return None;
        }
        // At most 2^24 chords per arc, as for the bisection default.
        let n = (span / step).ceil().min(16_777_216.0);
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        Some(n as usize)
    }

    /// The area `π a b` (zero for an empty ellipse).
    pub fn area(&self) -> f64 {
        if self.is_empty() {
            0.0
        } else {
            std::f64::consts::PI * self.a * self.b
        }
    }

    /// Coordinates of `p` in the ellipse's own frame (centre at the origin, first axis along x).
    pub fn to_local(&self, p: Coord<f64>) -> Coord<f64> {
        let d = p - self.center;
        Coord {
            x: self.cos * d.x + self.sin * d.y,
            y: -self.sin * d.x + self.cos * d.y,
        }
    }

    /// The world point of local coordinates `l`.
    pub fn to_world(&self, l: Coord<f64>) -> Coord<f64> {
        Coord {
            x: self.center.x + self.cos * l.x - self.sin * l.y,
            y: self.center.y + self.sin * l.x + self.cos * l.y,
        }
    }

    /// The boundary point and `dγ/dt` at `t` from one `sin_cos` (the trait's
    /// [`point`](ConvexRegion::point) and [`tangent`](ConvexRegion::tangent) each take one).
    pub fn point_and_tangent(&self, t: f64) -> (Coord<f64>, Coord<f64>) {
        let (s, c) = t.sin_cos();
        let (dx, dy) = (-self.a * s, self.b * c);
        (
            self.to_world(Coord {
                x: self.a * c,
                y: self.b * s,
            }),
            Coord {
                x: self.cos * dx - self.sin * dy,
                y: self.sin * dx + self.cos * dy,
            },
        )
    }

    /// The unit outward normal at parameter `t`.
    pub fn normal(&self, t: f64) -> Coord<f64> {
        let (s, c) = t.sin_cos();
        let (nx, ny) = (self.b * c, self.a * s);
        let n = nx.hypot(ny);
        Coord {
            x: (self.cos * nx - self.sin * ny) / n,
            y: (self.sin * nx + self.cos * ny) / n,
        }
    }
}

/// Samples of [`Ellipse::holds`] around the inner ellipse.
const HOLDS_SAMPLES: usize = 64;

/// How far below `1` the bound on `|u|²` must stay for [`Ellipse::holds`]: far above the rounding
/// of a boundary point and of a level (about `1e-15` relative), so that every computed point of
/// the inner boundary tests inside.
const HOLDS_MARGIN: f64 = 1e-9;

impl Ellipse {
    /// Whether `inner` certainly lies in this ellipse's interior, with a margin far above rounding:
    /// then every point of `inner`'s boundary, as [`ConvexRegion::point`] or a flattening computes
    /// it, has a negative [`level`](ConvexRegion::level) here. `false` means "not proven" (the
    /// ellipses may still be nested, barely); it is always `false` for an empty ellipse.
    ///
    /// In this ellipse's normalised frame `inner`'s boundary is `w(t) = D + U cos t + V sin t`, and
    /// the test is `max_t |w(t)|² < 1`. `Q = |w|²` is sampled at `HOLDS_SAMPLES` equally spaced
    /// `t`; between two samples `h` apart `Q` exceeds the larger of them by at most `M h² / 8`,
    /// where `M ≥ |Q''| = 2 |w'|² + 2 w · w''` is bounded by `2 (s² + (|D| + s) s)` with
    /// `s = |U| + |V|` (`w'' = D − w`). Sixty-four samples cost less than a tenth of the levels of
    /// a flattened boundary, and settle the nested extreme footprints of a PTZ camera (the
    /// footprint at the lower altitude is the higher one scaled about the nadir) in one pass.
    ///
    /// ```
    /// use gvcover_geometry::Ellipse;
    /// use geo::Coord;
    /// let big = Ellipse::new(Coord { x: 0.0, y: 0.0 }, 2.0, 1.0, 0.3);
    /// let small = Ellipse::new(Coord { x: 0.2, y: 0.1 }, 1.2, 0.5, 0.5);
    /// assert!(big.holds(&small));
    /// assert!(!small.holds(&big));
    /// assert!(!big.holds(&big));
    /// ```
    pub fn holds(&self, inner: &Ellipse) -> bool {
        if self.is_empty() || inner.is_empty() {
            return false;
        }
        let d = self.to_local(inner.center);
        // `inner`'s axes in this frame: rotation by the difference of the angles.
        let (cos, sin) = (
            self.cos * inner.cos + self.sin * inner.sin,
            self.cos * inner.sin - self.sin * inner.cos,
        );
        let (ia, ib) = (1.0 / self.a, 1.0 / self.b);
        let dd = Coord {
            x: d.x * ia,
            y: d.y * ib,
        };
        let u = Coord {
            x: inner.a * cos * ia,
            y: inner.a * sin * ib,
        };
        let v = Coord {
            x: -inner.b * sin * ia,
            y: inner.b * cos * ib,
        };
        let s = u.x.hypot(u.y) + v.x.hypot(v.y);
        let curvature = 2.0 * (s * s + (dd.x.hypot(dd.y) + s) * s);
        let h = TAU / HOLDS_SAMPLES as f64;
        let slack = curvature * h * h / 8.0;
        let limit = 1.0 - HOLDS_MARGIN - slack;
        if !(limit > 0.0) {
            return false;
        }
        // `(cos t, sin t)` by rotation through `h`; the recurrence's rounding (ulps) moves the
        // samples by far less than the margin covers.
        let (step_sin, step_cos) = h.sin_cos();
        let (mut c, mut sn) = (1.0_f64, 0.0_f64);
        for _ in 0..HOLDS_SAMPLES {
            let w = Coord {
                x: dd.x + u.x * c + v.x * sn,
                y: dd.y + u.y * c + v.y * sn,
            };
            if !(w.x * w.x + w.y * w.y <= limit) {
                return false;
            }
            (c, sn) = (c * step_cos - sn * step_sin, sn * step_cos + c * step_sin);
        }
        true
    }

    /// The coefficients `[A, B, C]` of `A s² + B s + C`, which is zero where the point
    /// `a + s (b − a)` lies on the boundary: `|u₀ + s Δu|² − 1` in the ellipse's normalised frame.
    pub fn segment_quadratic(&self, a: Coord<f64>, b: Coord<f64>) -> [f64; 3] {
        let (pa, pb) = (self.to_local(a), self.to_local(b));
        let u0 = Coord {
            x: pa.x / self.a,
            y: pa.y / self.b,
        };
        let du = Coord {
            x: (pb.x - pa.x) / self.a,
            y: (pb.y - pa.y) / self.b,
        };
        [
            du.x * du.x + du.y * du.y,
            2.0 * (u0.x * du.x + u0.y * du.y),
            u0.x * u0.x + u0.y * u0.y - 1.0,
        ]
    }
}

impl ConvexRegion for Ellipse {
    /// `‖[x/a, y/b]‖ − 1` in the local frame: convex, and zero exactly on the boundary.
    fn level(&self, p: Coord<f64>) -> f64 {
        if self.is_empty() {
            return f64::INFINITY;
        }
        let l = self.to_local(p);
        crate::region::fast_hypot(l.x / self.a, l.y / self.b) - 1.0
    }

    fn point(&self, t: f64) -> Coord<f64> {
        let (s, c) = t.sin_cos();
        self.to_world(Coord {
            x: self.a * c,
            y: self.b * s,
        })
    }

    fn tangent(&self, t: f64) -> Coord<f64> {
        let (s, c) = t.sin_cos();
        let (dx, dy) = (-self.a * s, self.b * c);
        Coord {
            x: self.cos * dx - self.sin * dy,
            y: self.sin * dx + self.cos * dy,
        }
    }

    fn param(&self, p: Coord<f64>) -> f64 {
        let l = self.to_local(p);
        (l.y / self.b).atan2(l.x / self.a).rem_euclid(TAU)
    }

    fn period(&self) -> Option<f64> {
        Some(TAU)
    }

    /// Uniform steps in the parameter, as few as the tolerance allows, with a rigorous bound:
    /// the ellipse is the image of the unit circle under a linear map of norm `max(a, b)`, so a
    /// step `Δt` keeps every chord within `max(a, b) (1 − cos(Δt/2))` of its arc; and the tangent
    /// direction turns at the rate `ab / (a² sin² t + b² cos² t) ≤ max(a, b) / min(a, b)`, so
    /// `Δt ≤ max_turn_rad · min(a, b) / max(a, b)` bounds the turn of every chord. (Bisection
    /// would round the number of chords up to a power of two and evaluate every knot twice.)
    fn flatten_arc(&self, t0: f64, t1: f64, tol: &Tolerance, out: &mut Vec<(Coord<f64>, f64)>) {
        let span = t1 - t0;
        let Some(n) = self.arc_chords(span, tol) else {
            return;
        };
        let dt = span / n as f64;
        out.reserve(n.saturating_sub(1));
        // `(cos t, sin t)` by rotation through `dt`, four multiplications a knot, restarted from
        // `sin_cos` every `RESTART` knots so that the rounding of the recurrence (a few ulps per
        // step) stays far below the coordinates' own.
        const RESTART: usize = 8;
        let (step_sin, step_cos) = dt.sin_cos();
        let (mut sin, mut cos) = (0.0, 1.0);
        for k in 1..n {
            let t = t0 + dt * k as f64;
            if (k - 1) % RESTART == 0 {
                (sin, cos) = t.sin_cos();
            } else {
                (sin, cos) = (
                    sin * step_cos + cos * step_sin,
                    cos * step_cos - sin * step_sin,
                );
            }
            let p = self.to_world(Coord {
                x: self.a * cos,
                y: self.b * sin,
            });
            out.push((p, t));
        }
    }

    fn is_empty(&self) -> bool {
        !(self.a > 0.0 && self.b > 0.0 && self.a.is_finite() && self.b.is_finite())
    }

    fn crossings(&self, a: Coord<f64>, b: Coord<f64>, la: f64, lb: f64) -> Crossings {
        if self.is_empty() {
            return Crossings::NONE;
        }
        let [qa, qb, qc] = self.segment_quadratic(a, b);
        crossings_from_candidates(
            |s| self.level(lerp(a, b, s)),
            la,
            lb,
            quadratic_roots(qa, qb, qc),
        )
    }
}

/// The area of `ring ∩ D` for a convex, counter-clockwise `ring` of straight edges and the
/// circle `disk` flattened as clipping flattens it ([`crate::clip_convex`]: each arc between two
/// crossings cut into [`Ellipse::arc_chords`] equal chords, or one straight edge when its ends
/// are within `tol.merge_m`; the whole circle as its four quarters), in closed form: the edges'
/// parts inside the circle by the shoelace formula about the centre, each arc by its fan of `n`
/// triangles, `n r² sin(span/n) / 2`. It is the area of the clipped polygon to rounding, without
/// building it (a flattened circle has hundreds of vertices; the union of the disks measured
/// each one's piece this way, `gvcover_partition::disk_union_measure`).
///
/// `None` for an ellipse that is not a circle, or when rounding at a tangency leaves the
/// circle's crossings unpaired (an exit not followed by an entry): the caller clips instead.
///
/// ```
/// use gvcover_geometry::{Coord, CurveId, Ellipse, Tolerance, clip_convex, CurvedPolygon, flattened_disk_area_in};
/// let tol = Tolerance::for_extent(2.0);
/// let disk = Ellipse::circle(Coord { x: 0.0, y: 0.0 }, 0.5);
/// let square = CurvedPolygon::rectangle(Coord { x: -0.3, y: -0.8 }, Coord { x: 0.8, y: 0.8 });
/// let clipped = clip_convex(&square, &disk, CurveId(0), &tol).area();
/// let closed = flattened_disk_area_in(&square.points, &disk, &tol).unwrap();
/// assert!((closed - clipped).abs() < 1e-14);
/// ```
pub fn flattened_disk_area_in(ring: &[Coord<f64>], disk: &Ellipse, tol: &Tolerance) -> Option<f64> {
    if disk.a != disk.b || disk.is_empty() {
        return None;
    }
    if ring.len() < 3 {
        return Some(0.0);
    }
    let (c, r2) = (disk.center, disk.a * disk.a);
    let merge2 = tol.merge_m * tol.merge_m;
    // The fan of the flattened arc from `from` to `to`, counter-clockwise (twice its area).
    let fan = |from: Coord<f64>, to: Coord<f64>| -> Option<f64> {
        let gap = to - from;
        if gap.x * gap.x + gap.y * gap.y <= merge2 {
            return Some(from.x * to.y - from.y * to.x);
        }
        let span = (to.y.atan2(to.x) - from.y.atan2(from.x)).rem_euclid(TAU);
        let n = disk.arc_chords(span, tol)?;
        Some(n as f64 * r2 * (span / n as f64).sin())
    };
    let mut twice = 0.0;
    let mut inside = false;
    // The circle's crossings in boundary order: the first entry, until an exit pairs with it at
    // the end; the exit waiting for the next entry.
    let (mut first_entry, mut pending_exit): (Option<Coord<f64>>, Option<Coord<f64>>) =
        (None, None);
    let mut seen_exit = false;
    for k in 0..ring.len() {
        let a = ring[k] - c;
        let d = ring[(k + 1) % ring.len()] - ring[k];
        let (qa, qb, qc) = (
            d.x * d.x + d.y * d.y,
            a.x * d.x + a.y * d.y,
            a.x * a.x + a.y * a.y - r2,
        );
        let disc = qb * qb - qa * qc;
        if !(qa > 0.0 && disc > 0.0) {
            continue;
        }
        let root = disc.sqrt();
        let (s1, s2) = ((-qb - root) / qa, (-qb + root) / qa);
        let (lo, hi) = (s1.max(0.0), s2.min(1.0));
        if !(lo < hi) {
            continue;
        }
        inside = true;
        let p = Coord {
            x: a.x + lo * d.x,
            y: a.y + lo * d.y,
        };
        let q = Coord {
            x: a.x + hi * d.x,
            y: a.y + hi * d.y,
        };
        twice += p.x * q.y - p.y * q.x;
        if s1 > 0.0 {
            match pending_exit.take() {
                Some(from) => twice += fan(from, p)?,
                None if first_entry.is_none() && !seen_exit => first_entry = Some(p),
                None => return None,
            }
        }
        if s2 < 1.0 {
            if pending_exit.is_some() {
                return None;
            }
            pending_exit = Some(q);
            seen_exit = true;
        }
    }
    match (pending_exit, first_entry) {
        (Some(from), Some(to)) => twice += fan(from, to)?,
        (None, None) => {}
        _ => return None,
    }
    if !inside {
        // No edge enters the circle: the ring holds the whole circle (and its centre), or the
        // two are disjoint.
        if !crate::point_in_convex(ring, c) {
            return Some(0.0);
        }
        let quarter = TAU / 4.0;
        let n = disk.arc_chords(quarter, tol)?;
        return Some(2.0 * n as f64 * r2 * (quarter / n as f64).sin());
    }
    Some(0.5 * twice)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The largest level in `outer` over `n` points of `inner`'s boundary.
    fn max_level(outer: &Ellipse, inner: &Ellipse, n: usize) -> f64 {
        (0..n)
            .map(|k| outer.level(inner.point(TAU * k as f64 / n as f64)))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    fn ellipse() -> impl Strategy<Value = Ellipse> {
        (
            -2.0..2.0_f64,
            -2.0..2.0_f64,
            0.05..3.0_f64,
            0.05..3.0_f64,
            -PI..PI,
        )
            .prop_map(|(x, y, a, b, t)| Ellipse::new(Coord { x, y }, a, b, t))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        /// Sound: a proven inner ellipse has every boundary point inside, by a dense sampling.
        /// The inner ellipse is a perturbed, scaled copy, so that both answers occur.
        #[test]
        fn holds_is_never_wrong(
            outer in ellipse(),
            (k, ka, kb, dx, dy, dt) in (0.3..1.1_f64, 0.8..1.25_f64, 0.8..1.25_f64, -0.3..0.3_f64, -0.3..0.3_f64, -0.5..0.5_f64),
        ) {
            let inner = Ellipse::new(
                Coord { x: outer.center.x + dx * outer.a, y: outer.center.y + dy * outer.b },
                k * ka * outer.a,
                k * kb * outer.b,
                outer.angle_rad + dt,
            );
            if outer.holds(&inner) {
                prop_assert!(max_level(&outer, &inner, 20_000) < 0.0);
            }
        }

        /// Useful: an ellipse scaled by at most 0.9 about a point of the outer one's inner half
        /// (the PTZ camera's extreme footprints are so related) is proven inside.
        #[test]
        fn holds_proves_scaled_copies(
            outer in ellipse(),
            (r, phi) in (0.0..0.5_f64, -PI..PI),
            k in 0.05..0.9_f64,
        ) {
            let q = outer.to_world(Coord { x: r * outer.a * phi.cos(), y: r * outer.b * phi.sin() });
            let c = Coord { x: q.x + k * (outer.center.x - q.x), y: q.y + k * (outer.center.y - q.y) };
            let inner = Ellipse::new(c, k * outer.a, k * outer.b, outer.angle_rad);
            prop_assert!(outer.holds(&inner), "max level {}", max_level(&outer, &inner, 2_000));
        }
    }

    #[test]
    fn holds_rejects_crossing_touching_and_equal_ellipses() {
        let c = |x, y| Coord { x, y };
        let e = Ellipse::new(c(0.0, 0.0), 2.0, 1.0, 0.4);
        assert!(!e.holds(&e));
        // Internally tangent: the circle of radius 1 about the centre touches the minor axis' ends.
        assert!(!e.holds(&Ellipse::circle(c(0.0, 0.0), 1.0)));
        assert!(e.holds(&Ellipse::circle(c(0.0, 0.0), 0.95)));
        // Crossing, and disjoint.
        assert!(!e.holds(&Ellipse::new(c(1.5, 0.0), 1.0, 1.0, 0.0)));
        assert!(!e.holds(&Ellipse::circle(c(10.0, 0.0), 0.1)));
        // Empty either way.
        assert!(!e.holds(&Ellipse::circle(c(0.0, 0.0), 0.0)));
        assert!(!Ellipse::circle(c(0.0, 0.0), f64::NAN).holds(&e));
    }
}
