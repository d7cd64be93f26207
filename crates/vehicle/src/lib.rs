//! Quadrotor flight for gvcover: each UAV flies from planned set-point to planned set-point as
//! a rigid body under a geometric tracking controller, so the position error of the paper's
//! Figs. 11, 13 and 15 can be computed rather than assumed.
//!
//! - [`params`]: the vehicle's mass, inertia, gravity and actuator limits (default: the
//!   Crazyflie 2.0 nano-quadrotor);
//! - [`dynamics`]: the state and the rigid-body equations of motion (world `z` up);
//! - [`controller`]: the geometric tracking controller on SE(3) of Lee, Leok and McClamroch
//!   (CDC 2010), with analytic feed-forward angular velocity and acceleration;
//! - [`reference`](mod@reference): quintic references between set-points under speed and acceleration caps;
//! - [`integrator`]: fixed-step RK4 with zero-order hold and projection onto SO(3);
//! - [`tracker`]: one vehicle following the planner's set-points, one coverage step at a time;
//! - [`error`]: the typed errors for invalid parameters.
//!
//! It depends on no other gvcover crate and knows nothing of coverage: set-points in,
//! positions and tracking errors out. No I/O and no clock: time is the simulated time.

/// The linear-algebra crate of the API (`Vector3`, `Matrix3`, `Rotation3`), re-exported so
/// callers use the same version.
pub use nalgebra;

pub mod error;
pub use error::VehicleError;

pub mod params;
pub use params::VehicleParams;

pub mod dynamics;
pub use dynamics::{Input, State, StateRates, hat, rates, vee};

pub mod controller;
pub use controller::{ControlOutput, TrackingGains, geometric_control};

pub mod reference;
pub use reference::{Quintic, ReferenceLimits, ReferencePoint};

pub mod integrator;
pub use integrator::{project_to_so3, rk4_step};

pub mod tracker;
pub use tracker::{TrackStep, Tracker, TrackerConfig};

/// The crate README's example, run as a doc test (so the README shown on crates.io compiles).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeExample;
