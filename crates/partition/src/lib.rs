//! Partitions of a region among a swarm with uncertain positions, and the coverage objective `H`.
//!
//! **What it does.** Guaranteed Voronoi (GV) cells of disk sensors (Eq. 17), whose boundaries are
//! hyperbola branches, and ordinary Voronoi cells as the zero-uncertainty case ([`gv_cells`]);
//! the PTZ quality partition `W_i` with its tie regions and neutral zone ([`quality_partition`],
//! Eqs. 22-24); and the evaluation of a whole swarm — footprints, guaranteed footprints, cells,
//! `H` and the coverage figures ([`evaluate_disk`], [`evaluate_ptz`] → [`Evaluation`]).
//! Everything is exact up to the flattening tolerance of [`Tolerance`], and deterministic: work
//! per agent runs in parallel on rayon's pool and is collected in index order.
//!
//! **What it does not.** No gradients or motion (that is `gvcover-control`), no files. Degenerate
//! input — empty cells, coincident agents, overlapping uncertainty, footprints outside the region
//! — is ordinary data, never a panic; the errors ([`PartitionError`]) are agent states for which a
//! footprint or a quality is not defined (non-finite numbers, poses outside the camera's limits).
//!
//! This crate re-exports the geometry and sensing types its signatures use, so it is the only
//! dependency needed to compute cells and evaluate a swarm: `use gvcover_partition::prelude::*;`.
//!
//! # Quick start
//!
//! ```
//! use gvcover_partition::prelude::*;
//!
//! // Disk sensors over an L-shaped region: GV cells and H = Σ ∫_{V_i ∩ C_i^gs} φ (Eq. 21).
//! let region = Region::from_rings(
//!     &[[0.0, 0.0], [6.0, 0.0], [6.0, 3.0], [3.0, 3.0], [3.0, 6.0], [0.0, 6.0]],
//!     &[],
//! )
//! .unwrap();
//! let tol = Tolerance::for_region(&region);
//! let agents = [
//!     DiskAgent::new([1.5, 1.5], 1.0, 0.1),
//!     DiskAgent::new([4.5, 1.5], 1.0, 0.1),
//!     DiskAgent::new([1.5, 4.5], 1.0, 0.1),
//! ];
//! let ev = evaluate_disk(&region, &Density::Uniform, &agents, DiskPartitionKind::Gv, &tol).unwrap();
//! // Three disjoint guaranteed disks of radius 0.9, each inside its own cell.
//! let disk = std::f64::consts::PI * 0.9 * 0.9;
//! assert!((ev.h - 3.0 * disk).abs() < 1e-3);
//! assert!((ev.agents.iter().map(|a| a.cell_measure).sum::<f64>() + ev.neutral_measure - 27.0).abs() < 1e-9);
//!
//! // Six PTZ cameras of the paper's Section 5.2, evaluated with the quality partition.
//! let square = Region::rect([0.0, 0.0], [6.0, 6.0]).unwrap();
//! let camera = PtzCamera::new(PtzLimits::paper());
//! let agents: Vec<PtzAgent> = [[0.6, 1.0], [0.6, 3.0], [0.6, 5.0], [5.4, 1.0], [5.4, 3.0], [5.4, 5.0]]
//!     .iter()
//!     .map(|&[x, y]| PtzAgent::new(PtzPose::from_degrees([x, y, 0.5], 0.0, 0.0, 20.0), Uncertainty::new(0.05, 0.05)))
//!     .collect();
//! let ev = evaluate_ptz(&square, &Density::Uniform, &camera, &agents, &Tolerance::for_region(&square)).unwrap();
//! assert!(ev.coverage > 0.0 && ev.coverage < 0.1);
//! assert!((ev.h - ev.agents.iter().map(|a| a.quality.unwrap() * a.cell_measure).sum::<f64>()).abs() < 1e-12);
//! ```
//!
//! More in `examples/`: `gv_cells` (a concave region with holes), `ptz_ties` (a quality
//! partition with ties): `cargo run -p gvcover-partition --example gv_cells`.
//!
//! # Index
//!
//! **Evaluating a swarm**
//! - [`evaluate_disk`]: disk sensors with GV or Voronoi cells ([`DiskPartitionKind`]).
//! - [`evaluate_ptz`]: PTZ cameras ([`PtzAgent`]) with the quality partition.
//! - [`Evaluation`]: `H`, the coverage, the quality ratio, the neutral measure, the ties, and one
//!   [`AgentReport`] per agent (its [`Footprint`]s, cell and measures).
//!
//! **Partitions on their own**
//! - [`gv_cells`] → [`GvCells`]: GV or Voronoi cells, with their hyperbolic edges tagged.
//! - [`awgv`]: the additively weighted GV cells (`DiskPartitionKind::Awgv`) for unequal sensing
//!   radii, and the pair constraints every disk partition is built from ([`pair_constraint`]).
//! - [`quality_partition`] → [`QualityPartition`]: `W_i`, the [`Tie`] regions, the neutral
//!   measure and `H`, for any convex footprints ([`ConvexFootprint`]) and qualities.
//! - [`disk_union_measure`]: `∫ φ` over a union of disks within the region (the coverage).
//!
//! **Errors**: [`PartitionError`].
//!
//! The lower layers are re-exported whole ([`geometry`], [`sensing`]) and their common types at
//! the root ([`Region`], [`Tolerance`], [`Density`], [`DiskAgent`], [`PtzCamera`], ...).

mod grid;
pub mod gv;
#[doc(inline)]
pub use gv::{DiskPartitionKind, GvCells, gv_cells};
pub mod awgv;
pub use awgv::{PairBoundary, PairConstraint, PairWeight, pair_constraint, pair_weights};

pub mod quality;
#[allow(deprecated)]
#[doc(inline)]
pub use quality::{
    ConvexFootprint, QualityPartition, Tie, quality_partition, quality_partition_convex,
};

pub mod union;
#[doc(inline)]
pub use union::disk_union_measure;

pub mod evaluate;
#[doc(inline)]
pub use evaluate::{
    AgentReport, Evaluation, PartitionError, PtzAgent, Retain, SENSING_CURVE, evaluate_disk,
    evaluate_disk_retaining, evaluate_disk_visiting, evaluate_ptz,
};

pub mod reuse;
#[doc(inline)]
pub use reuse::{PtzReuse, evaluate_ptz_reusing};

pub mod footprint;
#[doc(inline)]
pub use footprint::Footprint;

// The lower layers, whose types appear in this crate's signatures.
pub use gvcover_geometry as geometry;
#[doc(no_inline)]
pub use gvcover_geometry::{
    Coord, Density, Gaussian, MultiPolygon, Polygon, Region, Tolerance, area,
};
pub use gvcover_sensing as sensing;
#[doc(no_inline)]
pub use gvcover_sensing::{
    DiskAgent, ErosionMode, FootprintModel, PtzCamera, PtzLimits, PtzPose, SensingError,
    Uncertainty,
};

/// Everything a partition user needs, in one import (the sensing and geometry preludes
/// included): `use gvcover_partition::prelude::*;`.
pub mod prelude {
    pub use crate::{
        DiskPartitionKind, Evaluation, Footprint, GvCells, PartitionError, PtzAgent,
        QualityPartition, evaluate_disk, evaluate_ptz, gv_cells, quality_partition,
    };
    pub use gvcover_sensing::prelude::*;
}

/// The crate README's example, run as a doc test (so the README shown on crates.io compiles).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeExample;
