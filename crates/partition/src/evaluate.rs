//! The objective `H` and the reported coverage figures.

use gvcover_geometry::{
    Coord, CurveId, CurvedPolygon, Density, LineString, MultiPolygon, Polygon, Region, Tolerance,
    clip_convex, flattened_ring,
};
use gvcover_sensing::{
    DiskAgent, PtzCamera, PtzPose, SensingError, Uncertainty, footprint, guaranteed_footprint,
    quality,
};
use rayon::prelude::*;
use thiserror::Error;

use crate::{DiskPartitionKind, Footprint, GvCells, Tie, gv_cells, quality_partition_convex};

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
    /// ([`crate::GvCells::convex`]), which the gradient of the same swarm reuses instead of
    /// partitioning again. Empty for PTZ swarms.
    pub gv_cells: Vec<CurvedPolygon>,
    /// The tolerances the evaluation was computed with. [`Footprint::ring`] with them flattens a
    /// report's footprints as the evaluation flattens them (a guaranteed disk's ring is the one
    /// its `∫ φ` is taken over).
    pub tolerance: Tolerance,
}

/// Evaluates a PTZ swarm with the quality partition.
///
/// `H = Σ_i f_i ∫_{W_i} φ + Σ_l f^l ∫_{W_c^l} φ` (Eq. 29), which equals
/// `∫_Ω max_{i : q ∈ C_i^gs} f_i φ` (Eq. 27).
pub fn evaluate_ptz(
    region: &Region,
    density: &Density,
    camera: &PtzCamera,
    agents: &[PtzAgent],
    tol: &Tolerance,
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
            Ok((
                Footprint::Ellipse(fp),
                g.polygon,
                quality(&camera.limits, &agent.pose, &agent.uncertainty),
            ))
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
    let partition = quality_partition_convex(region, density, &guaranteed, &qualities, tol);

    let region_measure = density.integrate_polygon(region.polygon());
    let mut h = 0.0;
    let mut covered = 0.0;
    let mut reports = Vec::with_capacity(agents.len());
    for (i, (cell, m)) in partition
        .cells
        .into_iter()
        .zip(partition.cell_measures)
        .enumerate()
    {
        h += qualities[i] * m;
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
        h += tie.quality * tie.measure;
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
        tolerance: *tol,
    })
}

/// Evaluates a disk-sensor swarm with GV (or Voronoi) cells.
///
/// `H = Σ_i ∫_{V_i ∩ C_i^gs} φ` (Eq. 21), with `V_i` the GV or the Voronoi cell.
pub fn evaluate_disk(
    region: &Region,
    density: &Density,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
) -> Result<Evaluation, PartitionError> {
    for (index, agent) in agents.iter().enumerate() {
        agent
            .check()
            .map_err(|source| PartitionError::Agent { index, source })?;
    }
    let GvCells { convex, cells } = gv_cells(region, agents, kind, tol);
    let region_measure = density.integrate_polygon(region.polygon());
    // Per agent and independent: in parallel, collected in index order; the sums below run in
    // that order, so the result does not depend on the number of threads. Each cell moves into
    // its report.
    let per_agent: Vec<PerAgent> = cells
        .into_par_iter()
        .zip(agents.par_iter())
        .enumerate()
        .map(|(i, (cell, agent))| {
            let (guaranteed, covered, footprint, disc) = match agent.guaranteed_disk() {
                Some(disk) => {
                    // `∫ φ` over the flattened disk, whose ring the report does not keep.
                    let mut ring = flattened_ring(&disk, tol);
                    if let Some(&first) = ring.first() {
                        ring.push(first);
                    }
                    let footprint =
                        density.integrate_polygon(&Polygon::new(LineString::new(ring), vec![]));
                    let seen = clip_convex(&convex[i], &disk, SENSING_CURVE, tol);
                    (
                        Footprint::disk(agent.q, disk.a),
                        crate::awgv::cell_in_region(region, &seen, kind, tol),
                        footprint,
                        Some((agent.q, disk.a)),
                    )
                }
                None => (Footprint::Empty, MultiPolygon::new(vec![]), 0.0, None),
            };
            let covered_measure = density.integrate(&covered);
            let report = AgentReport {
                quality: None,
                footprint: Footprint::disk(agent.q, agent.radius_m),
                guaranteed_footprint: guaranteed,
                cell_measure: density.integrate(&cell),
                cell,
                covered_measure,
            };
            (report, footprint, disc)
        })
        .collect();
    let mut h = 0.0;
    let mut footprint_measure = 0.0;
    let mut discs = Vec::new();
    let mut reports = Vec::with_capacity(agents.len());
    for (report, footprint, disc) in per_agent {
        h += report.covered_measure;
        footprint_measure += footprint;
        discs.extend(disc);
        reports.push(report);
    }
    let seen = crate::disk_union_measure(region, density, &discs, tol);
    let in_cells: f64 = reports.iter().map(|r| r.cell_measure).sum();
    Ok(Evaluation {
        region_area: region.area(),
        region_measure,
        h,
        coverage: ratio(seen, region_measure),
        quality_ratio: ratio(h, footprint_measure),
        neutral_measure: (region_measure - in_cells).max(0.0),
        ties: Vec::new(),
        agents: reports,
        gv_cells: convex,
        tolerance: *tol,
    })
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
