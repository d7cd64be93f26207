//! Real missions for gvcover: geographic input and mission export.
//!
//! What it does: the local east-north frame of a mission on the WGS84 ellipsoid ([`frame`]), the
//! mission area read from GeoJSON with its no-fly zones ([`area`]), and the documents a ground
//! station or a GIS reads, built from a planned swarm.
//!
//! What it does not: it reads and writes no files (text and values in, text and values out; the
//! runner owns the files), and it holds no coverage model of its own.

pub mod error;
pub use error::MissionError;

// Frames and areas.
pub mod frame;
pub use frame::{LocalFrame, MAX_ORIGIN_DISTANCE_M, compass_deg};
pub mod area;
pub use area::{GeoArea, GeoRing, LocalArea, RingSource, parse_area};

// Export.
pub mod mission;
pub use mission::{AgentMission, Mission, Station};
pub mod plan;
pub use plan::{qgc_plan, waypoints};
pub mod map;
pub use map::{MapFeature, Shape, coverage_geojson, coverage_kml};
pub mod checks;
pub use checks::{CheckError, check};

/// The crate README's example, run as a doc test (so the README shown on crates.io compiles).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeExample;
