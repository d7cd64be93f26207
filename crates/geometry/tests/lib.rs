//! Integration tests of the geometry crate: closed-form areas, flattening bounds, clipping
//! invariants, density integrals.

#![allow(missing_docs, unreachable_pub, clippy::unwrap_used)]

mod areas;
mod clipping;
mod density;
mod maps;
