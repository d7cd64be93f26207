//! Integration tests of the runner: the `gvcover` command on the shipped scenarios and on broken
//! files, and the scenario validation rules.

#![allow(missing_docs, unreachable_pub, clippy::unwrap_used)]

mod cli;
mod common;
mod failure;
mod flight;
mod hardening;
mod run;
mod validation;
mod verify;
mod write;
