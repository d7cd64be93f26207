//! Integration tests of the vehicle: hover, step responses, the free rigid body, the quintic
//! reference, the typed errors, random set-point sequences and the paper's six-vehicle flight.

#![allow(missing_docs, unreachable_pub, clippy::unwrap_used)]

mod errors;
mod flight;
mod layering;
mod properties;
mod quintic;
mod rigid_body;
mod tracking;
