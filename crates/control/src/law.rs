//! Control laws: from a state to raw directions of motion (before the gains).

use gvcover_geometry::{Coord, Density, Region, Tolerance};
use gvcover_partition::Evaluation;

use crate::{ControlError, PtzGradient, Swarm, centroid_direction, disk_gradient, ptz_gradient};

/// Raw directions of motion, one per agent in input order, before the gains are applied.
#[derive(Debug, Clone, PartialEq)]
pub enum Velocities {
    /// For PTZ cameras: one direction per state component.
    Ptz(Vec<PtzGradient>),
    /// For disk sensors: a ground direction.
    Disk(Vec<Coord<f64>>),
}

impl Velocities {
    /// The number of agents.
    pub fn len(&self) -> usize {
        match self {
            Velocities::Ptz(v) => v.len(),
            Velocities::Disk(v) => v.len(),
        }
    }

    /// Whether there are no agents.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A control law: a pure function from the state to directions of motion.
pub trait ControlLaw: Send + Sync {
    /// The law's name, as scenario files spell it.
    fn name(&self) -> &'static str;

    /// The directions for `swarm` over `region` with importance `density`.
    fn velocities(
        &self,
        region: &Region,
        density: &Density,
        swarm: &Swarm,
        tol: &Tolerance,
    ) -> Result<Velocities, ControlError>;

    /// The same, given the state's evaluation (from `evaluate_ptz` / `evaluate_disk` with the same
    /// tolerance), which a law may reuse to save work. The default ignores it.
    fn velocities_evaluated(
        &self,
        region: &Region,
        density: &Density,
        swarm: &Swarm,
        evaluation: &Evaluation,
        tol: &Tolerance,
    ) -> Result<Velocities, ControlError> {
        let _ = evaluation;
        self.velocities(region, density, swarm, tol)
    }
}

/// Gradient ascent on `H` ([`docs/model.md` §8](https://github.com/gvcover/gvcover/blob/main/docs/model.md#8-control-eqs-30-37-notes-6-7)): [`ptz_gradient`] or [`disk_gradient`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct GradientLaw;

impl ControlLaw for GradientLaw {
    fn name(&self) -> &'static str {
        "gradient"
    }

    fn velocities(
        &self,
        region: &Region,
        density: &Density,
        swarm: &Swarm,
        tol: &Tolerance,
    ) -> Result<Velocities, ControlError> {
        Ok(match swarm {
            Swarm::Ptz { camera, agents } => {
                Velocities::Ptz(ptz_gradient(region, density, camera, agents, tol)?)
            }
            Swarm::Disk { partition, agents } => {
                Velocities::Disk(disk_gradient(region, density, agents, *partition, tol)?)
            }
        })
    }

    fn velocities_evaluated(
        &self,
        region: &Region,
        density: &Density,
        swarm: &Swarm,
        evaluation: &Evaluation,
        tol: &Tolerance,
    ) -> Result<Velocities, ControlError> {
        match swarm {
            Swarm::Ptz { camera, agents } => Ok(Velocities::Ptz(crate::ptz_gradient_with(
                region, density, camera, agents, evaluation, tol,
            )?)),
            Swarm::Disk { partition, agents } if evaluation.gv_cells.len() == agents.len() => {
                crate::disk::check_agents(agents)?;
                Ok(Velocities::Disk(crate::disk_gradient_with_cells(
                    region,
                    density,
                    agents,
                    *partition,
                    &evaluation.gv_cells,
                    tol,
                )))
            }
            Swarm::Disk { .. } => self.velocities(region, density, swarm, tol),
        }
    }
}

/// Disk sensors move toward the `φ`-weighted centroid of their cell within `Ω` (Section 5.1):
/// [`centroid_direction`]. Not defined for PTZ cameras.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CentroidLaw;

impl ControlLaw for CentroidLaw {
    fn name(&self) -> &'static str {
        "centroid"
    }

    fn velocities(
        &self,
        region: &Region,
        density: &Density,
        swarm: &Swarm,
        tol: &Tolerance,
    ) -> Result<Velocities, ControlError> {
        match swarm {
            Swarm::Ptz { .. } => Err(ControlError::UnsupportedLaw {
                law: "centroid",
                sensor: "PTZ",
            }),
            Swarm::Disk { partition, agents } => Ok(Velocities::Disk(centroid_direction(
                region, density, agents, *partition, tol,
            )?)),
        }
    }

    /// Reuses the evaluation's cells within `Ω` (the same cells [`centroid_direction`] would
    /// compute) instead of partitioning again.
    fn velocities_evaluated(
        &self,
        region: &Region,
        density: &Density,
        swarm: &Swarm,
        evaluation: &Evaluation,
        tol: &Tolerance,
    ) -> Result<Velocities, ControlError> {
        match swarm {
            Swarm::Disk { agents, .. } if evaluation.agents.len() == agents.len() => {
                crate::disk::check_agents(agents)?;
                Ok(Velocities::Disk(crate::centroid::centroid_direction_in(
                    density,
                    agents,
                    evaluation.agents.iter().map(|r| &r.cell),
                )))
            }
            _ => self.velocities(region, density, swarm, tol),
        }
    }
}

/// The law named `name` (`"gradient"` or `"centroid"`), `None` for any other name.
pub fn law_by_name(name: &str) -> Option<Box<dyn ControlLaw>> {
    match name {
        "gradient" => Some(Box::new(GradientLaw)),
        "centroid" => Some(Box::new(CentroidLaw)),
        _ => None,
    }
}
