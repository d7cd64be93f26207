//! Figures for gvcover.
//!
//! What it does: draws the pictures of the paper from the workspace's own types — partition
//! pictures of a [`Swarm`](gvcover_control::Swarm) and its
//! [`Evaluation`](gvcover_partition::Evaluation) ([`partition_figure`], [`partition_pair`]), the
//! hyperbolic GV boundary of agent pairs ([`hyperbola_panels`]), time-series charts
//! ([`line_chart`]), log-log charts ([`log_log_chart`]), an oblique 3-D view ([`view_3d`]) and
//! animated GIFs of a run ([`animation()`]). Still figures are SVG or PNG by the path's
//! extension. Text uses an embedded DejaVu Sans, so no system font library is needed. Files are
//! written to a temporary name and renamed, so a failed call leaves no partial figure.
//!
//! What it does not: it reads no scenario or report files and no clock, and computes no
//! partition itself; it depends on `gvcover-geometry`, `gvcover-partition` and `gvcover-control`
//! (for `Swarm`) only.

pub mod error;
pub use error::PlotError;

// Appearance.
pub mod style;
pub use style::Style;
mod font;
pub mod palette;

// Figures.
pub mod partition;
pub use partition::{
    DegreeAxes, partition_figure, partition_figure_geo, partition_figure_with_ids, partition_pair,
    partition_pair_with_ids,
};
pub mod hyperbola;
pub use hyperbola::hyperbola_panels;
pub mod chart;
pub use chart::{Series, line_chart};
pub mod loglog;
pub use loglog::{LogSeries, log_log_chart};
pub mod view3d;
pub use view3d::view_3d;
pub mod animation;
pub use animation::animation;

// Machinery: clipping, filling shapes with holes, writing files.
mod clip;
mod fill;
mod output;

/// The crate README's example, run as a doc test (so the README shown on crates.io compiles).
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeExample;
