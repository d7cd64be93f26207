//! Integration tests of the sensor models: footprints against checked sample values
//! (`docs/model.md#1-ptz-footprint-eqs-2-6`) and the exact cone, guaranteed footprints over the
//! altitude interval, the erosion modes, the quality function and the typed errors.

#![allow(missing_docs, unreachable_pub, clippy::unwrap_used)]

mod errors;
mod footprint;
mod guaranteed;
mod quality;
