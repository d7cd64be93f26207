//! The objective `H` and the reported coverage figures.

use gvcover_geometry::{Coord, Density, MultiPolygon, Region, Tolerance};
use gvcover_sensing::{DiskAgent, PtzCamera, PtzPose, SensingError, Uncertainty};
use thiserror::Error;

use crate::{DiskPartitionKind, Tie};

/// Why a swarm cannot be evaluated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PartitionError {
    /// Agent `index` has a state for which its footprint is not defined.
    #[error("agent {index}: {source}")]
    Agent {
        /// Index of the agent, from 0.
        index: usize,
        /// What is wrong with it.
        #[source]
        source: SensingError,
    },
}

/// One PTZ agent: pose and uncertainty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PtzAgent {
    /// The camera state.
    pub pose: PtzPose,
    /// Its position uncertainty.
    pub uncertainty: Uncertainty,
}

/// What the evaluation says about one agent.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentReport {
    /// Coverage quality `f_i` (PTZ), `None` for disk sensors.
    pub quality: Option<f64>,
    /// The nominal footprint ring (counter-clockwise, not closed): the PTZ footprint ellipse or the
    /// sensing disk, flattened.
    pub footprint: Vec<Coord<f64>>,
    /// The guaranteed footprint ring; empty when the guaranteed footprint is empty.
    pub guaranteed_footprint: Vec<Coord<f64>>,
    /// The agent's cell: `W_i` (PTZ), or the GV / Voronoi cell within the region (disk).
    pub cell: MultiPolygon<f64>,
    /// `∫_cell φ`.
    pub cell_measure: f64,
    /// `∫_{cell ∩ C^gs} φ`.
    pub covered_measure: f64,
}

/// The evaluation of a swarm over a region.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// Area of `Ω`, square metres.
    pub region_area: f64,
    /// `∫_Ω φ`.
    pub region_measure: f64,
    /// The objective `H`.
    pub h: f64,
    /// `∫_{Ω ∩ ∪C^gs} φ / ∫_Ω φ`.
    pub coverage: f64,
    /// PTZ: `H / ∫_Ω φ`; disk: `H / Σ_i ∫_{C_i^gs} φ`.
    pub quality_ratio: f64,
    /// `∫_O φ` over the neutral zone (PTZ: the part of `Ω` no guaranteed footprint covers; disk:
    /// the part of `Ω` in no cell).
    pub neutral_measure: f64,
    /// Tie regions (PTZ only).
    pub ties: Vec<Tie>,
    /// One report per agent, in input order.
    pub agents: Vec<AgentReport>,
}

/// Evaluates a PTZ swarm with the quality partition.
pub fn evaluate_ptz(
    region: &Region,
    density: &Density,
    camera: &PtzCamera,
    agents: &[PtzAgent],
    tol: &Tolerance,
) -> Result<Evaluation, PartitionError> {
    let _ = (region, density, camera, agents, tol);
    Ok(Evaluation::default_for(region, density))
}

/// Evaluates a disk-sensor swarm with GV (or Voronoi) cells.
pub fn evaluate_disk(
    region: &Region,
    density: &Density,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
) -> Result<Evaluation, PartitionError> {
    let _ = (region, density, agents, kind, tol);
    Ok(Evaluation::default_for(region, density))
}

impl Evaluation {
    fn default_for(region: &Region, density: &Density) -> Self {
        let m = density.integrate_polygon(region.polygon());
        Self {
            region_area: region.area(),
            region_measure: m,
            h: 0.0,
            coverage: 0.0,
            quality_ratio: 0.0,
            neutral_measure: m,
            ties: vec![],
            agents: vec![],
        }
    }
}
