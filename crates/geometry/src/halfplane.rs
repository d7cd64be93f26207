//! Closed half-planes as convex regions (the straight case of the clipper).

use geo::Coord;

use crate::region::{ConvexRegion, Crossings};

/// The closed half-plane `{p : n · p ≤ c}` with a unit normal `n` pointing out of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfPlane {
    /// Unit outward normal.
    pub normal: Coord<f64>,
    /// Offset: the boundary line is `n · p = c`.
    pub offset: f64,
}

impl HalfPlane {
    /// The half-plane to the left of the directed line from `a` to `b` (boundary included).
    ///
    /// Returns `None` when `a` and `b` coincide.
    pub fn left_of(a: Coord<f64>, b: Coord<f64>) -> Option<Self> {
        let d = b - a;
        let len = d.x.hypot(d.y);
        if !(len > 0.0 && len.is_finite()) {
            return None;
        }
        // The outward normal is the right-hand normal of the direction.
        let normal = Coord {
            x: d.y / len,
            y: -d.x / len,
        };
        Some(Self {
            normal,
            offset: normal.x * a.x + normal.y * a.y,
        })
    }

    fn direction(&self) -> Coord<f64> {
        Coord {
            x: -self.normal.y,
            y: self.normal.x,
        }
    }
}

impl ConvexRegion for HalfPlane {
    /// The signed distance `n · p − c`.
    fn level(&self, p: Coord<f64>) -> f64 {
        self.normal.x * p.x + self.normal.y * p.y - self.offset
    }

    fn point(&self, t: f64) -> Coord<f64> {
        let d = self.direction();
        Coord {
            x: self.offset * self.normal.x + t * d.x,
            y: self.offset * self.normal.y + t * d.y,
        }
    }

    fn tangent(&self, _t: f64) -> Coord<f64> {
        self.direction()
    }

    fn param(&self, p: Coord<f64>) -> f64 {
        let d = self.direction();
        p.x * d.x + p.y * d.y
    }

    fn period(&self) -> Option<f64> {
        None
    }

    fn is_straight(&self) -> bool {
        true
    }

    fn crossings(&self, _a: Coord<f64>, _b: Coord<f64>, la: f64, lb: f64) -> Crossings {
        if (la <= 0.0) == (lb <= 0.0) {
            return Crossings::NONE;
        }
        Crossings::one((la / (la - lb)).clamp(0.0, 1.0))
    }
}
