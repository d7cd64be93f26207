//! The disk sensor of Section 3 (Eq. 10).

use gvcover_geometry::{Coord, CurveId, CurvedPolygon, Ellipse, Tolerance};

use crate::SensingError;

/// A disk-sensor agent: position, sensing radius `r^s` and uncertainty radius `r^u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiskAgent {
    /// Position `q`, metres.
    pub q: Coord<f64>,
    /// Sensing radius `r^s`, metres.
    pub radius_m: f64,
    /// Position uncertainty radius `r^u`, metres.
    pub uncertainty_m: f64,
}

impl DiskAgent {
    /// An agent at `position_m = [x, y]` with sensing radius `r^s` and uncertainty radius `r^u`
    /// (metres). It is not checked: [`DiskAgent::check`] does that, and every partition checks it.
    ///
    /// ```
    /// use gvcover_sensing::DiskAgent;
    /// let a = DiskAgent::new([1.0, 2.0], 0.5, 0.1);
    /// assert_eq!((a.q.x, a.q.y, a.radius_m, a.uncertainty_m), (1.0, 2.0, 0.5, 0.1));
    /// assert!(DiskAgent::new([f64::NAN, 0.0], 0.5, 0.1).check().is_err());
    /// // The guaranteed disk has radius r^s − r^u.
    /// assert_eq!(a.guaranteed_disk().unwrap().a, 0.4);
    /// ```
    pub fn new(position_m: [f64; 2], radius_m: f64, uncertainty_m: f64) -> Self {
        Self {
            q: Coord {
                x: position_m[0],
                y: position_m[1],
            },
            radius_m,
            uncertainty_m,
        }
    }

    /// Checks for finite, non-negative values.
    pub fn check(&self) -> Result<(), SensingError> {
        for (field, value) in [
            ("x", self.q.x),
            ("y", self.q.y),
            ("sensing radius", self.radius_m),
            ("uncertainty", self.uncertainty_m),
        ] {
            if !value.is_finite() {
                return Err(SensingError::NonFinite { field, value });
            }
        }
        for (field, value) in [
            ("sensing radius", self.radius_m),
            ("uncertainty", self.uncertainty_m),
        ] {
            if value < 0.0 {
                return Err(SensingError::NegativeLength { field, value });
            }
        }
        Ok(())
    }

    /// The guaranteed sensing disk `C^gs` of radius `r^s − r^u` (Eq. 10), `None` when
    /// `r^u ≥ r^s`.
    pub fn guaranteed_disk(&self) -> Option<Ellipse> {
        let r = self.radius_m - self.uncertainty_m;
        (r > 0.0).then(|| Ellipse::circle(self.q, r))
    }
}

/// The flattened guaranteed sensing disk (edges tagged `CurveId(0)`), empty when `r^u ≥ r^s`.
///
/// ```
/// use gvcover_sensing::{DiskAgent, disk_guaranteed_footprint};
/// use gvcover_sensing::gvcover_geometry::Tolerance;
/// let tol = Tolerance::for_extent(10.0);
/// // Radius 1 less an uncertainty of 0.25: a disk of radius 0.75, flattened by inscribed chords.
/// let disk = disk_guaranteed_footprint(&DiskAgent::new([2.0, 3.0], 1.0, 0.25), &tol).unwrap();
/// let exact = std::f64::consts::PI * 0.75 * 0.75;
/// assert!(disk.area() < exact && disk.area() > exact * (1.0 - 1e-4));
/// assert!(disk_guaranteed_footprint(&DiskAgent::new([2.0, 3.0], 1.0, 1.0), &tol).unwrap().is_empty());
/// ```
pub fn disk_guaranteed_footprint(
    agent: &DiskAgent,
    tol: &Tolerance,
) -> Result<CurvedPolygon, SensingError> {
    agent.check()?;
    Ok(match agent.guaranteed_disk() {
        Some(e) => CurvedPolygon::from_region(&e, CurveId(0), tol),
        None => CurvedPolygon::empty(),
    })
}
