//! The pair constraints of the disk partitions, and the additively weighted GV partition (AWGV).
//!
//! Every disk partition gives agent `i` the points where, against every other agent `j`,
//!
//! `‖q − q_j‖ − ‖q − q_i‖ ≥ 2a_ij`, `2a_ij = (r_i + r_j) + (s_j − s_i)`,
//!
//! with the agents' [`PairWeight`]s: `r` the uncertainty radius (zero for Voronoi), `s` the
//! sensing radius less the swarm's smallest (AWGV) or zero (GV, Voronoi). So GV is the case
//! `2a = r_i + r_j`, and AWGV is `‖q − q_i‖ + r_i − R_i ≤ ‖q − q_j‖ − r_j − R_j`: each point goes
//! to the agent whose worst-case distance minus its sensing radius is smallest (the public
//! reference code of the GV method, `docs/model.md`). The sensing radii enter as differences from
//! the smallest, so that equal radii give `s = 0` and the GV constraints bit for bit.
//!
//! In the pair frame (midpoint, x along `q_j − q_i`, `c = ‖q_j − q_i‖/2`) the boundary is a branch
//! of the hyperbola with foci `q_i, q_j` and vertex at `x = −a` ([`pair_constraint`]):
//! `a ≥ c` leaves `i` nothing, `0 < a < c` is the branch around `q_i` with the cell inside its
//! convex side (as GV), `a = 0` the bisector, `−c < a < 0` the branch around `q_j` with the cell
//! outside its convex side (the cell is then not convex, but star-shaped about `q_i`), and
//! `a ≤ −c` does not constrain `i` at all.

use gvcover_geometry::{
    ConvexRegion, Coord, CurvedPolygon, HyperbolicHalfPlane, MultiPolygon, Region, Tolerance,
    orient2d,
};
use gvcover_sensing::DiskAgent;

use crate::DiskPartitionKind;

/// An agent's weights in the pair constraints (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairWeight {
    /// The uncertainty radius the partition uses, metres (`0` for Voronoi).
    pub r: f64,
    /// The sensing radius less the swarm's smallest, metres (`0` but for AWGV).
    pub s: f64,
}

/// Every agent's [`PairWeight`] for `kind`, in input order.
pub fn pair_weights(agents: &[DiskAgent], kind: DiskPartitionKind) -> Vec<PairWeight> {
    let smallest = agents
        .iter()
        .map(|a| a.radius_m)
        .filter(|r| r.is_finite())
        .fold(f64::INFINITY, f64::min);
    agents
        .iter()
        .map(|a| match kind {
            DiskPartitionKind::Gv => PairWeight {
                r: a.uncertainty_m.max(0.0),
                s: 0.0,
            },
            DiskPartitionKind::Voronoi => PairWeight::default(),
            DiskPartitionKind::Awgv => PairWeight {
                r: a.uncertainty_m.max(0.0),
                s: a.radius_m - smallest,
            },
        })
        .collect()
}

/// `a_ij`, half the offset between the distances to `q_j` and `q_i` (module docs).
pub fn pair_offset(wi: PairWeight, wj: PairWeight) -> f64 {
    0.5 * ((wi.r + wj.r) + (wj.s - wi.s))
}

/// The boundary of agent `i`'s region against `j`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PairBoundary {
    /// `a ≥ 0`: the region is the convex side of this branch around `q_i` (GV's case).
    Inner(HyperbolicHalfPlane),
    /// `a < 0`: the region is what lies outside the convex side of this branch around `q_j`
    /// (built with `q_j` as its own focus and `α = −a`).
    Outer(HyperbolicHalfPlane),
}

impl PairBoundary {
    /// The branch the boundary lies on.
    pub fn curve(&self) -> &HyperbolicHalfPlane {
        match self {
            PairBoundary::Inner(h) | PairBoundary::Outer(h) => h,
        }
    }

    /// Negative inside `i`'s region, positive outside, zero on the boundary (convex for
    /// [`Inner`](Self::Inner), concave for [`Outer`](Self::Outer)).
    pub fn level(&self, p: Coord<f64>) -> f64 {
        match self {
            PairBoundary::Inner(h) => h.level(p),
            PairBoundary::Outer(h) => -h.level(p),
        }
    }
}

/// What agent `j` does to agent `i`'s cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PairConstraint {
    /// `a ≥ c` (or a NaN weight): `i`'s cell is empty.
    Empty,
    /// `a ≤ −c`: `j` does not constrain `i`.
    Free,
    /// The cell is bounded by this branch.
    Bounded(PairBoundary),
}

/// The constraint of `j` (at `qj`, weights `wj`) on `i` (module docs).
pub fn pair_constraint(
    qi: Coord<f64>,
    wi: PairWeight,
    qj: Coord<f64>,
    wj: PairWeight,
) -> PairConstraint {
    let a = pair_offset(wi, wj);
    if a >= 0.0 {
        let h = HyperbolicHalfPlane::with_alpha(qi, qj, a);
        if h.is_empty() {
            PairConstraint::Empty
        } else {
            PairConstraint::Bounded(PairBoundary::Inner(h))
        }
    } else if a < 0.0 {
        let k = HyperbolicHalfPlane::with_alpha(qj, qi, -a);
        if k.is_empty() {
            PairConstraint::Free
        } else {
            PairConstraint::Bounded(PairBoundary::Outer(k))
        }
    } else {
        PairConstraint::Empty
    }
}

/// `cell ∩ Ω` for a cell of `kind`: the exact convex clipping for the convex cells of GV and
/// Voronoi (and AWGV cells that happen to be convex), the boolean operation for a non-convex AWGV
/// cell (clipping by `Ω`'s edges would join its parts on either side of an edge by slivers).
pub fn cell_in_region(
    region: &Region,
    cell: &CurvedPolygon,
    kind: DiskPartitionKind,
    tol: &Tolerance,
) -> MultiPolygon<f64> {
    if kind != DiskPartitionKind::Awgv || is_convex_ring(&cell.points) {
        return region.intersect_convex(cell, tol);
    }
    // A convex Ω that holds the cell's bounding box holds the cell: no boolean operation.
    if region.convex_holds_box_of(cell) {
        return MultiPolygon::new(vec![cell.to_polygon()]);
    }
    region.intersect(&cell.to_polygon())
}

/// Whether a counter-clockwise ring turns left (or goes straight) at every vertex.
fn is_convex_ring(points: &[Coord<f64>]) -> bool {
    let n = points.len();
    (0..n).all(|k| orient2d(points[k], points[(k + 1) % n], points[(k + 2) % n]) >= 0.0)
}
