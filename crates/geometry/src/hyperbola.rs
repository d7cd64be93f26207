//! The guaranteed half-plane of a GV pair, bounded by one branch of a hyperbola.

use geo::Coord;

use crate::Tolerance;
use crate::region::{
    ConvexRegion, Crossings, crossings_from_candidates, fast_hypot, lerp, quadratic_roots,
};

/// `H_ij^g = {q : ‖q − q_i‖ + r_i ≤ ‖q − q_j‖ − r_j}`: the points guaranteed closer to every
/// possible position of agent `i` (a disk of radius `r_i` around `q_i`) than to any of agent `j`.
///
/// In the pair frame (origin at the midpoint, x along `q_j − q_i`) its boundary is the branch
/// `x = −α cosh t, y = β sinh t` with `α = (r_i + r_j)/2`, `c = ‖q_j − q_i‖/2`,
/// `β = sqrt(c² − α²)`; the region lies on the side of the focus `q_i`. It is convex, and empty
/// when `c ≤ α` (the uncertainty disks overlap or touch). With `α = 0` it is the half-plane of the
/// perpendicular bisector, the ordinary Voronoi case.
///
/// ```
/// use gvcover_geometry::{ConvexRegion, HyperbolicHalfPlane};
/// use geo::Coord;
/// let h = HyperbolicHalfPlane::new(Coord { x: 0.0, y: 0.0 }, 0.1, Coord { x: 2.0, y: 0.0 }, 0.1);
/// assert!(h.level(Coord { x: 0.85, y: 0.0 }) < 0.0); // vertex at x = 1 − α = 0.9
/// assert!(h.level(Coord { x: 0.95, y: 0.0 }) > 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HyperbolicHalfPlane {
    mid: Coord<f64>,
    ex: Coord<f64>,
    /// Half the sum of the two uncertainty radii.
    pub alpha: f64,
    /// The semi-minor parameter `sqrt(c² − α²)`.
    pub beta: f64,
    /// Half the distance between the foci.
    pub c: f64,
}

impl HyperbolicHalfPlane {
    /// The region of `i` against `j`, for centres `q_i`, `q_j` and uncertainty radii `r_i`, `r_j`.
    pub fn new(qi: Coord<f64>, ri: f64, qj: Coord<f64>, rj: f64) -> Self {
        let d = qj - qi;
        let dist = d.x.hypot(d.y);
        let alpha = 0.5 * (ri.max(0.0) + rj.max(0.0));
        let c = 0.5 * dist;
        let ex = if dist > 0.0 {
            Coord {
                x: d.x / dist,
                y: d.y / dist,
            }
        } else {
            Coord { x: 1.0, y: 0.0 }
        };
        let beta = if c > alpha {
            ((c - alpha) * (c + alpha)).sqrt()
        } else {
            0.0
        };
        Self {
            mid: Coord {
                x: 0.5 * (qi.x + qj.x),
                y: 0.5 * (qi.y + qj.y),
            },
            ex,
            alpha,
            beta,
            c,
        }
    }

    /// Coordinates of `p` in the pair frame.
    pub fn to_local(&self, p: Coord<f64>) -> Coord<f64> {
        let d = p - self.mid;
        Coord {
            x: d.x * self.ex.x + d.y * self.ex.y,
            y: -d.x * self.ex.y + d.y * self.ex.x,
        }
    }

    /// The world point of pair-frame coordinates `l`.
    pub fn to_world(&self, l: Coord<f64>) -> Coord<f64> {
        Coord {
            x: self.mid.x + l.x * self.ex.x - l.y * self.ex.y,
            y: self.mid.y + l.x * self.ex.y + l.y * self.ex.x,
        }
    }

    /// The unit vector from `q_i` towards `q_j` (the pair frame's x axis).
    pub fn axis(&self) -> Coord<f64> {
        self.ex
    }
}

/// Most chords one arc is cut into (as for the bisection default, `2^24`).
const MAX_CHORDS: f64 = 16_777_216.0;

impl HyperbolicHalfPlane {
    /// Appends the points strictly inside `(ta, tb)` that cut the piece into equal parameter steps
    /// each within `chord_m` of the curve (the bound in [`ConvexRegion::flatten_arc`]'s docs).
    fn split_for_chord(&self, ta: f64, tb: f64, chord_m: f64, out: &mut Vec<(Coord<f64>, f64)>) {
        let h = 0.5 * (tb - ta);
        let near = 0.0_f64.clamp(ta, tb);
        let speed = fast_hypot(self.alpha * near.sinh(), self.beta * near.cosh());
        let x = chord_m * speed / (self.alpha * self.beta);
        if !(x > 0.0) || (h.cosh() - 1.0) <= x {
            return;
        }
        // acosh(1 + x), without the cancellation of forming 1 + x.
        let h_max = (x + (x * (x + 2.0)).sqrt()).ln_1p();
        let n = (h / h_max).ceil().clamp(1.0, MAX_CHORDS);
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let n = n as usize;
        let dt = (tb - ta) / n as f64;
        for k in 1..n {
            let t = ta + dt * k as f64;
            out.push((self.point(t), t));
        }
    }
}

impl ConvexRegion for HyperbolicHalfPlane {
    /// `x + α sqrt(1 + y²/β²)` in the pair frame: convex, and `≤ 0` exactly on `H_ij^g`.
    fn level(&self, p: Coord<f64>) -> f64 {
        if self.is_empty() {
            return f64::INFINITY;
        }
        let l = self.to_local(p);
        if self.alpha == 0.0 {
            return l.x;
        }
        l.x + self.alpha * crate::region::fast_hypot(l.y / self.beta, 1.0)
    }

    fn point(&self, t: f64) -> Coord<f64> {
        self.to_world(Coord {
            x: -self.alpha * t.cosh(),
            y: self.beta * t.sinh(),
        })
    }

    fn tangent(&self, t: f64) -> Coord<f64> {
        let (dx, dy) = (-self.alpha * t.sinh(), self.beta * t.cosh());
        Coord {
            x: dx * self.ex.x - dy * self.ex.y,
            y: dx * self.ex.y + dy * self.ex.x,
        }
    }

    fn param(&self, p: Coord<f64>) -> f64 {
        (self.to_local(p).y / self.beta).asinh()
    }

    /// Closed-form knots instead of the default bisection, which rounds the number of chords up to
    /// a power of two per arc and evaluates `cosh`, `sinh` twice per knot.
    ///
    /// With `ψ(t) = atan((α/β) tanh t)` the tangent `(−α sinh t, β cosh t)` makes the angle `ψ`
    /// with the branch's axis of symmetry, so the turn between two parameters is exactly the
    /// difference of their `ψ`. Knots equally spaced in `ψ` give the fewest chords that each turn
    /// by at most `tol.max_turn_rad`; their parameters are `t = atanh((β/α) tan ψ)`.
    ///
    /// A chord from `t_m − h` to `t_m + h` lies at most `(cosh h − 1) αβ / |γ'(t_m)|` from the
    /// curve (the branch is an affine image of `(cosh t, sinh t)`, for which the farthest point is
    /// at the middle parameter and the deviation is `(cosh h − 1)` times the middle point, whose
    /// cross product with the tangent is `αβ`). `|γ'|` is smallest at the parameter nearest `0`,
    /// so any piece whose sagitta bound exceeds `tol.chord_m` is cut into equal parameter steps
    /// of half-width at most `acosh(1 + chord_m |γ'|_min / (αβ))`.
    fn flatten_arc(&self, t0: f64, t1: f64, tol: &Tolerance, out: &mut Vec<(Coord<f64>, f64)>) {
        if self.is_empty() || self.is_straight() || !(t1 > t0) || !(t1 - t0).is_finite() {
            return;
        }
        let ratio = self.alpha / self.beta;
        let psi = |t: f64| (ratio * t.tanh()).atan();
        let (psi0, psi1) = (psi(t0), psi(t1));
        let turn = tol.max_turn_rad;
        let pieces = if turn > 0.0 && psi1 > psi0 {
            ((psi1 - psi0) / turn).ceil().clamp(1.0, MAX_CHORDS)
        } else {
            1.0
        };
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let pieces = pieces as usize;
        let dpsi = (psi1 - psi0) / pieces as f64;
        let mut ta = t0;
        for k in 1..=pieces {
            let tb = if k == pieces {
                t1
            } else {
                let t = ((psi0 + dpsi * k as f64).tan() / ratio).atanh();
                // Rounding near the asymptotes can push the knot out of order; keep it in range.
                if t.is_finite() { t.clamp(ta, t1) } else { ta }
            };
            if tb > ta {
                self.split_for_chord(ta, tb, tol.chord_m, out);
                if k < pieces {
                    out.push((self.point(tb), tb));
                }
                ta = tb;
            }
        }
    }

    fn period(&self) -> Option<f64> {
        None
    }

    fn is_empty(&self) -> bool {
        !(self.c > self.alpha && self.beta > 0.0 && self.beta.is_finite())
    }

    fn is_straight(&self) -> bool {
        self.alpha == 0.0
    }

    fn crossings(&self, a: Coord<f64>, b: Coord<f64>, la: f64, lb: f64) -> Crossings {
        if self.is_empty() {
            return Crossings::NONE;
        }
        let (pa, pb) = (self.to_local(a), self.to_local(b));
        let (dx, dy) = (pb.x - pa.x, pb.y - pa.y);
        let candidates = if self.alpha == 0.0 {
            quadratic_roots(0.0, dx, pa.x)
        } else {
            let (a2, b2) = (self.alpha * self.alpha, self.beta * self.beta);
            quadratic_roots(
                b2 * dx * dx - a2 * dy * dy,
                2.0 * (b2 * pa.x * dx - a2 * pa.y * dy),
                b2 * pa.x * pa.x - a2 * pa.y * pa.y - a2 * b2,
            )
        };
        crossings_from_candidates(|s| self.level(lerp(a, b, s)), la, lb, candidates)
    }
}
