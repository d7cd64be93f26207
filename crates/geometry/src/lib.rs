//! Planar geometry for gvcover.
//!
//! What it does: convex regions bounded by curves ([`Ellipse`], [`HyperbolicHalfPlane`],
//! [`HalfPlane`]) and their exact clipping ([`clip_convex`]) with flattening to a stated chord
//! tolerance ([`Tolerance`]); polygonal regions with holes ([`Region`]) and boolean operations on
//! them (on `geo`'s `BooleanOps`); areas, centroids, and integrals of a [`Density`] over polygons
//! and along polylines; robust orientation predicates.
//!
//! What it does not: it knows nothing of UAVs, cameras, time or files.

pub mod tolerance;
pub use tolerance::Tolerance;

// Convex curved regions and their clipping.
pub mod region;
pub use region::{ConvexRegion, Crossings};
pub mod ellipse;
pub use ellipse::Ellipse;
pub mod hyperbola;
pub use hyperbola::HyperbolicHalfPlane;
pub mod halfplane;
pub use halfplane::HalfPlane;
pub mod clip;
pub use clip::{
    ClipScratch, CurveId, CurvedPolygon, EdgeTag, clip_convex, clip_convex_if_cut,
    clip_convex_in_place, closed_polygon, flattened_ring, point_in_convex, ring_bounds,
    signed_area,
};
pub mod outside;
pub use outside::{OutsideScratch, clip_outside_in_place};
pub mod convex;
pub use convex::{
    ConvexPiece, PieceOwner, convex_difference, convex_intersection, convex_piece,
    difference_by_pieces, union_measure_convex,
};

// Predicates.
pub mod predicates;
pub use predicates::{orient2d, segments_intersect};

pub use geo::{Coord, LineString, MultiPolygon, Polygon};

// Regions, boolean operations, densities.
pub mod domain;
pub use domain::{REGION_EDGE, Region, RegionError, RingName};
pub mod boolean;
pub mod density;
pub use density::{Density, DensityError, Gaussian, line_integral};
