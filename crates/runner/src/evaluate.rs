//! Evaluating a scenario's configuration: the partition, the objective `H` and the coverage figures.

use gvcover_geometry::Tolerance;
use gvcover_partition::{Evaluation, PartitionError, evaluate_disk, evaluate_ptz};
use thiserror::Error;

use crate::{Scenario, Swarm};

/// Why a valid scenario could not be evaluated. A valid scenario should always evaluate, so this
/// is an internal error (a bug), not a problem with the input.
#[derive(Debug, Error)]
pub enum EvaluateError {
    /// The partition refused an agent that validation accepted. Remedy: report it as a bug, with
    /// the scenario file.
    #[error("evaluating the partition failed")]
    Partition(#[source] PartitionError),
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
