//! Control laws: from a state to raw directions of motion (before the gains).

use gvcover_geometry::{Coord, Density, Region, Tolerance};
use gvcover_partition::{Evaluation, Retain};

use crate::{ControlError, PtzGradient, Swarm, centroid_direction, disk_gradient, ptz_gradient};

/// Raw directions of motion, one per agent in input order, before the gains are applied.
///
/// What a [`ControlLaw`] returns, and what [`Stepper::step_with`](crate::Stepper::step_with)
/// takes in place of the law's (an example there).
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
///
/// The [`Stepper`](crate::Stepper) calls it after every step and moves each agent by
/// `dt · K ⊙ v`. A law of your own needs only [`name`](Self::name) and
/// [`velocities`](Self::velocities):
///
/// ```
/// use gvcover_control::prelude::*;
///
/// /// Every agent heads east at 1 m/s (before the gains).
/// struct East;
///
/// impl ControlLaw for East {
///     fn name(&self) -> &'static str {
///         "east"
///     }
///     fn velocities(&self, _: &Region, _: &Density, swarm: &Swarm, _: &Tolerance) -> Result<Velocities, ControlError> {
///         Ok(Velocities::Disk(vec![Coord { x: 1.0, y: 0.0 }; swarm.len()]))
///     }
/// }
///
/// let region = Region::rect([0.0, 0.0], [4.0, 4.0]).unwrap();
/// let tol = Tolerance::for_region(&region);
/// let swarm = Swarm::disk(DiskPartitionKind::Gv, vec![DiskAgent::new([1.0, 1.0], 0.5, 0.0)]);
/// let gains = Gains { xy: 0.5, ..Gains::default() };
/// let config = StepperConfig { dt_s: 0.2, gains, ..StepperConfig::default() };
/// let mut stepper = Stepper::new(region, Density::Uniform, swarm, Box::new(East), config, tol).unwrap();
/// for _ in 0..10 {
///     stepper.step().unwrap();
/// }
/// // Ten steps of 0.2 s × 0.5 × 1 m/s.
/// assert!((stepper.swarm().disk_agents().unwrap()[0].q.x - 2.0).abs() < 1e-12);
/// assert_eq!(stepper.law().name(), "east");
/// ```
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

    /// The evaluation of `swarm` (as [`crate::evaluate_swarm`] gives it, keeping what `retain`
    /// says) and the directions there together, for a law that computes them in one pass;
    /// `None`, the default, when it does not (the caller evaluates, then asks
    /// [`velocities_evaluated`](Self::velocities_evaluated)). Both must be those of the two
    /// calls bit for bit. [`GradientLaw`] does it for disk swarms: each covered cell's gradient
    /// terms are taken as the cell is made, and the cells need not be kept.
    fn evaluate_with_velocities(
        &self,
        region: &Region,
        density: &Density,
        swarm: &Swarm,
        tol: &Tolerance,
        retain: Retain,
    ) -> Option<Result<(Evaluation, Velocities), ControlError>> {
        let _ = (region, density, swarm, tol, retain);
        None
    }
}

/// Gradient ascent on `H` ([`docs/model.md` §8](https://github.com/gvcover/gvcover/blob/main/docs/model.md#8-control-eqs-30-37-notes-6-7)): [`ptz_gradient`] or [`disk_gradient`].
///
/// ```
/// use gvcover_control::prelude::*;
/// // A disk of radius 0.5 whose centre is 0.2 m inside the square's left side: H is the area of
/// // the disk within Ω, and moving right by dx adds the chord 2 sqrt(0.5² − 0.2²) times dx.
/// let region = Region::rect([0.0, 0.0], [4.0, 4.0]).unwrap();
/// let tol = Tolerance::for_region(&region);
/// let swarm = Swarm::disk(DiskPartitionKind::Gv, vec![DiskAgent::new([0.2, 2.0], 0.5, 0.0)]);
/// let v = GradientLaw.velocities(&region, &Density::Uniform, &swarm, &tol).unwrap();
/// let Velocities::Disk(v) = v else { panic!("a disk swarm gets ground directions") };
/// assert!((v[0].x - 2.0 * 0.21f64.sqrt()).abs() < 1e-6, "{}", v[0].x);
/// assert!(v[0].y.abs() < 1e-6);
/// ```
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
            Swarm::Disk { partition, agents } if evaluation.covered_cells.len() == agents.len() => {
                crate::disk::check_agents(agents)?;
                Ok(Velocities::Disk(crate::disk_gradient_with_cells(
                    region,
                    density,
                    agents,
                    *partition,
                    &evaluation.covered_cells,
                    tol,
                )))
            }
            Swarm::Disk { .. } => self.velocities(region, density, swarm, tol),
        }
    }

    fn evaluate_with_velocities(
        &self,
        region: &Region,
        density: &Density,
        swarm: &Swarm,
        tol: &Tolerance,
        retain: Retain,
    ) -> Option<Result<(Evaluation, Velocities), ControlError>> {
        let Swarm::Disk { partition, agents } = swarm else {
            return None;
        };
        Some(
            crate::evaluate_disk_with_gradient(region, density, agents, *partition, tol, retain)
                .map(|(e, g)| (e, Velocities::Disk(g))),
        )
    }
}

/// Disk sensors move toward the `φ`-weighted centroid of their cell within `Ω` (Section 5.1):
/// [`centroid_direction`]. Not defined for PTZ cameras.
///
/// ```
/// use gvcover_control::prelude::*;
/// // Alone in the square, the agent's cell is all of it: the direction points at (2, 2).
/// let region = Region::rect([0.0, 0.0], [4.0, 4.0]).unwrap();
/// let tol = Tolerance::for_region(&region);
/// let swarm = Swarm::disk(DiskPartitionKind::Gv, vec![DiskAgent::new([1.0, 0.5], 0.5, 0.0)]);
/// let v = CentroidLaw.velocities(&region, &Density::Uniform, &swarm, &tol).unwrap();
/// let Velocities::Disk(v) = v else { panic!("a disk swarm gets ground directions") };
/// assert!((v[0].x - 1.0).abs() < 1e-12 && (v[0].y - 1.5).abs() < 1e-12);
/// // PTZ cameras have no cells of their own to move into.
/// let ptz = Swarm::ptz(PtzCamera::new(PtzLimits::paper()), vec![]);
/// assert!(CentroidLaw.velocities(&region, &Density::Uniform, &ptz, &tol).is_err());
/// ```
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
///
/// ```
/// use gvcover_control::law_by_name;
/// assert_eq!(law_by_name("centroid").unwrap().name(), "centroid");
/// assert!(law_by_name("lloyd").is_none());
/// ```
pub fn law_by_name(name: &str) -> Option<Box<dyn ControlLaw>> {
    match name {
        "gradient" => Some(Box::new(GradientLaw)),
        "centroid" => Some(Box::new(CentroidLaw)),
        _ => None,
    }
}
