//! The footprints an evaluation reports: exact and small, flattened only on request.
//!
//! A flattened footprint at the default turning angle (`0.015` rad per chord) has about 419
//! vertices, 6.7 kB; every report used to carry two of them per agent, 1.34 GB for 100,000 disk
//! sensors, although few callers read them. A [`Footprint`] keeps the conics in closed form (a
//! few numbers) and flattens them when [`Footprint::ring`] is called, with the same points the
//! evaluation would have stored.

use gvcover_geometry::{ConvexRegion, Coord, Ellipse, Tolerance, flattened_ring};

/// One agent's nominal or guaranteed footprint, as an [`crate::AgentReport`] carries it.
///
/// The conics are exact: [`Footprint::ring`] flattens them with the tolerance it is given (with
/// the evaluation's, [`crate::Evaluation::tolerance`], as the evaluation flattens them). Sets that are not conics (a PTZ guaranteed footprint, the intersection of two eroded
/// footprints, which the quality partition flattens anyway) are kept as their flattened ring.
///
/// ```
/// use gvcover_geometry::{Coord, Tolerance};
/// use gvcover_partition::Footprint;
/// let disk = Footprint::disk(Coord { x: 1.0, y: 2.0 }, 0.5);
/// let ring = disk.ring(&Tolerance::for_extent(10.0));
/// assert!(ring.len() > 100);
/// assert!(ring.iter().all(|p| ((p.x - 1.0).hypot(p.y - 2.0) - 0.5).abs() < 1e-12));
/// assert!(Footprint::disk(Coord { x: 1.0, y: 2.0 }, 0.0).is_empty());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub enum Footprint {
    /// The empty set: an empty guaranteed footprint, or a sensor of zero radius.
    Empty,
    /// The closed disk of centre `center` and radius `radius_m > 0` (a disk sensor's sensing disk
    /// or guaranteed disk).
    Disk {
        /// Centre, metres.
        center: Coord<f64>,
        /// Radius, metres.
        radius_m: f64,
    },
    /// An ellipse (a PTZ camera's nominal footprint).
    Ellipse(Ellipse),
    /// A flattened ring, counter-clockwise and not closed, returned as it is by
    /// [`Footprint::ring`] whatever the tolerance.
    Ring(Vec<Coord<f64>>),
}

impl Footprint {
    /// The disk of radius `radius_m` around `center`, or [`Footprint::Empty`] unless
    /// `radius_m > 0`.
    pub fn disk(center: Coord<f64>, radius_m: f64) -> Self {
        if radius_m > 0.0 {
            Footprint::Disk { center, radius_m }
        } else {
            Footprint::Empty
        }
    }

    /// A flattened ring (counter-clockwise, not closed), or [`Footprint::Empty`] for no points.
    pub fn from_ring(points: Vec<Coord<f64>>) -> Self {
        if points.is_empty() {
            Footprint::Empty
        } else {
            Footprint::Ring(points)
        }
    }

    /// The flattened ring, counter-clockwise and without a closing vertex; empty for
    /// [`Footprint::Empty`].
    ///
    /// For a disk or an ellipse these are the vertices of
    /// [`gvcover_geometry::CurvedPolygon::from_region`] with `tol` (the knots of
    /// [`flattened_ring`]), bit for bit; a [`Footprint::Ring`] is returned as stored.
    pub fn ring(&self, tol: &Tolerance) -> Vec<Coord<f64>> {
        match self {
            Footprint::Empty => Vec::new(),
            Footprint::Disk { center, radius_m } => {
                flattened_ring(&Ellipse::circle(*center, *radius_m), tol)
            }
            Footprint::Ellipse(e) => flattened_ring(e, tol),
            Footprint::Ring(points) => points.clone(),
        }
    }

    /// Whether the footprint has no interior: for a disk or an ellipse, an empty (or unbounded)
    /// conic; for a ring, fewer than three points. Then [`Footprint::ring`] has fewer than three
    /// points too, at any tolerance.
    pub fn is_empty(&self) -> bool {
        match self {
            Footprint::Empty => true,
            Footprint::Disk { center, radius_m } => Ellipse::circle(*center, *radius_m).is_empty(),
            Footprint::Ellipse(e) => e.is_empty(),
            Footprint::Ring(points) => points.len() < 3,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    #[test]
    fn zero_or_negative_radius_is_empty() {
        for r in [0.0, -1.0, -0.0] {
            assert_eq!(Footprint::disk(c(0.0, 0.0), r), Footprint::Empty);
        }
        assert!(
            Footprint::Empty
                .ring(&Tolerance::for_extent(1.0))
                .is_empty()
        );
        assert_eq!(Footprint::from_ring(vec![]), Footprint::Empty);
    }

    #[test]
    fn a_stored_ring_ignores_the_tolerance() {
        let pts = vec![c(0.0, 0.0), c(1.0, 0.0), c(0.0, 1.0)];
        let f = Footprint::from_ring(pts.clone());
        assert_eq!(f.ring(&Tolerance::for_extent(1e-3)), pts);
        assert_eq!(f.ring(&Tolerance::for_extent(1e3)), pts);
        assert!(!f.is_empty());
        assert!(Footprint::from_ring(pts[..2].to_vec()).is_empty());
    }

    #[test]
    fn an_unbounded_disk_is_empty_and_has_no_ring() {
        let f = Footprint::disk(c(0.0, 0.0), f64::INFINITY);
        assert!(f.is_empty());
        assert!(f.ring(&Tolerance::for_extent(1.0)).is_empty());
    }
}
