//! The objective `H` and the reported coverage figures.

use gvcover_geometry::{
    Coord, CurveId, CurvedPolygon, Density, LineString, MultiPolygon, Polygon, Region, Tolerance,
    flattened_ring,
};
use gvcover_sensing::{
    DiskAgent, PtzCamera, PtzPose, SensingError, Uncertainty, footprint, guaranteed_footprint,
    quality,
};
use rayon::prelude::*;
use thiserror::Error;

use crate::{DiskPartitionKind, Footprint, Tie};

/// Why a swarm cannot be evaluated.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PartitionError {
    /// Agent `index` has a state for which its footprint or quality is not defined: non-finite
    /// values, a pose outside the camera's limits, negative radii. Remedy: fix that agent; the
    /// source says what is wrong with it.
    #[error("agent {index} has an invalid state")]
    Agent {
        /// Index of the agent, from 0.
        index: usize,
        /// What is wrong with it.
        #[source]
        source: SensingError,
    },
    /// The quality partition was given a different number of footprints and qualities. Remedy:
    /// give one quality per footprint.
    #[error("{footprints} footprints but {qualities} qualities: give one quality per footprint")]
    LengthMismatch {
        /// Number of footprints.
        footprints: usize,
        /// Number of qualities.
        qualities: usize,
    },
    /// A quality handed to the quality partition is not a number in `[0, 1]`. Remedy: compute it
    /// with `gvcover_sensing::quality`.
    #[error("agent {index}: quality {value} must be a number in [0, 1]")]
    InvalidQuality {
        /// Index of the agent, from 0.
        index: usize,
        /// The quality.
        value: f64,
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

impl PtzAgent {
    /// An agent with this pose and uncertainty.
    ///
    /// ```
    /// use gvcover_partition::prelude::*;
    /// let a = PtzAgent::new(PtzPose::from_degrees([1.0, 1.0, 0.5], 0.0, 0.0, 20.0), Uncertainty::new(0.05, 0.05));
    /// assert_eq!(a.uncertainty.vertical_m, 0.05);
    /// ```
    pub fn new(pose: PtzPose, uncertainty: Uncertainty) -> Self {
        Self { pose, uncertainty }
    }
}

/// What the evaluation says about one agent.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentReport {
    /// Coverage quality `f_i` (PTZ), `None` for disk sensors.
    pub quality: Option<f64>,
    /// The nominal footprint: the PTZ footprint ellipse or the sensing disk, in closed form
    /// ([`Footprint::ring`] with [`Evaluation::tolerance`] flattens it).
    pub footprint: Footprint,
    /// The guaranteed footprint: the guaranteed disk (disk sensors, in closed form) or the
    /// flattened intersection of the two eroded extreme footprints (PTZ, the ring the quality
    /// partition used); [`Footprint::Empty`] when the guaranteed footprint is empty.
    pub guaranteed_footprint: Footprint,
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
    /// Disk swarms: each agent's cell before the intersection with `Ω`, with its edge tags
    /// ([`crate::GvCells::convex`]), which tells which neighbour bounds each edge. Empty for PTZ
    /// swarms and for an evaluation made with [`Retain::ReportsOnly`].
    pub gv_cells: Vec<CurvedPolygon>,
    /// Disk swarms: each agent's covered cell before the intersection with `Ω`, its cell ∩ its
    /// flattened guaranteed disk with its edge tags ([`crate::gv::covered_cells`]), whose measure
    /// within `Ω` is `covered_measure` (to rounding where a uniform density's is taken in closed
    /// form) and which the gradient of the same swarm reads. Empty for PTZ
    /// swarms and for an evaluation made with [`Retain::ReportsOnly`].
    pub covered_cells: Vec<CurvedPolygon>,
    /// The tolerances the evaluation was computed with. [`Footprint::ring`] with them flattens a
    /// report's footprints as the evaluation flattens them (a guaranteed disk's ring is the one
    /// its `∫ φ` is taken over).
    pub tolerance: Tolerance,
}

/// Evaluates a PTZ swarm with the quality partition.
///
/// `H = Σ_i f_i ∫_{W_i} φ + Σ_l f^l ∫_{W_c^l} φ` (Eq. 29), which equals
/// `∫_Ω max_{i : q ∈ C_i^gs} f_i φ` (Eq. 27).
///
/// Errors for an agent whose pose is undefined or outside the camera's limits.
///
/// ```
/// use gvcover_partition::prelude::*;
/// let region = Region::rect([0.0, 0.0], [6.0, 6.0]).unwrap();
/// let camera = PtzCamera::new(PtzLimits::paper());
/// // One camera looking straight down from 1 m: its guaranteed footprint is a disk of radius
/// // (z − r^z) tan δ − r^q around the nadir, and H is f times its area.
/// let agent = PtzAgent::new(PtzPose::from_degrees([3.0, 3.0, 1.0], 0.0, 0.0, 20.0), Uncertainty::new(0.05, 0.05));
/// let ev = evaluate_ptz(&region, &Density::Uniform, &camera, &[agent], &Tolerance::for_region(&region)).unwrap();
/// let r = 0.95 * 20f64.to_radians().tan() - 0.05;
/// let f = ev.agents[0].quality.unwrap();
/// assert!((ev.h - f * std::f64::consts::PI * r * r).abs() < 1e-4);
/// assert!(ev.ties.is_empty());
/// ```
pub fn evaluate_ptz(
    region: &Region,
    density: &Density,
    camera: &PtzCamera,
    agents: &[PtzAgent],
    tol: &Tolerance,
) -> Result<Evaluation, PartitionError> {
    let pairs = &mut crate::reuse::PairCache::one_shot();
    evaluate_ptz_with_pairs(region, density, camera, agents, tol, pairs)
}

/// [`evaluate_ptz`] with the candidate pairs of overlapping footprints from `pairs`, which
/// changes no result ([`crate::reuse`]).
pub(crate) fn evaluate_ptz_with_pairs(
    region: &Region,
    density: &Density,
    camera: &PtzCamera,
    agents: &[PtzAgent],
    tol: &Tolerance,
    pairs: &mut crate::reuse::PairCache,
) -> Result<Evaluation, PartitionError> {
    // Per agent and independent: in parallel, collected in index order; the first error in index
    // order is the one reported, whatever the number of threads.
    let per_agent: Vec<Result<PtzFootprints, PartitionError>> = agents
        .par_iter()
        .enumerate()
        .map(|(index, agent)| {
            let wrap = |source| PartitionError::Agent { index, source };
            let fp = footprint(&agent.pose, camera.footprint).map_err(wrap)?;
            let g =
                guaranteed_footprint(camera, &agent.pose, &agent.uncertainty, tol).map_err(wrap)?;
            let f = quality(&camera.limits, &agent.pose, &agent.uncertainty).map_err(wrap)?;
            Ok((Footprint::Ellipse(fp), g.polygon, f))
        })
        .collect();
    let mut nominal = Vec::with_capacity(agents.len());
    let mut guaranteed = Vec::with_capacity(agents.len());
    let mut qualities = Vec::with_capacity(agents.len());
    for r in per_agent {
        let (fp, g, f) = r?;
        nominal.push(fp);
        guaranteed.push(g);
        qualities.push(f);
    }
    let partition =
        crate::quality::partition_checked(region, density, &guaranteed, &qualities, tol, pairs);

    let region_measure = density.integrate_polygon(region.polygon());
    let h = partition.h;
    let mut covered = 0.0;
    let mut reports = Vec::with_capacity(agents.len());
    for (i, (cell, m)) in partition
        .cells
        .into_iter()
        .zip(partition.cell_measures)
        .enumerate()
    {
        covered += m;
        reports.push(AgentReport {
            quality: Some(qualities[i]),
            footprint: std::mem::replace(&mut nominal[i], Footprint::Empty),
            guaranteed_footprint: Footprint::from_ring(std::mem::take(&mut guaranteed[i].points)),
            cell,
            cell_measure: m,
            covered_measure: m,
        });
    }
    for tie in &partition.ties {
        covered += tie.measure;
    }
    Ok(Evaluation {
        region_area: region.area(),
        region_measure,
        h,
        coverage: ratio(covered, region_measure),
        quality_ratio: ratio(h, region_measure),
        neutral_measure: partition.neutral_measure,
        ties: partition.ties,
        agents: reports,
        gv_cells: Vec::new(),
        covered_cells: Vec::new(),
        tolerance: *tol,
    })
}

/// Evaluates a disk-sensor swarm with GV (or Voronoi) cells.
///
/// `H = Σ_i ∫_{V_i ∩ C_i^gs} φ` (Eq. 21), with `V_i` the GV or the Voronoi cell.
///
/// Errors for an agent with a non-finite position or a non-finite or negative radius.
///
/// ```
/// use gvcover_partition::prelude::*;
/// let region = Region::rect([0.0, 0.0], [4.0, 2.0]).unwrap();
/// let tol = Tolerance::for_region(&region);
/// let agents = [DiskAgent::new([1.0, 1.0], 0.5, 0.1), DiskAgent::new([3.0, 1.0], 0.5, 0.1)];
/// let ev = evaluate_disk(&region, &Density::Uniform, &agents, DiskPartitionKind::Gv, &tol).unwrap();
/// // Two guaranteed disks of radius 0.4, each within its own GV cell.
/// assert!((ev.h - 2.0 * std::f64::consts::PI * 0.16).abs() < 1e-4);
/// assert!((ev.quality_ratio - 1.0).abs() < 1e-6);
/// ```
pub fn evaluate_disk(
    region: &Region,
    density: &Density,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
) -> Result<Evaluation, PartitionError> {
    evaluate_disk_retaining(region, density, agents, kind, tol, Retain::ForGradient)
}

/// What a disk evaluation keeps beside its figures and reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Retain {
    /// Each agent's tagged cell and covered cell ([`Evaluation::gv_cells`],
    /// [`Evaluation::covered_cells`]), which the gradient of the same swarm reads instead of
    /// partitioning again (what [`evaluate_disk`] does).
    #[default]
    ForGradient,
    /// The figures and the reports alone: every covered cell is measured as it is made and
    /// dropped (with a uniform density and `Ω` out of the way, in closed form, before the disk
    /// would clip it). The evaluation is the same bit for bit but for the two empty lists; a gradient
    /// of it partitions again. At 100,000 agents of the scale workload the covered cells (a
    /// flattened disk each) are about 1 GB.
    ReportsOnly,
}

/// [`evaluate_disk`], keeping what `retain` says.
///
/// ```
/// use gvcover_partition::prelude::*;
/// use gvcover_partition::evaluate::{Retain, evaluate_disk_retaining};
/// let region = Region::rect([0.0, 0.0], [4.0, 2.0]).unwrap();
/// let tol = Tolerance::for_region(&region);
/// let agents = [DiskAgent::new([1.0, 1.0], 0.5, 0.1), DiskAgent::new([3.0, 1.0], 0.5, 0.1)];
/// let (d, kind) = (Density::Uniform, DiskPartitionKind::Gv);
/// let lean = evaluate_disk_retaining(&region, &d, &agents, kind, &tol, Retain::ReportsOnly).unwrap();
/// let full = evaluate_disk(&region, &d, &agents, kind, &tol).unwrap();
/// assert!(lean.covered_cells.is_empty() && full.covered_cells.len() == 2);
/// assert_eq!(lean.h, full.h);
/// ```
pub fn evaluate_disk_retaining(
    region: &Region,
    density: &Density,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
    retain: Retain,
) -> Result<Evaluation, PartitionError> {
    let none = None::<&fn(usize, &CurvedPolygon)>;
    evaluate_disk_cells(region, density, agents, kind, tol, retain, none).map(|(e, _)| e)
}

/// [`evaluate_disk_retaining`] that also hands each agent's covered cell (before the
/// intersection with `Ω`, as [`Evaluation::covered_cells`] would hold it), as it is made, to
/// `visit(i, cell)`, and returns what `visit` gives in index order. A computation that reads
/// each covered cell once, such as the gradient (`gvcover_control`'s
/// `evaluate_disk_with_gradient`), runs in the same pass and needs no list of them: with
/// [`Retain::ReportsOnly`] none is kept. `visit` runs on rayon's workers, in any order.
///
/// ```
/// use gvcover_partition::prelude::*;
/// use gvcover_partition::evaluate::{Retain, evaluate_disk_visiting};
/// let region = Region::rect([0.0, 0.0], [4.0, 2.0]).unwrap();
/// let tol = Tolerance::for_region(&region);
/// let agents = [DiskAgent::new([1.0, 1.0], 0.5, 0.1), DiskAgent::new([3.0, 1.0], 0.5, 0.1)];
/// let (d, kind) = (Density::Uniform, DiskPartitionKind::Gv);
/// let (e, sizes) = evaluate_disk_visiting(&region, &d, &agents, kind, &tol, Retain::ReportsOnly, |_, cell| cell.points.len()).unwrap();
/// assert!(e.covered_cells.is_empty() && sizes.iter().all(|&n| n > 100));
/// ```
pub fn evaluate_disk_visiting<T: Send>(
    region: &Region,
    density: &Density,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
    retain: Retain,
    visit: impl Fn(usize, &CurvedPolygon) -> T + Sync + Send,
) -> Result<(Evaluation, Vec<T>), PartitionError> {
    let (e, visits) =
        evaluate_disk_cells(region, density, agents, kind, tol, retain, Some(&visit))?;
    Ok((e, visits.into_iter().flatten().collect()))
}

/// [`evaluate_disk_visiting`] with the visit optional: without one (and with
/// [`Retain::ReportsOnly`]) no covered cell is clipped by its disk where its measure has a
/// closed form ([`crate::gv::Covered::area_in_closed_form`]).
fn evaluate_disk_cells<T: Send>(
    region: &Region,
    density: &Density,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
    retain: Retain,
    visit: Option<&(impl Fn(usize, &CurvedPolygon) -> T + Sync + Send)>,
) -> Result<(Evaluation, Vec<Option<T>>), PartitionError> {
    crate::gv::check_disk_agents(agents)?;
    let region_measure = density.integrate_polygon(region.polygon());
    let keep = retain == Retain::ForGradient;
    // Per agent and independent, as each agent's cells are made (in parallel, in index order);
    // the sums below run in that order, so the result does not depend on the number of threads.
    // Each cell moves into its report.
    let per_agent: Vec<(PerAgent, Option<Kept>, Option<T>)> = crate::gv::cells_map(
        region,
        agents,
        kind,
        tol,
        crate::gv::Want::Both,
        Vec::new,
        |areas, i, convex, covered_cell| {
            let agent = &agents[i];
            let (guaranteed, covered_measure, footprint, disc) = match agent.guaranteed_disk() {
                Some(disk) => {
                    // `∫ φ` over the flattened disk, whose ring the report does not keep; with a
                    // uniform density its area, which depends on the radius alone: the flattened
                    // ring about the origin, once per radius and worker.
                    let footprint = if density.is_uniform() {
                        ring_area(areas, disk.a, tol)
                    } else {
                        density.integrate_polygon(&closed_ring(&disk, tol))
                    };
                    // With a uniform density and `Ω` out of the way, the area in closed form,
                    // which spares clipping by the flattened disk when nothing else reads the
                    // polygon (the table); in any case the same way, so that what is kept or
                    // visited does not change the figures.
                    let measure = density
                        .is_uniform()
                        .then(|| covered_cell.area_in_closed_form(region))
                        .flatten()
                        .unwrap_or_else(|| {
                            let covered = covered_cell.polygon();
                            density
                                .integrate(&crate::awgv::cell_in_region(region, covered, kind, tol))
                        });
                    (
                        Footprint::disk(agent.q, disk.a),
                        measure,
                        footprint,
                        Some((agent.q, disk.a)),
                    )
                }
                None => (Footprint::Empty, 0.0, 0.0, None),
            };
            let cell = crate::awgv::cell_in_region(region, &convex, kind, tol);
            let report = AgentReport {
                quality: None,
                footprint: Footprint::disk(agent.q, agent.radius_m),
                guaranteed_footprint: guaranteed,
                cell_measure: density.integrate(&cell),
                cell,
                covered_measure,
            };
            let visited = visit.map(|visit| visit(i, covered_cell.polygon()));
            let kept = keep.then(|| (convex, crate::gv::finished(covered_cell.polygon())));
            ((report, footprint, disc), kept, visited)
        },
    );
    let mut h = 0.0;
    let mut footprint_measure = 0.0;
    let mut discs = Vec::new();
    let mut reports = Vec::with_capacity(agents.len());
    let (mut gv_cells, mut covered_cells) = (Vec::new(), Vec::new());
    let mut visits = Vec::with_capacity(agents.len());
    for ((report, footprint, disc), kept, visited) in per_agent {
        visits.push(visited);
        h += report.covered_measure;
        footprint_measure += footprint;
        discs.extend(disc);
        reports.push(report);
        if let Some((convex, covered)) = kept {
            gv_cells.push(convex);
            covered_cells.push(covered);
        }
    }
    let seen = crate::disk_union_measure(region, density, &discs, tol);
    let in_cells: f64 = reports
        .iter()
        .map(|r| r.cell_measure)
        .fold(0.0, |a, b| a + b);
    let evaluation = Evaluation {
        region_area: region.area(),
        region_measure,
        h,
        coverage: ratio(seen, region_measure),
        quality_ratio: ratio(h, footprint_measure),
        neutral_measure: (region_measure - in_cells).max(0.0),
        ties: Vec::new(),
        agents: reports,
        gv_cells,
        covered_cells,
        tolerance: *tol,
    };
    Ok((evaluation, visits))
}

/// What [`Retain::ForGradient`] keeps of one agent: its tagged cell and covered cell.
type Kept = (CurvedPolygon, CurvedPolygon);

/// The flattened ring of `disk`, closed, as a polygon.
fn closed_ring(disk: &gvcover_geometry::Ellipse, tol: &Tolerance) -> Polygon<f64> {
    let mut ring = flattened_ring(disk, tol);
    if let Some(&first) = ring.first() {
        ring.push(first);
    }
    Polygon::new(LineString::new(ring), vec![])
}

/// The area of the flattened disk of radius `r` (about the origin), from `cache` (radius bits,
/// area) when this worker has seen the radius; a cache of a few radii, for swarms of many.
fn ring_area(cache: &mut Vec<(u64, f64)>, r: f64, tol: &Tolerance) -> f64 {
    if let Some(&(_, a)) = cache.iter().find(|(bits, _)| *bits == r.to_bits()) {
        return a;
    }
    let disk = gvcover_geometry::Ellipse::circle(Coord { x: 0.0, y: 0.0 }, r);
    let a = Density::Uniform.integrate_polygon(&closed_ring(&disk, tol));
    if cache.len() < 16 {
        cache.push((r.to_bits(), a));
    }
    a
}

/// One PTZ agent's nominal footprint, guaranteed footprint and quality.
type PtzFootprints = (Footprint, CurvedPolygon, f64);

/// One disk agent's share of an evaluation: its report, `∫ φ` over its guaranteed disk, and the
/// disk (centre, radius) if it is not empty.
type PerAgent = (AgentReport, f64, Option<(Coord<f64>, f64)>);

/// Curve id of the guaranteed sensing disk in a disk agent's covered polygon.
pub const SENSING_CURVE: CurveId = CurveId(u32::MAX - 2);

/// `num / den`, or `0` when the denominator vanishes (nothing to cover).
fn ratio(num: f64, den: f64) -> f64 {
    if den > 0.0 { num / den } else { 0.0 }
}
