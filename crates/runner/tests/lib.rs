//! Integration tests of the runner: the `gvcover` command on the shipped scenarios and on broken
//! files, and the scenario validation rules.

#![allow(missing_docs, unreachable_pub, clippy::unwrap_used)]

mod cli;
mod common;
mod fast;
mod flight;
mod hardening;
mod run;
mod session;
mod validation;
mod write;
