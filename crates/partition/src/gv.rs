//! Guaranteed Voronoi cells (Eq. 17) and ordinary Voronoi cells.
//!
//! `V_i^g = Ω ∩ ⋂_{j≠i} H_ij^g`, where each `H_ij^g` is the convex region bounded by one branch of
//! a hyperbola ([`HyperbolicHalfPlane`](gvcover_geometry::HyperbolicHalfPlane)). The cell is built by clipping a window around `q_i` by
//! the candidates' regions, nearest first, with exact crossings ([`clip_convex_in_place`]), then
//! intersecting with `Ω`.
//!
//! Candidate pruning is provably safe, not Delaunay-based (Delaunay pruning is wrong for unequal
//! radii, see `docs/model.md`): with `R` the largest distance from `q_i` to the current cell, every
//! cell point `p` satisfies `‖p − q_j‖ − r_j ≥ d_ij − R − r_j`, so agent `j` cannot cut the cell
//! once `d_ij ≥ 2R + r_i + r_j`. Candidates come in increasing distance from a bucket grid (an
//! R*-tree for swarms that would crowd it), so the scan stops at the first `j` with
//! `d_ij ≥ 2R + r_i + r_max`.
//!
//! The additively weighted cells ([`crate::awgv`]) are built by the same scan: a pair with a
//! negative offset cuts the cell by the other branch ([`clip_outside_in_place`]), and the bound is
//! the same argument with the offset `2a_ij = r_i + r_j + s_j − s_i` for `r_i + r_j`: `j` cannot
//! cut once `d_ij ≥ 2R + r_i + (r_j + s_j) − s_i`, so the scan stops at the first `j` with
//! `d_ij ≥ 2R + r_i + max_k (r_k + s_k) − s_i` (with every `s = 0`, GV's bound, bit for bit).

use gvcover_geometry::{
    ClipScratch, ConvexRegion, Coord, CurveId, CurvedPolygon, Ellipse, MultiPolygon,
    OutsideScratch, Region, Tolerance, clip_convex_in_place, clip_outside_in_place,
    flattened_disk_area_in,
};
use gvcover_sensing::DiskAgent;
use rayon::prelude::*;
use rstar::RTree;
use rstar::primitives::GeomWithData;

use crate::PartitionError;
use crate::awgv::{
    PairBoundary, PairConstraint, PairWeight, cell_in_region, pair_constraint, pair_weights,
};
use crate::grid::Grid;

/// Which cells disk sensors get.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DiskPartitionKind {
    /// Guaranteed Voronoi cells (the default).
    #[default]
    Gv,
    /// Ordinary Voronoi cells: the partition ignores the uncertainty (it still shrinks the
    /// guaranteed footprints).
    Voronoi,
    /// Additively weighted GV cells ([`crate::awgv`]): GV with each agent's sensing radius
    /// taken off its worst-case distance, so that a large sensor keeps more of its disk. Not
    /// convex where a neighbour's sensing radius exceeds the agent's by more than the two
    /// uncertainties.
    Awgv,
}

/// GV (or Voronoi) cells, one per agent in input order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GvCells {
    /// Each cell before the intersection with `Ω`: convex (GV, Voronoi; AWGV cells are
    /// star-shaped about their agent), within a box around `Ω` (grown to hold the agent for an
    /// AWGV agent outside it that an outer branch can cut), edges tagged `CurveId(j)` where
    /// they lie on the boundary against agent `j`. Empty when the agent's uncertainty disk
    /// overlaps another's (AWGV: when a neighbour's constraint leaves it nothing).
    pub convex: Vec<CurvedPolygon>,
    /// Each cell within `Ω`.
    pub cells: Vec<MultiPolygon<f64>>,
}

/// The radius the partition uses for agent `i`: its uncertainty for GV and AWGV, zero for
/// Voronoi (AWGV's sensing radii are in [`pair_weights`]).
pub fn partition_radius(agent: &DiskAgent, kind: DiskPartitionKind) -> f64 {
    match kind {
        DiskPartitionKind::Gv | DiskPartitionKind::Awgv => agent.uncertainty_m.max(0.0),
        DiskPartitionKind::Voronoi => 0.0,
    }
}

/// The GV (or Voronoi) cells of `agents` in `region`.
///
/// Degenerate input is ordinary data: agents whose uncertainty disks overlap or touch get empty GV
/// cells (as the definition says); coincident agents without uncertainty share one Voronoi cell,
/// which goes to the lower index (the others' cells are empty), so the cells still tile `Ω`.
///
/// Errors for an agent with a non-finite position, a non-finite or negative radius
/// ([`DiskAgent::check`]): the first such agent in index order.
///
/// ```
/// use gvcover_partition::prelude::*;
/// let region = Region::rect([0.0, 0.0], [4.0, 2.0]).unwrap();
/// let agents = [
///     DiskAgent::new([1.0, 1.0], 0.8, 0.1),
///     DiskAgent::new([3.0, 1.0], 0.8, 0.1),
/// ];
/// let tol = Tolerance::for_region(&region);
/// let cells = gv_cells(&region, &agents, DiskPartitionKind::Gv, &tol).unwrap();
/// // Each cell ends at the hyperbola branch ‖q − q_j‖ − ‖q − q_i‖ = r_i + r_j, short of x = 2.
/// let left = area(&cells.cells[0]);
/// assert!(left > 3.5 && left < 4.0);
/// assert!((area(&cells.cells[0]) - area(&cells.cells[1])).abs() < 1e-9);
/// ```
pub fn gv_cells(
    region: &Region,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
) -> Result<GvCells, PartitionError> {
    check_disk_agents(agents)?;
    Ok(gv_cells_of_checked(region, agents, kind, tol))
}

/// Every agent's [`DiskAgent::check`], the first failure in index order.
pub(crate) fn check_disk_agents(agents: &[DiskAgent]) -> Result<(), PartitionError> {
    for (index, agent) in agents.iter().enumerate() {
        agent
            .check()
            .map_err(|source| PartitionError::Agent { index, source })?;
    }
    Ok(())
}

/// [`gv_cells`] of agents that passed [`check_disk_agents`].
pub(crate) fn gv_cells_of_checked(
    region: &Region,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
) -> GvCells {
    let convex = convex_cells(region, agents, kind, tol);
    let cells = convex
        .par_iter()
        .map(|c| cell_in_region(region, c, kind, tol))
        .collect();
    GvCells { convex, cells }
}

/// The cells before the intersection with `Ω` (see [`GvCells::convex`]), for agents that passed
/// [`DiskAgent::check`] (as [`gv_cells`] checks them); an agent with a non-finite position gets an
/// empty cell and does not affect the others.
pub fn convex_cells(
    region: &Region,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
) -> Vec<CurvedPolygon> {
    cells_map(
        region,
        agents,
        kind,
        tol,
        Want::Convex,
        || (),
        |(), _, convex, _| convex,
    )
}

/// Each agent's covered cell before the intersection with `Ω`: its cell ∩ its flattened
/// guaranteed disk, edges tagged `CurveId(j)` on the boundary against agent `j` and
/// [`crate::SENSING_CURVE`] on the disk's circle; empty for an agent with an empty guaranteed
/// disk or cell (agents as for [`convex_cells`]).
///
/// Built from the flattened disk, clipped by the neighbours nearest first (not by clipping the
/// cell [`convex_cells`] gives), so that its exact value depends only on the agent and the
/// neighbours that can cut its disk: those within `2 ρ_i + r_i + r_j` (`2 ρ_i + r_i + r_j + s_j −
/// s_i` for AWGV). The cell's own construction starts from a window that far agents set, and
/// its flattened arcs move with it at rounding level; the covered cells do not, which is what
/// makes a local view ([`docs/model.md` §13](https://github.com/gvcover/gvcover/blob/main/docs/model.md#13-limited-communication))
/// give the full-information `H_i` and gradient bit for bit.
pub fn covered_cells(
    region: &Region,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
) -> Vec<CurvedPolygon> {
    visit_covered_cells(region, agents, kind, tol, |_, cell| finished(cell))
}

/// Each agent's covered cell ([`covered_cells`]) handed, as it is made, to `visit(i, cell)`;
/// what `visit` returns, in index order. A computation that reads each covered cell once (the
/// gradient, `gvcover_control::disk_gradient`) keeps no list of them: at 100,000 agents they are
/// about 1 GB. `visit` runs on rayon's workers, in any order.
pub fn visit_covered_cells<T: Send>(
    region: &Region,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
    visit: impl Fn(usize, &CurvedPolygon) -> T + Sync + Send,
) -> Vec<T> {
    cells_map(
        region,
        agents,
        kind,
        tol,
        Want::Covered,
        || (),
        |(), i, _, covered| visit(i, covered.polygon()),
    )
}

/// Which cells [`cells_map`] builds (the one not asked for is left empty).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Want {
    Convex,
    Covered,
    Both,
}

/// Each agent's convex cell and covered cell ([`convex_cells`], [`covered_cells`]), as `want`
/// asks, from one neighbour query per agent, handed to `each` as they are made: `each(state, i,
/// convex, covered)`, with `state` one worker's (made by `init`), the convex cell owned and the
/// covered cell in the worker's buffers ([`Covered`]: copy its polygon out to keep it). A caller
/// that keeps only measures of the covered cells keeps no polygon of them: at 100,000 agents the
/// covered cells, a flattened disk each, are most of an evaluation's memory.
pub(crate) fn cells_map<S, T: Send>(
    region: &Region,
    agents: &[DiskAgent],
    kind: DiskPartitionKind,
    tol: &Tolerance,
    want: Want,
    init: impl Fn() -> S + Sync + Send,
    each: impl Fn(&mut S, usize, CurvedPolygon, &mut Covered<'_>) -> T + Sync + Send,
) -> Vec<T> {
    let weights = pair_weights(agents, kind);
    let finite = |a: &DiskAgent| a.q.x.is_finite() && a.q.y.is_finite();
    let index = Index::new(agents, finite);
    // The largest `r_j + s_j` (the pruning bound of the module docs; `r_max` for GV).
    let w_max = weights.iter().map(|w| w.r + w.s).fold(0.0, f64::max);
    let (frame, pad) = window(region);
    let scan = Scan {
        agents,
        weights: &weights,
        w_max,
        index: &index,
        tol,
    };
    // One cell per agent, independent of the others: in parallel on rayon's pool (the caller's
    // thread count), collected in index order, so the result does not depend on the threads.
    // Each worker keeps its clipping buffers from cell to cell ([`CellScratch`]).
    agents
        .par_iter()
        .enumerate()
        .map_init(
            || (CellScratch::default(), init()),
            |(scratch, state), (i, a)| {
                if !finite(a) {
                    let none = &mut Covered::none(scratch, kind, tol);
                    return each(state, i, CurvedPolygon::empty(), none);
                }
                let near = scan.near(i);
                let convex = if want == Want::Covered {
                    CurvedPolygon::empty()
                } else {
                    let own = frame_holding(&frame, a.q, weights[i], pad);
                    let frame = own.as_ref().unwrap_or(&frame);
                    cell_of(i, &scan, &near, frame, scratch)
                };
                if want == Want::Convex {
                    return each(state, i, convex, &mut Covered::none(scratch, kind, tol));
                }
                let disk = covered_of(i, &scan, &near, scratch);
                let CellScratch { cell, clip, .. } = scratch;
                let covered = &mut Covered {
                    cell,
                    clip,
                    disk,
                    convex: kind != DiskPartitionKind::Awgv,
                    tol,
                };
                each(state, i, convex, covered)
            },
        )
        .collect()
}

/// One agent's covered cell as [`cells_map`] hands it out, in the worker's buffers: the disk's
/// box clipped by the neighbours, until [`polygon`](Self::polygon) clips it by the flattened
/// guaranteed disk. A measure of it alone needs no clipping by the disk
/// ([`area_in_closed_form`](Self::area_in_closed_form)), which is about half the cost of making
/// a covered cell (the disk's flattened arcs are most of its vertices).
pub(crate) struct Covered<'a> {
    cell: &'a mut CurvedPolygon,
    clip: &'a mut ClipScratch,
    /// The guaranteed disk, until it has clipped `cell` (`None` after, and for an agent without
    /// one, whose `cell` is empty).
    disk: Option<Ellipse>,
    /// Whether `cell` is convex (GV, Voronoi; an AWGV cell need not be).
    convex: bool,
    tol: &'a Tolerance,
}

impl<'a> Covered<'a> {
    /// No covered cell (not asked for, or an agent that is not finite).
    fn none(scratch: &'a mut CellScratch, kind: DiskPartitionKind, tol: &'a Tolerance) -> Self {
        scratch.cell.clear();
        Covered {
            cell: &mut scratch.cell,
            clip: &mut scratch.clip,
            disk: None,
            convex: kind != DiskPartitionKind::Awgv,
            tol,
        }
    }

    /// The covered cell ([`covered_cells`]), clipped by the disk the first time it is asked for.
    pub(crate) fn polygon(&mut self) -> &CurvedPolygon {
        if let Some(disk) = self.disk.take()
            && !self.cell.is_empty()
        {
            clip_convex_in_place(self.cell, &disk, crate::SENSING_CURVE, self.tol, self.clip);
        }
        self.cell
    }

    /// The covered cell's area when `Ω` needs no part in it (a convex `Ω` holding the box of the
    /// disk's box clipped by the neighbours), in closed form ([`flattened_disk_area_in`]: the
    /// area of the polygon [`polygon`](Self::polygon) gives, to rounding, without clipping by the
    /// flattened disk); `None` where that does not apply (a non-convex cell, a cell `Ω` may cut,
    /// a tangency the closed form leaves to clipping, or the polygon already asked for). Every
    /// measure of an evaluation takes the same way, so the figures do not depend on what else
    /// it keeps.
    pub(crate) fn area_in_closed_form(&self, region: &Region) -> Option<f64> {
        let disk = self.disk.as_ref()?;
        if !self.convex || !region.convex_holds_box_of(self.cell) {
            return None;
        }
        flattened_disk_area_in(&self.cell.points, disk, self.tol)
    }
}

/// What every cell's scan of its neighbours reads.
struct Scan<'a> {
    agents: &'a [DiskAgent],
    weights: &'a [PairWeight],
    w_max: f64,
    index: &'a Index,
    tol: &'a Tolerance,
}

impl Scan<'_> {
    /// The [`NEAR`] agents nearest agent `i` (a query costs far more per agent than the clipping
    /// test that dismisses most of them), by distance and then index: the index's order, the
    /// same in any subset of the swarm that holds them.
    fn near(&self, i: usize) -> Vec<(f64, usize)> {
        let mut near: Vec<(f64, usize)> = Vec::with_capacity(NEAR);
        near.extend(self.index.by_distance(self.agents[i].q).take(NEAR));
        near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        near
    }
}

/// Where the neighbours come from, by increasing distance: a bucket grid when the swarm spreads
/// evenly enough ([`Grid`], written for this), otherwise an R-tree. The union of the disks
/// ([`crate::union`]) finds its overlapping disks with it too.
pub(crate) enum Index {
    Grid(Grid),
    Tree(RTree<GeomWithData<[f64; 2], usize>>),
}

impl Index {
    fn new(agents: &[DiskAgent], finite: impl Fn(&DiskAgent) -> bool) -> Self {
        let points: Vec<(Coord<f64>, usize)> = agents
            .iter()
            .enumerate()
            .filter(|(_, a)| finite(a))
            .map(|(i, a)| (a.q, i))
            .collect();
        Self::of_points(&points)
    }

    /// The index of `points` (position, index), finite positions.
    pub(crate) fn of_points(points: &[(Coord<f64>, usize)]) -> Self {
        match Grid::new(points) {
            Some(grid) => Index::Grid(grid),
            None => Index::Tree(RTree::bulk_load(
                points
                    .iter()
                    .map(|&(q, i)| GeomWithData::new([q.x, q.y], i))
                    .collect(),
            )),
        }
    }

    /// The agents by increasing distance from `q`, with their distances.
    pub(crate) fn by_distance(&self, q: Coord<f64>) -> Box<dyn Iterator<Item = (f64, usize)> + '_> {
        match self {
            Index::Grid(grid) => Box::new(grid.by_distance(q)),
            Index::Tree(tree) => Box::new(
                tree.nearest_neighbor_iter_with_distance_2([q.x, q.y])
                    .map(|(e, d2)| (d2.sqrt(), e.data)),
            ),
        }
    }
}

/// The buffers one worker reuses for every cell it builds: the cell being clipped and the
/// clipping's own ([`ClipScratch`]). Each finished cell is copied out at its exact size (a
/// swarm's cells are kept, and at 100,000 agents are most of the memory), so the buffers grow to
/// the largest cell once and are not allocated again.
#[derive(Default)]
struct CellScratch {
    cell: CurvedPolygon,
    clip: ClipScratch,
    outside: OutsideScratch,
}

/// A box around `Ω`, slightly larger so that no cell edge coincides with `∂Ω` by construction,
/// and that margin (the pad).
fn window(region: &Region) -> (CurvedPolygon, f64) {
    let (min, max) = region.bounds();
    let pad = 0.01 * region.extent();
    let frame = CurvedPolygon::rectangle(
        Coord {
            x: min.x - pad,
            y: min.y - pad,
        },
        Coord {
            x: max.x + pad,
            y: max.y + pad,
        },
    );
    (frame, pad)
}

/// The box an agent's cell is built in when `frame` will not do: the frame grown to hold `q_i`
/// (with the frame's `pad`), for an agent outside the frame that a neighbour's outer branch can
/// cut (`s_i > 0`, [`crate::awgv`]).
///
/// The outer clip ([`clip_outside_in_place`]) is exact only on a polygon star-shaped about `q_i`:
/// the AWGV constraints hold on an interval `[0, T]` of every ray from `q_i`, so the cell's
/// crossings with an outer branch are consecutive in angle about `q_i`. A box that does not hold
/// `q_i` breaks that: an outer branch can cut it into two pieces, and the walk pairs the crossings
/// wrongly (it lost or emptied such cells). Convex clips need no such point, so GV, Voronoi and
/// the smallest AWGV sensors (`s_i = 0`, never cut by an outer branch, since that takes
/// `s_i − s_j > r_i + r_j`) keep the shared frame, bit for bit.
fn frame_holding(
    frame: &CurvedPolygon,
    qi: Coord<f64>,
    wi: PairWeight,
    pad: f64,
) -> Option<CurvedPolygon> {
    let (min, max) = frame.bounds()?;
    let inside = (min.x..=max.x).contains(&qi.x) && (min.y..=max.y).contains(&qi.y);
    if wi.s <= 0.0 || inside {
        return None;
    }
    Some(CurvedPolygon::rectangle(
        Coord {
            x: min.x.min(qi.x - pad),
            y: min.y.min(qi.y - pad),
        },
        Coord {
            x: max.x.max(qi.x + pad),
            y: max.y.max(qi.y + pad),
        },
    ))
}

/// The neighbour whose distance sets the first window of a cell ([`cell_of`]).
const WINDOW_NEIGHBOUR: usize = 8;

/// How much the window grows when the cell reaches its edge.
const WINDOW_GROWTH: f64 = 4.0;

/// Agent `i`'s convex cell within `frame`.
///
/// The cell is first built in a window around `q_i` (a box of half-width the distance to the
/// [`WINDOW_NEIGHBOUR`]-th nearest agent, cut to the frame), so that hyperbolic arcs are flattened
/// only where the cell can be, not across the whole region. The result within the window is exact
/// (the pruning bound holds for any convex starting set); if the cell reaches a side of the window
/// that is not a side of the frame, the true cell may extend beyond it, and the cell is rebuilt in
/// a window [`WINDOW_GROWTH`] times wider, up to the frame itself.
fn cell_of(
    i: usize,
    scan: &Scan<'_>,
    near: &[(f64, usize)],
    frame: &CurvedPolygon,
    scratch: &mut CellScratch,
) -> CurvedPolygon {
    let qi = scan.agents[i].q;
    let tol = scan.tol;
    let CellScratch {
        cell,
        clip,
        outside,
    } = scratch;
    let (Some((fmin, fmax)), Some(&(d, _))) = (frame.bounds(), near.get(WINDOW_NEIGHBOUR)) else {
        cell.set_from(frame);
        clipped_cell(i, scan, near, cell, None, clip, outside);
        return finished(cell);
    };
    let mut half = d.max(tol.merge_m);
    loop {
        let wmin = Coord {
            x: (qi.x - half).max(fmin.x),
            y: (qi.y - half).max(fmin.y),
        };
        let wmax = Coord {
            x: (qi.x + half).min(fmax.x),
            y: (qi.y + half).min(fmax.y),
        };
        let whole = wmin == fmin && wmax == fmax;
        if whole {
            cell.set_from(frame);
        } else {
            cell.set_rectangle(wmin, wmax);
        }
        clipped_cell(i, scan, near, cell, None, clip, outside);
        // Sides of the window inside the frame; a vertex exactly on one means the cell was cut
        // by the window (clipping keeps points on straight edges exactly on them).
        let artificial = |p: &Coord<f64>| {
            (p.x == wmin.x && wmin.x > fmin.x)
                || (p.x == wmax.x && wmax.x < fmax.x)
                || (p.y == wmin.y && wmin.y > fmin.y)
                || (p.y == wmax.y && wmax.y < fmax.y)
        };
        if whole || cell.is_empty() || !cell.points.iter().any(artificial) {
            return finished(cell);
        }
        half *= WINDOW_GROWTH;
    }
}

/// The finished cell, copied out of the scratch at its size (`Vec::clone` allocates exactly its
/// length).
pub(crate) fn finished(cell: &CurvedPolygon) -> CurvedPolygon {
    CurvedPolygon {
        points: cell.points.clone(),
        edges: cell.edges.clone(),
    }
}

/// Agent `i`'s covered cell ([`covered_cells`]) before the disk clips it, built in
/// `scratch.cell`: a box around its guaranteed disk clipped by the neighbours whose boundaries
/// may meet the disk, nearest first; and the disk, which clips it next ([`Covered::polygon`]).
/// `None` (and an empty cell) for an agent without a guaranteed disk. A neighbour is
/// passed over when its level bound shows that its region holds the disk (it cannot change the
/// result); one that is not passed over is within `2 K ρ_i + r_i + r_j` of `q_i` (`K` its level's
/// Lipschitz bound, `1 + O(r²/d²)`), inside the safe range. Every step is a function of the disk
/// and of those neighbours in the order of their distances, so a subset of the swarm that holds
/// them gives the same polygon bit for bit.
fn covered_of(
    i: usize,
    scan: &Scan<'_>,
    near: &[(f64, usize)],
    scratch: &mut CellScratch,
) -> Option<Ellipse> {
    let Some(disk) = scan.agents[i].guaranteed_disk() else {
        scratch.cell.clear();
        return None;
    };
    let CellScratch {
        cell,
        clip,
        outside,
    } = scratch;
    let (min, max) = crate::union::box_around(disk.center, disk.a);
    cell.set_rectangle(min, max);
    clipped_cell(
        i,
        scan,
        near,
        cell,
        Some((disk.center, disk.a)),
        clip,
        outside,
    );
    Some(disk)
}

/// How many nearest agents [`cell_of`] fetches at once; the scan goes on in the index past them
/// when the pruning bound asks for more.
const NEAR: usize = 16;

/// Clips `cell` in place by the GV half-planes of agent `i`'s neighbours, nearest first, with the safe
/// pruning bound of the module docs. `near` holds the first neighbours by distance (with their
/// distances), as [`Scan::near`] gives them. `disk` (centre, radius), when given, is all of
/// `cell` that matters: a half-plane whose level bound shows it holds the disk is skipped without
/// looking at the vertices (for the covered cell, which is clipped by the disk afterwards, it
/// cannot change the result).
fn clipped_cell(
    i: usize,
    scan: &Scan<'_>,
    near: &[(f64, usize)],
    cell: &mut CurvedPolygon,
    disk: Option<(Coord<f64>, f64)>,
    scratch: &mut ClipScratch,
    outside: &mut OutsideScratch,
) {
    let Scan {
        agents,
        weights,
        w_max,
        index,
        tol,
    } = *scan;
    let qi = agents[i].q;
    let wi = weights[i];
    let mut reach = max_distance(cell, qi);
    let mut corners = box_corners(cell);
    // The rest of the index, only if the scan gets past `near`.
    let rest = std::iter::once(()).flat_map(|()| index.by_distance(qi).skip(near.len()));
    for (d, j) in near.iter().copied().chain(rest) {
        if j == i {
            continue;
        }
        if d >= 2.0 * reach + wi.r + w_max - wi.s {
            break;
        }
        let (qj, wj) = (agents[j].q, weights[j]);
        if d == 0.0 && crate::awgv::pair_offset(wi, wj) == 0.0 {
            // Coincident agents with nothing between them: the lower index keeps the shared cell.
            if j < i {
                cell.clear();
                return;
            }
            continue;
        }
        let cut = match pair_constraint(qi, wi, qj, wj) {
            PairConstraint::Empty => {
                cell.clear();
                return;
            }
            PairConstraint::Free => continue,
            PairConstraint::Bounded(PairBoundary::Inner(h)) => {
                // The level is `K`-Lipschitz: at most `level(c) + K ρ` over the disk.
                if let Some((c, rho)) = disk
                    && h.level(c) + h.level_lipschitz() * rho <= 0.0
                {
                    continue;
                }
                // The half-plane is convex: holding the bounding box's corners, it holds the
                // cell, and four level values replace one per vertex for most neighbours.
                if corners.iter().all(|&p| h.level(p) <= 0.0) {
                    continue;
                }
                clip_convex_in_place(cell, &h, CurveId(j as u32), tol, scratch)
            }
            PairConstraint::Bounded(PairBoundary::Outer(k)) => {
                // The blocker lies beyond its vertex's tangent, `x ≤ −α` in its frame.
                if corners.iter().all(|&p| k.to_local(p).x > -k.alpha()) {
                    continue;
                }
                clip_outside_in_place(cell, &k, CurveId(j as u32), tol, outside)
            }
        };
        if cut {
            if cell.is_empty() {
                cell.clear();
                return;
            }
            reach = max_distance(cell, qi);
            corners = box_corners(cell);
        }
    }
}

/// The corners of the polygon's bounding box (all four at the origin for an empty polygon, which
/// is never clipped).
fn box_corners(poly: &CurvedPolygon) -> [Coord<f64>; 4] {
    let (min, max) = poly.bounds().unwrap_or_default();
    [
        min,
        Coord { x: max.x, y: min.y },
        max,
        Coord { x: min.x, y: max.y },
    ]
}

/// The largest distance from `p` to the (convex) polygon: attained at a vertex.
fn max_distance(poly: &CurvedPolygon, p: Coord<f64>) -> f64 {
    poly.points
        .iter()
        .map(|v| {
            let d = *v - p;
            d.x * d.x + d.y * d.y
        })
        .fold(0.0, f64::max)
        .sqrt()
}
