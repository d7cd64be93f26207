//! Evaluating a scenario's configuration: the partition, the objective `H` and the coverage figures.

use gvcover_control::{ControlError, disk_gradient, ptz_gradient};
use gvcover_geometry::Tolerance;
use gvcover_partition::{Evaluation, PartitionError, evaluate_disk, evaluate_ptz};
use thiserror::Error;

use crate::{GradientEntry, Scenario, Swarm};

/// Why a valid scenario could not be evaluated. A valid scenario should always evaluate, so this
/// is an internal error (a bug), not a problem with the input.
#[derive(Debug, Error)]
pub enum EvaluateError {
    /// The partition refused an agent that validation accepted. Remedy: report it as a bug, with
    /// the scenario file.
    #[error("evaluating the partition failed")]
    Partition(#[source] PartitionError),
    /// The gradient failed on a state validation accepted: a bug. Remedy: report it, with the
    /// scenario file.
    #[error("computing the gradient failed")]
    Gradient(#[source] ControlError),
}

/// Evaluates the scenario's agents where they stand: PTZ cameras with the quality partition, disk
/// sensors with GV or Voronoi cells, with the tolerances of [`Tolerance::for_extent`] for the
/// region's extent.
pub fn evaluate(scenario: &Scenario) -> Result<Evaluation, EvaluateError> {
    let region = scenario.region();
    let tol = Tolerance::for_extent(region.extent());
    let result = match scenario.swarm() {
        Swarm::Ptz { camera, agents } => {
            evaluate_ptz(region, scenario.density(), camera, agents, &tol)
        }
        Swarm::Disk { partition, agents } => {
            evaluate_disk(region, scenario.density(), agents, *partition, &tol)
        }
    };
    result.map_err(EvaluateError::Partition)
}

/// `∂H/∂ξ` of every agent where it stands (the law-independent gradient of Eq. 30: six components
/// for PTZ cameras, the ground position for disk sensors).
pub fn gradients(scenario: &Scenario) -> Result<Vec<GradientEntry>, EvaluateError> {
    let region = scenario.region();
    let tol = Tolerance::for_extent(region.extent());
    let density = scenario.density();
    match scenario.swarm() {
        Swarm::Ptz { camera, agents } => Ok(ptz_gradient(region, density, camera, agents, &tol)
            .map_err(EvaluateError::Gradient)?
            .into_iter()
            .map(|g| GradientEntry::Ptz {
                x: g.x,
                y: g.y,
                z: g.z,
                pan: g.pan,
                tilt: g.tilt,
                zoom: g.zoom,
            })
            .collect()),
        Swarm::Disk { partition, agents } => {
            Ok(disk_gradient(region, density, agents, *partition, &tol)
                .map_err(EvaluateError::Gradient)?
                .into_iter()
                .map(|g| GradientEntry::Disk { x: g.x, y: g.y })
                .collect())
        }
    }
}

/// Why [`eval_report`] failed: a valid scenario should always evaluate, so either is a bug.
#[derive(Debug, Error)]
pub enum EvalReportError {
    /// The evaluation or the gradient failed.
    #[error(transparent)]
    Evaluate(#[from] EvaluateError),
    /// The result could not be reported (a non-finite number).
    #[error(transparent)]
    Report(#[from] crate::ReportError),
}

/// The report `gvcover eval` prints for `scenario`: the evaluation with every agent's gradient.
/// `gvcover eval --json` and the explorer's `POST /evaluate` both print its
/// [`to_json`](crate::Report::to_json).
pub fn eval_report(scenario: &Scenario) -> Result<crate::Report, EvalReportError> {
    let evaluation = evaluate(scenario)?;
    let gradient = gradients(scenario)?;
    Ok(crate::Report::new(scenario, &evaluation)?.with_gradients(gradient)?)
}
