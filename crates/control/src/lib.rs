//! Control for gvcover: gradients of the coverage objective and the commands built from them.
//!
//! What it does: the exact gradient `∂H/∂ξ_i` of the PTZ objective with respect to every camera
//! state component, tie regions included ([`ptz`]); the gradient of the disk-sensor objective with
//! GV or Voronoi cells ([`disk`]); the centroidal direction of Section 5.1 ([`centroid`]); control
//! laws that turn a state into directions ([`law`]); and an explicit stepper that applies gains,
//! steps and the state limits ([`stepper`]), with the physical limits of a step and the scale-free
//! form of the gains in [`limits`]. The Jacobians of footprint boundary points are in
//! [`jacobian`], the arc integrals with piecewise-constant weights in [`arcs`].
//!
//! What it does not: it reads no files and no clock and prints nothing; the time of a run is the
//! number of steps times `dt`, and the runner owns everything else. Of the workspace it depends on
//! `gvcover-geometry`, `gvcover-sensing` and `gvcover-partition` only (and on `thiserror` and
//! `rayon`, whose parallel maps over agents keep the input order, so results are deterministic).
//! Degenerate input (empty guaranteed footprints, empty cells, coincident agents) gives zero or
//! finite gradients, never a panic.

pub mod error;
pub use error::ControlError;

// Gradients.
pub mod jacobian;
pub use jacobian::{FootprintJacobian, NormalVelocityIntegral, STATE_DIM};
pub mod arcs;
pub mod ptz;
pub use ptz::{PtzGradient, eroded_footprints, ptz_gradient, ptz_gradient_with};
pub mod disk;
pub use disk::{disk_gradient, disk_gradient_with_cells};
pub mod centroid;
pub use centroid::{centroid_direction, weighted_centroid};

// Laws and stepping.
pub mod swarm;
pub use swarm::{Gains, Swarm};
pub mod law;
pub use law::{CentroidLaw, ControlLaw, GradientLaw, Velocities, law_by_name};
pub mod limits;
pub use limits::{MotionLimits, region_gains};
pub mod keep_in;
pub use keep_in::KeepIn;
pub mod stepper;
pub use stepper::{
    HORIZON_MARGIN_RAD, StepReport, Stepper, StepperConfig, advance, advance_limited, evaluate,
};
