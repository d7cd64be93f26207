//! The nearest boundary point of an ellipse to a point, and the distance to it.
//!
//! The method is Eberly's ("Distance from a Point to an Ellipse, an Ellipsoid, or a
//! Hyperellipsoid", Geometric Tools, 2013): by symmetry the query is folded into the first quadrant
//! of the ellipse's frame with the larger semi-axis `e₀` along the first axis; there the nearest
//! point is `x = (e₀² y₀ / (w + e₀² − e₁²), e₁² y₁ / w)` for the unique root `w > 0` of
//!
//! `F(w) = (e₀ y₀ / (w + e₀² − e₁²))² + (e₁ y₁ / w)² − 1`,
//!
//! which is decreasing on the bracket `[e₁ y₁, e₁²]` inside the ellipse and `[e₁ y₁, ‖(e₀ y₀, e₁ y₁)‖]`
//! outside. Eberly's
//! unknown is `s = w / e₁² − 1`; solving for `w` instead keeps full relative precision when the
//! root is small (queries near the major axis inside the ellipse, where `s → −1`). The root is
//! found by bisection to adjacent floating-point numbers, so the result does not depend on a
//! tolerance. Queries on the axes take the closed forms of the paper: on the minor axis the
//! nearest point is the end of the minor axis; on the major axis inside the evolute's cusp
//! (`e₀ y₀ < e₀² − e₁²`) it is off the axis, at `x₀ = e₀² y₀ / (e₀² − e₁²)`.
//!
//! It would sit naturally in `gvcover-geometry`; it lives here because the exact erosion is its
//! only user.

use std::f64::consts::TAU;

use gvcover_geometry::{ConvexRegion, Coord, Ellipse};

/// The nearest boundary point of an ellipse to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NearestPoint {
    /// The nearest boundary point, world coordinates.
    pub point: Coord<f64>,
    /// Its ellipse parameter `t ∈ [0, 2π)`: `point = c + R(θ) [a cos t, b sin t]`.
    pub param_rad: f64,
    /// The distance from the query point to the boundary, metres.
    pub distance_m: f64,
    /// Whether the query point lies in the closed ellipse.
    pub inside: bool,
}

impl NearestPoint {
    /// The signed distance to the ellipse: negative inside, positive outside.
    pub fn signed_distance_m(&self) -> f64 {
        if self.inside {
            -self.distance_m
        } else {
            self.distance_m
        }
    }
}

/// Bisection steps for the root `w`: each halves the bracket, and the loop stops as soon as the
/// bracket holds adjacent floating-point numbers (about `53 + log₂(bracket / root)` steps, under
/// a hundred unless the query is within `1e-15` of an axis). The bound is the width of the whole
/// positive `f64` range in steps, so it is never the limit for finite input.
const MAX_BISECTIONS: usize = 2200;

/// The nearest boundary point of `ellipse` to `p`.
///
/// Points on the medial axis (the segment of the major axis where two boundary points are
/// nearest, the centre included) get the one on the side of positive minor-axis coordinate. An
/// empty ellipse gives an infinite distance; a non-finite query a NaN distance. Never panics.
///
/// ```
/// use gvcover_geometry::{Coord, Ellipse};
/// use gvcover_sensing::nearest_on_ellipse;
/// let e = Ellipse::new(Coord { x: 0.0, y: 0.0 }, 2.0, 1.0, 0.0);
/// let n = nearest_on_ellipse(&e, Coord { x: 0.0, y: 0.0 });
/// assert!((n.distance_m - 1.0).abs() < 1e-15 && n.inside);
/// let n = nearest_on_ellipse(&e, Coord { x: 3.0, y: 0.0 });
/// assert!((n.distance_m - 1.0).abs() < 1e-15 && !n.inside);
/// ```
pub fn nearest_on_ellipse(ellipse: &Ellipse, p: Coord<f64>) -> NearestPoint {
    if ellipse.is_empty() {
        return NearestPoint {
            point: ellipse.center,
            param_rad: 0.0,
            distance_m: f64::INFINITY,
            inside: false,
        };
    }
    let l = ellipse.to_local(p);
    let (a, b) = (ellipse.a, ellipse.b);
    // Fold into the first quadrant with the larger semi-axis first.
    let swapped = a < b;
    let (e0, e1, y0, y1) = if swapped {
        (b, a, l.y.abs(), l.x.abs())
    } else {
        (a, b, l.x.abs(), l.y.abs())
    };
    let (x0, x1, inside) = nearest_first_quadrant(e0, e1, y0, y1);
    let (sx, sy) = (
        if l.x < 0.0 { -1.0 } else { 1.0 },
        if l.y < 0.0 { -1.0 } else { 1.0 },
    );
    let local = if swapped {
        Coord {
            x: sx * x1,
            y: sy * x0,
        }
    } else {
        Coord {
            x: sx * x0,
            y: sy * x1,
        }
    };
    let distance_m = (local.x - l.x).hypot(local.y - l.y);
    let param_rad = (local.y / b).atan2(local.x / a).rem_euclid(TAU);
    NearestPoint {
        point: ellipse.to_world(local),
        param_rad,
        distance_m,
        inside,
    }
}

/// The nearest point `(x₀, x₁)` of the ellipse with semi-axes `e₀ ≥ e₁ > 0` to `(y₀, y₁)`,
/// `y₀, y₁ ≥ 0`, and whether the query is inside.
fn nearest_first_quadrant(e0: f64, e1: f64, y0: f64, y1: f64) -> (f64, f64, bool) {
    let (z0, z1) = (y0 / e0, y1 / e1);
    // `hypot` keeps far queries (coordinates up to `f64::MAX / e₁`) from overflowing.
    let g = z0.hypot(z1) - 1.0;
    let inside = g <= 0.0;
    if !g.is_finite() {
        return (f64::NAN, f64::NAN, false);
    }
    if g == 0.0 {
        return (y0, y1, true);
    }
    let gap = (e0 - e1) * (e0 + e1);
    if y1 > 0.0 {
        if y0 > 0.0 {
            let w = root(e0, e1, y0, y1, inside);
            (e0 * e0 * y0 / (w + gap), e1 * e1 * y1 / w, inside)
        } else {
            (0.0, e1, inside)
        }
    } else if e0 * y0 < gap {
        let u = e0 * y0 / gap;
        (e0 * u, e1 * (1.0 - u * u).max(0.0).sqrt(), inside)
    } else {
        (e0, 0.0, inside)
    }
}

/// The root `w` of `F` (module docs) for `y₀, y₁ > 0`.
fn root(e0: f64, e1: f64, y0: f64, y1: f64, inside: bool) -> f64 {
    let gap = (e0 - e1) * (e0 + e1);
    let f = |w: f64| {
        let (r0, r1) = (e0 * y0 / (w + gap), e1 * y1 / w);
        r0 * r0 + r1 * r1 - 1.0
    };
    let mut lo = e1 * y1;
    // `e₁² ‖(e₀ y₀ / e₁², y₁ / e₁)‖`, written so that it cannot overflow before the result does.
    let mut hi = if inside {
        e1 * e1
    } else {
        (e0 * y0).hypot(e1 * y1)
    };
    for _ in 0..MAX_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let v = f(mid);
        if v > 0.0 {
            lo = mid;
        } else if v < 0.0 {
            hi = mid;
        } else {
            return mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, PI};

    use approx::assert_abs_diff_eq;

    use super::*;

    fn origin() -> Coord<f64> {
        Coord { x: 0.0, y: 0.0 }
    }

    /// Brute force: the minimum over a fine parameter grid, refined by golden-section search.
    fn brute_distance(e: &Ellipse, p: Coord<f64>) -> f64 {
        let d = |t: f64| {
            let q = e.point(t);
            (q.x - p.x).hypot(q.y - p.y)
        };
        let n = 20_000;
        let step = TAU / n as f64;
        let k = (0..n)
            .min_by(|&i, &j| d(i as f64 * step).total_cmp(&d(j as f64 * step)))
            .unwrap_or(0);
        let (mut lo, mut hi) = ((k as f64 - 1.0) * step, (k as f64 + 1.0) * step);
        for _ in 0..200 {
            let (m0, m1) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
            if d(m0) < d(m1) {
                hi = m1;
            } else {
                lo = m0;
            }
        }
        d(0.5 * (lo + hi))
    }

    #[test]
    fn centre_is_at_the_minor_semi_axis() {
        for (a, b) in [(2.0, 1.0), (1.0, 2.0), (1.5, 1.5)] {
            let e = Ellipse::new(origin(), a, b, 0.4);
            let n = nearest_on_ellipse(&e, e.center);
            assert_abs_diff_eq!(n.distance_m, f64::min(a, b), epsilon = 1e-15);
            assert!(n.inside);
        }
    }

    #[test]
    fn axis_points_have_closed_forms() {
        let e = Ellipse::new(origin(), 2.0, 1.0, 0.0);
        // Minor axis, inside and outside.
        assert_abs_diff_eq!(
            nearest_on_ellipse(&e, Coord { x: 0.0, y: 0.3 }).distance_m,
            0.7,
            epsilon = 1e-15
        );
        assert_abs_diff_eq!(
            nearest_on_ellipse(&e, Coord { x: 0.0, y: -1.5 }).distance_m,
            0.5,
            epsilon = 1e-15
        );
        // Major axis beyond the evolute's cusp (x ≥ (a² − b²)/a = 1.5): the axis end is nearest.
        assert_abs_diff_eq!(
            nearest_on_ellipse(&e, Coord { x: 1.7, y: 0.0 }).distance_m,
            0.3,
            epsilon = 1e-15
        );
        assert_abs_diff_eq!(
            nearest_on_ellipse(&e, Coord { x: -2.5, y: 0.0 }).distance_m,
            0.5,
            epsilon = 1e-15
        );
        // Major axis inside the cusp: off-axis nearest point, x₀ = a² y₀ / (a² − b²).
        let n = nearest_on_ellipse(&e, Coord { x: 0.9, y: 0.0 });
        let x0: f64 = 4.0 * 0.9 / 3.0;
        let x1: f64 = (1.0 - (x0 / 2.0) * (x0 / 2.0)).sqrt();
        assert_abs_diff_eq!(n.distance_m, (x0 - 0.9).hypot(x1), epsilon = 1e-15);
        assert_abs_diff_eq!(
            n.distance_m,
            brute_distance(&e, Coord { x: 0.9, y: 0.0 }),
            epsilon = 1e-9
        );
    }

    #[test]
    fn agrees_with_brute_force_on_a_grid() {
        for (a, b, angle) in [
            (2.0, 1.0, 0.3),
            (0.4, 1.1, -1.2),
            (1.0, 1.0, 0.0),
            (1.0, 0.05, 2.0),
        ] {
            let e = Ellipse::new(Coord { x: 0.3, y: -0.7 }, a, b, angle);
            let extent = 1.5 * f64::max(a, b);
            for i in 0..=12 {
                for j in 0..=12 {
                    let p = Coord {
                        x: e.center.x - extent + 2.0 * extent * i as f64 / 12.0 + 1e-3,
                        y: e.center.y - extent + 2.0 * extent * j as f64 / 12.0,
                    };
                    let n = nearest_on_ellipse(&e, p);
                    assert_abs_diff_eq!(n.distance_m, brute_distance(&e, p), epsilon = 1e-9);
                    assert_eq!(n.inside, e.level(p) <= 0.0);
                    // The nearest point is on the ellipse, at the stated parameter.
                    assert_abs_diff_eq!(e.level(n.point), 0.0, epsilon = 1e-12);
                    let q = e.point(n.param_rad);
                    assert_abs_diff_eq!(
                        (q.x - n.point.x).hypot(q.y - n.point.y),
                        0.0,
                        epsilon = 1e-12
                    );
                }
            }
        }
    }

    #[test]
    fn near_the_major_axis_keeps_full_precision() {
        // Inside, within 1e-12 of the major axis: Eberly's unknown `s` sits next to −1 there and
        // would lose about 1e-4 of relative precision in the nearest point; `w` does not.
        let e = Ellipse::new(origin(), 2.0, 1.0, 0.0);
        for y in [1e-12, 1e-30, 1e-200] {
            let near = nearest_on_ellipse(&e, Coord { x: 0.9, y });
            let on = nearest_on_ellipse(&e, Coord { x: 0.9, y: 0.0 });
            assert_abs_diff_eq!(near.distance_m, on.distance_m, epsilon = 1e-12);
            assert_abs_diff_eq!(near.point.x, on.point.x, epsilon = 1e-12);
            assert_abs_diff_eq!(near.point.y, on.point.y, epsilon = 1e-12);
        }
    }

    #[test]
    fn offset_points_recover_their_parameter() {
        // A point moved inward along the normal by less than the smallest radius of curvature
        // (b²/a = 0.5) has the point it came from as its nearest boundary point.
        let e = Ellipse::new(Coord { x: 1.0, y: 2.0 }, 2.0, 1.0, 0.7);
        for k in 0..64 {
            let t = TAU * k as f64 / 64.0 + 0.01;
            let (q, n) = (e.point(t), e.normal(t));
            let p = Coord {
                x: q.x - 0.4 * n.x,
                y: q.y - 0.4 * n.y,
            };
            let near = nearest_on_ellipse(&e, p);
            assert_abs_diff_eq!(near.distance_m, 0.4, epsilon = 1e-12);
            let dt = (near.param_rad - t + PI).rem_euclid(TAU) - PI;
            assert_abs_diff_eq!(dt, 0.0, epsilon = 1e-10);
        }
        assert_abs_diff_eq!(
            nearest_on_ellipse(&e, e.point(FRAC_PI_2)).distance_m,
            0.0,
            epsilon = 1e-12
        );
    }

    #[test]
    fn degenerate_input_does_not_panic() {
        let e = Ellipse::new(origin(), 2.0, 1.0, 0.0);
        assert!(
            nearest_on_ellipse(
                &e,
                Coord {
                    x: f64::NAN,
                    y: 0.0
                }
            )
            .distance_m
            .is_nan()
        );
        let far = nearest_on_ellipse(&e, Coord { x: 1e300, y: 1e300 });
        assert!(far.distance_m.is_finite() && !far.inside);
        let empty = Ellipse::new(origin(), 0.0, 1.0, 0.0);
        assert_eq!(
            nearest_on_ellipse(&empty, origin()).distance_m,
            f64::INFINITY
        );
    }
}
