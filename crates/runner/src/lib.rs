//! The outside world of gvcover: scenario files, evaluation, reports, and the `gvcover` command.
//!
//! A scenario is a TOML file (format version 1) naming a region, a density, a sensor model, the
//! agents and, for simulations, the control settings. [`Scenario::load`] validates it into a typed
//! [`Scenario`], reporting every problem with its field path, line and column ([`ScenarioError`]);
//! [`evaluate()`] runs the partition of `gvcover-partition` on it; [`Report`] turns the result into
//! the JSON object or the table that `gvcover eval` prints.
//!
//! This is the only library of the workspace that reads files or knows about the terminal; it
//! holds no geometry or sensing model of its own.

// Scenario files.
pub mod scenario;
pub use scenario::{MAX_AGENTS, MAX_LENGTH_M, Scenario, Swarm, partition_name, sensor_name};
pub mod control;
pub use control::{ControlLaw, ControlSpec, Gains, STEP_MULTIPLE_REL_TOL};
pub use control::{GainScale, MotionLimits};
pub mod problem;
pub use problem::{Problem, ScenarioError};
pub use write::FINAL_AGENTS_CSV;
mod agents_csv;
mod format;
mod validate;
mod write;

// Evaluation and output.
pub mod evaluate;
pub use evaluate::{
    EvalReportError, EvaluateError, eval_json, evaluate, evaluate_retaining,
    evaluate_with_gradients, gradients, gradients_with,
};
pub mod report;
pub use report::{
    AgentEntry, Geometry, GradientEntry, Report, ReportError, TieEntry, UnknownGeometry,
};

// Simulation.
pub mod flight;
pub mod work;
pub use flight::FlightSummary;
pub mod failure;
pub mod output;
pub use failure::{FailedAgent, FailureEvent};
pub mod simulate;
pub use simulate::{Progress, RunError, RunFiles, RunOptions, RunSummary, run, run_with_progress};
pub mod session;
pub use session::{RunStats, Simulation, StateError};

// Checking the guarantee against sampled truth.
pub mod sampling;
pub use sampling::{Distribution, Rng};
pub mod verify;
pub use verify::{Verification, VerifyError, VerifyOptions, verify};

// Noisy localisation and limited communication in runs (issue 17, parts 2 and 4).
pub mod communication;
pub mod noise;
pub use communication::CommunicationSpec;
pub use noise::{NoiseSpec, SampledLocalisation, TrueCoverageError, true_coverage};

// Seeing a run: reading a run directory back, the replay page, the figures, the live explorer.
pub mod figures;
pub mod replay;
pub mod rundir;
pub mod serve;
pub mod views;
pub use replay::{ReplayError, ReplayInfo};
pub use rundir::{RunData, RunDirError, Trajectory};
pub use serve::{Explorer, ServeError, serve};
pub use views::{Views, ViewsError, write_views};
// Studies: sweeps over parameters and seeds.
pub mod sweep;
pub use sweep::{Sweep, SweepError};
// Mission export (issue 16).
pub mod camera;
pub use camera::CameraOptics;
pub mod export;
pub use export::{ExportError, ExportFormat, ExportOptions, export};

/// The crate README's example, run as a doc test (so the README shown on crates.io compiles).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeExample;

/// The unit tests' scratch directories: the integration tests' guard, one file for both.
#[cfg(test)]
#[path = "../tests/scratch.rs"]
#[allow(unreachable_pub)]
mod scratch;
