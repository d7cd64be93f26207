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
    alpha: f64,
    beta: f64,
    c: f64,
    /// `α²` and `(α/β)²`, for the level function without a division.
    alpha2: f64,
    slope2: f64,
    empty: bool,
}

impl HyperbolicHalfPlane {
    /// The region of `i` against `j`, for centres `q_i`, `q_j` and uncertainty radii `r_i`, `r_j`.
    pub fn new(qi: Coord<f64>, ri: f64, qj: Coord<f64>, rj: f64) -> Self {
        Self::with_alpha(qi, qj, 0.5 * (ri.max(0.0) + rj.max(0.0)))
    }

    /// `{q : ‖q − q_j‖ − ‖q − q_i‖ ≥ 2α}` for a given `α ≥ 0`: the region [`new`](Self::new)
    /// builds from `α = (r_i + r_j)/2`, for any other offset between the two distances (the
    /// additively weighted partition's, `docs/model.md`). Empty when `c ≤ α`; a negative or NaN
    /// `α` gives the empty region too (the caller takes the other branch for a negative offset).
    pub fn with_alpha(qi: Coord<f64>, qj: Coord<f64>, alpha: f64) -> Self {
        let d = qj - qi;
        let dist = fast_hypot(d.x, d.y);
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
        let empty = !(c > alpha && alpha >= 0.0 && beta > 0.0 && beta.is_finite());
        Self {
            mid: Coord {
                x: 0.5 * (qi.x + qj.x),
                y: 0.5 * (qi.y + qj.y),
            },
            ex,
            alpha,
            beta,
            c,
            alpha2: alpha * alpha,
            slope2: if empty { 0.0 } else { (alpha / beta).powi(2) },
            empty,
        }
    }

    /// The boundary point and `dγ/dt` at `t` from one exponential (the trait's
    /// [`point`](ConvexRegion::point) and [`tangent`](ConvexRegion::tangent) each take one).
    pub fn point_and_tangent(&self, t: f64) -> (Coord<f64>, Coord<f64>) {
        let (cosh, sinh) = cosh_sinh(t);
        let (dx, dy) = (-self.alpha * sinh, self.beta * cosh);
        (
            self.to_world(Coord {
                x: -self.alpha * cosh,
                y: self.beta * sinh,
            }),
            Coord {
                x: dx * self.ex.x - dy * self.ex.y,
                y: dx * self.ex.y + dy * self.ex.x,
            },
        )
    }

    /// An upper bound of the level function's gradient norm, `sqrt(1 + (α/β)²)`: its value at a
    /// point `p` with `|level(p)| > K r` has the same sign over the disk of radius `r` about `p`,
    /// which the boundary then misses.
    pub fn level_lipschitz(&self) -> f64 {
        (1.0 + self.slope2).sqrt()
    }

    /// Half the sum of the two uncertainty radii: the branch's vertex is `α` from the centre.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// The semi-minor parameter `sqrt(c² − α²)`.
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// Half the distance between the foci.
    pub fn c(&self) -> f64 {
        self.c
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

/// `(cosh t, sinh t)` from one exponential. `sinh` near `0` is then accurate to about `1e-16`
/// absolutely rather than relatively, which is all a point's coordinates need (they are sums with
/// the focus and the vertex, far larger).
fn cosh_sinh(t: f64) -> (f64, f64) {
    let e = t.exp();
    let inv = 1.0 / e;
    (0.5 * (e + inv), 0.5 * (e - inv))
}

/// Most chords one arc is cut into (as for the bisection default, `2^24`).
const MAX_CHORDS: f64 = 16_777_216.0;

/// A flattening knot: its parameter `t`, `u = tanh t` and its point.
#[derive(Clone, Copy)]
struct Knot {
    t: f64,
    u: f64,
    p: Coord<f64>,
}

impl HyperbolicHalfPlane {
    /// The knot at `u = tanh t`, without transcendental functions but one `ln_1p` for `t`:
    /// `cosh t = 1/sqrt(1 − u²)`, `sinh t = u cosh t`, `t = ½ ln(1 + 2u/(1 − u))`.
    fn knot_at_tanh(&self, u: f64) -> Knot {
        let w = 1.0 / ((1.0 - u) * (1.0 + u)).sqrt();
        Knot {
            t: 0.5 * (2.0 * u / (1.0 - u)).ln_1p(),
            u,
            p: self.to_world(Coord {
                x: -self.alpha * w,
                y: self.beta * u * w,
            }),
        }
    }

    /// Appends the points strictly inside `(a.t, b.t)` that cut the piece into equal parameter
    /// steps each within `chord_m` of the curve (the bound in [`ConvexRegion::flatten_arc`]'s
    /// docs).
    fn split_for_chord(&self, a: Knot, b: Knot, chord_m: f64, out: &mut Vec<(Coord<f64>, f64)>) {
        // cosh is smallest at the parameter nearest 0: 1 if the piece spans 0, else at the end
        // with the smaller |u|.
        let cosh_near = if a.t <= 0.0 && b.t >= 0.0 {
            1.0
        } else {
            let u = a.u.abs().min(b.u.abs());
            1.0 / ((1.0 - u) * (1.0 + u)).sqrt()
        };
        // |γ'|² = α² sinh² + β² cosh² = c² cosh² − α².
        let speed = ((self.c * cosh_near).powi(2) - self.alpha * self.alpha)
            .max(self.beta * self.beta)
            .sqrt();
        let x = chord_m * speed / (self.alpha * self.beta);
        let h = 0.5 * (b.t - a.t);
        // cosh h − 1 = 2 sinh²(h/2).
        if !(x > 0.0) || 2.0 * (0.5 * h).sinh().powi(2) <= x {
            return;
        }
        // acosh(1 + x) = 2 asinh(sqrt(x/2)).
        let h_max = 2.0 * (0.5 * x).sqrt().asinh();
        let n = (h / h_max).ceil().clamp(1.0, MAX_CHORDS);
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let n = n as usize;
        let dt = (b.t - a.t) / n as f64;
        for k in 1..n {
            let t = a.t + dt * k as f64;
            out.push((self.point(t), t));
        }
    }
}

impl ConvexRegion for HyperbolicHalfPlane {
    /// `x + α sqrt(1 + y²/β²)` in the pair frame: convex, and `≤ 0` exactly on `H_ij^g`.
    fn level(&self, p: Coord<f64>) -> f64 {
        if self.empty {
            return f64::INFINITY;
        }
        let l = self.to_local(p);
        // `α sqrt(1 + y²/β²) = sqrt(α² + (α/β)² y²)`; zero for the Voronoi bisector (`α = 0`).
        l.x + (self.alpha2 + self.slope2 * l.y * l.y).sqrt()
    }

    fn point(&self, t: f64) -> Coord<f64> {
        let (cosh, sinh) = cosh_sinh(t);
        self.to_world(Coord {
            x: -self.alpha * cosh,
            y: self.beta * sinh,
        })
    }

    fn tangent(&self, t: f64) -> Coord<f64> {
        let (cosh, sinh) = cosh_sinh(t);
        let (dx, dy) = (-self.alpha * sinh, self.beta * cosh);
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
        let (u0, u1) = (t0.tanh(), t1.tanh());
        let (psi0, psi1) = ((ratio * u0).atan(), (ratio * u1).atan());
        let turn = tol.max_turn_rad;
        let pieces = if turn > 0.0 && psi1 > psi0 {
            ((psi1 - psi0) / turn).ceil().clamp(1.0, MAX_CHORDS)
        } else {
            1.0
        };
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let pieces = pieces as usize;
        let dpsi = (psi1 - psi0) / pieces as f64;
        out.reserve(pieces);
        // Every piece turns by `dpsi`, so its chord is within `(L/2) tan(dpsi/2)` of the arc (the
        // arc lies in the triangle of the chord and the end tangents): the exact bound of
        // `split_for_chord` is needed only where that is above the tolerance.
        let tan_half = (0.5 * dpsi).tan();
        // The knots' angles by rotation, one multiplication each: `(cos ψ_k, sin ψ_k)`.
        let (step_sin, step_cos) = dpsi.sin_cos();
        let (mut sin, mut cos) = psi0.sin_cos();
        let mut prev = self.knot_at_tanh(u0);
        prev.t = t0;
        for k in 1..=pieces {
            let mut next = if k == pieces {
                Knot {
                    t: t1,
                    ..self.knot_at_tanh(u1)
                }
            } else {
                (sin, cos) = (
                    sin * step_cos + cos * step_sin,
                    cos * step_cos - sin * step_sin,
                );
                self.knot_at_tanh((sin / cos / ratio).clamp(-1.0, 1.0))
            };
            // Rounding near the asymptotes can push a knot out of order; keep it in range.
            if !(next.t.is_finite() && next.p.x.is_finite() && next.p.y.is_finite()) {
                continue;
            }
            next.t = next.t.min(t1);
            if next.t <= prev.t {
                continue;
            }
            let chord = fast_hypot(next.p.x - prev.p.x, next.p.y - prev.p.y);
            if !(0.5 * chord * tan_half <= tol.chord_m) {
                self.split_for_chord(prev, next, tol.chord_m, out);
            }
            if k < pieces {
                out.push((next.p, next.t));
            }
            prev = next;
        }
    }

    fn period(&self) -> Option<f64> {
        None
    }

    fn is_empty(&self) -> bool {
        self.empty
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
