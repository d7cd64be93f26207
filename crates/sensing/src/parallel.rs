//! The exact erosion of an ellipse by a disk (its inner parallel set).
//!
//! PLACEHOLDER: to be implemented (see the sensing task). Until then it behaves like the paper's
//! semi-axis shrinking so that the workspace builds.

use gvcover_geometry::{ConvexRegion, Coord, Ellipse};

/// `{p : dist(p, ∁E) ≥ r}` for an ellipse `E` and `r ≥ 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InnerParallelEllipse {
    /// The ellipse being eroded.
    pub ellipse: Ellipse,
    /// The erosion radius, metres.
    pub r: f64,
    shrunk: Ellipse,
}

impl InnerParallelEllipse {
    /// The erosion of `ellipse` by a disk of radius `r`.
    pub fn new(ellipse: Ellipse, r: f64) -> Self {
        let shrunk = Ellipse::new(ellipse.center, ellipse.a - r, ellipse.b - r, ellipse.angle_rad);
        Self { ellipse, r, shrunk }
    }
}

impl ConvexRegion for InnerParallelEllipse {
    fn level(&self, p: Coord<f64>) -> f64 {
        self.shrunk.level(p)
    }
    fn point(&self, t: f64) -> Coord<f64> {
        self.shrunk.point(t)
    }
    fn tangent(&self, t: f64) -> Coord<f64> {
        self.shrunk.tangent(t)
    }
    fn param(&self, p: Coord<f64>) -> f64 {
        self.shrunk.param(p)
    }
    fn period(&self) -> Option<f64> {
        Some(std::f64::consts::TAU)
    }
    fn is_empty(&self) -> bool {
        self.shrunk.is_empty()
    }
}
