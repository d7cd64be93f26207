//! Integration tests of the runner: the `gvcover` command on the shipped scenarios and on broken
//! files, and the scenario validation rules.

#![allow(missing_docs, unreachable_pub, clippy::unwrap_used)]

mod awgv;
mod cli;
mod collide;
mod common;
mod communication;
mod failure;
mod fast;
mod flight;
mod hardening;
mod launch;
mod maps;
mod missions;
mod noise;
mod run;
mod scratch;
mod session;
mod sweep;
mod validation;
mod verify;
mod views;
mod write;
