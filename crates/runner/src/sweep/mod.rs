//! Studies at scale: many runs of one base scenario over a grid of parameters and seeds.
//!
//! A sweep file (TOML, version 1, described in `docs/studies.md`) names a base scenario, axes
//! (a dotted path into the scenario's TOML with the values it takes) and an optional ensemble of
//! seeds that perturb the agents' starts. [`Sweep::load`] reads and validates it: every run of the
//! product is built by editing the base scenario's TOML document ([`path`]) and validated through
//! [`Scenario::parse`](crate::Scenario::parse) before anything runs ([`plan`]).
//! [`execute()`] runs them in parallel, each single-threaded, appending one JSON line per run to
//! `results.jsonl` (flushed and synced before the next is reported), so that a sweep killed at any
//! moment and started again skips the runs already recorded ([`results`]). [`merge()`] joins the
//! outputs of shards. [`run_one`] runs a single point of a sweep from the base scenario's text,
//! its parameters and seed, for callers that schedule the runs themselves (Dask).

pub mod error;
pub use error::SweepError;
pub mod file;
pub use file::{Axis, Ensemble, SweepFile};
pub mod path;
pub use path::FieldPath;
pub mod plan;
pub use plan::{RunSpec, Shard, Sweep, run_id};
pub mod results;
pub use results::{Row, csv_table};
pub mod execute;
pub use execute::{ExecuteOptions, Outcome, Recorder, execute, merge, run_one};
