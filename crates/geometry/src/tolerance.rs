//! The one place where numerical tolerances live.

use crate::Region;

/// Tolerances used by the geometric algorithms, scaled to the size of the problem.
///
/// Build one with [`Tolerance::for_region`] (or [`Tolerance::for_extent`] from the diameter of the
/// region of interest) and pass it to every algorithm that flattens curves or compares lengths;
/// nothing in the workspace uses a bare epsilon instead. There is deliberately no `Default`: every
/// length tolerance depends on the size of the problem, and a default would silently assume one.
///
/// ```
/// use gvcover_geometry::Tolerance;
/// let tol = Tolerance::for_extent(6.0);
/// assert!((tol.chord_m - 6.0e-5).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Largest distance, in metres, between a curved boundary and the polyline that replaces it
    /// (the sagitta of every flattening chord). Default: `1e-5` times the extent.
    pub chord_m: f64,
    /// Largest turning angle of the tangent along one flattening chord, in radians. It bounds the
    /// relative area error of small curves, whose sagitta would otherwise be limited only by
    /// `chord_m`: a chord turning by `θ` loses at most `θ²/6` of the area relative. Default
    /// `0.015`: the chords of an arc of radius `r` spanning `φ` cut off about `r² φ θ² / 12`, which
    /// for the lens of two unit disks 1.2 apart is `7.8e-5` of its area (at `0.02` it would be
    /// `1.4e-4`, above the `1e-4` the static model promises for such shapes).
    pub max_turn_rad: f64,
    /// Two points closer than this, in metres, are the same point (duplicate vertices are merged,
    /// crossing points that close are not separated by an arc). Default: `1e-12` times the extent.
    pub merge_m: f64,
    /// Polygon parts with an area below this, in square metres, are dropped as slivers of a boolean
    /// operation. Default: `(1e-9 · extent)²`.
    pub sliver_m2: f64,
    /// Two coverage qualities closer than this (dimensionless, qualities lie in `[0, 1]`) are
    /// equal; their overlap is a tie region. Default `1e-9`.
    pub quality: f64,
}

impl Tolerance {
    /// The default tolerances for a problem whose region has diameter `extent_m` (metres).
    ///
    /// A non-finite or non-positive extent is replaced by `1`, so the value is always usable.
    pub fn for_extent(extent_m: f64) -> Self {
        let e = if extent_m.is_finite() && extent_m > 0.0 {
            extent_m
        } else {
            1.0
        };
        Self {
            chord_m: 1e-5 * e,
            max_turn_rad: 0.015,
            merge_m: 1e-12 * e,
            sliver_m2: (1e-9 * e) * (1e-9 * e),
            quality: 1e-9,
        }
    }

    /// The default tolerances for `region`: [`Tolerance::for_extent`] of its diameter
    /// ([`Region::extent`]), as every gvcover evaluation uses.
    ///
    /// ```
    /// use gvcover_geometry::{Region, Tolerance};
    /// let field = Region::rect([0.0, 0.0], [400.0, 300.0]).unwrap();
    /// assert_eq!(Tolerance::for_region(&field), Tolerance::for_extent(500.0));
    /// assert!((Tolerance::for_region(&field).chord_m - 5e-3).abs() < 1e-15);
    /// ```
    pub fn for_region(region: &Region) -> Self {
        Self::for_extent(region.extent())
    }

    /// The same tolerances with the flattening tightened (or loosened) by `factor`: the chord
    /// deviation is multiplied by `factor` and the turning angle by `sqrt(factor)`, so both
    /// criteria move the area error by the same ratio.
    pub fn refined(self, factor: f64) -> Self {
        Self {
            chord_m: self.chord_m * factor,
            max_turn_rad: self.max_turn_rad * factor.sqrt(),
            ..self
        }
    }
}
