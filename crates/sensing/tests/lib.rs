//! Integration tests of the sensor models: footprints against NOTES.md's sample values and the
//! exact cone, guaranteed footprints over the altitude interval, the erosion modes, the quality
//! function and the typed errors.

#![allow(missing_docs, unreachable_pub, clippy::unwrap_used)]

mod errors;
mod footprint;
mod guaranteed;
mod quality;
