//! Collision queries for gvcover swarms: the one crate that owns them (issue 17, part 5).
//!
//! **What it does.** Exact queries between the sets an agent may occupy, through parry: the
//! signed gap between two horizontal uncertainty disks ([`disk_gap`], parry2d), the projection
//! of a move onto an agent's buffered cell, the convex set of positions that keeps its disk on
//! its side of every neighbour ([`BufferedCell`], a parry2d `ConvexPolygon`), the rule that limits
//! a whole swarm's step with it ([`limit_moves`]) and the moves that separate disks that already
//! overlap ([`separation_moves`]), and the same rules among agents known only up to an error
//! (noisy localisation) and fixed obstacles (failed agents) ([`limit_moves_among`],
//! [`separation_moves_among`]); the distance from a straight leg to a no-fly polygon
//! ([`segment_ring_distance`], a parry2d `Polyline`); and the first time two UAVs' uncertainty
//! cylinders (the disk × the altitude interval) touch while both fly straight legs
//! ([`first_contact`], parry3d's time of impact).
//!
//! **What it does not.** It knows nothing of coverage, cameras, control laws or files: disks,
//! cylinders, polygons and straight motions in, numbers and positions out. `gvcover-control`
//! uses it for the step rule of `[control] avoid_collisions` and `overlap = "separate"`,
//! `gvcover-mission` for the export-time checks of a plan. parry's types stay inside: the API
//! speaks `gvcover_geometry::Coord` and `[f64; 3]`.
//!
//! ```
//! use gvcover_collide::{Disk, limit_moves};
//! use gvcover_geometry::Coord;
//!
//! // Two disks of radius 1 with a gap of 0.2 between them, both heading for each other.
//! let disks = [Disk::new([0.0, 0.0], 1.0), Disk::new([2.2, 0.0], 1.0)];
//! let targets = [Coord { x: 1.0, y: 0.0 }, Coord { x: 1.2, y: 0.0 }];
//! let moved = limit_moves(&disks, &targets, 1e-12);
//! // Each may use half the gap, less the slack: the disks never overlap.
//! assert!((moved[1].x - moved[0].x) >= 2.0);
//! assert!((moved[0].x - 0.1).abs() < 1e-9);
//! ```

pub mod disk;
#[doc(inline)]
pub use disk::{Disk, disk_gap};
pub mod cell;
#[doc(inline)]
pub use cell::{BufferedCell, HalfPlane};
pub mod step;
#[doc(inline)]
pub use step::{SEPARATION_MARGIN, limit_moves, overlapping_pairs, separation_moves};
pub mod among;
#[doc(inline)]
pub use among::{Estimated, limit_moves_among, separation_moves_among, worst_case_gap};
pub mod zone;
#[doc(inline)]
pub use zone::segment_ring_distance;
pub mod cylinder;
#[doc(inline)]
pub use cylinder::{Cylinder, TOUCH_REL, first_contact};
