//! Sensor models for gvcover: one agent's state in, its footprint, guaranteed footprint and
//! coverage quality out.
//!
//! - [`ptz`]: the pan-tilt-zoom camera of Section 2.1 (Eqs. 2-6), with the paper's footprint
//!   approximation or the exact cone section;
//! - [`guaranteed`]: the footprint guaranteed under horizontal and vertical position uncertainty
//!   (Eqs. 8-13), with the paper's semi-axis shrinking or the exact erosion;
//! - [`disk`]: the disk sensor of Section 3 (Eq. 10);
//! - [`quality`](mod@quality): the coverage quality `f` (Eq. 25);
//! - [`containment`]: how deep a guaranteed footprint lies in a true footprint (the check of
//!   `gvcover verify`).
//!
//! It depends only on `gvcover-geometry`, and it knows no neighbours: partitions live in
//! `gvcover-partition`.

pub mod error;
pub use error::SensingError;

pub mod ptz;
pub use ptz::{FootprintModel, PtzCamera, PtzLimits, PtzPose, check_pose, footprint, footprint_at};

pub mod guaranteed;
pub use guaranteed::{
    ErosionMode, FootprintShape, GuaranteedFootprint, Uncertainty, guaranteed_footprint,
};

pub mod nearest;
pub use nearest::{NearestPoint, nearest_on_ellipse};

pub mod parallel;
pub use parallel::InnerParallelEllipse;

pub mod containment;
pub use containment::{Margin, margin_in_ellipse};

pub mod disk;
pub use disk::{DiskAgent, disk_guaranteed_footprint};

pub mod quality;
pub use quality::{QualityGradient, quality, quality_gradient};
