//! Planar geometry for gvcover: polygonal regions with holes, convex regions bounded by curves,
//! their exact clipping, and integrals of an importance density.
//!
//! **What it does.** [`Region`] is a validated polygon with holes (the area `Ω` to cover).
//! Convex regions bounded by curves — [`Ellipse`], [`HyperbolicHalfPlane`] (one branch of a
//! hyperbola, the boundary of a Guaranteed Voronoi cell), [`HalfPlane`] — are clipped against
//! convex polygons with exact crossing points ([`clip_convex`]), and their arcs are flattened to
//! polylines whose distance to the true curve is at most [`Tolerance::chord_m`]. A [`Density`]
//! `φ` (uniform or Gaussian) is integrated exactly over polygons. Orientation tests are robust
//! ([`orient2d`]).
//!
//! **What it does not.** It knows nothing of UAVs, cameras, time or files: sensor models are in
//! `gvcover-sensing`, partitions in `gvcover-partition`. Every tolerance comes from a
//! [`Tolerance`] passed in; there is no hidden epsilon (and no `Default` tolerance, which would
//! silently assume a size).
//!
//! # Quick start
//!
//! ```
//! use gvcover_geometry::prelude::*;
//!
//! // A 6 m × 4 m field with a 1 m² hole, and the tolerances scaled to it.
//! let field = Region::from_rings(
//!     &[[0.0, 0.0], [6.0, 0.0], [6.0, 4.0], [0.0, 4.0]],
//!     &[&[[2.0, 1.0], [3.0, 1.0], [3.0, 2.0], [2.0, 2.0]]],
//! )
//! .unwrap();
//! let tol = Tolerance::for_region(&field);
//! assert_eq!(field.area(), 23.0);
//!
//! // A disk of radius 1 around (4.5, 2.5), flattened within tol.chord_m, clipped to the field.
//! let disk = CurvedPolygon::from_region(&Ellipse::circle(Coord { x: 4.5, y: 2.5 }, 1.0), CurveId(0), &tol);
//! let seen = field.intersect_convex(&disk, &tol);
//! assert!((area(&seen) - std::f64::consts::PI).abs() < 1e-3);
//!
//! // A Gaussian importance density integrated over the same piece.
//! let phi = Density::Gaussian(Gaussian::new(Coord { x: 4.5, y: 2.5 }, [[0.5, 0.0], [0.0, 0.5]]).unwrap());
//! let mass = phi.integrate(&seen);
//! assert!((mass - (1.0 - (-1.0f64).exp())).abs() < 1e-3); // 1 − e^{−r²/2σ²} with r = 1, σ² = 0.5
//! ```
//!
//! More in `examples/` (`cargo run -p gvcover-geometry --example density_integrals`).
//!
//! # Index
//!
//! **Regions and tolerances**
//! - [`Region`]: a validated polygon with holes; [`Region::rect`], [`Region::from_rings`],
//!   [`Region::intersect_convex`], [`Region::contains`]. [`RegionError`] says what is wrong with
//!   a ring.
//! - [`Tolerance`]: every numerical tolerance, scaled by the region ([`Tolerance::for_region`]).
//!
//! **Convex curved regions and clipping**
//! - [`ConvexRegion`]: the trait of convex sets bounded by curves (`level(p) ≤ 0` inside), with
//!   exact boundary crossings ([`Crossings`]).
//! - [`Ellipse`], [`HalfPlane`], [`HyperbolicHalfPlane`]: its implementations.
//! - [`CurvedPolygon`]: a convex polygon whose edges remember the curve they lie on
//!   ([`EdgeTag`], [`CurveId`]); [`clip_convex`] clips one by a convex region exactly.
//! - [`convex_intersection`], [`convex_difference`], [`union_measure_convex`]: exact operations
//!   on convex polygons.
//!
//! **Densities and measures**
//! - [`Density`]: `φ` (uniform or [`Gaussian`]), integrated over polygons
//!   ([`Density::integrate`]) and along polylines ([`line_integral`]).
//! - [`Mixture`]: a weighted sum of Gaussians; [`Raster`]: a piecewise-constant grid
//!   ([`GridLines`]), both integrated exactly over polygons.
//! - [`area`]: the area of a multipolygon, holes subtracted.
//! - [`boolean`]: unions, intersections and differences of polygons (geo's `BooleanOps`).
//!
//! **Predicates**: [`orient2d`], [`segments_intersect`] (robust, after Shewchuk).
//!
//! The `geo` crate is re-exported ([`geo`]): its [`Coord`], [`Polygon`], [`MultiPolygon`] and
//! [`LineString`] appear in this crate's signatures.

pub use geo;
#[doc(no_inline)]
pub use geo::{Coord, LineString, MultiPolygon, Polygon};

pub mod tolerance;
#[doc(inline)]
pub use tolerance::Tolerance;

// Convex curved regions and their clipping.
pub mod region;
#[doc(inline)]
pub use region::{ConvexRegion, Crossings};
pub mod ellipse;
#[doc(inline)]
pub use ellipse::{Ellipse, flattened_disk_area_in};
pub mod hyperbola;
#[doc(inline)]
pub use hyperbola::HyperbolicHalfPlane;
pub mod halfplane;
#[doc(inline)]
pub use halfplane::HalfPlane;
pub mod clip;
#[doc(inline)]
pub use clip::{
    ClipScratch, CurveId, CurvedPolygon, EdgeTag, clip_convex, clip_convex_if_cut,
    clip_convex_in_place, closed_polygon, flattened_ring, point_in_convex, ring_bounds,
    signed_area,
};
pub mod outside;
pub use outside::{OutsideScratch, clip_outside_in_place};
pub mod convex;
#[doc(inline)]
pub use convex::{
    ConvexPiece, PieceOwner, convex_difference, convex_intersection, convex_piece,
    difference_by_pieces, union_measure_convex, union_measure_convex_among,
};

// Predicates.
pub mod predicates;
#[doc(inline)]
pub use predicates::{orient2d, segments_intersect};

// Regions, boolean operations, densities.
pub mod domain;
#[doc(inline)]
pub use domain::{REGION_EDGE, Region, RegionError, RingName};
pub mod boolean;
/// The area of a multipolygon in square metres, holes subtracted, whatever the rings'
/// orientation (the same as [`boolean::multi_area`]).
///
/// ```
/// use gvcover_geometry::{Region, area};
/// let field = Region::rect([0.0, 0.0], [3.0, 2.0]).unwrap();
/// assert_eq!(area(field.multi_polygon()), 6.0);
/// assert_eq!(area(&gvcover_geometry::MultiPolygon::new(vec![])).to_bits(), 0.0f64.to_bits());
/// ```
pub fn area(mp: &MultiPolygon<f64>) -> f64 {
    boolean::multi_area(mp)
}
pub mod density;
#[doc(inline)]
pub use density::{Density, DensityError, Gaussian, line_integral};
pub mod mixture;
pub use mixture::{Mixture, MixtureError};
pub mod raster;
pub use raster::{GridLines, Raster, RasterError};

/// Everything a user of the geometry layer needs, in one import:
/// `use gvcover_geometry::prelude::*;`.
pub mod prelude {
    pub use crate::{
        ConvexRegion, Coord, CurveId, CurvedPolygon, Density, Ellipse, Gaussian, HalfPlane,
        HyperbolicHalfPlane, LineString, MultiPolygon, Polygon, Region, Tolerance, area,
        clip_convex,
    };
}

/// The crate README's example, run as a doc test (so the README shown on crates.io compiles).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeExample;
