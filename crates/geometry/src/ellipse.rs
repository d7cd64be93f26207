//! Ellipses (and circles, their special case) as convex regions.

use std::f64::consts::TAU;

use geo::Coord;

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

impl ConvexRegion for Ellipse {
    /// `‖[x/a, y/b]‖ − 1` in the local frame: convex, and zero exactly on the boundary.
    fn level(&self, p: Coord<f64>) -> f64 {
        if self.is_empty() {
            return f64::INFINITY;
        }
        let l = self.to_local(p);
        (l.x / self.a).hypot(l.y / self.b) - 1.0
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

    fn is_empty(&self) -> bool {
        !(self.a > 0.0 && self.b > 0.0 && self.a.is_finite() && self.b.is_finite())
    }

    fn crossings(&self, a: Coord<f64>, b: Coord<f64>, la: f64, lb: f64) -> Crossings {
        if self.is_empty() {
            return Crossings::NONE;
        }
        let (pa, pb) = (self.to_local(a), self.to_local(b));
        let u0 = Coord {
            x: pa.x / self.a,
            y: pa.y / self.b,
        };
        let du = Coord {
            x: (pb.x - pa.x) / self.a,
            y: (pb.y - pa.y) / self.b,
        };
        let qa = du.x * du.x + du.y * du.y;
        let qb = 2.0 * (u0.x * du.x + u0.y * du.y);
        let qc = u0.x * u0.x + u0.y * u0.y - 1.0;
        crossings_from_candidates(
            |s| self.level(lerp(a, b, s)),
            la,
            lb,
            quadratic_roots(qa, qb, qc),
        )
    }
}
