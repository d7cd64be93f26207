//! Partitions of a region among a swarm with uncertain positions, and the coverage objective.
//!
//! - [`gv`]: Guaranteed Voronoi cells (Eq. 17) with hyperbolic boundaries, and ordinary Voronoi
//!   cells as the zero-radius case;
//! - [`quality`]: the PTZ quality partition `W_i` (Eq. 22 with its missing condition restored), the
//!   tie regions `W_c^l` (Eqs. 23-24) and the neutral zone;
//! - [`union`]: the measure of a union of disks within the region, by the power diagram;
//! - [`evaluate`]: the objective `H` (Eqs. 21, 27, 29) and the coverage figures;
//! - [`footprint`]: the footprints the evaluation reports, in closed form where they are conics
//!   and flattened on request.
//!
//! Everything here is a pure function of (region, density, agents, tolerance). Degenerate input —
//! empty cells, coincident agents, overlapping uncertainty, footprints outside the region — is
//! ordinary data, never a panic; the only errors are sensor states for which a footprint is not
//! defined.

mod grid;
pub mod gv;
pub use gv::{DiskPartitionKind, GvCells, gv_cells};
pub mod awgv;
pub use awgv::{PairBoundary, PairConstraint, PairWeight, pair_constraint, pair_weights};

pub mod quality;
pub use quality::{QualityPartition, Tie, quality_partition, quality_partition_convex};

pub mod union;
pub use union::disk_union_measure;

pub mod evaluate;
pub use evaluate::{
    AgentReport, Evaluation, PartitionError, PtzAgent, SENSING_CURVE, evaluate_disk, evaluate_ptz,
};

pub mod footprint;
pub use footprint::Footprint;
