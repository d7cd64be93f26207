//! Sensor models for gvcover: one agent's state in, its footprint, guaranteed footprint and
//! coverage quality out.
//!
//! **What it does.** The pan-tilt-zoom (PTZ) camera of the paper's Section 2.1: its ground
//! footprint, an ellipse (Eqs. 2-6, with the sign typos corrected; [`footprint`]); the footprint it
//! is *guaranteed* to see whatever its true position within a horizontal disk of radius `r^q` and
//! a vertical interval `±r^z` ([`guaranteed_footprint`], Eqs. 8-13), with the paper's erosion or
//! the exact one ([`ErosionMode`]); its coverage quality `f` (Eq. 25, [`quality()`]); and the disk
//! sensor of Section 3 ([`DiskAgent`], Eq. 10). Undefined states (outside the camera's limits,
//! `|h| + δ ≥ 90°`, non-finite numbers, negative radii) are [`SensingError`]s, never clamped.
//!
//! **What it does not.** It knows no neighbours: partitions among several agents are in
//! `gvcover-partition`. It depends only on `gvcover-geometry`. The equations as implemented are
//! in the repository's `docs/model.md`.
//!
//! # Quick start
//!
//! ```
//! use gvcover_sensing::prelude::*;
//!
//! // The paper's Section 5.2 camera: z ∈ [0.3, 2.3] m, |h| ≤ 30°, δ ∈ [15°, 35°].
//! let camera = PtzCamera::new(PtzLimits::paper());
//! let pose = PtzPose::from_degrees([3.0, 3.0, 1.0], 45.0, 20.0, 25.0);
//! let u = Uncertainty::new(0.05, 0.05);
//! let tol = Tolerance::for_extent(6.0);
//!
//! let nominal = footprint(&pose, camera.footprint).unwrap();
//! let guaranteed = guaranteed_footprint(&camera, &pose, &u, &tol).unwrap();
//! assert!(guaranteed.polygon.area() < std::f64::consts::PI * nominal.a * nominal.b);
//! let f = quality(&camera.limits, &pose, &u).unwrap();
//! assert!(f > 0.0 && f < 1.0);
//!
//! // Outside the limits is an error, not an extrapolated quality.
//! let too_high = PtzPose::from_degrees([3.0, 3.0, 50.0], 0.0, 0.0, 25.0);
//! assert!(quality(&camera.limits, &too_high, &u).is_err());
//! ```
//!
//! More in `examples/` (`cargo run -p gvcover-sensing --example footprints`).
//!
//! # Index
//!
//! **PTZ cameras**
//! - [`PtzCamera`]: limits plus the two modelling choices ([`FootprintModel`], [`ErosionMode`]).
//! - [`PtzLimits`]: the state limits (Eq. 7); [`PtzLimits::paper`], [`PtzLimits::from_degrees`],
//!   [`PtzLimits::check`].
//! - [`PtzPose`]: one camera's state; [`PtzPose::from_degrees`].
//! - [`footprint`], [`footprint_at`]: the nominal footprint ellipse; [`check_pose`].
//! - [`guaranteed_footprint`] → [`GuaranteedFootprint`] under an [`Uncertainty`].
//! - [`quality()`], [`quality_gradient`]: the coverage quality and its derivatives.
//!
//! **Disk sensors**: [`DiskAgent`] (with [`DiskAgent::guaranteed_disk`]),
//! [`disk_guaranteed_footprint`].
//!
//! **Exact erosion**: [`InnerParallelEllipse`] (the inner parallel set of an ellipse),
//! [`nearest_on_ellipse`].
//!
//! **Containment**: [`margin_in_ellipse`], how deep a set of points lies in an ellipse (the exact
//! check of `gvcover verify`).
//!
//! **Errors**: [`SensingError`].

pub use gvcover_geometry;

pub mod error;
#[doc(inline)]
pub use error::SensingError;

pub mod ptz;
#[doc(inline)]
pub use ptz::{FootprintModel, PtzCamera, PtzLimits, PtzPose, check_pose, footprint, footprint_at};

pub mod guaranteed;
#[doc(inline)]
pub use guaranteed::{
    ErosionMode, FootprintShape, GuaranteedFootprint, Uncertainty, guaranteed_footprint,
};

pub mod nearest;
#[doc(inline)]
pub use nearest::{NearestPoint, nearest_on_ellipse};

pub mod parallel;
#[doc(inline)]
pub use parallel::InnerParallelEllipse;

pub mod containment;
#[doc(inline)]
pub use containment::{Margin, margin_in_ellipse};

pub mod disk;
#[doc(inline)]
pub use disk::{DiskAgent, disk_guaranteed_footprint};

pub mod quality;
#[doc(inline)]
pub use quality::{QualityGradient, quality, quality_gradient};

/// Everything a user of the sensor models needs, in one import (the geometry prelude included):
/// `use gvcover_sensing::prelude::*;`.
pub mod prelude {
    pub use crate::{
        DiskAgent, ErosionMode, FootprintModel, GuaranteedFootprint, PtzCamera, PtzLimits, PtzPose,
        SensingError, Uncertainty, footprint, guaranteed_footprint, quality,
    };
    pub use gvcover_geometry::prelude::*;
}

/// The crate README's example, run as a doc test (so the README shown on crates.io compiles).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeExample;
