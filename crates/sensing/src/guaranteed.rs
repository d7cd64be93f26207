//! The footprint guaranteed under position uncertainty (Eqs. 8-13;
//! [`docs/model.md` §2](https://github.com/gvcover/gvcover/blob/main/docs/model.md#2-guaranteed-footprint-eqs-8-13)).
//!
//! Over the altitude interval `[z − r^z, z + r^z]` every footprint is the same ellipse scaled about
//! the nadir point `q`, so the intersection over the interval is the intersection of the two
//! extreme footprints. Each is eroded by the horizontal uncertainty disk of radius `r^q`:
//! `C^gs = (E(z − r^z) ⊖ r^q) ∩ (E(z + r^z) ⊖ r^q)`.

use gvcover_geometry::{
    ConvexRegion, Coord, CurveId, CurvedPolygon, Ellipse, Tolerance, clip_convex,
};

use crate::ptz::{PtzCamera, PtzPose, footprint_at};
use crate::{InnerParallelEllipse, SensingError};

/// How a footprint is eroded by the horizontal uncertainty disk.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ErosionMode {
    /// Shrink both semi-axes by `r^q` (Eq. 13, the paper's choice and the default). Slightly
    /// larger than the true erosion.
    #[default]
    Paper,
    /// The true inner parallel set `{p : dist(p, ∁E) ≥ r^q}`.
    Exact,
}

/// Position uncertainty of one agent.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Uncertainty {
    /// Horizontal radius `r^q` (PTZ) or `r^u` (disk sensors), metres.
    pub horizontal_m: f64,
    /// Vertical half-interval `r^z`, metres (PTZ only).
    pub vertical_m: f64,
}

impl Uncertainty {
    /// Horizontal radius `r^q` and vertical half-interval `r^z`, metres.
    ///
    /// ```
    /// use gvcover_sensing::Uncertainty;
    /// let u = Uncertainty::new(0.05, 0.05);
    /// assert_eq!(Uncertainty::horizontal(0.05).vertical_m, 0.0);
    /// assert_eq!(u.horizontal_m, 0.05);
    /// ```
    pub fn new(horizontal_m: f64, vertical_m: f64) -> Self {
        Self {
            horizontal_m,
            vertical_m,
        }
    }

    /// Horizontal uncertainty only (a disk sensor's `r^u`).
    pub fn horizontal(horizontal_m: f64) -> Self {
        Self::new(horizontal_m, 0.0)
    }

    /// Checks that both radii are finite and non-negative.
    pub fn check(&self) -> Result<(), SensingError> {
        for (field, value) in [
            ("horizontal uncertainty", self.horizontal_m),
            ("vertical uncertainty", self.vertical_m),
        ] {
            if !value.is_finite() {
                return Err(SensingError::NonFinite { field, value });
            }
            if value < 0.0 {
                return Err(SensingError::NegativeLength { field, value });
            }
        }
        Ok(())
    }
}

/// One of the two convex sets whose intersection is a PTZ guaranteed footprint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FootprintShape {
    /// An ellipse (a footprint with shrunk semi-axes, or a disk).
    Ellipse(Ellipse),
    /// The exact erosion of an ellipse by a disk.
    Parallel(InnerParallelEllipse),
}

impl FootprintShape {
    /// As a convex region, for clipping and containment tests.
    pub fn region(&self) -> &dyn ConvexRegion {
        match self {
            FootprintShape::Ellipse(e) => e,
            FootprintShape::Parallel(p) => p,
        }
    }

    /// The ellipse before erosion (for [`FootprintShape::Ellipse`], the ellipse itself).
    pub fn base(&self) -> Ellipse {
        match self {
            FootprintShape::Ellipse(e) => *e,
            FootprintShape::Parallel(p) => p.ellipse,
        }
    }
}

/// Curve ids of the guaranteed-footprint boundary: edges tagged [`LOW_CURVE`] lie on the eroded
/// footprint at `z − r^z`, edges tagged [`HIGH_CURVE`] on the one at `z + r^z`.
pub const LOW_CURVE: CurveId = CurveId(0);
/// See [`LOW_CURVE`].
pub const HIGH_CURVE: CurveId = CurveId(1);

/// A guaranteed footprint: the two eroded extreme footprints and their flattened intersection.
#[derive(Debug, Clone, PartialEq)]
pub struct GuaranteedFootprint {
    /// The eroded footprint at `z − r^z` and at `z + r^z`; `None` when the erosion is empty.
    pub shapes: Option<[FootprintShape; 2]>,
    /// The flattened intersection, edges tagged [`LOW_CURVE`] / [`HIGH_CURVE`]; empty when the
    /// guaranteed footprint is empty.
    pub polygon: CurvedPolygon,
}

impl GuaranteedFootprint {
    /// The empty guaranteed footprint.
    pub fn empty() -> Self {
        Self {
            shapes: None,
            polygon: CurvedPolygon::empty(),
        }
    }

    /// Whether it is empty.
    pub fn is_empty(&self) -> bool {
        self.polygon.is_empty()
    }

    /// Exact membership (on the curved sets, not the flattened polygon).
    pub fn contains(&self, p: Coord<f64>) -> bool {
        match &self.shapes {
            Some([lo, hi]) if !self.polygon.is_empty() => {
                lo.region().level(p) <= 0.0 && hi.region().level(p) <= 0.0
            }
            _ => false,
        }
    }
}

/// The guaranteed footprint of a PTZ agent.
///
/// Empty (not an error) when `z − r^z ≤ 0` or when the erosion removes everything (a semi-axis not
/// larger than `r^q`). Errors for a pose outside the camera's limits ([`PtzLimits::check`]) and
/// for a negative or non-finite uncertainty.
///
/// [`PtzLimits::check`]: crate::PtzLimits::check
///
/// ```
/// use gvcover_geometry::Tolerance;
/// use gvcover_sensing::{PtzCamera, PtzPose, Uncertainty, guaranteed_footprint};
/// let camera = PtzCamera::default();
/// let pose = PtzPose::from_degrees([3.0, 3.0, 1.0], 0.0, 0.0, 20.0);
/// let tol = Tolerance::for_extent(6.0);
/// let g = guaranteed_footprint(&camera, &pose, &Uncertainty::new(0.05, 0.05), &tol).unwrap();
/// // A disk of radius (z - r^z) tan(20°) - r^q = 0.95 · 0.36397 - 0.05 around the nadir.
/// let r = 0.95 * 20f64.to_radians().tan() - 0.05;
/// assert!((g.polygon.area() - std::f64::consts::PI * r * r).abs() < 1e-4);
/// assert!(g.contains(pose.q));
/// ```
pub fn guaranteed_footprint(
    camera: &PtzCamera,
    pose: &PtzPose,
    uncertainty: &Uncertainty,
    tol: &Tolerance,
) -> Result<GuaranteedFootprint, SensingError> {
    camera.limits.check(pose)?;
    uncertainty.check()?;
    let (rq, rz) = (uncertainty.horizontal_m, uncertainty.vertical_m);
    let z_lo = pose.z_m - rz;
    if z_lo <= 0.0 {
        return Ok(GuaranteedFootprint::empty());
    }
    let lo = footprint_at(pose, z_lo, camera.footprint)?;
    let hi = footprint_at(pose, pose.z_m + rz, camera.footprint)?;
    let erode = |e: Ellipse| match camera.erosion {
        ErosionMode::Paper => {
            FootprintShape::Ellipse(Ellipse::new(e.center, e.a - rq, e.b - rq, e.angle_rad))
        }
        ErosionMode::Exact => FootprintShape::Parallel(InnerParallelEllipse::new(e, rq)),
    };
    let shapes = [erode(lo), erode(hi)];
    if shapes.iter().any(|s| s.region().is_empty()) {
        return Ok(GuaranteedFootprint::empty());
    }
    let first = CurvedPolygon::from_region(shapes[0].region(), LOW_CURVE, tol);
    // Usually the lower footprint is the higher one scaled about a nadir inside it, and after the
    // paper's erosion it still lies inside: then every vertex of `first` tests inside the other
    // ellipse, and the clip would return `first` unchanged after levelling all of them.
    let nested = matches!(
        shapes,
        [FootprintShape::Ellipse(lo), FootprintShape::Ellipse(hi)] if hi.holds(&lo)
    );
    let polygon = if nested {
        first
    } else {
        clip_convex(&first, shapes[1].region(), HIGH_CURVE, tol)
    };
    Ok(GuaranteedFootprint {
        shapes: Some(shapes),
        polygon,
    })
}
