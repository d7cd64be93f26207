//! Integration tests of the partitions: closed forms, invariants, Monte Carlo checks.

#![allow(missing_docs, unreachable_pub, clippy::unwrap_used)]

mod awgv;
mod common;
mod degenerate;
mod disk;
mod footprint;
mod local;
mod pruning;
mod ptz;
