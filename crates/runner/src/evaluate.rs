//! Evaluating a scenario's configuration: the partition, the objective `H` and the coverage figures.

use gvcover_control::{
    ControlError, ControlLaw, GradientLaw, Velocities, disk_gradient, ptz_gradient,
};
use gvcover_geometry::Tolerance;
use gvcover_partition::{
    Evaluation, PartitionError, Retain, evaluate_disk_retaining, evaluate_ptz,
};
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
/// region's extent. The evaluation keeps what [`gradients_with`] reads.
pub fn evaluate(scenario: &Scenario) -> Result<Evaluation, EvaluateError> {
    evaluate_retaining(scenario, Retain::ForGradient)
}

/// [`evaluate()`], keeping of a disk swarm's cells what `retain` says: [`Retain::ReportsOnly`]
/// for figures and reports alone (`gvcover eval`'s table), which measures every covered cell as
/// it is made and keeps none (at 100,000 agents, about 1 GB less). PTZ evaluations keep no cells.
pub fn evaluate_retaining(
    scenario: &Scenario,
    retain: Retain,
) -> Result<Evaluation, EvaluateError> {
    let region = scenario.region();
    let tol = Tolerance::for_extent(region.extent());
    let result = match scenario.swarm() {
        Swarm::Ptz { camera, agents } => {
            evaluate_ptz(region, scenario.density(), camera, agents, &tol)
        }
        Swarm::Disk { partition, agents } => {
            evaluate_disk_retaining(region, scenario.density(), agents, *partition, &tol, retain)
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
    let velocities = match scenario.swarm() {
        Swarm::Ptz { camera, agents } => Velocities::Ptz(
            ptz_gradient(region, density, camera, agents, &tol).map_err(EvaluateError::Gradient)?,
        ),
        Swarm::Disk { partition, agents } => Velocities::Disk(
            disk_gradient(region, density, agents, *partition, &tol)
                .map_err(EvaluateError::Gradient)?,
        ),
    };
    Ok(entries(velocities))
}

/// [`gradients`] from the evaluation of the same scenario ([`evaluate()`]): its cells (its ties
/// and measures for PTZ cameras, its tagged GV or Voronoi cells for disk sensors) are reused, so
/// an evaluation with its gradient partitions once. The result is the same as [`gradients`], bit
/// for bit.
pub fn gradients_with(
    scenario: &Scenario,
    evaluation: &Evaluation,
) -> Result<Vec<GradientEntry>, EvaluateError> {
    let velocities = GradientLaw
        .velocities_evaluated(
            scenario.region(),
            scenario.density(),
            scenario.swarm(),
            evaluation,
            &evaluation.tolerance,
        )
        .map_err(EvaluateError::Gradient)?;
    Ok(entries(velocities))
}

/// The evaluation of the scenario and every agent's gradient, in one pass for disk sensors
/// (`gvcover_control::evaluate_disk_with_gradient`: each covered cell's terms taken as it is made,
/// none kept), an evaluation and then [`gradients_with`] for PTZ cameras. The same results as
/// [`evaluate()`] and [`gradients_with`] bit for bit, but for the evaluation's lists of cells,
/// which it does not keep ([`Retain::ReportsOnly`]): at 100,000 disk agents about 1 GB less.
pub fn evaluate_with_gradients(
    scenario: &Scenario,
) -> Result<(Evaluation, Vec<GradientEntry>), EvaluateError> {
    let region = scenario.region();
    let tol = Tolerance::for_extent(region.extent());
    match GradientLaw.evaluate_with_velocities(
        region,
        scenario.density(),
        scenario.swarm(),
        &tol,
        Retain::ReportsOnly,
    ) {
        Some(result) => {
            let (evaluation, velocities) = result.map_err(|e| match e {
                ControlError::Partition(p) => EvaluateError::Partition(p),
                other => EvaluateError::Gradient(other),
            })?;
            Ok((evaluation, entries(velocities)))
        }
        None => {
            let evaluation = evaluate(scenario)?;
            let gradient = gradients_with(scenario, &evaluation)?;
            Ok((evaluation, gradient))
        }
    }
}

/// The report's entries of gradients.
fn entries(velocities: Velocities) -> Vec<GradientEntry> {
    match velocities {
        Velocities::Ptz(g) => g
            .into_iter()
            .map(|g| GradientEntry::Ptz {
                x: g.x,
                y: g.y,
                z: g.z,
                pan: g.pan,
                tilt: g.tilt,
                zoom: g.zoom,
            })
            .collect(),
        Velocities::Disk(g) => g
            .into_iter()
            .map(|g| GradientEntry::Disk { x: g.x, y: g.y })
            .collect(),
    }
}

/// Why [`eval_json`] failed: a valid scenario should always evaluate, so either is a bug.
#[derive(Debug, Error)]
pub enum EvalReportError {
    /// The evaluation or the gradient failed.
    #[error(transparent)]
    Evaluate(#[from] EvaluateError),
    /// The result could not be reported (a non-finite number).
    #[error(transparent)]
    Report(#[from] crate::ReportError),
}

/// The JSON document `gvcover eval --json` prints for `scenario` (with the default
/// `--geometry all`), without the final newline: the evaluation with every agent's gradient,
/// computed in the evaluation's pass ([`evaluate_with_gradients`]). The explorer's
/// `POST /evaluate` answers with it.
pub fn eval_json(scenario: &Scenario) -> Result<String, EvalReportError> {
    let (evaluation, gradient) = evaluate_with_gradients(scenario)?;
    Ok(crate::Report::new(scenario, &evaluation)?
        .with_gradients(gradient)?
        .with_geometry(crate::Geometry::All)
        .to_json()?)
}
