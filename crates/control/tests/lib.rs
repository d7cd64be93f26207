//! Integration tests of the control crate: gradients against finite differences of the objective,
//! the centroidal direction against brute force, the stepper's limits, halvings and determinism.

#![allow(missing_docs, unreachable_pub, clippy::unwrap_used)]

mod awgv;
mod collide;
mod common;
mod degenerate;
mod disk;
mod fused;
mod gradient_check;
mod keep_in;
mod limits;
mod local;
mod props;
mod ptz;
mod random_states;
mod readme;
mod reuse;
mod stepper;
