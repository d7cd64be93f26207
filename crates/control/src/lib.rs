//! Control for gvcover: the exact gradients of the coverage objective `H` and the commands built
//! from them.
//!
//! **What it does.** The gradient `∂H/∂ξ_i` of the PTZ objective with respect to every camera
//! state component — position, altitude, pan, tilt and zoom — tie regions included
//! ([`ptz_gradient`]); the gradient of the disk-sensor objective with GV or Voronoi cells
//! ([`disk_gradient`]); the centroidal direction of Section 5.1 ([`centroid_direction`]);
//! control laws that turn a state into directions ([`ControlLaw`]: [`GradientLaw`],
//! [`CentroidLaw`]); and an explicit stepper ([`Stepper`]) that applies gains, the step and the
//! state limits, with an optional monotone mode. Every gradient component is tested against
//! central finite differences of `H`.
//!
//! **What it does not.** It reads no files and no clock and prints nothing: the time of a run is
//! the number of steps times `dt`, and `gvcover-runner` owns the rest. Of the workspace it
//! depends on `gvcover-geometry`, `gvcover-sensing` and `gvcover-partition` (re-exported:
//! [`partition`]), whose preludes [`prelude`] includes. Degenerate input (empty guaranteed
//! footprints, empty cells, coincident agents) gives zero or finite gradients, never a panic.
//!
//! # Quick start: your own gradient loop
//!
//! ```
//! use gvcover_control::prelude::*;
//!
//! let region = Region::rect([0.0, 0.0], [6.0, 6.0]).unwrap();
//! let tol = Tolerance::for_region(&region);
//! let camera = PtzCamera::new(PtzLimits::paper());
//! let mut agents: Vec<PtzAgent> = [[1.0, 1.0], [1.0, 3.0], [1.0, 5.0]]
//!     .iter()
//!     .map(|&[x, y]| PtzAgent::new(PtzPose::from_degrees([x, y, 1.0], 0.0, 0.0, 20.0), Uncertainty::new(0.05, 0.05)))
//!     .collect();
//! let gains = Gains { xy: 0.25, z: 0.25, pan: 5e-4, tilt: 5e-4, zoom: 5e-4 };
//!
//! let h0 = evaluate_ptz(&region, &Density::Uniform, &camera, &agents, &tol).unwrap().h;
//! for _ in 0..20 {
//!     let ev = evaluate_ptz(&region, &Density::Uniform, &camera, &agents, &tol).unwrap();
//!     // ∂H/∂ξ reusing the evaluation's partition, then ξ ← ξ + dt K ∂H/∂ξ within the limits.
//!     let grad = ptz_gradient_with(&region, &Density::Uniform, &camera, &agents, &ev, &tol).unwrap();
//!     agents = advance_ptz(&camera, &agents, &grad, &gains, 0.2);
//! }
//! let h = evaluate_ptz(&region, &Density::Uniform, &camera, &agents, &tol).unwrap().h;
//! assert!(h > h0, "gradient ascent raises H: {h0} → {h}");
//! ```
//!
//! The same loop with the paper's law, the stepper and the monotone mode is
//! `Stepper::new(region, density, Swarm::ptz(camera, agents), Box::new(GradientLaw), config, tol)`
//! and `stepper.step()`; see `examples/gradient_loop.rs`
//! (`cargo run -p gvcover-control --example gradient_loop`).
//!
//! # Index
//!
//! **Gradients**
//! - [`ptz_gradient`], [`ptz_gradient_with`] (reusing an [`Evaluation`]) → [`PtzGradient`].
//! - [`disk_gradient`], [`disk_gradient_with_cells`] (reusing GV cells).
//! - [`centroid_direction`], [`weighted_centroid`]: the centroidal law's direction.
//! - [`jacobian`], [`arcs`]: the boundary-point Jacobians and arc integrals they are built from.
//!
//! **Laws and stepping**
//! - [`Swarm`]: PTZ cameras or disk sensors ([`Swarm::ptz`], [`Swarm::disk`]); [`Gains`].
//! - [`ControlLaw`] with [`GradientLaw`] and [`CentroidLaw`], by name with [`law_by_name`];
//!   [`Velocities`].
//! - [`Stepper`] with [`StepperConfig`] → [`StepReport`]; [`advance_ptz`], [`advance_disk`] and
//!   [`advance`] for one step of your own; [`evaluate_swarm`].
//!
//! - Physical limits of a step and the scale-free gains: [`MotionLimits`] ([`Stepper::with_limits`],
//!   [`advance_limited`]) and [`region_gains`]; no-fly zones: [`KeepIn`]
//!   ([`Stepper::with_keep_in_region`]); no collisions and the separation of overlapping
//!   disks: [`Collisions`] with [`OverlapPolicy`] ([`Stepper::with_collisions`]).
//!
//! - Noisy localisation: [`Localisation`] ([`Stepper::with_localisation`]); limited
//!   communication: [`LocalLaw`], [`local_views`], [`safe_range_m`].
//!
//! **Errors**: [`ControlError`].

pub use gvcover_partition as partition;

pub mod error;
#[doc(inline)]
pub use error::ControlError;

// Gradients.
pub mod jacobian;
#[doc(inline)]
pub use jacobian::{FootprintJacobian, NormalVelocityIntegral, STATE_DIM};
pub mod arcs;
pub mod ptz;
#[doc(inline)]
pub use ptz::{PtzGradient, eroded_footprints, ptz_gradient, ptz_gradient_with};
pub mod disk;
#[doc(inline)]
pub use disk::{disk_gradient, disk_gradient_with_cells, evaluate_disk_with_gradient};
pub mod centroid;
#[doc(inline)]
pub use centroid::{centroid_direction, weighted_centroid};

// Laws and stepping.
pub mod swarm;
#[doc(inline)]
pub use swarm::{Gains, Swarm};
pub mod law;
#[doc(inline)]
pub use law::{CentroidLaw, ControlLaw, GradientLaw, Velocities, law_by_name};
pub mod limits;
#[doc(inline)]
pub use limits::{MotionLimits, region_gains};
pub mod keep_in;
#[doc(inline)]
pub use keep_in::KeepIn;
pub mod collide;
#[doc(inline)]
pub use collide::{Collisions, OverlapPolicy, first_overlap};
pub mod localisation;
#[doc(inline)]
pub use localisation::Localisation;
pub mod local;
#[doc(inline)]
pub use local::{LocalLaw, LocalViews, local_views, safe_range_m};
pub mod stepper;
#[allow(deprecated)]
#[doc(inline)]
pub use stepper::{
    HORIZON_MARGIN_RAD, StepReport, Stepper, StepperConfig, advance, advance_disk, advance_limited,
    advance_ptz, evaluate, evaluate_swarm, evaluate_swarm_reusing,
};

#[doc(no_inline)]
pub use gvcover_partition::{Evaluation, PtzAgent};

/// Everything a control user needs, in one import (the partition, sensing and geometry preludes
/// included): `use gvcover_control::prelude::*;`.
pub mod prelude {
    pub use crate::{
        CentroidLaw, ControlError, ControlLaw, Gains, GradientLaw, PtzGradient, StepReport,
        Stepper, StepperConfig, Swarm, Velocities, advance_disk, advance_ptz, centroid_direction,
        disk_gradient, evaluate_swarm, law_by_name, ptz_gradient, ptz_gradient_with,
    };
    pub use gvcover_partition::prelude::*;
}

/// The crate README's example, run as a doc test (so the README shown on crates.io compiles).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeExample;
