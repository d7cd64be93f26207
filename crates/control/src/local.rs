//! Limited communication: each agent builds its own cell from the agents within range of it, as
//! the method runs on board ([`docs/model.md` §13](https://github.com/gvcover/gvcover/blob/main/docs/model.md#13-limited-communication)).
//!
//! Agent `i`'s neighbourhood `N_i(R)` is every agent (itself included) whose nominal ground
//! position is within `R` of its own, horizontal distance. Agent `i` partitions and evaluates the
//! swarm `N_i(R)` alone, and moves along its own component of the law's direction there
//! ([`LocalLaw`]); its local objective `H_i` is its own term of `H` in that partition
//! ([`local_views`]). `H` and the coverage of a run are still those of the global partition:
//! [`LocalLaw`] changes only where the agents go.
//!
//! [`safe_range_m`] is a range beyond which no other agent can change an agent's term of `H` or
//! its gradient: with `R` at least that radius the local views give the full-information
//! directions (the same numbers up to the flattening of cell edges that lie outside the
//! footprints, see `docs/model.md`).

use gvcover_geometry::{Coord, Density, Region, Tolerance};
use gvcover_partition::{Evaluation, PartitionError};
use gvcover_sensing::footprint_at;

use crate::{ControlError, ControlLaw, PtzGradient, Swarm, Velocities, evaluate_swarm};

/// The indices (increasing, `i` included) of the agents whose nominal ground positions lie within
/// `range_m` of agent `i`'s.
///
/// ```
/// use gvcover_control::prelude::*;
/// use gvcover_control::local::neighbours;
/// let swarm = Swarm::disk(DiskPartitionKind::Gv, vec![
///     DiskAgent::new([0.0, 0.0], 0.5, 0.1),
///     DiskAgent::new([1.0, 0.0], 0.5, 0.1),
///     DiskAgent::new([3.0, 0.0], 0.5, 0.1),
/// ]);
/// assert_eq!(neighbours(&swarm, 1, 1.5), vec![0, 1]);
/// assert_eq!(neighbours(&swarm, 1, 2.0), vec![0, 1, 2]);
/// ```
pub fn neighbours(swarm: &Swarm, i: usize, range_m: f64) -> Vec<usize> {
    let q = positions(swarm);
    let Some(&qi) = q.get(i) else {
        return Vec::new();
    };
    (0..q.len())
        .filter(|&j| j == i || (q[j].x - qi.x).hypot(q[j].y - qi.y) <= range_m)
        .collect()
}

fn positions(swarm: &Swarm) -> Vec<Coord<f64>> {
    match swarm {
        Swarm::Ptz { agents, .. } => agents.iter().map(|a| a.pose.q).collect(),
        Swarm::Disk { agents, .. } => agents.iter().map(|a| a.q).collect(),
    }
}

/// The provably safe communication range of `swarm` in its current state (`docs/model.md` §13):
///
/// - disk sensors: `2 max r^s + 2 max r^u`. Agent `k` changes agent `i`'s term of `H` or its
///   gradient only through a point of a guaranteed disk on a cell boundary, which puts it within
///   `2 r^s_j + r^u_i + r^u_k` of `q_i` (`j = i` for `i`'s own cell, `j` a neighbour for the
///   terms of `∂H/∂q_i` on `j`'s cell);
/// - PTZ cameras: twice the largest reach, the reach of a camera being the farthest point of its
///   footprint at the top of its altitude interval `z + r^z` from its nominal ground position,
///   plus `r^q`: two cameras farther apart than the sum of their reaches have disjoint
///   guaranteed footprints, so neither is in the other's quality partition or gradient.
///
/// Errors for a PTZ pose whose footprint is undefined.
pub fn safe_range_m(swarm: &Swarm) -> Result<f64, ControlError> {
    Ok(match swarm {
        Swarm::Disk { agents, .. } => {
            let rs = agents.iter().map(|a| a.radius_m).fold(0.0, f64::max);
            let ru = agents.iter().map(|a| a.uncertainty_m).fold(0.0, f64::max);
            2.0 * rs + 2.0 * ru
        }
        Swarm::Ptz { camera, agents } => {
            let mut reach = 0.0f64;
            for (index, a) in agents.iter().enumerate() {
                let u = a.uncertainty;
                let e = footprint_at(&a.pose, a.pose.z_m + u.vertical_m, camera.footprint)
                    .map_err(|source| {
                        ControlError::Partition(PartitionError::Agent { index, source })
                    })?;
                let centre = (e.center.x - a.pose.q.x).hypot(e.center.y - a.pose.q.y);
                reach = reach.max(centre + e.a.abs().max(e.b.abs()) + u.horizontal_m);
            }
            2.0 * reach
        }
    })
}

/// Every agent's local view at once: the law's direction for each agent from its own
/// neighbourhood, and the sum of the agents' local objectives.
#[derive(Debug, Clone, PartialEq)]
pub struct LocalViews {
    /// Agent `i`'s component of the law's direction over `N_i(R)`, in input order.
    pub velocities: Velocities,
    /// `Σ_i H_i`, `H_i` agent `i`'s own term of `H` in the partition of `N_i(R)`: `∫ φ` over its
    /// covered cell for disk sensors; `f_i ∫_{W_i} φ` plus an equal share of each tie it is in for
    /// PTZ cameras. With full information it is `H` up to rounding.
    pub h_local: f64,
    /// The smallest neighbourhood, agents (itself included).
    pub fewest_neighbours: usize,
}

/// Agent `k`'s own term of `H` in `e`.
fn own_term(e: &Evaluation, k: usize) -> f64 {
    let a = &e.agents[k];
    match a.quality {
        Some(f) => {
            f * a.cell_measure
                + e.ties
                    .iter()
                    .filter(|t| t.agents.contains(&k))
                    .map(|t| t.quality * t.measure / t.agents.len() as f64)
                    .sum::<f64>()
        }
        None => a.covered_measure,
    }
}

/// The local views of `swarm` with range `range_m` under `law` (module docs). Agents are taken in
/// index order, each one's neighbourhood evaluated on rayon's pool as any evaluation is, so the
/// result does not depend on the number of threads.
pub fn local_views(
    law: &dyn ControlLaw,
    region: &Region,
    density: &Density,
    swarm: &Swarm,
    range_m: f64,
    tol: &Tolerance,
) -> Result<LocalViews, ControlError> {
    let n = swarm.len();
    let mut ptz: Vec<PtzGradient> = Vec::new();
    let mut disk: Vec<Coord<f64>> = Vec::new();
    let mut h_local = 0.0;
    let mut fewest = n;
    for i in 0..n {
        let near = neighbours(swarm, i, range_m);
        fewest = fewest.min(near.len());
        let k = near.iter().position(|&j| j == i).unwrap_or_default();
        let view = swarm.subset(&near);
        let e = evaluate_swarm(region, density, &view, tol)?;
        h_local += own_term(&e, k);
        match law.velocities_evaluated(region, density, &view, &e, tol)? {
            Velocities::Ptz(v) => ptz.push(v.get(k).copied().unwrap_or_default()),
            Velocities::Disk(v) => disk.push(v.get(k).copied().unwrap_or(Coord { x: 0.0, y: 0.0 })),
        }
    }
    let velocities = match swarm {
        Swarm::Ptz { .. } => Velocities::Ptz(ptz),
        Swarm::Disk { .. } => Velocities::Disk(disk),
    };
    Ok(LocalViews {
        velocities,
        h_local,
        fewest_neighbours: fewest,
    })
}

/// A law run on board with a limited communication range: each agent moves along its own
/// component of `inner`'s direction over its neighbourhood ([`local_views`]).
pub struct LocalLaw {
    inner: Box<dyn ControlLaw>,
    range_m: f64,
}

impl LocalLaw {
    /// `inner` with each agent seeing the agents within `range_m` (finite or infinite, not
    /// negative; the runner validates it).
    pub fn new(inner: Box<dyn ControlLaw>, range_m: f64) -> Self {
        Self { inner, range_m }
    }

    /// The communication range, metres.
    pub fn range_m(&self) -> f64 {
        self.range_m
    }

    /// The law each agent runs on its neighbourhood.
    pub fn inner(&self) -> &dyn ControlLaw {
        self.inner.as_ref()
    }
}

impl std::fmt::Debug for LocalLaw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LocalLaw")
            .field("inner", &self.inner.name())
            .field("range_m", &self.range_m)
            .finish()
    }
}

impl ControlLaw for LocalLaw {
    fn name(&self) -> &'static str {
        self.inner.name()
    }

    fn velocities(
        &self,
        region: &Region,
        density: &Density,
        swarm: &Swarm,
        tol: &Tolerance,
    ) -> Result<Velocities, ControlError> {
        local_views(
            self.inner.as_ref(),
            region,
            density,
            swarm,
            self.range_m,
            tol,
        )
        .map(|v| v.velocities)
    }
}
